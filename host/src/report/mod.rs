//! Reporting: the run folder (`run.json`'s schema, reading `measurements.jsonl` back, a new
//! folder's name); the file reporter, the CSVs, the sweep, the terminal, `report.html`, plots
//! and `host compare` are its submodules.
//!
//! Reporters read events and rows; they never reach back into the runner or the worker.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};

use crate::machine::MachineInfo;

pub mod files;
pub mod csvfiles;
pub mod sweep;
pub mod terminal;

pub mod html;

pub mod plot;
pub mod charts;
pub mod tesscharts;
pub mod suitecharts;
pub mod table;
pub mod summary;

pub mod compare;
pub mod comparefiles;

use std::fs::File;
use std::io::{BufWriter, Write};

use crate::measure::Row;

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
    /// The version of this file's shape ([`SCHEMA_VERSION`]; 0 in runs from before it was
    /// written).
    #[serde(default)]
    pub schema_version: u32,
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
    pub host_cost: Option<crate::report::HostCost>,
    /// The plan this run is (a shard of): absent in runs from before partitions.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plan: Option<PlanRecord>,
    /// The runs `host merge` put together, when this one is a merge.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub merged: Vec<MergedRun>,
}

/// The plan of a run and its part of it.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct PlanRecord {
    /// Plugins and versions, scenes and their contents, options and job keys, hashed.
    pub fingerprint: String,
    /// Jobs in the whole plan.
    pub jobs: usize,
    /// `1/1` for a whole run, else the shard (`hash:2/3`), or `merged`.
    pub partition: String,
    /// Jobs in this shard.
    pub shard_jobs: usize,
}

/// One input of a merge.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct MergedRun {
    /// The run folder.
    pub dir: PathBuf,
    /// Its machine's name.
    pub machine: String,
    /// Its shard.
    pub partition: String,
    /// Its rows.
    pub rows: usize,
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

/// The complete rows of a `measurements.jsonl`, the last line of each job in the place of its
/// first (a job measured again has two). A torn last line (the host was killed while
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
    Ok(last_per_job(rows))
}

/// A later line for a job replaces an earlier one (a job measured again,
/// `--remeasure-noisy`, `--sittings`), in the earlier one's place. The same job is the same
/// number, plugin, scene, suite and knobs from the same machine (a merged run holds every
/// machine's job 0).
fn last_per_job(rows: Vec<Row>) -> Vec<Row> {
    let same_job = |r: &Row| {
        let l = &r.label;
        format!(
            "{} | {} | {} | {} | {:?} | {:?}",
            l.job,
            l.plugin,
            l.scene,
            l.suite,
            l.knobs,
            r.origin.as_ref().map(|o| &o.machine)
        )
    };
    let mut last = std::collections::HashMap::new();
    for (i, r) in rows.iter().enumerate() {
        last.insert(same_job(r), i);
    }
    if last.len() == rows.len() {
        return rows;
    }
    let mut rows: Vec<Option<Row>> = rows.into_iter().map(Some).collect();
    let mut out = Vec::with_capacity(last.len());
    for i in 0..rows.len() {
        let Some(job) = rows[i].as_ref().map(same_job) else {
            continue;
        };
        if let Some(j) = last.remove(&job) {
            out.push(rows[j].take().expect("each job's last row is taken once"));
        }
    }
    out
}

/// The version of every JSON document the host writes (`run.json`, `--json` output): raised
/// when a field is renamed or removed or changes meaning; adding a field does not raise it.
pub const SCHEMA_VERSION: u32 = 1;

/// Checks a `--name` for a run folder: a plain folder name, not `latest` (the link to the
/// newest run).
pub fn parse_run_name(s: &str) -> std::result::Result<String, String> {
    let ok = !s.is_empty()
        && s.len() <= 100
        && !s.starts_with('.')
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.' | '+'));
    if !ok {
        return Err(format!(
            "`{s}` is not a run name (letters, digits, `-`, `_`, `.`, `+`; not starting with `.`)"
        ));
    }
    if s == LATEST {
        return Err("`latest` is the link to the newest run; pick another name".into());
    }
    Ok(s.to_string())
}

/// The link in each results folder to its newest run.
pub const LATEST: &str = "latest";

