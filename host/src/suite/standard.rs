//! `host run`: the standard suite. Plans the render suite and the sweep over each renderer's
//! knobs, the tessellation, scaling and tolerance suites, runs them one job at a time and
//! writes the run folder, tables and report.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use anyhow::{bail, Context, Result};
use clap::Args;
use serde::{Deserialize, Serialize};

use crate::load::LoadedPlugin;
use crate::machine::MachineInfo;
use crate::report::create_run_dir;
use crate::report::files::FileReporter;
use crate::report::terminal::TerminalReporter;
use crate::report::{self, RunInfo};
use crate::run::event::Fanout;
use crate::run::plan::{self, PlanOptions};
use crate::run::protocol::SampleCounts;
use crate::run::runner::{RunOptions, Runner};
use crate::scene::generate::{self, Primitive};
use crate::suite::options::*;
use crate::suite::tessellation::*;

/// `host run`.
#[derive(Debug, Args, Clone, Serialize, Deserialize)]
pub struct RunArgs {
    /// Renderer to run, by name or by path to its file (repeatable). Default: every renderer
    /// found.
    #[arg(short, long = "plugin", value_name = "NAME")]
    pub plugins: Vec<String>,
    /// Which scenes.
    #[command(flatten)]
    pub scenes: SceneArgs,
    /// Wet frames measured per scene (frames after prepare): exactly N. Default: adaptive,
    /// until the median's 95% interval is within `--precision` (at most 200 samples).
    #[arg(long, value_name = "N", value_parser = parse_count)]
    pub frames: Option<usize>,
    /// Dry samples per scene (a fresh prepare plus the first frame): exactly N. Default:
    /// adaptive like the wet frames (at most 30).
    #[arg(long, value_name = "N")]
    pub dry: Option<usize>,
    /// Adaptive sampling's target: the width of each series' median 95% interval relative to
    /// the median.
    #[arg(long, default_value_t = 0.02, value_name = "SHARE", value_parser = parse_share)]
    pub precision: f64,
    /// Frames rendered and discarded before the wet samples.
    #[arg(long, default_value_t = 5)]
    pub warmup: usize,
    /// Seconds a render job may spend sampling after its cold frame before it stops early
    /// (keeping at least 3 dry and 5 wet samples; the row says `capped (time)`); 0: no limit.
    /// Default: 1 s with adaptive sampling, none with `--frames`.
    #[arg(long, value_name = "S", value_parser = parse_positive)]
    pub job_budget: Option<f64>,
    /// Longest side of the output in pixels.
    #[arg(long, default_value_t = 512, value_parser = parse_size)]
    pub size: u32,
    /// Set a knob on every renderer that has it: `--knob msaa=4` (repeatable).
    #[arg(long = "knob", value_name = "NAME=VALUE", value_parser = parse_knob)]
    pub knobs: Vec<(String, String)>,
    /// Time limit of one job in seconds; the worker is killed past it.
    #[arg(long, default_value_t = 30, value_parser = parse_seconds)]
    pub timeout: u64,
    /// Folder the run's results folder is created in.
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
    /// Suites to run (repeatable): `render`, `sweep` (renderers), `tessellate`, `scaling`,
    /// `tolerance` (tessellators). Default: all of them.
    #[arg(long = "suite", value_name = "SUITE", value_parser = ["render", "sweep", "tessellate", "scaling", "tolerance"])]
    pub suites: Vec<String>,
    /// Largest primitive count of the scaling suite.
    #[arg(long, default_value_t = 100_000, value_parser = parse_count)]
    pub scaling_max: usize,
    /// A scaling series stops climbing after the first count whose median call takes longer
    /// than this (larger counts are recorded `skipped`); 0: every count runs.
    #[arg(long, default_value_t = 40.0, value_name = "MS", value_parser = parse_positive)]
    pub scaling_call_ms: f64,
    /// Generator layout of the scaling suite: `random` (same-size primitives at random
    /// places), `thesis` (the thesis' shrinking grid: triangles, quadratics, cubics) or
    /// `both`.
    #[arg(long, value_enum, default_value_t = ScalingLayout::Both)]
    pub scaling_layout: ScalingLayout,
    /// Timed calls per tessellation job: exactly N (within `--tess-budget-ms`). Default:
    /// adaptive, until the median's 95% interval is within `--precision` (at most 40; a
    /// scaling or tolerance point: within 5%, at most 20).
    #[arg(long, value_name = "N", value_parser = parse_count)]
    pub tess_samples: Option<usize>,
    /// Discarded tessellation calls before the timed ones.
    #[arg(long, default_value_t = 2)]
    pub tess_warmup: usize,
    /// Milliseconds after which a tessellation job stops sampling (it takes at least 5).
    #[arg(long, default_value_t = 300, value_parser = clap::value_parser!(u64).range(1..))]
    pub tess_budget_ms: u64,
    /// Measure each job flagged `noisy` once more at the end of the run: a clean second
    /// measurement replaces the first (its row says `remeasured`), a noisy one leaves it.
    #[arg(long)]
    pub remeasure_noisy: bool,
    /// Measure every timed job in N sittings, each a whole pass of the run after the one
    /// before, merged into one row whose intervals span them: what repeats across the run,
    /// for comparing runs (`host compare`). N times the run's time.
    #[arg(long, default_value_t = 1, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=5))]
    pub sittings: u32,
    /// Measure each short render or tessellation job (every timed series' median under 10 ms)
    /// in at least N sittings, a tiny one (under 1 ms) in N+1 where N is 2 or more, the last
    /// at a quarter of the budget: its samples are taken within a second or less, which a slow
    /// stretch of the machine can cover whole. Longer render jobs (not on a software adapter)
    /// too, their later sittings at half the job budget. 1: once, as every other job. Default
    /// 2, or 1 with fixed counts (`--frames`, `--dry`, `--tess-samples` mean exactly that many).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=5))]
    pub short_sittings: Option<u32>,
    /// Do not measure the host's own cost at the end of the run (null plugin per frame, a
    /// job's round trip through a worker, resvg in-process vs worker on the tiger).
    #[arg(long, env = "VGPU_NO_HOST_COST", value_parser = clap::builder::BoolishValueParser::new())]
    pub no_host_cost: bool,
    /// Do not write each job's last frame to images/.
    #[arg(long)]
    pub no_images: bool,
    /// Sample a monitor during every job: `cpu`, `mem`, `sys`, `heartbeat`, `gpu` (NVIDIA,
    /// through NVML) or a monitor plugin by name (`pressure`), with a frequency:
    /// `--monitor cpu=10hz` (repeatable). Samples go to `monitors/<name>.csv`.
    #[arg(long = "monitor", value_name = "NAME=FREQ", value_parser = crate::run::monitor::parse_spec)]
    #[serde(default)]
    pub monitors: Vec<crate::run::monitor::MonitorSpec>,
    /// Print the CPU split (user, nice, system, idle, ...) second by second while each renderer
    /// renders the largest scene (adds `--monitor sys=1hz`).
    #[arg(long)]
    #[serde(default)]
    pub monitor_table: bool,
    /// Resident memory one worker may use before it is killed: `512M`, `4G`, `50%` of the
    /// machine's memory, or `off`.
    #[arg(long, default_value = "50%", value_parser = parse_memory)]
    pub memory_limit: MemoryLimit,
    /// Finish an interrupted run in its folder: jobs already recorded are kept, the rest run
    /// with the options the run started with (other options are ignored).
    #[arg(long, value_name = "RUN_DIR|NAME")]
    #[serde(skip)]
    pub resume: Option<PathBuf>,
    /// Sweep GPU renderers that run on a software adapter (llvmpipe, lavapipe) too. By
    /// default their sweep points past the render suite's setting are skipped there: they
    /// would time the CPU, at seconds per frame.
    #[arg(long)]
    #[serde(default)]
    pub software_sweep: bool,
    /// Run one shard of the plan: `K/N` or `hash:K/N` (by a stable hash of each job's key),
    /// `count:K/N` (round-robin). Shards are disjoint and together are the whole plan;
    /// `host merge` puts them back together.
    #[arg(long, value_name = "K/N", value_parser = crate::suite::partition::parse_partition)]
    #[serde(default)]
    pub partition: Option<crate::suite::partition::Partition>,
    /// The machine's name in `run.json` and in merged reports (default: the host name).
    #[arg(long, value_name = "NAME")]
    #[serde(default)]
    pub machine: Option<String>,
    /// Name the run folder (`<out>/NAME` instead of a timestamp; refused if it exists).
    /// `<out>/latest` always points at the newest run.
    #[arg(long, value_name = "NAME", value_parser = crate::report::parse_run_name)]
    #[serde(default)]
    pub name: Option<String>,
}

