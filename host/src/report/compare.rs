//! `host compare OLD NEW`: the rows of two run folders matched by job identity, and what
//! changed between them: timings that are really slower or faster (see
//! [`analyze::compare`](crate::analyze::compare)), statuses that broke or were fixed, images
//! that got less accurate, and jobs present in only one run.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Context, Result};

use crate::analyze::compare::{median_ratio, ratio_from_estimates, verdict, Change, Verdict};
use crate::measure::Row;

pub use super::comparefiles::{to_json, write_csv, CSV_HEADER};

/// Thresholds of a comparison.
#[derive(Clone, Copy, Debug)]
pub struct Thresholds {
    /// Relative timing change that matters (0.05: 5%).
    pub time: f64,
    /// Increase of the mean absolute error vs the reference that matters, in percentage
    /// points of full scale.
    pub accuracy_pct: f64,
    /// Bootstrap resamples.
    pub resamples: usize,
    /// Whether rows measured under interference are judged anyway.
    pub judge_noisy: bool,
    /// Whether a timing is judged as measured (`--raw-speed`), not at equal core speed.
    pub raw_speed: bool,
}

/// One compared timing of one job.
#[derive(Clone, Debug)]
pub struct TimingChange {
    /// `plugin / scene [setting]`.
    pub job: String,
    /// `wet`, `dry` or `tessellate`.
    pub metric: &'static str,
    /// Old and new medians, ns.
    pub old_ns: f64,
    /// New median, ns.
    pub new_ns: f64,
    /// The change with its interval, as measured.
    pub change: Change,
    /// The new row's core gauge over the old one's, where both have one: unless `--raw-speed`,
    /// a change counts only where `change` and `change` divided by it (at equal core speed)
    /// both say so.
    pub core: Option<f64>,
    /// What it means.
    pub verdict: Verdict,
}

/// What changed between two runs.
#[derive(Clone, Debug, Default)]
pub struct Comparison {
    /// Every compared timing.
    pub timings: Vec<TimingChange>,
    /// Jobs that were ok and are not: (job, old status, new status).
    pub broke: Vec<(String, String, String)>,
    /// Jobs that failed and are ok now.
    pub fixed: Vec<(String, String)>,
    /// Jobs whose image got less accurate: (job, old %, new %).
    pub less_accurate: Vec<(String, f64, f64)>,
    /// Every job with a mean error in both runs: (job, old %, new %).
    pub accuracy: Vec<(String, f64, f64)>,
    /// Jobs only in the old run.
    pub only_old: Vec<String>,
    /// Jobs only in the new run.
    pub only_new: Vec<String>,
}

impl Comparison {
    /// Timings that got slower.
    pub fn slower(&self) -> impl Iterator<Item = &TimingChange> {
        self.timings.iter().filter(|t| t.verdict == Verdict::Slower)
    }

    /// Whether anything got worse: slower, broken, or less accurate.
    pub fn regressed(&self) -> bool {
        self.slower().next().is_some() || !self.broke.is_empty() || !self.less_accurate.is_empty()
    }
}

/// The identity of a job across runs: what was run, not when or as which job number.
fn key(r: &Row) -> String {
    let l = &r.label;
    let knobs: Vec<String> = l.knobs.iter().map(|(k, v)| format!("{k}={v}")).collect();
    format!(
        "{} | {} / {} | {}x{} | {} | {} {}",
        l.suite,
        l.plugin,
        l.scene,
        l.width,
        l.height,
        knobs.join(","),
        l.primitive.as_deref().unwrap_or(""),
        l.primitives.map(|n| n.to_string()).unwrap_or_default(),
    )
}

/// How a job is shown.
fn title(r: &Row) -> String {
    let l = &r.label;
    let mut t = format!("{} / {}", l.plugin, l.scene);
    if l.suite != crate::measure::Suite::Render {
        t = format!("{t} ({})", l.suite);
    }
    if !l.knobs.is_empty() {
        let knobs: Vec<String> = l.knobs.iter().map(|(k, v)| format!("{k}={v}")).collect();
        t = format!("{t} [{}]", knobs.join(", "));
    }
    if let (Some(p), Some(n)) = (&l.primitive, l.primitives) {
        t = format!("{t} {n} {p}");
    }
    t
}

