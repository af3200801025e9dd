//! Reporting: the results folder (`run.json`, `measurements.jsonl`, `frames.csv`,
//! `summary.csv`) and the terminal (progress while running, a summary table at the end).
//!
//! Reporters read events and rows; they never reach back into the runner or the worker.

pub mod html;
pub mod plot;
pub mod compare;

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, IsTerminal, Write};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::analyze::fit::{scaling_fits, ScalingPoint, THESIS_FITS};
use crate::machine::MachineInfo;
use crate::measure::Row;
use crate::run::event::{Event, Reporter};
use crate::scene::Profile;

/// Writes straight-alpha RGBA8 as a PNG file.
pub fn write_rgba_png(path: &Path, width: u32, height: u32, rgba: &[u8]) -> std::io::Result<()> {
    crate::imagefile::write(path, width, height, rgba)
}

/// A plugin as recorded in `run.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PluginRecord {
    /// Plugin name (of this role).
    pub name: String,
    /// `renderer` or `tessellator`.
    #[serde(default)]
    pub role: String,
    /// Version.
    pub version: String,
    /// `cpu` or `gpu`.
    pub kind: String,
    /// `scene` or `svg`.
    pub input: String,
    /// The file.
    pub path: PathBuf,
    /// Supported features.
    pub features: Vec<String>,
    /// Knob names with their values in this run.
    pub knobs: BTreeMap<String, String>,
    /// Adapter and device properties from the first successful job.
    pub device: BTreeMap<String, String>,
}

/// A scene as recorded in `run.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SceneRecord {
    /// Name.
    pub name: String,
    /// File.
    pub path: PathBuf,
    /// `ok` or the load error.
    pub status: String,
    /// Features used.
    pub features: Vec<String>,
    /// Path count.
    pub paths: usize,
    /// Command count.
    pub commands: usize,
    /// Canvas width and height.
    pub size: Option<(f32, f32)>,
}

/// The contents of `run.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RunInfo {
    /// The run's id (its folder name).
    pub run_id: String,
    /// `running`, `complete` or `interrupted`.
    pub state: String,
    /// Host version.
    pub host_version: String,
    /// plugin-api version the host speaks.
    pub abi_version: String,
    /// Git revision of the host build, if known.
    pub git_revision: Option<String>,
    /// Start time (RFC 3339, UTC).
    pub started: String,
    /// End time.
    pub finished: Option<String>,
    /// The command line.
    pub command: Vec<String>,
    /// The parsed `host run` options, for `--resume`.
    pub args: serde_json::Value,
    /// The machine.
    pub machine: MachineInfo,
    /// The options that shape the numbers.
    pub options: BTreeMap<String, String>,
    /// Renderers.
    pub plugins: Vec<PluginRecord>,
    /// Scenes.
    pub scenes: Vec<SceneRecord>,
    /// The host's own cost, measured at the end of the run (`host run`; `--no-host-cost`
    /// skips it).
    #[serde(default)]
    pub host_cost: Option<crate::suite::bench::HostCost>,
}

impl RunInfo {
    /// Reads `run.json` of a run folder.
    pub fn read(run_dir: &Path) -> anyhow::Result<RunInfo> {
        use anyhow::Context;
        let path = run_dir.join("run.json");
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        serde_json::from_str(&text)
            .with_context(|| format!("{} is not a vgpu-bench run.json", path.display()))
    }

    /// Writes `run.json` (atomically: a temporary file, then a rename).
    pub fn write(&self, run_dir: &Path) -> std::io::Result<()> {
        let tmp = run_dir.join("run.json.tmp");
        let mut f = BufWriter::new(File::create(&tmp)?);
        serde_json::to_writer_pretty(&mut f, self)?;
        f.write_all(b"\n")?;
        f.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        std::fs::rename(tmp, run_dir.join("run.json"))
    }
}

/// Writes the results folder as rows arrive: `measurements.jsonl` and `frames.csv` per row
/// (flushed before the next job starts), `summary.csv` at the end.
pub struct FileReporter {
    run_dir: PathBuf,
    /// Per monitor: its CSV and the channel columns of its header.
    monitors: BTreeMap<String, (csv::Writer<File>, Vec<String>)>,
    jsonl: BufWriter<File>,
    frames: csv::Writer<File>,
    /// The first write error, if any: reported once at the end.
    pub error: Option<String>,
}

impl FileReporter {
    /// Opens the files in `run_dir`, empty.
    pub fn create(run_dir: &Path) -> std::io::Result<FileReporter> {
        FileReporter::resume(run_dir, &[])
    }

    /// Opens the files of a run being resumed: `measurements.jsonl` (already cut back to its
    /// complete rows, see [`read_rows`]) is appended to, `frames.csv` is rebuilt from `done`.
    pub fn resume(run_dir: &Path, done: &[Row]) -> std::io::Result<FileReporter> {
        let jsonl = BufWriter::new(
            File::options()
                .create(true)
                .append(true)
                .open(run_dir.join("measurements.jsonl"))?,
        );
        let mut frames = csv::Writer::from_path(run_dir.join("frames.csv"))?;
        frames.write_record(["job", "plugin", "scene", "frame", "ns"])?;
        let mut me = FileReporter {
            run_dir: run_dir.to_path_buf(),
            monitors: BTreeMap::new(),
            jsonl,
            frames,
            error: None,
        };
        for row in done {
            me.write_frames(row)?;
        }
        me.frames.flush()?;
        Ok(me)
    }

    fn write_frames(&mut self, row: &Row) -> std::io::Result<()> {
        for (i, ns) in row.frames_ns.iter().enumerate() {
            self.frames.write_record([
                row.label.job.0.to_string(),
                row.label.plugin.clone(),
                row.label.scene.clone(),
                i.to_string(),
                ns.to_string(),
            ])?;
        }
        Ok(())
    }

    fn write_row(&mut self, row: &Row) -> std::io::Result<()> {
        serde_json::to_writer(&mut self.jsonl, row)?;
        self.jsonl.write_all(b"\n")?;
        self.jsonl.flush()?;
        self.jsonl.get_ref().sync_data()?;
        self.write_frames(row)?;
        self.frames.flush()
    }

