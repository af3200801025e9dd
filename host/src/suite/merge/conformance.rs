//! `host merge` of `host conformance` shards: one `conformance.csv` per machine in plan
//! order, its verdict table, chart and report.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{bail, Context, Result};

use super::{check_covered, copy_tree, plural, safe_name, write_merged_info, Input, MergeArgs};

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
pub(super) fn merge_conformance(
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
        let info = write_merged_info(&dir, runs, outcomes.len())?;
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
