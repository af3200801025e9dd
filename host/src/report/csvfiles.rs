//! The CSV files of a run folder: `summary.csv`, the sweep's `accuracy_cost.csv`, the
//! tessellation suites' `tessellation.csv`, `scaling.csv`, `fits.csv` and `tolerance.csv`.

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

/// Writes `summary.csv`: one line per job.
pub fn write_summary_csv(path: &Path, rows: &[Row]) -> std::io::Result<()> {
    let mut w = csv::Writer::from_path(path)?;
    w.write_record([
        "job",
        "plugin",
        "plugin_version",
        "scene",
        "knobs",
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
        "suite",
        "tess_median_ms",
        "tess_ci_low_ms",
        "tess_ci_high_ms",
        "triangles",
        "vertices",
        "error",
        "mae",
        "psnr_db",
        "max_channel_error",
        "differing_share",
        "cpu_mean_pct",
        "cpu_max_pct",
        "rss_peak_mb",
        "gpu_util_mean_pct",
        "gpu_mem_peak_mb",
        "monitor_missed_deadlines",
        "counters",
        "noisy",
        "wet_sampling",
        "dry_sampling",
        "batch",
        "wrong_image",
    ])?;
    let opt = |v: Option<f64>| v.map(ms).unwrap_or_default();
    for r in rows {
        let knobs: Vec<String> = r
            .label
            .knobs
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        let counters: Vec<String> = r.counters.iter().map(|(k, v)| format!("{k}={v}")).collect();
        w.write_record([
            r.label.job.0.to_string(),
            r.label.plugin.clone(),
            r.label.plugin_version.clone(),
            r.label.scene.clone(),
            knobs.join(" "),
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
            r.label.suite.to_string(),
            opt(r.tessellate.as_ref().map(|e| e.median)),
            opt(r.tessellate.as_ref().map(|e| e.median_ci_low)),
            opt(r.tessellate.as_ref().map(|e| e.median_ci_high)),
            r.triangles.map(|v| v.to_string()).unwrap_or_default(),
            r.vertices.map(|v| v.to_string()).unwrap_or_default(),
            r.error.map(|v| format!("{v:.6}")).unwrap_or_default(),
            r.accuracy
                .as_ref()
                .map(|a| format!("{:.4}", a.mae))
                .unwrap_or_default(),
            r.accuracy
                .as_ref()
                .map(|a| format!("{:.2}", a.psnr))
                .unwrap_or_default(),
            r.accuracy
                .as_ref()
                .map(|a| a.max_channel.to_string())
                .unwrap_or_default(),
            r.accuracy
                .as_ref()
                .map(|a| format!("{:.5}", a.differing_share))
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
            counters.join(" "),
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
        ])?;
    }
    w.flush()
}

/// The scaling points of the rows (ok scaling rows with a count and a time).
pub fn scaling_points(rows: &[Row]) -> Vec<ScalingPoint> {
    rows.iter()
        .filter(|r| r.label.suite == crate::measure::Suite::Scaling && r.is_ok())
        .filter_map(|r| {
            Some(ScalingPoint {
                plugin: r.label.plugin.clone(),
                primitive: r.label.primitive.clone()?,
                n: r.label.primitives?,
                triangles: r.triangles?,
                median_ms: r.tessellate.as_ref()?.median / 1e6,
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
    let mut w = csv::Writer::from_path(run_dir.join("tessellation.csv"))?;
    w.write_record([
        "job",
        "plugin",
        "scene",
        "knobs",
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
    ])?;
    for r in tess
        .iter()
        .filter(|r| r.label.suite == crate::measure::Suite::Tessellate)
    {
        let knobs: Vec<String> = r
            .label
            .knobs
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        let mut rec = vec![
            r.label.job.0.to_string(),
            r.label.plugin.clone(),
            r.label.scene.clone(),
            knobs.join(" "),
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
        w.write_record(rec)?;
    }
    w.flush()?;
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
    for r in tess
        .iter()
        .filter(|r| r.label.suite == crate::measure::Suite::Scaling)
    {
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
        "error",
    ])?;
    for r in tess
        .iter()
        .filter(|r| r.label.suite == crate::measure::Suite::Tolerance)
    {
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
    let mut w = csv::Writer::from_path(run_dir.join("fits.csv"))?;
    w.write_record([
        "plugin",
        "primitive",
        "series",
        "x",
        "points",
        "slope_us",
        "slope_ci_us",
        "intercept_ms",
        "intercept_ci_ms",
        "r2",
    ])?;
    for f in scaling_fits(&scaling_points(rows)) {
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
        ])?;
    }
    w.flush()
}
