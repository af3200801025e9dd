//! `host merge OUT DIR...`: one run folder from the shards of one plan (`--partition K/N`),
//! run on one machine or many. Every row is kept once, with its machine and shard; a shard
//! of another plan, a missing shard, an unfinished shard or two shards holding the same job
//! stop the merge with one line naming them. Several machines get a side-by-side table
//! (renderer x scene x machine) with each machine's CPU and adapters.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

use crate::measure::{Origin, Row};
use crate::report::{MergedRun, RunInfo};
use crate::run::event::{Event, Reporter};
use crate::suite::partition::PlanFile;

mod conformance;
mod side_by_side;

use conformance::merge_conformance;
use side_by_side::write_side_by_side;

/// Options of `host merge`.
#[derive(clap::Args, Debug, Clone)]
pub struct MergeArgs {
    /// The merged run folder to create (it must not exist, or be empty).
    pub out: PathBuf,
    /// Run folders: the shards of one plan, from one machine or several.
    #[arg(required = true, num_args = 1..)]
    pub dirs: Vec<PathBuf>,
}

/// One input run.
struct Input {
    dir: PathBuf,
    info: RunInfo,
    plan: PlanFile,
    rows: Vec<Row>,
}

impl Input {
    fn read(dir: &Path) -> Result<Input> {
        let info = RunInfo::read(dir)?;
        let plan: PlanFile = std::fs::read_to_string(dir.join("plan.json"))
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .with_context(|| {
                format!(
                    "{}: no plan.json (a run from before --partition, or not a `host run` folder)",
                    dir.display()
                )
            })?;
        // A conformance run keeps its verdicts in conformance.csv.
        let rows = if dir.join("measurements.jsonl").is_file() {
            crate::report::read_rows(&dir.join("measurements.jsonl"))?
        } else {
            Vec::new()
        };
        Ok(Input {
            dir: dir.to_path_buf(),
            info,
            plan,
            rows,
        })
    }

    fn is_conformance(&self) -> bool {
        self.dir.join("conformance.csv").is_file()
    }

    /// Which command made the run: its analysis is redone from the merged rows.
    fn kind(&self) -> &'static str {
        if self.dir.join("stability.csv").is_file() {
            "stability"
        } else if self.dir.join("effects.csv").is_file() {
            "effects"
        } else if self.is_conformance() {
            "conformance"
        } else {
            "run"
        }
    }

    fn machine(&self) -> String {
        if self.info.machine.name.is_empty() {
            "unknown".into()
        } else {
            self.info.machine.name.clone()
        }
    }

    /// What `run.json` of the merge says about this input.
    fn merged(&self) -> MergedRun {
        MergedRun {
            dir: self.dir.clone(),
            machine: self.machine(),
            partition: self.partition(),
            rows: self.rows.len(),
        }
    }

    fn partition(&self) -> String {
        self.info
            .plan
            .as_ref()
            .map_or_else(|| "1/1".into(), |p| p.partition.clone())
    }
}

