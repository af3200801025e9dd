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
        p.shard_jobs = rows.len();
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
    crate::report::html::write_report(dir, &info, rows)
        .with_context(|| format!("cannot write {}/report.html", dir.display()))?;
    Ok(())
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

/// The median a row is compared by: wet frames for renderers, calls for tessellators.
fn median_ms(r: &Row) -> Option<(f64, f64, f64)> {
    let s = r.wet.as_ref().or(r.tessellate.as_ref())?;
    Some((
        s.median / 1e6,
        s.median_ci_low / 1e6,
        s.median_ci_high / 1e6,
    ))
}

/// `side_by_side.csv`, `machines.csv`, the top `run.json`, `measurements.jsonl` and
/// `report.html` of a merge of several machines, and the table on the terminal.
fn write_side_by_side(
    out: &Path,
    machines: &BTreeMap<String, Vec<&Input>>,
    merged: &BTreeMap<String, Vec<Row>>,
) -> Result<()> {
    let names: Vec<&String> = machines.keys().collect();
    // What each machine is: CPU, cores, and each plugin's adapter.
    let mut facts = crate::report::table::table(&["machine", "cpu", "cpus", "memory", "devices"]);
    let mut mcsv = csv::Writer::from_path(out.join("machines.csv"))?;
    mcsv.write_record([
        "machine",
        "cpu",
        "logical_cpus",
        "memory_mib",
        "plugin",
        "device",
    ])?;
    for (name, runs) in machines {
        let info = &runs[0].info;
        let mut devices = Vec::new();
        for p in &info.plugins {
            let device = runs
                .iter()
                .flat_map(|r| r.info.plugins.iter())
                .find(|q| q.name == p.name && !q.device.is_empty())
                .map(|q| {
                    q.device
                        .get("adapter")
                        .or_else(|| q.device.get("device"))
                        .cloned()
                        .unwrap_or_else(|| "cpu".into())
                })
                .unwrap_or_else(|| p.kind.clone());
            mcsv.write_record([
                name.as_str(),
                info.machine.cpu.as_str(),
                &info.machine.logical_cpus.to_string(),
                &(info.machine.memory_bytes >> 20).to_string(),
                p.name.as_str(),
                device.as_str(),
            ])?;
            devices.push(format!("{}: {device}", p.name));
        }
        facts.add_row(vec![
            name.clone(),
            info.machine.cpu.clone(),
            info.machine.logical_cpus.to_string(),
            format!(
                "{:.1} GiB",
                info.machine.memory_bytes as f64 / (1u64 << 30) as f64
            ),
            devices.join("; "),
        ]);
    }
    mcsv.flush()?;
    // One line per job of the plan, one column per machine.
    let mut by_job: BTreeMap<u64, BTreeMap<&str, &Row>> = BTreeMap::new();
    for (name, rows) in merged {
        for r in rows {
            by_job
                .entry(r.label.job.0)
                .or_default()
                .insert(name.as_str(), r);
        }
    }
    let mut header: Vec<String> = ["plugin", "suite", "scene", "setting"]
        .map(String::from)
        .to_vec();
    header.extend(names.iter().map(|n| n.to_string()));
    // Each other machine against the first: the ratio of medians, `~` where the two
    // intervals overlap (not a difference this run can show).
    header.extend(names.iter().skip(1).map(|n| format!("{n} / {}", names[0])));
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut t = crate::report::table::table(&header);
    let mut csv = csv::Writer::from_path(out.join("side_by_side.csv"))?;
    csv.write_record([
        "job",
        "plugin",
        "suite",
        "scene",
        "setting",
        "machine",
        "status",
        "median_ms",
        "ci_low_ms",
        "ci_high_ms",
    ])?;
    for per in by_job.values() {
        let any = per.values().next().expect("a job has a row");
        let l = &any.label;
        let mut line = vec![
            l.plugin.clone(),
            l.suite.as_str().to_string(),
            l.scene.clone(),
            l.setting.clone().unwrap_or_default(),
        ];
        for name in &names {
            let cell = match per.get(name.as_str()) {
                Some(r) => {
                    let m = median_ms(r).filter(|_| r.is_ok());
                    csv.write_record([
                        l.job.0.to_string(),
                        l.plugin.clone(),
                        l.suite.as_str().to_string(),
                        l.scene.clone(),
                        l.setting.clone().unwrap_or_default(),
                        name.to_string(),
                        r.status.clone(),
                        m.map(|m| format!("{:.6}", m.0)).unwrap_or_default(),
                        m.map(|m| format!("{:.6}", m.1)).unwrap_or_default(),
                        m.map(|m| format!("{:.6}", m.2)).unwrap_or_default(),
                    ])?;
                    match m {
                        Some((med, lo, hi)) => format!("{med:.3} ({lo:.3}..{hi:.3})"),
                        // The kind only (`skipped`, `unsupported`): the table stays narrow,
                        // the CSV and each machine's folder have the whole status.
                        None => r.status.split(':').next().unwrap_or("").to_string(),
                    }
                }
                None => "-".into(),
            };
            line.push(cell);
        }
        let ok = |n: &str| per.get(n).filter(|r| r.is_ok()).and_then(|r| median_ms(r));
        for name in names.iter().skip(1) {
            line.push(match (ok(names[0].as_str()), ok(name.as_str())) {
                (Some(a), Some(b)) if a.0 > 0.0 => {
                    let overlap = b.1 <= a.2 && a.1 <= b.2;
                    format!("{}{:.2}x", if overlap { "~" } else { "" }, b.0 / a.0)
                }
                _ => "-".into(),
            });
        }
        t.add_row(line);
    }
    csv.flush()?;
    // The top folder: every row with its machine, and the merge's facts.
    let mut info = machines.values().next().expect("one machine")[0]
        .info
        .clone();
    info.run_id = out
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    info.state = "complete".into();
    if let Some(p) = &mut info.plan {
        p.partition = "merged".into();
        p.shard_jobs = merged.values().map(Vec::len).sum();
    }
    info.merged = machines.values().flatten().map(|r| r.merged()).collect();
    info.write(out)?;
    let mut jsonl = std::io::BufWriter::new(std::fs::File::create(out.join("measurements.jsonl"))?);
    for rows in merged.values() {
        for r in rows {
            use std::io::Write;
            serde_json::to_writer(&mut jsonl, r)?;
            jsonl.write_all(b"\n")?;
        }
    }
    std::io::Write::flush(&mut jsonl)?;
    crate::outln!("machines side by side (median ms, 95% CI):");
    crate::outln!("{facts}");
    crate::outln!("{t}");
    let mut page = crate::report::html::Page::new(&info, "vgpu-bench: machines side by side");
    page.heading("Machines")
        .table(&facts)
        .heading("Median per job and machine (ms, 95% CI)")
        .text("Renderers: the wet frame's median; tessellators: the call's. The last columns divide each machine's median by the first's (`~`: the two 95% intervals overlap). Each machine's own run folder, with its full report, is under machines/.")
        .table(&t);
    page.write(out)?;
    Ok(())
}

