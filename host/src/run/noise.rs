//! Noise detection: what else the machine did while a job was measured. Read from `/proc`
//! before and after each job (two small reads each), from the machine's speed around it (a
//! burst of arithmetic and a pointer chase, under 2 ms), and from the job's own samples (a
//! drift between the first and second half), so that a row measured under interference says
//! so.

use crate::measure::records::Interference;
use crate::measure::Row;
use crate::run::gauge::{CoreGauge, SLOW_CORE};
use std::sync::{Mutex, OnceLock};
use std::time::{Duration, Instant};

/// The machine's slowdown around a job (memory latency or arithmetic, against the run's
/// median) past which the job is noisy: a virtual machine whose neighbours load the host's
/// memory or share its cores runs everything slower, and its `/proc` shows no steal.
pub const MACHINE_SLOW: f64 = 1.25;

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
    /// The machine's speed, when probed.
    pub speed: Option<Speed>,
}

impl Probe {
    /// This probe with the machine's speed `speed`.
    pub fn with_speed(self, speed: Option<Speed>) -> Probe {
        Probe { speed, ..self }
    }
}

/// How fast the machine is at a moment: two probes of under a millisecond each.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Speed {
    /// Memory latency, ns per dependent load ([`memory_latency`]).
    pub memory_ns: f64,
    /// A fixed burst of arithmetic, ns ([`compute_time`]).
    pub compute_ns: f64,
}

/// The last probe of the machine's speed, and when.
fn last_speed() -> &'static Mutex<Option<(Instant, Speed)>> {
    static LAST: Mutex<Option<(Instant, Speed)>> = Mutex::new(None);
    &LAST
}

/// The machine's speed now (`None` where memory latency cannot be probed). With `reuse`, a
/// probe under 100 ms old is returned instead: the one after the previous job serves as the
/// one before the next.
pub fn speed(reuse: bool) -> Option<Speed> {
    let mut last = last_speed().lock().unwrap_or_else(|e| e.into_inner());
    if let Some((at, s)) = *last {
        if reuse && at.elapsed() < Duration::from_millis(100) {
            return Some(s);
        }
    }
    let s = Speed {
        memory_ns: memory_latency()?,
        compute_ns: compute_time(),
    };
    *last = Some((Instant::now(), s));
    Some(s)
}

/// A random cycle through 2 MiB of indices (Sattolo's algorithm, a fixed seed): following it,
/// each load waits for the one before.
fn chain() -> &'static [u32] {
    static CHAIN: OnceLock<Vec<u32>> = OnceLock::new();
    CHAIN.get_or_init(|| {
        let n = (2 << 20) / 4;
        let mut next: Vec<u32> = (0..n as u32).collect();
        let mut s = 0x9E37_79B9_7F4A_7C15u64;
        for i in (1..n).rev() {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            next.swap(i, (s % i as u64) as usize);
        }
        next
    })
}

/// The machine's memory latency now, ns per dependent load from memory: the chain is flushed
/// from every cache (so what the job before left cached does not count), then the median of
/// three chases of 2,000 loads (under a millisecond in all). `None` where the caches cannot be
/// flushed (x86-64 only).
pub fn memory_latency() -> Option<f64> {
    let chain = chain();
    if !flush(chain) {
        return None;
    }
    let mut at = 0u32;
    let mut times: Vec<f64> = (0..3)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..2000 {
                at = chain[at as usize];
            }
            t.elapsed().as_nanos() as f64 / 2000.0
        })
        .collect();
    std::hint::black_box(at);
    times.sort_by(f64::total_cmp);
    Some(times[1])
}

/// The time of a fixed burst of arithmetic (eight independent multiply-add chains: as fast as
/// the core's execution units allow), ns: a virtual CPU whose core's other hyperthread runs a
/// neighbour's work gets fewer of them, and its `/proc` shows no steal. The median of three.
pub fn compute_time() -> f64 {
    let mut times: Vec<f64> = (0..3)
        .map(|k| crate::run::gauge::burst(100_000, k) as f64)
        .collect();
    times.sort_by(f64::total_cmp);
    times[1]
}

