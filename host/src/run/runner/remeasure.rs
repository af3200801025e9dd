//! Jobs measured again. `--sittings N`: every timed job measured in N sittings, each a whole
//! pass of the run after the one before, merged into one row whose intervals span them (see
//! [`crate::measure::sittings`]). `--short-sittings N` (2 by default): the render and
//! tessellation jobs whose samples are short ([`SHORT_MS`]) in at least N, the tiny ones
//! ([`TINY_MS`]) in N+1 where N is 2 or more: theirs are taken
//! within a second or less, the VM this was built on has slow stretches of about that length
//! that no gauge sees, and a worker process keeps a speed of its own, so one sitting's
//! interval says little about the next run's. The long render jobs ([`is_long_render`]) get
//! those sittings too, the later ones at half the job budget: their samples span a second,
//! which a slow stretch can still cover. Each sitting runs in fresh workers; a row left with
//! fewer clean sittings than planned (noisy ones left out, or all of them noisy) gets up to
//! two make-up sittings, and is `noisy` when it is still left with one clean sitting of two or
//! more planned ([`too_few_sittings`]).
//!
//! `--remeasure-noisy`: each job flagged `noisy` measured once more at the end of the run.
//! A clean second measurement replaces the first (and the rows that reuse it, such as the
//! sweep's default point); a noisy one leaves the first standing. Either way the row says so
//! in `remeasured`, and `measurements.jsonl` gets the final row as a later line for the job.
//!
//! Before either, and again after, [`rejudge`] judges every row's core against the whole
//! run's fastest speed.

use super::Runner;
use crate::measure::{Row, Suite};
use crate::run::event::{Event, Reporter};
use crate::run::plan::Job;
use std::cell::RefCell;
use std::collections::HashMap;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

/// A render or tessellation job is short when each of its timed series' medians is under this
/// many milliseconds (see `--short-sittings`).
pub const SHORT_MS: f64 = 10.0;

/// Whether `row` is a short job: a render or tessellation row whose timed series' medians are
/// all under [`SHORT_MS`].
pub fn is_short(row: &Row) -> bool {
    all_under(row, SHORT_MS)
}

/// A short job is tiny when each of its timed series' medians is under this many ms: one
/// sitting more than `--short-sittings` (2 or more), since a fresh worker gives microsecond
/// frames a speed of its own no gauge sees (resvg on a 1e-3 px sliver: 25 to 45 us).
pub const TINY_MS: f64 = 1.0;

/// A tiny job's sitting past `--short-sittings` takes the job budget over this: it is there
/// to sample one more worker process's speed, and its samples take microseconds.
pub const TINY_SITTING_SHARE: u64 = 4;

/// Whether `row` is a tiny job ([`TINY_MS`]).
pub fn is_tiny(row: &Row) -> bool {
    all_under(row, TINY_MS)
}

/// Whether `row` is a render or tessellation row whose timed series' medians are all under
/// `ms` milliseconds.
fn all_under(row: &Row, ms: f64) -> bool {
    let series = [&row.wet, &row.dry, &row.tessellate];
    matches!(row.label.suite, Suite::Render | Suite::Tessellate)
        && series.iter().any(|e| e.is_some())
        && series
            .iter()
            .filter_map(|e| e.as_ref())
            .all(|e| e.median < ms * 1e6)
}

/// The sittings `row` is planned in: `every` (`--sittings`), at least `short`
/// (`--short-sittings`) for a short or long render job, and one more than that for a tiny one
/// where `short` is 2 or more. With `bonus` false, without that one more: the sittings a row
/// is made up to (a tiny row with one of its three left out has the two of a short one).
pub fn planned_sittings(row: &Row, every: u32, short: u32, bonus: bool) -> u32 {
    let short = if bonus && short >= 2 && is_tiny(row) {
        short + 1
    } else if is_short(row) || is_long_render(row) {
        short
    } else {
        1
    };
    every.max(short)
}

