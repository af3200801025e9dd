//! The speed of the worker's own core, gauged between its samples. On a virtual machine each
//! virtual CPU runs on whatever physical core the hypervisor gives it, next to whatever its
//! neighbours run there: the same frame can take 2.3x as long for seconds at a time, and a
//! probe taken by the host runs on the other virtual CPU and sees none of it. So the worker
//! times a fixed burst of arithmetic on its measuring thread after each timed sample; a sample
//! whose burst took over [`SLOW_CORE`] times the job's fastest was taken while the core ran
//! slow, and is left out while enough samples remain.

use serde::{Deserialize, Serialize};
use std::sync::Mutex;
use std::time::Instant;

use crate::run::sampling::{should_stop, Stop};

/// A sample whose gauge took more than this times the job's fastest gauge was taken on a slow
/// core (the gauge is steady to a few percent; a slow core takes 1.5 to 2x).
pub const SLOW_CORE: f64 = 1.25;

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

/// A fixed burst of arithmetic on this thread (eight independent multiply-add chains, about
/// 8 us on a 2-core EPYC virtual machine at its fast speed), ns.
pub fn core_gauge() -> u64 {
    burst(3000, 0)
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
}

impl Gauged {
    /// An empty series with room for `n` samples.
    pub fn with_capacity(n: usize) -> Gauged {
        Gauged {
            times: Vec::with_capacity(n),
            gauges: Vec::with_capacity(n),
        }
    }

    /// Records a sample of `ns` and gauges the core after it.
    pub fn push(&mut self, ns: u64) {
        self.times.push(ns);
        self.gauges.push(core_gauge());
    }

    /// Records a sample with its gauge (tests).
    #[cfg(test)]
    pub fn push_gauged(&mut self, ns: u64, gauge_ns: u64) {
        self.times.push(ns);
        self.gauges.push(gauge_ns);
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

    /// Whether sample `i` was taken on a core slower than `fastest` allows.
    fn slow(&self, i: usize, fastest: Option<u64>) -> bool {
        fastest.is_some_and(|f| self.gauges[i] as f64 > f as f64 * SLOW_CORE)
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

    /// Which samples are kept: those at the `fastest` gauge's speed when at least `keep_min`
    /// are, every sample otherwise.
    pub fn mask(&self, fastest: Option<u64>, keep_min: usize) -> Vec<bool> {
        let fast: Vec<bool> = (0..self.len()).map(|i| !self.slow(i, fastest)).collect();
        if fast.iter().filter(|&&f| f).count() >= keep_min.max(1) {
            fast
        } else {
            vec![true; self.len()]
        }
    }

    /// The kept samples (see [`Gauged::mask`]) and what their gauges say.
    pub fn finish(self, fastest: Option<u64>, keep_min: usize) -> Finished {
        let mask = self.mask(fastest, keep_min);
        let kept = mask.iter().filter(|&&k| k).count();
        let slow = (0..self.len())
            .filter(|&i| mask[i] && self.slow(i, fastest))
            .count();
        // Under a fifth of the kept samples does not move the median; over four fifths, the
        // median is the slow speed's (and the row's gauge says so).
        let mixed = slow * 5 >= kept && slow * 5 <= kept * 4;
        let slow_kept = if mixed { slow as u32 } else { 0 };
        Finished {
            times: keep(&self.times, &mask),
            gauges: keep(&self.gauges, &mask),
            left_out: mask.iter().filter(|&&k| !k).count() as u32,
            slow_kept,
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
        s.push(5);
        assert_eq!((s.len(), s.is_empty()), (1, false));
    }
}
