//! Plots as SVG files (plotters): conformance pass counts and accuracy against time.

use std::path::Path;

use plotters::coord::combinators::BindKeyPoints;
use plotters::prelude::*;

/// Horizontal grouped bars: for each category, each renderer's pass count (strict and
/// tolerant) beside the category's test count, like resvg's adherence chart.
pub fn conformance_chart(
    path: &Path,
    categories: &[(String, usize)],
    renderers: &[(String, Vec<(usize, usize)>)],
) -> Result<(), String> {
    let rows = categories.len().max(1);
    let per = renderers.len().max(1);
    let height = (80 + rows * (per * 18 + 14)) as u32;
    let root = SVGBackend::new(path, (900, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let max = categories.iter().map(|c| c.1).max().unwrap_or(1).max(1);
    let palette = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
    ];
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "conformance: tests passed per category (dark: strict, light: tolerant)",
            ("sans-serif", 18),
        )
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(140)
        .build_cartesian_2d(0..max, 0..(rows * (per + 1)))
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .disable_y_mesh()
        .y_labels(rows * (per + 1))
        .y_label_formatter(&|y| {
            let (cat, slot) = (y / (per + 1), y % (per + 1));
            if slot == per / 2 {
                categories
                    .get(rows - 1 - cat)
                    .map(|c| format!("{} ({})", c.0, c.1))
                    .unwrap_or_default()
            } else {
                String::new()
            }
        })
        .x_desc("tests")
        .draw()
        .map_err(|e| e.to_string())?;
    for (ri, (name, counts)) in renderers.iter().enumerate() {
        let color = palette[ri % palette.len()];
        let bars = counts
            .iter()
            .enumerate()
            .flat_map(|(ci, &(strict, tolerant))| {
                let y = (rows - 1 - ci) * (per + 1) + ri;
                [
                    Rectangle::new([(0, y), (strict, y + 1)], color.filled()),
                    Rectangle::new(
                        [(strict, y), (strict + tolerant, y + 1)],
                        color.mix(0.4).filled(),
                    ),
                ]
            });
        chart
            .draw_series(bars)
            .map_err(|e| e.to_string())?
            .label(name.clone())
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], color.filled()));
    }
    chart
        .configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE.mix(0.8))
        .draw()
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}

/// A point of the accuracy-cost chart: (time ms, error %, on the Pareto front, label).
pub type CostPoint = (f64, f64, bool, String);

/// Ticks for a log axis over `lo..hi`: 1, 2, 5 times each power of ten inside it, or every
/// integer multiple when that gives fewer than three (a narrow range).
pub(crate) fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let ticks = |mantissas: &[f64]| -> Vec<f64> {
        let (e0, e1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
        (e0..=e1)
            .flat_map(|e| mantissas.iter().map(move |m| m * 10f64.powi(e)))
            .filter(|v| (lo..=hi).contains(v))
            .collect()
    };
    let coarse = ticks(&[1.0, 2.0, 5.0]);
    if coarse.len() >= 3 {
        coarse
    } else {
        ticks(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0])
    }
}

/// Error against time, log-log, one line per renderer (points in knob order), Pareto points
/// ringed.
pub fn accuracy_cost_chart(path: &Path, series: &[(String, Vec<CostPoint>)]) -> Result<(), String> {
    let all: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| s.1.iter().map(|p| (p.0, p.1)))
        .collect();
    if all.is_empty() {
        return Ok(());
    }
    let pos = |v: f64| v.max(1e-6);
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (x, y) in &all {
        x0 = x0.min(pos(*x));
        x1 = x1.max(pos(*x));
        y0 = y0.min(pos(*y));
        y1 = y1.max(pos(*y));
    }
    let root = SVGBackend::new(path, (800, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "what accuracy costs: error vs wet-frame time",
            ("sans-serif", 18),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(
            (x0 * 0.8..x1 * 1.25)
                .log_scale()
                .with_key_points(log_ticks(x0 * 0.8, x1 * 1.25)),
            (y0 * 0.8..y1 * 1.25)
                .log_scale()
                .with_key_points(log_ticks(y0 * 0.8, y1 * 1.25)),
        )
        .map_err(|e| e.to_string())?;
    // Enough digits to tell the 1-2-5 ticks apart.
    let label = |v: &f64| {
        let digits = (1 - v.abs().log10().floor() as i32).clamp(0, 6) as usize;
        format!("{v:.digits$}")
    };
    chart
        .configure_mesh()
        .x_label_formatter(&label)
        .y_label_formatter(&label)
        .x_desc("wet frame median (ms)")
        .y_desc("mean absolute error vs reference (% of full scale)")
        .draw()
        .map_err(|e| e.to_string())?;
    let palette = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
    ];
    for (i, (name, pts)) in series.iter().enumerate() {
        let color = palette[i % palette.len()];
        chart
            .draw_series(LineSeries::new(
                pts.iter().map(|p| (pos(p.0), pos(p.1))),
                color.stroke_width(2),
            ))
            .map_err(|e| e.to_string())?
            .label(name.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(2))
            });
        chart
            .draw_series(pts.iter().map(|p| {
                Circle::new(
                    (pos(p.0), pos(p.1)),
                    if p.2 { 6 } else { 3 },
                    color.filled(),
                )
            }))
            .map_err(|e| e.to_string())?;
        chart
            .draw_series(
                pts.iter()
                    .map(|p| Text::new(p.3.clone(), (pos(p.0), pos(p.1)), ("sans-serif", 11))),
            )
            .map_err(|e| e.to_string())?;
    }
    chart
        .configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE.mix(0.8))
        .draw()
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_ticks_are_one_two_five_or_denser_when_narrow() {
        assert_eq!(log_ticks(0.15, 1.1), vec![0.2, 0.5, 1.0]);
        assert_eq!(log_ticks(3.0, 100.0), vec![5.0, 10.0, 20.0, 50.0, 100.0]);
        assert_eq!(log_ticks(2.5, 4.5), vec![3.0, 4.0]);
    }

    #[test]
    fn accuracy_cost_chart_labels_axes_within_one_decade() {
        // Errors between 0.18% and 0.9% and times between 4 and 80 ms: the y range lies
        // inside one decade, which used to get a single label.
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("cost.svg");
        let series = vec![
            (
                "resvg".to_string(),
                vec![
                    (3.97, 0.81, true, "anti_alias=off".to_string()),
                    (7.36, 0.19, true, "anti_alias=on".to_string()),
                ],
            ),
            (
                "wgpu-tess".to_string(),
                vec![
                    (23.3, 0.88, true, "msaa=1".into()),
                    (65.2, 0.41, true, "tolerance=0.001".into()),
                ],
            ),
        ];
        accuracy_cost_chart(&path, &series).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        let labels: Vec<&str> = svg
            .split("<text")
            .filter_map(|t| t.split('>').nth(1))
            .filter_map(|t| t.split('<').next())
            .map(str::trim)
            .filter(|t| t.parse::<f64>().is_ok())
            .collect();
        let ys: Vec<f64> = labels
            .iter()
            .map(|t| t.parse().unwrap())
            .filter(|v| (0.1..1.2).contains(v))
            .collect();
        assert!(ys.len() >= 3, "y labels {labels:?}");
    }
}
