//! Rows of one job measured in several sittings (`--sittings N`), merged into one: the
//! estimates span the sittings, so that an interval covers what repeats across the run, not
//! only what repeats within one sitting's few hundred milliseconds.

use crate::analyze::Estimate;
use crate::measure::records::Sittings;
use crate::measure::Row;

/// One estimate over two sittings' estimates, `medians` being every sitting's median so far
/// (this one's included): the median is theirs, the interval runs from the lowest sitting's
/// lower bound to the highest's upper bound (and covers every sitting's median), the counts
/// add up.
pub fn span(a: &Estimate, b: &Estimate, medians: &[f64]) -> Estimate {
    let mut m = medians.to_vec();
    m.sort_by(f64::total_cmp);
    let median = if m.is_empty() {
        (a.median + b.median) / 2.0
    } else if m.len() % 2 == 1 {
        m[m.len() / 2]
    } else {
        (m[m.len() / 2 - 1] + m[m.len() / 2]) / 2.0
    };
    let n = a.n + b.n;
    let mean = (a.mean * a.n as f64 + b.mean * b.n as f64) / n.max(1) as f64;
    // The pooled variance: each sitting's own, plus its mean's distance from the pooled mean.
    let part = |e: &Estimate| {
        e.n.saturating_sub(1) as f64 * e.stddev * e.stddev
            + e.n as f64 * (e.mean - mean) * (e.mean - mean)
    };
    let stddev = ((part(a) + part(b)) / n.saturating_sub(1).max(1) as f64).sqrt();
    let lowest = m.first().copied().unwrap_or(median);
    let highest = m.last().copied().unwrap_or(median);
    Estimate {
        n,
        min: a.min.min(b.min),
        median,
        mean,
        p95: a.p95.max(b.p95),
        max: a.max.max(b.max),
        stddev,
        median_ci_low: a.median_ci_low.min(b.median_ci_low).min(lowest),
        median_ci_high: a.median_ci_high.max(b.median_ci_high).max(highest),
        outliers: a.outliers + b.outliers,
    }
}

/// Merges `again`, a later sitting of the job of `row`, into `row`. A noisy sitting beside a
/// clean one is left out (the clean one replaces it when it came first, and with it every
/// sitting a noisy row holds); two noisy ones merge and the row stays noisy.
pub fn merge(row: &mut Row, again: Row) {
    if !again.is_ok() {
        return;
    }
    if again.noisy.is_some() && row.noisy.is_none() {
        let s = row.sittings.take().unwrap_or_else(|| first_sitting(row));
        row.sittings = Some(Sittings {
            left_out: s.left_out + 1,
            ..s
        });
        return;
    }
    if row.noisy.is_some() && again.noisy.is_none() {
        // Every sitting the noisy row holds is left out.
        let left_out = row
            .sittings
            .as_ref()
            .map_or(1, |s| s.left_out + s.count().max(1) as u32);
        let wall = row.wall_ns;
        *row = Row {
            wall_ns: sum(wall, again.wall_ns),
            ..again
        };
        row.sittings = Some(Sittings {
            left_out,
            ..first_sitting(row)
        });
        return;
    }
    let mut s = row.sittings.take().unwrap_or_else(|| first_sitting(row));
    let before = s.count();
    let fields: [(EstimateOf, MediansOf); 3] = [
        (|r| &mut r.wet, |s| &mut s.wet_ns),
        (|r| &mut r.dry, |s| &mut s.dry_ns),
        (|r| &mut r.tessellate, |s| &mut s.tessellate_ns),
    ];
    let mut again = again;
    for (est, medians) in fields {
        if let (Some(a), Some(b)) = (est(row).clone(), est(&mut again).clone()) {
            medians(&mut s).push(b.median);
            *est(row) = Some(span(&a, &b, medians(&mut s)));
        }
    }
    // The prepare and readback parts span the sittings too, their medians unrecorded.
    let parts: [EstimateOf; 3] = [|r| &mut r.prepare, |r| &mut r.readback, |r| &mut r.convert];
    for est in parts {
        if let (Some(a), Some(b)) = (est(row).clone(), est(&mut again).clone()) {
            *est(row) = Some(span(&a, &b, &[a.median, b.median]));
        }
    }
    // The row's gauge: the sittings' mean, where each has one.
    match (gauge(row), gauge(&again)) {
        (Some(_), Some(b)) if s.core_ns.len() == before => {
            s.core_ns.push(b);
            let mean = s.core_ns.iter().sum::<f64>() / s.core_ns.len() as f64;
            if let Some(i) = row.interference.as_mut() {
                i.core_ns = Some(mean);
            }
        }
        _ => s.core_ns.clear(),
    }
    row.frames_ns.extend(again.frames_ns);
    row.wall_ns = sum(row.wall_ns, again.wall_ns);
    row.sittings = Some(s);
}

