//! The speed of the worker's own core, gauged between its samples. On a virtual machine each
//! virtual CPU runs on whatever physical core the hypervisor gives it, next to whatever its
//! neighbours run there: the same frame can take 2.3x as long for seconds at a time, and a
//! probe taken by the host runs on the other virtual CPU and sees none of it. So the worker
//! times a fixed burst of arithmetic on its measuring thread after each timed sample; a sample
//! whose burst took over [`SLOW_CORE`] times the job's fastest was taken while the core ran
//! slow, and is left out while enough samples remain. So is a sample during which the thread
//! lost its CPU (see [`INTERRUPTED`]): the hypervisor ran another machine on the virtual CPU,
//! or another process ran on it.

use serde::{Deserialize, Serialize};
use std::sync::Mutex;
use std::time::Instant;

use crate::run::sampling::{should_stop, Stop};

/// A sample whose gauge took more than this times the job's fastest gauge was taken on a slow
/// core (the gauge is steady to a few percent; a slow core takes 1.5 to 2x).
pub const SLOW_CORE: f64 = 1.25;

/// A sample of a plugin that computes on the measuring thread (the median sample had its CPU
/// for all but this share of it) whose thread was off its CPU for over this share of the
/// sample was interrupted: stolen by the hypervisor (a kernel with paravirtual steal
/// accounting leaves that out of a thread's CPU time) or taken by another process. A steady
/// sample is off its CPU for about 0.1% of it; one the hypervisor interrupted, for 5-60%
/// (a 1.2 ms sample on a busy VM lost up to 2.8 ms). A plugin that waits for a GPU or for
/// threads of its own is off its CPU on every sample: its samples are not judged so.
pub const INTERRUPTED: f64 = 0.03;

/// This thread's CPU time, ns (`CLOCK_THREAD_CPUTIME_ID`; 0 where it cannot be read).
pub fn thread_cpu_ns() -> u64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes one timespec, which `t` is.
    let ok = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) } == 0;
    if ok {
        t.tv_sec as u64 * 1_000_000_000 + t.tv_nsec as u64
    } else {
        0
    }
}

/// A timed sample's two clocks: the wall clock and the thread's CPU time (read outside the
/// wall clock's interval, so its cost is not in the sample).
#[derive(Clone, Copy, Debug)]
pub struct SampleClock {
    cpu: u64,
    wall: Instant,
}

impl SampleClock {
    /// Starts both clocks.
    pub fn start() -> SampleClock {
        let cpu = thread_cpu_ns();
        SampleClock {
            cpu,
            wall: Instant::now(),
        }
    }

    /// The wall time since the start, ns.
    pub fn wall_ns(&self) -> u64 {
        self.wall.elapsed().as_nanos() as u64
    }

    /// The time since the start the thread was off its CPU, ns.
    pub fn off_ns(&self) -> u64 {
        let cpu = thread_cpu_ns().saturating_sub(self.cpu);
        self.wall_ns().saturating_sub(cpu)
    }
}

/// The fewest fast samples a series keeps before it leaves its slow ones out: `min` with
/// adaptive sampling (`target_ci` above 0), never with fixed counts (every sample asked for is
/// kept).
pub fn keep_floor(target_ci: f64, min: usize) -> usize {
    if target_ci > 0.0 {
        min
    } else {
        usize::MAX
    }
}

/// The kind of gauge [`core_gauge`] is, recorded with each row's gauge: two rows' gauges
/// are compared only when of one kind. Kind 2 is [`burst`]'s loop with its code placed at a
/// 64-byte boundary; kind 1 (rows without a kind) was the compiler's placement of it, which
/// each build of the host moved: two builds' gauges read 6.1 and 7.4 us at one core speed
/// (and a loop inlined in two places could read differently in each).
pub const GAUGE_KIND: u32 = 2;

/// A fixed burst of arithmetic on this thread: [`burst`]'s eight independent multiply-add
/// chains, 3,000 steps, each step's values stored and loaded again, so that both the core's
/// multiplier and its path to memory (a neighbour on the same core slows both) bound it;
/// about 8 us on a 2-core EPYC virtual machine at its fast speed, ns. On x86-64 the loop is
/// one piece of code at a fixed alignment (see [`GAUGE_KIND`]); elsewhere it is `burst`.
pub fn core_gauge() -> u64 {
    placed_burst(3000)
}

