//! What a row records about the machine around a job: the monitors' summary and other processes' interference.

use serde::{Deserialize, Serialize};

/// What the monitors saw during one job.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct MonitorSummary {
    /// Samples taken.
    pub samples: usize,
    /// Samples taken more than one period late, or skipped because of that.
    pub missed_deadlines: usize,
    /// Mean CPU use of the worker, % of one core.
    pub cpu_mean_pct: Option<f64>,
    /// Peak CPU use of the worker, % of one core.
    pub cpu_max_pct: Option<f64>,
    /// Peak resident memory of the worker, bytes.
    pub rss_peak_bytes: Option<u64>,
    /// Mean utilisation of the busiest NVIDIA GPU, % (the `gpu` monitor).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gpu_util_mean_pct: Option<f64>,
    /// Peak memory used on the fullest NVIDIA GPU, bytes (device-wide, every process).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gpu_mem_peak_bytes: Option<u64>,
    /// Monitors that stopped during the job, and why.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub failures: Vec<String>,
}

/// What the machine did during a job, recorded in its row.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Interference {
    /// 1-minute load average before the job.
    pub load_before: f64,
    /// ... and after it.
    pub load_after: f64,
    /// Other processes' CPU use during the job, in cores (neither the worker nor the host).
    pub others_cores: f64,
    /// CPU time stolen by the hypervisor during the job, in cores.
    pub steal_cores: f64,
    /// The machine's memory latency around the job (the faster of a probe just before and
    /// one just after) over the run's median: above 1 the machine was slower than usual.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub memory_latency_ratio: Option<f64>,
    /// The same for a fixed burst of arithmetic (a neighbour on the core's other hyperthread).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compute_time_ratio: Option<f64>,
    /// The machine's memory latency around the job, ns per load (the faster probe).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub memory_ns: Option<f64>,
    /// The fixed burst of arithmetic around the job, ns (the faster probe): two runs' rows
    /// whose bursts differ ran on machines of different speed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compute_ns: Option<f64>,
    /// The worker's own core during the timed samples: the median of a fixed burst of
    /// arithmetic timed on its measuring thread after each sample, ns (see
    /// [`crate::run::gauge`]). Two runs' rows whose gauges differ ran on cores of different
    /// speed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub core_ns: Option<f64>,
    /// The kind of gauge `core_ns` was read with ([`crate::run::gauge::GAUGE_KIND`]; none in
    /// rows of hosts before kinds): gauges of two kinds are not compared.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gauge_kind: Option<u32>,
    /// `core_ns` over the run's fast core speed (the 2nd percentile of its jobs' gauges: of
    /// those so far as the job ends, of the whole run's once it is done).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub core_ratio: Option<f64>,
    /// Samples left out because the core ran slow while they were taken (its gauge over
    /// 1.25x the job's fastest) or because they were interrupted.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub slow_core_samples: u32,
    /// Samples kept though taken while the core ran slow: too few were taken at its fast
    /// speed to leave them out, so the row mixes two speeds (and is `noisy`).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub slow_core_kept: u32,
    /// Of `slow_core_samples`, those whose thread lost its CPU for over 3% of the sample (the
    /// hypervisor or another process ran on its virtual CPU; see
    /// [`crate::run::gauge::INTERRUPTED`]).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub interrupted_samples: u32,
}

fn is_zero(v: &u32) -> bool {
    *v == 0
}

/// A job measured in several sittings (`--sittings N`), each a whole pass of the run apart:
/// each sitting's medians (ns) in order, of the series it has. The row's estimates span them.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Sittings {
    /// Wet-frame medians.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub wet_ns: Vec<f64>,
    /// Dry-sample medians.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub dry_ns: Vec<f64>,
    /// Tessellation-call medians.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub tessellate_ns: Vec<f64>,
    /// Noisy sittings left out beside a clean one (their medians are not above).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub left_out: u32,
    /// Each sitting's gauge of the worker's core (ns a burst; see `interference.core_ns`),
    /// where every sitting has one: the row's gauge is their mean, so that `host compare`
    /// judges the row at its sittings' mean core speed.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub core_ns: Vec<f64>,
}

impl Sittings {
    /// How many sittings the medians hold (those left out not counted).
    pub fn count(&self) -> usize {
        self.wet_ns
            .len()
            .max(self.dry_ns.len())
            .max(self.tessellate_ns.len())
    }
}

/// The `device` property of a row that reuses another job's measurement (the sweep's default
/// point is the render suite's row): `job N (render suite)`.
const MEASURED_AS: &str = "measured_as";

impl super::Row {
    /// Whether this row is another job's measurement reused (see [`Row::reused_as`]).
    ///
    /// [`Row::reused_as`]: super::Row::reused_as
    pub fn is_reused(&self) -> bool {
        self.device.contains_key(MEASURED_AS)
    }

    /// This row's measurement as the row of the job `label`, which reuses it.
    pub fn reused_as(&self, label: &super::JobLabel) -> super::Row {
        let mut row = self.clone();
        row.label = label.clone();
        row.device.insert(
            MEASURED_AS.into(),
            format!("job {} ({} suite)", self.label.job, self.label.suite),
        );
        row
    }
}
