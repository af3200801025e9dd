//! Conformance against a tree laid out as the resvg test suite
//! (`tests/<category>/.../name.svg` + `name.png`, with `fonts/` and `resources/` beside):
//! each test is rendered at its reference PNG's size and judged by resvg's strict rule (no
//! pixel with a channel more than 1 off) and by a stated tolerant rule.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::{bail, Result};
use clap::Args;
use serde::Serialize;
use vgpu_plugin_api::{InitOptions, Property};

use crate::report::create_run_dir;
use crate::run::plan::{self, PlanOptions};
use crate::run::protocol::SampleCounts;
use crate::run::runner::RunOptions;
use crate::scene::SceneOptions;
use crate::suite::options::*;
use crate::suite::{finish_run_info, run_tool_jobs_on, tool_run_info};

use crate::analyze::image::{compare, ImageDiff, Rgba};
use crate::measure::Row;
use crate::run::plan::SceneEntry;

/// The tolerant rule: mean absolute error at most this share of full scale ...
pub const TOLERANT_MAE: f64 = 0.01;
/// ... and at most this share of pixels differing by more than 1.
pub const TOLERANT_PIXELS: f64 = 0.02;

/// The generic families resvg's own test harness sets.
pub fn resvg_families() -> Vec<(String, String)> {
    [
        ("serif", "Noto Serif"),
        ("sans-serif", "Noto Sans"),
        ("cursive", "Yellowtail"),
        ("fantasy", "Sedgwick Ave Display"),
        ("monospace", "Noto Mono"),
    ]
    .into_iter()
    .map(|(a, b)| (a.to_string(), b.to_string()))
    .collect()
}

/// One test of the suite.
#[derive(Clone, Debug)]
pub struct TestCase {
    /// Path under `tests/`, e.g. `shapes/rect/simple-case.svg`.
    pub name: String,
    /// Top-level category (`shapes`, `filters`, ...).
    pub category: String,
    /// The SVG.
    pub svg: PathBuf,
    /// The reference PNG.
    pub png: PathBuf,
}

/// Every test with a reference image under `<corpus>/tests`, sorted; `filter` keeps names
/// containing it.
pub fn collect(corpus: &Path, filter: Option<&str>) -> Vec<TestCase> {
    let root = corpus.join("tests");
    let files = crate::run::plan::scene_files(std::slice::from_ref(&root));
    files
        .into_iter()
        .filter_map(|(name, svg)| {
            let png = svg.with_extension("png");
            if !png.is_file() || filter.is_some_and(|f| !name.contains(f)) {
                return None;
            }
            let category = name.split('/').next().unwrap_or("").to_string();
            Some(TestCase {
                name,
                category,
                svg,
                png,
            })
        })
        .collect()
}

/// Scene loading options matching resvg's harness: the corpus fonts (no system fonts), the
/// generic families, images read from anywhere in the corpus.
pub fn scene_options(corpus: &Path) -> SceneOptions {
    SceneOptions {
        font_dirs: vec![corpus.join("fonts")],
        system_fonts: false,
        resource_roots: vec![corpus.to_path_buf()],
        generic_families: resvg_families(),
    }
}

/// A test's verdict.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// No pixel differs by more than 1.
    Strict,
    /// Within the tolerant rule.
    Tolerant,
    /// Rendered, but differs.
    Failed,
    /// The worker crashed or aborted.
    Crashed,
    /// Ran past the time limit.
    TimedOut,
    /// Needs features the renderer lacks.
    Unsupported,
    /// Another error (load error, plugin error, invalid output, no image).
    Error,
}

impl Verdict {
    /// Every verdict, in table order.
    pub const ALL: [Verdict; 7] = [
        Verdict::Strict,
        Verdict::Tolerant,
        Verdict::Failed,
        Verdict::Crashed,
        Verdict::TimedOut,
        Verdict::Unsupported,
        Verdict::Error,
    ];

    /// Column name.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Strict => "passed (strict)",
            Verdict::Tolerant => "passed (tolerant)",
            Verdict::Failed => "failed",
            Verdict::Crashed => "crashed",
            Verdict::TimedOut => "timed out",
            Verdict::Unsupported => "unsupported",
            Verdict::Error => "error",
        }
    }
}

/// Judges a difference.
pub fn judge(d: &ImageDiff) -> Verdict {
    if d.differing == 0 {
        Verdict::Strict
    } else if d.mae_fraction() <= TOLERANT_MAE && d.differing_share <= TOLERANT_PIXELS {
        Verdict::Tolerant
    } else {
        Verdict::Failed
    }
}

