//! The CSV files of a run folder: `summary.csv`, the sweep's `accuracy_cost.csv`, the
//! tessellation suites' `tessellation.csv`, `scaling.csv`, `fits.csv` and `tolerance.csv`.

use crate::analyze::fit::{scaling_fits, ScalingPoint};
use crate::measure::Row;
use std::collections::BTreeMap;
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
            r.label.suite.clone(),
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

/// One aggregated sweep setting: means over the scenes it rendered.
#[derive(Clone, Debug)]
pub struct SweepPoint {
    /// Renderer.
    pub plugin: String,
    /// `knob=value`.
    pub setting: String,
    /// Scenes rendered.
    pub scenes: usize,
    /// Mean wet-frame median (ms).
    pub wet_ms: f64,
    /// Mean dry median (ms).
    pub dry_ms: f64,
    /// Mean of the mean absolute errors (% of full scale).
    pub error_pct: f64,
    /// Mean share of pixels differing by more than 1 (%).
    pub differing_pct: f64,
    /// On the renderer's Pareto front.
    pub pareto: bool,
    /// Scenes that did not render (unsupported settings and failures).
    pub failed: usize,
    /// Another setting of the same knob whose frames are identical to this one's on every
    /// scene both rendered (`msaa=2` renders as `msaa=4` on this adapter): one point.
    pub same_as: Option<String>,
}

/// Aggregates the sweep rows per (renderer, setting) and marks each renderer's Pareto front.
pub fn sweep_points(rows: &[Row]) -> Vec<SweepPoint> {
    let mut groups: BTreeMap<(String, String), Vec<&Row>> = BTreeMap::new();
    for r in rows.iter().filter(|r| r.label.suite == "sweep") {
        if let Some(s) = &r.label.setting {
            groups
                .entry((r.label.plugin.clone(), s.clone()))
                .or_default()
                .push(r);
        }
    }
    // Scenes a renderer cannot run at any setting (it lacks a feature they use) say nothing
    // about its settings: they are left out of the comparison.
    let mut runnable: BTreeMap<(String, String), bool> = BTreeMap::new();
    for r in rows.iter().filter(|r| r.label.suite == "sweep") {
        *runnable
            .entry((r.label.plugin.clone(), r.label.scene.clone()))
            .or_default() |= r.is_ok();
    }
    let mut out: Vec<SweepPoint> = groups
        .into_iter()
        .map(|((plugin, setting), rs)| {
            let rs: Vec<&Row> = rs
                .into_iter()
                .filter(|r| {
                    runnable
                        .get(&(r.label.plugin.clone(), r.label.scene.clone()))
                        .copied()
                        .unwrap_or(false)
                })
                .collect();
            let ok: Vec<&&Row> = rs
                .iter()
                .filter(|r| r.is_ok() && r.accuracy.is_some() && r.wet.is_some())
                .collect();
            let failed = rs.len() - ok.len();
            if ok.is_empty() {
                return SweepPoint {
                    plugin,
                    setting,
                    scenes: 0,
                    wet_ms: f64::NAN,
                    dry_ms: f64::NAN,
                    error_pct: f64::NAN,
                    differing_pct: f64::NAN,
                    pareto: false,
                    failed,
                    same_as: None,
                };
            }
            let n = ok.len() as f64;
            let mean = |f: &dyn Fn(&Row) -> f64| ok.iter().map(|r| f(r)).sum::<f64>() / n;
            SweepPoint {
                plugin,
                setting,
                scenes: ok.len(),
                wet_ms: mean(&|r| r.wet.as_ref().map(|e| e.median).unwrap_or(0.0) / 1e6),
                dry_ms: mean(&|r| r.dry.as_ref().map(|e| e.median).unwrap_or(0.0) / 1e6),
                error_pct: mean(&|r| {
                    r.accuracy
                        .as_ref()
                        .map(|a| a.mae_fraction() * 100.0)
                        .unwrap_or(0.0)
                }),
                differing_pct: mean(&|r| {
                    r.accuracy
                        .as_ref()
                        .map(|a| a.differing_share * 100.0)
                        .unwrap_or(0.0)
                }),
                pareto: false,
                failed,
                same_as: None,
            }
        })
        .collect();
    // Settings of one knob that render byte-identical frames on every scene: one point.
    let frames = |plugin: &str, setting: &str| -> BTreeMap<String, String> {
        rows.iter()
            .filter(|r| {
                r.label.suite == "sweep"
                    && r.label.plugin == plugin
                    && r.label.setting.as_deref() == Some(setting)
                    && r.is_ok()
            })
            .filter_map(|r| Some((r.label.scene.clone(), r.frame_hash.clone()?)))
            .collect()
    };
    for i in 0..out.len() {
        let knob = |s: &str| s.split_once('=').map(|p| p.0.to_string());
        for j in 0..i {
            if out[j].plugin != out[i].plugin
                || knob(&out[j].setting) != knob(&out[i].setting)
                || out[j].same_as.is_some()
            {
                continue;
            }
            let (a, b) = (
                frames(&out[i].plugin, &out[i].setting),
                frames(&out[j].plugin, &out[j].setting),
            );
            if !a.is_empty() && a == b {
                out[i].same_as = Some(out[j].setting.clone());
                break;
            }
        }
    }
    let plugins: Vec<String> = out.iter().map(|p| p.plugin.clone()).collect();
    for plugin in plugins {
        // Settings that skipped scenes are not comparable, so they stay off the front; a
        // setting that renders as another is that other's point.
        let idx: Vec<usize> = (0..out.len())
            .filter(|&i| {
                out[i].plugin == plugin
                    && out[i].scenes > 0
                    && out[i].failed == 0
                    && out[i].same_as.is_none()
            })
            .collect();
        let pts: Vec<(f64, f64)> = idx
            .iter()
            .map(|&i| (out[i].wet_ms, out[i].error_pct))
            .collect();
        for (k, on) in crate::analyze::pareto::pareto_front(&pts)
            .into_iter()
            .enumerate()
        {
            out[idx[k]].pareto = on;
        }
    }
    out
}