    /// Appends one job's samples to `monitors/<monitor>.csv` (timestamp, job, values).
    fn write_monitor(
        &mut self,
        row: &Row,
        samples: &[crate::run::monitor::MonitorSample],
    ) -> std::io::Result<()> {
        for s in samples {
            if !self.monitors.contains_key(&s.monitor) {
                let dir = self.run_dir.join("monitors");
                std::fs::create_dir_all(&dir)?;
                let path = dir.join(format!("{}.csv", s.monitor));
                // A resumed run appends under the header it already has.
                let existing = File::open(&path).ok().and_then(|f| {
                    use std::io::BufRead;
                    let header = std::io::BufReader::new(f).lines().next()?.ok()?;
                    Some(
                        header
                            .split(',')
                            .skip(5)
                            .map(str::to_string)
                            .collect::<Vec<_>>(),
                    )
                });
                let file = File::options().create(true).append(true).open(&path)?;
                let mut w = csv::WriterBuilder::new().flexible(true).from_writer(file);
                let channels = match existing {
                    Some(c) => c,
                    None => {
                        let channels: Vec<String> = s.values.iter().map(|v| v.0.clone()).collect();
                        let mut header = vec![
                            "job".to_string(),
                            "plugin".into(),
                            "scene".into(),
                            "due_ms".into(),
                            "late_ms".into(),
                        ];
                        header.extend(channels.iter().cloned());
                        w.write_record(&header)?;
                        channels
                    }
                };
                self.monitors.insert(s.monitor.clone(), (w, channels));
            }
            let (w, channels) = self.monitors.get_mut(&s.monitor).expect("inserted above");
            let mut rec = vec![
                row.label.job.0.to_string(),
                row.label.plugin.clone(),
                row.label.scene.clone(),
                format!("{:.3}", s.due_ms),
                format!("{:.3}", s.late_ms),
            ];
            // Each value under its own column; a channel missing from a sample stays empty.
            rec.extend(channels.iter().map(|c| {
                s.values
                    .iter()
                    .find(|v| &v.0 == c)
                    .map(|v| format!("{:.3}", v.1))
                    .unwrap_or_default()
            }));
            w.write_record(&rec)?;
        }
        for (w, _) in self.monitors.values_mut() {
            w.flush()?;
        }
        Ok(())
    }

    fn note(&mut self, r: std::io::Result<()>) {
        if let Err(e) = r {
            self.error.get_or_insert_with(|| e.to_string());
        }
    }
}

/// The complete rows of a `measurements.jsonl`. A torn last line (the host was killed while
/// writing it: no newline yet) is cut off the file, so that appending continues from a clean
/// end. A complete line that is not a row is an error, and the file is left as it is.
pub fn read_rows(path: &Path) -> std::io::Result<Vec<Row>> {
    let data = match std::fs::read(path) {
        Ok(d) => d,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(vec![]),
        Err(e) => return Err(e),
    };
    let mut rows = Vec::new();
    let mut start = 0;
    while let Some(nl) = data[start..].iter().position(|&b| b == b'\n') {
        let line = &data[start..start + nl];
        match serde_json::from_slice::<Row>(line) {
            Ok(row) => rows.push(row),
            Err(e) => {
                return Err(std::io::Error::new(
                    std::io::ErrorKind::InvalidData,
                    format!("{} line {}: {e}", path.display(), rows.len() + 1),
                ))
            }
        }
        start += nl + 1;
    }
    if start < data.len() {
        File::options()
            .write(true)
            .open(path)?
            .set_len(start as u64)?;
    }
    Ok(rows)
}

/// Milliseconds from nanoseconds, for tables.
fn ms(ns: f64) -> String {
    format!("{:.3}", ns / 1e6)
}

fn monitor_field(
    r: &Row,
    f: impl Fn(&crate::run::monitor::MonitorSummary) -> Option<String>,
) -> String {
    r.monitor.as_ref().and_then(f).unwrap_or_default()
}

/// Writes `summary.csv`: one line per job.
pub fn write_summary_csv(path: &Path, rows: &[Row]) -> std::io::Result<()> {
    let mut w = csv::Writer::from_path(path)?;
    w.write_record([
        "job",
        "plugin",
        "plugin_version",
        "scene",
        "knobs",
        "width",
        "height",
        "status",
        "stage",
        "parse_ms",
        "lower_ms",
        "init_ms",
        "cold_ms",
        "dry_median_ms",
        "dry_ci_low_ms",
        "dry_ci_high_ms",
        "prepare_median_ms",
        "wet_min_ms",
        "wet_median_ms",
        "wet_ci_low_ms",
        "wet_ci_high_ms",
        "wet_mean_ms",
        "wet_p95_ms",
        "wet_stddev_ms",
        "wet_outliers",
        "readback_median_ms",
        "convert_median_ms",
        "suite",
        "tess_median_ms",
        "tess_ci_low_ms",
        "tess_ci_high_ms",
        "triangles",
        "vertices",
        "error",
        "mae",
        "psnr_db",
        "max_channel_error",
        "differing_share",
        "cpu_mean_pct",
        "cpu_max_pct",
        "rss_peak_mb",
        "gpu_util_mean_pct",
        "gpu_mem_peak_mb",
        "monitor_missed_deadlines",
        "counters",
        "noisy",
        "wet_sampling",
        "dry_sampling",
        "batch",
        "wrong_image",
    ])?;
    let opt = |v: Option<f64>| v.map(ms).unwrap_or_default();
    for r in rows {
        let knobs: Vec<String> = r
            .label
            .knobs
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        let counters: Vec<String> = r.counters.iter().map(|(k, v)| format!("{k}={v}")).collect();
        w.write_record([
            r.label.job.0.to_string(),
            r.label.plugin.clone(),
            r.label.plugin_version.clone(),
            r.label.scene.clone(),
            knobs.join(" "),
            r.label.width.to_string(),
            r.label.height.to_string(),
            r.status.clone(),
            r.stage.map(|s| s.to_string()).unwrap_or_default(),
            opt(r.parse_ns.map(|v| v as f64)),
            opt(r.lower_ns.map(|v| v as f64)),
            opt(r.init_ns.map(|v| v as f64)),
            opt(r.cold_ns().map(|v| v as f64)),
            opt(r.dry.as_ref().map(|e| e.median)),
            opt(r.dry.as_ref().map(|e| e.median_ci_low)),
            opt(r.dry.as_ref().map(|e| e.median_ci_high)),
            opt(r.prepare.as_ref().map(|e| e.median)),
            opt(r.wet.as_ref().map(|e| e.min)),
            opt(r.wet.as_ref().map(|e| e.median)),
            opt(r.wet.as_ref().map(|e| e.median_ci_low)),
            opt(r.wet.as_ref().map(|e| e.median_ci_high)),
            opt(r.wet.as_ref().map(|e| e.mean)),
            opt(r.wet.as_ref().map(|e| e.p95)),
            opt(r.wet.as_ref().map(|e| e.stddev)),
            r.wet
                .as_ref()
                .map(|e| e.outliers.to_string())
                .unwrap_or_default(),
            opt(r.readback.as_ref().map(|e| e.median)),
            opt(r.convert.as_ref().map(|e| e.median)),
            r.label.suite.clone(),
            opt(r.tessellate.as_ref().map(|e| e.median)),
            opt(r.tessellate.as_ref().map(|e| e.median_ci_low)),
            opt(r.tessellate.as_ref().map(|e| e.median_ci_high)),
            r.triangles.map(|v| v.to_string()).unwrap_or_default(),
            r.vertices.map(|v| v.to_string()).unwrap_or_default(),
            r.error.map(|v| format!("{v:.6}")).unwrap_or_default(),
            r.accuracy
                .as_ref()
                .map(|a| format!("{:.4}", a.mae))
                .unwrap_or_default(),
            r.accuracy
                .as_ref()
                .map(|a| format!("{:.2}", a.psnr))
                .unwrap_or_default(),
            r.accuracy
                .as_ref()
                .map(|a| a.max_channel.to_string())
                .unwrap_or_default(),
            r.accuracy
                .as_ref()
                .map(|a| format!("{:.5}", a.differing_share))
                .unwrap_or_default(),
            monitor_field(r, |m| m.cpu_mean_pct.map(|v| format!("{v:.1}"))),
            monitor_field(r, |m| m.cpu_max_pct.map(|v| format!("{v:.1}"))),
            monitor_field(r, |m| {
                m.rss_peak_bytes
                    .map(|v| format!("{:.1}", v as f64 / 1048576.0))
            }),
            monitor_field(r, |m| m.gpu_util_mean_pct.map(|v| format!("{v:.1}"))),
            monitor_field(r, |m| {
                m.gpu_mem_peak_bytes
                    .map(|v| format!("{:.1}", v as f64 / 1048576.0))
            }),
            monitor_field(r, |m| Some(m.missed_deadlines.to_string())),
            counters.join(" "),
            r.noisy.clone().unwrap_or_default(),
            r.sampling
                .as_ref()
                .map(|s| s.wet.clone())
                .unwrap_or_default(),
            r.sampling
                .as_ref()
                .map(|s| s.dry.clone())
                .unwrap_or_default(),
            r.sampling
                .as_ref()
                .map(|s| s.batch.to_string())
                .unwrap_or_default(),
            r.wrong_image().unwrap_or_default(),
        ])?;
    }
    w.flush()
}