impl RunArgs {
    /// The samples of a render job: exactly `--frames`/`--dry` when given, else adaptive.
    fn sample_counts(&self) -> SampleCounts {
        let fixed = self.frames.is_some() || self.dry.is_some();
        SampleCounts {
            dry: self.dry.unwrap_or(30),
            warmup: self.warmup,
            wet: self.frames.unwrap_or(200).max(1),
            readback: 5,
            budget_ms: match (self.job_budget, fixed) {
                (Some(_), _) => self.job_budget_ms(),
                (None, true) => 0,
                (None, false) => 1000,
            },
            target_ci: if fixed { 0.0 } else { self.precision.max(0.0) },
        }
    }

    /// `--job-budget` in milliseconds (0: none; negative or NaN read as none).
    fn job_budget_ms(&self) -> u64 {
        match self.job_budget {
            Some(s) if s.is_finite() && s > 0.0 => (s * 1000.0).round() as u64,
            _ => 0,
        }
    }
}

/// Which suites a run has.
#[derive(Debug, Clone, Copy)]
pub struct Suites {
    /// The renderer suite.
    pub render: bool,
    /// Tessellation of the scenes.
    pub tessellate: bool,
    /// Tessellation time against primitive count.
    pub scaling: bool,
    /// Tessellation against tolerance.
    pub tolerance: bool,
    /// Renderers over every setting of each knob: time against error.
    pub sweep: bool,
}

