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
//! - `gpu`: every NVIDIA GPU through NVML, loaded at run time: utilisation, memory used,
//!   clocks, power, temperature
//! - a monitor plugin by its name (`pressure`): polled in a worker process of its own
//!
//! Every sample records when it was due and how late it was; a sample later than one period
//! counts as a missed deadline.

use crate::measure::records::MonitorSummary;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Barrier};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::load::LoadedPlugin;

pub mod sources;
pub mod plugin;

use crate::run::monitor::plugin::Plugin;
use crate::run::monitor::sources::{Cpu, Gpu, Heartbeat, Mem, Source, Sys};

/// The monitors built into the host.
pub const BUILTIN: [&str; 5] = ["cpu", "mem", "sys", "heartbeat", "gpu"];

/// A monitor at a frequency (`cpu=10hz`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MonitorSpec {
    /// The monitor's name: one of [`BUILTIN`] or a monitor plugin's name.
    pub name: String,
    /// Samples per second.
    pub hz: f64,
    /// The plugin file of a monitor plugin (set by [`resolve`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plugin: Option<PathBuf>,
}

impl MonitorSpec {
    /// A built-in monitor at `hz`.
    pub fn builtin(name: &str, hz: f64) -> MonitorSpec {
        MonitorSpec {
            name: name.to_string(),
            hz,
            plugin: None,
        }
    }
}

/// Parses `name=FREQ` (`cpu=10hz`, `mem=2`, `heartbeat=1000hz`, `pressure=10hz`). Whether a
/// name exists is checked by [`resolve`], once plugins are known.
pub fn parse_spec(s: &str) -> Result<MonitorSpec, String> {
    let (name, freq) = s.split_once('=').unwrap_or((s, "10hz"));
    if name.is_empty()
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
    {
        return Err(format!("`{name}` is not a monitor name"));
    }
    let num = freq.trim().trim_end_matches("hz").trim_end_matches("Hz");
    let hz: f64 = num
        .parse()
        .map_err(|_| format!("`{freq}` is not a frequency (e.g. 10hz)"))?;
    if !(hz > 0.0 && hz <= 10_000.0) {
        return Err(format!("{hz} Hz is outside 0 < f <= 10000"));
    }
    Ok(MonitorSpec::builtin(name, hz))
}

