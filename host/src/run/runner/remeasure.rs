//! Jobs measured again. `--sittings N`: every timed job measured in N sittings, each a whole
//! pass of the run after the one before, merged into one row whose intervals span them (see
//! [`crate::measure::sittings`]). `--short-sittings N` (2 by default): the render and
//! tessellation jobs whose samples are short ([`SHORT_MS`]) in at least N: theirs are taken
//! within a second or less, the VM this was built on has slow stretches of about that length
//! that no gauge sees, and a worker process keeps a speed of its own, so one sitting's
//! interval says little about the next run's. Each sitting runs in fresh workers; a row whose
//! noisy sittings were left out gets one make-up sitting, and is `noisy` when it is still left
//! with one clean sitting of two or more planned ([`too_few_sittings`]).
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
use std::sync::atomic::Ordering;

/// A render or tessellation job is short when each of its timed series' medians is under this
/// many milliseconds (see `--short-sittings`).
pub const SHORT_MS: f64 = 10.0;

/// Whether `row` is a short job: a render or tessellation row whose timed series' medians are
/// all under [`SHORT_MS`].
pub fn is_short(row: &Row) -> bool {
    let series = [&row.wet, &row.dry, &row.tessellate];
    matches!(row.label.suite, Suite::Render | Suite::Tessellate)
        && series.iter().any(|e| e.is_some())
        && series
            .iter()
            .filter_map(|e| e.as_ref())
            .all(|e| e.median < SHORT_MS * 1e6)
}

impl Runner<'_> {
    /// Measures every timed, measured row of `rows` in `self.options.sittings - 1` more
    /// passes, the short ones in at least `self.options.short_sittings - 1`; returns whether
    /// the run was interrupted, and whether anything was measured again.
    pub(super) fn more_sittings(
        &mut self,
        jobs: &[Job],
        rows: &mut [Row],
        reporter: &mut dyn Reporter,
    ) -> (bool, bool) {
        let timed: Vec<(usize, bool)> = (0..rows.len())
            .filter(|&i| {
                let r = &rows[i];
                r.is_ok()
                    && !r.is_reused()
                    && (r.wet.is_some() || r.dry.is_some() || r.tessellate.is_some())
            })
            .map(|i| (i, is_short(&rows[i])))
            .collect();
        let (every, short) = (self.options.sittings, self.options.short_sittings);
        let mut measured = false;
        for sitting in 2..=every.max(short) {
            let picked: Vec<usize> = timed
                .iter()
                .filter(|&&(_, is_short)| sitting <= every || (is_short && sitting <= short))
                .map(|&(i, _)| i)
                .collect();
            if picked.is_empty() {
                break;
            }
            let why = if sitting <= every {
                format!("sitting {sitting} of {every}, in fresh workers")
            } else {
                format!(
                    "the short jobs' sitting {sitting} of {short}, in fresh workers; \
                     --short-sittings: samples under {SHORT_MS} ms"
                )
            };
            measured = true;
            // Each sitting in fresh workers: a process keeps its heap's physical pages, and
            // with them a speed of its own (resvg's dry samples sat at 44 or 48 us by the
            // process, 8% apart, on the VM this was built on).
            self.retire_workers();
            let merge = crate::measure::sittings::merge;
            if self.again(jobs, rows, &picked, &why, reporter, merge) {
                return (true, measured);
            }
        }
        let planned = |is_short: bool| if is_short { every.max(short) } else { every };
        // One make-up sitting for the rows whose noisy sittings were left out, fewer clean
        // ones than planned being left: a slow stretch of a few seconds is past by now.
        let makeup: Vec<usize> = timed
            .iter()
            .filter(|&&(i, is_short)| clean_sittings(&rows[i]) < planned(is_short) as usize)
            .map(|&(i, _)| i)
            .collect();
        if !makeup.is_empty() {
            let why = "a make-up sitting: one was measured under interference";
            self.retire_workers();
            let merge = crate::measure::sittings::merge;
            if self.again(jobs, rows, &makeup, why, reporter, merge) {
                return (true, measured);
            }
        }
        for &(i, is_short) in &timed {
            if let Some(why) = too_few_sittings(&rows[i], planned(is_short)) {
                rows[i].noisy = Some(why);
                report_with_reusers(jobs, rows, i, reporter);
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
        self.again(jobs, rows, &noisy, why, reporter, |row, mut again| {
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
        })
    }

    /// One more pass over the jobs of `rows[picked]`: each measured again and folded into its
    /// row by `fold`, which is reported again with the rows reusing it; `true` when the run
    /// was interrupted.
    fn again(
        &mut self,
        jobs: &[Job],
        rows: &mut [Row],
        picked: &[usize],
        why: &str,
        reporter: &mut dyn Reporter,
        fold: impl Fn(&mut Row, Row),
    ) -> bool {
        // Each finished row is reported again, and so are the rows reusing it.
        let reported = picked.iter().map(|&i| 1 + reusing(jobs, &rows[i])).sum();
        reporter.event(&Event::Remeasuring {
            jobs: reported,
            why: why.to_string(),
        });
        for &i in picked {
            if self.options.interrupt.load(Ordering::SeqCst) {
                return true;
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
                return true;
            };
            fold(&mut rows[i], row);
            report_with_reusers(jobs, rows, i, reporter);
        }
        false
    }
}

/// Why `row`, planned in `planned` sittings, is noisy for lack of clean ones: those measured
/// under interference were left out beside a clean one (see [`crate::measure::sittings::merge`]),
/// and fewer than two are left, so its interval spans one sitting, which is what the sittings
/// were planned to get past. `None` when it has two or more, or is noisy already.
pub fn too_few_sittings(row: &Row, planned: u32) -> Option<String> {
    let left_out = row.sittings.as_ref()?.left_out;
    (planned >= 2 && clean_sittings(row) < 2).then(|| {
        format!(
            "{left_out} of its {planned} sittings measured under interference (left out): its \
             interval spans one sitting"
        )
    })
}

/// How many clean sittings `row`'s estimates hold, where some were left out (`usize::MAX`
/// for a row with none left out, or noisy: nothing to make up).
fn clean_sittings(row: &Row) -> usize {
    match &row.sittings {
        Some(s) if row.noisy.is_none() && s.left_out > 0 => s.count(),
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
fn report_with_reusers(jobs: &[Job], rows: &mut [Row], i: usize, reporter: &mut dyn Reporter) {
    reporter.event(&Event::JobFinished { row: &rows[i] });
    let id = rows[i].label.job;
    for reuser in jobs.iter().filter(|j| j.same_as == Some(id)) {
        let Some(k) = rows.iter().position(|r| r.label.job == reuser.label.job) else {
            continue;
        };
        let row = rows[i].reused_as(&reuser.label);
        reporter.event(&Event::JobFinished { row: &row });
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
        // Noisy already: its own reason stands.
        r.sittings.as_mut().unwrap().wet_ns.pop();
        r.noisy = Some("other processes used 90% of a core during the job".into());
        assert_eq!(too_few_sittings(&r, 2), None);
        assert_eq!(clean_sittings(&r), usize::MAX);
    }
}
