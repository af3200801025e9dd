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
}