/// A render job is long when it is not short ([`is_short`]) and did not run on a software
/// adapter (whose frames are llvmpipe's, a quarter of the budget and seconds a frame): its
/// second sitting (`--short-sittings`) takes half the job budget
/// ([`LONG_SITTING_SHARE`]).
pub fn is_long_render(row: &Row) -> bool {
    row.label.suite == Suite::Render
        && (row.wet.is_some() || row.dry.is_some())
        && !is_short(row)
        && crate::run::plan::software_adapter(&row.device).is_none()
}

/// A long render job's later sittings take the job budget over this.
pub const LONG_SITTING_SHARE: u64 = 2;

impl Runner<'_> {
    /// Measures every timed, measured row of `rows` in `self.options.sittings - 1` more
    /// passes, the short ones and the long render ones ([`is_long_render`], at part of the
    /// budget) in at least `self.options.short_sittings - 1`; returns whether the run was
    /// interrupted, and whether anything was measured again.
    pub(super) fn more_sittings(
        &mut self,
        jobs: &[Job],
        rows: &mut [Row],
        reporter: &mut dyn Reporter,
    ) -> (bool, bool) {
        // (row, the sittings it is planned in, and made up to)
        let (every, short) = (self.options.sittings, self.options.short_sittings);
        let timed: Vec<(usize, u32, u32)> = (0..rows.len())
            .filter(|&i| {
                let r = &rows[i];
                r.is_ok()
                    && !r.is_reused()
                    && (r.wet.is_some() || r.dry.is_some() || r.tessellate.is_some())
            })
            .map(|i| {
                let plan = |bonus| planned_sittings(&rows[i], every, short, bonus);
                (i, plan(true), plan(false))
            })
            .collect();
        // The short jobs' sittings measure a long render job at part of its budget.
        let long: Vec<_> = timed
            .iter()
            .filter(|&&(i, _, _)| is_long_render(&rows[i]))
            .map(|&(i, _, _)| rows[i].label.job)
            .collect();
        // The jobs at a share of their budget: those of `only`, or all.
        let at_share = |only: Option<&[crate::run::protocol::JobId]>, share: u64| {
            let at = |j: &Job| {
                let mut j = j.clone();
                if only.is_none_or(|ids| ids.contains(&j.label.job)) {
                    let mut n = j.samples.unwrap_or(self.options.samples);
                    n.budget_ms /= share;
                    j.samples = Some(n);
                }
                j
            };
            jobs.iter().map(at).collect::<Vec<_>>()
        };
        let part: std::borrow::Cow<[Job]> = if long.is_empty() {
            jobs.into()
        } else {
            at_share(Some(&long), LONG_SITTING_SHARE).into()
        };
        let most = timed.iter().map(|&(_, n, _)| n).max().unwrap_or(1);
        // The tiny jobs' sitting (where planned), the only jobs it measures, at part of budget.
        let tiny = (most > every.max(short)).then(|| at_share(None, TINY_SITTING_SHARE));
        // Each sitting as measured of the jobs planned in three or more (two are kept at
        // least), so that those on a slower core can be left out whatever their order.
        let three: Vec<_> = timed
            .iter()
            .filter(|&&(_, planned, _)| planned >= 3)
            .map(|&(i, _, _)| rows[i].label.job)
            .collect();
        let sittings_of: RefCell<HashMap<_, Vec<Row>>> = RefCell::default();
        let merge = |row: &mut Row, again: Row| {
            if three.contains(&row.label.job) {
                sittings_of
                    .borrow_mut()
                    .entry(row.label.job)
                    .or_insert_with(|| vec![row.clone()])
                    .push(again.clone());
            }
            crate::measure::sittings::merge(row, again);
        };
        let mut measured = false;
        for sitting in 2..=most {
            let picked: Vec<usize> = timed
                .iter()
                .filter(|&&(_, planned, _)| sitting <= planned)
                .map(|&(i, _, _)| i)
                .collect();
            if picked.is_empty() {
                break;
            }
            let (why, sitting_jobs) = if sitting <= every {
                (
                    format!("sitting {sitting} of {every}, in fresh workers"),
                    jobs,
                )
            } else {
                let why = if sitting <= short {
                    format!(
                        "the short jobs' sitting {sitting} of {short}, in fresh workers; \
                         --short-sittings: samples under {SHORT_MS} ms, and longer frames at 1/\
                         {LONG_SITTING_SHARE} of the budget"
                    )
                } else {
                    format!(
                        "the tiny jobs' sitting {sitting}, in fresh workers: samples under \
                         {TINY_MS} ms get one more than --short-sittings, at 1/\
                         {TINY_SITTING_SHARE} of the budget"
                    )
                };
                (
                    why,
                    if sitting <= short {
                        &*part
                    } else {
                        tiny.as_deref().unwrap_or(jobs)
                    },
                )
            };
            measured = true;
            // Each sitting in fresh workers: a process keeps its heap's physical pages, and
            // with them a speed of its own (resvg's dry samples sat at 44 or 48 us by the
            // process, 8% apart, on the VM this was built on).
            self.retire_workers();
            let pass = self.again(sitting_jobs, rows, &picked, &why, reporter, None, merge);
            if pass == Pass::Interrupted {
                return (true, measured);
            }
        }
        // Make-up sittings for the rows left with fewer clean sittings than planned (a noisy
        // one has none), once the merged rows are judged against the whole run's fastest
        // core: up to MAKEUPS passes, a slow stretch of a few seconds being past by then. A
        // pass gives up after GIVE_UP make-ups in a row measured while other processes kept
        // the machine busy: that has not passed, and measuring on under it only costs time;
        // and no further pass follows one whose make-ups were mostly noisy too.
        if measured {
            rejudge(rows, reporter);
        }
        // On a VM in a slow stretch for minutes most make-ups come out noisy too: they get a
        // share of the run's time so far, and the rows left stay noisy.
        let budget = makeup_budget(self.started.map_or(Duration::ZERO, |t| t.elapsed()));
        let limits = Limits {
            give_up: GIVE_UP,
            deadline: Instant::now() + budget,
            budget,
        };
        for pass in 1..=MAKEUPS {
            let makeup: Vec<usize> = timed
                .iter()
                .filter(|&&(i, _, needed)| clean_sittings(&rows[i]) < needed as usize)
                .map(|&(i, _, _)| i)
                .collect();
            if makeup.is_empty() {
                break;
            }
            let why = format!(
                "make-up sitting {pass} of at most {MAKEUPS}: sittings were measured under \
                 interference"
            );
            self.retire_workers();
            let makeup_jobs = if every >= 2 { jobs } else { &*part };
            match self.again(
                makeup_jobs,
                rows,
                &makeup,
                &why,
                reporter,
                Some(limits),
                merge,
            ) {
                Pass::Interrupted => return (true, measured),
                Pass::GaveUp | Pass::OutOfTime => break,
                // Most make-ups noisy too: the machine has not settled, and another pass
                // would mostly cost time.
                Pass::Done { measured: m, noisy } if !settled(m, noisy) && pass < MAKEUPS => {
                    let message = format!(
                        "{why}: {noisy} of its {m} make-ups were measured under interference \
                         too; no further pass"
                    );
                    reporter.event(&Event::Warned { message: &message });
                    break;
                }
                Pass::Done { .. } => {}
            }
        }
        // Sittings on a core over SLOW_SITTING slower than their job's fastest are left out
        // where two others are not; the rows replace those reported.
        let sittings_of = sittings_of.into_inner();
        for &(i, _, _) in &timed {
            let sittings = sittings_of.get(&rows[i].label.job);
            let Some(sittings) = sittings.filter(|_| rows[i].noisy.is_none()) else {
                continue;
            };
            if let Some(t) = crate::measure::sittings::without_slow(&rows[i], sittings) {
                rows[i] = t;
                report_with_reusers(jobs, rows, i, reporter, true);
            }
        }
        // A verdict on rows already reported: they replace those (not jobs finished again).
        for &(i, planned, _) in &timed {
            if let Some(why) = too_few_sittings(&rows[i], planned) {
                rows[i].noisy = Some(why);
                report_with_reusers(jobs, rows, i, reporter, true);
            }
        }
        (false, measured)
    }

    /// Re-measures the noisy rows among `rows`; `true` when the run was interrupted.
    pub(super) fn remeasure(
        &mut self,
        jobs: &[Job],
        rows: &mut [Row],
        reporter: &mut dyn Reporter,
    ) -> bool {
        let noisy: Vec<usize> = (0..rows.len())
            .filter(|&i| {
                let r = &rows[i];
                r.noisy.is_some() && r.is_ok() && !r.is_reused()
            })
            .collect();
        if noisy.is_empty() {
            return false;
        }
        let why = "noisy, --remeasure-noisy";
        let pass = self.again(jobs, rows, &noisy, why, reporter, None, |row, mut again| {
            let first = row.noisy.clone().unwrap_or_default();
            if again.is_ok() && again.noisy.is_none() {
                again.remeasured =
                    Some(format!("second measurement; the first was noisy: {first}"));
                *row = again;
            } else {
                let why = again
                    .noisy
                    .clone()
                    .unwrap_or_else(|| format!("it ended {}", again.status));
                row.remeasured = Some(format!("measured again, which was no better: {why}"));
            }
        });
        pass == Pass::Interrupted
    }

    /// One more pass over the jobs of `rows[picked]`: each measured again and folded into its
    /// row by `fold`, which is reported again with the rows reusing it. With `give_up`, the
    /// pass stops after that many measurements in a row came out noisy while other processes
    /// kept the machine busy.
    #[allow(clippy::too_many_arguments)]
    fn again(
        &mut self,
        jobs: &[Job],
        rows: &mut [Row],
        picked: &[usize],
        why: &str,
        reporter: &mut dyn Reporter,
        limits: Option<Limits>,
        fold: impl Fn(&mut Row, Row),
    ) -> Pass {
        // Each finished row is reported again, and so are the rows reusing it.
        let reported = picked.iter().map(|&i| 1 + reusing(jobs, &rows[i])).sum();
        reporter.event(&Event::Remeasuring {
            jobs: reported,
            why: why.to_string(),
        });
        let (mut noisy_in_a_row, mut measured, mut noisy) = (0, 0, 0);
        for &i in picked {
            if self.options.interrupt.load(Ordering::SeqCst) {
                return Pass::Interrupted;
            }
            if let Some(l) = limits.filter(|l| Instant::now() >= l.deadline) {
                let message = format!(
                    "{why}: stopped at the make-ups' time budget ({:.1} s, a {MAKEUP_SHARE_TEXT} of \
                     the run's time before them); {} rows not made up stay as measured",
                    l.budget.as_secs_f64(),
                    picked.len() - measured
                );
                reporter.event(&Event::Warned { message: &message });
                return Pass::OutOfTime;
            }
            let id = rows[i].label.job;
            let Some(job) = jobs.iter().find(|j| j.label.job == id) else {
                continue;
            };
            reporter.event(&Event::JobStarted {
                job: id,
                title: format!("{} / {} ({why})", job.label.plugin, job.label.scene),
            });
            let Some(row) = self.measure(job, None, reporter) else {
                return Pass::Interrupted;
            };
            measured += 1;
            noisy += usize::from(row.noisy.is_some());
            noisy_in_a_row = if row.noisy.is_some() && others_busy(&row) {
                noisy_in_a_row + 1
            } else {
                0
            };
            fold(&mut rows[i], row);
            report_with_reusers(jobs, rows, i, reporter, false);
            if limits.is_some_and(|l| noisy_in_a_row >= l.give_up) {
                let message = format!(
                    "{why}: stopped after {noisy_in_a_row} measurements in a row while other \
                     processes kept the machine busy (the interference goes on)"
                );
                reporter.event(&Event::Warned { message: &message });
                return Pass::GaveUp;
            }
        }
        Pass::Done { measured, noisy }
    }
}

