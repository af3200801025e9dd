//! The CSV files of a run folder: `summary.csv` and `counters.csv`, the tessellation suites'
//! `tessellation.csv`, `scaling.csv`, `fits.csv` and `tolerance.csv` (the sweep's files are
//! in [`sweep`](crate::report::sweep)).
//!
//! One convention for every file: each column's unit is in its name (`_ms` milliseconds,
//! `_ns` nanoseconds, `_pct` percent, `_0_255` channel levels, `_db`, `_mib`, `_svg_units`
//! the scene's user units); columns without a suffix are counts, names or labels. Knob
//! values are `knob_<name>` columns, counters are the long-format `counters.csv`. A file is
//! written only when it has rows.

use crate::analyze::fit::{scaling_fits, ScalingPoint};
use crate::measure::Row;
use std::path::Path;

/// Milliseconds from nanoseconds, for tables.
pub(crate) fn ms(ns: f64) -> String {
    format!("{:.3}", ns / 1e6)
}

pub(crate) fn monitor_field(
    r: &Row,
    f: impl Fn(&crate::measure::records::MonitorSummary) -> Option<String>,
) -> String {
    r.monitor.as_ref().and_then(f).unwrap_or_default()
}

/// The knobs set in any of `rows`, sorted: one `knob_<name>` column each.
pub fn knob_names<'a>(rows: impl IntoIterator<Item = &'a Row>) -> Vec<String> {
    let mut names: Vec<String> = rows
        .into_iter()
        .flat_map(|r| r.label.knobs.keys().cloned())
        .collect();
    names.sort();
    names.dedup();
    names
}

/// The `knob_<name>` header cells for `names`.
fn knob_header(names: &[String]) -> Vec<String> {
    names.iter().map(|n| format!("knob_{n}")).collect()
}

/// A row's value of each knob in `names` (empty where it has no such knob).
fn knob_cells(r: &Row, names: &[String]) -> Vec<String> {
    names
        .iter()
        .map(|n| r.label.knobs.get(n).cloned().unwrap_or_default())
        .collect()
}

/// The fixed columns of `summary.csv`; the `knob_<name>` columns follow them.
pub const SUMMARY_COLUMNS: [&str; 52] = [
    "job",
    "plugin",
    "plugin_version",
    "scene",
    "suite",
    "width",
    "height",
    "status",
    "stage",
    "parse_ms",
    "lower_ms",
    "init_ms",
    "cold_ms",
    "dry_median_ms",
    "dry_ci_low_ms",
    "dry_ci_high_ms",
    "prepare_median_ms",
    "wet_min_ms",
    "wet_median_ms",
    "wet_ci_low_ms",
    "wet_ci_high_ms",
    "wet_mean_ms",
    "wet_p95_ms",
    "wet_stddev_ms",
    "wet_outliers",
    "readback_median_ms",
    "convert_median_ms",
    "tess_median_ms",
    "tess_ci_low_ms",
    "tess_ci_high_ms",
    "triangles",
    "vertices",
    "outline_error_svg_units",
    "mean_error_pct",
    "differing_pct",
    "visibly_off_pct",
    "max_channel_error_0_255",
    "psnr_db",
    "cpu_mean_pct",
    "cpu_max_pct",
    "rss_peak_mib",
    "gpu_util_mean_pct",
    "gpu_mem_peak_mib",
    "monitor_missed_deadlines",
    "noisy",
    "wet_sampling",
    "dry_sampling",
    "batch_frames",
    "wrong_image",
    "wet_samples",
    "dry_samples",
    "wall_ms",
];

