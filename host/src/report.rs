//! Reporting: the results folder (`run.json`, `measurements.jsonl`, `frames.csv`,
//! `summary.csv`) and the terminal (progress while running, a summary table at the end).
//!
//! Reporters read events and rows; they never reach back into the runner or the worker.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, IsTerminal, Write};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::event::{Event, Reporter};
use crate::machine::MachineInfo;
use crate::measure::Row;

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
    /// Renderer name.
    pub name: String,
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
            counters.join(" "),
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
                println!("{}", summary_table(rows));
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
