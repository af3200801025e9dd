//! One-line and one-table summaries of a run: a finished job's log line, where the run's time
//! went, and the per-scene summary (the fastest right frame, the most accurate).

use std::collections::BTreeMap;

use crate::measure::Row;
use crate::report::table::{short, table};

/// Where the run's time went: wall time of the jobs per plugin, largest first.
pub fn wall_line(rows: &[Row]) -> Option<String> {
    let mut by: BTreeMap<&str, (f64, usize)> = BTreeMap::new();
    // A reused row (a sweep's default point) was measured once, under its first job.
    for r in rows.iter().filter(|r| !r.is_reused()) {
        if let Some(ns) = r.wall_ns {
            let e = by.entry(r.label.plugin.as_str()).or_default();
            e.0 += ns as f64 / 1e9;
            e.1 += 1;
        }
    }
    if by.is_empty() {
        return None;
    }
    let mut v: Vec<(&str, (f64, usize))> = by.into_iter().collect();
    v.sort_by(|a, b| b.1 .0.total_cmp(&a.1 .0));
    let total: f64 = v.iter().map(|x| x.1 .0).sum();
    let parts: Vec<String> = v
        .iter()
        .map(|(p, (s, n))| format!("{p} {s:.1} s ({n} jobs)"))
        .collect();
    Some(format!("job time {total:.1} s: {}", parts.join(", ")))
}

/// How fast the machine ran during the run: the median gauge of the workers' cores (or, for
/// runs without one, the host's burst of arithmetic around the jobs) against the fastest, the
/// jobs judged slow and the samples left out. Two runs' lines say whether their timings can be
/// compared at all.
pub fn machine_line(rows: &[Row]) -> Option<String> {
    let of = |f: fn(&crate::measure::records::Interference) -> Option<f64>| -> Vec<f64> {
        rows.iter()
            .filter_map(|r| f(r.interference.as_ref()?))
            .collect()
    };
    let core = of(|i| i.core_ns);
    let gauged = core.len() >= 8;
    let (mut probes, what) = if gauged {
        (
            core,
            "the workers' cores: a burst of arithmetic after each sample took",
        )
    } else {
        (
            of(|i| i.compute_ns),
            "machine speed: a burst of arithmetic took",
        )
    };
    if probes.len() < 8 {
        return None;
    }
    probes.sort_by(f64::total_cmp);
    // The gauges' fast speed is the one their rows were judged against.
    let fastest = if gauged {
        crate::run::gauge::fast_of(&probes)?
    } else {
        probes[0]
    };
    let median = probes[probes.len() / 2];
    let slow = rows
        .iter()
        .filter(|r| {
            r.noisy.as_deref().is_some_and(|n| {
                n.starts_with("the machine was slow") || n.starts_with("the worker's core")
            })
        })
        .count();
    let left_out: u32 = rows
        .iter()
        .filter_map(|r| Some(r.interference.as_ref()?.slow_core_samples))
        .sum();
    let interrupted: u32 = rows
        .iter()
        .filter_map(|r| Some(r.interference.as_ref()?.interrupted_samples))
        .sum();
    let left_out = match (left_out, interrupted) {
        (0, _) => String::new(),
        (n, 0) => format!(", {n} samples left out (taken while the core ran slow)"),
        (n, i) => format!(
            ", {n} samples left out (taken while the core ran slow; {i} of them interrupted: \
             the worker's thread lost its CPU)"
        ),
    };
    Some(format!(
        "{what} {:.1} us at the median job, {:.2}x its fastest ({:.1} us); {slow} jobs measured \
         while the machine was slow (noisy){left_out}",
        median / 1e3,
        median / fastest,
        fastest / 1e3,
    ))
}

/// A finished job as one plain line for logs: `[12/160] resvg tiger.svg render: ok, wet
/// median 1.234 ms`.
pub fn job_line(r: &Row, done: usize, total: usize) -> String {
    let mut what = format!(
        "{} {} {}",
        r.label.plugin,
        r.label.scene,
        r.label.suite.as_str()
    );
    if let Some(s) = &r.label.setting {
        what += &format!(" [{s}]");
    } else if !r.label.knobs.is_empty() && r.label.suite == crate::measure::Suite::Sweep {
        let k: Vec<String> = r
            .label
            .knobs
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        what += &format!(" [{}]", k.join(","));
    }
    let figure = match (&r.wet, &r.tessellate) {
        (Some(w), _) => format!(", wet median {:.3} ms", w.median / 1e6),
        (None, Some(t)) => format!(", tessellation median {:.3} ms", t.median / 1e6),
        _ => String::new(),
    };
    let status = if crate::out::verbose() {
        r.status.clone()
    } else {
        short(&r.status)
    };
    let again = match r.remeasured.as_deref() {
        Some(n) if n.starts_with("second") => " (measured again: clean)",
        Some(_) => " (measured again: noisy again, the first stands)",
        None => "",
    };
    format!("[{done}/{total}] {what}: {status}{figure}{again}")
}