/// One line per sweep setting that renders exactly as another of the same knob.
pub fn identical_settings(points: &[SweepPoint]) -> Vec<String> {
    points
        .iter()
        .filter_map(|p| {
            p.same_as.as_ref().map(|other| {
                format!(
                    "sweep: {} {} renders as {other} on this adapter (identical frames on {} scenes): one point",
                    p.plugin, p.setting, p.scenes
                )
            })
        })
        .collect()
}

/// Writes `accuracy_cost.csv` (one line per sweep job, then one per aggregated setting) and
/// `plots/accuracy_cost.svg`.
pub fn write_sweep(run_dir: &Path, rows: &[Row]) -> std::io::Result<()> {
    let points = sweep_points(rows);
    if points.is_empty() {
        return Ok(());
    }
    let mut w = csv::Writer::from_path(run_dir.join("accuracy_cost.csv"))?;
    w.write_record([
        "plugin",
        "setting",
        "scene",
        "status",
        "wet_median_ms",
        "dry_median_ms",
        "error_mae_pct",
        "differing_pct",
        "pareto",
    ])?;
    for r in rows.iter().filter(|r| r.label.suite == "sweep") {
        w.write_record([
            r.label.plugin.clone(),
            r.label.setting.clone().unwrap_or_default(),
            r.label.scene.clone(),
            r.status.clone(),
            r.wet
                .as_ref()
                .map(|e| format!("{:.4}", e.median / 1e6))
                .unwrap_or_default(),
            r.dry
                .as_ref()
                .map(|e| format!("{:.4}", e.median / 1e6))
                .unwrap_or_default(),
            r.accuracy
                .as_ref()
                .map(|a| format!("{:.5}", a.mae_fraction() * 100.0))
                .unwrap_or_default(),
            r.accuracy
                .as_ref()
                .map(|a| format!("{:.4}", a.differing_share * 100.0))
                .unwrap_or_default(),
            String::new(),
        ])?;
    }
    for p in &points {
        w.write_record([
            p.plugin.clone(),
            p.setting.clone(),
            "all".into(),
            format!("{} scenes, {} not run", p.scenes, p.failed),
            format!("{:.4}", p.wet_ms),
            format!("{:.4}", p.dry_ms),
            format!("{:.5}", p.error_pct),
            format!("{:.4}", p.differing_pct),
            p.pareto.to_string(),
        ])?;
    }
    w.flush()?;
    let mut series: BTreeMap<String, Vec<(f64, f64, bool, String)>> = BTreeMap::new();
    for p in points.iter().filter(|p| p.scenes > 0 && p.failed == 0) {
        series.entry(p.plugin.clone()).or_default().push((
            p.wet_ms,
            p.error_pct,
            p.pareto,
            p.setting.clone(),
        ));
    }
    for pts in series.values_mut() {
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    let series: Vec<_> = series.into_iter().collect();
    std::fs::create_dir_all(run_dir.join("plots"))?;
    crate::report::plot::accuracy_cost_chart(&run_dir.join("plots/accuracy_cost.svg"), &series)
        .map_err(std::io::Error::other)
}

/// The scaling points of the rows (ok scaling rows with a count and a time).
pub fn scaling_points(rows: &[Row]) -> Vec<ScalingPoint> {
    rows.iter()
        .filter(|r| r.label.suite == "scaling" && r.is_ok())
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
    let tess: Vec<&Row> = rows.iter().filter(|r| r.label.suite != "render").collect();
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
    for r in tess.iter().filter(|r| r.label.suite == "tessellate") {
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
    for r in tess.iter().filter(|r| r.label.suite == "scaling") {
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
    for r in tess.iter().filter(|r| r.label.suite == "tolerance") {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analyze::{estimate, image::ImageDiff};
    use crate::measure::{JobLabel, Status};
    use crate::report::read_rows;
    use crate::run::protocol::JobId;

    fn row(setting: &str, scene: &str, ok: bool, wet_ms: f64, mae: f64) -> Row {
        let label = JobLabel {
            job: JobId(0),
            plugin: "gpu".into(),
            plugin_version: "1".into(),
            plugin_path: Default::default(),
            scene: scene.into(),
            scene_path: Default::default(),
            knobs: Default::default(),
            width: 8,
            height: 8,
            suite: "sweep".into(),
            primitive: None,
            primitives: None,
            setting: Some(setting.into()),
        };
        let status = if ok {
            Status::Ok
        } else {
            Status::Unsupported(vec!["mask".into()])
        };
        let mut r = Row::failed(label, &status, None);
        if ok {
            r.wet = estimate(&[wet_ms * 1e6]);
            r.accuracy = Some(ImageDiff {
                pixels: 64,
                mae,
                psnr: 40.0,
                max_channel: 3,
                differing: 1,
                differing_share: 1.0 / 64.0,
                threshold: 1,
                large: 0,
            });
        }
        r
    }

    #[test]
    fn regression_a_perfect_image_row_reads_back_and_the_file_is_kept() {
        // A frame identical to its reference has an infinite PSNR, written as JSON `null`; it
        // used to fail to parse, and `read_rows` then cut that row and every later one off
        // the file.
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("measurements.jsonl");
        let mut perfect = row("a", "perfect.svg", true, 1.0, 0.0);
        perfect.accuracy.as_mut().unwrap().psnr = f64::INFINITY;
        let later = row("a", "later.svg", true, 2.0, 1.0);
        let text = format!(
            "{}\n{}\n",
            serde_json::to_string(&perfect).unwrap(),
            serde_json::to_string(&later).unwrap()
        );
        std::fs::write(&path, format!("{text}{{\"torn")).unwrap();
        let rows = read_rows(&path).unwrap();
        assert_eq!(rows.len(), 2);
        assert!(rows[0].accuracy.as_ref().unwrap().psnr.is_infinite());
        // Only the torn tail is cut.
        assert_eq!(std::fs::read_to_string(&path).unwrap(), text);
        // A complete line that is not a row is an error, and nothing is cut.
        let bad = format!("{text}not a row\n");
        std::fs::write(&path, &bad).unwrap();
        let e = read_rows(&path).unwrap_err();
        assert!(e.to_string().contains("line 3"), "{e}");
        assert_eq!(std::fs::read_to_string(&path).unwrap(), bad);
    }

    #[test]
    fn regression_sweep_front_ignores_scenes_no_setting_can_run() {
        // `masked.svg` needs a feature the renderer lacks at every setting; it used to keep
        // every setting off the Pareto front.
        let rows = vec![
            row("msaa=1", "a.svg", true, 1.0, 2.0),
            row("msaa=1", "masked.svg", false, 0.0, 0.0),
            row("msaa=4", "a.svg", true, 2.0, 1.0),
            row("msaa=4", "masked.svg", false, 0.0, 0.0),
            row("msaa=8", "a.svg", false, 0.0, 0.0),
            row("msaa=8", "masked.svg", false, 0.0, 0.0),
        ];
        let pts = sweep_points(&rows);
        let get = |s: &str| pts.iter().find(|p| p.setting == s).unwrap();
        assert!(get("msaa=1").pareto && get("msaa=4").pareto);
        assert_eq!(get("msaa=1").failed, 0);
        assert_eq!((get("msaa=8").failed, get("msaa=8").pareto), (1, false));
    }
}
