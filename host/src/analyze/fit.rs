//! Least-squares lines with confidence intervals: how cost grows with the work.

use serde::{Deserialize, Serialize};

/// A fitted line `y = slope * x + intercept`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LineFit {
    /// Points used.
    pub n: usize,
    /// Slope.
    pub slope: f64,
    /// Half-width of the slope's 95% confidence interval.
    pub slope_ci: f64,
    /// Intercept.
    pub intercept: f64,
    /// Half-width of the intercept's 95% confidence interval.
    pub intercept_ci: f64,
    /// Coefficient of determination.
    pub r2: f64,
}

/// Two-sided 97.5% quantile of Student's t with `dof` degrees of freedom.
pub fn t975(dof: usize) -> f64 {
    const TABLE: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042,
    ];
    match dof {
        0 => f64::INFINITY,
        1..=30 => TABLE[dof - 1],
        _ => {
            // Cornish-Fisher expansion around the normal quantile.
            let z: f64 = 1.959_963_984_540_054;
            let v = dof as f64;
            z + (z.powi(3) + z) / (4.0 * v)
                + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / (96.0 * v * v)
        }
    }
}

/// Fits a line through `(x, y)` points; `None` with fewer than 3 points or no spread in x.
pub fn fit_line(points: &[(f64, f64)]) -> Option<LineFit> {
    let n = points.len();
    if n < 3 {
        return None;
    }
    let nf = n as f64;
    let mx = points.iter().map(|p| p.0).sum::<f64>() / nf;
    let my = points.iter().map(|p| p.1).sum::<f64>() / nf;
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let syy: f64 = points.iter().map(|p| (p.1 - my).powi(2)).sum();
    if sxx.is_nan() || sxx <= 0.0 {
        return None;
    }
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let sse: f64 = points
        .iter()
        .map(|p| (p.1 - (slope * p.0 + intercept)).powi(2))
        .sum();
    let s2 = sse / (nf - 2.0);
    let t = t975(n - 2);
    let r2 = if syy > 0.0 { 1.0 - sse / syy } else { 1.0 };
    Some(LineFit {
        n,
        slope,
        slope_ci: t * (s2 / sxx).sqrt(),
        intercept,
        intercept_ci: t * (s2 * (1.0 / nf + mx * mx / sxx)).sqrt(),
        r2,
    })
}

/// One scaling measurement: a plugin tessellating `n` primitives of a kind.
#[derive(Clone, Debug)]
pub struct ScalingPoint {
    /// Tessellator.
    pub plugin: String,
    /// Primitive kind.
    pub primitive: String,
    /// Primitive count.
    pub n: usize,
    /// Output triangles.
    pub triangles: usize,
    /// Output vertices (for a fill, about one per flattened segment).
    pub vertices: usize,
    /// Median time in milliseconds.
    pub median_ms: f64,
    /// Measured under interference (`noisy`): left out of the fits while 3 others remain.
    pub noisy: bool,
    /// The worker's core speed during the point, over the run's fastest (its gauge's ratio).
    pub core_ratio: Option<f64>,
}

/// The points a fit uses: those not measured under interference when at least 3 are. Else
/// the most points measured at one core speed (gauges within `one_speed` of each other,
/// the faster group on a tie) when at least 3 are: in a slow stretch the line is the slow
/// core's, but one line, not two speeds bent into one. Else all of them (on a machine busy
/// throughout, a fit of noisy points beats none).
fn usable<'a>(
    points: impl Iterator<Item = &'a ScalingPoint> + Clone,
    one_speed: f64,
) -> Vec<&'a ScalingPoint> {
    let clean: Vec<&ScalingPoint> = points.clone().filter(|p| !p.noisy).collect();
    if clean.len() >= 3 {
        return clean;
    }
    let mut speeds: Vec<f64> = points.clone().filter_map(|p| p.core_ratio).collect();
    speeds.sort_by(f64::total_cmp);
    // The fastest speed of the largest group within one_speed of it.
    let group = (0..speeds.len())
        .map(|i| {
            let n = speeds[i..]
                .iter()
                .take_while(|&&r| r <= speeds[i] * one_speed)
                .count();
            (n, speeds[i])
        })
        .fold(None, |best: Option<(usize, f64)>, g| match best {
            Some(b) if b.0 >= g.0 => Some(b),
            _ => Some(g),
        });
    if let Some((n, from)) = group.filter(|g| g.0 >= 3) {
        let one: Vec<&ScalingPoint> = points
            .clone()
            .filter(|p| {
                p.core_ratio
                    .is_some_and(|r| r >= from && r <= from * one_speed)
            })
            .collect();
        debug_assert_eq!(one.len(), n);
        return one;
    }
    points.collect()
}

/// The median core speed of the points a fit used (over the run's fastest), where they had
/// gauges.
fn core_of(points: &[&ScalingPoint]) -> Option<f64> {
    let mut v: Vec<f64> = points.iter().filter_map(|p| p.core_ratio).collect();
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied()
}