/// A fresh results folder: `<out>/<name>` with `--name`, else `<out>/<UTC timestamp>[-N]`;
/// `<out>/latest` then points at it.
pub fn create_run_dir(out: &Path, name: Option<&str>) -> Result<(String, PathBuf)> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let made = |id: String| -> std::io::Result<(String, PathBuf)> {
        let dir = out.join(&id);
        std::fs::create_dir(&dir)?;
        Ok((id, dir))
    };
    let (id, dir) = match name {
        Some(name) => made(name.to_string()).map_err(|e| {
            if e.kind() == std::io::ErrorKind::AlreadyExists {
                anyhow::anyhow!(
                    "{} exists: pick another --name, or finish it with --resume",
                    out.join(name).display()
                )
            } else {
                anyhow::Error::new(e).context(format!("cannot create {}", out.join(name).display()))
            }
        })?,
        None => {
            let stamp = chrono::Utc::now().format("%Y%m%d-%H%M%S").to_string();
            let mut found = None;
            for n in 0..1000 {
                let id = if n == 0 {
                    stamp.clone()
                } else {
                    format!("{stamp}-{n}")
                };
                match made(id) {
                    Ok(x) => {
                        found = Some(x);
                        break;
                    }
                    Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                    Err(e) => {
                        return Err(e).with_context(|| {
                            format!("cannot create a run folder in {}", out.display())
                        })
                    }
                }
            }
            found.with_context(|| {
                format!("cannot find a free run folder name in {}", out.display())
            })?
        }
    };
    point_latest(out, &id);
    Ok((id, dir))
}

/// Points `<out>/latest` at the run folder `id` (relative, replaced atomically). A folder
/// that cannot hold links keeps its runs, without the link.
pub fn point_latest(out: &Path, id: &str) {
    let tmp = out.join(format!(".{LATEST}.{}", std::process::id()));
    let _ = std::fs::remove_file(&tmp);
    if std::os::unix::fs::symlink(id, &tmp).is_ok()
        && std::fs::rename(&tmp, out.join(LATEST)).is_err()
    {
        let _ = std::fs::remove_file(&tmp);
    }
}

/// A run folder named on the command line: a path to a folder with a `run.json`, or the name
/// of a run in `results` (`latest`, a `--name`, a timestamp).
pub fn resolve_run(arg: &Path, results: &Path) -> Result<PathBuf> {
    if arg.join("run.json").is_file() {
        return Ok(arg.to_path_buf());
    }
    let named = results.join(arg);
    if arg.components().count() == 1 && named.join("run.json").is_file() {
        // `latest` names the run it points at.
        return Ok(match std::fs::read_link(&named) {
            Ok(target) if target.is_relative() => results.join(target),
            _ => named,
        });
    }
    if arg.is_dir() {
        bail!("{} is not a run folder (it has no run.json)", arg.display());
    }
    bail!(
        "no run folder {} (nor a run named so in {})",
        arg.display(),
        results.display()
    )
}

/// The host's own cost, measured beside a run's results.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HostCost {
    /// The null plugin's wet frame (ns): an ABI call (frames are timed in batches, so the
    /// clock reads are divided out).
    pub null_frame_ns: f64,
    /// One null-plugin job through a worker already started (ms): request, scene, reply,
    /// the row's checks.
    pub job_round_trip_ms: f64,
    /// resvg's wet-frame median through a worker over the same in this process, on
    /// `scene`, median of 3 alternating rounds (`None` without resvg or the scene).
    pub resvg_worker_ratio: Option<f64>,
    /// The scene of that ratio.
    pub scene: Option<String>,
}

#[cfg(test)]
mod tests {
    use crate::measure::{JobLabel, Row, Status, Suite};

    #[test]
    fn a_later_line_for_a_job_replaces_the_earlier_one() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("measurements.jsonl");
        let row = |job: u64, status: &str| {
            let label = JobLabel::for_test(job, "p", "s.svg", Suite::Render);
            let mut r = Row::failed(label, &Status::Error(status.into()), None);
            r.remeasured = (status == "again").then(|| "second measurement".into());
            serde_json::to_string(&r).unwrap()
        };
        let text = [
            row(1, "first"),
            row(2, "only"),
            row(1, "again"),
            row(3, "only"),
        ]
        .join("\n");
        std::fs::write(&path, text + "\n").unwrap();
        let rows = super::read_rows(&path).unwrap();
        let jobs: Vec<u64> = rows.iter().map(|r| r.label.job.0).collect();
        assert_eq!(jobs, [1, 2, 3], "one row per job, where its first line was");
        assert_eq!(rows[0].remeasured.as_deref(), Some("second measurement"));
        // A merged run holds every machine's job 1: those are not one job measured twice.
        let from = |machine: &str| {
            let label = JobLabel::for_test(1, "p", "s.svg", Suite::Render);
            let mut r = Row::failed(label, &Status::Ok, None);
            r.origin = Some(crate::measure::Origin {
                machine: machine.into(),
                shard: "1/1".into(),
                run: "r".into(),
            });
            serde_json::to_string(&r).unwrap()
        };
        std::fs::write(&path, [from("a"), from("b")].join("\n") + "\n").unwrap();
        assert_eq!(super::read_rows(&path).unwrap().len(), 2);
    }
}
