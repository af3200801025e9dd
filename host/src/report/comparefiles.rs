//! `host compare`'s files: the comparison as CSV (`--csv FILE`, one line per timing, status
//! change, accuracy pair and one-sided job) and as one JSON document (`--json`).

use std::path::Path;

use super::compare::{ms, Comparison, Thresholds};
use crate::analyze::compare::Verdict;

/// How an accuracy change is called: `less accurate` past the threshold, `more accurate`
/// past it the other way, else `unchanged`.
fn accuracy_verdict(old_pct: f64, new_pct: f64, th: Thresholds) -> &'static str {
    if new_pct - old_pct > th.accuracy_pct {
        "less accurate"
    } else if old_pct - new_pct > th.accuracy_pct {
        "more accurate"
    } else {
        "unchanged"
    }
}

/// The CSV's columns: one line per compared timing, status change, accuracy pair and job
/// found in one run only (`kind`: timing, status, accuracy, coverage).
pub const CSV_HEADER: [&str; 11] = [
    "job",
    "kind",
    "metric",
    "old",
    "new",
    "unit",
    "ratio",
    "ratio_ci_low",
    "ratio_ci_high",
    "core_ratio",
    "verdict",
];

/// Writes the comparison as CSV ([`CSV_HEADER`]).
pub fn write_csv(path: &Path, c: &Comparison, th: Thresholds) -> std::io::Result<()> {
    let mut w = csv::Writer::from_path(path)?;
    w.write_record(CSV_HEADER)?;
    for t in &c.timings {
        w.write_record([
            t.job.clone(),
            "timing".into(),
            t.metric.to_string(),
            ms(t.old_ns),
            ms(t.new_ns),
            "ms".into(),
            format!("{:.4}", t.change.ratio),
            format!("{:.4}", t.change.low),
            format!("{:.4}", t.change.high),
            t.core.map(|g| format!("{g:.4}")).unwrap_or_default(),
            t.verdict.name().to_string(),
        ])?;
    }
    let e = String::new;
    for (job, was, is) in &c.broke {
        w.write_record([
            job.clone(),
            "status".into(),
            "status".into(),
            was.clone(),
            is.clone(),
            e(),
            e(),
            e(),
            e(),
            e(),
            "broke".into(),
        ])?;
    }
    for (job, was) in &c.fixed {
        w.write_record([
            job.clone(),
            "status".into(),
            "status".into(),
            was.clone(),
            "ok".into(),
            e(),
            e(),
            e(),
            e(),
            e(),
            "fixed".into(),
        ])?;
    }
    for (job, a, b) in &c.accuracy {
        w.write_record([
            job.clone(),
            "accuracy".into(),
            "mean_error".into(),
            format!("{a:.4}"),
            format!("{b:.4}"),
            "pct".into(),
            e(),
            e(),
            e(),
            e(),
            accuracy_verdict(*a, *b, th).into(),
        ])?;
    }
    for (what, jobs) in [("only in old", &c.only_old), ("only in new", &c.only_new)] {
        for job in jobs {
            w.write_record([
                job.clone(),
                "coverage".into(),
                e(),
                e(),
                e(),
                e(),
                e(),
                e(),
                e(),
                e(),
                what.into(),
            ])?;
        }
    }
    w.flush()
}

/// The comparison as one JSON document (`host compare --json`; the README's "Machine-readable
/// output" documents it).
pub fn to_json(
    c: &Comparison,
    th: Thresholds,
    old: &Path,
    new: &Path,
    caveats: &[String],
) -> serde_json::Value {
    use serde_json::json;
    let count = |v: Verdict| c.timings.iter().filter(|t| t.verdict == v).count();
    json!({
        "schema": "vgpu-bench/compare",
        "schema_version": crate::report::SCHEMA_VERSION,
        "old": old,
        "new": new,
        "thresholds": {
            "time_share": th.time,
            "accuracy_pct": th.accuracy_pct,
            "raw_speed": th.raw_speed,
        },
        "caveats": caveats,
        "regressed": c.regressed(),
        "counts": {
            "timings": c.timings.len(),
            "slower": count(Verdict::Slower),
            "faster": count(Verdict::Faster),
            "unchanged": count(Verdict::Unchanged),
            "noisy": count(Verdict::Noisy),
            "wrong_image": count(Verdict::WrongImage),
            "broke": c.broke.len(),
            "fixed": c.fixed.len(),
            "less_accurate": c.less_accurate.len(),
            "only_old": c.only_old.len(),
            "only_new": c.only_new.len(),
        },
        "timings": c.timings.iter().map(|t| json!({
            "job": t.job,
            "metric": t.metric,
            "old_median_ms": t.old_ns / 1e6,
            "new_median_ms": t.new_ns / 1e6,
            "ratio": t.change.ratio,
            "ratio_ci_low": t.change.low,
            "ratio_ci_high": t.change.high,
            "core_ratio": t.core,
            "verdict": t.verdict.name(),
        })).collect::<Vec<_>>(),
        "statuses": c.broke.iter().map(|(j, a, b)| json!({"job": j, "old": a, "new": b, "verdict": "broke"}))
            .chain(c.fixed.iter().map(|(j, a)| json!({"job": j, "old": a, "new": "ok", "verdict": "fixed"})))
            .collect::<Vec<_>>(),
        "accuracy": c.accuracy.iter().map(|(j, a, b)| json!({
            "job": j,
            "old_mean_error_pct": a,
            "new_mean_error_pct": b,
            "verdict": accuracy_verdict(*a, *b, th),
        })).collect::<Vec<_>>(),
        "only_old": c.only_old,
        "only_new": c.only_new,
    })
}