/// One line of `conformance.csv`.
#[derive(Clone, Debug, Serialize)]
pub struct Outcome {
    /// Renderer.
    pub plugin: String,
    /// Test name.
    pub test: String,
    /// Category.
    pub category: String,
    /// Verdict.
    pub verdict: Verdict,
    /// The row's status.
    pub status: String,
    /// Mean absolute error per channel (0..255), when rendered.
    pub mae: Option<f64>,
    /// Pixels differing by more than 1.
    pub differing: Option<usize>,
    /// Their share.
    pub differing_share: Option<f64>,
    /// Largest channel difference.
    pub max_channel: Option<u8>,
}

/// Reads a reference image.
pub fn reference(png: &Path) -> Option<Rgba> {
    crate::imagefile::read(png).ok()
}

/// The verdict of one finished row.
pub fn outcome(row: &Row, case: &TestCase, run_dir: &Path) -> Outcome {
    let mut o = Outcome {
        plugin: row.label.plugin.clone(),
        test: case.name.clone(),
        category: case.category.clone(),
        verdict: Verdict::Error,
        status: row.status.clone(),
        mae: None,
        differing: None,
        differing_share: None,
        max_channel: None,
    };
    o.verdict = match row.status_kind.as_str() {
        "ok" => {
            let diff = row
                .image
                .as_ref()
                .and_then(|i| crate::imagefile::read(&run_dir.join(i)).ok())
                .zip(reference(&case.png))
                .and_then(|(out, reference)| compare(&reference, &out, 1).ok());
            match diff {
                Some(d) => {
                    o.mae = Some(d.mae);
                    o.differing = Some(d.differing);
                    o.differing_share = Some(d.differing_share);
                    o.max_channel = Some(d.max_channel);
                    judge(&d)
                }
                None => Verdict::Error,
            }
        }
        "crashed" | "aborted" | "exited" | "out of memory" | "stopped" | "too many processes" => {
            Verdict::Crashed
        }
        "timed out" => Verdict::TimedOut,
        "unsupported" => Verdict::Unsupported,
        _ => Verdict::Error,
    };
    o
}

/// Counts of verdicts per (plugin, category).
pub type Tally = BTreeMap<(String, String), BTreeMap<Verdict, usize>>;

/// Tallies outcomes per plugin and category, plus a `total` category.
pub fn tally(outcomes: &[Outcome]) -> Tally {
    let mut t: Tally = BTreeMap::new();
    for o in outcomes {
        for cat in [o.category.as_str(), "total"] {
            *t.entry((o.plugin.clone(), cat.to_string()))
                .or_default()
                .entry(o.verdict)
                .or_default() += 1;
        }
    }
    t
}

/// resvg called directly, exactly as its own test harness does: the strict verdict of each
/// test (`true` = pass), for checking that the host changes nothing.
pub fn direct_resvg(cases: &[TestCase], corpus: &Path) -> Vec<bool> {
    let fontdb = crate::scene::font_database(&scene_options(corpus));
    crate::analyze::par_map(cases, |case| {
        let render = || -> Option<bool> {
            let data = std::fs::read(&case.svg).ok()?;
            let opt = usvg::Options {
                fontdb: fontdb.clone(),
                resources_dir: case.svg.parent().map(Path::to_path_buf),
                ..usvg::Options::default()
            };
            let tree = usvg::Tree::from_data(&data, &opt).ok()?;
            let reference = reference(&case.png)?;
            let mut pixmap = resvg::tiny_skia::Pixmap::new(reference.width, reference.height)?;
            let ts = resvg::tiny_skia::Transform::from_scale(
                reference.width as f32 / tree.size().width(),
                reference.height as f32 / tree.size().height(),
            );
            resvg::render(&tree, ts, &mut pixmap.as_mut());
            let mut out = pixmap.take();
            crate::analyze::unpremultiply(&mut out);
            let out = Rgba {
                width: reference.width,
                height: reference.height,
                data: out,
            };
            Some(compare(&reference, &out, 1).ok()?.differing == 0)
        };
        render().unwrap_or(false)
    })
}

/// The scenes of the suite, each at its reference's size.
pub fn scenes(cases: &[TestCase], options: &SceneOptions) -> Vec<SceneEntry> {
    let files: Vec<(String, PathBuf)> = cases
        .iter()
        .map(|c| (c.name.clone(), c.svg.clone()))
        .collect();
    let mut entries = crate::run::plan::load_scenes_parallel(&files, options);
    let sizes = crate::analyze::par_map(cases, |c| reference(&c.png).map(|r| (r.width, r.height)));
    for (e, size) in entries.iter_mut().zip(sizes) {
        e.size = size;
    }
    entries
}

#[cfg(test)]
mod tests {
    use super::*;

