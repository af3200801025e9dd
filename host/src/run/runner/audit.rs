//! What the runner checks after a job: processes and threads a plugin left behind, what the
//! sandbox denied, the frame's accuracy against its reference, and where a scaling series
//! stops climbing.

use super::{RunOptions, Runner};
use crate::measure::{Row, Status};
use crate::run::event::{Event, Reporter};
use crate::run::plan::Job;
use std::collections::HashMap;
use std::path::PathBuf;

/// Most timed calls of one adaptive scaling or tolerance point.
const SCALING_SAMPLES: usize = 20;

/// A tessellation job's samples, budget (ms) and target interval. A scaling or tolerance
/// point is one of the dozen on a curve: adaptive, it stops at a 5% interval or 20 samples
/// (the fits' r2 and slope CIs say what that gives), as the render sweep's points do.
pub(super) fn tess_sampling(options: &RunOptions, job: &Job) -> (usize, u64, f64) {
    let adaptive = options.tess_target_ci > 0.0;
    let point = adaptive
        && matches!(
            job.label.suite,
            crate::measure::Suite::Scaling | crate::measure::Suite::Tolerance
        );
    if point {
        (
            options.tess_samples.clamp(1, SCALING_SAMPLES),
            options.tess_budget_ms,
            options.tess_target_ci.max(0.05),
        )
    } else {
        (
            options.tess_samples.max(1),
            options.tess_budget_ms,
            options.tess_target_ci,
        )
    }
}

/// A 64-bit FNV-1a hash of a frame's pixels, in hex: frames of two settings are the same
/// picture when their hashes are.
pub fn frame_hash(data: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in data {
        h ^= b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

impl Runner<'_> {
    /// The machine's speed now (see [`crate::run::noise::speed`]), in runs whose timings
    /// matter; `reuse` takes a probe under 100 ms old.
    pub(super) fn speed(&self, reuse: bool) -> Option<crate::run::noise::Speed> {
        self.options
            .timed
            .then(|| crate::run::noise::speed(reuse))
            .flatten()
    }

    /// A failure the sandbox caused, named as such (`sandbox denied reading /etc/shadow: ...`)
    /// with one line for the terminal.
    pub(super) fn sandbox_denial(
        &self,
        job: &Job,
        status: Status,
        reporter: &mut dyn Reporter,
    ) -> Status {
        let Some(policy) = self.options.sandbox.policy() else {
            return status;
        };
        let message = match &status {
            Status::Error(m) | Status::Panicked(m) | Status::UnsupportedBy(m) => m,
            _ => return status,
        };
        let Some(denial) = crate::run::sandbox::explain(message, policy) else {
            return status;
        };
        reporter.event(&Event::Warned {
            message: &format!("sandbox: {} was {denial}", job.label.plugin),
        });
        let explained = format!("sandbox {denial}: {message}");
        match status {
            Status::Panicked(_) => Status::Panicked(explained),
            _ => Status::Error(explained),
        }
    }

    /// After a job that reached a worker: processes the plugin left running are killed; a
    /// worker that keeps a core busy (a thread left spinning) is restarted and the row says
    /// so; the row records the sandbox the worker ran in.
    pub(super) fn audit(&mut self, job: &Job, row: &mut Row, reporter: &mut dyn Reporter) {
        let finished = std::mem::take(&mut self.finished);
        let sandbox = match &self.options.sandbox {
            crate::run::sandbox::Setting::On(_) => self.sandboxes.get(&job.plugin).cloned(),
            other => Some(other.short().to_string()),
        };
        if let Some(s) = sandbox {
            row.device.insert("sandbox".into(), s);
        }
        let Some(w) = self.workers.get(&job.plugin) else {
            return;
        };
        // Counting strays scans /proc: only when the worker has children or the host adopted
        // an orphan (two small reads).
        let strays = if w.group.may_have_strays() {
            w.group.kill_strays()
        } else {
            0
        };
        if strays > 0 {
            row.device.insert(
                "left_processes".into(),
                format!("{strays} (killed after the job)"),
            );
            reporter.event(&Event::Warned {
                message: &format!(
                    "{} left {strays} process{} running after {}; killed",
                    job.label.plugin,
                    if strays == 1 { "" } else { "es" },
                    job.label.scene
                ),
            });
        }
        if !finished {
            return;
        }
        // A busy thread skews timings: only jobs that time something are watched for one.
        if row.wet.is_none() && row.tessellate.is_none() {
            return;
        }
        if let Some(share) = crate::run::process::busy_after_job(&w.group) {
            let w = self.workers.remove(&job.plugin).expect("worker present");
            w.kill();
            let status = Status::LeftRunning(format!(
                "a thread kept {:.0}% of a core busy after the job returned (worker restarted)",
                share * 100.0
            ));
            reporter.event(&Event::WorkerLost {
                plugin: &job.label.plugin,
                reason: format!("{status} (job {}, {})", job.label.job, job.label.scene),
            });
            row.status = status.to_string();
            row.status_kind = status.kind();
        }
    }

    /// The last frame of a finished render job against the reference.
    pub(super) fn accuracy(
        &mut self,
        job: &Job,
        row: &mut Row,
    ) -> Option<crate::analyze::image::ImageDiff> {
        let out = crate::imagefile::read(&self.options.run_dir.join(row.image.as_ref()?)).ok()?;
        row.frame_hash = Some(frame_hash(&out.data));
        let entry = &self.scenes[job.scene];
        let reference = self
            .references
            .get(&entry.path, &entry.name, out.width, out.height)?;
        crate::analyze::image::compare(&reference, &out, 1).ok()
    }

    pub(super) fn image_path(&self, job: &Job) -> PathBuf {
        let stem = crate::scene::file_stem(&job.label.scene);
        self.options
            .run_dir
            .join("images")
            .join(&job.label.plugin)
            .join(format!("{stem}.png"))
    }

    /// Records where a scaling series passes `--scaling-call-ms`.
    pub(super) fn note_scaling_cap(&self, row: &Row, capped: &mut HashMap<String, (usize, f64)>) {
        let cap = self.options.scaling_call_ms;
        let Some((key, n)) = scaling_series(&row.label) else {
            return;
        };
        let Some(ms) = row.tessellate.as_ref().map(|t| t.median / 1e6) else {
            return;
        };
        if cap > 0.0 && ms > cap && capped.get(&key).is_none_or(|(at, _)| *at > n) {
            capped.insert(key, (n, ms));
        }
    }
}

/// A scaling job's series (plugin, primitive, knobs) and its primitive count.
pub(super) fn scaling_series(label: &crate::measure::JobLabel) -> Option<(String, usize)> {
    if label.suite != crate::measure::Suite::Scaling {
        return None;
    }
    let n = label.primitives?;
    let key = format!(
        "{}|{}|{:?}",
        label.plugin,
        label.primitive.as_deref().unwrap_or(""),
        label.knobs
    );
    Some((key, n))
}
