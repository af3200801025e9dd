//! Noise detection: what else the machine did while a job was measured. Read from `/proc`
//! before and after each job (two small reads each), and from the job's own samples (a drift
//! between the first and second half), so that a row measured under interference says so.

use crate::measure::records::Interference;
use std::time::Instant;

/// Other processes' CPU use (in cores, averaged over the job) past which a job is noisy.
pub const OTHERS_CORES: f64 = 0.25;

/// CPU steal (in cores) past which a job is noisy.
pub const STEAL_CORES: f64 = 0.05;

/// Change between the first and second half's wet medians past which a job is noisy.
pub const DRIFT: f64 = 0.10;

/// The machine at one moment.
#[derive(Clone, Copy, Debug)]
pub struct Probe {
    at: Instant,
    /// Busy CPU time of the whole machine (ns): user, nice, system, irq, softirq, steal.
    busy_ns: u64,
    /// Stolen CPU time (ns).
    steal_ns: u64,
    /// The host's own CPU time (ns).
    host_ns: u64,
    /// The worker's CPU time (ns), when known.
    worker_ns: Option<u64>,
    /// 1-minute load average.
    load1: f64,
}

fn clock_ticks_ns() -> u64 {
    // SAFETY: sysconf has no preconditions.
    let hz = unsafe { libc::sysconf(libc::_SC_CLK_TCK) };
    1_000_000_000 / hz.max(1) as u64
}

fn own_cpu_ns() -> u64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: a valid out pointer.
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
}

/// Reads the machine now; `worker` is the measured worker's pid.
pub fn probe(worker: Option<u32>) -> Probe {
    let tick = clock_ticks_ns();
    let (mut busy_ns, mut steal_ns) = (0, 0);
    if let Ok(stat) = std::fs::read_to_string("/proc/stat") {
        if let Some(line) = stat.lines().find(|l| l.starts_with("cpu ")) {
            let v: Vec<u64> = line
                .split_whitespace()
                .skip(1)
                .filter_map(|x| x.parse().ok())
                .collect();
            // user nice system idle iowait irq softirq steal (guest is inside user).
            let at = |i: usize| v.get(i).copied().unwrap_or(0);
            busy_ns = (at(0) + at(1) + at(2) + at(5) + at(6) + at(7)) * tick;
            steal_ns = at(7) * tick;
        }
    }
    let load1 = std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|t| t.split_whitespace().next()?.parse().ok())
        .unwrap_or(0.0);
    Probe {
        at: Instant::now(),
        busy_ns,
        steal_ns,
        host_ns: own_cpu_ns(),
        worker_ns: worker.and_then(|p| crate::run::process::cpu_ns(p as i32)),
        load1,
    }
}

/// What happened between two probes, why the job is noisy if it is, and whether other
/// processes kept the machine busy during it. `wet_ns` are the job's wet samples in order
/// (empty for jobs without). `busy_before`: other processes were busy during the job just
/// before, so a job too short for `/proc/stat`'s 10 ms ticks that shows them busy too is
/// judged noisy (and busy).
pub fn judge(
    before: &Probe,
    after: &Probe,
    wet_ns: &[u64],
    busy_before: bool,
) -> (Interference, Option<String>, bool) {
    let wall = after.at.duration_since(before.at).as_nanos().max(1) as f64;
    let busy = after.busy_ns.saturating_sub(before.busy_ns) as f64;
    let ours = after.host_ns.saturating_sub(before.host_ns) as f64
        + match (before.worker_ns, after.worker_ns) {
            (Some(a), Some(b)) => b.saturating_sub(a) as f64,
            _ => 0.0,
        };
    let others = (busy - ours).max(0.0);
    let steal = after.steal_ns.saturating_sub(before.steal_ns) as f64;
    let i = Interference {
        load_before: before.load1,
        load_after: after.load1,
        others_cores: others / wall,
        steal_cores: steal / wall,
    };
    // /proc/stat counts in clock ticks (10 ms): below 20 ms of CPU nothing is said.
    let floor = 20e6;
    let measured = others >= floor && i.others_cores >= OTHERS_CORES;
    let by_context = !measured && busy_before && others > 0.0 && i.others_cores >= OTHERS_CORES;
    let why = if measured {
        Some(format!(
            "other processes used {:.0}% of a core during the job",
            i.others_cores * 100.0
        ))
    } else if by_context {
        Some(format!(
            "other processes used about {:.0}% of a core during the job (a short job, judged \
             with the one before it, which they kept busy too)",
            i.others_cores * 100.0
        ))
    } else if steal >= floor && i.steal_cores >= STEAL_CORES {
        Some(format!(
            "the hypervisor stole {:.0}% of a core during the job",
            i.steal_cores * 100.0
        ))
    } else {
        drift(wet_ns)
    };
    (i, why, measured || by_context)
}

/// A change between the first and the second half's medians of `samples` past [`DRIFT`].
pub fn drift(samples: &[u64]) -> Option<String> {
    if samples.len() < 10 {
        return None;
    }
    let median = |s: &[u64]| {
        let mut v = s.to_vec();
        v.sort_unstable();
        v[v.len() / 2] as f64
    };
    let (a, b) = samples.split_at(samples.len() / 2);
    let (ma, mb) = (median(a), median(b));
    if ma <= 0.0 {
        return None;
    }
    let change = mb / ma - 1.0;
    (change.abs() > DRIFT).then(|| {
        format!(
            "drift: the second half of the frames is {:.0}% {} than the first",
            change.abs() * 100.0,
            if change > 0.0 { "slower" } else { "faster" }
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(start: Instant, ms: u64, busy_ms: u64) -> Probe {
        Probe {
            at: start + std::time::Duration::from_millis(ms),
            busy_ns: busy_ms * 1_000_000,
            steal_ns: 0,
            host_ns: 0,
            worker_ns: Some(0),
            load1: 1.0,
        }
    }

    #[test]
    fn a_short_job_is_noisy_only_when_the_job_before_was_busy_too() {
        let t = Instant::now();
        // 15 ms of other CPU in a 20 ms job: under the 20 ms floor of tick counts.
        let (before, after) = (at(t, 0, 0), at(t, 20, 15));
        let (_, why, busy) = judge(&before, &after, &[], false);
        assert_eq!((why, busy), (None, false));
        let (i, why, busy) = judge(&before, &after, &[], true);
        assert!((i.others_cores - 0.75).abs() < 1e-9 && busy);
        assert!(why.unwrap().contains("about 75% of a core"));
        // A long busy job is noisy, and busy, by itself.
        let (_, why, busy) = judge(&at(t, 0, 0), &at(t, 200, 150), &[], false);
        assert!(why.unwrap().contains("75% of a core") && busy);
    }

    #[test]
    fn a_step_in_the_frames_is_drift_and_steady_frames_are_not() {
        let mut steps = vec![15_500_000u64; 8];
        steps.extend(vec![25_500_000u64; 12]);
        assert!(drift(&steps).unwrap().contains("slower"));
        let steady: Vec<u64> = (0..40).map(|i| 10_000_000 + (i % 5) * 50_000).collect();
        assert_eq!(drift(&steady), None);
    }
}
