//! The tessellation suites' plots: `plots/scaling.svg` (time against primitive count,
//! log-log, with the fits and the thesis' lines) and `plots/tolerance.svg` (the tolerance
//! sweep).

use std::collections::BTreeMap;
use std::path::Path;

use plotters::coord::combinators::BindKeyPoints;
use plotters::prelude::*;

use crate::analyze::fit::{scaling_fits, THESIS_FITS};
use crate::measure::{Row, Suite};
use crate::report::csvfiles::scaling_points;
use crate::report::plot::log_ticks;
use crate::report::plot::{tick_label, PALETTE};

/// A measured scaling point: primitive count, then the median and its 95% interval (ms).
type Measured = (f64, f64, f64, f64);

/// Writes `plots/scaling.svg`: per tessellator, one panel for the generator's random layout
/// and one for the thesis' layout; time against primitive count, log-log; each primitive's
/// measured medians with their 95% intervals and its fitted lines (up to and from 1,000
/// primitives, each over its own range), with the slopes and r² in the legend; the thesis' own lines dashed beside its primitives. Nothing
/// without scaling rows.
pub fn scaling_chart(path: &Path, rows: &[Row]) -> Result<bool, String> {
    let fits = scaling_fits(&scaling_points(rows), crate::run::gauge::SLOW_CORE);
    // (plugin, primitive) -> (n, median, low, high) in ms.
    let mut series: BTreeMap<(String, String), Vec<Measured>> = BTreeMap::new();
    for r in rows
        .iter()
        .filter(|r| r.label.suite == Suite::Scaling && r.is_ok())
    {
        let (Some(p), Some(n), Some(t)) = (&r.label.primitive, r.label.primitives, &r.tessellate)
        else {
            continue;
        };
        series
            .entry((r.label.plugin.clone(), p.clone()))
            .or_default()
            .push((
                n as f64,
                t.median / 1e6,
                t.median_ci_low / 1e6,
                t.median_ci_high / 1e6,
            ));
    }
    if series.is_empty() {
        return Ok(false);
    }
    for v in series.values_mut() {
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    let mut panels: Vec<(String, bool)> = series
        .keys()
        .map(|(plugin, prim)| (plugin.clone(), prim.starts_with("thesis-")))
        .collect();
    panels.sort();
    panels.dedup();
    let panel_h = 440u32;
    let root = SVGBackend::new(path, (1000, panel_h * panels.len() as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let areas = root.split_evenly((panels.len(), 1));
    for ((plugin, thesis), area) in panels.iter().zip(areas) {
        let mine: Vec<(&String, &Vec<Measured>)> = series
            .iter()
            .filter(|((p, prim), _)| p == plugin && prim.starts_with("thesis-") == *thesis)
            .map(|((_, prim), v)| (prim, v))
            .collect();
        let all = mine.iter().flat_map(|(_, v)| v.iter());
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for &(n, _, lo, hi) in all {
            x0 = x0.min(n);
            x1 = x1.max(n);
            y0 = y0.min(lo.max(1e-4));
            y1 = y1.max(hi.max(1e-4));
        }
        let (x0, x1, y0, y1) = (x0 * 0.8, x1 * 1.25, y0 * 0.7, y1 * 1.4);
        let mut chart = ChartBuilder::on(&area)
            .caption(
                format!(
                    "{plugin}: tessellation time against primitive count, {} layout (lines: fits up to and from 1k{})",
                    if *thesis { "the thesis'" } else { "random" },
                    if *thesis { "; dashed: the thesis' fits" } else { "" }
                ),
                ("sans-serif", 15),
            )
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(60)
            .build_cartesian_2d(
                (x0..x1).log_scale().with_key_points(log_ticks(x0, x1)),
                (y0..y1).log_scale().with_key_points(log_ticks(y0, y1)),
            )
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_label_formatter(&tick_label)
            .y_label_formatter(&tick_label)
            .x_desc("primitives")
            .y_desc("median time (ms)")
            .draw()
            .map_err(|e| e.to_string())?;
        for (i, (prim, pts)) in mine.iter().enumerate() {
            let c = PALETTE[i % PALETTE.len()];
            let fit = |series: &str| {
                fits.iter().find(|f| {
                    &f.plugin == plugin
                        && &&f.primitive == prim
                        && f.series == series
                        && f.x == "primitives"
                })
            };
            let (low, high) = (fit("low"), fit("high"));
            let label = match (low, high) {
                (Some(l), Some(h)) => format!(
                    "{prim}: {:.3} µs/primitive from 1k (r² {:.3}), {:.3} up to 1k (r² {:.3})",
                    h.fit.slope * 1e3,
                    h.fit.r2,
                    l.fit.slope * 1e3,
                    l.fit.r2
                ),
                (Some(f), None) | (None, Some(f)) => format!(
                    "{prim}: {:.3} µs/primitive (r² {:.3})",
                    f.fit.slope * 1e3,
                    f.fit.r2
                ),
                (None, None) => prim.to_string(),
            };
            chart
                .draw_series(pts.iter().map(|&(n, _, lo, hi)| {
                    PathElement::new(vec![(n, lo.max(y0)), (n, hi.min(y1))], c.stroke_width(1))
                }))
                .map_err(|e| e.to_string())?;
            chart
                .draw_series(
                    pts.iter()
                        .map(|&(n, m, _, _)| Circle::new((n, m), 3, c.filled())),
                )
                .map_err(|e| e.to_string())?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 16, y)], c.stroke_width(2))
                });
            // Each fit is drawn over the counts it was fitted to: the low series up to 1,000
            // primitives, the high one from there (a line with an intercept is a curve on
            // log-log axes, and says nothing outside its range).
            let (n_min, n_max) = (pts[0].0, pts[pts.len() - 1].0);
            let line = |slope: f64, intercept: f64, from: f64, to: f64| -> Vec<(f64, f64)> {
                (0..=40)
                    .map(|k| from * (to / from).powf(k as f64 / 40.0))
                    .map(|n| (n, slope * n + intercept))
                    .filter(|(_, y)| *y >= y0 && *y <= y1)
                    .collect()
            };
            for (f, from, to) in [
                (low, n_min, n_max.min(1000.0)),
                (high, n_min.max(1000.0), n_max),
            ] {
                if let (Some(f), true) = (f, to > from) {
                    chart
                        .draw_series(LineSeries::new(
                            line(f.fit.slope, f.fit.intercept, from, to),
                            c.stroke_width(2),
                        ))
                        .map_err(|e| e.to_string())?;
                }
            }
            let bare = prim.trim_start_matches("thesis-");
            if let (true, Some(t)) = (*thesis, THESIS_FITS.iter().find(|t| t.0 == bare)) {
                chart
                    .draw_series(DashedLineSeries::new(
                        line(t.1, t.2, n_min.max(1000.0), n_max),
                        6,
                        4,
                        c.mix(0.7).stroke_width(1),
                    ))
                    .map_err(|e| e.to_string())?
                    .label(format!(
                        "thesis {bare}: {:.2} µs/primitive, r² {:.3}",
                        t.1 * 1e3,
                        t.3
                    ))
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 6, y)], c.mix(0.7).stroke_width(1))
                    });
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .border_style(BLACK)
            .background_style(WHITE.mix(0.9))
            .label_font(("sans-serif", 11))
            .draw()
            .map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| e.to_string())?;
    Ok(true)
}