/// Writes `images/<plugin>/<scene>.diff.png` (reference | diff mask | output) for the `n`
/// render jobs of each plugin with the largest mean error against the reference.
pub fn write_worst_diffs(run_dir: &Path, rows: &[Row], n: usize) -> std::io::Result<()> {
    let mut by_plugin: BTreeMap<&str, Vec<&Row>> = BTreeMap::new();
    for r in rows
        .iter()
        .filter(|r| r.accuracy.as_ref().is_some_and(|a| a.differing > 0))
    {
        by_plugin.entry(&r.label.plugin).or_default().push(r);
    }
    for (_, mut list) in by_plugin {
        list.sort_by(|a, b| {
            let e = |r: &Row| r.accuracy.as_ref().map(|a| a.mae).unwrap_or(0.0);
            e(b).total_cmp(&e(a))
        });
        for r in list.into_iter().take(n) {
            let Some(image) = &r.image else { continue };
            let out_path = run_dir.join(image);
            let out = crate::imagefile::read(&out_path)?;
            let stem = r.label.scene.replace(['/', '\\'], "__");
            let stem = stem.trim_end_matches(".svgz").trim_end_matches(".svg");
            let reference = run_dir
                .join("references")
                .join(format!("{stem}-{}x{}.png", out.width, out.height));
            let Ok(reference) = crate::imagefile::read(&reference) else {
                continue;
            };
            if let Ok(d) = crate::analyze::image::diff_image(&reference, &out, 1) {
                let path = out_path.with_extension("diff.png");
                write_rgba_png(&path, d.width, d.height, &d.data)?;
            }
        }
    }
    Ok(())
}

/// One aggregated sweep setting: means over the scenes it rendered.
#[derive(Clone, Debug)]
pub struct SweepPoint {
    /// Renderer.
    pub plugin: String,
    /// `knob=value`.
    pub setting: String,
    /// Scenes rendered.
    pub scenes: usize,
    /// Mean wet-frame median (ms).
    pub wet_ms: f64,
    /// Mean dry median (ms).
    pub dry_ms: f64,
    /// Mean of the mean absolute errors (% of full scale).
    pub error_pct: f64,
    /// Mean share of pixels differing by more than 1 (%).
    pub differing_pct: f64,
    /// On the renderer's Pareto front.
    pub pareto: bool,
    /// Scenes that did not render (unsupported settings and failures).
    pub failed: usize,
    /// Another setting of the same knob whose frames are identical to this one's on every
    /// scene both rendered (`msaa=2` renders as `msaa=4` on this adapter): one point.
    pub same_as: Option<String>,
}

/// Aggregates the sweep rows per (renderer, setting) and marks each renderer's Pareto front.
pub fn sweep_points(rows: &[Row]) -> Vec<SweepPoint> {
    let mut groups: BTreeMap<(String, String), Vec<&Row>> = BTreeMap::new();
    for r in rows.iter().filter(|r| r.label.suite == "sweep") {
        if let Some(s) = &r.label.setting {
            groups
                .entry((r.label.plugin.clone(), s.clone()))
                .or_default()
                .push(r);
        }
    }
    // Scenes a renderer cannot run at any setting (it lacks a feature they use) say nothing
    // about its settings: they are left out of the comparison.
    let mut runnable: BTreeMap<(String, String), bool> = BTreeMap::new();
    for r in rows.iter().filter(|r| r.label.suite == "sweep") {
        *runnable
            .entry((r.label.plugin.clone(), r.label.scene.clone()))
            .or_default() |= r.is_ok();
    }
    let mut out: Vec<SweepPoint> = groups
        .into_iter()
        .map(|((plugin, setting), rs)| {
            let rs: Vec<&Row> = rs
                .into_iter()
                .filter(|r| {
                    runnable
                        .get(&(r.label.plugin.clone(), r.label.scene.clone()))
                        .copied()
                        .unwrap_or(false)
                })
                .collect();
            let ok: Vec<&&Row> = rs
                .iter()
                .filter(|r| r.is_ok() && r.accuracy.is_some() && r.wet.is_some())
                .collect();
            let failed = rs.len() - ok.len();
            if ok.is_empty() {
                return SweepPoint {
                    plugin,
                    setting,
                    scenes: 0,
                    wet_ms: f64::NAN,
                    dry_ms: f64::NAN,
                    error_pct: f64::NAN,
                    differing_pct: f64::NAN,
                    pareto: false,
                    failed,
                    same_as: None,
                };
            }
            let n = ok.len() as f64;
            let mean = |f: &dyn Fn(&Row) -> f64| ok.iter().map(|r| f(r)).sum::<f64>() / n;
            SweepPoint {
                plugin,
                setting,
                scenes: ok.len(),
                wet_ms: mean(&|r| r.wet.as_ref().map(|e| e.median).unwrap_or(0.0) / 1e6),
                dry_ms: mean(&|r| r.dry.as_ref().map(|e| e.median).unwrap_or(0.0) / 1e6),
                error_pct: mean(&|r| {
                    r.accuracy
                        .as_ref()
                        .map(|a| a.mae_fraction() * 100.0)
                        .unwrap_or(0.0)
                }),
                differing_pct: mean(&|r| {
                    r.accuracy
                        .as_ref()
                        .map(|a| a.differing_share * 100.0)
                        .unwrap_or(0.0)
                }),
                pareto: false,
                failed,
                same_as: None,
            }
        })
        .collect();
    // Settings of one knob that render byte-identical frames on every scene: one point.
    let frames = |plugin: &str, setting: &str| -> BTreeMap<String, String> {
        rows.iter()
            .filter(|r| {
                r.label.suite == "sweep"
                    && r.label.plugin == plugin
                    && r.label.setting.as_deref() == Some(setting)
                    && r.is_ok()
            })
            .filter_map(|r| Some((r.label.scene.clone(), r.frame_hash.clone()?)))
            .collect()
    };
    for i in 0..out.len() {
        let knob = |s: &str| s.split_once('=').map(|p| p.0.to_string());
        for j in 0..i {
            if out[j].plugin != out[i].plugin
                || knob(&out[j].setting) != knob(&out[i].setting)
                || out[j].same_as.is_some()
            {
                continue;
            }
            let (a, b) = (
                frames(&out[i].plugin, &out[i].setting),
                frames(&out[j].plugin, &out[j].setting),
            );
            if !a.is_empty() && a == b {
                out[i].same_as = Some(out[j].setting.clone());
                break;
            }
        }
    }
    let plugins: Vec<String> = out.iter().map(|p| p.plugin.clone()).collect();
    for plugin in plugins {
        // Settings that skipped scenes are not comparable, so they stay off the front; a
        // setting that renders as another is that other's point.
        let idx: Vec<usize> = (0..out.len())
            .filter(|&i| {
                out[i].plugin == plugin
                    && out[i].scenes > 0
                    && out[i].failed == 0
                    && out[i].same_as.is_none()
            })
            .collect();
        let pts: Vec<(f64, f64)> = idx
            .iter()
            .map(|&i| (out[i].wet_ms, out[i].error_pct))
            .collect();
        for (k, on) in crate::analyze::pareto::pareto_front(&pts)
            .into_iter()
            .enumerate()
        {
            out[idx[k]].pareto = on;
        }
    }
    out
}