/// Gives each spec that is not built in the file of the monitor plugin of that name.
pub fn resolve(specs: &mut [MonitorSpec], plugins: &[LoadedPlugin]) -> Result<(), String> {
    for spec in specs.iter_mut() {
        if BUILTIN.contains(&spec.name.as_str()) {
            spec.plugin = None;
            continue;
        }
        let found = plugins.iter().find(|p| {
            p.monitor
                .as_ref()
                .is_some_and(|m| m.name.as_str() == spec.name)
        });
        match found {
            Some(p) => spec.plugin = Some(p.path.clone()),
            None => {
                let mut known: Vec<String> = BUILTIN.iter().map(|s| s.to_string()).collect();
                known.extend(
                    plugins
                        .iter()
                        .filter_map(|p| p.monitor.as_ref().map(|m| m.name.to_string())),
                );
                return Err(format!(
                    "monitor `{}` not found (known monitors: {})",
                    spec.name,
                    known.join(", ")
                ));
            }
        }
    }
    Ok(())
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

struct State {
    name: String,
    /// `monitor `name``, with the plugin file for a plugin.
    label: String,
    hz: f64,
    next: u64,
    source: Option<Box<dyn Source>>,
}

/// The run's monitors, opened once (a monitor plugin's worker and NVML are started here) and
/// sampled during every job.
pub struct MonitorSet {
    states: Vec<State>,
}

impl MonitorSet {
    /// Opens the monitors of `specs` (resolved by [`resolve`]). A monitor that cannot start is
    /// left out; the returned lines say why, one per monitor.
    pub fn open(
        specs: &[MonitorSpec],
        log_dir: &Path,
        sandbox: Option<(&crate::run::sandbox::Policy, &Path)>,
    ) -> (MonitorSet, Vec<String>) {
        // SAFETY: sysconf has no preconditions.
        let ticks_per_s = unsafe { libc::sysconf(libc::_SC_CLK_TCK) }.max(1) as f64;
        let mut notes = Vec::new();
        let mut states = Vec::new();
        for spec in specs {
            let source: Result<Box<dyn Source>, String> = match (spec.name.as_str(), &spec.plugin) {
                ("cpu", None) => Ok(Box::new(Cpu {
                    ticks_per_s,
                    last: None,
                })),
                ("mem", None) => Ok(Box::new(Mem)),
                ("sys", None) => Ok(Box::new(Sys { last: None })),
                ("heartbeat", None) => Ok(Box::new(Heartbeat)),
                ("gpu", None) => Gpu::open().map(|g| Box::new(g) as Box<dyn Source>),
                (_, Some(file)) => {
                    let log = log_dir.join(format!("monitor-{}.stderr.log", spec.name));
                    Plugin::spawn(file, &log, sandbox)
                        .map(|p| Box::new(p) as Box<dyn Source>)
                        .map_err(|e| {
                            format!("monitor `{}` ({}) left out: {e}", spec.name, file.display())
                        })
                }
                (name, None) => Err(format!("monitor `{name}` not found")),
            };
            match source {
                Ok(source) => states.push(State {
                    name: spec.name.clone(),
                    label: match &spec.plugin {
                        Some(f) => format!("monitor `{}` ({})", spec.name, f.display()),
                        None => format!("monitor `{}`", spec.name),
                    },
                    hz: spec.hz,
                    next: 0,
                    source: Some(source),
                }),
                Err(e) => notes.push(e),
            }
        }
        (MonitorSet { states }, notes)
    }

    /// Whether no monitor is left.
    pub fn is_empty(&self) -> bool {
        self.states.iter().all(|s| s.source.is_none())
    }

    /// Starts sampling `pid`; returns after both sides passed the barrier.
    pub fn start(mut self, pid: u32) -> Running {
        let stop = Arc::new(AtomicBool::new(false));
        let barrier = Arc::new(Barrier::new(2));
        let (flag, gate) = (stop.clone(), barrier.clone());
        for s in self.states.iter_mut() {
            s.next = 0;
            if let Some(src) = s.source.as_mut() {
                src.begin();
            }
        }
        let handle = std::thread::spawn(move || {
            let mut samples = Vec::new();
            let mut failures = Vec::new();
            let mut missed = 0usize;
            gate.wait();
            let start = Instant::now();
            let due = |s: &State| Duration::from_secs_f64(s.next as f64 / s.hz);
            while !flag.load(Ordering::Relaxed) {
                let Some(wake) = self
                    .states
                    .iter()
                    .filter(|s| s.source.is_some())
                    .map(due)
                    .min()
                else {
                    break;
                };
                let now = start.elapsed();
                if wake > now {
                    std::thread::sleep((wake - now).min(Duration::from_millis(20)));
                    continue;
                }
                for s in self.states.iter_mut() {
                    let d = due(s);
                    let now = start.elapsed();
                    let Some(source) = s.source.as_mut() else {
                        continue;
                    };
                    if d > now {
                        continue;
                    }
                    let period = 1.0 / s.hz;
                    let late = (now - d).as_secs_f64();
                    if late > period {
                        // Skip the ticks that are already past; each one is a missed deadline.
                        let behind = (late / period) as u64;
                        missed += behind as usize;
                        s.next += behind;
                    }
                    match source.sample(pid) {
                        Ok(values) if !values.is_empty() => samples.push(MonitorSample {
                            monitor: s.name.clone(),
                            due_ms: (s.next as f64 / s.hz) * 1e3,
                            late_ms: (start.elapsed().as_secs_f64() - s.next as f64 / s.hz)
                                .max(0.0)
                                * 1e3,
                            values,
                        }),
                        Ok(_) => {}
                        Err(e) => {
                            failures.push(format!("{} stopped: {e}", s.label));
                            s.source = None;
                        }
                    }
                    s.next += 1;
                }
            }
            (self, samples, missed, failures)
        });
        barrier.wait();
        Running { stop, handle }
    }
}

/// Monitors running on their own thread.
pub struct Running {
    stop: Arc<AtomicBool>,
    handle: JoinHandle<(MonitorSet, Vec<MonitorSample>, usize, Vec<String>)>,
}

/// What the monitors saw during one job.
pub struct Stopped {
    /// The monitors, for the next job.
    pub set: MonitorSet,
    /// Samples in the order taken.
    pub samples: Vec<MonitorSample>,
    /// Samples taken more than one period late, or skipped because of that.
    pub missed: usize,
    /// Monitors that stopped during the job, and why.
    pub failures: Vec<String>,
}

impl Running {
    /// Stops sampling.
    pub fn stop(self) -> Stopped {
        self.stop.store(true, Ordering::Relaxed);
        match self.handle.join() {
            Ok((set, samples, missed, failures)) => Stopped {
                set,
                samples,
                missed,
                failures,
            },
            Err(_) => Stopped {
                set: MonitorSet { states: Vec::new() },
                samples: Vec::new(),
                missed: 0,
                failures: vec!["the monitor thread panicked; monitors are off".into()],
            },
        }
    }
}

/// Summarises one job's samples.
pub fn summarize(samples: &[MonitorSample], missed: usize, failures: &[String]) -> MonitorSummary {
    let chan = |m: &str, c: &str| -> Vec<f64> {
        samples
            .iter()
            .filter(|s| s.monitor == m)
            .flat_map(|s| s.values.iter().filter(|v| v.0 == c).map(|v| v.1))
            .collect()
    };
    let cpu = chan("cpu", "cpu_pct");
    let rss = chan("mem", "rss_bytes");
    // Per sample, the busiest (or fullest) device: `util_pct`, or `gpu<i>_util_pct` with
    // several devices.
    let per_sample = |suffix: &str| -> Vec<f64> {
        samples
            .iter()
            .filter(|s| s.monitor == "gpu")
            .filter_map(|s| {
                s.values
                    .iter()
                    .filter(|v| {
                        let device = v.0.strip_prefix("gpu").and_then(|r| r.split_once('_'));
                        v.0 == suffix
                            || device
                                .is_some_and(|(i, rest)| rest == suffix && i.parse::<u32>().is_ok())
                    })
                    .map(|v| v.1)
                    .reduce(f64::max)
            })
            .collect()
    };
    let gpu_util = per_sample("util_pct");
    let gpu_mem = per_sample("mem_used_bytes");
    MonitorSummary {
        samples: samples.len(),
        missed_deadlines: missed,
        cpu_mean_pct: (!cpu.is_empty()).then(|| cpu.iter().sum::<f64>() / cpu.len() as f64),
        cpu_max_pct: cpu.iter().copied().reduce(f64::max),
        rss_peak_bytes: rss.iter().copied().reduce(f64::max).map(|v| v as u64),
        gpu_util_mean_pct: (!gpu_util.is_empty())
            .then(|| gpu_util.iter().sum::<f64>() / gpu_util.len() as f64),
        gpu_mem_peak_bytes: gpu_mem.iter().copied().reduce(f64::max).map(|v| v as u64),
        failures: failures.to_vec(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_parse_with_frequencies() {
        assert_eq!(
            parse_spec("cpu=10hz").unwrap(),
            MonitorSpec::builtin("cpu", 10.0)
        );
        assert_eq!(parse_spec("heartbeat=1000").unwrap().hz, 1000.0);
        assert!(parse_spec("cpu=0hz").is_err());
        assert!(parse_spec("a b=1hz").is_err());
        let mut specs = vec![parse_spec("nope=1hz").unwrap()];
        let err = resolve(&mut specs, &[]).unwrap_err();
        assert!(
            err.contains("monitor `nope` not found (known monitors: cpu, mem, sys, heartbeat, gpu"),
            "{err}"
        );
    }

    #[test]
    fn samples_this_process() {
        let (set, notes) = MonitorSet::open(
            &[
                MonitorSpec::builtin("heartbeat", 200.0),
                MonitorSpec::builtin("mem", 50.0),
            ],
            Path::new("/nonexistent"),
            None,
        );
        assert!(notes.is_empty(), "{notes:?}");
        let mut set = set;
        // The same set serves job after job.
        for _ in 0..2 {
            let run = set.start(std::process::id());
            std::thread::sleep(Duration::from_millis(200));
            let stopped = run.stop();
            let s = summarize(&stopped.samples, stopped.missed, &stopped.failures);
            assert!(s.samples > 5, "{s:?}");
            assert!(s.rss_peak_bytes.unwrap() > 0);
            assert!(s.failures.is_empty());
            set = stopped.set;
        }
    }

    #[test]
    fn gpu_without_nvml_is_one_line() {
        // On a machine with an NVIDIA driver this opens; elsewhere it is a single clear line.
        let (set, notes) = MonitorSet::open(
            &[MonitorSpec::builtin("gpu", 10.0)],
            Path::new("/nonexistent"),
            None,
        );
        if set.is_empty() {
            assert_eq!(notes.len(), 1);
            assert!(notes[0].starts_with("no NVIDIA GPU monitor: "), "{notes:?}");
        } else {
            assert!(notes.is_empty());
        }
    }
}