/// One machine's conformance verdicts from its shards, in plan order.
fn conformance_outcomes(
    machine: &str,
    runs: &[&Input],
) -> Result<Vec<crate::suite::conformance::Outcome>> {
    let mut seen: BTreeMap<String, &Path> = BTreeMap::new();
    let mut all = Vec::new();
    for r in runs {
        if !r.is_conformance() {
            bail!(
                "{}: not a conformance run (no conformance.csv), unlike the others",
                r.dir.display()
            );
        }
        if r.info.state != "complete" {
            bail!(
                "{}: shard {} is {}: run it again",
                r.dir.display(),
                r.partition(),
                r.info.state
            );
        }
        let mut csv = csv::Reader::from_path(r.dir.join("conformance.csv"))?;
        for o in csv.deserialize::<crate::suite::conformance::Outcome>() {
            let o = o.with_context(|| format!("{}/conformance.csv", r.dir.display()))?;
            let key = format!("{}|conformance|{}", o.plugin, o.test);
            if let Some(other) = seen.insert(key, &r.dir) {
                bail!(
                    "machine {machine}: test {} ({}) is in both {} and {}: the same shard twice, or overlapping shards",
                    o.test,
                    o.plugin,
                    other.display(),
                    r.dir.display()
                );
            }
            all.push(o);
        }
    }
    let plan = &runs[0].plan;
    check_covered(machine, runs, "tests", |j| seen.contains_key(&j.key))?;
    let order: BTreeMap<&str, usize> = plan
        .jobs
        .iter()
        .enumerate()
        .map(|(i, j)| (j.key.as_str(), i))
        .collect();
    all.sort_by_cached_key(|o| {
        order
            .get(format!("{}|conformance|{}", o.plugin, o.test).as_str())
            .copied()
    });
    Ok(all)
}