/// The sweep table.
pub fn sweep_table(points: &[SweepPoint]) -> comfy_table::Table {
    let mut t = table(&[
        "renderer",
        "setting",
        "scenes",
        "wet ms",
        "dry ms",
        "error (mae %)",
        "pixels > 1 (%)",
        "pareto",
    ]);
    for p in points {
        let f = |v: f64, d: usize| {
            if v.is_nan() {
                "-".to_string()
            } else {
                format!("{v:.d$}")
            }
        };
        t.add_row([
            p.plugin.clone(),
            match &p.same_as {
                Some(other) => format!("{} (renders as {other})", p.setting),
                None => p.setting.clone(),
            },
            if p.failed > 0 {
                format!("{} ({} not run)", p.scenes, p.failed)
            } else {
                p.scenes.to_string()
            },
            f(p.wet_ms, 3),
            f(p.dry_ms, 3),
            f(p.error_pct, 4),
            f(p.differing_pct, 2),
            if p.pareto { "*".into() } else { String::new() },
        ]);
    }
    t
}

/// One line per sweep setting that renders exactly as another of the same knob.
pub fn identical_settings(points: &[SweepPoint]) -> Vec<String> {
    points
        .iter()
        .filter_map(|p| {
            p.same_as.as_ref().map(|other| {
                format!(
                    "sweep: {} {} renders as {other} on this adapter (identical frames on {} scenes): one point",
                    p.plugin, p.setting, p.scenes
                )
            })
        })
        .collect()
}