    fn diff(differing: usize, pixels: usize, mae: f64) -> ImageDiff {
        ImageDiff {
            pixels,
            mae,
            psnr: 0.0,
            max_channel: 0,
            differing,
            differing_share: differing as f64 / pixels as f64,
            threshold: 1,
            large: 0,
        }
    }

    #[test]
    fn verdict_rules() {
        assert_eq!(judge(&diff(0, 100, 0.0)), Verdict::Strict);
        assert_eq!(judge(&diff(1, 100, 0.5)), Verdict::Tolerant);
        assert_eq!(
            judge(&diff(3, 100, 0.5)),
            Verdict::Failed,
            "3% of pixels is past 2%"
        );
        assert_eq!(
            judge(&diff(1, 100, 3.0)),
            Verdict::Failed,
            "mean error past 1%"
        );
    }
}

/// `host conformance`.
#[derive(Debug, Args)]
pub struct ConformanceArgs {
    /// Renderer to judge, by name or path (repeatable).
    #[arg(short, long = "plugin", value_name = "NAME", required = true)]
    pub plugins: Vec<String>,
    /// The suite: a folder with `tests/<category>/**/name.svg` + `name.png`, `fonts/` and
    /// `resources/` (the resvg test suite's layout).
    #[arg(long)]
    pub corpus: PathBuf,
    /// Only tests whose path contains this text (e.g. `shapes/rect`).
    #[arg(long)]
    pub filter: Option<String>,
    /// Set a knob on every renderer that has it (repeatable).
    #[arg(long = "knob", value_name = "NAME=VALUE", value_parser = parse_knob)]
    pub knobs: Vec<(String, String)>,
    /// Time limit of one test in seconds.
    #[arg(long, default_value_t = 30)]
    pub timeout: u64,
    /// Folder the results folder is created in.
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
    /// Skip the in-process resvg baseline (run when the resvg plugin is judged).
    #[arg(long)]
    pub no_direct: bool,
    /// Jobs at once, one worker each (nothing here is timed). Default: the core count.
    #[arg(long, default_value_t = default_jobs())]
    pub jobs: std::num::NonZeroUsize,
}