/// A fitted line of one (plugin, primitive, series).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ScalingFit {
    /// Tessellator.
    pub plugin: String,
    /// Primitive kind.
    pub primitive: String,
    /// `low` (1..=1000 primitives), `high` (1000..) or `all`.
    pub series: String,
    /// `primitives` (ms against count), `triangles` or `vertices` (ms against output triangles
    /// or vertices: per unit of work, where a generator's primitives change size with N).
    pub x: String,
    /// The line (slope in ms per unit of x, intercept in ms).
    pub fit: LineFit,
    /// The worker's core speed over the run's fastest at the median fitted point: over
    /// the slow-core ratio, the line was measured in a slow stretch (its slope is the slow
    /// core's).
    #[serde(default)]
    pub core_ratio: Option<f64>,
    /// Primitive counts left out of a fit against primitives because their call drew nothing
    /// (no triangles) where the series' other points drew some: a primitive drawn as nothing
    /// is not the same work (the thesis' quads at 99,856 flatten to one segment each at
    /// tolerance 0.1: zero area, no triangles, two thirds of the time per primitive).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub drew_nothing: Vec<usize>,
}

/// Fits time against primitive count per (plugin, primitive) for the low series (n <= 1000),
/// the high series (n >= 1000) and all points, and time against output triangles and vertices
/// over the points that made some. `one_speed`: how far apart two gauges of the worker's core
/// may be and still count as one speed (see `usable`).
pub fn scaling_fits(points: &[ScalingPoint], one_speed: f64) -> Vec<ScalingFit> {
    let mut keys: Vec<(String, String)> = points
        .iter()
        .map(|p| (p.plugin.clone(), p.primitive.clone()))
        .collect();
    keys.sort();
    keys.dedup();
    let mut out = Vec::new();
    for (plugin, primitive) in keys {
        let of: Vec<&ScalingPoint> = points
            .iter()
            .filter(|p| p.plugin == plugin && p.primitive == primitive)
            .collect();
        // Series by count range: low 1..=1000, high 1000.., all.
        let series = [
            ("low", 0, 1000),
            ("high", 1000, usize::MAX),
            ("all", 0, usize::MAX),
        ];
        for (name, lo, hi) in series {
            let range: Vec<&ScalingPoint> = of
                .iter()
                .copied()
                .filter(|p| (lo..=hi).contains(&p.n))
                .collect();
            let drew = range.iter().any(|p| p.triangles > 0);
            let drew_nothing: Vec<usize> = range
                .iter()
                .filter(|p| drew && p.triangles == 0)
                .map(|p| p.n)
                .collect();
            let used = usable(
                range.iter().copied().filter(|p| !drew || p.triangles > 0),
                one_speed,
            );
            let pts: Vec<(f64, f64)> = used.iter().map(|p| (p.n as f64, p.median_ms)).collect();
            if let Some(fit) = fit_line(&pts) {
                out.push(ScalingFit {
                    plugin: plugin.clone(),
                    primitive: primitive.clone(),
                    series: name.to_string(),
                    x: "primitives".into(),
                    fit,
                    core_ratio: core_of(&used),
                    drew_nothing,
                });
            }
        }
        for x in ["triangles", "vertices"] {
            let units = |p: &ScalingPoint| {
                if x == "triangles" {
                    p.triangles
                } else {
                    p.vertices
                }
            };
            // A call that made none has no cost per triangle: the thesis' quads at 99,856
            // flatten to one segment each at tolerance 0.1, zero area, no triangles.
            let used = usable(of.iter().copied().filter(|p| units(p) > 0), one_speed);
            let pts: Vec<(f64, f64)> = used
                .iter()
                .map(|p| (units(p) as f64, p.median_ms))
                .collect();
            if let Some(fit) = fit_line(&pts) {
                out.push(ScalingFit {
                    plugin: plugin.clone(),
                    primitive: primitive.clone(),
                    series: "all".into(),
                    x: x.into(),
                    fit,
                    core_ratio: core_of(&used),
                    drew_nothing: Vec::new(),
                });
            }
        }
    }
    out
}