/// Compares the rows of two runs.
pub fn compare(old: &[Row], new: &[Row], th: Thresholds) -> Comparison {
    let index = |rows: &[Row]| -> BTreeMap<String, Row> {
        rows.iter().map(|r| (key(r), r.clone())).collect()
    };
    let (old, new) = (index(old), index(new));
    let mut c = Comparison::default();
    for (k, o) in &old {
        let Some(n) = new.get(k) else {
            c.only_old.push(title(o));
            continue;
        };
        let job = title(n);
        match (o.is_ok(), n.is_ok()) {
            (true, false) => {
                c.broke.push((job, o.status.clone(), n.status.clone()));
                continue;
            }
            (false, true) => c.fixed.push((job.clone(), o.status.clone())),
            (false, false) => continue,
            (true, true) => {}
        }
        let seed = k
            .bytes()
            .fold(0x5EED_u64, |h, b| h.rotate_left(5) ^ b as u64);
        // A row measured under interference says nothing about the plugin: not judged.
        // So is a pair measured on a machine of different speed (its probes say so).
        let noisy =
            !th.judge_noisy && (o.noisy.is_some() || n.noisy.is_some() || machine_differs(o, n));
        let wrong = o.wrong_image().is_some() || n.wrong_image().is_some();
        // Rows merged from sittings carry their sittings' mean gauge.
        let core = core_ratio(o, n);
        let mut push = |metric: &'static str, change: Option<Change>, old_ns: f64, new_ns: f64| {
            if let Some(change) = change {
                // The gauge says how fast the core ran, not how much of the plugin's work
                // depends on that: a change counts only where it counts both as measured and
                // at equal core speed (their gauges a few percent apart is noise of its own).
                let raw = verdict(&change, th.time);
                let timed = match core.filter(|_| !th.raw_speed) {
                    Some(g) => {
                        let at_core = Change {
                            ratio: change.ratio / g,
                            low: change.low / g,
                            high: change.high / g,
                        };
                        if verdict(&at_core, th.time) == raw {
                            raw
                        } else {
                            Verdict::Unchanged
                        }
                    }
                    None => raw,
                };
                c.timings.push(TimingChange {
                    job: job.clone(),
                    metric,
                    old_ns,
                    new_ns,
                    change,
                    core,
                    verdict: if wrong {
                        Verdict::WrongImage
                    } else if noisy {
                        Verdict::Noisy
                    } else {
                        timed
                    },
                });
            }
        };
        // Rows measured in sittings carry intervals that span them: their estimates are
        // compared, not a bootstrap of the pooled frames (which would narrow them again).
        if o.sittings.is_some() || n.sittings.is_some() {
            if let (Some(a), Some(b)) = (&o.wet, &n.wet) {
                push("wet", ratio_from_estimates(a, b), a.median, b.median);
            }
        } else if !o.frames_ns.is_empty() && !n.frames_ns.is_empty() {
            let f = |v: &[u64]| v.iter().map(|&x| x as f64).collect::<Vec<_>>();
            let (a, b) = (f(&o.frames_ns), f(&n.frames_ns));
            let (ow, nw) = (o.wet.as_ref(), n.wet.as_ref());
            push(
                "wet",
                median_ratio(&a, &b, th.resamples, seed),
                ow.map_or(0.0, |e| e.median),
                nw.map_or(0.0, |e| e.median),
            );
        }
        if let (Some(a), Some(b)) = (&o.dry, &n.dry) {
            push("dry", ratio_from_estimates(a, b), a.median, b.median);
        }
        if let (Some(a), Some(b)) = (&o.tessellate, &n.tessellate) {
            push("tessellate", ratio_from_estimates(a, b), a.median, b.median);
        }
        if let (Some(a), Some(b)) = (&o.accuracy, &n.accuracy) {
            let (pa, pb) = (a.mae_fraction() * 100.0, b.mae_fraction() * 100.0);
            c.accuracy.push((job.clone(), pa, pb));
            if pb - pa > th.accuracy_pct {
                c.less_accurate.push((job.clone(), pa, pb));
            }
        }
    }
    for (k, n) in &new {
        if !old.contains_key(k) {
            c.only_new.push(title(n));
        }
    }
    c
}