/// Whether other processes kept the machine busy during `row`'s job. That goes on for as
/// long as they run; a slow stretch of the virtual CPU passes within seconds.
fn others_busy(row: &Row) -> bool {
    row.interference
        .as_ref()
        .is_some_and(|i| i.others_cores >= crate::run::noise::OTHERS_CORES)
}

/// How a pass of [`Runner::again`] ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Pass {
    /// Every picked job was measured again: how many, and how many of those noisy.
    Done {
        /// Jobs measured.
        measured: usize,
        /// Of those, measured noisy.
        noisy: usize,
    },
    /// The run was interrupted.
    Interrupted,
    /// Too many measurements in a row came out noisy under other processes' work.
    GaveUp,
    /// The make-ups' time budget ran out.
    OutOfTime,
}

/// What ends a make-up pass early: `give_up` noisy make-ups in a row under other processes'
/// work, or the `deadline` (`budget` after the make-ups began).
#[derive(Clone, Copy, Debug)]
struct Limits {
    give_up: usize,
    deadline: Instant,
    budget: Duration,
}

/// The make-ups' share of the run's time before them.
const MAKEUP_SHARE: u32 = 4;
const MAKEUP_SHARE_TEXT: &str = "quarter";

/// The time the make-ups of a run that took `before` until them may take: a
/// [`MAKEUP_SHARE`]th of it, and 2 s at least (a short run's few rows).
fn makeup_budget(before: Duration) -> Duration {
    (before / MAKEUP_SHARE).max(Duration::from_secs(2))
}

