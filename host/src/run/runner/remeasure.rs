//! Jobs measured again. `--sittings N`: every timed job measured in N sittings, each a whole
//! pass of the run after the one before, merged into one row whose intervals span them (see
//! [`crate::measure::sittings`]).
//!
//! `--remeasure-noisy`: each job flagged `noisy` measured once more at the end of the run.
//! A clean second measurement replaces the first (and the rows that reuse it, such as the
//! sweep's default point); a noisy one leaves the first standing. Either way the row says so
//! in `remeasured`, and `measurements.jsonl` gets the final row as a later line for the job.
//!
//! Before either, and again after, [`rejudge`] judges every row's core against the whole
//! run's fastest speed.

use super::Runner;
use crate::measure::Row;
use crate::run::event::{Event, Reporter};
use crate::run::plan::Job;
use std::sync::atomic::Ordering;

impl Runner<'_> {
    /// Measures every timed, measured row of `rows` in `self.options.sittings - 1` more
    /// passes; `true` when the run was interrupted.
    pub(super) fn more_sittings(
        &mut self,
        jobs: &[Job],
        rows: &mut [Row],
        reporter: &mut dyn Reporter,
    ) -> bool {
        let timed: Vec<usize> = (0..rows.len())
            .filter(|&i| {
                let r = &rows[i];
                r.is_ok()
                    && !r.is_reused()
                    && (r.wet.is_some() || r.dry.is_some() || r.tessellate.is_some())
            })
            .collect();
        let n = self.options.sittings;
        (2..=n).any(|sitting| {
            let why = format!("sitting {sitting} of {n}");
            self.again(
                jobs,
                rows,
                &timed,
                &why,
                reporter,
                crate::measure::sittings::merge,
            )
        })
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