/// Merges `more`, the rows of another run of the same command, into `rows` as later sittings
/// of the same jobs (matched as `compare` matches them; see [`crate::measure::sittings`]).
pub fn join_sittings(rows: &mut [Row], more: Vec<Row>) {
    let mut by_key: BTreeMap<String, Row> = more.into_iter().map(|r| (key(&r), r)).collect();
    for row in rows.iter_mut() {
        if let Some(again) = by_key.remove(&key(row)) {
            crate::measure::sittings::merge(row, again);
        }
    }
}

/// Reads a run folder's rows and its `run.json`.
pub fn read_run(dir: &Path) -> Result<(Vec<Row>, crate::report::RunInfo)> {
    let info = crate::report::RunInfo::read(dir)?;
    let rows = crate::report::read_rows(&dir.join("measurements.jsonl"))
        .with_context(|| format!("cannot read {}/measurements.jsonl", dir.display()))?;
    Ok((rows, info))
}

/// Why timings of the two runs may not be comparable: other machines, other GPU adapters.
pub fn caveats(old: &crate::report::RunInfo, new: &crate::report::RunInfo) -> Vec<String> {
    let mut out = Vec::new();
    let (a, b) = (&old.machine, &new.machine);
    if a.cpu != b.cpu || a.logical_cpus != b.logical_cpus {
        out.push(format!(
            "the runs are from different machines ({}, {} CPUs vs {}, {} CPUs): timings compare the machines too",
            a.cpu, a.logical_cpus, b.cpu, b.logical_cpus
        ));
    }
    for p in &new.plugins {
        if let Some(q) = old.plugins.iter().find(|q| q.name == p.name) {
            let adapter = |r: &crate::report::PluginRecord| r.device.get("adapter").cloned();
            if adapter(q) != adapter(p) {
                out.push(format!(
                    "`{}` ran on another adapter ({} vs {})",
                    p.name,
                    adapter(q).unwrap_or_else(|| "none".into()),
                    adapter(p).unwrap_or_else(|| "none".into())
                ));
            }
            if q.version != p.version {
                out.push(format!(
                    "`{}` is version {} in old, {} in new",
                    p.name, q.version, p.version
                ));
            }
        }
    }
    out
}

pub(super) fn ms(ns: f64) -> String {
    format!("{:.3}", ns / 1e6)
}