/// One tolerance-sweep point: tolerance, triangles, median ms, outline error.
type TolerancePoint = (f64, f64, f64, Option<f64>);

/// Writes `plots/tolerance.svg`: the tolerance sweep, one line per (tessellator, primitive),
/// log-log: output triangles against tolerance, time against tolerance, and outline error
/// against time (what accuracy costs a tessellator). Nothing without tolerance rows.
pub fn tolerance_chart(path: &Path, rows: &[Row]) -> Result<bool, String> {
    let mut series: BTreeMap<String, Vec<TolerancePoint>> = BTreeMap::new();
    for r in rows
        .iter()
        .filter(|r| r.label.suite == Suite::Tolerance && r.is_ok())
    {
        let (Some(tol), Some(tri), Some(t)) = (
            r.label
                .knobs
                .get("tolerance")
                .and_then(|t| t.parse::<f64>().ok()),
            r.triangles,
            &r.tessellate,
        ) else {
            continue;
        };
        let name = format!(
            "{} {}",
            r.label.plugin,
            r.label.primitive.as_deref().unwrap_or("")
        );
        series
            .entry(name)
            .or_default()
            .push((tol, tri as f64, t.median / 1e6, r.error));
    }
    if series.is_empty() {
        return Ok(false);
    }
    for v in series.values_mut() {
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    let root = SVGBackend::new(path, (1200, 420)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let root = root
        .titled(
            "tolerance sweep: what a tessellator's accuracy costs",
            ("sans-serif", 15),
        )
        .map_err(|e| e.to_string())?;
    let panels = root.split_evenly((1, 3));
    let range = |vals: Vec<f64>| -> (f64, f64) {
        let lo = vals
            .iter()
            .copied()
            .filter(|v| *v > 0.0)
            .fold(f64::MAX, f64::min);
        let hi = vals.iter().copied().fold(f64::MIN, f64::max);
        if lo > hi {
            (1e-3, 1.0)
        } else {
            (lo * 0.7, hi * 1.4)
        }
    };
    let all = || series.values().flatten();
    let tol = range(all().map(|p| p.0).collect());
    let tri = range(all().map(|p| p.1).collect());
    let ms = range(all().map(|p| p.2).collect());
    let err = range(all().filter_map(|p| p.3).collect());
    type Pick = fn(&TolerancePoint) -> Option<(f64, f64)>;
    // x axis name, y axis name, x range, y range, the point's coordinates.
    type Panel = (&'static str, &'static str, (f64, f64), (f64, f64), Pick);
    let specs: [Panel; 3] = [
        ("tolerance", "output triangles", tol, tri, |p| {
            Some((p.0, p.1))
        }),
        ("tolerance", "median time (ms)", tol, ms, |p| {
            Some((p.0, p.2))
        }),
        (
            "median time (ms)",
            "outline error (svg units)",
            ms,
            err,
            |p| p.3.filter(|e| *e > 0.0).map(|e| (p.2, e)),
        ),
    ];
    for (k, ((xd, yd, xr, yr, pick), area)) in specs.into_iter().zip(panels.iter()).enumerate() {
        // A narrow panel over several decades gets one tick per decade (1-2-5 collide).
        let ticks = |lo: f64, hi: f64| -> Vec<f64> {
            let t = log_ticks(lo, hi);
            if hi / lo > 200.0 {
                t.into_iter()
                    .filter(|v| (v.log10() - v.log10().round()).abs() < 1e-9)
                    .collect()
            } else {
                t
            }
        };
        let mut chart = ChartBuilder::on(area)
            .margin(10)
            .x_label_area_size(34)
            .y_label_area_size(56)
            .build_cartesian_2d(
                (xr.0..xr.1).log_scale().with_key_points(ticks(xr.0, xr.1)),
                (yr.0..yr.1).log_scale().with_key_points(ticks(yr.0, yr.1)),
            )
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_label_formatter(&tick_label)
            .y_label_formatter(&tick_label)
            .x_desc(xd)
            .y_desc(yd)
            .label_style(("sans-serif", 10))
            .draw()
            .map_err(|e| e.to_string())?;
        for (i, (name, pts)) in series.iter().enumerate() {
            let c = PALETTE[i % PALETTE.len()];
            let xy: Vec<(f64, f64)> = pts.iter().filter_map(pick).collect();
            let s = chart
                .draw_series(LineSeries::new(xy.clone(), c.stroke_width(2)))
                .map_err(|e| e.to_string())?;
            if k == 0 {
                s.label(name.clone()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 14, y)], c.stroke_width(2))
                });
            }
            chart
                .draw_series(xy.iter().map(|&p| Circle::new(p, 2, c.filled())))
                .map_err(|e| e.to_string())?;
        }
        if k == 0 {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .border_style(BLACK)
                .background_style(WHITE.mix(0.9))
                .label_font(("sans-serif", 10))
                .draw()
                .map_err(|e| e.to_string())?;
        }
    }
    root.present().map_err(|e| e.to_string())?;
    Ok(true)
}
