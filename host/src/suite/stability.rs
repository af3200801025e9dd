//! Numerical stability: verdicts on the hard cases, and metamorphic checks (the same scene
//! translated far away or scaled, with the view following, must render the same).

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Duration;

use anyhow::{Context, Result};
use clap::Args;
use vgpu_plugin_api::InitOptions;

use crate::load::discover;
use crate::report::create_run_dir;
use crate::run::plan::{self, PlanOptions};
use crate::run::protocol::SampleCounts;
use crate::run::runner::RunOptions;
use crate::scene::SceneOptions;
use crate::suite::options::*;
use crate::suite::{finish_run_info, run_tool_jobs_on, tool_run_info};

use crate::analyze::image::ImageDiff;
use crate::measure::Row;

/// A render is `stable` when at most this share of its pixels differ visibly from the
/// reference ([`ImageDiff::large`](crate::analyze::image::ImageDiff::large): a channel off by
/// more than a quarter of full scale, still so at half resolution, and not matched by a pixel
/// one step away). Anti-aliasing differences at edges and hairlines, which every renderer has
/// against a supersampled reference, stay under it; a missing, extra or wrongly filled shape
/// does not. The mean error and the share of pixels off by more than 1 are reported beside
/// the verdict but do not decide it: on a scene of thin lines they measure anti-aliasing.
pub const STABLE_PIXELS: f64 = 0.01;
/// A metamorphic variant passes when its mean error against the untransformed rendering is at
/// most this share ...
pub const META_MAE: f64 = 0.01;
/// ... and at most this share of pixels differ by more than 1.
pub const META_PIXELS: f64 = 0.05;

/// Translations tried: 10^1 .. 10^8 user units.
pub const TRANSLATIONS: [i32; 8] = [1, 2, 3, 4, 5, 6, 7, 8];
/// Scales tried: 10^-6 .. 10^6 (10^0 is the base).
pub const SCALES: [i32; 12] = [-6, -5, -4, -3, -2, -1, 1, 2, 3, 4, 5, 6];

/// The content every metamorphic variant draws, in a 100 x 100 user space.
const CONTENT: &str = r##"<path d="M50 5 L79 95 L2 39 L98 39 L21 95 Z" fill="#2a7" fill-rule="evenodd"/>
<circle cx="30" cy="30" r="18" fill="#c30" fill-opacity="0.8"/>
<path d="M10 80 C30 50 70 110 90 70" fill="none" stroke="#125" stroke-width="3"/>"##;

fn wrap(view: String, transform: String) -> String {
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"100\" height=\"100\" viewBox=\"{view}\">\n<g transform=\"{transform}\">\n{CONTENT}\n</g>\n</svg>\n"
    )
}

/// The metamorphic scenes: (name, svg text). The first is the base.
pub fn metamorphic_scenes() -> Vec<(String, String)> {
    let mut out = vec![(
        "base".to_string(),
        wrap("0 0 100 100".into(), "translate(0 0)".into()),
    )];
    for k in TRANSLATIONS {
        let d = 10f64.powi(k);
        out.push((
            format!("translate-1e{k}"),
            wrap(format!("{d} {d} 100 100"), format!("translate({d} {d})")),
        ));
    }
    for k in SCALES {
        let s = 10f64.powi(k);
        let v = 100.0 * s;
        out.push((
            format!("scale-1e{k}"),
            wrap(format!("0 0 {v} {v}"), format!("scale({s})")),
        ));
    }
    out
}

/// A verdict on one (plugin, case).
pub fn render_verdict(row: &Row) -> String {
    if row.status_kind == crate::measure::StatusKind::Unsupported {
        return row.status.clone();
    }
    if !row.is_ok() {
        return format!("failed ({})", row.status);
    }
    match &row.accuracy {
        Some(a) if a.large_share() <= STABLE_PIXELS => "stable".into(),
        Some(a) => format!(
            "inaccurate (mean error {:.2}%, {:.1}% of pixels visibly off, {:.1}% off by more than 1)",
            a.mae_fraction() * 100.0,
            a.large_share() * 100.0,
            a.differing_share * 100.0
        ),
        None => "stable (no reference)".into(),
    }
}