/// Writes `accuracy_cost.csv` (one line per sweep job, then one per aggregated setting) and
/// `plots/accuracy_cost.svg`.
pub fn write_sweep(run_dir: &Path, rows: &[Row]) -> std::io::Result<()> {
    let points = sweep_points(rows);
    if points.is_empty() {
        return Ok(());
    }
    let mut w = csv::Writer::from_path(run_dir.join("accuracy_cost.csv"))?;
    w.write_record([
        "plugin",
        "setting",
        "scene",
        "status",
        "wet_median_ms",
        "dry_median_ms",
        "error_mae_pct",
        "differing_pct",
        "pareto",
    ])?;
    for r in rows.iter().filter(|r| r.label.suite == "sweep") {
        w.write_record([
            r.label.plugin.clone(),
            r.label.setting.clone().unwrap_or_default(),
            r.label.scene.clone(),
            r.status.clone(),
            r.wet
                .as_ref()
                .map(|e| format!("{:.4}", e.median / 1e6))
                .unwrap_or_default(),
            r.dry
                .as_ref()
                .map(|e| format!("{:.4}", e.median / 1e6))
                .unwrap_or_default(),
            r.accuracy
                .as_ref()
                .map(|a| format!("{:.5}", a.mae_fraction() * 100.0))
                .unwrap_or_default(),
            r.accuracy
                .as_ref()
                .map(|a| format!("{:.4}", a.differing_share * 100.0))
                .unwrap_or_default(),
            String::new(),
        ])?;
    }
    for p in &points {
        w.write_record([
            p.plugin.clone(),
            p.setting.clone(),
            "all".into(),
            format!("{} scenes, {} not run", p.scenes, p.failed),
            format!("{:.4}", p.wet_ms),
            format!("{:.4}", p.dry_ms),
            format!("{:.5}", p.error_pct),
            format!("{:.4}", p.differing_pct),
            p.pareto.to_string(),
        ])?;
    }
    w.flush()?;
    let mut series: BTreeMap<String, Vec<(f64, f64, bool, String)>> = BTreeMap::new();
    for p in points.iter().filter(|p| p.scenes > 0 && p.failed == 0) {
        series.entry(p.plugin.clone()).or_default().push((
            p.wet_ms,
            p.error_pct,
            p.pareto,
            p.setting.clone(),
        ));
    }
    for pts in series.values_mut() {
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    let series: Vec<_> = series.into_iter().collect();
    std::fs::create_dir_all(run_dir.join("plots"))?;
    crate::report::plot::accuracy_cost_chart(&run_dir.join("plots/accuracy_cost.svg"), &series)
        .map_err(std::io::Error::other)
}

/// The scaling points of the rows (ok scaling rows with a count and a time).
pub fn scaling_points(rows: &[Row]) -> Vec<ScalingPoint> {
    rows.iter()
        .filter(|r| r.label.suite == "scaling" && r.is_ok())
        .filter_map(|r| {
            Some(ScalingPoint {
                plugin: r.label.plugin.clone(),
                primitive: r.label.primitive.clone()?,
                n: r.label.primitives?,
                triangles: r.triangles?,
                median_ms: r.tessellate.as_ref()?.median / 1e6,
            })
        })
        .collect()
}

fn counter(r: &Row, name: &str) -> String {
    r.counters
        .get(name)
        .map(|v| v.to_string())
        .unwrap_or_default()
}

/// Writes `tessellation.csv`, `scaling.csv`, `tolerance.csv` and `fits.csv` for the
/// tessellation rows (nothing when there are none).
pub fn write_tessellation_csvs(run_dir: &Path, rows: &[Row]) -> std::io::Result<()> {
    let tess: Vec<&Row> = rows.iter().filter(|r| r.label.suite != "render").collect();
    if tess.is_empty() {
        return Ok(());
    }
    let opt = |v: Option<f64>| v.map(ms).unwrap_or_default();
    let est = |r: &Row| -> [String; 5] {
        let e = r.tessellate.as_ref();
        [
            opt(e.map(|e| e.median)),
            opt(e.map(|e| e.median_ci_low)),
            opt(e.map(|e| e.median_ci_high)),
            opt(e.map(|e| e.p95)),
            e.map(|e| e.n.to_string()).unwrap_or_default(),
        ]
    };
    let mut w = csv::Writer::from_path(run_dir.join("tessellation.csv"))?;
    w.write_record([
        "job",
        "plugin",
        "scene",
        "knobs",
        "status",
        "parse_ms",
        "lower_ms",
        "create_ms",
        "cold_ms",
        "median_ms",
        "ci_low_ms",
        "ci_high_ms",
        "p95_ms",
        "samples",
        "vertices",
        "triangles",
        "fill_triangles",
        "stroke_triangles",
        "skipped_strokes",
    ])?;
    for r in tess.iter().filter(|r| r.label.suite == "tessellate") {
        let knobs: Vec<String> = r
            .label
            .knobs
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        let mut rec = vec![
            r.label.job.0.to_string(),
            r.label.plugin.clone(),
            r.label.scene.clone(),
            knobs.join(" "),
            r.status.clone(),
            opt(r.parse_ns.map(|v| v as f64)),
            opt(r.lower_ns.map(|v| v as f64)),
            opt(r.create_ns.map(|v| v as f64)),
            opt(r.cold_ns.map(|v| v as f64)),
        ];
        rec.extend(est(r));
        rec.extend([
            r.vertices.map(|v| v.to_string()).unwrap_or_default(),
            r.triangles.map(|v| v.to_string()).unwrap_or_default(),
            counter(r, "fill_triangles"),
            counter(r, "stroke_triangles"),
            counter(r, "skipped_strokes"),
        ]);
        w.write_record(rec)?;
    }
    w.flush()?;
    let mut w = csv::Writer::from_path(run_dir.join("scaling.csv"))?;
    w.write_record([
        "job",
        "plugin",
        "primitive",
        "primitives",
        "status",
        "parse_ms",
        "lower_ms",
        "median_ms",
        "ci_low_ms",
        "ci_high_ms",
        "p95_ms",
        "samples",
        "vertices",
        "triangles",
    ])?;
    for r in tess.iter().filter(|r| r.label.suite == "scaling") {
        let mut rec = vec![
            r.label.job.0.to_string(),
            r.label.plugin.clone(),
            r.label.primitive.clone().unwrap_or_default(),
            r.label
                .primitives
                .map(|n| n.to_string())
                .unwrap_or_default(),
            r.status.clone(),
            opt(r.parse_ns.map(|v| v as f64)),
            opt(r.lower_ns.map(|v| v as f64)),
        ];
        rec.extend(est(r));
        rec.extend([
            r.vertices.map(|v| v.to_string()).unwrap_or_default(),
            r.triangles.map(|v| v.to_string()).unwrap_or_default(),
        ]);
        w.write_record(rec)?;
    }
    w.flush()?;
    let mut w = csv::Writer::from_path(run_dir.join("tolerance.csv"))?;
    w.write_record([
        "job",
        "plugin",
        "primitive",
        "tolerance",
        "status",
        "median_ms",
        "ci_low_ms",
        "ci_high_ms",
        "p95_ms",
        "samples",
        "vertices",
        "triangles",
        "error",
    ])?;
    for r in tess.iter().filter(|r| r.label.suite == "tolerance") {
        let mut rec = vec![
            r.label.job.0.to_string(),
            r.label.plugin.clone(),
            r.label.primitive.clone().unwrap_or_default(),
            r.label.knobs.get("tolerance").cloned().unwrap_or_default(),
            r.status.clone(),
        ];
        rec.extend(est(r));
        rec.extend([
            r.vertices.map(|v| v.to_string()).unwrap_or_default(),
            r.triangles.map(|v| v.to_string()).unwrap_or_default(),
            r.error.map(|e| format!("{e:.7}")).unwrap_or_default(),
        ]);
        w.write_record(rec)?;
    }
    w.flush()?;
    let mut w = csv::Writer::from_path(run_dir.join("fits.csv"))?;
    w.write_record([
        "plugin",
        "primitive",
        "series",
        "x",
        "points",
        "slope_us",
        "slope_ci_us",
        "intercept_ms",
        "intercept_ci_ms",
        "r2",
    ])?;
    for f in scaling_fits(&scaling_points(rows)) {
        w.write_record([
            f.plugin,
            f.primitive,
            f.series,
            f.x,
            f.fit.n.to_string(),
            format!("{:.6}", f.fit.slope * 1e3),
            format!("{:.6}", f.fit.slope_ci * 1e3),
            format!("{:.6}", f.fit.intercept),
            format!("{:.6}", f.fit.intercept_ci),
            format!("{:.6}", f.fit.r2),
        ])?;
    }
    w.flush()
}

/// A scene's line of `profile.csv`.
pub struct ProfileLine<'a> {
    /// Scene name.
    pub scene: &'a str,
    /// Its profile, if it loaded.
    pub profile: Option<Profile>,
    /// Its features.
    pub features: Vec<String>,
}

