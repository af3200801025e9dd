//! The render suite's plots: `plots/render_times.svg` (each scene's wet medians per
//! renderer, with their intervals and wrong images marked) and `plots/frames.svg` (each
//! job's frame distribution and sequence); the palette and tick labels the other plot
//! modules share; [`write_run_charts`] draws every plot that comes from a run's rows.

use std::collections::BTreeMap;
use std::path::Path;

use plotters::coord::combinators::BindKeyPoints;
use plotters::prelude::*;

use crate::measure::{Row, Suite};
use crate::report::plot::{log_ticks, row_label, tick_label, PALETTE};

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

/// Writes the run's result plots into `run_dir/plots`.
pub fn write_run_charts(run_dir: &Path, rows: &[Row]) -> std::io::Result<()> {
    let dir = run_dir.join("plots");
    std::fs::create_dir_all(&dir)?;
    render_times_chart(&dir.join("render_times.svg"), rows).map_err(std::io::Error::other)?;
    crate::report::tesscharts::scaling_chart(&dir.join("scaling.svg"), rows)
        .map_err(std::io::Error::other)?;
    frames_chart(&dir.join("frames.svg"), rows).map_err(std::io::Error::other)?;
    crate::report::tesscharts::tolerance_chart(&dir.join("tolerance.svg"), rows)
        .map_err(std::io::Error::other)?;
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
        .y_label_formatter(&|y| row_label(&labels, *y))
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
