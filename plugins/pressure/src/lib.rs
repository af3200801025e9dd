//! A monitor plugin: how much the machine stalls while a benchmark runs.
//!
//! Linux's pressure stall information (`/proc/pressure/{cpu,memory,io}`) counts the
//! microseconds in which some (or all) runnable tasks waited for a resource. Each poll reports
//! the share of the time since the previous poll that was stalled, in percent, so the values
//! belong to the sampling interval rather than to the kernel's 10 s averages. The load
//! average from `/proc/loadavg` comes with them. On a kernel without PSI only the load
//! average is reported.

use std::path::PathBuf;
use std::time::Instant;

use abi_stable::std_types::RString;
use vgpu_plugin_api::{ErrorKind, MonitorInfo, MonitorPlugin, PluginError, Sample};

/// One stall counter: a PSI file's `some` or `full` line.
#[derive(Debug)]
struct Counter {
    channel: String,
    file: PathBuf,
    line: &'static str,
    last: Option<(u64, Instant)>,
}

/// Reads the `total=` microseconds of line `kind` (`some`, `full`) of a PSI file.
fn stall_total(text: &str, kind: &str) -> Option<u64> {
    text.lines()
        .find(|l| l.split_whitespace().next() == Some(kind))?
        .split_whitespace()
        .find_map(|f| f.strip_prefix("total="))?
        .parse()
        .ok()
}

/// The monitor.
#[derive(Debug)]
pub struct Pressure {
    root: PathBuf,
    counters: Vec<Counter>,
}

impl Default for Pressure {
    fn default() -> Self {
        Pressure::at(PathBuf::from("/proc"))
    }
}

impl Pressure {
    /// A monitor reading `root/pressure/*` and `root/loadavg` (`/proc` normally).
    pub fn at(root: PathBuf) -> Self {
        let mut counters = Vec::new();
        for resource in ["cpu", "memory", "io"] {
            let file = root.join("pressure").join(resource);
            let Ok(text) = std::fs::read_to_string(&file) else {
                continue;
            };
            for line in ["some", "full"] {
                // The cpu file has a `full` line since Linux 5.13 (always zero there).
                if resource == "cpu" && line == "full" {
                    continue;
                }
                if stall_total(&text, line).is_some() {
                    counters.push(Counter {
                        channel: format!("{resource}_{line}_pct"),
                        file: file.clone(),
                        line,
                        last: None,
                    });
                }
            }
        }
        Pressure { root, counters }
    }
}

impl MonitorPlugin for Pressure {
    fn info(&self) -> MonitorInfo {
        let mut channels: Vec<RString> = self
            .counters
            .iter()
            .map(|c| c.channel.as_str().into())
            .collect();
        channels.push("load1".into());
        MonitorInfo {
            name: "pressure".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            channels: channels.into(),
            default_hz: 10.0,
        }
    }

    fn poll(&mut self) -> Result<Vec<Sample>, PluginError> {
        let mut out = Vec::new();
        for c in self.counters.iter_mut() {
            let text = std::fs::read_to_string(&c.file).map_err(|e| {
                PluginError::new(ErrorKind::INTERNAL, format!("{}: {e}", c.file.display()))
            })?;
            let at = Instant::now();
            let Some(total) = stall_total(&text, c.line) else {
                continue;
            };
            if let Some((t0, at0)) = c.last {
                let wall_us = (at - at0).as_secs_f64() * 1e6;
                if wall_us > 0.0 {
                    let pct = total.saturating_sub(t0) as f64 / wall_us * 100.0;
                    out.push(Sample {
                        channel: c.channel.as_str().into(),
                        value: pct.min(100.0),
                    });
                }
            }
            c.last = Some((total, at));
        }
        let loadavg = self.root.join("loadavg");
        let text = std::fs::read_to_string(&loadavg).map_err(|e| {
            PluginError::new(ErrorKind::INTERNAL, format!("{}: {e}", loadavg.display()))
        })?;
        if let Some(load1) = text.split_whitespace().next().and_then(|v| v.parse().ok()) {
            out.push(Sample {
                channel: "load1".into(),
                value: load1,
            });
        }
        Ok(out)
    }
}

vgpu_plugin_api::export_plugin! {
    monitor: Pressure::default(),
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fake_proc(cpu_total: u64) -> tempfile::TempDir {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(dir.path().join("pressure")).unwrap();
        std::fs::write(
            dir.path().join("pressure/cpu"),
            format!("some avg10=1.00 avg60=0.50 avg300=0.10 total={cpu_total}\nfull avg10=0.00 avg60=0.00 avg300=0.00 total=0\n"),
        )
        .unwrap();
        std::fs::write(dir.path().join("loadavg"), "1.25 0.80 0.50 2/300 4242\n").unwrap();
        dir
    }

    #[test]
    fn parses_psi_lines() {
        let text = "some avg10=0.00 avg60=0.86 avg300=3.92 total=2234131711\nfull avg10=0.00 avg60=0.00 avg300=0.00 total=7\n";
        assert_eq!(stall_total(text, "some"), Some(2_234_131_711));
        assert_eq!(stall_total(text, "full"), Some(7));
        assert_eq!(stall_total(text, "none"), None);
    }

    #[test]
    fn reports_stall_share_of_the_interval_and_load() {
        let dir = fake_proc(1_000_000);
        let mut m = Pressure::at(dir.path().to_path_buf());
        let names: Vec<String> = m.info().channels.iter().map(|c| c.to_string()).collect();
        assert_eq!(names, ["cpu_some_pct", "load1"]);
        // First poll: no interval yet, only the load average.
        let first = m.poll().unwrap();
        assert_eq!(first.len(), 1);
        assert_eq!(first[0].value, 1.25);
        std::thread::sleep(std::time::Duration::from_millis(50));
        // 10 ms of stall in ~50 ms: about 20%, never more than 20% (the interval is >= 50 ms).
        std::fs::write(
            dir.path().join("pressure/cpu"),
            "some avg10=1.00 avg60=0.50 avg300=0.10 total=1010000\n",
        )
        .unwrap();
        let second = m.poll().unwrap();
        let cpu = second.iter().find(|s| s.channel == "cpu_some_pct").unwrap();
        assert!(cpu.value > 1.0 && cpu.value <= 20.0, "{}", cpu.value);
    }

    #[test]
    fn without_psi_only_the_load_average() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("loadavg"), "0.50 0.40 0.30 1/100 7\n").unwrap();
        let mut m = Pressure::at(dir.path().to_path_buf());
        assert_eq!(m.info().channels.len(), 1);
        assert_eq!(m.poll().unwrap()[0].value, 0.5);
    }
}