/// The comparison as text: the changed timings in a table (every timing with `all`), then
/// statuses, accuracy and coverage, then a summary line.
pub fn render(c: &Comparison, th: Thresholds, all: bool) -> String {
    let mut out = String::new();
    let shown: Vec<&TimingChange> = c
        .timings
        .iter()
        .filter(|t| all || t.verdict != Verdict::Unchanged)
        .collect();
    if !shown.is_empty() {
        let mut t = crate::report::terminal::table(&[
            "job",
            "metric",
            "old ms",
            "new ms",
            "new/old (95% CI)",
            "core new/old",
            "verdict",
        ]);
        for x in shown {
            t.add_row([
                x.job.clone(),
                x.metric.to_string(),
                ms(x.old_ns),
                ms(x.new_ns),
                format!(
                    "{:.3} ({:.3}..{:.3})",
                    x.change.ratio, x.change.low, x.change.high
                ),
                x.core.map_or_else(|| "-".into(), |g| format!("{g:.3}")),
                x.verdict.name().to_string(),
            ]);
        }
        out += &format!("{t}\n");
    }
    for (job, was, is) in &c.broke {
        out += &format!("broke: {job}: {was} -> {is}\n");
    }
    for (job, was) in &c.fixed {
        out += &format!("fixed: {job}: {was} -> ok\n");
    }
    for (job, a, b) in &c.less_accurate {
        out += &format!("less accurate: {job}: mean error {a:.3}% -> {b:.3}%\n");
    }
    // Coverage lists can be long (another suite, another asset folder): the first few.
    for (what, jobs) in [("only in old", &c.only_old), ("only in new", &c.only_new)] {
        let limit = if all { usize::MAX } else { 5 };
        for job in jobs.iter().take(limit) {
            out += &format!("{what}: {job}\n");
        }
        if jobs.len() > limit {
            out += &format!(
                "{what}: ... and {} more (--all lists them)\n",
                jobs.len() - limit
            );
        }
    }
    let count = |v: Verdict| c.timings.iter().filter(|t| t.verdict == v).count();
    let mut unjudged = String::new();
    for (v, what) in [
        (
            Verdict::Noisy,
            "noisy (measured under interference, or on a machine of other speed)",
        ),
        (Verdict::WrongImage, "timing a wrong image"),
    ] {
        if count(v) > 0 {
            unjudged += &format!(", {} {what}, not judged", count(v));
        }
    }
    // Many rows not judged: say where to look before the summary (which stays the last line).
    let noisy = count(Verdict::Noisy);
    if noisy * 10 > c.timings.len() {
        out += &format!(
            "{noisy} of {} timings not judged for noise: `host check-machine` says whether this \
             machine is steady now, and `--also-old`/`--also-new` join repeated runs of a side\n",
            c.timings.len()
        );
    }
    out += &format!(
        "compared {} timings at {:.0}% (a change counts when its 95% interval excludes 1{}): {} slower, {} faster, {} unchanged{unjudged}; {} broke, {} fixed, {} less accurate (> {} points), {} only in old, {} only in new\n",
        c.timings.len(),
        th.time * 100.0,
        if th.raw_speed {
            ", as measured"
        } else {
            ", both as measured and at equal core speed: over the cores' gauge ratio"
        },
        count(Verdict::Slower),
        count(Verdict::Faster),
        count(Verdict::Unchanged),
        c.broke.len(),
        c.fixed.len(),
        c.less_accurate.len(),
        th.accuracy_pct,
        c.only_old.len(),
        c.only_new.len(),
    );
    out
}

/// Two runs' probes of the machine around a job differ by more than these shares (memory
/// latency, which jitters by about 10% from one probe to the next; a burst of arithmetic,
/// steady to 1-2%): the machine ran at a different speed for the two (a virtual machine's
/// neighbours), so the pair says nothing about the plugin.
pub const MACHINE_DIFFERS: (f64, f64) = (0.25, 0.10);

/// Two rows' gauges of the worker's core ([`crate::run::gauge`]) differ by more than this
/// share: the core ran at a different speed for the two (steady to a few percent; a slow core
/// takes 1.5 to 2x).
pub const CORE_DIFFERS: f64 = 0.10;

/// Whether the machine ran the two rows' jobs at different speeds: their gauges of the
/// worker's core differ by over [`CORE_DIFFERS`] or, for rows without one, one of the host's
/// speed probes differs by over its share of [`MACHINE_DIFFERS`].
pub fn machine_differs(o: &Row, n: &Row) -> bool {
    let (Some(a), Some(b)) = (o.interference.as_ref(), n.interference.as_ref()) else {
        return false;
    };
    let differs = |x: Option<f64>, y: Option<f64>, share: f64| match (x, y) {
        (Some(x), Some(y)) if x > 0.0 && y > 0.0 => (y / x).ln().abs() > (1.0 + share).ln(),
        _ => false,
    };
    if let Some(g) = core_ratio(o, n) {
        // The host's probes ran on another virtual CPU than the worker: its core says.
        return g.ln().abs() > (1.0 + CORE_DIFFERS).ln();
    }
    differs(a.compute_ns, b.compute_ns, MACHINE_DIFFERS.1)
        || differs(a.memory_ns, b.memory_ns, MACHINE_DIFFERS.0)
}

