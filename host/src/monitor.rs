//! Monitors: what the machine does while a job runs, sampled from the orchestrator (never
//! inside the measured worker) on a thread of their own, each at its own frequency, with a
//! barrier so sampling and the job start together. Linux `/proc` is read directly: it is
//! cheap enough to sample at hundreds of hertz.
//!
//! - `cpu`: the worker's CPU use, % of one core (user + system time over wall time)
//! - `mem`: the worker's resident memory, bytes
//! - `sys`: the machine's CPU split, % of all cores: user, nice, system, idle, iowait, irq,
//!   softirq, steal
//! - `heartbeat`: 1 on every tick (its deadline errors show the sampler's own jitter)
//!
//! Every sample records when it was due and how late it was; a sample later than one period
//! counts as a missed deadline.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Barrier};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

/// A monitor kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MonitorKind {
    /// The worker's CPU use.
    Cpu,
    /// The worker's resident memory.
    Mem,
    /// The machine's CPU split.
    Sys,
    /// A tick.
    Heartbeat,
}

impl MonitorKind {
    /// The monitor's name.
    pub fn name(self) -> &'static str {
        match self {
            MonitorKind::Cpu => "cpu",
            MonitorKind::Mem => "mem",
            MonitorKind::Sys => "sys",
            MonitorKind::Heartbeat => "heartbeat",
        }
    }
}

/// A monitor at a frequency (`cpu=10hz`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MonitorSpec {
    /// Which monitor.
    pub kind: MonitorKind,
    /// Samples per second.
    pub hz: f64,
}

/// Parses `name=FREQ` (`cpu=10hz`, `mem=2`, `heartbeat=1000hz`).
pub fn parse_spec(s: &str) -> Result<MonitorSpec, String> {
    let (name, freq) = s.split_once('=').unwrap_or((s, "10hz"));
    let kind = match name {
        "cpu" => MonitorKind::Cpu,
        "mem" => MonitorKind::Mem,
        "sys" => MonitorKind::Sys,
        "heartbeat" => MonitorKind::Heartbeat,
        _ => {
            return Err(format!(
                "monitor `{name}` not found (known monitors: cpu, mem, sys, heartbeat)"
            ))
        }
    };
    let num = freq.trim().trim_end_matches("hz").trim_end_matches("Hz");
    let hz: f64 = num
        .parse()
        .map_err(|_| format!("`{freq}` is not a frequency (e.g. 10hz)"))?;
    if !(hz > 0.0 && hz <= 10_000.0) {
        return Err(format!("{hz} Hz is outside 0 < f <= 10000"));
    }
    Ok(MonitorSpec { kind, hz })
}

/// One sample.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct MonitorSample {
    /// Monitor name.
    pub monitor: String,
    /// When it was due, ms since the job started.
    pub due_ms: f64,
    /// How late it was taken, ms.
    pub late_ms: f64,
    /// Channel values.
    pub values: Vec<(String, f64)>,
}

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
}

