//! What each effect costs: pairs of generated scenes, identical but for one effect, rendered
//! in alternating rounds; the wet-frame ratio per round, and its 95% CI over rounds. Includes
//! the check that an unused definition (a `<filter>` or `<mask>` nobody references) costs
//! nothing.

use std::path::PathBuf;
use std::time::Duration;

use anyhow::{bail, Result};
use clap::Args;
use vgpu_plugin_api::InitOptions;

use crate::report::create_run_dir;
use crate::run::plan::{self, PlanOptions};
use crate::run::protocol::SampleCounts;
use crate::run::runner::RunOptions;
use crate::scene::SceneOptions;
use crate::suite::options::*;
use crate::suite::{finish_run_info, run_tool_jobs, tool_run_info};

use std::fmt::Write;

use crate::analyze::fit::t975;
use crate::analyze::SplitMix64;

/// One effect and the two scenes that isolate it.
#[derive(Clone, Debug)]
pub struct EffectPair {
    /// Effect name (`group-opacity`, `blur`, ...).
    pub name: &'static str,
    /// What the variant adds.
    pub what: &'static str,
    /// The scene without the effect.
    pub base: String,
    /// The same scene with it.
    pub variant: String,
}

/// `n` random closed curve paths; `paint` is the fill attribute value, `stroke` extra
/// attributes for each path.
fn shapes(n: usize, seed: u64, paint: &str, attrs: &str) -> String {
    let mut rng = SplitMix64::new(seed);
    let mut u = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    let mut s = String::new();
    for _ in 0..n {
        let (cx, cy, r) = (20.0 + u() * 472.0, 20.0 + u() * 472.0, 10.0 + u() * 20.0);
        let p = |a: f64, k: f64| format!("{:.2} {:.2}", cx + k * r * a.cos(), cy + k * r * a.sin());
        let t = std::f64::consts::TAU;
        let _ = writeln!(
            s,
            r#"<path d="M{} C{} {} {} C{} {} {} Z" fill="{paint}" {attrs}/>"#,
            p(0.0, 1.0),
            p(t * 0.15, 1.5),
            p(t * 0.35, 1.5),
            p(t * 0.5, 1.0),
            p(t * 0.65, 0.6),
            p(t * 0.85, 0.6),
            p(0.0, 1.0)
        );
    }
    s
}

fn svg(defs: &str, body: &str) -> String {
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"512\" height=\"512\" viewBox=\"0 0 512 512\">\n<defs>{defs}</defs>\n{body}</svg>\n"
    )
}