/// The new row's gauge of the worker's core over the old row's, where both have one. Within
/// [`CORE_DIFFERS`] (farther apart the pair is not judged), a timing scales with it: two
/// back-to-back runs at this VM's fast speed, whose gauges differed by a few percent, agreed
/// within 5% on 75% of their clean timings as measured and on 90% divided by it.
/// Gauges of two kinds ([`crate::run::gauge::GAUGE_KIND`]) are not compared: the pair is
/// judged as rows without a gauge are.
pub fn core_ratio(o: &Row, n: &Row) -> Option<f64> {
    let (o, n) = (o.interference.as_ref()?, n.interference.as_ref()?);
    if o.gauge_kind != n.gauge_kind {
        return None;
    }
    let a = o.core_ns.filter(|&g| g > 0.0)?;
    let b = n.core_ns.filter(|&g| g > 0.0)?;
    Some(b / a)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analyze::Estimate;
    use crate::measure::{JobLabel, Status, Suite};

    fn row(wet: f64) -> Row {
        let label = JobLabel::for_test(1, "p", "s.svg", Suite::Render);
        let mut r = Row::failed(label, &Status::Ok, None);
        r.wet = Some(Estimate {
            n: 20,
            min: wet - 2.0,
            median: wet,
            mean: wet,
            p95: wet + 2.0,
            max: wet + 3.0,
            stddev: 1.0,
            median_ci_low: wet - 1.0,
            median_ci_high: wet + 1.0,
            outliers: 0,
        });
        r.frames_ns = vec![wet as u64; 20];
        r
    }

    /// compare's defaults (5%, 0.05 points), noisy rows not judged.
    fn thresholds(raw_speed: bool) -> Thresholds {
        Thresholds {
            time: 0.05,
            accuracy_pct: 0.05,
            resamples: 200,
            judge_noisy: false,
            raw_speed,
        }
    }

    fn verdict_of(old: [f64; 2], new: [f64; 2]) -> Verdict {
        let (mut a, mut b) = (vec![row(old[0])], vec![row(new[0])]);
        join_sittings(&mut a, vec![row(old[1])]);
        join_sittings(&mut b, vec![row(new[1])]);
        let th = thresholds(false);
        let c = compare(&a, &b, th);
        assert_eq!(c.timings.len(), 1);
        c.timings[0].verdict
    }

    #[test]
    fn runs_joined_as_sittings_are_judged_on_intervals_that_span_them() {
        // Each side's two runs differ by 4% and 6%: within what repeats, unchanged.
        assert_eq!(
            verdict_of([100.0, 104.0], [98.0, 104.0]),
            Verdict::Unchanged
        );
        // A 30% slowdown beyond both sides' spans is still found.
        assert_eq!(verdict_of([100.0, 104.0], [130.0, 133.0]), Verdict::Slower);
        assert_eq!(verdict_of([130.0, 133.0], [100.0, 104.0]), Verdict::Faster);
    }

    #[test]
    fn rows_on_cores_of_other_speed_are_not_judged_and_the_host_probe_is_not_asked() {
        use crate::measure::records::Interference;
        let on = |core_ns: Option<f64>, compute_ns: f64| {
            let mut r = row(100.0);
            r.interference = Some(Interference {
                memory_ns: Some(100.0),
                compute_ns: Some(compute_ns),
                core_ns,
                ..Interference::for_test()
            });
            r
        };
        // Cores at 8.3 and 14.1 us: a different speed, whatever the host's probe says.
        assert!(machine_differs(
            &on(Some(8_300.0), 3e5),
            &on(Some(14_100.0), 3e5)
        ));
        // The same core speed: the host's probe (another virtual CPU) differing says nothing.
        assert!(!machine_differs(
            &on(Some(8_300.0), 3e5),
            &on(Some(8_600.0), 5e5)
        ));
        // Rows without a gauge fall back on the host's probes.
        assert!(machine_differs(&on(None, 3e5), &on(None, 5e5)));
        assert!(!machine_differs(&on(None, 3e5), &on(None, 3.1e5)));
    }

    #[test]
    fn a_timing_is_judged_at_equal_core_speed_unless_raw_speed() {
        use crate::measure::records::Interference;
        let on = |wet: f64, core_ns: f64| {
            let mut r = row(wet);
            r.interference = Some(Interference {
                core_ns: Some(core_ns),
                ..Interference::for_test()
            });
            r
        };
        let judge = |raw_speed: bool, old: &Row, new: &Row| {
            let th = thresholds(raw_speed);
            let c = compare(std::slice::from_ref(old), std::slice::from_ref(new), th);
            (c.timings[0].verdict, c.timings[0].core)
        };
        // 8% slower on a core whose gauge read 7% slower: the plugin did not change.
        let (old, new) = (on(100.0, 8_000.0), on(108.0, 8_560.0));
        let (v, core) = judge(false, &old, &new);
        assert_eq!(v, Verdict::Unchanged);
        assert!((core.unwrap() - 1.07).abs() < 1e-9);
        assert_eq!(judge(true, &old, &new).0, Verdict::Slower);
        // The same time on a core whose gauge read 6% faster: as measured it is unchanged,
        // and a change must count both ways.
        let (old, new) = (on(100.0, 8_000.0), on(100.0, 7_520.0));
        assert_eq!(judge(false, &old, &new).0, Verdict::Unchanged);
        // 20% slower on the same core is slower either way.
        let new = on(120.0, 8_000.0);
        assert_eq!(judge(false, &old, &new).0, Verdict::Slower);
        assert_eq!(judge(true, &old, &new).0, Verdict::Slower);
        // A gauge of another kind (an older host's) is not a core speed to divide by.
        let (old, mut new) = (on(100.0, 8_000.0), on(108.0, 5_000.0));
        new.interference.as_mut().unwrap().gauge_kind = Some(2);
        assert_eq!(core_ratio(&old, &new), None);
        assert!(!machine_differs(&old, &new));
        assert_eq!(judge(false, &old, &new), (Verdict::Slower, None));
        // Rows joined from sittings are judged at their sittings' mean gauge.
        let (mut old, mut new) = (on(100.0, 8_000.0), on(108.0, 8_560.0));
        join_sittings(std::slice::from_mut(&mut old), vec![on(100.0, 8_000.0)]);
        join_sittings(std::slice::from_mut(&mut new), vec![on(108.0, 8_560.0)]);
        let (v, core) = judge(false, &old, &new);
        assert_eq!(v, Verdict::Unchanged);
        assert!((core.unwrap() - 1.07).abs() < 1e-9);
        assert_eq!(
            new.sittings.as_ref().unwrap().core_ns,
            vec![8_560.0, 8_560.0]
        );
        // 15% slower at a mean gauge 3.5% slower (8,560 and 8,000 ns) is still slower.
        let mut new = on(115.0, 8_560.0);
        join_sittings(std::slice::from_mut(&mut new), vec![on(115.0, 8_000.0)]);
        let (v, core) = judge(false, &old, &new);
        assert_eq!(v, Verdict::Slower);
        assert!((core.unwrap() - 1.035).abs() < 1e-9);
        // A sitting without a gauge leaves the joined row without one: judged as measured.
        let mut new = on(108.0, 8_560.0);
        let mut bare = on(108.0, 8_560.0);
        bare.interference = None;
        join_sittings(std::slice::from_mut(&mut new), vec![bare]);
        assert!(new.sittings.as_ref().unwrap().core_ns.is_empty());
    }

    #[test]
    fn many_timings_not_judged_for_noise_point_at_check_machine() {
        let th = thresholds(false);
        let one = |verdict| TimingChange {
            job: "resvg / a.svg".into(),
            metric: "wet",
            old_ns: 1e6,
            new_ns: 1e6,
            change: Change {
                ratio: 1.0,
                low: 0.9,
                high: 1.1,
            },
            core: None,
            verdict,
        };
        let mut c = Comparison {
            timings: vec![one(Verdict::Noisy), one(Verdict::Unchanged)],
            ..Comparison::default()
        };
        let text = render(&c, th, false);
        assert!(text.contains("1 of 2 timings not judged for noise: `host check-machine`"));
        assert!(text
            .lines()
            .last()
            .unwrap()
            .starts_with("compared 2 timings"));
        c.timings = (0..10).map(|_| one(Verdict::Unchanged)).collect();
        assert!(!render(&c, th, false).contains("check-machine"));
    }
}