/// [`burst`]'s loop, written out at a 64-byte boundary, ns.
#[cfg(target_arch = "x86_64")]
#[inline(never)]
fn placed_burst(steps: u32) -> u64 {
    let mut x = [1u64, 2, 3, 4, 5, 6, 7, 8];
    let t = Instant::now();
    // SAFETY: the loop reads and writes only `x`'s eight words, through `p`, and counts `n`
    // down from `steps` (at least 1). Each step loads the words the step before stored.
    unsafe {
        std::arch::asm!(
            ".p2align 6",
            "2:",
            "mov {a}, qword ptr [{p}]",
            "mov {b}, qword ptr [{p} + 8]",
            "mov {c}, qword ptr [{p} + 16]",
            "mov {d}, qword ptr [{p} + 24]",
            "mov {e}, qword ptr [{p} + 32]",
            "mov {f}, qword ptr [{p} + 40]",
            "mov {g}, qword ptr [{p} + 48]",
            "mov {h}, qword ptr [{p} + 56]",
            "imul {a}, {mul}", "add {a}, {add}",
            "imul {b}, {mul}", "add {b}, {add}",
            "imul {c}, {mul}", "add {c}, {add}",
            "imul {d}, {mul}", "add {d}, {add}",
            "imul {e}, {mul}", "add {e}, {add}",
            "imul {f}, {mul}", "add {f}, {add}",
            "imul {g}, {mul}", "add {g}, {add}",
            "imul {h}, {mul}", "add {h}, {add}",
            "mov qword ptr [{p}], {a}",
            "mov qword ptr [{p} + 8], {b}",
            "mov qword ptr [{p} + 16], {c}",
            "mov qword ptr [{p} + 24], {d}",
            "mov qword ptr [{p} + 32], {e}",
            "mov qword ptr [{p} + 40], {f}",
            "mov qword ptr [{p} + 48], {g}",
            "mov qword ptr [{p} + 56], {h}",
            "dec {n:e}",
            "jnz 2b",
            p = in(reg) x.as_mut_ptr(),
            n = inout(reg) steps.max(1) => _,
            mul = in(reg) 6_364_136_223_846_793_005u64,
            add = in(reg) 1_442_695_040_888_963_407u64,
            a = out(reg) _, b = out(reg) _, c = out(reg) _, d = out(reg) _,
            e = out(reg) _, f = out(reg) _, g = out(reg) _, h = out(reg) _,
            options(nostack),
        );
    }
    let ns = t.elapsed().as_nanos() as u64;
    std::hint::black_box(x);
    ns
}

/// [`burst`] elsewhere.
#[cfg(not(target_arch = "x86_64"))]
#[inline(never)]
fn placed_burst(steps: u32) -> u64 {
    burst(steps, 0)
}

/// `steps` steps of eight independent multiply-add chains (as fast as the core's execution
/// units allow; `seed` varies the last chain's start), ns.
pub fn burst(steps: u32, seed: u64) -> u64 {
    let mut x = [1u64, 2, 3, 4, 5, 6, 7, 8 + seed];
    let t = Instant::now();
    for _ in 0..steps {
        for v in x.iter_mut() {
            *v = v
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
        }
        x = std::hint::black_box(x);
    }
    t.elapsed().as_nanos() as u64
}

/// A series of timed samples, each with the core's gauge taken right after it.
#[derive(Debug, Default)]
pub struct Gauged {
    times: Vec<u64>,
    gauges: Vec<u64>,
    /// The time each sample's thread was off its CPU, ns (per frame, as `times`).
    off: Vec<u64>,
}

impl Gauged {
    /// An empty series with room for `n` samples.
    pub fn with_capacity(n: usize) -> Gauged {
        Gauged {
            times: Vec::with_capacity(n),
            gauges: Vec::with_capacity(n),
            off: Vec::with_capacity(n),
        }
    }