/// Whether a make-up pass of `measured` jobs, `noisy` of them measured under interference,
/// says the machine has settled enough for another: at least half came out clean.
fn settled(measured: usize, noisy: usize) -> bool {
    noisy * 2 <= measured
}

/// Make-up passes at most, for rows left with fewer clean sittings than planned.
const MAKEUPS: u32 = 2;

/// A make-up pass stops after this many make-ups in a row came out noisy while other
/// processes kept the machine busy.
const GIVE_UP: usize = 3;

/// Why `row`, planned in `planned` sittings, is noisy for lack of clean ones: those measured
/// under interference were left out beside a clean one (see [`crate::measure::sittings::merge`]),
/// and fewer than two are left, so its interval spans one sitting, which is what the sittings
/// were planned to get past. `None` when it has two or more, or is noisy already.
pub fn too_few_sittings(row: &Row, planned: u32) -> Option<String> {
    let s = row.sittings.as_ref().filter(|_| row.noisy.is_none())?;
    (planned >= 2 && clean_sittings(row) < 2).then(|| {
        format!(
            "{} of its {} sittings measured under interference (left out): its interval spans \
             one sitting",
            s.left_out,
            s.left_out as usize + s.count()
        )
    })
}

/// How many clean sittings `row`'s estimates hold, where it was measured under interference:
/// none for a noisy row measured in sittings, those left after its noisy ones were left out
/// otherwise (`usize::MAX` for a row measured once, or with none left out: nothing to make
/// up).
fn clean_sittings(row: &Row) -> usize {
    match &row.sittings {
        Some(_) if row.noisy.is_some() => 0,
        Some(s) if s.left_out > 0 => s.count(),
        _ => usize::MAX,
    }
}