/// Writes `summary.csv`: one line per job ([`SUMMARY_COLUMNS`], then a `knob_<name>` column
/// per knob set in the run).
pub fn write_summary_csv(path: &Path, rows: &[Row]) -> std::io::Result<()> {
    let mut w = csv::Writer::from_path(path)?;
    let knobs = knob_names(rows);
    let mut header: Vec<String> = SUMMARY_COLUMNS.iter().map(|s| s.to_string()).collect();
    header.extend(knob_header(&knobs));
    w.write_record(&header)?;
    let opt = |v: Option<f64>| v.map(ms).unwrap_or_default();
    for r in rows {
        let pct = |f: &dyn Fn(&crate::analyze::image::ImageDiff) -> f64, digits: usize| {
            r.accuracy
                .as_ref()
                .map(|a| format!("{:.*}", digits, f(a) * 100.0))
                .unwrap_or_default()
        };
        let mut rec = vec![
            r.label.job.0.to_string(),
            r.label.plugin.clone(),
            r.label.plugin_version.clone(),
            r.label.scene.clone(),
            r.label.suite.to_string(),
            r.label.width.to_string(),
            r.label.height.to_string(),
            r.status.clone(),
            r.stage.map(|s| s.to_string()).unwrap_or_default(),
            opt(r.parse_ns.map(|v| v as f64)),
            opt(r.lower_ns.map(|v| v as f64)),
            opt(r.init_ns.map(|v| v as f64)),
            opt(r.cold_ns().map(|v| v as f64)),
            opt(r.dry.as_ref().map(|e| e.median)),
            opt(r.dry.as_ref().map(|e| e.median_ci_low)),
            opt(r.dry.as_ref().map(|e| e.median_ci_high)),
            opt(r.prepare.as_ref().map(|e| e.median)),
            opt(r.wet.as_ref().map(|e| e.min)),
            opt(r.wet.as_ref().map(|e| e.median)),
            opt(r.wet.as_ref().map(|e| e.median_ci_low)),
            opt(r.wet.as_ref().map(|e| e.median_ci_high)),
            opt(r.wet.as_ref().map(|e| e.mean)),
            opt(r.wet.as_ref().map(|e| e.p95)),
            opt(r.wet.as_ref().map(|e| e.stddev)),
            r.wet
                .as_ref()
                .map(|e| e.outliers.to_string())
                .unwrap_or_default(),
            opt(r.readback.as_ref().map(|e| e.median)),
            opt(r.convert.as_ref().map(|e| e.median)),
            opt(r.tessellate.as_ref().map(|e| e.median)),
            opt(r.tessellate.as_ref().map(|e| e.median_ci_low)),
            opt(r.tessellate.as_ref().map(|e| e.median_ci_high)),
            r.triangles.map(|v| v.to_string()).unwrap_or_default(),
            r.vertices.map(|v| v.to_string()).unwrap_or_default(),
            r.error.map(|v| format!("{v:.6}")).unwrap_or_default(),
            pct(&|a| a.mae_fraction(), 5),
            pct(&|a| a.differing_share, 4),
            pct(&|a| a.large_share(), 4),
            r.accuracy
                .as_ref()
                .map(|a| a.max_channel.to_string())
                .unwrap_or_default(),
            r.accuracy
                .as_ref()
                .map(|a| format!("{:.2}", a.psnr))
                .unwrap_or_default(),
            monitor_field(r, |m| m.cpu_mean_pct.map(|v| format!("{v:.1}"))),
            monitor_field(r, |m| m.cpu_max_pct.map(|v| format!("{v:.1}"))),
            monitor_field(r, |m| {
                m.rss_peak_bytes
                    .map(|v| format!("{:.1}", v as f64 / 1048576.0))
            }),
            monitor_field(r, |m| m.gpu_util_mean_pct.map(|v| format!("{v:.1}"))),
            monitor_field(r, |m| {
                m.gpu_mem_peak_bytes
                    .map(|v| format!("{:.1}", v as f64 / 1048576.0))
            }),
            monitor_field(r, |m| Some(m.missed_deadlines.to_string())),
            r.noisy.clone().unwrap_or_default(),
            r.sampling
                .as_ref()
                .map(|s| s.wet.clone())
                .unwrap_or_default(),
            r.sampling
                .as_ref()
                .map(|s| s.dry.clone())
                .unwrap_or_default(),
            r.sampling
                .as_ref()
                .map(|s| s.batch.to_string())
                .unwrap_or_default(),
            r.wrong_image().unwrap_or_default(),
            r.wet.as_ref().map(|e| e.n.to_string()).unwrap_or_default(),
            r.dry.as_ref().map(|e| e.n.to_string()).unwrap_or_default(),
            opt(r.wall_ns.map(|v| v as f64)),
        ];
        rec.extend(knob_cells(r, &knobs));
        w.write_record(rec)?;
    }
    w.flush()?;
    write_counters_csv(&path.with_file_name("counters.csv"), rows)
}

/// Writes `counters.csv` (long format: `job, plugin, scene, counter, value`), one line per
/// counter a plugin reported; nothing when no plugin reported any.
pub fn write_counters_csv(path: &Path, rows: &[Row]) -> std::io::Result<()> {
    if rows.iter().all(|r| r.counters.is_empty()) {
        return Ok(());
    }
    let mut w = csv::Writer::from_path(path)?;
    w.write_record(["job", "plugin", "scene", "counter", "value"])?;
    for r in rows {
        for (k, v) in &r.counters {
            w.write_record([
                r.label.job.0.to_string(),
                r.label.plugin.clone(),
                r.label.scene.clone(),
                k.clone(),
                v.to_string(),
            ])?;
        }
    }
    w.flush()
}