/// Runs `host conformance`: every test of the corpus on each renderer, judged against its
/// reference image, with the direct resvg check beside.
pub fn run(plugin_args: &PluginArgs, args: &ConformanceArgs) -> Result<()> {
    use crate::suite::conformance::{self as conf, Verdict};
    if !args.corpus.join("tests").is_dir() {
        bail!(
            "{} has no tests/ folder (expected the resvg test suite's layout)",
            args.corpus.display()
        );
    }
    let reg = plugin_args.registry(&args.plugins);
    let renderers = reg.select(&args.plugins, crate::load::Role::Renderer)?;
    let cases = conf::collect(&args.corpus, args.filter.as_deref());
    if cases.is_empty() {
        bail!(
            "no tests with reference images in {}",
            args.corpus.join("tests").display()
        );
    }
    let options = conf::scene_options(&args.corpus);
    crate::errln!("host: {} tests; loading scenes", cases.len());
    let scenes = conf::scenes(&cases, &options);
    plan::check_knob_names(&renderers, &args.knobs)?;
    let jobs = plan::plan_render(
        &renderers,
        &scenes,
        &PlanOptions {
            size: 300,
            knobs: args.knobs.clone(),
        },
    )?;
    let (run_id, run_dir) = create_run_dir(&args.out)?;
    let info = tool_run_info(
        run_id,
        serde_json::json!({ "corpus": args.corpus, "filter": args.filter, "plugins": args.plugins }),
        &renderers,
        &args.knobs,
    );
    info.write(&run_dir)?;
    let mut properties: Vec<Property> = conf::resvg_families()
        .into_iter()
        .map(|(g, f)| Property::new(format!("font_family.{g}"), f))
        .collect();
    properties.shrink_to_fit();
    // The cold frame is the image judged: nothing is timed, nothing rendered twice.
    let samples = SampleCounts {
        dry: 0,
        warmup: 0,
        wet: 0,
        readback: 1,
        budget_ms: 0,
        target_ci: 0.0,
    };
    let run_options = RunOptions {
        timeout: Duration::from_secs(args.timeout.max(1)),
        init: InitOptions {
            font_dirs: vec![args
                .corpus
                .join("fonts")
                .to_string_lossy()
                .into_owned()
                .into()]
            .into(),
            system_fonts: false,
            properties: properties.into(),
        },
        save_images: true,
        scene_options: options.clone(),
        memory_limit: MemoryLimit::Fraction(0.5).bytes(info.machine.memory_bytes),
        sandbox: crate::run::plan::sandbox_for(&scenes, &options),
        ..RunOptions::new(run_dir.clone(), samples)
    };
    let names: Vec<String> = renderers
        .iter()
        .filter_map(|p| p.renderer.as_ref().map(|r| r.name.to_string()))
        .collect();
    // resvg called directly, beside the plugin's jobs (nothing here is timed).
    let want_direct = names.iter().any(|n| n == "resvg") && !args.no_direct;
    let (rows, direct) = std::thread::scope(|scope| {
        let direct = want_direct.then(|| scope.spawn(|| conf::direct_resvg(&cases, &args.corpus)));
        let rows = run_tool_jobs_on(&renderers, &scenes, &jobs, run_options, args.jobs.get());
        (
            rows,
            direct.map(|d| d.join().expect("the direct resvg check panicked")),
        )
    });
    let rows = rows?;
    let pairs: Vec<(&crate::measure::Row, &plan::Job)> = rows.iter().zip(jobs.iter()).collect();
    let outcomes: Vec<conf::Outcome> = crate::analyze::par_map(&pairs, |(row, job)| {
        conf::outcome(row, &cases[job.scene], &run_dir)
    });
    let mut w = csv::Writer::from_path(run_dir.join("conformance.csv"))?;
    for o in &outcomes {
        w.serialize(o)?;
    }
    w.flush()?;
    let tally = conf::tally(&outcomes);
    let mut categories: Vec<String> = cases.iter().map(|c| c.category.clone()).collect();
    categories.sort();
    categories.dedup();
    let names: Vec<String> = renderers
        .iter()
        .filter_map(|p| p.renderer.as_ref().map(|r| r.name.to_string()))
        .collect();
    let mut t = comfy_table::Table::new();
    t.load_preset(comfy_table::presets::UTF8_FULL_CONDENSED);
    let mut header = vec![
        "renderer".to_string(),
        "category".to_string(),
        "tests".to_string(),
    ];
    header.extend(Verdict::ALL.iter().map(|v| v.name().to_string()));
    t.set_header(header);
    for name in &names {
        for cat in categories
            .iter()
            .chain(std::iter::once(&"total".to_string()))
        {
            let counts = tally
                .get(&(name.clone(), cat.clone()))
                .cloned()
                .unwrap_or_default();
            let total: usize = counts.values().sum();
            let mut row = vec![name.clone(), cat.clone(), total.to_string()];
            row.extend(
                Verdict::ALL
                    .iter()
                    .map(|v| counts.get(v).copied().unwrap_or(0).to_string()),
            );
            t.add_row(row);
        }
    }
    crate::outln!("{t}");
    crate::outln!(
        "strict: no pixel differs by more than 1 on any channel (resvg's rule); tolerant: mean error <= {}% and <= {}% of pixels differ",
        conf::TOLERANT_MAE * 100.0,
        conf::TOLERANT_PIXELS * 100.0
    );
    let cat_sizes: Vec<(String, usize)> = categories
        .iter()
        .map(|c| (c.clone(), cases.iter().filter(|x| &x.category == c).count()))
        .collect();
    let bars: Vec<(String, Vec<(usize, usize)>)> = names
        .iter()
        .map(|n| {
            let counts = categories
                .iter()
                .map(|c| {
                    let m = tally
                        .get(&(n.clone(), c.clone()))
                        .cloned()
                        .unwrap_or_default();
                    (
                        m.get(&Verdict::Strict).copied().unwrap_or(0),
                        m.get(&Verdict::Tolerant).copied().unwrap_or(0),
                    )
                })
                .collect();
            (n.clone(), counts)
        })
        .collect();
    std::fs::create_dir_all(run_dir.join("plots"))?;
    crate::report::plot::conformance_chart(
        &run_dir.join("plots/conformance.svg"),
        &cat_sizes,
        &bars,
    )
    .map_err(|e| anyhow::anyhow!("plot: {e}"))?;
    if let Some(direct) = direct {
        let direct_pass = direct.iter().filter(|p| **p).count();
        let plugin_pass = outcomes
            .iter()
            .filter(|o| o.plugin == "resvg" && o.verdict == Verdict::Strict)
            .count();
        crate::outln!(
            "resvg strict passes: plugin through the host {plugin_pass}, resvg called directly {direct_pass} (of {}): {}",
            cases.len(),
            if plugin_pass == direct_pass { "the host changes nothing" } else { "MISMATCH" }
        );
        let mut w = csv::Writer::from_path(run_dir.join("conformance-direct.csv"))?;
        w.write_record(["test", "direct_strict_pass"])?;
        for (c, p) in cases.iter().zip(&direct) {
            w.write_record([c.name.as_str(), if *p { "true" } else { "false" }])?;
        }
        w.flush()?;
    }
    finish_run_info(info, &run_dir)?;
    crate::outln!("results: {}", run_dir.display());
    Ok(())
}