/// The effect pairs, `n` shapes each.
pub fn pairs(n: usize) -> Vec<EffectPair> {
    let solid = shapes(n, 7, "#2a7", "");
    let plain = svg("", &solid);
    let grad_defs = r##"<linearGradient id="g" x1="0" y1="0" x2="1" y2="1"><stop offset="0" stop-color="#2a7"/><stop offset="1" stop-color="#15c"/></linearGradient>"##;
    let blur = r#"<filter id="f"><feGaussianBlur stdDeviation="3"/></filter>"#;
    let mask = r#"<linearGradient id="mg"><stop offset="0" stop-color="white"/><stop offset="1" stop-color="black"/></linearGradient><mask id="m"><rect width="512" height="512" fill="url(#mg)"/></mask>"#;
    let clip = r#"<clipPath id="c"><circle cx="256" cy="256" r="200"/></clipPath>"#;
    let stroked = shapes(n, 7, "none", r##"stroke="#333" stroke-width="2""##);
    let dashed = shapes(
        n,
        7,
        "none",
        r##"stroke="#333" stroke-width="2" stroke-dasharray="6 3""##,
    );
    vec![
        EffectPair {
            name: "group-opacity",
            what: "everything in <g opacity=0.5>",
            base: plain.clone(),
            variant: svg("", &format!("<g opacity=\"0.5\">{solid}</g>")),
        },
        EffectPair {
            name: "blur",
            what: "everything under feGaussianBlur(3)",
            base: plain.clone(),
            variant: svg(blur, &format!("<g filter=\"url(#f)\">{solid}</g>")),
        },
        EffectPair {
            name: "mask",
            what: "everything under a gradient luminance mask",
            base: plain.clone(),
            variant: svg(mask, &format!("<g mask=\"url(#m)\">{solid}</g>")),
        },
        EffectPair {
            name: "clip-path",
            what: "everything clipped by a circle",
            base: plain.clone(),
            variant: svg(clip, &format!("<g clip-path=\"url(#c)\">{solid}</g>")),
        },
        EffectPair {
            name: "gradient",
            what: "linear gradient fills instead of solid",
            base: plain.clone(),
            variant: svg(grad_defs, &shapes(n, 7, "url(#g)", "")),
        },
        EffectPair {
            name: "dash",
            what: "dashed strokes instead of plain strokes",
            base: svg("", &stroked),
            variant: svg("", &dashed),
        },
        EffectPair {
            name: "unused-filter",
            what: "an unreferenced <filter> in <defs>",
            base: plain.clone(),
            variant: svg(blur, &solid),
        },
        EffectPair {
            name: "unused-mask",
            what: "an unreferenced <mask> in <defs>",
            base: plain,
            variant: svg(mask, &solid),
        },
    ]
}

/// Mean of per-round ratios with its 95% CI half-width (Student's t over rounds).
pub fn ratio_ci(ratios: &[f64]) -> Option<(f64, f64)> {
    if ratios.is_empty() {
        return None;
    }
    let n = ratios.len() as f64;
    let mean = ratios.iter().sum::<f64>() / n;
    if ratios.len() < 2 {
        return Some((mean, f64::INFINITY));
    }
    let var = ratios.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / (n - 1.0);
    Some((mean, t975(ratios.len() - 1) * (var / n).sqrt()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_differ_only_by_their_effect() {
        for p in pairs(5) {
            assert_ne!(p.base, p.variant, "{}", p.name);
            assert_eq!(p.base.matches("<path ").count(), 5, "{}", p.name);
            assert_eq!(p.variant.matches("<path ").count(), 5, "{}", p.name);
        }
    }

    #[test]
    fn ratio_interval() {
        let (m, h) = ratio_ci(&[1.0, 1.02, 0.98]).unwrap();
        assert!((m - 1.0).abs() < 1e-12 && h > 0.02 && h < 0.06, "{m} ± {h}");
    }
}

/// One line of `effects.csv`.
#[derive(Clone, Debug, serde::Serialize)]
pub struct EffectCost {
    /// Renderer.
    pub plugin: String,
    /// Effect.
    pub effect: String,
    /// What the variant adds.
    pub what: String,
    /// Rounds with both scenes measured.
    pub rounds: usize,
    /// Mean wet-frame median without the effect (ms).
    pub base_ms: Option<f64>,
    /// Mean wet-frame median with it (ms).
    pub with_ms: Option<f64>,
    /// Mean of the per-round ratios with / without.
    pub ratio: Option<f64>,
    /// Lower end of its 95% CI.
    pub ratio_ci_low: Option<f64>,
    /// Upper end of its 95% CI.
    pub ratio_ci_high: Option<f64>,
    /// `ok`, or why it was not measured (`unsupported: needs filter:feGaussianBlur`).
    pub status: String,
}

/// Pairs the rows of an effects run (label `setting` = `<effect>:<base|with>:<round>`).
pub fn aggregate(rows: &[crate::measure::Row], pairs: &[EffectPair]) -> Vec<EffectCost> {
    use std::collections::BTreeMap;
    let mut by: BTreeMap<(String, String, usize), [Option<&crate::measure::Row>; 2]> =
        BTreeMap::new();
    let mut plugins: Vec<String> = Vec::new();
    for r in rows {
        let Some(setting) = &r.label.setting else {
            continue;
        };
        let parts: Vec<&str> = setting.split(':').collect();
        let [effect, side, round] = parts[..] else {
            continue;
        };
        let Ok(round) = round.parse::<usize>() else {
            continue;
        };
        if !plugins.contains(&r.label.plugin) {
            plugins.push(r.label.plugin.clone());
        }
        let slot = by
            .entry((r.label.plugin.clone(), effect.to_string(), round))
            .or_default();
        slot[usize::from(side == "with")] = Some(r);
    }
    let mut out = Vec::new();
    for plugin in &plugins {
        for pair in pairs {
            let rounds: Vec<&[Option<&crate::measure::Row>; 2]> = by
                .iter()
                .filter(|((p, e, _), _)| p == plugin && e == pair.name)
                .map(|(_, v)| v)
                .collect();
            let mut ratios = Vec::new();
            let (mut base, mut with) = (Vec::new(), Vec::new());
            let mut status = "ok".to_string();
            for [b, w] in rounds.iter().map(|r| **r) {
                match (
                    b.and_then(|r| r.wet.as_ref()),
                    w.and_then(|r| r.wet.as_ref()),
                ) {
                    (Some(eb), Some(ew)) if eb.median > 0.0 => {
                        ratios.push(ew.median / eb.median);
                        base.push(eb.median / 1e6);
                        with.push(ew.median / 1e6);
                    }
                    _ => {
                        if let Some(bad) = [b, w].into_iter().flatten().find(|r| !r.is_ok()) {
                            status = bad.status.clone();
                        }
                    }
                }
            }
            let mean = |v: &[f64]| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
            let ci = ratio_ci(&ratios);
            out.push(EffectCost {
                plugin: plugin.clone(),
                effect: pair.name.to_string(),
                what: pair.what.to_string(),
                rounds: ratios.len(),
                base_ms: mean(&base),
                with_ms: mean(&with),
                ratio: ci.map(|c| c.0),
                ratio_ci_low: ci.map(|c| c.0 - c.1),
                ratio_ci_high: ci.map(|c| c.0 + c.1),
                status: if ratios.is_empty() {
                    status
                } else {
                    "ok".into()
                },
            });
        }
    }
    out
}

/// `host effects`.
#[derive(Debug, Args)]
pub struct EffectsArgs {
    /// Renderer, by name or path (repeatable). Default: every renderer found.
    #[arg(short, long = "plugin", value_name = "NAME")]
    pub plugins: Vec<String>,
    /// Rounds; each renders both scenes of every pair, alternating which goes first.
    #[arg(long, default_value_t = 3, value_parser = parse_count)]
    pub rounds: usize,
    /// Wet frames per scene and round.
    #[arg(long, default_value_t = 20, value_parser = parse_count)]
    pub frames: usize,
    /// Longest output side in pixels.
    #[arg(long, default_value_t = 256, value_parser = parse_size)]
    pub size: u32,
    /// Shapes per scene.
    #[arg(long, default_value_t = 200, value_parser = parse_count)]
    pub shapes: usize,
    /// Time limit of one job in seconds.
    #[arg(long, default_value_t = 60, value_parser = parse_seconds)]
    pub timeout: u64,
    /// Folder the results folder is created in.
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
    /// Name the run folder (`<out>/NAME` instead of a timestamp; refused if it exists).
    #[arg(long, value_name = "NAME", value_parser = crate::report::parse_run_name)]
    pub name: Option<String>,
    /// Run one shard of the plan, `K/N`, `hash:K/N` (default) or `count:K/N`; `host merge`
    /// puts the shards together (every round of both sides of an effect stays in one shard).
    #[arg(long, value_name = "K/N", value_parser = crate::suite::partition::parse_partition)]
    pub partition: Option<crate::suite::partition::Partition>,
    /// This machine's name in `run.json` and in merges. Default: the host name.
    #[arg(long, value_name = "NAME")]
    pub machine: Option<String>,
}

/// Runs `host effects`: each effect's cost as the ratio of paired scenes with and without it.
pub fn run(plugin_args: &PluginArgs, args: &EffectsArgs) -> Result<()> {
    let reg = plugin_args.registry(&args.plugins);
    let renderers = reg.select(&args.plugins, crate::load::Role::Renderer)?;
    if renderers.is_empty() {
        bail!("no renderer plugins found (see `host list`)");
    }
    let (run_id, run_dir) = create_run_dir(&args.out, args.name.as_deref())?;
    let dir = run_dir.join("generated/effects");
    std::fs::create_dir_all(&dir)?;
    let pairs = crate::suite::effects::pairs(args.shapes.max(1));
    let mut files = Vec::new();
    for p in &pairs {
        for (side, text) in [("base", &p.base), ("with", &p.variant)] {
            let path = dir.join(format!("{}-{side}.svg", p.name));
            std::fs::write(&path, text)?;
            files.push((format!("{}-{side}.svg", p.name), path));
        }
    }
    let scene_options = SceneOptions {
        system_fonts: true,
        ..SceneOptions::default()
    };
    let scenes = plan::load_scenes(&files, &scene_options);
    let samples = SampleCounts {
        dry: 1,
        warmup: 3,
        wet: args.frames.max(1),
        readback: 1,
        budget_ms: 0,
        target_ci: 0.0,
    };
    let mut jobs = Vec::new();
    for round in 0..args.rounds.max(1) {
        for (pi, plugin) in renderers.iter().enumerate() {
            let planned = plan::plan_render(
                std::slice::from_ref(plugin),
                &scenes,
                &PlanOptions {
                    size: args.size,
                    knobs: vec![],
                },
            )?;
            for (k, pair) in pairs.iter().enumerate() {
                let mut two = [planned[2 * k].clone(), planned[2 * k + 1].clone()];
                if round % 2 == 1 {
                    two.swap(0, 1);
                }
                for mut job in two {
                    let side = if job.scene % 2 == 0 { "base" } else { "with" };
                    job.plugin = pi;
                    job.samples = Some(samples);
                    job.label.suite = crate::measure::Suite::Effects;
                    job.label.setting = Some(format!("{}:{side}:{round}", pair.name));
                    job.label.job = crate::run::protocol::JobId(jobs.len() as u64);
                    jobs.push(job);
                }
            }
        }
    }
    let options = serde_json::json!({ "rounds": args.rounds, "frames": args.frames, "size": args.size, "shapes": args.shapes });
    let (jobs, plan_file, record) = crate::suite::partition::shard_plan(
        serde_json::json!({ "suite": "effects", "options": options }),
        &renderers,
        &scenes,
        jobs,
        args.partition,
    )?;
    let mut info = tool_run_info(run_id, options, &renderers, &[]);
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
        sandbox: crate::run::plan::sandbox_for(&scenes, &scene_options),
        scene_options,
        memory_limit: MemoryLimit::Fraction(0.5).bytes(info.machine.memory_bytes),
        ..RunOptions::new(run_dir.clone(), samples)
    };
    let rows = run_tool_jobs(&renderers, &scenes, &jobs, options)?;
    let info = finish_run_info(info, &run_dir)?;
    let report = analyze(&run_dir, &info, &rows)?;
    crate::outln!(
        "results: {} (report: {})",
        run_dir.display(),
        report.display()
    );
    Ok(())
}

/// An effects run's costs, `effects.csv`, table and report from its rows (`host effects`, and
/// `host merge` of its shards); the pairs and rounds come from `run.json`'s options. Returns
/// the report's path.
pub(crate) fn analyze(
    run_dir: &std::path::Path,
    info: &crate::report::RunInfo,
    rows: &[crate::measure::Row],
) -> Result<PathBuf> {
    let option = |k: &str| info.args.get(k).and_then(|v| v.as_u64()).unwrap_or(0) as usize;
    let (shapes, rounds) = (option("shapes"), option("rounds"));
    let pairs = crate::suite::effects::pairs(shapes.max(1));
    let costs = crate::suite::effects::aggregate(rows, &pairs);
    let mut w = csv::Writer::from_path(run_dir.join("effects.csv"))?;
    for c in &costs {
        w.serialize(c)?;
    }
    w.flush()?;
    let mut t = crate::report::terminal::new_table();
    t.set_header([
        "renderer",
        "effect",
        "without ms",
        "with ms",
        "ratio (95% CI over rounds)",
        "status",
    ]);
    let f = |v: Option<f64>| v.map(|v| format!("{v:.3}")).unwrap_or_else(|| "-".into());
    for c in &costs {
        let ratio = match (c.ratio, c.ratio_ci_low, c.ratio_ci_high) {
            (Some(r), Some(lo), Some(hi)) => {
                let mut s = format!("{r:.3} ({lo:.3}..{hi:.3})");
                if c.effect.starts_with("unused") {
                    s += if lo <= 1.0 && 1.0 <= hi {
                        " costs nothing"
                    } else {
                        " MEASURABLE"
                    };
                }
                s
            }
            _ => "-".into(),
        };
        t.add_row([
            c.plugin.clone(),
            c.effect.clone(),
            f(c.base_ms),
            f(c.with_ms),
            ratio,
            c.status.clone(),
        ]);
    }
    crate::outln!("{t}");
    let how = format!(
        "each pair: the same {shapes} shapes with and without the effect; {rounds} rounds, alternating order"
    );
    crate::outln!("{how}");
    crate::report::html::Page::new(info, &format!("vgpu-bench effects {}", info.run_id))
        .heading("What each effect costs")
        .table(&t)
        .text(&how)
        .lines(&crate::report::terminal::status_counts(rows))
        .write(run_dir)
        .map_err(Into::into)
}