/// Writes `profile.csv`: paths, verbs by type, points and features of every scene.
pub fn write_profile_csv(path: &Path, lines: &[ProfileLine<'_>]) -> std::io::Result<()> {
    let mut w = csv::Writer::from_path(path)?;
    w.write_record([
        "scene", "paths", "draws", "M", "L", "Q", "C", "Z", "points", "features",
    ])?;
    for l in lines {
        let p = l.profile.as_ref();
        let f = |g: fn(&Profile) -> usize| p.map(|p| g(p).to_string()).unwrap_or_default();
        w.write_record([
            l.scene.to_string(),
            f(|p| p.paths),
            f(|p| p.draws),
            f(|p| p.move_to),
            f(|p| p.line_to),
            f(|p| p.quad_to),
            f(|p| p.cubic_to),
            f(|p| p.close),
            f(|p| p.points),
            l.features.join(" "),
        ])?;
    }
    w.flush()
}

impl Reporter for FileReporter {
    fn event(&mut self, event: &Event<'_>) {
        match event {
            Event::JobFinished { row } => {
                let r = self.write_row(row);
                self.note(r);
            }
            Event::Monitored { row, samples } => {
                let r = self.write_monitor(row, samples);
                self.note(r);
            }
            Event::RunFinished { rows, .. } => {
                let r = write_summary_csv(&self.run_dir.join("summary.csv"), rows);
                self.note(r);
                let r = write_worst_diffs(&self.run_dir, rows, 3);
                self.note(r);
                let r = write_sweep(&self.run_dir, rows);
                self.note(r);
                let r = write_tessellation_csvs(&self.run_dir, rows);
                self.note(r);
            }
            _ => {}
        }
    }
}

/// Progress on the terminal (only when stderr is a terminal) and the summary table.
pub struct TerminalReporter {
    bar: indicatif::ProgressBar,
    tables: bool,
    /// With `--monitor-table`: the scene whose per-second CPU split is tabled, and the `sys`
    /// samples of each renderer's render job on it.
    cpu_table: Option<(
        String,
        BTreeMap<String, Vec<crate::run::monitor::MonitorSample>>,
    )>,
}

impl TerminalReporter {
    /// A reporter that draws progress only on a terminal.
    pub fn new() -> TerminalReporter {
        let bar = if std::io::stderr().is_terminal() {
            let bar = indicatif::ProgressBar::new(0);
            bar.set_style(
                indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} {elapsed} {msg}")
                    .expect("valid template"),
            );
            bar
        } else {
            indicatif::ProgressBar::hidden()
        };
        TerminalReporter {
            bar,
            tables: true,
            cpu_table: None,
        }
    }

    /// Also prints the thesis-style table: the system's CPU split, second by second, while each
    /// renderer renders `scene`.
    pub fn with_cpu_table(mut self, scene: String) -> TerminalReporter {
        self.cpu_table = Some((scene, BTreeMap::new()));
        self
    }

    /// Progress and status counts, without the per-job tables (for runs of a thousand jobs).
    pub fn quiet_summary() -> TerminalReporter {
        TerminalReporter {
            tables: false,
            ..TerminalReporter::new()
        }
    }
}

impl Default for TerminalReporter {
    fn default() -> Self {
        TerminalReporter::new()
    }
}

/// The summary table: one line per job.
/// One result table: a short title, the caption the terminal prints above it (empty for the
/// render summary), and the table.
pub struct ResultTable {
    /// Short title (`Render suite`, `What accuracy costs`, ...).
    pub title: &'static str,
    /// What the table shows.
    pub caption: String,
    /// The table.
    pub table: comfy_table::Table,
}

/// The result tables of a run's rows, in the order the terminal prints them and
/// `report.html` shows them.
pub fn result_tables(rows: &[Row]) -> Vec<ResultTable> {
    let mut out = Vec::new();
    let mut add = |title, caption: &str, table| {
        out.push(ResultTable {
            title,
            caption: caption.to_string(),
            table,
        })
    };
    let render: Vec<Row> = rows
        .iter()
        .filter(|r| r.label.suite == "render")
        .cloned()
        .collect();
    if !render.is_empty() {
        add("Render suite", "", summary_table(&render));
    }
    let has = |suite: &str| rows.iter().any(|r| r.label.suite == suite);
    if has("sweep") {
        add("What accuracy costs", "what accuracy costs: each knob setting (others at defaults), means over the scenes; * = Pareto front (nothing both faster and more accurate)", sweep_table(&sweep_points(rows)));
    }
    if has("tessellate") {
        add(
            "Tessellation",
            "tessellation (parse and lowering are timed apart, see tessellation.csv)",
            tessellation_table(rows),
        );
    }
    if has("scaling") {
        add(
            "Scaling",
            "scaling: tessellation time against primitive count (lines fitted to the median times)",
            fits_table(rows),
        );
    }
    if has("tolerance") {
        add("Tolerance sweep", "tolerance sweep: what accuracy costs (error = largest distance between a fill's mesh outline and its true outline, path units)", tolerance_table(rows));
    }
    out
}

/// The render summary: one line per (renderer, scene).
pub fn summary_table(rows: &[Row]) -> comfy_table::Table {
    let mut t = comfy_table::Table::new();
    t.load_preset(comfy_table::presets::UTF8_FULL_CONDENSED);
    t.set_header([
        "plugin",
        "scene",
        "status",
        "init ms",
        "cold ms",
        "dry ms",
        "wet ms (95% CI)",
        "samples",
        "p95/med",
        "readback ms",
        "error vs ref",
    ]);
    let f = |v: Option<f64>| v.map(ms).unwrap_or_else(|| "-".into());
    for r in rows {
        let samples = match (&r.wet, &r.sampling) {
            (Some(e), Some(s)) if s.wet.starts_with("capped") => format!("{} capped", e.n),
            (Some(e), _) => e.n.to_string(),
            _ => "-".into(),
        };
        let wet = r.wet.as_ref().map(|e| {
            format!(
                "{} ({}..{})",
                ms(e.median),
                ms(e.median_ci_low),
                ms(e.median_ci_high)
            )
        });
        let stability = r
            .wet
            .as_ref()
            .filter(|e| e.median > 0.0)
            .map(|e| format!("{:.2}", e.p95 / e.median));
        let mut status = status_cell(r);
        if status.chars().count() > 60 {
            status = status.chars().take(57).collect::<String>() + "...";
        }
        t.add_row([
            r.label.plugin.clone(),
            r.label.scene.clone(),
            status,
            f(r.init_ns.map(|v| v as f64)),
            f(r.cold_ns().map(|v| v as f64)),
            f(r.dry.as_ref().map(|e| e.median)),
            wet.unwrap_or_else(|| "-".into()),
            samples,
            stability.unwrap_or_else(|| "-".into()),
            f(r.readback.as_ref().map(|e| e.median)),
            r.accuracy
                .as_ref()
                .map(|a| {
                    format!(
                        "{:.3}% mae, {:.1}% px",
                        a.mae_fraction() * 100.0,
                        a.differing_share * 100.0
                    )
                })
                .unwrap_or_else(|| "-".into()),
        ]);
    }
    t
}

/// A row's status as tables show it: `ok`, and what qualifies its numbers (`ok · noisy`,
/// `ok · wrong image`).
pub fn status_cell(r: &Row) -> String {
    let mut s = r.status.clone();
    if r.wrong_image().is_some() {
        s += " · wrong image";
    }
    if r.noisy.is_some() {
        s += " · noisy";
    }
    s
}

/// One line per row whose numbers are qualified: measured under interference, or timing a
/// wrong picture.
pub fn qualified_lines(rows: &[Row]) -> Vec<String> {
    let mut out = Vec::new();
    for r in rows {
        if let Some(why) = &r.noisy {
            out.push(format!(
                "noisy: {} / {}: {why}",
                r.label.plugin, r.label.scene
            ));
        }
        if let Some(why) = r.wrong_image() {
            out.push(format!(
                "wrong image: {} / {}: {why} (its timings time a wrong picture; `compare` does not judge them)",
                r.label.plugin, r.label.scene
            ));
        }
    }
    out
}