impl Suites {
    /// From `--suite` values; none means all.
    pub fn from_args(names: &[String]) -> Suites {
        let on = |n: &str| names.is_empty() || names.iter().any(|s| s == n);
        Suites {
            render: on("render"),
            tessellate: on("tessellate"),
            scaling: on("scaling"),
            tolerance: on("tolerance"),
            sweep: on("sweep"),
        }
    }

    /// Whether any tessellator suite is on.
    pub fn any_tessellation(&self) -> bool {
        self.tessellate || self.scaling || self.tolerance
    }
}

/// Runs `host run` (and `host sweep`): plans every suite that applies, runs the jobs one at a
/// time, and writes the run folder, the terminal tables and `report.html`.
pub fn run(plugin_args: &PluginArgs, given: &RunArgs) -> Result<crate::suite::Outcome> {
    let resumed = match &given.resume {
        Some(dir) => {
            let dir = &crate::report::resolve_run(dir, &given.out)?;
            let info = RunInfo::read(dir)?;
            let mut args: RunArgs = serde_json::from_value(info.args.clone())
                .with_context(|| format!("{}: run.json has no usable options", dir.display()))?;
            // The same plugin files as before, whatever the search path says now.
            args.plugins = info
                .plugins
                .iter()
                .map(|p| p.path.display().to_string())
                .collect();
            Some((dir.clone(), info, args))
        }
        None => None,
    };
    let args: RunArgs = resumed
        .as_ref()
        .map(|(_, _, a)| a.clone())
        .unwrap_or_else(|| given.clone());
    let args = &args;
    let reg = plugin_args.registry(&args.plugins);
    for r in &reg.refused {
        // Refusals matter when the user named that file; otherwise `host list` shows them.
        if args.plugins.iter().any(|p| Path::new(p) == r.path) {
            bail!("{}: {}", r.path.display(), r.error);
        }
    }
    let plugins = reg.select_any(&args.plugins)?;
    let suites = Suites::from_args(&args.suites);
    let renderers: Vec<(usize, &LoadedPlugin)> = plugins
        .iter()
        .enumerate()
        .filter(|(_, p)| p.renderer.is_some() && (suites.render || suites.sweep))
        .collect();
    let tessellators: Vec<(usize, &LoadedPlugin)> = plugins
        .iter()
        .enumerate()
        .filter(|(_, p)| p.tessellator.is_some() && suites.any_tessellation())
        .collect();
    if renderers.is_empty() && tessellators.is_empty() {
        bail!("no plugins to run for the selected suites (build them with `cargo build --release --workspace`, or see `host list`)");
    }
    plan::check_knobs(&plugins, &args.knobs)?;
    let roots = args.scenes.roots()?;
    let mut files = plan::scene_files(&roots);
    if args.scenes.assets.is_empty() {
        // The built-in hard cases belong to `host stability`, not to the timing suite.
        files.retain(|(name, _)| !name.starts_with("hard/"));
    }
    if files.is_empty() {
        bail!("no .svg files in {roots:?}");
    }
    let (run_dir, resumed) = match resumed {
        Some((dir, info, _)) => (dir, Some(info)),
        None => (create_run_dir(&args.out, args.name.as_deref())?.1, None),
    };
    let mut scenes = plan::load_scenes(&files, &args.scenes.options());
    for s in &scenes {
        if let Err(e) = &s.loaded {
            crate::errln!("host: {}: {e}", s.path.display());
        }
    }
    let asset_scenes: Vec<usize> = (0..scenes.len()).collect();
    let scaling_scenes = if suites.scaling && !tessellators.is_empty() {
        let mut kinds: Vec<(Primitive, generate::Layout)> = Vec::new();
        if args.scaling_layout != ScalingLayout::Thesis {
            kinds.extend(Primitive::ALL.map(|p| (p, generate::Layout::Random)));
        }
        if args.scaling_layout != ScalingLayout::Random {
            // The thesis' own primitives, on its terms.
            kinds.extend(
                [Primitive::Triangle, Primitive::Quad, Primitive::Cubic]
                    .map(|p| (p, generate::Layout::Thesis)),
            );
        }
        generated_scenes(
            &run_dir.join("generated/scaling"),
            &scaling_counts(args.scaling_max),
            &kinds,
            1,
            &args.scenes,
            &mut scenes,
        )
    } else {
        vec![]
    };
    let tolerance_scenes = if suites.tolerance && !tessellators.is_empty() {
        let curves = [Primitive::Quad, Primitive::Cubic, Primitive::Bezigon]
            .map(|p| (p, generate::Layout::Random));
        generated_scenes(
            &run_dir.join("generated/tolerance"),
            &[20],
            &curves,
            2,
            &args.scenes,
            &mut scenes,
        )
    } else {
        vec![]
    };
    let plan_options = PlanOptions {
        size: args.size.max(1),
        knobs: args.knobs.clone(),
    };
    let mut jobs = Vec::new();
    for &(pi, plugin) in &renderers {
        let one = std::slice::from_ref(plugin);
        let assets = &scenes[..asset_scenes.len()];
        let mut planned = Vec::new();
        if suites.render {
            planned.extend(plan::plan_render(one, assets, &plan_options)?);
        }
        if suites.sweep {
            let info = plugin.renderer.as_ref().expect("renderers only");
            for spec in info.knobs.iter() {
                for value in sweep_values(&spec.kind, spec.name.as_str()) {
                    let mut knobs = args.knobs.clone();
                    knobs.push((spec.name.to_string(), value.clone()));
                    let options = PlanOptions {
                        knobs,
                        ..plan_options.clone()
                    };
                    // The render suite's own setting of this knob: that point is its row.
                    let render_value = args
                        .knobs
                        .iter()
                        .find(|(k, _)| k == spec.name.as_str())
                        .map(|(_, v)| v.clone())
                        .unwrap_or_else(|| knob_default_text(&spec.kind));
                    let reuse = suites.render && value == render_value;
                    for mut job in plan::plan_render(one, assets, &options)? {
                        if reuse {
                            // Resolved to the render job's id below, once ids are given.
                            job.same_as = Some(crate::run::protocol::JobId(u64::MAX));
                        }
                        job.label.suite = crate::measure::Suite::Sweep;
                        // A sweep visits many settings: fewer samples each.
                        // A sweep visits many settings: fewer samples each, as few as converge.
                        let base = args.sample_counts();
                        let adaptive = base.target_ci > 0.0;
                        job.samples = Some(SampleCounts {
                            dry: base.dry.min(if adaptive { 5 } else { 3 }),
                            warmup: base.warmup.min(2),
                            wet: base.wet.min(if adaptive { 50 } else { 10 }),
                            readback: 1,
                            // A third of the render suite's budget, and a 5% target.
                            budget_ms: base.budget_ms / 3,
                            target_ci: if adaptive {
                                base.target_ci.max(0.05)
                            } else {
                                0.0
                            },
                        });
                        // A GPU renderer's sweep on a software adapter times llvmpipe, not
                        // the renderer's trade-off: skipped once its render rows show one.
                        job.skip_on_software = !reuse
                            && suites.render
                            && !args.software_sweep
                            && info.kind == vgpu_plugin_api::RendererKind::GPU;
                        job.label.setting = Some(format!("{}={value}", spec.name));
                        planned.push(job);
                    }
                }
            }
        }
        let first = jobs.len();
        for mut job in planned {
            job.plugin = pi;
            job.label.job = crate::run::protocol::JobId(jobs.len() as u64);
            jobs.push(job);
        }
        for i in first..jobs.len() {
            if jobs[i].same_as.is_some() {
                jobs[i].same_as = jobs[first..i]
                    .iter()
                    .find(|r| {
                        r.label.suite == crate::measure::Suite::Render && r.scene == jobs[i].scene
                    })
                    .map(|r| r.label.job);
            }
        }
    }
    let sweep: Vec<(String, String)> = TOLERANCE_SWEEP
        .iter()
        .map(|t| ("tolerance".to_string(), t.to_string()))
        .collect();
    let tess_suites = [
        (
            suites.tessellate,
            plan::TessSuite {
                suite: crate::measure::Suite::Tessellate,
                scenes: &asset_scenes,
                settings: &[],
                measure_error: false,
            },
        ),
        (
            suites.scaling,
            plan::TessSuite {
                suite: crate::measure::Suite::Scaling,
                scenes: &scaling_scenes,
                settings: &[],
                measure_error: false,
            },
        ),
        (
            suites.tolerance,
            plan::TessSuite {
                suite: crate::measure::Suite::Tolerance,
                scenes: &tolerance_scenes,
                settings: &sweep,
                measure_error: true,
            },
        ),
    ];
    for (on, suite) in &tess_suites {
        if *on {
            let more = plan::plan_tessellation(
                &tessellators,
                &scenes,
                suite,
                &args.knobs,
                jobs.len() as u64,
            )?;
            jobs.extend(more);
        }
    }
    let renderers = plugins.clone();
    let (jobs, plan_file, plan_record) = crate::suite::partition::shard_plan(
        serde_json::to_value(args)?,
        &renderers,
        &scenes,
        jobs,
        args.partition,
    )?;
    let mut machine = MachineInfo::collect();
    if let Some(name) = &args.machine {
        machine.name = name.clone();
    }
    let memory_limit = args.memory_limit.bytes(machine.memory_bytes);
    let (run_dir, mut info, done) = match resumed.map(|info| (run_dir.clone(), info)) {
        Some((dir, mut info)) => {
            let done = report::read_rows(&dir.join("measurements.jsonl"))?;
            for row in &done {
                let same = jobs
                    .iter()
                    .find(|j| j.label.job == row.label.job)
                    .is_some_and(|j| {
                        j.label.plugin == row.label.plugin
                            && j.label.scene == row.label.scene
                            && j.label.knobs == row.label.knobs
                    });
                if !same {
                    bail!(
                        "cannot resume {}: job {} ({} / {}) is not in the plan any more (assets or plugins changed)",
                        dir.display(),
                        row.label.job,
                        row.label.plugin,
                        row.label.scene
                    );
                }
            }
            info.state = "running".into();
            crate::noteln!(
                "host: resuming {}: {} of {} jobs already recorded",
                dir.display(),
                done.len(),
                jobs.len()
            );
            (dir, info, done)
        }
        None => {
            let run_id = run_dir
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            let mut info = args.new_run_info(run_id, machine, &renderers, &scenes)?;
            info.plan = Some(plan_record);
            std::fs::write(
                run_dir.join("plan.json"),
                serde_json::to_string_pretty(&plan_file)?,
            )
            .with_context(|| format!("cannot write {}/plan.json", run_dir.display()))?;
            (run_dir, info, Vec::new())
        }
    };
    let sandbox = crate::run::plan::sandbox_for(&scenes, &args.scenes.options());
    crate::noteln!("host: sandbox: {}", sandbox.describe());
    info.options.insert("sandbox".into(), sandbox.describe());
    info.write(&run_dir)?;
    let profile: Vec<report::files::ProfileLine<'_>> = scenes
        .iter()
        .map(|s| report::files::ProfileLine {
            scene: &s.name,
            profile: s
                .loaded
                .as_ref()
                .ok()
                .map(|l| crate::scene::profile::profile(&l.scene)),
            features: s
                .loaded
                .as_ref()
                .map(|l| l.scene.features.names())
                .unwrap_or_default(),
        })
        .collect();
    report::files::write_profile_csv(&run_dir.join("profile.csv"), &profile)?;
    let interrupt = Arc::new(AtomicBool::new(false));
    // A reader that goes away (`host run | head`) stops the run as Ctrl-C does.
    crate::out::on_close(interrupt.clone());
    {
        let flag = interrupt.clone();
        // A second Ctrl-C while the first is being handled ends the host at once.
        let _ = ctrlc::set_handler(move || {
            if flag.swap(true, Ordering::SeqCst) {
                crate::run::process::kill_all();
                std::process::exit(130);
            }
        });
    }
    let options = RunOptions {
        samples: args.sample_counts(),
        timeout: Duration::from_secs(args.timeout.max(1)),
        init: args.scenes.init_options(),
        run_dir: run_dir.clone(),
        save_images: !args.no_images,
        accuracy: !args.no_images,
        scene_options: args.scenes.options(),
        tess_samples: args.tess_samples.unwrap_or(40),
        tess_warmup: args.tess_warmup,
        tess_budget_ms: args.tess_budget_ms,
        tess_target_ci: if args.tess_samples.is_some() {
            0.0
        } else {
            args.precision.max(0.0)
        },
        scaling_call_ms: args.scaling_call_ms.max(0.0),
        remeasure_noisy: args.remeasure_noisy,
        sittings: args.sittings,
        short_sittings: args.short_sittings.unwrap_or(
            if args.frames.is_some() || args.dry.is_some() || args.tess_samples.is_some() {
                1
            } else {
                2
            },
        ),
        monitors: {
            let mut m = args.monitors.clone();
            if args.monitor_table && !m.iter().any(|s| s.name == "sys") {
                m.push(crate::run::monitor::MonitorSpec::builtin("sys", 1.0));
            }
            crate::run::monitor::resolve(&mut m, &reg.plugins).map_err(anyhow::Error::msg)?;
            m
        },
        memory_limit,
        interrupt,
        sandbox,
        timed: true,
    };
    let mut files_out = FileReporter::resume(&run_dir, &done)?;
    let mut terminal = TerminalReporter::new();
    if args.monitor_table {
        let largest = scenes[..asset_scenes.len()]
            .iter()
            .filter_map(|s| {
                s.loaded
                    .as_ref()
                    .ok()
                    .map(|l| (l.scene.paths.len(), s.name.clone()))
            })
            .max();
        if let Some((_, name)) = largest {
            terminal = terminal.with_cpu_table(name);
        }
    }
    let (rows, interrupted) = {
        let mut runner = Runner::new(&renderers, &scenes, options)?;
        let mut fan = Fanout(vec![&mut files_out, &mut terminal]);
        runner.run(&jobs, done, &mut fan)
    };
    for p in info.plugins.iter_mut() {
        if let Some(row) = rows
            .iter()
            .find(|r| r.label.plugin == p.name && !r.device.is_empty())
        {
            p.device = row.device.clone();
        }
    }
    if !interrupted && !args.no_host_cost {
        // What the harness itself costs, in this run, on this machine (a few seconds).
        match crate::suite::bench::host_cost(&reg) {
            Ok(cost) => {
                crate::outln!("{}", cost.line());
                info.host_cost = Some(cost);
            }
            Err(e) => crate::errln!("host: host cost not measured: {e:#}"),
        }
    }
    info.state = if interrupted {
        "interrupted"
    } else {
        "complete"
    }
    .into();
    info.finished = Some(chrono::Utc::now().to_rfc3339());
    info.write(&run_dir)?;
    if let Some(e) = files_out.error {
        bail!("results in {} are incomplete: {e}", run_dir.display());
    }
    // Every row of the run, those of an earlier part of a resumed run included.
    let all_rows = crate::report::read_rows(&run_dir.join("measurements.jsonl"))?;
    let report = crate::report::html::write_report(&run_dir, &info, &all_rows)
        .with_context(|| format!("cannot write {}/report.html", run_dir.display()))?;
    crate::outln!("report: {}", report.display());
    crate::outln!("results: {}", run_dir.display());
    if interrupted {
        crate::errln!(
            "host: run {}; finish it with: host run --resume {}",
            if crate::out::any_closed() {
                "stopped: its output was closed"
            } else {
                "interrupted"
            },
            run_dir.display()
        );
        return Ok(crate::suite::Outcome::Interrupted);
    }
    Ok(crate::suite::Outcome::Done)
}