/// Evicts `data` from every cache level; false where that is not supported.
fn flush(data: &[u32]) -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        for line in data.chunks(16) {
            // SAFETY: the pointer is to live memory of this slice; clflush has no other
            // precondition and is part of SSE2, which every x86-64 processor has.
            unsafe { std::arch::x86_64::_mm_clflush(line.as_ptr().cast()) };
        }
        // SAFETY: a fence has no preconditions.
        unsafe { std::arch::x86_64::_mm_mfence() };
        true
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = data;
        false
    }
}

/// Probes the run's median speed is taken over, at most (the latest).
const HISTORY: usize = 4096;

/// The run's median speed after its jobs so far (`None` under 8 of them; the latest 4,096
/// when there are more); records `after`, the probe after this job, for the jobs to come.
pub fn speed_baseline(after: Option<Speed>) -> Option<Speed> {
    static PROBES: Mutex<Vec<Speed>> = Mutex::new(Vec::new());
    let mut h = PROBES.lock().unwrap_or_else(|e| e.into_inner());
    let median = |f: fn(&Speed) -> f64| {
        let mut v: Vec<f64> = h.iter().map(f).collect();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let base = (h.len() >= 8).then(|| Speed {
        memory_ns: median(|s| s.memory_ns),
        compute_ns: median(|s| s.compute_ns),
    });
    if let Some(s) = after {
        if h.len() == HISTORY {
            h.remove(0);
        }
        h.push(s);
    }
    base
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
        speed: None,
    }
}

/// What happened between two probes, why the job is noisy if it is, and whether other
/// processes kept the machine busy during it. `wet_ns` are the job's wet samples in order
/// (empty for jobs without). `busy_before`: other processes were busy during the job just
/// before, so a job too short for `/proc/stat`'s 10 ms ticks that shows them busy too is
/// judged noisy (and busy). `baseline`: the run's median speed (see [`speed_baseline`]),
/// against which the machine's speed before and after the job is judged.
pub fn judge(
    before: &Probe,
    after: &Probe,
    wet_ns: &[u64],
    busy_before: bool,
    baseline: Option<Speed>,
    core: Option<(CoreGauge, Option<f64>)>,
) -> (Interference, Option<String>, bool) {
    let wall = after.at.duration_since(before.at).as_nanos().max(1) as f64;
    let busy = after.busy_ns.saturating_sub(before.busy_ns) as f64;
    let ours = after.host_ns.saturating_sub(before.host_ns) as f64
        + match (before.worker_ns, after.worker_ns) {
            (Some(a), Some(b)) => b.saturating_sub(a) as f64,
            _ => 0.0,
        };
    let steal = after.steal_ns.saturating_sub(before.steal_ns) as f64;
    // Steal is in the machine's busy time, but it is no process's: judged apart.
    let others = (busy - ours - steal).max(0.0);
    let i = Interference {
        load_before: before.load1,
        load_after: after.load1,
        others_cores: others / wall,
        steal_cores: steal / wall,
        memory_latency_ratio: slowdown(before, after, baseline, |s| s.memory_ns),
        compute_time_ratio: slowdown(before, after, baseline, |s| s.compute_ns),
        memory_ns: faster(before, after, |s| s.memory_ns),
        compute_ns: faster(before, after, |s| s.compute_ns),
        core_ns: core.map(|(g, _)| g.core_ns as f64),
        gauge_kind: core.map(|_| crate::run::gauge::GAUGE_KIND),
        core_ratio: core.and_then(|(g, base)| Some(g.core_ns as f64 / base.filter(|&b| b > 0.0)?)),
        slow_core_samples: core.map_or(0, |(g, _)| g.left_out),
        slow_core_kept: core.map_or(0, |(g, _)| g.slow_kept),
        interrupted_samples: core.map_or(0, |(g, _)| g.interrupted),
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
    } else if let Some(r) = i.memory_latency_ratio.filter(|&r| r > MACHINE_SLOW) {
        Some(format!(
            "the machine was slow: memory latency {r:.2}x this run's median before and after \
             the job"
        ))
    } else {
        core_or_drift(&i, wet_ns)
    };
    (i, why, measured || by_context)
}

