//! When a worker's series of samples stops: warm-up until the frame time is stationary,
//! sub-millisecond calls batched, and adaptive sampling until the median's interval reaches
//! its target, the budget runs out or the count cap is reached.

/// Whether the last warm-up frames have settled: the median of the last three within 10% of
/// the three before.
pub(crate) fn stationary(warm_ns: &[u64]) -> bool {
    if warm_ns.len() < 6 {
        return false;
    }
    let median3 = |s: &[u64]| {
        let mut v = s.to_vec();
        v.sort_unstable();
        v[1] as f64
    };
    let n = warm_ns.len();
    let (prev, last) = (median3(&warm_ns[n - 6..n - 3]), median3(&warm_ns[n - 3..]));
    prev > 0.0 && (last / prev - 1.0).abs() <= 0.10
}

/// A GPU renderer on a software adapter samples for this share of the job budget: it times
/// llvmpipe, not itself.
pub(crate) const SOFTWARE_BUDGET_SHARE: u64 = 4;

/// A wet sample lasts at least this long (frames are batched to reach it).
pub(crate) const BATCH_NS: u64 = 2_000_000;

/// Frames per wet sample: 1 unless a frame takes under a millisecond (the median warm-up
/// frame), then enough for [`BATCH_NS`], at most 1000.
pub(crate) fn batch_for(warm_ns: &[u64]) -> u32 {
    if warm_ns.is_empty() {
        return 1;
    }
    let mut v = warm_ns.to_vec();
    v.sort_unstable();
    let median = v[v.len() / 2].max(1);
    if median >= 1_000_000 {
        1
    } else {
        BATCH_NS.div_ceil(median).clamp(1, 1000) as u32
    }
}

/// Why a series stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Stop {
    /// Its median's confidence interval reached the target width.
    Converged,
    /// The job's time budget ran out first.
    Time,
    /// It took the most samples allowed.
    Count,
    /// Fixed counts: exactly the samples asked for.
    Fixed,
    /// None taken: a GPU renderer on a software adapter whose cold frame took the whole budget.
    Software,
}

impl std::fmt::Display for Stop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Stop::Converged => "converged",
            Stop::Time => "capped (time)",
            Stop::Count => "capped (count)",
            Stop::Fixed => "fixed",
            Stop::Software => "skipped (slow on a software adapter)",
        })
    }
}

/// Whether a series with `samples` so far stops: never below `min` samples; then when its
/// median's 95% interval is within `target` of the median (adaptive), or the budget is out.
pub(crate) fn should_stop(
    samples: &[u64],
    min: usize,
    target: f64,
    over_budget: bool,
) -> Option<Stop> {
    if samples.len() < min {
        return None;
    }
    if target > 0.0 && crate::analyze::median_ci_width(samples).is_some_and(|w| w <= target) {
        return Some(Stop::Converged);
    }
    over_budget.then_some(Stop::Time)
}