/// `host merge` of conformance shards: per machine one folder with `conformance.csv`, the
/// verdict table, the chart and `report.html`; with several machines, their totals side by
/// side.
fn merge_conformance(
    args: &MergeArgs,
    machines: &BTreeMap<String, Vec<&Input>>,
) -> Result<crate::suite::Outcome> {
    let mut merged = BTreeMap::new();
    for (name, runs) in machines {
        merged.insert(name.clone(), conformance_outcomes(name, runs)?);
    }
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    let several = machines.len() > 1;
    let mut totals = crate::report::table::table(&[
        "machine", "plugin", "tests", "strict", "tolerant", "failed", "other",
    ]);
    for (name, runs) in machines {
        let dir = if several {
            args.out.join("machines").join(safe_name(name))
        } else {
            args.out.clone()
        };
        std::fs::create_dir_all(&dir)?;
        for r in runs.iter() {
            copy_tree(&r.dir.join("images"), &dir.join("images"))?;
        }
        let outcomes = &merged[name];
        let mut w = csv::Writer::from_path(dir.join("conformance.csv"))?;
        for o in outcomes {
            w.serialize(o)?;
        }
        w.flush()?;
        let mut info = runs[0].info.clone();
        info.run_id = dir
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        info.state = "complete".into();
        info.finished = runs.iter().filter_map(|r| r.info.finished.clone()).max();
        if let Some(p) = &mut info.plan {
            p.partition = "merged".into();
            p.shard_jobs = outcomes.len();
        }
        info.merged = runs.iter().map(|r| r.merged()).collect();
        info.write(&dir)?;
        std::fs::write(
            dir.join("plan.json"),
            serde_json::to_string_pretty(&runs[0].plan)?,
        )?;
        let lines = vec![format!(
            "merged from {} run{}: {}",
            runs.len(),
            plural(runs.len()),
            runs.iter()
                .map(|r| r.partition())
                .collect::<Vec<_>>()
                .join(", ")
        )];
        crate::suite::conformance::command::summarize(&dir, &info, outcomes, &lines)?;
        let mut plugins: BTreeMap<&str, [usize; 5]> = BTreeMap::new();
        for o in outcomes {
            use crate::suite::conformance::Verdict as V;
            let c = plugins.entry(o.plugin.as_str()).or_default();
            c[0] += 1;
            match o.verdict {
                V::Strict => c[1] += 1,
                V::Tolerant => c[2] += 1,
                V::Failed => c[3] += 1,
                _ => c[4] += 1,
            }
        }
        for (p, c) in plugins {
            let mut row = vec![name.clone(), p.to_string()];
            row.extend(c.iter().map(|n| n.to_string()));
            totals.add_row(row);
        }
    }
    if several {
        crate::outln!("{totals}");
    }
    let total: usize = merged.values().map(Vec::len).sum();
    crate::outln!(
        "merged {total} verdicts from {} runs into {}",
        machines.values().map(Vec::len).sum::<usize>(),
        args.out.display()
    );
    Ok(crate::suite::Outcome::Done)
}
