//! The run's result plots beside the accuracy-cost one: `plots/render_times.svg` (each
//! scene's wet medians per renderer, with their intervals and wrong images marked) and
//! `plots/scaling.svg` (tessellation time against primitive count, log-log, measured points
//! with their intervals and the fitted lines, the thesis' lines beside).

use std::collections::BTreeMap;
use std::path::Path;

use plotters::coord::combinators::BindKeyPoints;
use plotters::prelude::*;

use crate::analyze::fit::{scaling_fits, THESIS_FITS};
use crate::measure::{Row, Suite};
use crate::report::csvfiles::scaling_points;
use crate::report::plot::log_ticks;

/// Ten distinguishable colours (Tableau 10), one per renderer or series.
pub const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// A tick label with enough digits to tell the ticks apart.
fn tick_label(v: &f64) -> String {
    if *v >= 1000.0 {
        format!("{:.0}", v)
    } else {
        let digits = (1 - v.abs().log10().floor() as i32).clamp(0, 6) as usize;
        format!("{v:.digits$}")
    }
}

/// One renderer's figure on one scene.
#[derive(Clone, Debug)]
pub struct RenderPoint {
    /// Renderer.
    pub plugin: String,
    /// Wet median and its 95% interval (ms).
    pub median_ms: f64,
    /// Interval low.
    pub low_ms: f64,
    /// Interval high.
    pub high_ms: f64,
    /// Its frame is wrong (visibly off the reference).
    pub wrong: bool,
    /// Measured under interference.
    pub noisy: bool,
}

/// The render rows' wet medians per scene, renderers in name order.
pub fn render_points(rows: &[Row]) -> BTreeMap<String, Vec<RenderPoint>> {
    let mut out: BTreeMap<String, Vec<RenderPoint>> = BTreeMap::new();
    for r in rows
        .iter()
        .filter(|r| r.label.suite == Suite::Render && r.is_ok())
    {
        let Some(w) = &r.wet else { continue };
        out.entry(r.label.scene.clone())
            .or_default()
            .push(RenderPoint {
                plugin: r.label.plugin.clone(),
                median_ms: w.median / 1e6,
                low_ms: w.median_ci_low / 1e6,
                high_ms: w.median_ci_high / 1e6,
                wrong: r.wrong_image().is_some(),
                noisy: r.noisy.is_some(),
            });
    }
    for v in out.values_mut() {
        v.sort_by(|a, b| a.plugin.cmp(&b.plugin));
    }
    out
}