/// The last reasons of [`judge`]'s chain: the worker's core (slow over the run's fastest, or
/// slow samples kept), the host's burst where the worker had no gauge, then drift.
fn core_or_drift(i: &Interference, wet_ns: &[u64]) -> Option<String> {
    if let Some(r) = i.core_ratio.filter(|&r| r > MACHINE_SLOW) {
        Some(format!(
            "the worker's core was slow: a fixed burst of arithmetic on it took {r:.2}x this \
             run's fastest during the samples"
        ))
    } else if i.slow_core_kept > 0 {
        Some(format!(
            "the worker's core slowed down during the job: {} of its samples taken at over \
             {SLOW_CORE}x its fastest gauge or interrupted were kept (too few were taken at its \
             fast speed)",
            i.slow_core_kept
        ))
    } else if let Some(r) = i
        .compute_time_ratio
        .filter(|&r| r > MACHINE_SLOW && i.core_ns.is_none())
    {
        Some(format!(
            "the machine was slow: a fixed burst of arithmetic took {r:.2}x this run's median \
             before and after the job"
        ))
    } else {
        drift(wet_ns).or_else(|| two_speeds(wet_ns))
    }
}

/// Judges every gauged row's core again against the whole run's fastest speed
/// ([`crate::run::gauge::fast_of`] its jobs' gauges, from 8 of them), where each was judged
/// against the jobs before it: a run that started in a slow stretch judged its first jobs
/// against that. Every row's `core_ratio` is set over that speed; its reason changes only
/// where it came from the core or drift (a busy machine's stands). Returns the indices of the
/// rows that changed (their ratio or their verdict), and the fast speed, ns.
pub fn rejudge_cores(rows: &mut [Row]) -> (Vec<usize>, Option<f64>) {
    let mut gauges: Vec<f64> = rows
        .iter()
        .filter(|r| !r.is_reused())
        .filter_map(|r| r.interference.as_ref()?.core_ns)
        .collect();
    gauges.sort_by(f64::total_cmp);
    let base = match crate::run::gauge::fast_of(&gauges) {
        Some(b) if gauges.len() >= 8 && b > 0.0 => b,
        _ => return (Vec::new(), None),
    };
    let mut changed = Vec::new();
    for (k, row) in rows.iter_mut().enumerate() {
        let Some(i) = row.interference.as_mut() else {
            continue;
        };
        let Some(core) = i.core_ns else {
            continue;
        };
        // A row merged from sittings holds their frames one after the other: each sitting's
        // drift was judged as it was measured, and their difference is in the row's interval.
        let frames: &[u64] = if row.sittings.is_some() {
            &[]
        } else {
            &row.frames_ns
        };
        let was = core_or_drift(i, frames);
        let ratio = Some(core / base);
        let moved = i.core_ratio != ratio;
        i.core_ratio = ratio;
        let now = core_or_drift(i, frames);
        let rejudged = row.noisy == was && now != row.noisy;
        if rejudged {
            row.noisy = now;
        }
        if moved || rejudged {
            changed.push(k);
        }
    }
    (changed, Some(base))
}

/// The faster of the probes before and after a job, by `metric`.
fn faster(before: &Probe, after: &Probe, metric: fn(&Speed) -> f64) -> Option<f64> {
    Some(metric(&before.speed?).min(metric(&after.speed?)))
}