    /// Records a sample of `ns` a frame, of `frames` frames timed from `clock`'s start, and
    /// gauges the core after it; then the time off the CPU since the start, the gauge's
    /// included (on its CPU, the gauge adds nothing to it, and the gauge follows the sample
    /// as it would without the clock).
    pub fn push(&mut self, ns: u64, clock: &SampleClock, frames: u64) {
        self.times.push(ns);
        self.gauges.push(core_gauge());
        self.off.push(clock.off_ns() / frames.max(1));
    }

    /// Records a sample with its gauge, never off its CPU (tests).
    #[cfg(test)]
    pub fn push_gauged(&mut self, ns: u64, gauge_ns: u64) {
        self.push_off(ns, gauge_ns, 0);
    }

    /// Records a sample with its gauge and its time off the CPU (tests).
    #[cfg(test)]
    pub fn push_off(&mut self, ns: u64, gauge_ns: u64, off_ns: u64) {
        self.times.push(ns);
        self.gauges.push(gauge_ns);
        self.off.push(off_ns);
    }

    /// Samples taken so far, kept or not.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether no sample was taken.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// The fastest gauge so far.
    pub fn fastest(&self) -> Option<u64> {
        self.gauges.iter().copied().min()
    }

    /// Whether sample `i` was off its CPU for over [`INTERRUPTED`] of it.
    fn off_cpu(&self, i: usize) -> bool {
        self.off[i] as f64 > self.times[i] as f64 * INTERRUPTED
    }

    /// Whether the plugin computes on the measuring thread: its median sample was not off
    /// its CPU (see [`INTERRUPTED`]); only then is a sample judged on its time off the CPU.
    pub fn on_cpu(&self) -> bool {
        let on = (0..self.len()).filter(|&i| !self.off_cpu(i)).count();
        on * 2 > self.len()
    }

    /// Whether sample `i` was interrupted, for a series `on_cpu`.
    fn interrupted(&self, i: usize, on_cpu: bool) -> bool {
        on_cpu && self.off_cpu(i)
    }

    /// Whether sample `i` was taken on a core slower than `fastest` allows, or interrupted
    /// (`on_cpu`: see [`Gauged::on_cpu`]).
    fn slow(&self, i: usize, fastest: Option<u64>, on_cpu: bool) -> bool {
        fastest.is_some_and(|f| self.gauges[i] as f64 > f as f64 * SLOW_CORE)
            || self.interrupted(i, on_cpu)
    }

    /// Whether the series stops (see [`should_stop`]), judged on the samples it would keep
    /// (see [`Gauged::mask`]): once `keep_min` were taken at the `fastest` gauge's speed, a
    /// core that slowed down does not end the series on its slow samples.
    pub(crate) fn stop(
        &self,
        fastest: Option<u64>,
        keep_min: usize,
        min: usize,
        target: f64,
        over_budget: bool,
    ) -> Option<Stop> {
        let kept = keep(&self.times, &self.mask(fastest, keep_min));
        should_stop(&kept, min, target, over_budget)
    }

    /// Which samples are kept: those at the `fastest` gauge's speed and not interrupted when
    /// at least `keep_min` are; else those not interrupted when as many are (a slow core's
    /// sample timed the plugin at a slower speed, an interrupted one timed time it did not
    /// run); every sample otherwise.
    pub fn mask(&self, fastest: Option<u64>, keep_min: usize) -> Vec<bool> {
        self.mask_on(fastest, keep_min, self.on_cpu())
    }

    /// [`Gauged::mask`], for a series whose [`Gauged::on_cpu`] is `on_cpu`.
    fn mask_on(&self, fastest: Option<u64>, keep_min: usize, on_cpu: bool) -> Vec<bool> {
        let enough = |m: &[bool]| m.iter().filter(|&&k| k).count() >= keep_min.max(1);
        let fast: Vec<bool> = (0..self.len())
            .map(|i| !self.slow(i, fastest, on_cpu))
            .collect();
        if enough(&fast) {
            return fast;
        }
        let whole: Vec<bool> = (0..self.len())
            .map(|i| !self.interrupted(i, on_cpu))
            .collect();
        if enough(&whole) {
            whole
        } else {
            vec![true; self.len()]
        }
    }