fn proc_cpu_ticks(pid: u32) -> Option<u64> {
    let text = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // Fields after the command name (which may contain spaces) start after the last ')'.
    let rest = &text[text.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    Some(f.get(11)?.parse::<u64>().ok()? + f.get(12)?.parse::<u64>().ok()?)
}

fn system_times() -> Option<Vec<u64>> {
    let text = std::fs::read_to_string("/proc/stat").ok()?;
    let line = text.lines().next()?;
    line.split_whitespace()
        .skip(1)
        .take(8)
        .map(|v| v.parse().ok())
        .collect()
}

const SYS_CHANNELS: [&str; 8] = [
    "user", "nice", "system", "idle", "iowait", "irq", "softirq", "steal",
];

struct State {
    spec: MonitorSpec,
    next: u64,
    last_ticks: Option<(u64, Instant)>,
    last_sys: Option<Vec<u64>>,
}

/// Monitors running on their own thread.
pub struct Running {
    stop: Arc<AtomicBool>,
    handle: JoinHandle<(Vec<MonitorSample>, usize)>,
}

/// Starts sampling `pid`; returns after both sides passed the barrier.
pub fn start(pid: u32, specs: &[MonitorSpec]) -> Running {
    let stop = Arc::new(AtomicBool::new(false));
    let barrier = Arc::new(Barrier::new(2));
    let (flag, gate) = (stop.clone(), barrier.clone());
    let specs = specs.to_vec();
    let handle = std::thread::spawn(move || {
        // SAFETY: sysconf has no preconditions.
        let hz_ticks = unsafe { libc::sysconf(libc::_SC_CLK_TCK) }.max(1) as f64;
        let mut states: Vec<State> = specs
            .iter()
            .map(|&spec| State {
                spec,
                next: 0,
                last_ticks: None,
                last_sys: None,
            })
            .collect();
        let mut samples = Vec::new();
        let mut missed = 0usize;
        gate.wait();
        let start = Instant::now();
        while !flag.load(Ordering::Relaxed) {
            let due = |s: &State| Duration::from_secs_f64(s.next as f64 / s.spec.hz);
            let Some(wake) = states.iter().map(due).min() else {
                break;
            };
            let now = start.elapsed();
            if wake > now {
                std::thread::sleep((wake - now).min(Duration::from_millis(20)));
                continue;
            }
            for s in states.iter_mut() {
                let d = due(s);
                let now = start.elapsed();
                if d > now {
                    continue;
                }
                let period = 1.0 / s.spec.hz;
                let late = (now - d).as_secs_f64();
                if late > period {
                    // Skip the ticks that are already past; each one is a missed deadline.
                    let behind = (late / period) as u64;
                    missed += behind as usize;
                    s.next += behind;
                }
                let mut values = Vec::new();
                match s.spec.kind {
                    MonitorKind::Cpu => {
                        if let Some(t) = proc_cpu_ticks(pid) {
                            let at = Instant::now();
                            if let Some((t0, at0)) = s.last_ticks {
                                let wall = (at - at0).as_secs_f64();
                                if wall > 0.0 {
                                    values.push((
                                        "cpu_pct".to_string(),
                                        (t - t0) as f64 / hz_ticks / wall * 100.0,
                                    ));
                                }
                            }
                            s.last_ticks = Some((t, at));
                        }
                    }
                    MonitorKind::Mem => {
                        if let Some(b) = crate::runner::resident_bytes(pid) {
                            values.push(("rss_bytes".to_string(), b as f64));
                        }
                    }
                    MonitorKind::Sys => {
                        if let Some(t) = system_times() {
                            if let Some(t0) = &s.last_sys {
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
                            s.last_sys = Some(t);
                        }
                    }
                    MonitorKind::Heartbeat => values.push(("beat".to_string(), 1.0)),
                }
                if !values.is_empty() {
                    samples.push(MonitorSample {
                        monitor: s.spec.kind.name().to_string(),
                        due_ms: (s.next as f64 / s.spec.hz) * 1e3,
                        late_ms: (start.elapsed().as_secs_f64() - s.next as f64 / s.spec.hz)
                            .max(0.0)
                            * 1e3,
                        values,
                    });
                }
                s.next += 1;
            }
        }
        (samples, missed)
    });
    barrier.wait();
    Running { stop, handle }
}

impl Running {
    /// Stops sampling; returns the samples and the missed-deadline count.
    pub fn stop(self) -> (Vec<MonitorSample>, usize) {
        self.stop.store(true, Ordering::Relaxed);
        self.handle.join().unwrap_or_default()
    }
}

/// Summarises one job's samples.
pub fn summarize(samples: &[MonitorSample], missed: usize) -> MonitorSummary {
    let chan = |m: &str, c: &str| -> Vec<f64> {
        samples
            .iter()
            .filter(|s| s.monitor == m)
            .flat_map(|s| s.values.iter().filter(|v| v.0 == c).map(|v| v.1))
            .collect()
    };
    let cpu = chan("cpu", "cpu_pct");
    let rss = chan("mem", "rss_bytes");
    MonitorSummary {
        samples: samples.len(),
        missed_deadlines: missed,
        cpu_mean_pct: (!cpu.is_empty()).then(|| cpu.iter().sum::<f64>() / cpu.len() as f64),
        cpu_max_pct: cpu.iter().copied().reduce(f64::max),
        rss_peak_bytes: rss.iter().copied().reduce(f64::max).map(|v| v as u64),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_parse_with_frequencies() {
        assert_eq!(
            parse_spec("cpu=10hz").unwrap(),
            MonitorSpec {
                kind: MonitorKind::Cpu,
                hz: 10.0
            }
        );
        assert_eq!(parse_spec("heartbeat=1000").unwrap().hz, 1000.0);
        assert!(parse_spec("gpu=1hz")
            .unwrap_err()
            .contains("known monitors"));
        assert!(parse_spec("cpu=0hz").is_err());
    }

    #[test]
    fn samples_this_process() {
        let run = start(
            std::process::id(),
            &[
                MonitorSpec {
                    kind: MonitorKind::Heartbeat,
                    hz: 200.0,
                },
                MonitorSpec {
                    kind: MonitorKind::Mem,
                    hz: 50.0,
                },
            ],
        );
        std::thread::sleep(Duration::from_millis(200));
        let (samples, missed) = run.stop();
        let s = summarize(&samples, missed);
        assert!(s.samples > 5, "{s:?}");
        assert!(s.rss_peak_bytes.unwrap() > 0);
    }
}
