//! The plots of the tool suites: `host stability`'s verdict grid and metamorphic breakdown,
//! and `host compare`'s ratio plot.

use std::collections::BTreeMap;
use std::path::Path;

use plotters::coord::combinators::BindKeyPoints;
use plotters::prelude::*;

use crate::report::plot::log_ticks;
use crate::report::plot::{row_label, tick_label, PALETTE};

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

/// One renderer's metamorphic steps of one kind (`translate` or `scale`): the power of ten of
/// the offset or scale, and the mean error against the untransformed rendering (% of full
/// scale; `None`: the variant did not render).
pub struct MetamorphicSeries {
    /// Renderer.
    pub plugin: String,
    /// `translate` or `scale`.
    pub kind: &'static str,
    /// (power of ten, mean error %).
    pub steps: Vec<(i32, Option<f64>)>,
}

/// Writes `plots/metamorphic.svg`: per renderer, the mean error of each translated (10^k) and
/// scaled (10^k) variant against its own untransformed rendering, log error axis, the
/// verdict's threshold dashed; an error of 0 sits on the floor, a variant that did not render
/// is a cross at the top.
pub fn metamorphic_chart(
    path: &Path,
    series: &[MetamorphicSeries],
    threshold_pct: f64,
) -> Result<(), String> {
    if series.is_empty() {
        return Ok(());
    }
    let (floor, top) = (1e-4, 100.0);
    let lo = series
        .iter()
        .flat_map(|s| s.steps.iter().map(|p| p.0))
        .min()
        .unwrap_or(0);
    let hi = series
        .iter()
        .flat_map(|s| s.steps.iter().map(|p| p.0))
        .max()
        .unwrap_or(1);
    let plugins: Vec<&str> = {
        let mut v: Vec<&str> = series.iter().map(|s| s.plugin.as_str()).collect();
        v.dedup();
        v
    };
    let root = SVGBackend::new(path, (1000, 420)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "metamorphic breakdown: error of each translated or scaled variant vs the untransformed rendering",
            ("sans-serif", 14),
        )
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(60)
        .build_cartesian_2d(
            (lo as f64 - 0.5)..(hi as f64 + 0.5),
            (floor..top).log_scale().with_key_points(log_ticks(floor, top)),
        )
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_labels((hi - lo + 1) as usize)
        .x_label_formatter(&|x| format!("1e{}", x.round() as i32))
        .y_label_formatter(&tick_label)
        .x_desc("translation d, or scale factor (solid: translate, dashed: scale)")
        .y_desc("mean error % (0 on the floor)")
        .label_style(("sans-serif", 11))
        .draw()
        .map_err(|e| e.to_string())?;
    chart
        .draw_series(DashedLineSeries::new(
            [
                (lo as f64 - 0.5, threshold_pct),
                (hi as f64 + 0.5, threshold_pct),
            ],
            6,
            4,
            RGBColor(120, 120, 120).stroke_width(1),
        ))
        .map_err(|e| e.to_string())?
        .label(format!("threshold {threshold_pct}%"))
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], RGBColor(120, 120, 120)));
    for s in series {
        let c = PALETTE[plugins.iter().position(|p| *p == s.plugin).unwrap_or(0) % PALETTE.len()];
        let pts: Vec<(f64, f64)> = s
            .steps
            .iter()
            .filter_map(|(k, e)| e.map(|e| (*k as f64, e.clamp(floor, top))))
            .collect();
        let label = format!("{} {}", s.plugin, s.kind);
        if s.kind == "scale" {
            chart
                .draw_series(DashedLineSeries::new(pts.clone(), 5, 3, c.stroke_width(2)))
                .map_err(|e| e.to_string())?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 16, y)], c.stroke_width(2))
                });
            chart
                .draw_series(pts.iter().map(|&p| TriangleMarker::new(p, 4, c.filled())))
                .map_err(|e| e.to_string())?;
        } else {
            chart
                .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))
                .map_err(|e| e.to_string())?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 16, y)], c.stroke_width(2))
                });
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 3, c.filled())))
                .map_err(|e| e.to_string())?;
        }
        chart
            .draw_series(
                s.steps
                    .iter()
                    .filter(|(_, e)| e.is_none())
                    .map(|(k, _)| Cross::new((*k as f64, top * 0.8), 5, c.stroke_width(2))),
            )
            .map_err(|e| e.to_string())?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font(("sans-serif", 11))
        .draw()
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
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
            .y_label_formatter(&|y| row_label(&labels, *y))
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