    /// The kept samples (see [`Gauged::mask`]) and what their gauges say.
    pub fn finish(self, fastest: Option<u64>, keep_min: usize) -> Finished {
        let on_cpu = self.on_cpu();
        let mask = self.mask_on(fastest, keep_min, on_cpu);
        let kept = mask.iter().filter(|&&k| k).count();
        let slow = (0..self.len())
            .filter(|&i| mask[i] && self.slow(i, fastest, on_cpu))
            .count();
        let interrupted = (0..self.len())
            .filter(|&i| !mask[i] && self.interrupted(i, on_cpu))
            .count() as u32;
        // Under a fifth of the kept samples does not move the median; over four fifths, the
        // median is the slow speed's (and the row's gauge says so).
        let mixed = slow * 5 >= kept && slow * 5 <= kept * 4;
        let slow_kept = if mixed { slow as u32 } else { 0 };
        Finished {
            times: keep(&self.times, &mask),
            gauges: keep(&self.gauges, &mask),
            left_out: mask.iter().filter(|&&k| !k).count() as u32,
            slow_kept,
            interrupted,
        }
    }
}

/// A finished series: its kept samples, the gauges after them, the samples left out and the
/// kept ones taken on a slow core (too few were taken at the fast speed to leave them out),
/// counted where they are a fifth to four fifths of the kept ones: the median mixes speeds.
#[derive(Debug, Default, PartialEq)]
pub struct Finished {
    /// The kept samples, ns, in order.
    pub times: Vec<u64>,
    /// The gauge after each kept sample, ns.
    pub gauges: Vec<u64>,
    /// Samples left out.
    pub left_out: u32,
    /// Kept samples taken on a slow core.
    pub slow_kept: u32,
    /// Of those left out, the samples interrupted (see [`INTERRUPTED`]).
    pub interrupted: u32,
}

/// The faster of two gauges, where known.
pub fn faster(a: Option<u64>, b: Option<u64>) -> Option<u64> {
    match (a, b) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    }
}

/// The values of `v` whose `mask` entry is true.
pub fn keep(v: &[u64], mask: &[bool]) -> Vec<u64> {
    v.iter()
        .zip(mask)
        .filter(|(_, &k)| k)
        .map(|(&x, _)| x)
        .collect()
}

/// The record of a job's finished series (their gauges and samples left out or kept slow).
pub fn record(series: &[&Finished]) -> Option<CoreGauge> {
    let mut gauges: Vec<u64> = series
        .iter()
        .flat_map(|s| s.gauges.iter().copied())
        .collect();
    if gauges.is_empty() {
        return None;
    }
    gauges.sort_unstable();
    Some(CoreGauge {
        core_ns: gauges[gauges.len() / 2],
        left_out: series.iter().map(|s| s.left_out).sum(),
        slow_kept: series.iter().map(|s| s.slow_kept).sum(),
        interrupted: series.iter().map(|s| s.interrupted).sum(),
    })
}

/// The worker's core during a job's timed samples.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CoreGauge {
    /// The median gauge ([`core_gauge`]) over the kept samples, ns.
    pub core_ns: u64,
    /// Samples left out for a slow core.
    pub left_out: u32,
    /// Samples kept though taken on a slow core (too few were taken at its fast speed).
    #[serde(default)]
    pub slow_kept: u32,
    /// Of those left out, the samples that lost their CPU (see [`INTERRUPTED`]).
    #[serde(default)]
    pub interrupted: u32,
}

/// Gauges the run's fastest core speed is taken over, at most (the latest).
const HISTORY: usize = 4096;

/// The fast core speed of jobs' gauges, sorted: the 2nd percentile (the fastest of fewer than
/// 50; of more, the fastest but for a rare odd one). A gauge is not read faster than the core
/// runs, and a run may spend most of its time in a slow stretch: a median or a 10th percentile
/// would take that stretch's speed for the fast one.
pub fn fast_of(sorted: &[f64]) -> Option<f64> {
    sorted.get(sorted.len() / 50).copied()
}

