//! Events: the runner's only way of speaking to reporters. Each variant is a past-tense fact.

use std::path::PathBuf;

use crate::measure::Row;
use crate::run::protocol::JobId;

/// Something that happened during a run.
#[derive(Debug)]
pub enum Event<'a> {
    /// The run began.
    RunStarted {
        /// The results folder.
        run_dir: &'a PathBuf,
        /// How many jobs it has.
        jobs: usize,
    },
    /// A job was handed to a worker.
    JobStarted {
        /// The job.
        job: JobId,
        /// `plugin / scene`.
        title: String,
    },
    /// Jobs are measured again: every timed one in another sitting (`--sittings`), or the
    /// ones flagged `noisy` (`--remeasure-noisy`).
    Remeasuring {
        /// How many rows will be reported again: the jobs' and the rows reusing them.
        jobs: usize,
        /// Why: `sitting 2 of 3`, `noisy`.
        why: String,
    },
    /// A finished row's noise verdict changed when the run's end judged its worker's core
    /// against the whole run's fastest speed; the row replaces the one reported before.
    Rejudged {
        /// The row.
        row: &'a Row,
    },
    /// A job's monitors were sampled (sent just before its `JobFinished`).
    Monitored {
        /// The job's row.
        row: &'a Row,
        /// Every sample.
        samples: &'a [crate::run::monitor::MonitorSample],
    },
    /// A job ended, successfully or not; its row is final.
    JobFinished {
        /// The row.
        row: &'a Row,
    },
    /// A monitor stopped during a job (its plugin crashed, hung or failed); the run goes on
    /// without it.
    MonitorStopped {
        /// Which monitor and why.
        message: &'a str,
    },
    /// A worker died or hung and will be replaced for the remaining jobs.
    WorkerLost {
        /// Renderer name.
        plugin: &'a str,
        /// Why.
        reason: String,
    },
    /// Something a user should know about a job that its status does not say on its own:
    /// what the sandbox denied, processes a plugin left behind.
    Warned {
        /// One line.
        message: &'a str,
    },
    /// The run ended.
    RunFinished {
        /// Every finished row, in job order.
        rows: &'a [Row],
        /// Whether it was interrupted before every job ran.
        interrupted: bool,
    },
}

/// Receives events.
pub trait Reporter {
    /// Handles one event. Errors are the reporter's to surface: a file reporter that cannot
    /// write keeps the first error (`FileReporter::error`) and the suite fails with it at the
    /// end, naming the incomplete results folder.
    fn event(&mut self, event: &Event<'_>);
}

/// Sends each event to several reporters in order.
pub struct Fanout<'a>(pub Vec<&'a mut dyn Reporter>);

impl Reporter for Fanout<'_> {
    fn event(&mut self, event: &Event<'_>) {
        for r in self.0.iter_mut() {
            r.event(event);
        }
    }
}