/// A clean sitting whose gauge of the worker's core read over this share slower than the
/// fastest of its job's sittings ran on a slower core (the gauge is steady to a few percent):
/// on a VM its samples ran slower too, often by more than the gauge (resvg on a degenerate
/// quad: 136 us at a gauge 11% slow beside 87 and 94 us), and a row's gauge is its sittings'
/// mean, so one such sitting moves it far enough that `host compare` cannot judge the row.
pub const SLOW_SITTING: f64 = 0.10;

/// `row` merged again from `measured`, every sitting of its job as measured: from the clean
/// ones whose gauge is within [`SLOW_SITTING`] of the fastest of them, where at least two are
/// and others are not (those left out are counted, and every sitting's wall time kept).
/// `None` where nothing is left out.
pub fn without_slow(row: &Row, measured: &[Row]) -> Option<Row> {
    let clean: Vec<&Row> = measured
        .iter()
        .filter(|r| r.is_ok() && r.noisy.is_none())
        .collect();
    let gauges = clean
        .iter()
        .map(|r| gauge(r))
        .collect::<Option<Vec<f64>>>()?;
    let fastest = gauges.iter().copied().fold(f64::INFINITY, f64::min);
    let keep: Vec<&Row> = clean
        .iter()
        .zip(&gauges)
        .filter(|(_, &g)| g <= fastest * (1.0 + SLOW_SITTING))
        .map(|(r, _)| *r)
        .collect();
    if keep.len() < 2 || keep.len() == clean.len() {
        return None;
    }
    let mut merged = keep[0].clone();
    for r in &keep[1..] {
        merge(&mut merged, (*r).clone());
    }
    let noisy_left_out = (measured.len() - clean.len()) as u32;
    if let Some(s) = merged.sittings.as_mut() {
        s.left_out = noisy_left_out + (clean.len() - keep.len()) as u32;
    }
    merged.wall_ns = row.wall_ns;
    Some(merged)
}

/// A row's gauge of its worker's core (ns a burst).
fn gauge(row: &Row) -> Option<f64> {
    row.interference.as_ref()?.core_ns.filter(|&g| g > 0.0)
}

/// A row's estimate of one series.
type EstimateOf = fn(&mut Row) -> &mut Option<Estimate>;
/// The sitting medians of that series.
type MediansOf = fn(&mut Sittings) -> &mut Vec<f64>;

fn sum(a: Option<u64>, b: Option<u64>) -> Option<u64> {
    match (a, b) {
        (Some(a), Some(b)) => Some(a + b),
        (a, b) => a.or(b),
    }
}

