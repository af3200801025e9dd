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
/// larger and joined by a dashed staircase (the front).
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
        // The renderer's Pareto front: its settings nothing else beats on both axes, as a
        // dashed staircase from the fastest to the most accurate.
        let mut front: Vec<(f64, f64)> = pts
            .iter()
            .filter(|p| p.2)
            .map(|p| (pos(p.0), pos(p.1)))
            .collect();
        front.sort_by(|a, b| a.0.total_cmp(&b.0));
        if front.len() >= 2 {
            let mut stairs = vec![front[0]];
            for w in front.windows(2) {
                stairs.push((w[0].0, w[1].1));
                stairs.push(w[1]);
            }
            chart
                .draw_series(DashedLineSeries::new(
                    stairs,
                    5,
                    4,
                    BLACK.mix(0.6).stroke_width(1),
                ))
                .map_err(|e| e.to_string())?;
        }
    }
    // Point labels, placed where they overlap no other label and no point: the first free
    // spot of a few around the point (right, below, left, above, then further out); a label
    // with no free spot is left out of the plot (the table has every setting).
    let marks: Vec<(i32, i32)> = all
        .iter()
        .map(|&(x, y)| chart.backend_coord(&(pos(x), pos(y))))
        .collect();
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    // The legend goes in the corner with the fewest points; labels keep out of it.
    let legend_w = 14
        + 7 * series
            .iter()
            .map(|s| s.0.chars().count() as i32)
            .max()
            .unwrap_or(4)
        + 30;
    let legend_h = 12 + 20 * series.len() as i32;
    let corners = [
        (SeriesLabelPosition::UpperLeft, (xr.start, yr.start)),
        (
            SeriesLabelPosition::UpperRight,
            (xr.end - legend_w, yr.start),
        ),
        (
            SeriesLabelPosition::LowerLeft,
            (xr.start, yr.end - legend_h),
        ),
        (
            SeriesLabelPosition::LowerRight,
            (xr.end - legend_w, yr.end - legend_h),
        ),
    ];
    let inside = |m: &(i32, i32), (x, y): (i32, i32)| {
        m.0 >= x - 10 && m.0 <= x + legend_w + 10 && m.1 >= y - 10 && m.1 <= y + legend_h + 10
    };
    let (legend_pos, legend_at) = corners
        .iter()
        .min_by_key(|(_, at)| marks.iter().filter(|m| inside(m, *at)).count())
        .cloned()
        .expect("four corners");
    let mut placed: Vec<(i32, i32, i32, i32)> = vec![(
        legend_at.0 - 4,
        legend_at.1 - 4,
        legend_at.0 + legend_w + 4,
        legend_at.1 + legend_h + 4,
    )];
    let hits = |b: &(i32, i32, i32, i32), placed: &[(i32, i32, i32, i32)]| {
        b.0 < xr.start
            || b.2 > xr.end
            || b.1 < yr.start
            || b.3 > yr.end
            || placed
                .iter()
                .any(|p| b.0 < p.2 && p.0 < b.2 && b.1 < p.3 && p.1 < b.3)
            || marks
                .iter()
                .any(|m| m.0 + 4 > b.0 && m.0 - 4 < b.2 && m.1 + 4 > b.1 && m.1 - 4 < b.3)
    };
    for p in series.iter().flat_map(|s| s.1.iter()) {
        let (px, py) = chart.backend_coord(&(pos(p.0), pos(p.1)));
        let (w, h) = ((p.3.chars().count() as f64 * 6.2) as i32 + 2, 13);
        let spots = [
            (8, -h / 2),
            (-w / 2, 8),
            (-w - 8, -h / 2),
            (-w / 2, -h - 8),
            (8, 10),
            (8, -h - 10),
            (-w - 8, 10),
            (-w - 8, -h - 10),
            (-w / 2, 22),
            (-w / 2, -h - 22),
        ];
        let free = spots
            .iter()
            .map(|(dx, dy)| (px + dx, py + dy, px + dx + w, py + dy + h))
            .find(|b| !hits(b, &placed));
        if let Some(b) = free {
            root.draw(&Text::new(p.3.clone(), (b.0, b.1), ("sans-serif", 11)))
                .map_err(|e| e.to_string())?;
            placed.push(b);
        }
    }
    chart
        .configure_series_labels()
        .position(legend_pos)
        .border_style(BLACK)
        .background_style(WHITE.mix(0.8))
        .draw()
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}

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
pub(crate) fn tick_label(v: &f64) -> String {
    if *v >= 1000.0 {
        format!("{:.0}", v)
    } else {
        let digits = (1 - v.abs().log10().floor() as i32).clamp(0, 6) as usize;
        format!("{v:.digits$}")
    }
}

/// The label of a chart with one row per item, top to bottom: `labels[k]` at the centre of
/// row k (y = n - 1 - k + 0.5), nothing at other ticks.
pub(crate) fn row_label(labels: &[String], y: f64) -> String {
    let n = labels.len();
    let i = y.floor() as usize;
    if (y - i as f64 - 0.5).abs() < 1e-6 && i < n {
        labels[n - 1 - i].clone()
    } else {
        String::new()
    }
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

    #[test]
    fn accuracy_cost_labels_do_not_overlap() {
        // wgpu-tess's tolerances cluster within a few pixels of each other.
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("cost.svg");
        let tol = ["1", "0.5", "0.25", "0.1", "0.05", "0.01", "0.001"];
        let pts: Vec<CostPoint> = tol
            .iter()
            .enumerate()
            .map(|(i, t)| {
                (
                    16.0 + i as f64 * 0.4,
                    0.45 - i as f64 * 0.004,
                    false,
                    format!("tolerance={t}"),
                )
            })
            .collect();
        accuracy_cost_chart(&path, &[("wgpu-tess".into(), pts)]).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        // Each <text x=.. y=..>label</text> with the label's box as the chart placed it.
        let mut boxes = Vec::new();
        for t in svg.split("<text").skip(1) {
            let attr = |name: &str| -> f64 {
                let k = format!(" {name}=\"");
                let i = t.find(&k).unwrap() + k.len();
                t[i..i + t[i..].find('"').unwrap()].parse().unwrap()
            };
            let label = t
                .split('>')
                .nth(1)
                .unwrap()
                .split('<')
                .next()
                .unwrap()
                .trim();
            if label.starts_with("tolerance=") {
                let (x, y) = (attr("x"), attr("y"));
                boxes.push((
                    label.to_string(),
                    x,
                    y,
                    x + label.len() as f64 * 6.2,
                    y + 13.0,
                ));
            }
        }
        assert!(boxes.len() >= 3, "most labels have room: {boxes:?}");
        for (i, a) in boxes.iter().enumerate() {
            for b in &boxes[i + 1..] {
                let overlap = a.1 < b.3 && b.1 < a.3 && a.2 < b.4 && b.2 < a.4;
                assert!(!overlap, "{} overlaps {}", a.0, b.0);
            }
        }
    }
}
