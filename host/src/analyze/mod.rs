//! Analysis: statistics over samples, line fits, geometry checks and pixel conversions.
//! Pure: no I/O.

pub mod compare;
pub mod fit;
pub mod geometry;
pub mod image;
pub mod pareto;

use serde::{Deserialize, Serialize};

/// Summary statistics of one series of timings (nanoseconds).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// Number of samples.
    pub n: usize,
    /// Smallest sample.
    pub min: f64,
    /// Median.
    pub median: f64,
    /// Arithmetic mean.
    pub mean: f64,
    /// 95th percentile (linear interpolation).
    pub p95: f64,
    /// Largest sample.
    pub max: f64,
    /// Sample standard deviation (n - 1).
    pub stddev: f64,
    /// Lower bound of the bootstrap 95% confidence interval of the median.
    pub median_ci_low: f64,
    /// Upper bound of the bootstrap 95% confidence interval of the median.
    pub median_ci_high: f64,
    /// Samples outside the Tukey fences (1.5 IQR beyond the quartiles); kept, only counted.
    pub outliers: usize,
}

/// The width of the distribution-free 95% confidence interval of the median (order
/// statistics at n/2 -+ 0.98 sqrt(n)) relative to the median; `None` below 8 samples or for a
/// zero median. Cheap enough to evaluate after every sample.
pub fn median_ci_width(samples: &[u64]) -> Option<f64> {
    let n = samples.len();
    if n < 8 {
        return None;
    }
    let mut v = samples.to_vec();
    v.sort_unstable();
    let half = 0.98 * (n as f64).sqrt();
    let lo = ((n as f64 / 2.0 - half).floor().max(0.0)) as usize;
    let hi = (((n as f64 / 2.0 + half).ceil()) as usize).min(n - 1);
    let median = v[n / 2] as f64;
    (median > 0.0).then(|| (v[hi] - v[lo]) as f64 / median)
}

/// `f` over `items` on one thread per core, results in order: for work that is not timed
/// (loading scenes, comparing images), never around a measurement.
pub fn par_map<T: Sync, U: Send>(items: &[T], f: impl Fn(&T) -> U + Sync) -> Vec<U> {
    let threads = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
        .min(items.len().max(1));
    if threads <= 1 {
        return items.iter().map(f).collect();
    }
    // Items are handed out one at a time, so a thread that drew a long one does not hold
    // back the rest: a thread takes the next item when it is free.
    let next = std::sync::atomic::AtomicUsize::new(0);
    let (f, next) = (&f, &next);
    let mut parts: Vec<Vec<(usize, U)>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(move || {
                    let mut done = Vec::new();
                    loop {
                        let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        if i >= items.len() {
                            break done;
                        }
                        done.push((i, f(&items[i])));
                    }
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a par_map thread panicked"))
            .collect()
    });
    let mut out: Vec<(usize, U)> = parts.drain(..).flatten().collect();
    out.sort_by_key(|p| p.0);
    out.into_iter().map(|p| p.1).collect()
}

/// Number of bootstrap resamples for the median's confidence interval.
pub const BOOTSTRAP_RESAMPLES: usize = 2000;

/// Quantile `q` in `0..=1` of sorted data, linear interpolation between order statistics.
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    assert!(!sorted.is_empty(), "quantile of an empty series");
    let pos = q.clamp(0.0, 1.0) * (sorted.len() - 1) as f64;
    let lo = pos.floor() as usize;
    let hi = pos.ceil() as usize;
    sorted[lo] + (sorted[hi] - sorted[lo]) * (pos - lo as f64)
}

/// A small deterministic PRNG (SplitMix64): bootstrap results are reproducible.
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform index below `n` (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        ((self.next_u64() as u128 * n as u128) >> 64) as usize
    }
}

/// Summarises a series; `None` when it is empty.
pub fn estimate(samples: &[f64]) -> Option<Estimate> {
    if samples.is_empty() {
        return None;
    }
    let mut sorted = samples.to_vec();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len();
    let mean = sorted.iter().sum::<f64>() / n as f64;
    let var = if n > 1 {
        sorted.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64
    } else {
        0.0
    };
    let q1 = quantile(&sorted, 0.25);
    let q3 = quantile(&sorted, 0.75);
    let iqr = q3 - q1;
    let outliers = sorted
        .iter()
        .filter(|&&x| x < q1 - 1.5 * iqr || x > q3 + 1.5 * iqr)
        .count();
    // The samples in the order taken: the bootstrap resamples blocks of consecutive ones.
    let (median_ci_low, median_ci_high) = bootstrap_median_ci(samples, BOOTSTRAP_RESAMPLES, 0x5EED);
    Some(Estimate {
        n,
        min: sorted[0],
        median: quantile(&sorted, 0.5),
        mean,
        p95: quantile(&sorted, 0.95),
        max: sorted[n - 1],
        stddev: var.sqrt(),
        median_ci_low,
        median_ci_high,
        outliers,
    })
}