/// The run's fast core speed after its jobs so far ([`fast_of`] their gauges; `None` under
/// 8 of them). Records `core_ns`, this job's, for the jobs to come.
pub fn baseline(core_ns: Option<u64>) -> Option<f64> {
    static GAUGES: Mutex<Vec<u64>> = Mutex::new(Vec::new());
    let mut h = GAUGES.lock().unwrap_or_else(|e| e.into_inner());
    let base = (h.len() >= 8).then(|| {
        let mut v: Vec<f64> = h.iter().map(|&g| g as f64).collect();
        v.sort_by(f64::total_cmp);
        fast_of(&v)
    });
    let base = base.flatten();
    if let Some(g) = core_ns {
        if h.len() == HISTORY {
            h.remove(0);
        }
        h.push(g);
    }
    base
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fast_speed_of_a_run_mostly_in_a_slow_stretch_is_its_fast_jobs() {
        // 90 jobs at 12 us and 10 at 8 us: a 10th percentile would read 12 us.
        let mut v: Vec<f64> = [vec![12_000.0; 90], vec![8_000.0; 10]].concat();
        v.sort_by(f64::total_cmp);
        assert_eq!(fast_of(&v), Some(8_000.0));
        // One odd reading under the rest does not set it, among 50 or more.
        v[0] = 1_000.0;
        assert_eq!(fast_of(&v), Some(8_000.0));
        assert_eq!(fast_of(&[]), None);
    }

    #[test]
    fn samples_on_a_slow_core_are_left_out_while_enough_remain() {
        // Frames at 52 us while the core's gauge read 12 us, then 23 us at 8 us.
        let mut g = Gauged::default();
        for _ in 0..4 {
            g.push_gauged(52_000, 12_000);
        }
        for _ in 0..8 {
            g.push_gauged(23_000, 8_000);
        }
        let f = g.fastest();
        assert_eq!(f, Some(8_000));
        // With too few fast ones, every sample is kept, and the slow ones are counted.
        let all = g.mask(f, 9);
        assert_eq!(all, vec![true; 12]);
        let done = g.finish(f, 5);
        assert_eq!(done.times, vec![23_000; 8]);
        assert_eq!((done.left_out, done.slow_kept), (4, 0));
        assert_eq!(
            record(&[&done]),
            Some(CoreGauge {
                core_ns: 8_000,
                left_out: 4,
                slow_kept: 0,
                interrupted: 0,
            })
        );
    }

    #[test]
    fn a_series_stops_on_the_samples_it_keeps_and_counts_a_mixture() {
        let mut g = Gauged::default();
        for _ in 0..20 {
            g.push_gauged(52_000, 12_000);
        }
        g.push_gauged(23_000, 8_000);
        // One fast sample of 21: all are kept, their median is the slow speed's, and the
        // series converges on them.
        let f = g.fastest();
        assert_eq!(g.stop(f, 5, 5, 0.02, false), Some(Stop::Converged));
        let done = g.finish(f, 5);
        assert_eq!(
            (done.times.len(), done.left_out, done.slow_kept),
            (21, 0, 0)
        );
        // Six slow and four fast (too few to leave the slow out): a mixture, counted.
        let mut g = Gauged::default();
        for i in 0..10 {
            let (ns, gauge) = if i < 6 {
                (52_000, 12_000)
            } else {
                (23_000, 8_000)
            };
            g.push_gauged(ns + i, gauge);
        }
        let f = g.fastest();
        assert_eq!(g.stop(f, 5, 5, 0.02, false), None);
        assert_eq!(g.stop(f, 5, 5, 0.02, true), Some(Stop::Time));
        let done = g.finish(f, 5);
        assert_eq!(
            (done.times.len(), done.left_out, done.slow_kept),
            (10, 0, 6)
        );
        // A faster gauge of another series (the dry samples) judges this one too.
        let mut wet = Gauged::default();
        for _ in 0..20 {
            wet.push_gauged(52_000, 12_000);
        }
        let done = wet.finish(faster(None, Some(8_000)), usize::MAX);
        assert_eq!((done.left_out, done.slow_kept), (0, 0));
        assert_eq!(faster(Some(9), Some(3)), Some(3));
    }

    #[test]
    fn a_steady_core_keeps_every_sample() {
        let mut g = Gauged::default();
        for i in 0..10 {
            g.push_gauged(1_000 + i, 8_000 + i * 50);
        }
        let f = g.fastest();
        let done = g.finish(f, 5);
        assert_eq!(
            (done.times.len(), done.left_out, done.slow_kept),
            (10, 0, 0)
        );
        assert_eq!(record(&[&done]).unwrap().core_ns, 8_250);
        assert_eq!(record(&[&Finished::default()]), None);
        assert_eq!(keep(&[1, 2, 3], &[true, false, true]), vec![1, 3]);
    }

    #[test]
    fn the_gauge_reads_a_positive_time() {
        let g = (0..5).map(|_| core_gauge()).min().unwrap();
        assert!(g > 0);
        let mut s = Gauged::with_capacity(1);
        s.push(5, &SampleClock::start(), 1);
        assert_eq!((s.len(), s.is_empty()), (1, false));
    }

    #[test]
    fn a_sleeping_sample_is_off_its_cpu_and_a_computing_one_is_not() {
        let clock = SampleClock::start();
        std::thread::sleep(std::time::Duration::from_millis(20));
        let (wall, off) = (clock.wall_ns(), clock.off_ns());
        assert!(wall >= 20_000_000 && off >= 15_000_000, "{wall} {off}");
        // Computing, the thread is on its CPU but for what the machine takes from it; the
        // best of five such samples is well under the threshold.
        let computing = (0..5)
            .map(|_| {
                let clock = SampleClock::start();
                std::hint::black_box(burst(200_000, 1));
                clock.off_ns() as f64 / clock.wall_ns() as f64
            })
            .fold(f64::INFINITY, f64::min);
        assert!(computing < INTERRUPTED, "{computing}");
    }

    #[test]
    fn interrupted_samples_of_a_computing_plugin_are_left_out_and_a_waiting_ones_are_kept() {
        // A plugin computing on the thread: 2 ms samples, three of ten off the CPU for 1 ms
        // (the hypervisor ran another machine), at one core speed.
        let mut g = Gauged::default();
        for i in 0..10 {
            let off = if i % 3 == 0 && i > 0 {
                1_000_000
            } else {
                2_000
            };
            g.push_off(2_000_000 + off, 8_000, off);
        }
        assert!(g.on_cpu());
        let f = g.fastest();
        let done = g.finish(f, 5);
        assert_eq!(done.times, vec![2_002_000; 7]);
        assert_eq!((done.left_out, done.interrupted), (3, 3));
        let rec = record(&[&done]).unwrap();
        assert_eq!((rec.left_out, rec.interrupted), (3, 3));
        // On a slow core for most samples, too few are fast to leave the slow out: the
        // interrupted ones are left out all the same, the slow ones kept.
        let mut g = Gauged::default();
        for i in 0..10 {
            let (gauge, off) = match i {
                0 | 1 => (8_000, 0),
                5 | 8 => (12_000, 1_000_000),
                _ => (12_000, 0),
            };
            g.push_off(2_000_000 + off, gauge, off);
        }
        let f = g.fastest();
        let done = g.finish(f, 5);
        assert_eq!(
            (done.times.len(), done.left_out, done.interrupted),
            (8, 2, 2)
        );
        assert!(done.times.iter().all(|&t| t == 2_000_000));
        // Too few uninterrupted to leave the rest out: all kept, the mixture counted.
        let mut g = Gauged::default();
        for i in 0..6 {
            let off = if i < 2 { 1_000_000 } else { 0 };
            g.push_off(2_000_000 + off, 8_000, off);
        }
        let f = g.fastest();
        let done = g.finish(f, 5);
        assert_eq!((done.times.len(), done.left_out, done.slow_kept), (6, 0, 2));
        // A plugin waiting on a GPU is off its CPU on every sample: none is judged so.
        let mut g = Gauged::default();
        for i in 0..10 {
            g.push_off(2_000_000, 8_000, 900_000 + i * 100_000);
        }
        assert!(!g.on_cpu());
        let f = g.fastest();
        let done = g.finish(f, 5);
        assert_eq!((done.times.len(), done.interrupted), (10, 0));
    }
}