/// Runs `host merge`.
pub fn run(args: &MergeArgs) -> Result<crate::suite::Outcome> {
    if args.out.exists()
        && std::fs::read_dir(&args.out)
            .map(|mut d| d.next().is_some())
            .unwrap_or(true)
    {
        return Err(crate::suite::options::UsageError(format!(
            "{} exists and is not empty: merge into a new folder",
            args.out.display()
        ))
        .into());
    }
    let inputs = args
        .dirs
        .iter()
        .map(|d| Input::read(d))
        .collect::<Result<Vec<_>>>()?;
    let first = &inputs[0];
    for i in &inputs[1..] {
        if i.plan.fingerprint != first.plan.fingerprint {
            bail!(
                "{}: a different plan from {}'s (fingerprint {} vs {}): plugins, scenes or options differ",
                i.dir.display(),
                first.dir.display(),
                i.plan.fingerprint,
                first.plan.fingerprint
            );
        }
    }
    let mut machines: BTreeMap<String, Vec<&Input>> = BTreeMap::new();
    for i in &inputs {
        machines.entry(i.machine()).or_default().push(i);
    }
    if let Some(other) = inputs.iter().find(|i| i.kind() != first.kind()) {
        bail!(
            "{}: a `host {}` run, unlike {} (`host {}`)",
            other.dir.display(),
            other.kind(),
            first.dir.display(),
            first.kind()
        );
    }
    if first.is_conformance() {
        return merge_conformance(args, &machines);
    }
    let mut merged: BTreeMap<String, Vec<Row>> = BTreeMap::new();
    for (name, runs) in &machines {
        merged.insert(name.clone(), merge_machine(name, runs)?);
    }
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    let several = machines.len() > 1;
    for (name, runs) in &machines {
        let dir = if several {
            args.out.join("machines").join(safe_name(name))
        } else {
            args.out.clone()
        };
        write_machine(&dir, runs, &merged[name])?;
        // A stability or effects run's own analysis, from the merged rows and images.
        let info = RunInfo::read(&dir)?;
        match first.kind() {
            "stability" => {
                let mut names: Vec<String> = Vec::new();
                for p in &info.plugins {
                    if !names.contains(&p.name) {
                        names.push(p.name.clone());
                    }
                }
                crate::suite::stability::analyze(&dir, &info, &merged[name], &names)?;
            }
            "effects" => {
                crate::suite::effects::analyze(&dir, &info, &merged[name])?;
            }
            _ => {}
        }
    }
    let total: usize = merged.values().map(Vec::len).sum();
    if several {
        write_side_by_side(&args.out, &machines, &merged)?;
    }
    crate::outln!(
        "merged {total} rows from {} runs ({} machine{}: {}) into {}",
        inputs.len(),
        machines.len(),
        if several { "s" } else { "" },
        machines.keys().cloned().collect::<Vec<_>>().join(", "),
        args.out.display()
    );
    crate::outln!("report: {}", args.out.join("report.html").display());
    Ok(crate::suite::Outcome::Done)
}

/// The rows of one machine's shards, each once, in plan order; errors name what is wrong.
fn merge_machine(machine: &str, runs: &[&Input]) -> Result<Vec<Row>> {
    let mut seen: BTreeMap<u64, &Path> = BTreeMap::new();
    let mut rows = Vec::new();
    for r in runs {
        if r.info.state != "complete" {
            bail!(
                "{}: shard {} is {} ({} of {} jobs): finish it with `host run --resume {}`",
                r.dir.display(),
                r.partition(),
                r.info.state,
                r.rows.len(),
                r.info.plan.as_ref().map_or(0, |p| p.shard_jobs),
                r.dir.display()
            );
        }
        for row in &r.rows {
            if let Some(other) = seen.insert(row.label.job.0, &r.dir) {
                bail!(
                    "machine {machine}: job {} ({} / {}) is in both {} and {}: the same shard twice, or overlapping shards",
                    row.label.job,
                    row.label.plugin,
                    row.label.scene,
                    other.display(),
                    r.dir.display()
                );
            }
            let mut row = row.clone();
            row.origin = Some(Origin {
                machine: machine.to_string(),
                shard: r.partition(),
                run: r.dir.display().to_string(),
            });
            rows.push(row);
        }
    }
    check_covered(machine, runs, "jobs", |j| seen.contains_key(&j.job))?;
    rows.sort_by_key(|r| r.label.job.0);
    Ok(rows)
}

/// Refuses a merge whose runs leave some of the plan's jobs (`what`: jobs, tests) out, those
/// not `covered`, naming the missing shards and a few of the jobs.
fn check_covered(
    machine: &str,
    runs: &[&Input],
    what: &str,
    covered: impl Fn(&crate::suite::partition::PlannedJob) -> bool,
) -> Result<()> {
    let missing: Vec<&str> = runs[0]
        .plan
        .jobs
        .iter()
        .filter(|j| !covered(j))
        .map(|j| j.key.as_str())
        .collect();
    if missing.is_empty() {
        return Ok(());
    }
    let present: BTreeSet<String> = runs.iter().map(|r| r.partition()).collect();
    let absent = missing_shards(&present);
    let example: Vec<&str> = missing.iter().take(3).copied().collect();
    bail!(
        "machine {machine}: {} of the plan's {} {what} are in no run given{} (e.g. {})",
        missing.len(),
        runs[0].plan.jobs.len(),
        if absent.is_empty() {
            String::new()
        } else {
            format!(
                ": shard{} {} missing",
                plural(absent.len()),
                absent.join(", ")
            )
        },
        example.join("; ")
    )
}