/// A knob's default as the sweep writes its values (`on`, `4`, `area`, `0.1`).
pub(crate) fn knob_default_text(kind: &vgpu_plugin_api::KnobKind) -> String {
    use vgpu_plugin_api::KnobKind as K;
    match kind {
        K::Bool { default } => if *default { "on" } else { "off" }.into(),
        K::Int { default, .. } => default.to_string(),
        K::Choice { choices, default } => choices
            .get(*default as usize)
            .map(|c| c.to_string())
            .unwrap_or_default(),
        K::Float { default, .. } => default.to_string(),
    }
}

/// The settings a sweep visits for a knob: both states of a switch, every choice, and for a
/// tolerance the tessellation sweep's tolerances within range (else min, default, max).
pub fn sweep_values(kind: &vgpu_plugin_api::KnobKind, name: &str) -> Vec<String> {
    use vgpu_plugin_api::KnobKind as K;
    match kind {
        K::Bool { .. } => vec!["on".into(), "off".into()],
        K::Int { choices, .. } => choices.iter().map(|c| c.to_string()).collect(),
        K::Choice { choices, .. } => choices.iter().map(|c| c.to_string()).collect(),
        K::Float {
            min, max, default, ..
        } => {
            if name.contains("tolerance") {
                TOLERANCE_SWEEP
                    .iter()
                    .filter(|t| (*min..=*max).contains(*t))
                    .map(|t| t.to_string())
                    .collect()
            } else {
                vec![min.to_string(), default.to_string(), max.to_string()]
            }
        }
    }
}
