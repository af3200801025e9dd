//! The machine a run measured on, for `run.json`.

use std::time::Instant;

use serde::{Deserialize, Serialize};

/// What the machine is.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct MachineInfo {
    /// The machine's name (its host name, or `--machine NAME`).
    #[serde(default)]
    pub name: String,
    /// CPU model.
    pub cpu: String,
    /// Physical cores, where known.
    pub physical_cores: Option<usize>,
    /// Logical CPUs.
    pub logical_cpus: usize,
    /// Total memory in bytes.
    pub memory_bytes: u64,
    /// Operating system name and version.
    pub os: String,
    /// Kernel version.
    pub kernel: String,
    /// Smallest non-zero step of the monotonic clock seen, in nanoseconds.
    pub timer_resolution_ns: u64,
}

impl MachineInfo {
    /// Reads the machine's description.
    pub fn collect() -> MachineInfo {
        use sysinfo::{CpuRefreshKind, MemoryRefreshKind, RefreshKind, System};
        let sys = System::new_with_specifics(
            RefreshKind::nothing()
                .with_cpu(CpuRefreshKind::nothing())
                .with_memory(MemoryRefreshKind::nothing().with_ram()),
        );
        let cpu = sys
            .cpus()
            .first()
            .map(|c| c.brand().trim().to_string())
            .filter(|b| !b.is_empty())
            .unwrap_or_else(|| "unknown".into());
        MachineInfo {
            name: System::host_name().unwrap_or_else(|| "unknown".into()),
            cpu,
            physical_cores: sys.physical_core_count(),
            logical_cpus: sys.cpus().len(),
            memory_bytes: sys.total_memory(),
            os: System::long_os_version().unwrap_or_else(|| "unknown".into()),
            kernel: System::kernel_version().unwrap_or_else(|| "unknown".into()),
            timer_resolution_ns: timer_resolution_ns(),
        }
    }
}

/// The smallest non-zero difference between two consecutive clock reads, over many tries.
pub fn timer_resolution_ns() -> u64 {
    let mut best = u64::MAX;
    for _ in 0..1000 {
        let a = Instant::now();
        let mut b = Instant::now();
        while b == a {
            b = Instant::now();
        }
        best = best.min((b - a).as_nanos() as u64);
    }
    best
}
