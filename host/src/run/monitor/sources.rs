//! The built-in monitors: `cpu` and `mem` of the worker, `sys` (the machine's CPU split),
//! `heartbeat`, and `gpu` through NVML.

use std::time::Instant;

pub(crate) fn proc_cpu_ticks(pid: u32) -> Option<u64> {
    let text = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // Fields after the command name (which may contain spaces) start after the last ')'.
    let rest = &text[text.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    Some(f.get(11)?.parse::<u64>().ok()? + f.get(12)?.parse::<u64>().ok()?)
}

pub(crate) fn system_times() -> Option<Vec<u64>> {
    let text = std::fs::read_to_string("/proc/stat").ok()?;
    let line = text.lines().next()?;
    line.split_whitespace()
        .skip(1)
        .take(8)
        .map(|v| v.parse().ok())
        .collect()
}

pub(crate) const SYS_CHANNELS: [&str; 8] = [
    "user", "nice", "system", "idle", "iowait", "irq", "softirq", "steal",
];

/// Channel values of one sample.
pub(crate) type Values = Vec<(String, f64)>;

/// Something a monitor reads.
pub(crate) trait Source: Send {
    /// Forgets what the previous job left (rates are per job).
    fn begin(&mut self) {}
    /// One reading of the worker `pid` or of the machine; an error stops this monitor for the
    /// rest of the run.
    fn sample(&mut self, pid: u32) -> Result<Values, String>;
}

/// The worker's CPU use, % of one core.
pub(crate) struct Cpu {
    pub(crate) ticks_per_s: f64,
    pub(crate) last: Option<(u64, Instant)>,
}

impl Source for Cpu {
    fn begin(&mut self) {
        self.last = None;
    }

    fn sample(&mut self, pid: u32) -> Result<Values, String> {
        let mut values = Vec::new();
        if let Some(t) = proc_cpu_ticks(pid) {
            let at = Instant::now();
            if let Some((t0, at0)) = self.last {
                let wall = (at - at0).as_secs_f64();
                if wall > 0.0 {
                    let pct = t.saturating_sub(t0) as f64 / self.ticks_per_s / wall * 100.0;
                    values.push(("cpu_pct".to_string(), pct));
                }
            }
            self.last = Some((t, at));
        }
        Ok(values)
    }
}

/// The worker's resident memory.
pub(crate) struct Mem;

impl Source for Mem {
    fn sample(&mut self, pid: u32) -> Result<Values, String> {
        Ok(crate::run::process::child::resident_bytes(pid)
            .map(|b| vec![("rss_bytes".to_string(), b as f64)])
            .unwrap_or_default())
    }
}

/// The machine's CPU split.
pub(crate) struct Sys {
    pub(crate) last: Option<Vec<u64>>,
}

impl Source for Sys {
    fn begin(&mut self) {
        self.last = None;
    }

    fn sample(&mut self, _pid: u32) -> Result<Values, String> {
        let mut values = Vec::new();
        if let Some(t) = system_times() {
            if let Some(t0) = &self.last {
                let d: Vec<f64> = t
                    .iter()
                    .zip(t0)
                    .map(|(a, b)| a.saturating_sub(*b) as f64)
                    .collect();
                let total: f64 = d.iter().sum();
                if total > 0.0 {
                    for (name, v) in SYS_CHANNELS.iter().zip(d) {
                        values.push((name.to_string(), v / total * 100.0));
                    }
                }
            }
            self.last = Some(t);
        }
        Ok(values)
    }
}

/// A tick.
pub(crate) struct Heartbeat;

impl Source for Heartbeat {
    fn sample(&mut self, _pid: u32) -> Result<Values, String> {
        Ok(vec![("beat".to_string(), 1.0)])
    }
}

/// NVIDIA GPUs through NVML, loaded at run time: utilisation, memory, clocks, power and
/// temperature of every device (channels get a `gpu<i>_` prefix when there are several).
pub(crate) struct Gpu {
    nvml: nvml_wrapper::Nvml,
    count: u32,
}

impl Gpu {
    /// Loads `libnvidia-ml`; the error is the line the user sees.
    pub(crate) fn open() -> Result<Gpu, String> {
        use nvml_wrapper::error::NvmlError;
        let nvml = nvml_wrapper::Nvml::init().map_err(|e| match e {
            NvmlError::LibloadingError(_) => {
                "no NVIDIA GPU monitor: libnvidia-ml not found".to_string()
            }
            e => format!("no NVIDIA GPU monitor: {e}"),
        })?;
        let count = nvml
            .device_count()
            .map_err(|e| format!("no NVIDIA GPU monitor: {e}"))?;
        if count == 0 {
            return Err("no NVIDIA GPU monitor: NVML sees no device".into());
        }
        Ok(Gpu { nvml, count })
    }
}

impl Source for Gpu {
    fn sample(&mut self, _pid: u32) -> Result<Values, String> {
        use nvml_wrapper::enum_wrappers::device::{Clock, TemperatureSensor};
        let mut values = Vec::new();
        for i in 0..self.count {
            let d = self.nvml.device_by_index(i).map_err(|e| e.to_string())?;
            let prefix = if self.count > 1 {
                format!("gpu{i}_")
            } else {
                String::new()
            };
            let mut push = |name: &str, v: Option<f64>| {
                if let Some(v) = v {
                    values.push((format!("{prefix}{name}"), v));
                }
            };
            let util = d.utilization_rates().ok();
            push("util_pct", util.as_ref().map(|u| u.gpu as f64));
            push("mem_util_pct", util.as_ref().map(|u| u.memory as f64));
            push(
                "mem_used_bytes",
                d.memory_info().ok().map(|m| m.used as f64),
            );
            push("sm_clock_mhz", d.clock_info(Clock::SM).ok().map(f64::from));
            push(
                "mem_clock_mhz",
                d.clock_info(Clock::Memory).ok().map(f64::from),
            );
            push("power_w", d.power_usage().ok().map(|mw| mw as f64 / 1e3));
            push(
                "temp_c",
                d.temperature(TemperatureSensor::Gpu).ok().map(f64::from),
            );
        }
        Ok(values)
    }
}