/// An empty table in the house preset with `header`.
pub fn table(header: &[&str]) -> comfy_table::Table {
    let mut t = comfy_table::Table::new();
    t.load_preset(comfy_table::presets::UTF8_FULL_CONDENSED);
    t.set_header(header.iter().copied());
    t
}

fn short(status: &str) -> String {
    if status.chars().count() > 60 {
        status.chars().take(57).collect::<String>() + "..."
    } else {
        status.to_string()
    }
}

/// The tessellation table: one line per (tessellator, scene) of the `tessellate` suite.
pub fn tessellation_table(rows: &[Row]) -> comfy_table::Table {
    let mut t = table(&[
        "tessellator",
        "scene",
        "status",
        "triangles",
        "vertices",
        "cold ms",
        "ms (95% CI)",
        "skipped strokes",
    ]);
    for r in rows.iter().filter(|r| r.label.suite == "tessellate") {
        let e = r.tessellate.as_ref();
        t.add_row([
            r.label.plugin.clone(),
            r.label.scene.clone(),
            short(&r.status),
            r.triangles
                .map(|v| v.to_string())
                .unwrap_or_else(|| "-".into()),
            r.vertices
                .map(|v| v.to_string())
                .unwrap_or_else(|| "-".into()),
            r.cold_ns
                .map(|v| ms(v as f64))
                .unwrap_or_else(|| "-".into()),
            e.map(|e| {
                format!(
                    "{} ({}..{})",
                    ms(e.median),
                    ms(e.median_ci_low),
                    ms(e.median_ci_high)
                )
            })
            .unwrap_or_else(|| "-".into()),
            counter(r, "skipped_strokes"),
        ]);
    }
    t
}

/// The fits of the scaling suite (time against primitive count), beside the thesis' figures.
pub fn fits_table(rows: &[Row]) -> comfy_table::Table {
    let mut t = table(&[
        "tessellator",
        "primitive",
        "series",
        "slope us/prim (95% CI)",
        "intercept ms (95% CI)",
        "r2",
        "us/triangle",
        "thesis (lyon)",
    ]);
    let fits = scaling_fits(&scaling_points(rows));
    for f in fits
        .iter()
        .filter(|f| f.x == "primitives" && f.series != "all")
    {
        // The thesis measured its own generator's shrinking grid: compared on those terms only.
        let thesis = match f.primitive.strip_prefix("thesis-") {
            Some(kind) => THESIS_FITS
                .iter()
                .find(|(p, ..)| *p == kind)
                .map(|(_, s, i, r2)| format!("{:.3} us, {i:+.4} ms, r2 {r2}", s * 1e3))
                .unwrap_or_else(|| "-".into()),
            None => "other generator".into(),
        };
        let per_triangle = fits
            .iter()
            .find(|g| g.x == "triangles" && g.plugin == f.plugin && g.primitive == f.primitive)
            .map(|g| format!("{:.4}", g.fit.slope * 1e3))
            .unwrap_or_else(|| "-".into());
        t.add_row([
            f.plugin.clone(),
            f.primitive.clone(),
            f.series.clone(),
            format!("{:.4} ± {:.4}", f.fit.slope * 1e3, f.fit.slope_ci * 1e3),
            format!("{:+.4} ± {:.4}", f.fit.intercept, f.fit.intercept_ci),
            format!("{:.4}", f.fit.r2),
            per_triangle,
            thesis,
        ]);
    }
    t
}

/// The tolerance sweep: triangles, time and measured error per tolerance.
pub fn tolerance_table(rows: &[Row]) -> comfy_table::Table {
    let mut t = table(&[
        "tessellator",
        "primitive",
        "tolerance",
        "triangles",
        "ms (95% CI)",
        "max error",
        "status",
    ]);
    for r in rows.iter().filter(|r| r.label.suite == "tolerance") {
        let e = r.tessellate.as_ref();
        t.add_row([
            r.label.plugin.clone(),
            r.label.primitive.clone().unwrap_or_default(),
            r.label.knobs.get("tolerance").cloned().unwrap_or_default(),
            r.triangles
                .map(|v| v.to_string())
                .unwrap_or_else(|| "-".into()),
            e.map(|e| {
                format!(
                    "{} ({}..{})",
                    ms(e.median),
                    ms(e.median_ci_low),
                    ms(e.median_ci_high)
                )
            })
            .unwrap_or_else(|| "-".into()),
            r.error
                .map(|v| format!("{v:.5}"))
                .unwrap_or_else(|| "-".into()),
            short(&r.status),
        ]);
    }
    t
}

/// The per-second CPU split table.
pub fn cpu_split_table(
    by: &BTreeMap<String, Vec<crate::run::monitor::MonitorSample>>,
) -> comfy_table::Table {
    let channels = ["user", "nice", "system", "idle", "iowait", "irq", "softirq"];
    let mut header = vec!["renderer", "second"];
    header.extend(channels);
    let mut t = table(&header);
    for (plugin, samples) in by {
        for s in samples {
            let mut row = vec![plugin.clone(), format!("{:.0}", s.due_ms / 1000.0)];
            for c in channels {
                row.push(
                    s.values
                        .iter()
                        .find(|v| v.0 == c)
                        .map(|v| format!("{:.1}", v.1))
                        .unwrap_or_else(|| "-".into()),
                );
            }
            t.add_row(row);
        }
    }
    t
}

/// Per plugin: mean CPU and peak resident memory of its workers, and missed monitor
/// deadlines (printed only when monitors ran).
pub fn monitor_lines(rows: &[Row]) {
    let mut by: BTreeMap<&str, Vec<&crate::run::monitor::MonitorSummary>> = BTreeMap::new();
    for r in rows {
        if let Some(m) = &r.monitor {
            by.entry(&r.label.plugin).or_default().push(m);
        }
    }
    for (plugin, ms) in by {
        let cpu: Vec<f64> = ms.iter().filter_map(|m| m.cpu_mean_pct).collect();
        let rss = ms.iter().filter_map(|m| m.rss_peak_bytes).max();
        let (samples, missed): (usize, usize) = ms
            .iter()
            .fold((0, 0), |a, m| (a.0 + m.samples, a.1 + m.missed_deadlines));
        let mut line = format!("{plugin}: monitors took {samples} samples");
        if !cpu.is_empty() {
            line += &format!(
                ", mean CPU {:.1}% of a core",
                cpu.iter().sum::<f64>() / cpu.len() as f64
            );
        }
        if let Some(b) = rss {
            line += &format!(", peak RSS {:.1} MB", b as f64 / 1048576.0);
        }
        let gpu: Vec<f64> = ms.iter().filter_map(|m| m.gpu_util_mean_pct).collect();
        if !gpu.is_empty() {
            line += &format!(
                ", mean GPU use {:.1}%",
                gpu.iter().sum::<f64>() / gpu.len() as f64
            );
        }
        if let Some(b) = ms.iter().filter_map(|m| m.gpu_mem_peak_bytes).max() {
            line += &format!(", peak GPU memory {:.1} MB", b as f64 / 1048576.0);
        }
        println!("{line}");
        if missed > 0 {
            eprintln!("host: warning: monitors of `{plugin}` missed {missed} deadlines (sampled late by more than one period)");
        }
    }
}

