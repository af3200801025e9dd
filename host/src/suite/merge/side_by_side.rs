//! A merge of several machines: each job's median on each machine side by side
//! (`side_by_side.csv`), each machine's CPU and adapters (`machines.csv`), the top report.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::Result;

use super::Input;
use crate::measure::Row;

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
pub(super) fn write_side_by_side(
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