/// Writes `plots/render_times.svg`: one band per scene, one dot per renderer at its wet
/// median with its 95% interval as whiskers, log time axis; a wrong image is a hollow dot
/// with a cross, never mistaken for a fast one. Nothing when no render row was measured.
pub fn render_times_chart(path: &Path, rows: &[Row]) -> Result<bool, String> {
    let scenes = render_points(rows);
    if scenes.is_empty() {
        return Ok(false);
    }
    let mut plugins: Vec<String> = scenes
        .values()
        .flat_map(|v| v.iter().map(|p| p.plugin.clone()))
        .collect();
    plugins.sort();
    plugins.dedup();
    let colour =
        |p: &str| PALETTE[plugins.iter().position(|x| x == p).unwrap_or(0) % PALETTE.len()];
    let per = plugins.len();
    let slots = scenes.len() * (per + 1);
    let (lo, hi) = scenes
        .values()
        .flatten()
        .fold((f64::MAX, f64::MIN), |(lo, hi), p| {
            (lo.min(p.low_ms.max(1e-4)), hi.max(p.high_ms.max(1e-4)))
        });
    let (lo, hi) = (lo * 0.7, hi * 1.4);
    let height = (110 + slots * 13).max(260) as u32;
    let root = SVGBackend::new(path, (1000, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let names: Vec<String> = scenes.keys().cloned().collect();
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "wet frame median per scene and renderer (95% interval; hollow with a cross: wrong image)",
            ("sans-serif", 16),
        )
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(190)
        .build_cartesian_2d(
            (lo..hi).log_scale().with_key_points(log_ticks(lo, hi)),
            0.0..slots as f64,
        )
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .disable_y_mesh()
        .y_labels(slots * 2)
        .y_label_formatter(&|y| {
            // The scene's name at the middle of its band.
            let slot = y.round() as usize;
            let band = slot / (per + 1);
            let mid = (per as f64 / 2.0).floor() as usize;
            if slot % (per + 1) == mid && (y - y.round()).abs() < 1e-9 {
                names
                    .get(names.len().saturating_sub(1 + band))
                    .cloned()
                    .unwrap_or_default()
            } else {
                String::new()
            }
        })
        .x_label_formatter(&tick_label)
        .x_desc("ms (log scale)")
        .draw()
        .map_err(|e| e.to_string())?;
    for (pi, plugin) in plugins.iter().enumerate() {
        let c = colour(plugin);
        let mut pts = Vec::new();
        for (si, name) in names.iter().enumerate() {
            let band = names.len() - 1 - si;
            if let Some(p) = scenes[name].iter().find(|p| &p.plugin == plugin) {
                pts.push(((band * (per + 1) + pi) as f64 + 0.5, p.clone()));
            }
        }
        chart
            .draw_series(pts.iter().map(|(y, p)| {
                PathElement::new(
                    vec![(p.low_ms.max(lo), *y), (p.high_ms.min(hi), *y)],
                    c.stroke_width(2),
                )
            }))
            .map_err(|e| e.to_string())?
            .label(plugin.clone())
            .legend(move |(x, y)| Circle::new((x + 6, y), 4, c.filled()));
        chart
            .draw_series(pts.iter().map(|(y, p)| {
                let style = if p.wrong {
                    c.stroke_width(2)
                } else {
                    c.filled()
                };
                Circle::new((p.median_ms, *y), 4, style)
            }))
            .map_err(|e| e.to_string())?;
        chart
            .draw_series(
                pts.iter()
                    .filter(|(_, p)| p.wrong)
                    .map(|(y, p)| Cross::new((p.median_ms, *y), 6, BLACK.stroke_width(2))),
            )
            .map_err(|e| e.to_string())?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .border_style(BLACK)
        .background_style(WHITE.mix(0.9))
        .draw()
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())?;
    Ok(true)
}

/// A measured scaling point: primitive count, then the median and its 95% interval (ms).
type Measured = (f64, f64, f64, f64);

/// Writes `plots/scaling.svg`: per tessellator, one panel for the generator's random layout
/// and one for the thesis' layout; time against primitive count, log-log; each primitive's
/// measured medians with their 95% intervals and its fitted lines (up to and from 1,000
/// primitives, each over its own range), with the slopes and r² in the legend; the thesis' own lines dashed beside its primitives. Nothing
/// without scaling rows.
pub fn scaling_chart(path: &Path, rows: &[Row]) -> Result<bool, String> {
    let fits = scaling_fits(&scaling_points(rows));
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

/// Writes the run's result plots into `run_dir/plots`.
pub fn write_run_charts(run_dir: &Path, rows: &[Row]) -> std::io::Result<()> {
    let dir = run_dir.join("plots");
    std::fs::create_dir_all(&dir)?;
    render_times_chart(&dir.join("render_times.svg"), rows).map_err(std::io::Error::other)?;
    scaling_chart(&dir.join("scaling.svg"), rows).map_err(std::io::Error::other)?;
    frames_chart(&dir.join("frames.svg"), rows).map_err(std::io::Error::other)?;
    tolerance_chart(&dir.join("tolerance.svg"), rows).map_err(std::io::Error::other)?;
    Ok(())
}

/// The most jobs `frames.svg` draws (the rest are named in its caption).
pub const MAX_FRAME_ROWS: usize = 80;

/// Writes `plots/frames.svg`: for each render job (up to [`MAX_FRAME_ROWS`]), its wet frames'
/// distribution on a shared log time axis (whisker from the fastest to the slowest frame,
/// box from the 25th to the 75th percentile, a tick at the median), and beside it the frames
/// in the order they were taken, scaled to the job's own range, so warm-up, drift and
/// bimodal runs show. Nothing when no render job kept frames.
pub fn frames_chart(path: &Path, rows: &[Row]) -> Result<bool, String> {
    let mut jobs: Vec<&Row> = rows
        .iter()
        .filter(|r| r.label.suite == Suite::Render && r.frames_ns.len() >= 2)
        .collect();
    if jobs.is_empty() {
        return Ok(false);
    }
    jobs.sort_by(|a, b| (&a.label.plugin, &a.label.scene).cmp(&(&b.label.plugin, &b.label.scene)));
    let left_out = jobs.len().saturating_sub(MAX_FRAME_ROWS);
    jobs.truncate(MAX_FRAME_ROWS);
    let n = jobs.len();
    let ms = |v: &u64| *v as f64 / 1e6;
    let (lo, hi) = jobs
        .iter()
        .flat_map(|r| r.frames_ns.iter().map(ms))
        .fold((f64::MAX, f64::MIN), |(a, b), v| {
            (a.min(v.max(1e-4)), b.max(v))
        });
    let (lo, hi) = (lo * 0.8, hi * 1.25);
    let height = (90 + n * 18) as u32;
    let root = SVGBackend::new(path, (1100, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let title = format!(
        "wet frames per job: distribution (min | 25-75% | max, tick: median) and sequence{}",
        if left_out > 0 {
            format!(" ({left_out} jobs left out)")
        } else {
            String::new()
        }
    );
    let root = root
        .titled(&title, ("sans-serif", 15))
        .map_err(|e| e.to_string())?;
    let (left, right) = root.split_horizontally(720);
    let labels: Vec<String> = jobs
        .iter()
        .map(|r| format!("{} / {}", r.label.plugin, r.label.scene))
        .collect();
    let mut chart = ChartBuilder::on(&left)
        .margin(8)
        .x_label_area_size(32)
        .y_label_area_size(260)
        .build_cartesian_2d(
            (lo..hi).log_scale().with_key_points(log_ticks(lo, hi)),
            0.0..n as f64,
        )
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .disable_y_mesh()
        .y_labels(n * 2 + 1)
        .y_label_formatter(&|y| {
            let i = y.floor() as usize;
            if (y - i as f64 - 0.5).abs() < 1e-6 && i < n {
                labels[n - 1 - i].clone()
            } else {
                String::new()
            }
        })
        .x_label_formatter(&tick_label)
        .x_desc("frame time (ms, log scale)")
        .label_style(("sans-serif", 11))
        .draw()
        .map_err(|e| e.to_string())?;
    let plugins: Vec<&str> = {
        let mut p: Vec<&str> = jobs.iter().map(|r| r.label.plugin.as_str()).collect();
        p.dedup();
        p
    };
    let colour = |r: &Row| {
        PALETTE[plugins
            .iter()
            .position(|p| *p == r.label.plugin)
            .unwrap_or(0)
            % PALETTE.len()]
    };
    let mut spark = ChartBuilder::on(&right)
        .margin(8)
        .x_label_area_size(32)
        .y_label_area_size(4)
        .build_cartesian_2d(0.0..1.0, 0.0..n as f64)
        .map_err(|e| e.to_string())?;
    spark
        .configure_mesh()
        .disable_mesh()
        .y_labels(0)
        .x_labels(2)
        .x_label_formatter(&|x| {
            if *x < 0.5 {
                "first".into()
            } else {
                "last".into()
            }
        })
        .x_desc("frames in order (each job scaled to its own min..max)")
        .label_style(("sans-serif", 11))
        .draw()
        .map_err(|e| e.to_string())?;
    for (i, r) in jobs.iter().enumerate() {
        let y = (n - 1 - i) as f64;
        let c = colour(r);
        let mut v: Vec<f64> = r.frames_ns.iter().map(ms).collect();
        let seq = v.clone();
        v.sort_by(f64::total_cmp);
        let q = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
        let (min, q1, med, q3, max) = (v[0], q(0.25), q(0.5), q(0.75), v[v.len() - 1]);
        chart
            .draw_series([
                PathElement::new(
                    vec![(min.max(lo), y + 0.5), (max.min(hi), y + 0.5)],
                    c.stroke_width(1),
                ),
                PathElement::new(
                    vec![(med, y + 0.15), (med, y + 0.85)],
                    BLACK.stroke_width(2),
                ),
            ])
            .map_err(|e| e.to_string())?;
        chart
            .draw_series([Rectangle::new(
                [(q1, y + 0.25), (q3.max(q1 * 1.0001), y + 0.75)],
                c.mix(0.5).filled(),
            )])
            .map_err(|e| e.to_string())?;
        let span = (max - min).max(1e-12);
        let last = (seq.len() - 1).max(1) as f64;
        spark
            .draw_series(LineSeries::new(
                seq.iter()
                    .enumerate()
                    .map(|(k, t)| (k as f64 / last, y + 0.1 + 0.8 * (t - min) / span)),
                c.stroke_width(1),
            ))
            .map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| e.to_string())?;
    Ok(true)
}

/// The colour of a stability verdict: green stable, orange inaccurate, red failed, grey
/// unsupported or skipped.
fn verdict_colour(v: &str) -> RGBColor {
    if v.starts_with("stable") {
        RGBColor(102, 189, 99)
    } else if v.starts_with("inaccurate") {
        RGBColor(253, 174, 97)
    } else if v.starts_with("failed") {
        RGBColor(215, 48, 39)
    } else {
        RGBColor(200, 200, 200)
    }
}

/// Writes `plots/stability.svg`: a case × plugin grid, each cell coloured by its verdict
/// (green stable, orange inaccurate, red failed, grey unsupported or not analysed).
pub fn stability_grid(
    path: &Path,
    table: &BTreeMap<String, BTreeMap<String, String>>,
    plugins: &[String],
) -> Result<(), String> {
    let cases: Vec<&String> = table.keys().collect();
    let (rows, cols) = (cases.len().max(1), plugins.len().max(1));
    let height = (100 + rows * 16) as u32;
    let width = (360 + cols * 110) as u32;
    let root = SVGBackend::new(path, (width, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "stability: verdict per case (green stable, orange inaccurate, red failed, grey unsupported)",
            ("sans-serif", 14),
        )
        .margin(10)
        .x_label_area_size(24)
        .y_label_area_size(300)
        .build_cartesian_2d(0.0..cols as f64, 0.0..rows as f64)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(cols * 2 + 1)
        .y_labels(rows * 2 + 1)
        .x_label_formatter(&|x| {
            let i = x.floor() as usize;
            if (x - i as f64 - 0.5).abs() < 1e-6 {
                plugins.get(i).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .y_label_formatter(&|y| {
            let i = y.floor() as usize;
            if (y - i as f64 - 0.5).abs() < 1e-6 && i < rows {
                cases
                    .get(rows - 1 - i)
                    .map(|c| c.to_string())
                    .unwrap_or_default()
            } else {
                String::new()
            }
        })
        .label_style(("sans-serif", 10))
        .draw()
        .map_err(|e| e.to_string())?;
    for (ri, case) in cases.iter().enumerate() {
        let y = (rows - 1 - ri) as f64;
        for (ci, p) in plugins.iter().enumerate() {
            let v = table[*case].get(p).map(String::as_str).unwrap_or("-");
            chart
                .draw_series([Rectangle::new(
                    [(ci as f64 + 0.04, y + 0.08), (ci as f64 + 0.96, y + 0.92)],
                    verdict_colour(v).filled(),
                )])
                .map_err(|e| e.to_string())?;
        }
    }
    root.present().map_err(|e| e.to_string())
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

/// The most timings the compare plot draws (the most changed first).
pub const MAX_COMPARE_ROWS: usize = 60;

/// The comparison as an SVG document: each timing's new/old ratio with its 95% interval on a
/// log axis, the most changed first (up to [`MAX_COMPARE_ROWS`]), coloured by verdict (red
/// slower, green faster, grey unchanged, hollow when not judged: noisy or a wrong image),
/// with the line of no change and the threshold's band.
pub fn compare_chart(
    c: &crate::report::compare::Comparison,
    threshold: f64,
) -> Result<String, String> {
    use crate::analyze::compare::Verdict;
    let mut t: Vec<&crate::report::compare::TimingChange> = c.timings.iter().collect();
    if t.is_empty() {
        return Ok(String::new());
    }
    t.sort_by(|a, b| {
        b.change
            .ratio
            .ln()
            .abs()
            .total_cmp(&a.change.ratio.ln().abs())
    });
    let left_out = t.len().saturating_sub(MAX_COMPARE_ROWS);
    t.truncate(MAX_COMPARE_ROWS);
    let n = t.len();
    let lo = t
        .iter()
        .map(|x| x.change.low)
        .fold(1.0 - threshold, f64::min)
        .max(1e-3)
        * 0.9;
    let hi = t
        .iter()
        .map(|x| x.change.high)
        .fold(1.0 + threshold, f64::max)
        * 1.1;
    let mut svg = String::new();
    {
        let root =
            SVGBackend::with_string(&mut svg, (1000, (90 + n * 16) as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let labels: Vec<String> = t
            .iter()
            .map(|x| format!("{} ({})", x.job, x.metric))
            .collect();
        let title = format!(
            "new / old per timing, 95% interval (red slower, green faster, grey unchanged, hollow: not judged){}",
            if left_out > 0 { format!("; {left_out} smaller changes left out") } else { String::new() }
        );
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 13))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(420)
            .build_cartesian_2d(
                (lo..hi).log_scale().with_key_points(log_ticks(lo, hi)),
                0.0..n as f64,
            )
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .disable_y_mesh()
            .y_labels(n * 2 + 1)
            .y_label_formatter(&|y| {
                let i = y.floor() as usize;
                if (y - i as f64 - 0.5).abs() < 1e-6 && i < n {
                    labels[n - 1 - i].clone()
                } else {
                    String::new()
                }
            })
            .x_label_formatter(&tick_label)
            .x_desc("new / old (log scale)")
            .label_style(("sans-serif", 10))
            .draw()
            .map_err(|e| e.to_string())?;
        chart
            .draw_series([Rectangle::new(
                [(1.0 - threshold, 0.0), (1.0 + threshold, n as f64)],
                RGBColor(230, 230, 230).filled(),
            )])
            .map_err(|e| e.to_string())?;
        chart
            .draw_series([PathElement::new(
                vec![(1.0, 0.0), (1.0, n as f64)],
                BLACK.stroke_width(1),
            )])
            .map_err(|e| e.to_string())?;
        for (i, x) in t.iter().enumerate() {
            let y = (n - 1 - i) as f64 + 0.5;
            let c = match x.verdict {
                Verdict::Slower => RGBColor(215, 48, 39),
                Verdict::Faster => RGBColor(26, 152, 80),
                _ => RGBColor(120, 120, 120),
            };
            let judged = !matches!(x.verdict, Verdict::Noisy | Verdict::WrongImage);
            chart
                .draw_series([PathElement::new(
                    vec![(x.change.low.max(lo), y), (x.change.high.min(hi), y)],
                    c.stroke_width(2),
                )])
                .map_err(|e| e.to_string())?;
            chart
                .draw_series([Circle::new(
                    (x.change.ratio, y),
                    4,
                    if judged {
                        c.filled()
                    } else {
                        c.stroke_width(2)
                    },
                )])
                .map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}
