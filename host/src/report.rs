//! Reporting: the results folder (`run.json`, `measurements.jsonl`, `frames.csv`,
//! `summary.csv`) and the terminal (progress while running, a summary table at the end).
//!
//! Reporters read events and rows; they never reach back into the runner or the worker.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, IsTerminal, Write};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::analyze::fit::{scaling_fits, ScalingPoint, THESIS_FITS};
use crate::event::{Event, Reporter};
use crate::machine::MachineInfo;
use crate::measure::Row;
use crate::scene::Profile;

/// Writes straight-alpha RGBA8 as a PNG file.
pub fn write_rgba_png(path: &Path, width: u32, height: u32, rgba: &[u8]) -> std::io::Result<()> {
    let file = BufWriter::new(File::create(path)?);
    let mut enc = png::Encoder::new(file, width, height);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    let mut w = enc.write_header().map_err(std::io::Error::other)?;
    w.write_image_data(rgba).map_err(std::io::Error::other)?;
    w.finish().map_err(std::io::Error::other)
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
}

impl RunInfo {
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

    fn note(&mut self, r: std::io::Result<()>) {
        if let Err(e) = r {
            self.error.get_or_insert_with(|| e.to_string());
        }
    }
}

/// The complete rows of a `measurements.jsonl`. A torn last line (the host was killed while
/// writing it) is cut off the file, so that appending continues from a clean end.
pub fn read_rows(path: &Path) -> std::io::Result<Vec<Row>> {
    let data = match std::fs::read(path) {
        Ok(d) => d,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(vec![]),
        Err(e) => return Err(e),
    };
    let mut rows = Vec::new();
    let mut good_end = 0;
    let mut start = 0;
    while let Some(nl) = data[start..].iter().position(|&b| b == b'\n') {
        let line = &data[start..start + nl];
        match serde_json::from_slice::<Row>(line) {
            Ok(row) => rows.push(row),
            Err(_) => break,
        }
        start += nl + 1;
        good_end = start;
    }
    if good_end < data.len() {
        File::options()
            .write(true)
            .open(path)?
            .set_len(good_end as u64)?;
    }
    Ok(rows)
}

/// Milliseconds from nanoseconds, for tables.
fn ms(ns: f64) -> String {
    format!("{:.3}", ns / 1e6)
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
        "suite",
        "tess_median_ms",
        "tess_ci_low_ms",
        "tess_ci_high_ms",
        "triangles",
        "vertices",
        "error",
        "counters",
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
            r.label.suite.clone(),
            opt(r.tessellate.as_ref().map(|e| e.median)),
            opt(r.tessellate.as_ref().map(|e| e.median_ci_low)),
            opt(r.tessellate.as_ref().map(|e| e.median_ci_high)),
            r.triangles.map(|v| v.to_string()).unwrap_or_default(),
            r.vertices.map(|v| v.to_string()).unwrap_or_default(),
            r.error.map(|v| format!("{v:.6}")).unwrap_or_default(),
            counters.join(" "),
        ])?;
    }
    w.flush()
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
            Event::RunFinished { rows, .. } => {
                let r = write_summary_csv(&self.run_dir.join("summary.csv"), rows);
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
        TerminalReporter { bar }
    }
}

impl Default for TerminalReporter {
    fn default() -> Self {
        TerminalReporter::new()
    }
}

/// The summary table: one line per job.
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
        "p95/med",
        "readback ms",
    ]);
    let f = |v: Option<f64>| v.map(ms).unwrap_or_else(|| "-".into());
    for r in rows {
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
        let mut status = r.status.clone();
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
            stability.unwrap_or_else(|| "-".into()),
            f(r.readback.as_ref().map(|e| e.median)),
        ]);
    }
    t
}

fn table(header: &[&str]) -> comfy_table::Table {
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
        "thesis (lyon)",
    ]);
    for f in scaling_fits(&scaling_points(rows))
        .iter()
        .filter(|f| f.x == "primitives" && f.series != "all")
    {
        let thesis = THESIS_FITS
            .iter()
            .find(|(p, ..)| *p == f.primitive)
            .map(|(_, s, i, r2)| format!("{:.3} us, {i:+.4} ms, r2 {r2}", s * 1e3))
            .unwrap_or_else(|| "-".into());
        t.add_row([
            f.plugin.clone(),
            f.primitive.clone(),
            f.series.clone(),
            format!("{:.4} ± {:.4}", f.fit.slope * 1e3, f.fit.slope_ci * 1e3),
            format!("{:+.4} ± {:.4}", f.fit.intercept, f.fit.intercept_ci),
            format!("{:.4}", f.fit.r2),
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
            Event::WorkerLost { plugin, reason } => {
                self.bar
                    .suspend(|| eprintln!("host: worker of `{plugin}` lost: {reason}; restarting"));
            }
            Event::RunFinished { rows, interrupted } => {
                self.bar.finish_and_clear();
                let render: Vec<Row> = rows
                    .iter()
                    .filter(|r| r.label.suite == "render")
                    .cloned()
                    .collect();
                if !render.is_empty() {
                    println!("{}", summary_table(&render));
                }
                if rows.iter().any(|r| r.label.suite == "tessellate") {
                    println!(
                        "tessellation (parse and lowering are timed apart, see tessellation.csv)"
                    );
                    println!("{}", tessellation_table(rows));
                }
                if rows.iter().any(|r| r.label.suite == "scaling") {
                    println!("scaling: tessellation time against primitive count (lines fitted to the median times)");
                    println!("{}", fits_table(rows));
                }
                if rows.iter().any(|r| r.label.suite == "tolerance") {
                    println!("tolerance sweep: what accuracy costs (error = largest distance between a fill's mesh outline and its true outline, path units)");
                    println!("{}", tolerance_table(rows));
                }
                for line in status_counts(rows) {
                    println!("{line}");
                }
                if *interrupted {
                    println!("interrupted: {} jobs finished", rows.len());
                }
            }
        }
    }
}