/// How many rows reuse `row` (the sweep's default point reuses the render row).
fn reusing(jobs: &[Job], row: &Row) -> usize {
    jobs.iter()
        .filter(|j| j.same_as == Some(row.label.job))
        .count()
}

/// Reports `rows[i]` finished again, and the rows reusing it, which take its measurement.
fn report_with_reusers(
    jobs: &[Job],
    rows: &mut [Row],
    i: usize,
    reporter: &mut dyn Reporter,
    rejudged: bool,
) {
    let report = |reporter: &mut dyn Reporter, row: &Row| match rejudged {
        true => reporter.event(&Event::Rejudged { row }),
        false => reporter.event(&Event::JobFinished { row }),
    };
    report(reporter, &rows[i]);
    let id = rows[i].label.job;
    for reuser in jobs.iter().filter(|j| j.same_as == Some(id)) {
        let Some(k) = rows.iter().position(|r| r.label.job == reuser.label.job) else {
            continue;
        };
        let row = rows[i].reused_as(&reuser.label);
        report(reporter, &row);
        rows[k] = row;
    }
}

/// Judges the rows' cores again against the whole run's fastest speed
/// ([`crate::run::noise::rejudge_cores`]), reports each row whose verdict changed, and says how
/// many became noisy or clean in one line.
pub(super) fn rejudge(rows: &mut [Row], reporter: &mut dyn Reporter) {
    let before: Vec<bool> = rows.iter().map(|r| r.noisy.is_some()).collect();
    let (changed, base) = crate::run::noise::rejudge_cores(rows);
    for &k in &changed {
        reporter.event(&Event::Rejudged { row: &rows[k] });
    }
    let now = |k: &&usize| rows[**k].noisy.is_some();
    let flagged = changed.iter().filter(|k| !before[**k] && now(k)).count();
    let cleared = changed.iter().filter(|k| before[**k] && !now(k)).count();
    if let (Some(base), true) = (base, flagged + cleared > 0) {
        reporter.event(&Event::Warned {
            message: &format!(
                "noise: judged again against the whole run's fastest core ({:.1} us a burst; \
                 each job was judged against the jobs before it): {flagged} more rows noisy, \
                 {cleared} no longer",
                base / 1000.0
            ),
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analyze::Estimate;
    use crate::measure::records::Sittings;
    use crate::measure::{JobLabel, Status};

    fn est(median: f64) -> Estimate {
        Estimate {
            n: 10,
            min: median,
            median,
            mean: median,
            p95: median,
            max: median,
            stddev: 0.0,
            median_ci_low: median,
            median_ci_high: median,
            outliers: 0,
        }
    }

    fn row(suite: Suite, wet_ms: f64, dry_ms: Option<f64>) -> Row {
        let label = JobLabel::for_test(1, "p", "s.svg", suite);
        let mut r = Row::failed(label, &Status::Ok, None);
        r.wet = Some(est(wet_ms * 1e6));
        r.dry = dry_ms.map(|d| est(d * 1e6));
        r
    }

    #[test]
    fn short_jobs_are_render_and_tessellation_rows_under_the_bound() {
        assert!(is_short(&row(Suite::Render, 0.05, Some(0.1))));
        // One series over the bound makes the job long.
        assert!(!is_short(&row(Suite::Render, 0.05, Some(SHORT_MS + 1.0))));
        // Scaling points are fitted, not compared one by one: never short.
        assert!(!is_short(&row(Suite::Scaling, 0.05, None)));
        // A row with no timed series is not a job to measure again.
        let mut bare = row(Suite::Render, 0.05, None);
        bare.wet = None;
        assert!(!is_short(&bare));
    }

    #[test]
    fn tiny_jobs_get_one_sitting_more_and_are_made_up_to_the_short_ones() {
        let tiny = row(Suite::Render, 0.03, Some(0.05));
        let short = row(Suite::Render, 2.0, Some(0.05));
        let long = row(Suite::Render, 21.0, None);
        let scaling = row(Suite::Scaling, 0.03, None);
        assert!(is_tiny(&tiny) && !is_tiny(&short) && is_short(&short));
        // (every, short, with the tiny jobs' one more) -> sittings
        let plan = |r: &Row, every, short, bonus| planned_sittings(r, every, short, bonus);
        assert_eq!(plan(&tiny, 1, 2, true), 3);
        assert_eq!(plan(&tiny, 1, 2, false), 2);
        assert_eq!(plan(&short, 1, 2, true), 2);
        assert_eq!(plan(&long, 1, 2, true), 2);
        assert_eq!(plan(&scaling, 1, 2, true), 1);
        // Measured once (fixed counts, --short-sittings 1): no tiny sitting either.
        assert_eq!(plan(&tiny, 1, 1, true), 1);
        // --sittings N is every job's floor.
        assert_eq!(plan(&scaling, 3, 2, true), 3);
        assert_eq!(plan(&tiny, 4, 2, true), 4);
    }

    #[test]
    fn a_row_left_with_one_clean_sitting_of_two_is_noisy() {
        let mut r = row(Suite::Render, 0.05, None);
        r.sittings = Some(Sittings {
            wet_ns: vec![50_000.0],
            left_out: 1,
            ..Sittings::default()
        });
        let why = too_few_sittings(&r, 2).expect("one clean sitting of two planned");
        assert!(why.contains("1 of its 2 sittings"), "{why}");
        assert_eq!(clean_sittings(&r), 1);
        // Planned once (`--short-sittings 1`): nothing was missed.
        assert_eq!(too_few_sittings(&r, 1), None);
        // Two clean sittings beside a third left out hold up.
        r.sittings.as_mut().unwrap().wet_ns.push(51_000.0);
        assert_eq!(too_few_sittings(&r, 3), None);
        // Noisy already: its own reason stands, and it has no clean sitting to count: a
        // make-up sitting is due.
        r.sittings.as_mut().unwrap().wet_ns.pop();
        r.noisy = Some("other processes used 90% of a core during the job".into());
        assert_eq!(too_few_sittings(&r, 2), None);
        assert_eq!(clean_sittings(&r), 0);
        // Measured once, as planned: nothing to make up.
        let mut once = row(Suite::Render, 0.05, None);
        assert_eq!(clean_sittings(&once), usize::MAX);
        once.noisy = r.noisy.clone();
        assert_eq!(clean_sittings(&once), usize::MAX);
    }

    #[test]
    fn the_sittings_count_in_the_reason_counts_those_left_out() {
        // Three sittings measured (two, and a make-up), two of them left out.
        let mut r = row(Suite::Render, 0.05, None);
        r.sittings = Some(Sittings {
            wet_ns: vec![50_000.0],
            left_out: 2,
            ..Sittings::default()
        });
        let why = too_few_sittings(&r, 2).unwrap();
        assert!(why.starts_with("2 of its 3 sittings"), "{why}");
    }

    #[test]
    fn long_render_jobs_off_software_adapters_get_a_part_sitting() {
        let long = row(Suite::Render, 21.0, Some(26.0));
        assert!(is_long_render(&long) && !is_short(&long));
        // Short ones have their own sittings; tessellation and sweep rows are measured once.
        assert!(!is_long_render(&row(Suite::Render, 0.3, Some(0.4))));
        assert!(!is_long_render(&row(Suite::Tessellate, 21.0, None)));
        assert!(!is_long_render(&row(Suite::Sweep, 21.0, None)));
        // llvmpipe's frames: a quarter of the budget already, seconds a frame.
        let mut soft = long.clone();
        soft.device
            .insert("adapter".into(), "llvmpipe (LLVM 15.0.6, 256 bits)".into());
        assert!(!is_long_render(&soft));
    }

    #[test]
    fn a_second_make_up_pass_follows_only_a_mostly_clean_first() {
        // Most of a pass's make-ups noisy again: the machine has not settled.
        assert!(!settled(63, 54));
        assert!(settled(24, 10));
        assert!(settled(4, 2));
        assert!(settled(0, 0));
    }

    #[test]
    fn make_ups_take_a_quarter_of_the_run_before_them_and_two_seconds_at_least() {
        // A 36 s run before its make-ups on a VM in a slow stretch: 9 s more at most.
        assert_eq!(
            makeup_budget(Duration::from_secs(36)),
            Duration::from_secs(9)
        );
        assert_eq!(
            makeup_budget(Duration::from_secs(1)),
            Duration::from_secs(2)
        );
    }

    #[test]
    fn only_other_processes_work_ends_a_make_up_pass() {
        use crate::measure::records::Interference;
        let mut r = row(Suite::Render, 0.05, None);
        r.interference = Some(Interference {
            others_cores: 0.9,
            ..Interference::for_test()
        });
        assert!(others_busy(&r));
        // A slow core (the VM's slow stretch) passes: the pass goes on.
        r.interference = Some(Interference {
            others_cores: 0.01,
            core_ns: Some(14_000.0),
            ..Interference::for_test()
        });
        assert!(!others_busy(&r));
        r.interference = None;
        assert!(!others_busy(&r));
    }
}