/// A verdict on one (tessellator, case).
pub fn tess_verdict(row: &Row) -> String {
    if row.status_kind == crate::measure::StatusKind::Unsupported {
        return row.status.clone();
    }
    if !row.is_ok() {
        return format!("failed ({})", row.status);
    }
    if let Some(skipped) = &row.analysis {
        return skipped.clone();
    }
    match &row.area {
        Some(a) if a.violations == 0 => "stable".into(),
        Some(a) => format!(
            "inaccurate ({} of {} fills off in area by up to {:.4} (exact {:.4}, bound {:.2e}))",
            a.violations, a.fills, a.worst_diff, a.worst_exact, a.worst_bound
        ),
        None => "stable (no fills)".into(),
    }
}

/// Whether a metamorphic variant matches the base.
pub fn meta_pass(d: &ImageDiff) -> bool {
    d.mae_fraction() <= META_MAE && d.differing_share <= META_PIXELS
}

/// "holds up to X" / "breaks at X (mean error E%)" for a sequence of (label, diff) in the
/// order tried; `None` diffs are failed renders.
pub fn breakdown(steps: &[(String, Option<ImageDiff>)]) -> String {
    let mut last_ok: Option<&str> = None;
    for (label, d) in steps {
        match d {
            Some(d) if meta_pass(d) => last_ok = Some(label),
            Some(d) => {
                return format!(
                    "breaks at {label} (mean error {:.2}%, {:.1}% of pixels off){}",
                    d.mae_fraction() * 100.0,
                    d.differing_share * 100.0,
                    last_ok
                        .map(|l| format!("; holds up to {l}"))
                        .unwrap_or_default()
                )
            }
            None => {
                return format!(
                    "breaks at {label} (render failed){}",
                    last_ok
                        .map(|l| format!("; holds up to {l}"))
                        .unwrap_or_default()
                )
            }
        }
    }
    match last_ok {
        Some(l) => format!("holds up to {l}"),
        None => "nothing tried".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metamorphic_scenes_follow_the_view() {
        let scenes = metamorphic_scenes();
        assert_eq!(scenes.len(), 1 + TRANSLATIONS.len() + SCALES.len());
        let t = &scenes.iter().find(|s| s.0 == "translate-1e3").unwrap().1;
        assert!(t.contains("viewBox=\"1000 1000 100 100\"") && t.contains("translate(1000 1000)"));
    }
}

/// `host stability`.
#[derive(Debug, Args)]
pub struct StabilityArgs {
    /// Renderer or tessellator, by name or path (repeatable). Default: every plugin found.
    #[arg(short, long = "plugin", value_name = "NAME")]
    pub plugins: Vec<String>,
    /// The hard cases. Default: the built-in assets/hard.
    #[arg(long)]
    pub assets: Option<PathBuf>,
    /// Longest output side in pixels.
    #[arg(long, default_value_t = 128, value_parser = parse_size)]
    pub size: u32,
    /// Time limit of one job in seconds.
    #[arg(long, default_value_t = 20, value_parser = parse_seconds)]
    pub timeout: u64,
    /// Folder the results folder is created in.
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
    /// Name the run folder (`<out>/NAME` instead of a timestamp; refused if it exists).
    #[arg(long, value_name = "NAME", value_parser = crate::report::parse_run_name)]
    pub name: Option<String>,
    /// Jobs at once, one worker each (verdicts and images, nothing timed). Default: the
    /// core count.
    #[arg(long, default_value_t = default_jobs())]
    pub jobs: std::num::NonZeroUsize,
    /// Run one shard of the plan, `K/N`, `hash:K/N` (default) or `count:K/N`; `host merge`
    /// puts the shards together (a renderer's metamorphic scenes stay in one shard).
    #[arg(long, value_name = "K/N", value_parser = crate::suite::partition::parse_partition)]
    pub partition: Option<crate::suite::partition::Partition>,
    /// This machine's name in `run.json` and in merges. Default: the host name.
    #[arg(long, value_name = "NAME")]
    pub machine: Option<String>,
}

/// Runs `host stability`: the hard cases and their metamorphic variants on each plugin, with
/// verdicts.
pub fn run(plugin_args: &PluginArgs, args: &StabilityArgs) -> Result<()> {
    use crate::suite::stability as st;
    let reg = plugin_args.registry(&args.plugins);
    let plugins = reg.select_any(&args.plugins)?;
    let hard = match &args.assets {
        Some(p) => p.clone(),
        None => discover::workspace_root()
            .map(|r| r.join("assets/hard"))
            .filter(|p| p.is_dir())
            .context("assets/hard not found; pass --assets")?,
    };
    let (run_id, run_dir) = create_run_dir(&args.out, args.name.as_deref())?;
    let meta_dir = run_dir.join("generated/metamorphic");
    std::fs::create_dir_all(&meta_dir)?;
    let mut files = plan::scene_files(std::slice::from_ref(&hard));
    let cases = files.len();
    let meta = st::metamorphic_scenes();
    for (name, text) in &meta {
        let path = meta_dir.join(format!("{name}.svg"));
        std::fs::write(&path, text)?;
        files.push((format!("metamorphic/{name}.svg"), path));
    }
    let scene_options = SceneOptions {
        system_fonts: true,
        ..SceneOptions::default()
    };
    let scenes = plan::load_scenes(&files, &scene_options);
    let samples = SampleCounts {
        dry: 1,
        warmup: 1,
        wet: 3,
        readback: 1,
        budget_ms: 0,
        target_ci: 0.0,
    };
    let mut jobs: Vec<plan::Job> = Vec::new();
    let case_idx: Vec<usize> = (0..cases).collect();
    for (pi, p) in plugins.iter().enumerate() {
        if p.renderer.is_some() {
            for mut job in plan::plan_render(
                std::slice::from_ref(p),
                &scenes,
                &PlanOptions {
                    size: args.size,
                    knobs: vec![],
                },
            )? {
                job.plugin = pi;
                job.samples = Some(samples);
                jobs.push(job);
            }
        }
        if p.tessellator.is_some() {
            let suite = plan::TessSuite {
                suite: crate::measure::Suite::Stability,
                scenes: &case_idx,
                settings: &[],
                measure_error: true,
            };
            jobs.extend(plan::plan_tessellation(
                &[(pi, p)],
                &scenes,
                &suite,
                &[],
                0,
            )?);
        }
    }
    for (i, job) in jobs.iter_mut().enumerate() {
        job.label.job = crate::run::protocol::JobId(i as u64);
        if job.label.suite == crate::measure::Suite::Render {
            job.label.suite = crate::measure::Suite::Stability;
        }
    }
    // The plan: the cases by name and content, not where they lie.
    let (jobs, plan_file, record) = crate::suite::partition::shard_plan(
        serde_json::json!({ "suite": "stability", "size": args.size }),
        &plugins,
        &scenes,
        jobs,
        args.partition,
    )?;
    let mut info = tool_run_info(
        run_id,
        serde_json::json!({ "assets": hard, "size": args.size }),
        &plugins,
        &[],
    );
    info.plan = Some(record);
    if let Some(name) = &args.machine {
        info.machine.name = name.clone();
    }
    info.write(&run_dir)?;
    std::fs::write(
        run_dir.join("plan.json"),
        serde_json::to_string_pretty(&plan_file)?,
    )?;
    let options = RunOptions {
        timeout: Duration::from_secs(args.timeout.max(1)),
        init: InitOptions {
            system_fonts: true,
            ..Default::default()
        },
        save_images: true,
        accuracy: true,
        sandbox: crate::run::plan::sandbox_for(&scenes, &scene_options),
        scene_options,
        tess_samples: 3,
        tess_budget_ms: 200,
        memory_limit: MemoryLimit::Fraction(0.5).bytes(info.machine.memory_bytes),
        // Nothing is timed: images only.
        timed: false,
        ..RunOptions::new(run_dir.clone(), samples)
    };
    let rows = run_tool_jobs_on(&plugins, &scenes, &jobs, options, args.jobs.get())?;
    let names: Vec<String> = plugins
        .iter()
        .flat_map(|p| {
            [
                p.renderer.as_ref().map(|r| r.name.to_string()),
                p.tessellator.as_ref().map(|t| t.name.to_string()),
            ]
        })
        .flatten()
        .collect();
    let info = finish_run_info(info, &run_dir)?;
    let report = analyze(&run_dir, &info, &rows, &names)?;
    crate::outln!(
        "results: {} (report: {})",
        run_dir.display(),
        report.display()
    );
    Ok(())
}

/// A stability run's verdicts, metamorphic breakdown, `stability.csv`, grid and report, from
/// its rows and images (`host stability`, and `host merge` of its shards); `names` are the
/// plugins, in column order. Returns the report's path.
pub(crate) fn analyze(
    run_dir: &std::path::Path,
    info: &crate::report::RunInfo,
    rows: &[Row],
    names: &[String],
) -> Result<PathBuf> {
    use crate::suite::stability as st;
    // Verdicts on the hard cases.
    let mut w = csv::Writer::from_path(run_dir.join("stability.csv"))?;
    w.write_record([
        "plugin",
        "role",
        "case",
        "status",
        "verdict",
        "mean_error_pct",
        "differing_pct",
        "area_violations",
        "area_worst_diff_svg_units2",
        "nan_or_bad_output",
    ])?;
    let mut table: BTreeMap<String, BTreeMap<String, String>> = BTreeMap::new();
    for r in rows
        .iter()
        .filter(|r| !r.label.scene.starts_with("metamorphic/"))
    {
        // Render jobs have an output size; tessellation jobs do not.
        let (role, verdict) = if r.label.width > 0 {
            ("renderer", st::render_verdict(r))
        } else {
            ("tessellator", st::tess_verdict(r))
        };
        w.write_record([
            r.label.plugin.clone(),
            role.to_string(),
            r.label.scene.clone(),
            r.status.clone(),
            verdict.clone(),
            r.accuracy
                .as_ref()
                .map(|a| format!("{:.5}", a.mae_fraction() * 100.0))
                .unwrap_or_default(),
            r.accuracy
                .as_ref()
                .map(|a| format!("{:.4}", a.differing_share * 100.0))
                .unwrap_or_default(),
            r.area
                .as_ref()
                .map(|a| a.violations.to_string())
                .unwrap_or_default(),
            r.area
                .as_ref()
                .map(|a| format!("{:.6}", a.worst_diff))
                .unwrap_or_default(),
            (r.status_kind == crate::measure::StatusKind::InvalidOutput).to_string(),
        ])?;
        table
            .entry(r.label.scene.clone())
            .or_default()
            .insert(r.label.plugin.clone(), verdict);
    }
    // Metamorphic checks: each variant against the same plugin's base rendering.
    let mut breakdowns = Vec::new();
    let mut offsets: Vec<crate::report::suitecharts::MetamorphicSeries> = Vec::new();
    // Renderers whose metamorphic scenes ran here (a shard may hold another's).
    let metamorphic: Vec<String> = names
        .iter()
        .filter(|n| {
            rows.iter().any(|r| {
                &r.label.plugin == *n
                    && r.label.width > 0
                    && r.label.scene.starts_with("metamorphic/")
            })
        })
        .cloned()
        .collect();
    for name in metamorphic {
        let image = |scene: &str| -> Option<crate::analyze::image::Rgba> {
            let r = rows
                .iter()
                .find(|r| r.label.plugin == name && r.label.scene == scene && r.is_ok())?;
            crate::imagefile::read(&run_dir.join(r.image.as_ref()?)).ok()
        };
        let Some(base) = image("metamorphic/base.svg") else {
            breakdowns.push(format!("{name}: the base scene did not render"));
            continue;
        };
        let steps = |labels: Vec<(String, String)>| -> Vec<(String, Option<crate::analyze::image::ImageDiff>)> {
            labels
                .into_iter()
                .map(|(label, scene)| {
                    let d = image(&scene).and_then(|img| crate::analyze::image::compare(&base, &img, 1).ok());
                    (label, d)
                })
                .collect()
        };
        let translate = steps(
            st::TRANSLATIONS
                .iter()
                .map(|k| {
                    (
                        format!("d = 1e{k}"),
                        format!("metamorphic/translate-1e{k}.svg"),
                    )
                })
                .collect(),
        );
        let up = steps(
            st::SCALES
                .iter()
                .filter(|k| **k > 0)
                .map(|k| {
                    (
                        format!("scale 1e{k}"),
                        format!("metamorphic/scale-1e{k}.svg"),
                    )
                })
                .collect(),
        );
        let down = steps(
            st::SCALES
                .iter()
                .rev()
                .filter(|k| **k < 0)
                .map(|k| {
                    (
                        format!("scale 1e{k}"),
                        format!("metamorphic/scale-1e{k}.svg"),
                    )
                })
                .collect(),
        );
        // The plot's steps: powers of ten in the order the steps were taken.
        let pct = |d: &Option<crate::analyze::image::ImageDiff>| {
            d.as_ref().map(|d| d.mae_fraction() * 100.0)
        };
        offsets.push(crate::report::suitecharts::MetamorphicSeries {
            plugin: name.clone(),
            kind: "translate",
            steps: st::TRANSLATIONS
                .iter()
                .zip(&translate)
                .map(|(k, (_, d))| (*k, pct(d)))
                .collect(),
        });
        let scales_down = st::SCALES.iter().rev().filter(|k| **k < 0);
        let scales_up = st::SCALES.iter().filter(|k| **k > 0);
        let mut scale: Vec<(i32, Option<f64>)> = scales_down
            .zip(&down)
            .chain(scales_up.zip(&up))
            .map(|(k, (_, d))| (*k, pct(d)))
            .collect();
        scale.sort_by_key(|p| p.0);
        offsets.push(crate::report::suitecharts::MetamorphicSeries {
            plugin: name.clone(),
            kind: "scale",
            steps: scale,
        });
        for (kind, s) in [
            ("translate", &translate),
            ("scale up", &up),
            ("scale down", &down),
        ] {
            for (label, d) in s.iter() {
                w.write_record([
                    name.clone(),
                    "renderer".into(),
                    format!("metamorphic {label}"),
                    if d.is_some() {
                        "ok".into()
                    } else {
                        "failed".into()
                    },
                    match d {
                        Some(d) if st::meta_pass(d) => "same".into(),
                        Some(_) => "differs".into(),
                        None => "failed".into(),
                    },
                    d.as_ref()
                        .map(|d| format!("{:.5}", d.mae_fraction() * 100.0))
                        .unwrap_or_default(),
                    d.as_ref()
                        .map(|d| format!("{:.4}", d.differing_share * 100.0))
                        .unwrap_or_default(),
                    String::new(),
                    String::new(),
                    String::new(),
                ])?;
            }
            breakdowns.push(format!("{name}: {kind}: {}", st::breakdown(s)));
        }
    }
    w.flush()?;
    let mut t = crate::report::terminal::new_table();
    let mut header = vec!["case".to_string()];
    header.extend(names.iter().cloned());
    t.set_header(header);
    for (case, verdicts) in &table {
        let mut row = vec![case.clone()];
        row.extend(names.iter().map(|n| {
            let v = verdicts.get(n).cloned().unwrap_or_else(|| "-".into());
            if v.chars().count() > 48 {
                v.chars().take(45).collect::<String>() + "..."
            } else {
                v
            }
        }));
        t.add_row(row);
    }
    crate::outln!("{t}");
    for b in &breakdowns {
        crate::outln!("{b}");
    }
    let rule = format!(
        "stable: at most {}% of pixels visibly off the reference (a channel off by more than {} of 255, at full and half resolution, unmatched one pixel away); tessellations conserve each fill's exact area within perimeter x (tolerance + 4 ulps); metamorphic: within {}% and {}% of the untransformed rendering",
        st::STABLE_PIXELS * 100.0,
        crate::analyze::image::LARGE_DIFF,
        st::META_MAE * 100.0,
        st::META_PIXELS * 100.0
    );
    crate::outln!("{rule}");
    std::fs::create_dir_all(run_dir.join("plots"))?;
    crate::report::suitecharts::metamorphic_chart(
        &run_dir.join("plots/metamorphic.svg"),
        &offsets,
        st::META_MAE * 100.0,
    )
    .map_err(|e| anyhow::anyhow!("plot: {e}"))?;
    crate::report::suitecharts::stability_grid(&run_dir.join("plots/stability.svg"), &table, names)
        .map_err(|e| anyhow::anyhow!("plot: {e}"))?;
    crate::report::html::Page::new(info, &format!("vgpu-bench stability {}", info.run_id))
        .heading("Verdicts per case")
        .table(&t)
        .text(&rule)
        .plots(run_dir)
        .heading("Metamorphic breakdown")
        .lines(&breakdowns)
        .lines(&crate::report::terminal::status_counts(rows))
        .write(run_dir)
        .map_err(Into::into)
}