/// Percentile bootstrap 95% confidence interval of the median.
pub fn bootstrap_median_ci(samples: &[f64], resamples: usize, seed: u64) -> (f64, f64) {
    let n = samples.len();
    if n == 1 {
        return (samples[0], samples[0]);
    }
    let mut rng = SplitMix64::new(seed);
    let mut buf = vec![0.0; n];
    let mut medians = Vec::with_capacity(resamples);
    for _ in 0..resamples {
        block_resample(samples, &mut rng, &mut buf);
        buf.sort_by(f64::total_cmp);
        medians.push(quantile(&buf, 0.5));
    }
    medians.sort_by(f64::total_cmp);
    (quantile(&medians, 0.025), quantile(&medians, 0.975))
}

/// Fills `out` with a moving-block bootstrap resample of `series` (in time order): runs of
/// about n^(1/3) consecutive samples from random starts. Samples measured one after another
/// are not independent (a frequency step, another process, a cache warming up all last
/// several samples); resampling blocks keeps that, so the interval covers what repeats
/// rather than what one run's i.i.d. resamples promise.
pub fn block_resample(series: &[f64], rng: &mut SplitMix64, out: &mut [f64]) {
    let n = series.len();
    let block = ((n as f64).cbrt().round() as usize).clamp(1, n);
    let mut i = 0;
    while i < out.len() {
        let start = rng.below(n - block + 1);
        for k in 0..block {
            if i == out.len() {
                break;
            }
            out[i] = series[start + k];
            i += 1;
        }
    }
}

/// Converts premultiplied RGBA8 to straight alpha in place.
pub fn unpremultiply(rgba: &mut [u8]) {
    for px in rgba.chunks_exact_mut(4) {
        let a = px[3] as u32;
        if a != 0 && a != 255 {
            for c in &mut px[..3] {
                *c = ((*c as u32 * 255 + a / 2) / a).min(255) as u8;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn estimate_of_known_series() {
        let e = estimate(&[1.0, 2.0, 3.0, 4.0, 100.0]).unwrap();
        assert_eq!(e.n, 5);
        assert_eq!(e.min, 1.0);
        assert_eq!(e.median, 3.0);
        assert_eq!(e.mean, 22.0);
        assert_eq!(e.max, 100.0);
        assert_eq!(e.outliers, 1, "100 lies past the upper Tukey fence");
        assert!(e.median_ci_low <= e.median && e.median <= e.median_ci_high);
        assert!((e.p95 - 80.8).abs() < 1e-9);
    }

    #[test]
    fn constant_series_has_zero_spread() {
        let e = estimate(&[7.0; 20]).unwrap();
        assert_eq!(
            (e.stddev, e.median_ci_low, e.median_ci_high),
            (0.0, 7.0, 7.0)
        );
        assert!(estimate(&[]).is_none());
    }

    #[test]
    fn bootstrap_ci_is_deterministic_and_brackets_median() {
        let mut rng = SplitMix64::new(1);
        for trial in 0..50 {
            let n = 3 + trial;
            let xs: Vec<f64> = (0..n).map(|_| (rng.next_u64() % 1000) as f64).collect();
            let (lo, hi) = bootstrap_median_ci(&xs, 500, 9);
            assert_eq!((lo, hi), bootstrap_median_ci(&xs, 500, 9));
            let mut s = xs.clone();
            s.sort_by(f64::total_cmp);
            let m = quantile(&s, 0.5);
            assert!(lo <= m && m <= hi, "median {m} outside [{lo}, {hi}]");
            assert!(s[0] <= lo && hi <= s[n - 1]);
        }
    }

    #[test]
    fn unpremultiply_restores_colour() {
        let mut px = [64, 0, 32, 128, 10, 20, 30, 0, 1, 2, 3, 255];
        unpremultiply(&mut px);
        assert_eq!(px, [128, 0, 64, 128, 10, 20, 30, 0, 1, 2, 3, 255]);
    }
}