/// The run's summary, one line per scene: the fastest renderer whose frame is right by its
/// wet median (a redraw of the prepared scene) and by its dry median (prepare + the first
/// frame: the whole way from scene to pixels, where a retained renderer such as vello-cpu does
/// most of its work), each with its interval, the most accurate renderer and its mean error,
/// and the renderers that drew a wrong image.
pub fn scene_summary_table(rows: &[Row]) -> comfy_table::Table {
    let mut t = table(&[
        "scene",
        "fastest right frame (wet: redraw)",
        "wet median ms (95% CI)",
        "fastest from scene (dry: prepare + frame)",
        "dry median ms (95% CI)",
        "most accurate",
        "mean error %",
        "wrong image",
    ]);
    let mut by_scene: BTreeMap<&str, Vec<&Row>> = BTreeMap::new();
    for r in rows
        .iter()
        .filter(|r| r.label.suite == crate::measure::Suite::Render && r.is_ok())
    {
        by_scene.entry(&r.label.scene).or_default().push(r);
    }
    type Metric = fn(&Row) -> Option<&crate::analyze::Estimate>;
    let (wet, dry): (Metric, Metric) = (|r| r.wet.as_ref(), |r| r.dry.as_ref());
    for (scene, rs) in by_scene {
        let right: Vec<&&Row> = rs.iter().filter(|r| r.wrong_image().is_none()).collect();
        let fastest = |metric: Metric| {
            right
                .iter()
                .filter_map(|r| metric(r).map(|e| (**r, e)))
                .min_by(|a, b| a.1.median.total_cmp(&b.1.median))
        };
        let cells = |best: Option<(&Row, &crate::analyze::Estimate)>| match best {
            Some((r, e)) => [
                format!(
                    "{}{}",
                    r.label.plugin,
                    if r.noisy.is_some() { " (noisy)" } else { "" }
                ),
                format!(
                    "{:.3} ({:.3}..{:.3})",
                    e.median / 1e6,
                    e.median_ci_low / 1e6,
                    e.median_ci_high / 1e6
                ),
            ],
            None => ["-".into(), "-".into()],
        };
        let accurate = rs.iter().filter(|r| r.accuracy.is_some()).min_by(|a, b| {
            let e = |r: &Row| r.accuracy.as_ref().map_or(f64::MAX, |a| a.mae);
            e(a).total_cmp(&e(b))
        });
        let wrong: Vec<&str> = rs
            .iter()
            .filter(|r| r.wrong_image().is_some())
            .map(|r| r.label.plugin.as_str())
            .collect();
        let [wet_who, wet_ms] = cells(fastest(wet));
        let [dry_who, dry_ms] = cells(fastest(dry));
        t.add_row([
            scene.to_string(),
            wet_who,
            wet_ms,
            dry_who,
            dry_ms,
            accurate
                .map(|r| r.label.plugin.clone())
                .unwrap_or_else(|| "-".into()),
            accurate
                .and_then(|r| r.accuracy.as_ref())
                .map(|a| format!("{:.3}", a.mae_fraction() * 100.0))
                .unwrap_or_else(|| "-".into()),
            wrong.join(", "),
        ]);
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measure::records::Interference;
    use crate::measure::{JobLabel, Status};

    #[test]
    fn the_machine_line_gives_the_median_probe_against_the_fastest_and_the_slow_jobs() {
        let row = |i: u64, compute_us: f64| {
            let label = JobLabel::for_test(
                i,
                "resvg",
                &format!("{i}.svg"),
                crate::measure::Suite::Render,
            );
            let mut r = Row::failed(label, &Status::Ok, None);
            r.interference = Some(Interference {
                memory_ns: Some(120.0),
                compute_ns: Some(compute_us * 1e3),
                ..Interference::for_test()
            });
            if compute_us > 300.0 {
                r.noisy = Some("the machine was slow: a fixed burst of arithmetic took".into());
            }
            r
        };
        assert_eq!(machine_line(&[row(0, 223.0)]), None, "too few probes");
        let rows: Vec<Row> = (0..10)
            .map(|i| {
                row(
                    i,
                    if i < 4 {
                        223.0
                    } else {
                        268.0 + i as f64 * 10.0
                    },
                )
            })
            .collect();
        let line = machine_line(&rows).unwrap();
        assert!(
            line.contains("took 318.0 us at the median job, 1.43x its fastest (223.0 us); 6 jobs"),
            "{line}"
        );
        // With the workers' gauges, those say, and the samples left out are counted.
        let gauged: Vec<Row> = rows
            .into_iter()
            .enumerate()
            .map(|(i, mut r)| {
                let g = r.interference.as_mut().unwrap();
                g.core_ns = Some(if i < 5 { 8_000.0 } else { 14_000.0 });
                g.slow_core_samples = 2;
                r
            })
            .collect();
        let line = machine_line(&gauged).unwrap();
        assert!(
            line.starts_with("the workers' cores: a burst of arithmetic after each sample took 14.0 us at the median job, 1.75x its fastest (8.0 us)")
                && line.ends_with("20 samples left out (taken while the core ran slow)"),
            "{line}"
        );
        let mut interrupted = gauged;
        interrupted[0]
            .interference
            .as_mut()
            .unwrap()
            .interrupted_samples = 2;
        let line = machine_line(&interrupted).unwrap();
        assert!(
            line.ends_with(
                "20 samples left out (taken while the core ran slow; 2 of them interrupted: the \
                 worker's thread lost its CPU)"
            ),
            "{line}"
        );
    }
}
