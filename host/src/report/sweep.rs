//! The sweep's accuracy-cost points: one per setting and scene, the Pareto front, settings
//! that render identical frames, and `accuracy_cost.csv` with its plot.

use crate::measure::Row;
use std::collections::BTreeMap;
use std::path::Path;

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
    /// scene both rendered, at the same speed (`msaa=2` renders as `msaa=4` on this adapter):
    /// one point.
    pub same_as: Option<String>,
    /// Another setting of the same knob with identical frames but its own speed (a speed
    /// knob such as `threads`): its own point, and a note.
    pub same_frames_as: Option<String>,
}

/// Wet-time ratio within which two settings with identical frames are one setting.
const SAME_SPEED: f64 = 1.10;

/// Aggregates the sweep rows per (renderer, setting) and marks each renderer's Pareto front.
pub fn sweep_points(rows: &[Row]) -> Vec<SweepPoint> {
    let mut groups: BTreeMap<(String, String), Vec<&Row>> = BTreeMap::new();
    for r in rows
        .iter()
        .filter(|r| r.label.suite == crate::measure::Suite::Sweep)
    {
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
    for r in rows
        .iter()
        .filter(|r| r.label.suite == crate::measure::Suite::Sweep)
    {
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
                    same_frames_as: None,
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
                same_frames_as: None,
            }
        })
        .collect();
    // Settings of one knob that render byte-identical frames on every scene: one point.
    let frames = |plugin: &str, setting: &str| -> BTreeMap<String, String> {
        rows.iter()
            .filter(|r| {
                r.label.suite == crate::measure::Suite::Sweep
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
                let ratio = out[i].wet_ms / out[j].wet_ms;
                let same_speed =
                    ratio.is_finite() && (1.0 / SAME_SPEED..=SAME_SPEED).contains(&ratio);
                if same_speed {
                    out[i].same_as = Some(out[j].setting.clone());
                    break;
                }
                if out[i].same_frames_as.is_none() {
                    out[i].same_frames_as = Some(out[j].setting.clone());
                }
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

/// One line per sweep setting that renders exactly as another of the same knob: at the same
/// speed it is that setting (one point); at its own speed it only draws the same frames.
pub fn identical_settings(points: &[SweepPoint]) -> Vec<String> {
    points
        .iter()
        .filter_map(|p| match (&p.same_as, &p.same_frames_as) {
            (Some(other), _) => Some(format!(
                "sweep: {} {} renders as {other} on this adapter (identical frames on {} scenes, the same speed): one point",
                p.plugin, p.setting, p.scenes
            )),
            (None, Some(other)) => Some(format!(
                "sweep: {} {} draws the same frames as {other} ({} scenes) at its own speed: its own point",
                p.plugin, p.setting, p.scenes
            )),
            _ => None,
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
        "mean_error_pct",
        "differing_pct",
    ])?;
    for r in rows
        .iter()
        .filter(|r| r.label.suite == crate::measure::Suite::Sweep)
    {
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
        ])?;
    }
    w.flush()?;
    // One line per setting: the means over the scenes it rendered.
    let mut w = csv::Writer::from_path(run_dir.join("accuracy_cost_summary.csv"))?;
    w.write_record([
        "plugin",
        "setting",
        "scenes",
        "not_run",
        "mean_wet_median_ms",
        "mean_dry_median_ms",
        "mean_error_pct",
        "differing_pct",
        "pareto",
        "same_as",
    ])?;
    let num = |v: f64, d: usize| {
        if v.is_finite() {
            format!("{v:.d$}")
        } else {
            String::new()
        }
    };
    for p in &points {
        w.write_record([
            p.plugin.clone(),
            p.setting.clone(),
            p.scenes.to_string(),
            p.failed.to_string(),
            num(p.wet_ms, 4),
            num(p.dry_ms, 4),
            num(p.error_pct, 5),
            num(p.differing_pct, 4),
            p.pareto.to_string(),
            p.same_as.clone().unwrap_or_default(),
        ])?;
    }
    w.flush()?;
    let mut series: BTreeMap<String, Vec<(f64, f64, bool, String)>> = BTreeMap::new();
    // A setting that renders as another is that other's point.
    for p in points
        .iter()
        .filter(|p| p.scenes > 0 && p.failed == 0 && p.same_as.is_none())
    {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analyze::{estimate, image::ImageDiff};
    use crate::measure::{JobLabel, Status};
    use crate::report::read_rows;

    fn row(setting: &str, scene: &str, ok: bool, wet_ms: f64, mae: f64) -> Row {
        let label = JobLabel {
            setting: Some(setting.into()),
            ..JobLabel::for_test(0, "gpu", scene, crate::measure::Suite::Sweep)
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
    fn identical_frames_are_one_point_only_at_the_same_speed() {
        let with = |setting: &str, wet_ms: f64, hash: &str| {
            let mut r = row(setting, "a.svg", true, wet_ms, 1.0);
            r.frame_hash = Some(hash.into());
            r
        };
        let rows = vec![
            with("msaa=2", 10.0, "h4"),
            with("msaa=4", 10.3, "h4"),
            with("threads=0", 10.0, "t"),
            with("threads=4", 4.0, "t"),
        ];
        let pts = sweep_points(&rows);
        let get = |s: &str| pts.iter().find(|p| p.setting == s).unwrap();
        // msaa=2 and msaa=4: the same frames at the same speed, one setting.
        let merged = [get("msaa=2"), get("msaa=4")];
        assert_eq!(merged.iter().filter(|p| p.same_as.is_some()).count(), 1);
        // threads: the same frames, faster: a speed knob keeps its own point.
        let t = [get("threads=0"), get("threads=4")];
        assert!(t.iter().all(|p| p.same_as.is_none()));
        assert_eq!(t.iter().filter(|p| p.same_frames_as.is_some()).count(), 1);
        let lines = identical_settings(&pts);
        assert!(lines
            .iter()
            .any(|l| l.contains("renders as") && l.contains("one point")));
        assert!(
            lines.iter().any(|l| l.contains("at its own speed")),
            "{lines:?}"
        );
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
