//! One job measured (or recorded with the status it was settled with) and its row finished:
//! the noise verdict, the audit, the scene's parse times, the wall time and the monitors.

use super::{Lost, Runner};
use crate::measure::{Row, Status};
use crate::run::event::{Event, Reporter};
use crate::run::plan::{Job, JobKind};
use crate::run::protocol::Samples;
use std::time::Instant;

impl Runner<'_> {
    /// The finished row of `job`: measured, or with the status it was `settled` with (skipped,
    /// unsupported). `None` when the run was interrupted during it.
    pub(super) fn measure(
        &mut self,
        job: &Job,
        settled: Option<&Status>,
        reporter: &mut dyn Reporter,
    ) -> Option<Row> {
        let run_dir = self.options.run_dir.clone();
        let started = std::time::Instant::now();
        let mut core = None;
        // A tessellation job's calls, in order, for the noise verdict (a render job's frames
        // are in its row).
        let mut calls = Vec::new();
        let mut row = match settled {
            Some(status) => Row::failed(job.label.clone(), status, None),
            None => match self.execute(job) {
                Ok(Samples::Render(mut samples)) => {
                    core = samples.core;
                    let image = samples.image.take().map(|p| {
                        p.strip_prefix(&run_dir)
                            .unwrap_or(&p)
                            .to_string_lossy()
                            .into_owned()
                    });
                    let mut row = Row::measured(job.label.clone(), samples, image);
                    if self.options.accuracy {
                        row.accuracy = self.accuracy(job, &mut row);
                    }
                    row
                }
                Ok(Samples::Tessellate(samples)) => {
                    core = samples.core;
                    calls.clone_from(&samples.times_ns);
                    let scene = match job.kind {
                        JobKind::Tessellate {
                            measure_error: true,
                        } => self.scenes[job.scene]
                            .loaded
                            .as_ref()
                            .ok()
                            .map(|l| &l.scene),
                        _ => None,
                    };
                    Row::tessellated(job.label.clone(), samples, scene)
                }
                Err(Lost::Failed(status, stage)) => {
                    let status = self.sandbox_denial(job, status, reporter);
                    Row::failed(job.label.clone(), &status, Some(stage))
                }
                Err(Lost::Interrupted) => return None,
                Err(Lost::Died(status, stage)) => {
                    let status = self.sandbox_denial(job, status, reporter);
                    reporter.event(&Event::WorkerLost {
                        plugin: &job.label.plugin,
                        reason: format!("{status} (job {}, {})", job.label.job, job.label.scene),
                    });
                    Row::failed(job.label.clone(), &status, stage)
                }
            },
        };
        if settled.is_none() {
            if let Some((before, after)) = self.noise.take() {
                // Other processes busy in a job that ended under a second ago.
                let busy_before = self
                    .busy_at
                    .is_some_and(|t| t.elapsed() < std::time::Duration::from_secs(1));
                let (interference, why, busy) = crate::run::noise::judge(
                    &before,
                    &after,
                    if row.frames_ns.is_empty() {
                        &calls
                    } else {
                        &row.frames_ns
                    },
                    busy_before,
                    crate::run::noise::speed_baseline(after.speed),
                    core.map(|g| (g, crate::run::gauge::baseline(Some(g.core_ns)))),
                );
                // Kept busy by others (measurably, or short and busy after a busy job).
                self.busy_at = busy.then(Instant::now);
                row.interference = Some(interference);
                row.noisy = why;
            }
            self.audit(job, &mut row, reporter);
        }
        if let Ok(s) = &self.scenes[job.scene].loaded {
            row.parse_ns = s.parse_ns;
            row.lower_ns = s.lower_ns;
        }
        row.wall_ns = Some(started.elapsed().as_nanos() as u64);
        if let Some((samples, missed, failures)) = self.last_monitor.take() {
            for f in &failures {
                reporter.event(&Event::MonitorStopped { message: f });
            }
            row.monitor = Some(crate::run::monitor::summarize(&samples, missed, &failures));
            reporter.event(&Event::Monitored {
                row: &row,
                samples: &samples,
            });
        }
        Some(row)
    }
}
