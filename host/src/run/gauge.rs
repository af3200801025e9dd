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

/// A sample whose gauge took more than this times the job's fastest gauge was taken on a slow
/// core (the gauge is steady to a few percent; a slow core takes 1.5 to 2x).
pub const SLOW_CORE: f64 = 1.25;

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

    /// Whether sample `i` was taken on a slow core.
    fn slow(&self, i: usize, fastest: u64) -> bool {
        self.gauges[i] as f64 > fastest as f64 * SLOW_CORE
    }

    /// Which samples are kept: all but those taken on a slow core when at least `min` remain
    /// (all of them otherwise).
    pub fn mask(&self, min: usize) -> Vec<bool> {
        let Some(&fastest) = self.gauges.iter().min() else {
            return Vec::new();
        };
        let fast: Vec<bool> = (0..self.len()).map(|i| !self.slow(i, fastest)).collect();
        if fast.iter().filter(|&&f| f).count() >= min.max(1) {
            fast
        } else {
            vec![true; self.len()]
        }
    }

    /// The kept samples in order (see [`Gauged::mask`]).
    pub fn kept(&self, min: usize) -> Vec<u64> {
        keep(&self.times, &self.mask(min))
    }

    /// The kept samples, the gauges taken after them and how many samples were left out.
    pub fn finish(self, min: usize) -> (Vec<u64>, Vec<u64>, u32) {
        let mask = self.mask(min);
        let left_out = mask.iter().filter(|&&k| !k).count() as u32;
        (
            keep(&self.times, &mask),
            keep(&self.gauges, &mask),
            left_out,
        )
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

/// The record of a job's gauges (those after its kept samples) and of its left-out samples.
pub fn record(gauges: &mut [u64], left_out: u32) -> Option<CoreGauge> {
    if gauges.is_empty() {
        return None;
    }
    gauges.sort_unstable();
    Some(CoreGauge {
        core_ns: gauges[gauges.len() / 2],
        left_out,
    })
}

/// The worker's core during a job's timed samples.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CoreGauge {
    /// The median gauge ([`core_gauge`]) over the kept samples, ns.
    pub core_ns: u64,
    /// Samples left out for a slow core.
    pub left_out: u32,
}

/// Gauges the run's fastest core speed is taken over, at most (the latest).
const HISTORY: usize = 4096;

/// The run's fast core speed after its jobs so far: the 10th percentile of their gauges
/// (`None` under 8 of them). Records `core_ns`, this job's, for the jobs to come.
pub fn baseline(core_ns: Option<u64>) -> Option<f64> {
    static GAUGES: Mutex<Vec<u64>> = Mutex::new(Vec::new());
    let mut h = GAUGES.lock().unwrap_or_else(|e| e.into_inner());
    let base = (h.len() >= 8).then(|| {
        let mut v = h.clone();
        v.sort_unstable();
        v[v.len() / 10] as f64
    });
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
    fn samples_on_a_slow_core_are_left_out_while_enough_remain() {
        // Frames at 52 us while the core's gauge read 12 us, then 23 us at 8 us.
        let mut g = Gauged::default();
        for _ in 0..4 {
            g.push_gauged(52_000, 12_000);
        }
        for _ in 0..8 {
            g.push_gauged(23_000, 8_000);
        }
        assert_eq!(g.kept(5), vec![23_000; 8]);
        // With too few fast ones, every sample counts.
        assert_eq!(g.kept(9).len(), 12);
        let (kept, mut gauges, left_out) = g.finish(5);
        assert_eq!(kept, vec![23_000; 8]);
        assert_eq!(
            record(&mut gauges, left_out),
            Some(CoreGauge {
                core_ns: 8_000,
                left_out: 4
            })
        );
    }

    #[test]
    fn a_steady_core_keeps_every_sample() {
        let mut g = Gauged::default();
        for i in 0..10 {
            g.push_gauged(1_000 + i, 8_000 + i * 50);
        }
        let (kept, mut gauges, left_out) = g.finish(5);
        assert_eq!((kept.len(), left_out), (10, 0));
        assert_eq!(record(&mut gauges, 0).unwrap().core_ns, 8_250);
        assert_eq!(record(&mut [], 0), None);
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