/// The thesis' fits (lyon, tolerance 0.1): primitive, slope ms per primitive, intercept ms, r².
pub const THESIS_FITS: [(&str, f64, f64, f64); 3] = [
    ("triangle", 0.00044, -0.1022, 0.993),
    ("quad", 0.00035, 1.0694, 0.997),
    ("cubic", 0.00039, 3.9174, 0.937),
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analyze::SplitMix64;

    #[test]
    fn recovers_exact_line() {
        let pts: Vec<(f64, f64)> = (0..10).map(|i| (i as f64, 3.0 * i as f64 - 2.0)).collect();
        let f = fit_line(&pts).unwrap();
        assert!((f.slope - 3.0).abs() < 1e-12 && (f.intercept + 2.0).abs() < 1e-12);
        assert!(f.slope_ci < 1e-9 && (f.r2 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn recovers_noisy_line_within_its_interval() {
        // Synthetic linear data with noise: the true slope and intercept fall inside the CIs
        // in (nearly) every trial.
        let mut rng = SplitMix64::new(42);
        let mut covered = 0;
        for _ in 0..200 {
            let pts: Vec<(f64, f64)> = (1..=40)
                .map(|i| {
                    let x = i as f64 * 250.0;
                    let noise = ((rng.next_u64() % 2001) as f64 - 1000.0) / 1000.0 * 0.5;
                    (x, 0.00044 * x - 0.1022 + noise)
                })
                .collect();
            let f = fit_line(&pts).unwrap();
            if (f.slope - 0.00044).abs() <= f.slope_ci
                && (f.intercept + 0.1022).abs() <= f.intercept_ci
            {
                covered += 1;
            }
        }
        assert!(covered >= 170, "coverage {covered}/200");
    }

    #[test]
    fn t_quantiles() {
        assert_eq!(t975(1), 12.706);
        assert!((t975(31) - 2.040).abs() < 0.002);
        assert!((t975(1000) - 1.962).abs() < 0.001);
        assert!(fit_line(&[(1.0, 1.0), (2.0, 2.0)]).is_none());
        assert!(fit_line(&[(1.0, 1.0), (1.0, 2.0), (1.0, 3.0)]).is_none());
    }

    #[test]
    fn a_series_measured_in_a_slow_stretch_is_fitted_at_one_core_speed() {
        // 1 us per primitive at the fast core, 2 us in a slow stretch; every point noisy
        // but the last two. The four slow ones make one line, not the two speeds bent in one.
        let points: Vec<ScalingPoint> = [1000, 2000, 5000, 10_000, 20_000, 50_000]
            .iter()
            .map(|&n| {
                let slow = n <= 10_000;
                ScalingPoint {
                    plugin: "p".into(),
                    primitive: "quad".into(),
                    n,
                    triangles: n,
                    vertices: 3 * n,
                    median_ms: n as f64 * if slow { 2e-3 } else { 1e-3 },
                    noisy: slow,
                    core_ratio: Some(if slow { 1.9 + n as f64 * 1e-6 } else { 1.0 }),
                }
            })
            .collect();
        let fits = scaling_fits(&points, 1.25);
        let high = fits
            .iter()
            .find(|f| f.series == "high" && f.x == "primitives")
            .unwrap();
        assert_eq!(high.fit.n, 4);
        assert!((high.fit.slope - 2e-3).abs() < 1e-9 && high.fit.r2 > 0.999_999);
        assert!(high.core_ratio.unwrap() > 1.25);
        // Without gauges (older rows), every point is fitted.
        let bare: Vec<ScalingPoint> = points
            .into_iter()
            .map(|p| ScalingPoint {
                core_ratio: None,
                ..p
            })
            .collect();
        let fits = scaling_fits(&bare, 1.25);
        let high = fits.iter().find(|f| f.series == "high").unwrap();
        assert_eq!((high.fit.n, high.core_ratio), (6, None));
    }

    #[test]
    fn a_point_without_triangles_stays_out_of_the_per_primitive_and_per_triangle_fits() {
        // 10 us per triangle, two triangles per primitive; the largest call made none.
        let mut points: Vec<ScalingPoint> = [10, 100, 1000, 10_000]
            .iter()
            .map(|&n| ScalingPoint {
                plugin: "p".into(),
                primitive: "quad".into(),
                n,
                triangles: 2 * n,
                vertices: 4 * n,
                median_ms: 0.02 * n as f64,
                noisy: false,
                core_ratio: None,
            })
            .collect();
        points.push(ScalingPoint {
            triangles: 0,
            median_ms: 0.01 * 100_000.0,
            ..points[0].clone()
        });
        points[4].n = 100_000;
        points[4].vertices = 200_000;
        let fits = scaling_fits(&points, 1.25);
        let by = |series: &str, x: &str| {
            fits.iter()
                .find(|f| f.series == series && f.x == x)
                .map(|f| f.fit.clone())
                .unwrap()
        };
        let tri = by("all", "triangles");
        assert!((tri.slope * 1e3 - 10.0).abs() < 1e-6, "{tri:?}");
        assert!(tri.r2 > 0.999_999);
        // Against count it did other work than the rest (it drew nothing): left out, and
        // named; against vertices it is still a point.
        let all = fits
            .iter()
            .find(|f| f.series == "all" && f.x == "primitives")
            .unwrap();
        assert_eq!(
            (all.fit.n, all.drew_nothing.as_slice()),
            (4, [100_000].as_slice())
        );
        assert!((all.fit.slope * 1e3 - 20.0).abs() < 1e-6 && all.fit.r2 > 0.999_999);
        // The high series keeps 1,000 and 10,000: too few points for a line.
        assert!(!fits
            .iter()
            .any(|f| f.series == "high" && f.x == "primitives"));
        assert_eq!(by("all", "vertices").n, 5);
        // A series where no point drew anything (a stroke-less empty scene) keeps them all.
        for p in &mut points {
            p.triangles = 0;
        }
        let fits = scaling_fits(&points, 1.25);
        let all = fits
            .iter()
            .find(|f| f.series == "all" && f.x == "primitives")
            .unwrap();
        assert_eq!((all.fit.n, all.drew_nothing.len()), (5, 0));
    }
}