/// Status counts per plugin: `resvg: 7 ok, 1 error`.
pub fn status_counts(rows: &[Row]) -> Vec<String> {
    let mut by_plugin: BTreeMap<&str, BTreeMap<&str, usize>> = BTreeMap::new();
    for r in rows {
        *by_plugin
            .entry(&r.label.plugin)
            .or_default()
            .entry(&r.status_kind)
            .or_default() += 1;
    }
    by_plugin
        .into_iter()
        .map(|(p, counts)| {
            let parts: Vec<String> = counts
                .into_iter()
                .map(|(k, n)| format!("{n} {k}"))
                .collect();
            format!("{p}: {}", parts.join(", "))
        })
        .collect()
}

impl Reporter for TerminalReporter {
    fn event(&mut self, event: &Event<'_>) {
        match event {
            Event::RunStarted { jobs, .. } => self.bar.set_length(*jobs as u64),
            Event::JobStarted { title, .. } => self.bar.set_message(title.clone()),
            Event::JobFinished { .. } => self.bar.inc(1),
            Event::Monitored { row, samples } => {
                if let Some((scene, by)) = &mut self.cpu_table {
                    if &row.label.scene == scene && row.label.suite == "render" {
                        by.entry(row.label.plugin.clone())
                            .or_default()
                            .extend(samples.iter().filter(|s| s.monitor == "sys").cloned());
                    }
                }
            }
            Event::MonitorStopped { message } | Event::Warned { message } => {
                self.bar.suspend(|| eprintln!("host: {message}"));
            }
            Event::WorkerLost { plugin, reason } => {
                self.bar
                    .suspend(|| eprintln!("host: worker of `{plugin}` lost: {reason}; restarting"));
            }
            Event::RunFinished { rows, interrupted } => {
                self.bar.finish_and_clear();
                if !self.tables {
                    for line in status_counts(rows) {
                        println!("{line}");
                    }
                    return;
                }
                for t in result_tables(rows) {
                    if !t.caption.is_empty() {
                        println!("{}", t.caption);
                    }
                    println!("{}", t.table);
                }
                for line in status_counts(rows) {
                    println!("{line}");
                }
                for line in qualified_lines(rows) {
                    println!("{line}");
                }
                for line in identical_settings(&sweep_points(rows)) {
                    println!("{line}");
                }
                monitor_lines(rows);
                if let Some((scene, by)) = &self.cpu_table {
                    println!("CPU split per second while rendering {scene} (% of all cores, from /proc/stat)");
                    println!("{}", cpu_split_table(by));
                }
                if *interrupted {
                    println!("interrupted: {} jobs finished", rows.len());
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analyze::{estimate, image::ImageDiff};
    use crate::measure::{JobLabel, Status};
    use crate::run::protocol::JobId;

    fn row(setting: &str, scene: &str, ok: bool, wet_ms: f64, mae: f64) -> Row {
        let label = JobLabel {
            job: JobId(0),
            plugin: "gpu".into(),
            plugin_version: "1".into(),
            plugin_path: Default::default(),
            scene: scene.into(),
            scene_path: Default::default(),
            knobs: Default::default(),
            width: 8,
            height: 8,
            suite: "sweep".into(),
            primitive: None,
            primitives: None,
            setting: Some(setting.into()),
        };
        let status = if ok {
            Status::Ok
        } else {
            Status::Unsupported(vec!["mask".into()])
        };
        let mut r = Row::failed(label, &status, None);
        if ok {
            r.wet = estimate(&[wet_ms * 1e6]);
            r.accuracy = Some(ImageDiff {
                pixels: 64,
                mae,
                psnr: 40.0,
                max_channel: 3,
                differing: 1,
                differing_share: 1.0 / 64.0,
                threshold: 1,
                large: 0,
            });
        }
        r
    }

    #[test]
    fn regression_a_perfect_image_row_reads_back_and_the_file_is_kept() {
        // A frame identical to its reference has an infinite PSNR, written as JSON `null`; it
        // used to fail to parse, and `read_rows` then cut that row and every later one off
        // the file.
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("measurements.jsonl");
        let mut perfect = row("a", "perfect.svg", true, 1.0, 0.0);
        perfect.accuracy.as_mut().unwrap().psnr = f64::INFINITY;
        let later = row("a", "later.svg", true, 2.0, 1.0);
        let text = format!(
            "{}\n{}\n",
            serde_json::to_string(&perfect).unwrap(),
            serde_json::to_string(&later).unwrap()
        );
        std::fs::write(&path, format!("{text}{{\"torn")).unwrap();
        let rows = read_rows(&path).unwrap();
        assert_eq!(rows.len(), 2);
        assert!(rows[0].accuracy.as_ref().unwrap().psnr.is_infinite());
        // Only the torn tail is cut.
        assert_eq!(std::fs::read_to_string(&path).unwrap(), text);
        // A complete line that is not a row is an error, and nothing is cut.
        let bad = format!("{text}not a row\n");
        std::fs::write(&path, &bad).unwrap();
        let e = read_rows(&path).unwrap_err();
        assert!(e.to_string().contains("line 3"), "{e}");
        assert_eq!(std::fs::read_to_string(&path).unwrap(), bad);
    }

    #[test]
    fn regression_sweep_front_ignores_scenes_no_setting_can_run() {
        // `masked.svg` needs a feature the renderer lacks at every setting; it used to keep
        // every setting off the Pareto front.
        let rows = vec![
            row("msaa=1", "a.svg", true, 1.0, 2.0),
            row("msaa=1", "masked.svg", false, 0.0, 0.0),
            row("msaa=4", "a.svg", true, 2.0, 1.0),
            row("msaa=4", "masked.svg", false, 0.0, 0.0),
            row("msaa=8", "a.svg", false, 0.0, 0.0),
            row("msaa=8", "masked.svg", false, 0.0, 0.0),
        ];
        let pts = sweep_points(&rows);
        let get = |s: &str| pts.iter().find(|p| p.setting == s).unwrap();
        assert!(get("msaa=1").pareto && get("msaa=4").pareto);
        assert_eq!(get("msaa=1").failed, 0);
        assert_eq!((get("msaa=8").failed, get("msaa=8").pareto), (1, false));
    }
}