/// The sitting medians of a row measured once.
fn first_sitting(row: &Row) -> Sittings {
    let m = |e: &Option<Estimate>| e.iter().map(|e| e.median).collect();
    Sittings {
        wet_ns: m(&row.wet),
        dry_ns: m(&row.dry),
        tessellate_ns: m(&row.tessellate),
        left_out: 0,
        core_ns: gauge(row).into_iter().collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measure::{JobLabel, Status, Suite};

    fn est(median: f64, half: f64, n: usize) -> Estimate {
        Estimate {
            n,
            min: median - 2.0 * half,
            median,
            mean: median,
            p95: median + 2.0 * half,
            max: median + 3.0 * half,
            stddev: half,
            median_ci_low: median - half,
            median_ci_high: median + half,
            outliers: 0,
        }
    }

    fn row(wet: f64, noisy: bool) -> Row {
        let label = JobLabel::for_test(1, "p", "s.svg", Suite::Render);
        let mut r = Row::failed(label, &Status::Ok, None);
        r.wet = Some(est(wet, 1.0, 20));
        r.dry = Some(est(2.0 * wet, 2.0, 10));
        r.frames_ns = vec![wet as u64; 3];
        r.noisy = noisy.then(|| "busy".into());
        r.wall_ns = Some(100);
        r
    }

    /// A clean sitting with its worker's core gauged at `core_ns`.
    fn gauged(wet: f64, core_ns: f64) -> Row {
        let mut r = row(wet, false);
        r.interference = Some(crate::measure::records::Interference {
            core_ns: Some(core_ns),
            ..crate::measure::records::Interference::for_test()
        });
        r
    }

    #[test]
    fn two_sittings_span_both_intervals_and_medians() {
        let mut r = row(100.0, false);
        merge(&mut r, row(110.0, false));
        let wet = r.wet.as_ref().unwrap();
        assert_eq!(wet.median, 105.0);
        assert_eq!((wet.median_ci_low, wet.median_ci_high), (99.0, 111.0));
        assert_eq!(wet.n, 40);
        assert!(wet.stddev > 1.0, "the sittings' difference counts: {wet:?}");
        let s = r.sittings.as_ref().unwrap();
        assert_eq!(s.wet_ns, [100.0, 110.0]);
        assert_eq!(s.dry_ns, [200.0, 220.0]);
        assert_eq!(r.frames_ns.len(), 6);
        assert_eq!(r.wall_ns, Some(200));
        // A third sitting: the median of the three medians.
        merge(&mut r, row(150.0, false));
        let wet = r.wet.as_ref().unwrap();
        assert_eq!(wet.median, 110.0);
        assert_eq!(wet.median_ci_high, 151.0);
    }

    #[test]
    fn a_noisy_sitting_beside_a_clean_one_is_left_out() {
        let mut r = row(100.0, false);
        merge(&mut r, row(300.0, true));
        assert_eq!(r.wet.as_ref().unwrap().median, 100.0);
        assert!(r.noisy.is_none());
        // The row says a sitting was left out, whichever came first.
        let s = r.sittings.as_ref().unwrap();
        assert_eq!((s.wet_ns.as_slice(), s.left_out), ([100.0].as_slice(), 1));
        let mut r = row(300.0, true);
        merge(&mut r, row(100.0, false));
        assert_eq!(r.wet.as_ref().unwrap().median, 100.0);
        assert!(r.noisy.is_none());
        let s = r.sittings.as_ref().unwrap();
        assert_eq!((s.wet_ns.as_slice(), s.left_out), ([100.0].as_slice(), 1));
        assert_eq!(r.wall_ns, Some(200));
        let mut r = row(300.0, true);
        merge(&mut r, row(310.0, true));
        assert!(r.noisy.is_some());
        assert_eq!(r.wet.as_ref().unwrap().median, 305.0);
        // A clean make-up sitting after two noisy ones: both of those are left out.
        merge(&mut r, row(100.0, false));
        assert!(r.noisy.is_none());
        let s = r.sittings.as_ref().unwrap();
        assert_eq!((s.wet_ns.as_slice(), s.left_out), ([100.0].as_slice(), 2));
    }

    #[test]
    fn the_rows_gauge_is_its_sittings_mean() {
        let mut r = gauged(100.0, 8_000.0);
        merge(&mut r, gauged(110.0, 9_000.0));
        merge(&mut r, gauged(105.0, 7_000.0));
        assert_eq!(
            r.sittings.as_ref().unwrap().core_ns,
            [8_000.0, 9_000.0, 7_000.0]
        );
        assert_eq!(r.interference.as_ref().unwrap().core_ns, Some(8_000.0));
        // A noisy sitting left out leaves the gauge alone.
        merge(&mut r, {
            let mut n = gauged(300.0, 20_000.0);
            n.noisy = Some("busy".into());
            n
        });
        assert_eq!(r.interference.as_ref().unwrap().core_ns, Some(8_000.0));
        // A sitting without a gauge: the row's mean would not be its sittings', so none.
        let mut r = gauged(100.0, 8_000.0);
        merge(&mut r, row(110.0, false));
        assert!(r.sittings.as_ref().unwrap().core_ns.is_empty());
    }

    #[test]
    fn sittings_on_a_slower_core_are_left_out_whatever_their_order() {
        // resvg's degenerate quad in one run: the first sitting 11% slow, and 50% slower.
        let measured = [
            gauged(136.0, 6_780.0),
            gauged(93.0, 6_400.0),
            gauged(87.0, 6_090.0),
        ];
        let mut r = measured[0].clone();
        for m in &measured[1..] {
            merge(&mut r, m.clone());
        }
        assert_eq!(r.wet.as_ref().unwrap().median, 93.0);
        let t = without_slow(&r, &measured).expect("the slow sitting is left out");
        let s = t.sittings.as_ref().unwrap();
        assert_eq!(
            (s.wet_ns.as_slice(), s.left_out),
            ([93.0, 87.0].as_slice(), 1)
        );
        assert_eq!(t.interference.as_ref().unwrap().core_ns, Some(6_245.0));
        assert_eq!(t.wet.as_ref().unwrap().median, 90.0);
        assert!(t.wet.as_ref().unwrap().median_ci_high < 100.0);
        // Every sitting's time was spent.
        assert_eq!(t.wall_ns, Some(300));
        // Within the share of each other: nothing left out.
        let close = [gauged(100.0, 6_000.0), gauged(101.0, 6_500.0)];
        assert!(without_slow(&close[0], &close).is_none());
        // Only one within it: two sittings are kept at least, so nothing is.
        let two = [gauged(100.0, 6_000.0), gauged(130.0, 7_000.0)];
        assert!(without_slow(&two[0], &two).is_none());
        // A noisy sitting was left out already: counted beside the slow one.
        let mut noisy = gauged(300.0, 9_000.0);
        noisy.noisy = Some("busy".into());
        let four = [
            noisy,
            gauged(136.0, 6_780.0),
            gauged(93.0, 6_400.0),
            gauged(87.0, 6_090.0),
        ];
        let t = without_slow(&four[1], &four).unwrap();
        assert_eq!(t.sittings.as_ref().unwrap().left_out, 2);
    }
}