fn plural(n: usize) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}

/// The shards `hash:K/N` not among `present` (every N the present ones name).
fn missing_shards(present: &BTreeSet<String>) -> Vec<String> {
    let parsed: Vec<_> = present
        .iter()
        .filter_map(|p| crate::suite::partition::parse_partition(p).ok())
        .collect();
    let Some(p0) = parsed.first() else {
        return vec![];
    };
    (1..=p0.n)
        .filter(|k| !parsed.iter().any(|p| p.k == *k && p.n == p0.n))
        .map(|k| crate::suite::partition::Partition { k, ..*p0 }.to_string())
        .collect()
}

fn safe_name(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == '.' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// One machine's merged run folder: the rows, the files and report a whole run has, and the
/// shards' images.
fn write_machine(dir: &Path, runs: &[&Input], rows: &[Row]) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    for r in runs {
        for sub in ["images", "references"] {
            copy_tree(&r.dir.join(sub), &dir.join(sub))
                .with_context(|| format!("cannot copy {}/{sub}", r.dir.display()))?;
        }
    }
    let mut files = crate::report::files::FileReporter::create(dir)?;
    for row in rows {
        files.event(&Event::JobFinished { row });
    }
    files.event(&Event::RunFinished {
        rows,
        interrupted: false,
    });
    if let Some(e) = files.error {
        bail!("cannot write {}: {e}", dir.display());
    }
    let info = write_merged_info(dir, runs, rows.len())?;
    crate::report::html::write_report(dir, &info, rows)
        .with_context(|| format!("cannot write {}/report.html", dir.display()))?;
    Ok(())
}

/// The merge's `run.json` (the first run's, with the merge's id, times, partition `merged`,
/// `shard_jobs` and inputs; each plugin's device from whichever run knew it) and `plan.json`,
/// written into `dir`.
fn write_merged_info(dir: &Path, runs: &[&Input], jobs: usize) -> Result<RunInfo> {
    let mut info = runs[0].info.clone();
    info.run_id = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    info.state = "complete".into();
    info.started = runs
        .iter()
        .map(|r| r.info.started.clone())
        .min()
        .unwrap_or_default();
    info.finished = runs.iter().filter_map(|r| r.info.finished.clone()).max();
    if let Some(p) = &mut info.plan {
        p.partition = "merged".into();
        p.shard_jobs = jobs;
    }
    for p in info.plugins.iter_mut() {
        if p.device.is_empty() {
            if let Some(d) = runs
                .iter()
                .flat_map(|r| r.info.plugins.iter())
                .find(|q| q.name == p.name && !q.device.is_empty())
            {
                p.device = d.device.clone();
            }
        }
    }
    info.merged = runs.iter().map(|r| r.merged()).collect();
    info.write(dir)?;
    std::fs::write(
        dir.join("plan.json"),
        serde_json::to_string_pretty(&runs[0].plan)?,
    )?;
    Ok(info)
}

fn copy_tree(from: &Path, to: &Path) -> std::io::Result<()> {
    if !from.is_dir() {
        return Ok(());
    }
    std::fs::create_dir_all(to)?;
    for e in std::fs::read_dir(from)? {
        let e = e?;
        let target = to.join(e.file_name());
        if e.file_type()?.is_dir() {
            copy_tree(&e.path(), &target)?;
        } else if !target.exists() {
            std::fs::copy(e.path(), &target)?;
        }
    }
    Ok(())
}
