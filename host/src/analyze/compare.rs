//! Comparing two runs: is the new timing really different from the old one, or noise?
//!
//! A change is the ratio new/old of two medians with a 95% confidence interval. With both
//! series of samples at hand the interval is a percentile bootstrap that resamples each
//! series independently; with only the two medians' own intervals (tessellation rows keep no
//! raw samples) it is the conservative `[new.low / old.high, new.high / old.low]`. A change
//! counts only when its interval excludes 1 *and* the ratio passes the threshold: real and
//! large enough to matter.

use super::{quantile, Estimate, SplitMix64};

/// The ratio new/old of two medians, with its 95% confidence interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Change {
    /// median(new) / median(old).
    pub ratio: f64,
    /// Lower bound of the interval.
    pub low: f64,
    /// Upper bound of the interval.
    pub high: f64,
}

/// What a change means.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Slower beyond the threshold, and not noise.
    Slower,
    /// Faster beyond the threshold, and not noise.
    Faster,
    /// Within the threshold, or not distinguishable from noise.
    Unchanged,
    /// One of the two rows was measured under interference (`noisy`): not judged.
    Noisy,
    /// One of the two rows timed a wrong picture: not judged.
    WrongImage,
}

impl Verdict {
    /// `slower`, `faster`, `unchanged`.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Slower => "slower",
            Verdict::Faster => "faster",
            Verdict::Unchanged => "unchanged",
            Verdict::Noisy => "noisy",
            Verdict::WrongImage => "wrong image",
        }
    }
}

fn median(sorted: &[f64]) -> f64 {
    quantile(sorted, 0.5)
}

/// The bootstrap change between two series of samples; `None` when either is empty or the
/// old median is not positive.
pub fn median_ratio(old: &[f64], new: &[f64], resamples: usize, seed: u64) -> Option<Change> {
    if old.is_empty() || new.is_empty() {
        return None;
    }
    let sorted = |s: &[f64]| {
        let mut v = s.to_vec();
        v.sort_by(f64::total_cmp);
        v
    };
    let (old_s, new_s) = (sorted(old), sorted(new));
    let base = median(&old_s);
    if base <= 0.0 {
        return None;
    }
    let ratio = median(&new_s) / base;
    let mut rng = SplitMix64::new(seed);
    let (mut a, mut b) = (vec![0.0; old.len()], vec![0.0; new.len()]);
    let mut ratios = Vec::with_capacity(resamples);
    for _ in 0..resamples {
        // Blocks of consecutive frames (the series are in time order), see block_resample.
        crate::analyze::block_resample(old, &mut rng, &mut a);
        crate::analyze::block_resample(new, &mut rng, &mut b);
        a.sort_by(f64::total_cmp);
        b.sort_by(f64::total_cmp);
        let m = median(&a);
        if m > 0.0 {
            ratios.push(median(&b) / m);
        }
    }
    if ratios.is_empty() {
        return None;
    }
    ratios.sort_by(f64::total_cmp);
    Some(Change {
        ratio,
        low: quantile(&ratios, 0.025),
        high: quantile(&ratios, 0.975),
    })
}

/// The conservative change from two medians' intervals; `None` when the old interval reaches
/// zero.
pub fn ratio_from_estimates(old: &Estimate, new: &Estimate) -> Option<Change> {
    if old.median <= 0.0 || old.median_ci_low <= 0.0 {
        return None;
    }
    Some(Change {
        ratio: new.median / old.median,
        low: new.median_ci_low / old.median_ci_high,
        high: new.median_ci_high / old.median_ci_low,
    })
}

/// The verdict on a change at `threshold` (0.05: 5% slower or faster).
pub fn verdict(c: &Change, threshold: f64) -> Verdict {
    if c.low > 1.0 && c.ratio > 1.0 + threshold {
        Verdict::Slower
    } else if c.high < 1.0 && c.ratio < 1.0 / (1.0 + threshold) {
        Verdict::Faster
    } else {
        Verdict::Unchanged
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Samples around `center` with deterministic noise of +-`spread` (relative).
    fn noisy(center: f64, spread: f64, n: usize, seed: u64) -> Vec<f64> {
        let mut rng = SplitMix64::new(seed);
        (0..n)
            .map(|_| {
                let u = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
                center * (1.0 + spread * (2.0 * u - 1.0))
            })
            .collect()
    }

    #[test]
    fn the_same_samples_are_unchanged_with_ratio_one() {
        let s = noisy(10.0, 0.1, 50, 1);
        let c = median_ratio(&s, &s, 2000, 7).unwrap();
        assert_eq!(c.ratio, 1.0);
        assert!(c.low <= 1.0 && c.high >= 1.0, "{c:?}");
        assert_eq!(verdict(&c, 0.05), Verdict::Unchanged);
    }

    #[test]
    fn noise_alone_is_not_a_change() {
        // Two draws of the same distribution, over many seeds: a verdict at 5% is a false
        // alarm, and a 95% interval allows one in twenty to miss; at most 2 of 50 may.
        let alarms: Vec<u64> = (0..50)
            .filter(|&seed| {
                let a = noisy(10.0, 0.2, 50, seed);
                let b = noisy(10.0, 0.2, 50, seed + 1000);
                let c = median_ratio(&a, &b, 1000, seed).unwrap();
                verdict(&c, 0.05) != Verdict::Unchanged
            })
            .collect();
        assert!(alarms.len() <= 2, "false alarms at seeds {alarms:?}");
    }

    #[test]
    fn a_real_slowdown_and_speedup_are_found() {
        let old = noisy(10.0, 0.1, 50, 3);
        let slow = noisy(13.0, 0.1, 50, 4);
        let c = median_ratio(&old, &slow, 2000, 7).unwrap();
        assert!((c.ratio - 1.3).abs() < 0.05, "{c:?}");
        assert!(c.low > 1.0);
        assert_eq!(verdict(&c, 0.05), Verdict::Slower);
        let c = median_ratio(&slow, &old, 2000, 7).unwrap();
        assert_eq!(verdict(&c, 0.05), Verdict::Faster);
        // Real but below the threshold: unchanged.
        assert_eq!(
            verdict(&median_ratio(&old, &slow, 2000, 7).unwrap(), 0.5),
            Verdict::Unchanged
        );
    }

    #[test]
    fn estimates_give_a_wider_interval_than_the_bootstrap() {
        let old = noisy(10.0, 0.1, 50, 5);
        let new = noisy(11.0, 0.1, 50, 6);
        let boot = median_ratio(&old, &new, 2000, 7).unwrap();
        let (eo, en) = (
            crate::analyze::estimate(&old).unwrap(),
            crate::analyze::estimate(&new).unwrap(),
        );
        let cons = ratio_from_estimates(&eo, &en).unwrap();
        assert!((cons.ratio - boot.ratio).abs() < 1e-12);
        assert!(
            cons.low <= boot.low && cons.high >= boot.high,
            "{cons:?} vs {boot:?}"
        );
    }

    #[test]
    fn empty_or_zero_series_give_no_change() {
        assert!(median_ratio(&[], &[1.0], 100, 1).is_none());
        assert!(median_ratio(&[0.0, 0.0], &[1.0], 100, 1).is_none());
    }
}