/// The scaling points of the rows (ok scaling rows with a count and a time), each marked
/// when measured under interference: the fits leave those out (a point timed while the
/// machine was slow bends the line; `scaling.csv` keeps it, with its `noisy` reason).
pub fn scaling_points(rows: &[Row]) -> Vec<ScalingPoint> {
    rows.iter()
        .filter(|r| r.label.suite == crate::measure::Suite::Scaling && r.is_ok())
        .filter_map(|r| {
            Some(ScalingPoint {
                plugin: r.label.plugin.clone(),
                primitive: r.label.primitive.clone()?,
                n: r.label.primitives?,
                triangles: r.triangles?,
                vertices: r.vertices?,
                median_ms: r.tessellate.as_ref()?.median / 1e6,
                noisy: r.noisy.is_some(),
                core_ratio: r.interference.as_ref().and_then(|i| i.core_ratio),
            })
        })
        .collect()
}

pub(crate) fn counter(r: &Row, name: &str) -> String {
    r.counters
        .get(name)
        .map(|v| v.to_string())
        .unwrap_or_default()
}

/// Writes `tessellation.csv`, `scaling.csv`, `tolerance.csv` and `fits.csv` for the
/// tessellation rows (nothing when there are none).
pub fn write_tessellation_csvs(run_dir: &Path, rows: &[Row]) -> std::io::Result<()> {
    let tess: Vec<&Row> = rows
        .iter()
        .filter(|r| r.label.suite != crate::measure::Suite::Render)
        .collect();
    if tess.is_empty() {
        return Ok(());
    }
    let opt = |v: Option<f64>| v.map(ms).unwrap_or_default();
    let est = |r: &Row| -> [String; 5] {
        let e = r.tessellate.as_ref();
        [
            opt(e.map(|e| e.median)),
            opt(e.map(|e| e.median_ci_low)),
            opt(e.map(|e| e.median_ci_high)),
            opt(e.map(|e| e.p95)),
            e.map(|e| e.n.to_string()).unwrap_or_default(),
        ]
    };
    let suite = |s: crate::measure::Suite| -> Vec<&&Row> {
        tess.iter().filter(|r| r.label.suite == s).collect()
    };
    let tessellate = suite(crate::measure::Suite::Tessellate);
    if !tessellate.is_empty() {
        let knobs = knob_names(tessellate.iter().map(|r| **r));
        let mut w = csv::Writer::from_path(run_dir.join("tessellation.csv"))?;
        let mut header: Vec<String> = [
            "job",
            "plugin",
            "scene",
            "status",
            "parse_ms",
            "lower_ms",
            "create_ms",
            "cold_ms",
            "median_ms",
            "ci_low_ms",
            "ci_high_ms",
            "p95_ms",
            "samples",
            "vertices",
            "triangles",
            "fill_triangles",
            "stroke_triangles",
            "skipped_strokes",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        header.extend(knob_header(&knobs));
        w.write_record(&header)?;
        for r in &tessellate {
            let mut rec = vec![
                r.label.job.0.to_string(),
                r.label.plugin.clone(),
                r.label.scene.clone(),
                r.status.clone(),
                opt(r.parse_ns.map(|v| v as f64)),
                opt(r.lower_ns.map(|v| v as f64)),
                opt(r.create_ns.map(|v| v as f64)),
                opt(r.cold_ns.map(|v| v as f64)),
            ];
            rec.extend(est(r));
            rec.extend([
                r.vertices.map(|v| v.to_string()).unwrap_or_default(),
                r.triangles.map(|v| v.to_string()).unwrap_or_default(),
                counter(r, "fill_triangles"),
                counter(r, "stroke_triangles"),
                counter(r, "skipped_strokes"),
            ]);
            rec.extend(knob_cells(r, &knobs));
            w.write_record(rec)?;
        }
        w.flush()?;
    }
    let scaling = suite(crate::measure::Suite::Scaling);
    if !scaling.is_empty() {
        let mut w = csv::Writer::from_path(run_dir.join("scaling.csv"))?;
        w.write_record([
            "job",
            "plugin",
            "primitive",
            "primitives",
            "status",
            "parse_ms",
            "lower_ms",
            "median_ms",
            "ci_low_ms",
            "ci_high_ms",
            "p95_ms",
            "samples",
            "vertices",
            "triangles",
        ])?;
        for r in &scaling {
            let mut rec = vec![
                r.label.job.0.to_string(),
                r.label.plugin.clone(),
                r.label.primitive.clone().unwrap_or_default(),
                r.label
                    .primitives
                    .map(|n| n.to_string())
                    .unwrap_or_default(),
                r.status.clone(),
                opt(r.parse_ns.map(|v| v as f64)),
                opt(r.lower_ns.map(|v| v as f64)),
            ];
            rec.extend(est(r));
            rec.extend([
                r.vertices.map(|v| v.to_string()).unwrap_or_default(),
                r.triangles.map(|v| v.to_string()).unwrap_or_default(),
            ]);
            w.write_record(rec)?;
        }
        w.flush()?;
    }
    let tolerance = suite(crate::measure::Suite::Tolerance);
    if !tolerance.is_empty() {
        let mut w = csv::Writer::from_path(run_dir.join("tolerance.csv"))?;
        w.write_record([
            "job",
            "plugin",
            "primitive",
            "tolerance",
            "status",
            "median_ms",
            "ci_low_ms",
            "ci_high_ms",
            "p95_ms",
            "samples",
            "vertices",
            "triangles",
            "outline_error_svg_units",
        ])?;
        for r in &tolerance {
            let mut rec = vec![
                r.label.job.0.to_string(),
                r.label.plugin.clone(),
                r.label.primitive.clone().unwrap_or_default(),
                r.label.knobs.get("tolerance").cloned().unwrap_or_default(),
                r.status.clone(),
            ];
            rec.extend(est(r));
            rec.extend([
                r.vertices.map(|v| v.to_string()).unwrap_or_default(),
                r.triangles.map(|v| v.to_string()).unwrap_or_default(),
                r.error.map(|e| format!("{e:.7}")).unwrap_or_default(),
            ]);
            w.write_record(rec)?;
        }
        w.flush()?;
    }
    let fits = scaling_fits(&scaling_points(rows), crate::run::gauge::SLOW_CORE);
    if fits.is_empty() {
        return Ok(());
    }
    let mut w = csv::Writer::from_path(run_dir.join("fits.csv"))?;
    w.write_record([
        "plugin",
        "primitive",
        "series",
        "x",
        "points",
        "slope_us_per_x",
        "slope_ci_us_per_x",
        "intercept_ms",
        "intercept_ci_ms",
        "r2",
        "core_ratio",
        "drew_nothing",
    ])?;
    for f in fits {
        w.write_record([
            f.plugin,
            f.primitive,
            f.series,
            f.x,
            f.fit.n.to_string(),
            format!("{:.6}", f.fit.slope * 1e3),
            format!("{:.6}", f.fit.slope_ci * 1e3),
            format!("{:.6}", f.fit.intercept),
            format!("{:.6}", f.fit.intercept_ci),
            format!("{:.6}", f.fit.r2),
            f.core_ratio.map(|r| format!("{r:.3}")).unwrap_or_default(),
            f.drew_nothing
                .iter()
                .map(|n| n.to_string())
                .collect::<Vec<_>>()
                .join(" "),
        ])?;
    }
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analyze::estimate;
    use crate::measure::{JobLabel, Status};

    fn point(n: usize, ms: f64, noisy: bool) -> Row {
        let label = JobLabel {
            primitive: Some("triangle".into()),
            primitives: Some(n),
            ..JobLabel::for_test(
                n as u64,
                "lyon",
                &format!("scaling/triangle-{n}.svg"),
                crate::measure::Suite::Scaling,
            )
        };
        let mut r = Row::failed(label, &Status::Ok, None);
        r.tessellate = estimate(&[ms * 1e6]);
        r.triangles = Some(n);
        r.vertices = Some(3 * n);
        r.noisy = noisy.then(|| "the machine was slow".to_string());
        r
    }

    #[test]
    fn a_point_measured_while_the_machine_was_slow_stays_out_of_the_fit() {
        // 1 us per primitive, but the 5000 point timed at twice that: flagged, left out.
        let rows: Vec<Row> = [1000, 2000, 5000, 10000, 20000]
            .iter()
            .map(|&n| {
                point(
                    n,
                    n as f64 * 1e-3 * if n == 5000 { 2.0 } else { 1.0 },
                    n == 5000,
                )
            })
            .collect();
        let fits =
            crate::analyze::fit::scaling_fits(&scaling_points(&rows), crate::run::gauge::SLOW_CORE);
        let high = fits
            .iter()
            .find(|f| f.series == "high" && f.x == "primitives")
            .unwrap();
        assert_eq!(high.fit.n, 4);
        assert!((high.fit.r2 - 1.0).abs() < 1e-9, "{:?}", high.fit);
        // With every point noisy (a machine busy throughout), all of them are fitted.
        let busy: Vec<Row> = [1000, 2000, 5000]
            .iter()
            .map(|&n| point(n, n as f64 * 1e-3, true))
            .collect();
        let fits =
            crate::analyze::fit::scaling_fits(&scaling_points(&busy), crate::run::gauge::SLOW_CORE);
        assert!(fits.iter().any(|f| f.series == "high" && f.fit.n == 3));
    }
}