/// How much slower than `baseline` the machine was on both sides of a job, by `metric`: the
/// faster of the probe before and the one after, over the baseline.
fn slowdown(
    before: &Probe,
    after: &Probe,
    baseline: Option<Speed>,
    metric: fn(&Speed) -> f64,
) -> Option<f64> {
    let (a, b, m) = (before.speed?, after.speed?, baseline?);
    (metric(&m) > 0.0).then(|| metric(&a).min(metric(&b)) / metric(&m))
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
            "drift: the second half of the samples is {:.0}% {} than the first",
            change.abs() * 100.0,
            if change > 0.0 { "slower" } else { "faster" }
        )
    })
}

/// The median of `samples` over their fastest fifth's slowest ([`two_speeds`]) past this: a
/// fifth of the samples or more ran this much faster than the median.
pub const TWO_SPEEDS: f64 = 1.25;

/// A job measured at two speeds: the fastest fifth of `samples` (5 or more) ran over
/// [`TWO_SPEEDS`] times faster than their median. The VM this was built on has stretches that
/// slow lyon's calls 1.7x while the core's gauge reads 1.1x (thesis-triangle at 19,881
/// primitives: 11.8 ms and 19.7 ms calls in one job), whatever their order, which a drift
/// check misses; a steady job's fifth is within a few percent of its median.
pub fn two_speeds(samples: &[u64]) -> Option<String> {
    if samples.len() < 5 {
        return None;
    }
    let mut v = samples.to_vec();
    v.sort_unstable();
    let (fast, median) = (v[v.len() / 5] as f64, v[v.len() / 2] as f64);
    (fast > 0.0 && median / fast > TWO_SPEEDS).then(|| {
        format!(
            "two speeds: the fastest fifth of its {} samples ran {:.2}x faster than their median",
            v.len(),
            median / fast
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_at_two_speeds_are_told_from_steady_ones_and_from_drift() {
        // Three calls at 11.8 ms among five at 19.7 ms, interleaved: no drift, two speeds.
        let calls = [
            19_700, 11_800, 19_600, 19_800, 11_700, 19_700, 11_900, 19_650,
        ];
        assert_eq!(drift(&calls), None);
        let why = two_speeds(&calls).unwrap();
        assert!(
            why.contains("fastest fifth of its 8 samples ran 1.67x faster"),
            "{why}"
        );
        // A steady job with one fast and one slow outlier is not.
        let steady = [
            1_000, 1_010, 990, 1_020, 700, 1_005, 1_400, 995, 1_000, 1_010,
        ];
        assert_eq!(two_speeds(&steady), None);
        // Nor are fewer than five samples.
        assert_eq!(two_speeds(&[10, 20, 20, 20]), None);
    }

    fn at(start: Instant, ms: u64, busy_ms: u64) -> Probe {
        Probe {
            at: start + std::time::Duration::from_millis(ms),
            busy_ns: busy_ms * 1_000_000,
            steal_ns: 0,
            host_ns: 0,
            worker_ns: Some(0),
            load1: 1.0,
            speed: None,
        }
    }

    #[test]
    fn a_short_job_is_noisy_only_when_the_job_before_was_busy_too() {
        let t = Instant::now();
        // 15 ms of other CPU in a 20 ms job: under the 20 ms floor of tick counts.
        let (before, after) = (at(t, 0, 0), at(t, 20, 15));
        let (_, why, busy) = judge(&before, &after, &[], false, None, None);
        assert_eq!((why, busy), (None, false));
        let (i, why, busy) = judge(&before, &after, &[], true, None, None);
        assert!((i.others_cores - 0.75).abs() < 1e-9 && busy);
        assert!(why.unwrap().contains("about 75% of a core"));
        // A long busy job is noisy, and busy, by itself.
        let (_, why, busy) = judge(&at(t, 0, 0), &at(t, 200, 150), &[], false, None, None);
        assert!(why.unwrap().contains("75% of a core") && busy);
    }

    #[test]
    fn steal_makes_a_job_noisy_even_where_its_interrupted_samples_were_left_out() {
        let t = Instant::now();
        // 40 ms stolen in a 200 ms job (20% of a core), and no other process: steal is not
        // counted as other processes' CPU.
        let (before, mut after) = (at(t, 0, 0), at(t, 200, 40));
        after.steal_ns = 40_000_000;
        let (i, why, busy) = judge(&before, &after, &[], false, None, None);
        assert!(why.unwrap().contains("stole 20% of a core") && !busy);
        assert_eq!(i.others_cores, 0.0);
        // The worker left out the samples that lost their CPU, but a hypervisor stealing
        // this much runs neighbours beside the samples it left alone too.
        let gauge = CoreGauge {
            core_ns: 8_000,
            left_out: 2,
            interrupted: 2,
            ..CoreGauge::default()
        };
        let (i, why, _) = judge(&before, &after, &[], false, None, Some((gauge, None)));
        assert!(why.unwrap().contains("stole 20%"));
        assert_eq!(i.interrupted_samples, 2);
    }

    #[test]
    fn rows_are_judged_again_against_the_whole_runs_fastest_core() {
        use crate::measure::{JobLabel, Status, Suite};
        // A run that began in a slow stretch (gauge 12 us) and went fast (8 us) after its
        // first 10 jobs: those were judged against each other, clean. One row stays noisy for
        // other processes, whatever its core.
        let mut rows: Vec<Row> = (0..30)
            .map(|k| {
                let label = JobLabel::for_test(k, "p", &format!("s{k}"), Suite::Render);
                let mut row = Row::failed(label, &Status::Ok, None);
                let mut i = Interference::for_test();
                i.core_ns = Some(if k < 10 { 12_000.0 } else { 8_000.0 });
                i.core_ratio = Some(1.0);
                row.interference = Some(i);
                row
            })
            .collect();
        rows[3].noisy = Some("other processes used 80% of a core during the job".into());
        let (changed, base) = rejudge_cores(&mut rows);
        assert_eq!(base, Some(8_000.0));
        // The first ten rows' ratios moved to 1.5 (the rest's stay 1.0); the nine of them not
        // noisy already are now noisy for their core.
        assert_eq!(changed, (0..10).collect::<Vec<_>>());
        let noisy: Vec<usize> = (0..30).filter(|&k| rows[k].noisy.is_some()).collect();
        assert_eq!(noisy, (0..10).collect::<Vec<_>>());
        assert!(rows[0].noisy.as_deref().unwrap().contains("took 1.50x"));
        assert!(rows[3]
            .noisy
            .as_deref()
            .unwrap()
            .starts_with("other processes"));
        assert_eq!(rows[3].interference.as_ref().unwrap().core_ratio, Some(1.5));
        assert!(rows[10..].iter().all(|r| r.noisy.is_none()));
        // Judged again, nothing changes.
        assert!(rejudge_cores(&mut rows).0.is_empty());
        // A row merged from two sittings 30% apart (their frames one after the other) whose
        // mean gauge turns out slow: judged for its core, its sittings' step not taken for
        // drift (which would have read as the reason it already had, and kept it clean).
        let merged = &mut rows[12];
        merged.frames_ns = [vec![100_000; 10], vec![130_000; 10]].concat();
        merged.sittings = Some(crate::measure::records::Sittings::default());
        merged.interference.as_mut().unwrap().core_ns = Some(12_000.0);
        rejudge_cores(&mut rows);
        assert!(rows[12].noisy.as_deref().unwrap().contains("took 1.50x"));
    }

    #[test]
    fn a_step_in_the_frames_is_drift_and_steady_frames_are_not() {
        let mut steps = vec![15_500_000u64; 8];
        steps.extend(vec![25_500_000u64; 12]);
        assert!(drift(&steps).unwrap().contains("slower"));
        let steady: Vec<u64> = (0..40).map(|i| 10_000_000 + (i % 5) * 50_000).collect();
        assert_eq!(drift(&steady), None);
    }

    #[test]
    fn a_job_between_two_slow_probes_is_noisy_and_one_slow_probe_is_not() {
        let t = Instant::now();
        let (before, after) = (at(t, 0, 0), at(t, 100, 0));
        let sp = |memory_ns, compute_ns| {
            Some(Speed {
                memory_ns,
                compute_ns,
            })
        };
        let judged = |a, b| {
            judge(
                &before.with_speed(a),
                &after.with_speed(b),
                &[],
                false,
                sp(100.0, 1e5),
                None,
            )
        };
        let (i, why, busy) = judged(sp(140.0, 1e5), sp(150.0, 1e5));
        assert_eq!(i.memory_latency_ratio, Some(1.4));
        assert!(why.unwrap().contains("memory latency 1.40x") && !busy);
        let (i, why, _) = judged(sp(100.0, 1.5e5), sp(100.0, 1.6e5));
        assert_eq!(i.compute_time_ratio, Some(1.5));
        assert!(why.unwrap().contains("arithmetic took 1.50x"));
        // One slow probe of two is a probe's own noise.
        let (i, why, _) = judged(sp(100.0, 1e5), sp(180.0, 2e5));
        assert_eq!(
            (i.memory_latency_ratio, i.compute_time_ratio, why),
            (Some(1.0), Some(1.0), None)
        );
    }

    #[test]
    fn the_speed_reads_and_is_reused_only_when_fresh() {
        let Some(a) = speed(false) else {
            return;
        };
        assert!(a.memory_ns > 0.0 && a.compute_ns > 0.0, "{a:?}");
        assert_eq!(speed(true), Some(a));
        std::thread::sleep(Duration::from_millis(120));
        assert!(speed(true).is_some());
    }

    #[test]
    fn a_slow_worker_core_is_noisy_and_then_the_host_probe_is_not_asked() {
        let t = Instant::now();
        let (before, after) = (at(t, 0, 0), at(t, 100, 0));
        let sp = Some(Speed {
            memory_ns: 100.0,
            compute_ns: 1.6e5,
        });
        let base = Some(Speed {
            memory_ns: 100.0,
            compute_ns: 1e5,
        });
        let gauge = |core_ns, left_out| CoreGauge {
            core_ns,
            left_out,
            ..CoreGauge::default()
        };
        let judged = |core| {
            judge(
                &before.with_speed(sp),
                &after.with_speed(sp),
                &[],
                false,
                base,
                core,
            )
        };
        // The worker's core at 1.7x the run's fastest: noisy, said of the core.
        let (i, why, _) = judged(Some((gauge(14_000, 3), Some(8_200.0))));
        assert!((i.core_ratio.unwrap() - 14.0 / 8.2).abs() < 1e-9);
        assert_eq!((i.core_ns, i.slow_core_samples), (Some(14_000.0), 3));
        assert!(why
            .unwrap()
            .contains("worker's core was slow: a fixed burst of arithmetic on it took 1.71x"));
        // At its fast speed the host's slow probe (the other virtual CPU) is not a reason.
        let (_, why, _) = judged(Some((gauge(8_300, 0), Some(8_200.0))));
        assert_eq!(why, None);
        // A core that slowed down midway, with too few fast samples to leave the slow out.
        let mixed = CoreGauge {
            slow_kept: 3,
            ..gauge(8_300, 0)
        };
        let (i, why, _) = judged(Some((mixed, Some(8_200.0))));
        assert_eq!(i.slow_core_kept, 3);
        assert!(why
            .unwrap()
            .contains("slowed down during the job: 3 of its samples"));
        // Without a gauge the host's probe still judges.
        let (_, why, _) = judged(None);
        assert!(why.unwrap().contains("arithmetic took 1.60x"));
    }
}
