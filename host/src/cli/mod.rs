//! The command line: every flag with its docs, and the glue that turns parsed flags into the
//! pipeline's objects.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use anyhow::{bail, Context, Result};
use clap::{Args, Parser, Subcommand};
use serde::{Deserialize, Serialize};
use vgpu_plugin_api::{InitOptions, Property};

use crate::load::discover::{self, DiscoverOptions};
use crate::load::{LoadedPlugin, Registry};
use crate::machine::MachineInfo;
use crate::report::{self, FileReporter, PluginRecord, RunInfo, SceneRecord, TerminalReporter};
use crate::run::event::Fanout;
use crate::run::plan::{self, PlanOptions};
use crate::run::protocol::SampleCounts;
use crate::run::runner::{RunOptions, Runner};
use crate::scene::generate::{self, GenerateOptions, Primitive};
use crate::scene::SceneOptions;

/// Benchmarks 2D vector renderers and tessellators loaded as plugins.
#[derive(Debug, Parser)]
#[command(name = "host", version, about, long_about = None)]
pub struct Cli {
    /// Where plugins are looked for.
    #[command(flatten)]
    pub plugins: PluginArgs,
    /// What to do.
    #[command(subcommand)]
    pub command: Commands,
}

/// Where plugins are looked for.
#[derive(Debug, Args)]
pub struct PluginArgs {
    /// Extra folder to search for plugin files (repeatable; `VGPU_PLUGIN_PATH` adds more).
    #[arg(long = "plugin-dir", global = true, value_name = "DIR")]
    pub plugin_dirs: Vec<PathBuf>,
    /// Do not search the workspace's plugins/ and target/ folders.
    #[arg(long, global = true)]
    pub no_workspace_plugins: bool,
    /// Run plugins unconfined: no Landlock sandbox, no network namespace (the run and
    /// `run.json` say so).
    #[arg(long, global = true)]
    pub no_sandbox: bool,
    /// Keep address-space layout randomization in measuring workers (off by default: it
    /// makes timings differ from one worker process to the next).
    #[arg(long, global = true)]
    pub randomize_layout: bool,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Commands {
    /// List every plugin found, and every file refused with the reason.
    List(ListArgs),
    /// Run the renderer suite: init, cold, dry, wet and readback timings per scene.
    Run(RunArgs),
    /// What accuracy costs: every setting of each renderer knob, time against error, with the
    /// Pareto front (`host run --suite sweep`).
    Sweep(RunArgs),
    /// List the scenes of an assets folder with what each uses.
    Scenes(ScenesArgs),
    /// Measure the host's own cost: resvg in-process vs through the worker, and a null plugin.
    BenchOverhead(BenchArgs),
    /// Measure the tessellator path's cost: lyon in-process vs through the lyon plugin.
    BenchTessellation(BenchTessArgs),
    /// Write SVG scenes of N primitives of a kind (deterministic for a seed).
    Generate(GenerateArgs),
    /// Render a resvg-style test suite and judge each test against its reference PNG.
    Conformance(ConformanceArgs),
    /// What each effect costs: scene pairs identical but for one effect, frame-time ratios.
    Effects(EffectsArgs),
    /// Hard cases and metamorphic checks: what stays stable, and where each plugin breaks.
    Stability(StabilityArgs),
    /// What changed between two runs: real slowdowns and speedups (not noise), broken and
    /// fixed jobs, lost accuracy. Exits 3 when something got worse.
    Compare(CompareArgs),
    /// Write (again) a run folder's self-contained `report.html`.
    Report(ReportArgs),
    /// Check a plugin file against the contract: loading, then one tiny scene per feature
    /// (declared ones must render close to the reference); exit 0 only when it passes.
    CheckPlugin(CheckPluginArgs),
    /// Internal: the worker process that runs one plugin.
    #[command(hide = true)]
    Worker(WorkerArgs),
}

/// `host check-plugin`.
#[derive(Debug, Args)]
pub struct CheckPluginArgs {
    /// The plugin file (`.so`).
    pub path: PathBuf,
    /// Per-scene time limit in seconds.
    #[arg(long, default_value_t = 30)]
    pub timeout: u64,
}

/// `host report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// The run folder.
    pub run_dir: PathBuf,
}

/// `host compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// The baseline run folder.
    pub old: PathBuf,
    /// The run folder to judge against it.
    pub new: PathBuf,
    /// Relative change of a median that counts: `5%` or `0.05`.
    #[arg(long, default_value = "5%", value_parser = parse_fraction)]
    pub threshold: f64,
    /// Increase of the mean error vs the reference that counts, in percentage points of full
    /// scale.
    #[arg(long, default_value_t = 0.05)]
    pub accuracy_threshold: f64,
    /// Show every compared timing, not only the changed ones.
    #[arg(long)]
    pub all: bool,
    /// Judge rows measured under interference too (by default a `noisy` row is never
    /// called slower or faster).
    #[arg(long)]
    pub judge_noisy: bool,
    /// Also write every compared timing to this CSV file.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
}

fn parse_fraction(s: &str) -> Result<f64, String> {
    let v = match s.strip_suffix('%') {
        Some(p) => p.trim().parse::<f64>().map(|v| v / 100.0),
        None => s.trim().parse::<f64>(),
    }
    .map_err(|_| format!("`{s}` is not a fraction (5% or 0.05)"))?;
    if !(v > 0.0 && v < 10.0) {
        return Err(format!("{s} is outside 0 < t < 1000%"));
    }
    Ok(v)
}

fn compare_runs(args: &CompareArgs) -> Result<()> {
    let (old_rows, old_info) = crate::report::compare::read_run(&args.old)?;
    let (new_rows, new_info) = crate::report::compare::read_run(&args.new)?;
    for c in crate::report::compare::caveats(&old_info, &new_info) {
        eprintln!("host: warning: {c}");
    }
    let th = crate::report::compare::Thresholds {
        time: args.threshold,
        accuracy_pct: args.accuracy_threshold,
        resamples: crate::analyze::BOOTSTRAP_RESAMPLES,
        judge_noisy: args.judge_noisy,
    };
    let c = crate::report::compare::compare(&old_rows, &new_rows, th);
    print!("{}", crate::report::compare::render(&c, th, args.all));
    if let Some(path) = &args.csv {
        crate::report::compare::write_csv(path, &c)
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    if c.regressed() {
        std::process::exit(3);
    }
    Ok(())
}

/// `host list`.
#[derive(Debug, Args)]
pub struct ListArgs {
    /// Also show each plugin's features and knobs.
    #[arg(short, long)]
    pub verbose: bool,
}

/// Scene selection shared by commands.
#[derive(Debug, Args, Clone, Serialize, Deserialize)]
pub struct SceneArgs {
    /// SVG file or folder of SVGs (searched recursively; repeatable). Default: the built-in
    /// assets/.
    #[arg(long, value_name = "PATH")]
    pub assets: Vec<PathBuf>,
    /// Folder of fonts for text in scenes (repeatable).
    #[arg(long = "font-dir", value_name = "DIR")]
    pub font_dirs: Vec<PathBuf>,
    /// Do not load the system's fonts.
    #[arg(long)]
    pub no_system_fonts: bool,
    /// GPU backend for GPU renderers (`vulkan`, `gl`, ...; `WGPU_BACKEND` overrides it).
    #[arg(long)]
    #[serde(default)]
    pub backend: Option<String>,
    /// Folder (besides each scene's own) that `<image href>` may read from (repeatable).
    #[arg(long = "resources", value_name = "DIR")]
    pub resource_roots: Vec<PathBuf>,
}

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
    #[arg(long, value_name = "N")]
    pub frames: Option<usize>,
    /// Dry samples per scene (a fresh prepare plus the first frame): exactly N. Default:
    /// adaptive like the wet frames (at most 30).
    #[arg(long, value_name = "N")]
    pub dry: Option<usize>,
    /// Adaptive sampling's target: the width of each series' median 95% interval relative to
    /// the median.
    #[arg(long, default_value_t = 0.02, value_name = "SHARE")]
    pub precision: f64,
    /// Frames rendered and discarded before the wet samples.
    #[arg(long, default_value_t = 5)]
    pub warmup: usize,
    /// Seconds a render job may spend sampling after its cold frame before it stops early
    /// (keeping at least 3 dry and 5 wet samples; the row says `capped (time)`); 0: no limit.
    /// Default: 1.5 s with adaptive sampling, none with `--frames`.
    #[arg(long, value_name = "S")]
    pub job_budget: Option<f64>,
    /// Longest side of the output in pixels.
    #[arg(long, default_value_t = 512)]
    pub size: u32,
    /// Set a knob on every renderer that has it: `--knob msaa=4` (repeatable).
    #[arg(long = "knob", value_name = "NAME=VALUE", value_parser = parse_knob)]
    pub knobs: Vec<(String, String)>,
    /// Time limit of one job in seconds; the worker is killed past it.
    #[arg(long, default_value_t = 30)]
    pub timeout: u64,
    /// Folder the run's results folder is created in.
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
    /// Suites to run (repeatable): `render`, `sweep` (renderers), `tessellate`, `scaling`,
    /// `tolerance` (tessellators). Default: all of them.
    #[arg(long = "suite", value_name = "SUITE", value_parser = ["render", "sweep", "tessellate", "scaling", "tolerance"])]
    pub suites: Vec<String>,
    /// Largest primitive count of the scaling suite.
    #[arg(long, default_value_t = 100_000)]
    pub scaling_max: usize,
    /// A scaling series stops climbing after the first count whose median call takes longer
    /// than this (larger counts are recorded `skipped`); 0: every count runs.
    #[arg(long, default_value_t = 40.0, value_name = "MS")]
    pub scaling_call_ms: f64,
    /// Generator layout of the scaling suite: `random` (same-size primitives at random
    /// places), `thesis` (the thesis' shrinking grid: triangles, quadratics, cubics) or
    /// `both`.
    #[arg(long, value_enum, default_value_t = ScalingLayout::Both)]
    pub scaling_layout: ScalingLayout,
    /// Timed calls per tessellation job: exactly N (within `--tess-budget-ms`). Default:
    /// adaptive, until the median's 95% interval is within `--precision` (at most 40).
    #[arg(long, value_name = "N")]
    pub tess_samples: Option<usize>,
    /// Discarded tessellation calls before the timed ones.
    #[arg(long, default_value_t = 2)]
    pub tess_warmup: usize,
    /// Milliseconds after which a tessellation job stops sampling (it takes at least 5).
    #[arg(long, default_value_t = 600)]
    pub tess_budget_ms: u64,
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
    #[arg(long, value_name = "RUN_DIR")]
    #[serde(skip)]
    pub resume: Option<PathBuf>,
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
                (None, false) => 1500,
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

/// A worker memory limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum MemoryLimit {
    /// No limit.
    Off,
    /// Bytes.
    Bytes(u64),
    /// A fraction of the machine's memory.
    Fraction(f64),
}

impl MemoryLimit {
    /// The limit in bytes on this machine.
    pub fn bytes(self, machine_memory: u64) -> Option<u64> {
        match self {
            MemoryLimit::Off => None,
            MemoryLimit::Bytes(b) => Some(b),
            MemoryLimit::Fraction(f) => Some((machine_memory as f64 * f) as u64),
        }
    }
}

fn parse_memory(s: &str) -> Result<MemoryLimit, String> {
    let t = s.trim();
    if t.eq_ignore_ascii_case("off") || t.eq_ignore_ascii_case("none") {
        return Ok(MemoryLimit::Off);
    }
    let bad = || format!("`{s}` is not a size (examples: 512M, 4G, 50%, off)");
    if let Some(p) = t.strip_suffix('%') {
        let v: f64 = p.parse().map_err(|_| bad())?;
        return if v > 0.0 && v <= 100.0 {
            Ok(MemoryLimit::Fraction(v / 100.0))
        } else {
            Err(bad())
        };
    }
    let (num, mult) = match t.char_indices().last().map(|(_, c)| c.to_ascii_uppercase()) {
        Some('K') => (&t[..t.len() - 1], 1u64 << 10),
        Some('M') => (&t[..t.len() - 1], 1 << 20),
        Some('G') => (&t[..t.len() - 1], 1 << 30),
        _ => (t, 1),
    };
    let v: f64 = num.parse().map_err(|_| bad())?;
    if v <= 0.0 || !v.is_finite() {
        return Err(bad());
    }
    Ok(MemoryLimit::Bytes((v * mult as f64) as u64))
}

/// `host scenes`.
#[derive(Debug, Args)]
pub struct ScenesArgs {
    /// Which scenes.
    #[command(flatten)]
    pub scenes: SceneArgs,
    /// Show each scene's features.
    #[arg(long)]
    pub features: bool,
}

/// `host bench-overhead`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// The scene to render. Default: the thesis' Ghostscript_Tiger.svg from ../shared/corpus.
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Longest output side in pixels.
    #[arg(long, default_value_t = 512)]
    pub size: u32,
    /// Wet frames per round.
    #[arg(long, default_value_t = 50)]
    pub frames: usize,
    /// Rounds; in-process and worker measurements alternate.
    #[arg(long, default_value_t = 5)]
    pub rounds: usize,
    /// The null plugin's file. Default: the fixture built into target/.
    #[arg(long)]
    pub null_plugin: Option<PathBuf>,
    /// Write the table as CSV here too.
    #[arg(long)]
    pub csv: Option<PathBuf>,
}

/// `host bench-tessellation`.
#[derive(Debug, Args)]
pub struct BenchTessArgs {
    /// The scene. Default: the thesis' Ghostscript_Tiger.svg from ../shared/corpus.
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Tessellation tolerance.
    #[arg(long, default_value_t = 0.1)]
    pub tolerance: f64,
    /// Timed calls per round.
    #[arg(long, default_value_t = 50)]
    pub samples: usize,
    /// Rounds; in-process and plugin measurements alternate.
    #[arg(long, default_value_t = 5)]
    pub rounds: usize,
    /// Write the table as CSV here too.
    #[arg(long)]
    pub csv: Option<PathBuf>,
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

/// `host effects`.
#[derive(Debug, Args)]
pub struct EffectsArgs {
    /// Renderer, by name or path (repeatable). Default: every renderer found.
    #[arg(short, long = "plugin", value_name = "NAME")]
    pub plugins: Vec<String>,
    /// Rounds; each renders both scenes of every pair, alternating which goes first.
    #[arg(long, default_value_t = 3)]
    pub rounds: usize,
    /// Wet frames per scene and round.
    #[arg(long, default_value_t = 20)]
    pub frames: usize,
    /// Longest output side in pixels.
    #[arg(long, default_value_t = 256)]
    pub size: u32,
    /// Shapes per scene.
    #[arg(long, default_value_t = 200)]
    pub shapes: usize,
    /// Time limit of one job in seconds.
    #[arg(long, default_value_t = 60)]
    pub timeout: u64,
    /// Folder the results folder is created in.
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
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
    #[arg(long, default_value_t = 128)]
    pub size: u32,
    /// Time limit of one job in seconds.
    #[arg(long, default_value_t = 20)]
    pub timeout: u64,
    /// Folder the results folder is created in.
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
    /// Jobs at once, one worker each (verdicts and images, nothing timed). Default: the
    /// core count.
    #[arg(long, default_value_t = default_jobs())]
    pub jobs: std::num::NonZeroUsize,
}

fn default_jobs() -> std::num::NonZeroUsize {
    std::thread::available_parallelism().unwrap_or(std::num::NonZeroUsize::MIN)
}

/// `host generate`.
#[derive(Debug, Args)]
pub struct GenerateArgs {
    /// Primitive kind.
    #[arg(long, value_enum)]
    pub kind: Primitive,
    /// How many primitives (repeatable or comma-separated: one file per count).
    #[arg(long = "count", value_delimiter = ',', required = true)]
    pub counts: Vec<usize>,
    /// Seed of positions, rotations and colours.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Layout: `random` (default) or `thesis` (the thesis' svg-generator grid).
    #[arg(long, value_enum, default_value_t = generate::Layout::Random)]
    pub layout: generate::Layout,
    /// Canvas side in pixels.
    #[arg(long, default_value_t = 512.0)]
    pub size: f64,
    /// Radius of each primitive in pixels.
    #[arg(long, default_value_t = 8.0)]
    pub scale: f64,
    /// Output file (one count) or folder (`<kind>-<count>.svg` per count).
    #[arg(short, long)]
    pub out: PathBuf,
}

/// Which generator layouts the scaling suite uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ScalingLayout {
    /// Random placement, every primitive the same size.
    Random,
    /// The thesis' shrinking grid.
    Thesis,
    /// Both, side by side.
    Both,
}

/// `host worker`.
#[derive(Debug, Args)]
pub struct WorkerArgs {
    /// The plugin file to load.
    #[arg(long)]
    pub plugin_file: PathBuf,
    /// Only load the plugin and print what it provides.
    #[arg(long)]
    pub probe: bool,
    /// Serve a monitor plugin's polls.
    #[arg(long, conflicts_with = "probe")]
    pub monitor: bool,
    /// Enter this sandbox (a JSON policy) before loading the plugin.
    #[arg(long, value_parser = parse_policy)]
    pub sandbox: Option<crate::run::sandbox::Policy>,
}

fn parse_policy(s: &str) -> Result<crate::run::sandbox::Policy, String> {
    serde_json::from_str(s).map_err(|e| format!("not a sandbox policy: {e}"))
}

fn parse_knob(s: &str) -> Result<(String, String), String> {
    let (k, v) = s
        .split_once('=')
        .ok_or_else(|| format!("`{s}` is not NAME=VALUE"))?;
    if k.is_empty() {
        return Err(format!("`{s}` has an empty knob name"));
    }
    Ok((k.to_string(), v.to_string()))
}

impl PluginArgs {
    fn discover_options(&self, files: Vec<PathBuf>) -> DiscoverOptions {
        DiscoverOptions {
            dirs: self.plugin_dirs.clone(),
            workspace: !self.no_workspace_plugins,
            files,
        }
    }

    /// Discovers and loads; plugin arguments that are paths are loaded explicitly.
    pub fn registry(&self, named: &[String]) -> Registry {
        let files: Vec<PathBuf> = named
            .iter()
            .map(PathBuf::from)
            .filter(|p| p.extension().is_some() && p.exists())
            .collect();
        let candidates = discover::discover(&self.discover_options(files));
        Registry::load_all(&candidates)
    }
}

impl SceneArgs {
    /// The scene roots: as given, or the built-in assets.
    pub fn roots(&self) -> Result<Vec<PathBuf>> {
        if !self.assets.is_empty() {
            for a in &self.assets {
                if !a.exists() {
                    bail!("assets path {} does not exist", a.display());
                }
            }
            return Ok(self.assets.clone());
        }
        let local = PathBuf::from("assets");
        if local.is_dir() {
            return Ok(vec![local]);
        }
        match discover::workspace_root() {
            Some(root) if root.join("assets").is_dir() => Ok(vec![root.join("assets")]),
            _ => bail!("no assets/ folder here or in the workspace; pass --assets PATH"),
        }
    }

    /// Scene loading options.
    pub fn options(&self) -> SceneOptions {
        SceneOptions {
            font_dirs: self.font_dirs.clone(),
            system_fonts: !self.no_system_fonts,
            resource_roots: self.resource_roots.clone(),
            ..SceneOptions::default()
        }
    }

    /// Options passed to renderers' `init` so they load the same fonts.
    pub fn init_options(&self) -> InitOptions {
        InitOptions {
            font_dirs: self
                .font_dirs
                .iter()
                .map(|d| d.to_string_lossy().into_owned().into())
                .collect(),
            system_fonts: !self.no_system_fonts,
            properties: self
                .backend
                .iter()
                .map(|b| Property::new("backend", b.as_str()))
                .collect::<Vec<Property>>()
                .into(),
        }
    }
}

/// Runs the parsed command line.
pub fn execute(cli: Cli) -> Result<()> {
    if cli.plugins.no_sandbox {
        crate::run::sandbox::disable();
    }
    crate::run::runner::set_randomize_layout(cli.plugins.randomize_layout);
    if !matches!(cli.command, Commands::Worker(_)) {
        crate::run::process::adopt_orphans();
    }
    match cli.command {
        Commands::List(args) => list(&cli.plugins, &args),
        Commands::Run(args) => run(&cli.plugins, &args),
        Commands::Sweep(mut args) => {
            args.suites = vec!["sweep".into()];
            run(&cli.plugins, &args)
        }
        Commands::Scenes(args) => scenes(&args),
        Commands::BenchOverhead(args) => crate::suite::bench::overhead(&cli.plugins, &args),
        Commands::BenchTessellation(args) => crate::suite::bench::tessellation(&cli.plugins, &args),
        Commands::Generate(args) => generate_files(&args),
        Commands::Conformance(args) => conformance(&cli.plugins, &args),
        Commands::Effects(args) => effects(&cli.plugins, &args),
        Commands::Stability(args) => stability(&cli.plugins, &args),
        Commands::Compare(args) => compare_runs(&args),
        Commands::Report(args) => {
            let info = RunInfo::read(&args.run_dir)?;
            let rows = crate::report::read_rows(&args.run_dir.join("measurements.jsonl"))?;
            let path = crate::report::html::write_report(&args.run_dir, &info, &rows)
                .with_context(|| format!("cannot write {}/report.html", args.run_dir.display()))?;
            println!("report: {}", path.display());
            Ok(())
        }
        Commands::CheckPlugin(args) => {
            if crate::suite::check::check_plugin(&args.path, args.timeout)? {
                Ok(())
            } else {
                bail!("{} does not pass its checks", args.path.display())
            }
        }
        Commands::Worker(args) if args.probe => {
            crate::run::worker::probe(&args.plugin_file, args.sandbox.as_ref())
        }
        Commands::Worker(args) if args.monitor => {
            crate::run::worker::monitor(&args.plugin_file, args.sandbox.as_ref())
        }
        Commands::Worker(args) => crate::run::worker::run(&args.plugin_file, args.sandbox.as_ref()),
    }
}

/// Runs the jobs of a tool (conformance, effects, stability): files as usual, progress and
/// status counts on the terminal; the tool prints its own tables.
fn run_tool_jobs(
    plugins: &[LoadedPlugin],
    scenes: &[plan::SceneEntry],
    jobs: &[plan::Job],
    options: RunOptions,
) -> Result<Vec<crate::measure::Row>> {
    run_tool_jobs_on(plugins, scenes, jobs, options, 1)
}

/// Forwards finished rows to the thread that reports them.
struct RowSender(std::sync::mpsc::Sender<crate::measure::Row>);

impl crate::run::event::Reporter for RowSender {
    fn event(&mut self, event: &crate::run::event::Event<'_>) {
        if let crate::run::event::Event::JobFinished { row } = event {
            let _ = self.0.send((*row).clone());
        }
    }
}

/// Runs untimed jobs on `parallel` runners at once (one worker per plugin each), jobs dealt
/// round-robin; rows are reported as they finish and returned in job order. With 1, one
/// runner in this thread, as timed suites need.
fn run_tool_jobs_on(
    plugins: &[LoadedPlugin],
    scenes: &[plan::SceneEntry],
    jobs: &[plan::Job],
    options: RunOptions,
    parallel: usize,
) -> Result<Vec<crate::measure::Row>> {
    let run_dir = options.run_dir.clone();
    let mut files_out = FileReporter::create(&run_dir)?;
    let mut terminal = TerminalReporter::quiet_summary();
    use crate::run::event::Reporter as _;
    let parallel = parallel.clamp(1, jobs.len().max(1));
    let (rows, _) = if parallel == 1 {
        let mut runner = Runner::new(plugins, scenes, options)?;
        let mut fan = Fanout(vec![&mut files_out, &mut terminal]);
        runner.run(jobs, vec![], &mut fan)
    } else {
        let mut fan = Fanout(vec![&mut files_out, &mut terminal]);
        fan.event(&crate::run::event::Event::RunStarted {
            run_dir: &run_dir,
            jobs: jobs.len(),
        });
        let (tx, rx) = std::sync::mpsc::channel();
        let mut rows = std::thread::scope(|scope| -> Result<Vec<crate::measure::Row>> {
            let mut handles = Vec::new();
            for k in 0..parallel {
                let share: Vec<plan::Job> =
                    jobs.iter().skip(k).step_by(parallel).cloned().collect();
                let (options, tx) = (options.clone(), tx.clone());
                handles.push(scope.spawn(move || -> std::io::Result<()> {
                    let mut runner = Runner::new(plugins, scenes, options)?;
                    runner.run(&share, vec![], &mut RowSender(tx));
                    Ok(())
                }));
            }
            drop(tx);
            let mut rows = Vec::with_capacity(jobs.len());
            for row in rx {
                fan.event(&crate::run::event::Event::JobFinished { row: &row });
                rows.push(row);
            }
            for h in handles {
                h.join()
                    .map_err(|_| anyhow::anyhow!("a runner thread panicked"))??;
            }
            Ok(rows)
        })?;
        rows.sort_by_key(|r| r.label.job);
        fan.event(&crate::run::event::Event::RunFinished {
            rows: &rows,
            interrupted: false,
        });
        (rows, false)
    };
    if let Some(e) = files_out.error {
        bail!("results in {} are incomplete: {e}", run_dir.display());
    }
    Ok(rows)
}

/// `run.json` of a tool run (conformance, effects, stability), state `running`.
fn tool_run_info(
    run_id: String,
    args: serde_json::Value,
    plugins: &[LoadedPlugin],
    knobs: &[(String, String)],
) -> RunInfo {
    RunInfo {
        host_cost: None,
        run_id,
        state: "running".into(),
        host_version: crate::HOST_VERSION.into(),
        abi_version: vgpu_plugin_api::ABI_VERSION.into(),
        git_revision: crate::git_revision(),
        started: chrono::Utc::now().to_rfc3339(),
        finished: None,
        command: std::env::args().collect(),
        args,
        machine: MachineInfo::collect(),
        options: Default::default(),
        plugins: plugins
            .iter()
            .flat_map(|p| plugin_records(p, knobs))
            .collect(),
        scenes: vec![],
    }
}

/// Marks a run complete in its `run.json`.
fn finish_run_info(mut info: RunInfo, run_dir: &Path) -> Result<()> {
    info.state = "complete".into();
    info.finished = Some(chrono::Utc::now().to_rfc3339());
    info.write(run_dir)?;
    Ok(())
}

fn conformance(plugin_args: &PluginArgs, args: &ConformanceArgs) -> Result<()> {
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
    eprintln!("host: {} tests; loading scenes", cases.len());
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
        sandbox: crate::run::sandbox::Setting::for_scenes(&scenes, &options),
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
    println!("{t}");
    println!(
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
        println!(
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
    println!("results: {}", run_dir.display());
    Ok(())
}

fn effects(plugin_args: &PluginArgs, args: &EffectsArgs) -> Result<()> {
    let reg = plugin_args.registry(&args.plugins);
    let renderers = reg.select(&args.plugins, crate::load::Role::Renderer)?;
    if renderers.is_empty() {
        bail!("no renderer plugins found (see `host list`)");
    }
    let (run_id, run_dir) = create_run_dir(&args.out)?;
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
                    job.label.suite = "effects".into();
                    job.label.setting = Some(format!("{}:{side}:{round}", pair.name));
                    job.label.job = crate::run::protocol::JobId(jobs.len() as u64);
                    jobs.push(job);
                }
            }
        }
    }
    let info = tool_run_info(
        run_id,
        serde_json::json!({ "rounds": args.rounds, "frames": args.frames, "size": args.size, "shapes": args.shapes }),
        &renderers,
        &[],
    );
    info.write(&run_dir)?;
    let options = RunOptions {
        timeout: Duration::from_secs(args.timeout.max(1)),
        init: InitOptions {
            system_fonts: true,
            ..Default::default()
        },
        sandbox: crate::run::sandbox::Setting::for_scenes(&scenes, &scene_options),
        scene_options,
        memory_limit: MemoryLimit::Fraction(0.5).bytes(info.machine.memory_bytes),
        ..RunOptions::new(run_dir.clone(), samples)
    };
    let rows = run_tool_jobs(&renderers, &scenes, &jobs, options)?;
    let costs = crate::suite::effects::aggregate(&rows, &pairs);
    let mut w = csv::Writer::from_path(run_dir.join("effects.csv"))?;
    for c in &costs {
        w.serialize(c)?;
    }
    w.flush()?;
    let mut t = comfy_table::Table::new();
    t.load_preset(comfy_table::presets::UTF8_FULL_CONDENSED);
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
    println!("{t}");
    println!(
        "each pair: the same {} shapes with and without the effect; {} rounds, alternating order",
        args.shapes, args.rounds
    );
    finish_run_info(info, &run_dir)?;
    println!("results: {}", run_dir.display());
    Ok(())
}

fn stability(plugin_args: &PluginArgs, args: &StabilityArgs) -> Result<()> {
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
    let (run_id, run_dir) = create_run_dir(&args.out)?;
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
                name: "stability",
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
        if job.label.suite == "render" {
            job.label.suite = "stability".into();
        }
    }
    let info = tool_run_info(
        run_id,
        serde_json::json!({ "assets": hard, "size": args.size }),
        &plugins,
        &[],
    );
    info.write(&run_dir)?;
    let options = RunOptions {
        timeout: Duration::from_secs(args.timeout.max(1)),
        init: InitOptions {
            system_fonts: true,
            ..Default::default()
        },
        save_images: true,
        accuracy: true,
        sandbox: crate::run::sandbox::Setting::for_scenes(&scenes, &scene_options),
        scene_options,
        tess_samples: 3,
        tess_budget_ms: 200,
        memory_limit: MemoryLimit::Fraction(0.5).bytes(info.machine.memory_bytes),
        ..RunOptions::new(run_dir.clone(), samples)
    };
    let rows = run_tool_jobs_on(&plugins, &scenes, &jobs, options, args.jobs.get())?;
    // Verdicts on the hard cases.
    let mut w = csv::Writer::from_path(run_dir.join("stability.csv"))?;
    w.write_record([
        "plugin",
        "role",
        "case",
        "status",
        "verdict",
        "mae",
        "differing_share",
        "area_violations",
        "area_worst_diff",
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
                .map(|a| format!("{:.4}", a.mae))
                .unwrap_or_default(),
            r.accuracy
                .as_ref()
                .map(|a| format!("{:.5}", a.differing_share))
                .unwrap_or_default(),
            r.area
                .as_ref()
                .map(|a| a.violations.to_string())
                .unwrap_or_default(),
            r.area
                .as_ref()
                .map(|a| format!("{:.6}", a.worst_diff))
                .unwrap_or_default(),
            (r.status_kind == "invalid output").to_string(),
        ])?;
        table
            .entry(r.label.scene.clone())
            .or_default()
            .insert(r.label.plugin.clone(), verdict);
    }
    // Metamorphic checks: each variant against the same plugin's base rendering.
    let mut breakdowns = Vec::new();
    for p in plugins.iter().filter_map(|p| p.renderer.as_ref()) {
        let name = p.name.to_string();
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
                        .map(|d| format!("{:.4}", d.mae))
                        .unwrap_or_default(),
                    d.as_ref()
                        .map(|d| format!("{:.5}", d.differing_share))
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
    let mut t = comfy_table::Table::new();
    t.load_preset(comfy_table::presets::UTF8_FULL_CONDENSED);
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
    println!("{t}");
    for b in &breakdowns {
        println!("{b}");
    }
    println!(
        "stable: at most {}% of pixels visibly off the reference (a channel off by more than {} of 255, at full and half resolution, unmatched one pixel away); tessellations conserve each fill's exact area within perimeter x (tolerance + 4 ulps); metamorphic: within {}% and {}% of the untransformed rendering",
        st::STABLE_PIXELS * 100.0,
        crate::analyze::image::LARGE_DIFF,
        st::META_MAE * 100.0,
        st::META_PIXELS * 100.0
    );
    finish_run_info(info, &run_dir)?;
    println!("results: {}", run_dir.display());
    Ok(())
}

fn generate_files(args: &GenerateArgs) -> Result<()> {
    let one = args.counts.len() == 1 && args.out.extension().is_some();
    if !one {
        std::fs::create_dir_all(&args.out)
            .with_context(|| format!("cannot create {}", args.out.display()))?;
    }
    for &n in &args.counts {
        let options = GenerateOptions {
            kind: args.kind,
            count: n,
            seed: args.seed,
            size: args.size,
            scale: args.scale,
            layout: args.layout,
        };
        let path = if one {
            args.out.clone()
        } else {
            args.out.join(format!("{}-{n}.svg", args.kind.name()))
        };
        std::fs::write(&path, generate::generate(&options))
            .with_context(|| format!("cannot write {}", path.display()))?;
        println!("{}", path.display());
    }
    Ok(())
}

fn list(plugin_args: &PluginArgs, args: &ListArgs) -> Result<()> {
    let reg = plugin_args.registry(&[]);
    let mut t = comfy_table::Table::new();
    t.load_preset(comfy_table::presets::UTF8_FULL_CONDENSED);
    t.set_header(["name", "role", "kind", "input", "version", "file"]);
    for p in &reg.plugins {
        let file = p.path.display().to_string();
        if let Some(r) = &p.renderer {
            t.add_row([
                r.name.to_string(),
                "renderer".into(),
                r.kind.name().into(),
                r.input.name().into(),
                r.version.to_string(),
                file.clone(),
            ]);
        }
        if let Some(tess) = &p.tessellator {
            t.add_row([
                tess.name.to_string(),
                "tessellator".into(),
                "cpu".into(),
                "scene".into(),
                tess.version.to_string(),
                file.clone(),
            ]);
        }
        if let Some(m) = &p.monitor {
            t.add_row([
                m.name.to_string(),
                "monitor".into(),
                "-".into(),
                "-".into(),
                m.version.to_string(),
                file.clone(),
            ]);
        }
    }
    if reg.plugins.is_empty() {
        println!("no plugins found (build them with `cargo build --release --workspace`)");
    } else {
        println!("{t}");
    }
    if args.verbose {
        for p in &reg.plugins {
            if let Some(r) = &p.renderer {
                println!("\n{} features: {}", r.name, r.features);
                for k in r.knobs.iter() {
                    println!(
                        "  knob {} = {} ({})  {}",
                        k.name,
                        k.kind.default_value(),
                        knob_range(&k.kind),
                        k.doc
                    );
                }
            }
            if let Some(tess) = &p.tessellator {
                println!(
                    "\n{} tessellates: fill {}, stroke {}",
                    tess.name, tess.fill, tess.stroke
                );
                for k in tess.knobs.iter() {
                    println!(
                        "  knob {} = {} ({})  {}",
                        k.name,
                        k.kind.default_value(),
                        knob_range(&k.kind),
                        k.doc
                    );
                }
            }
            if let Some(m) = &p.monitor {
                let channels: Vec<&str> = m.channels.iter().map(|c| c.as_str()).collect();
                println!(
                    "\n{} monitors: {} (suggested {} Hz: --monitor {}={}hz)",
                    m.name,
                    channels.join(", "),
                    m.default_hz,
                    m.name,
                    m.default_hz
                );
            }
        }
    }
    for r in &reg.refused {
        println!("refused: {}: {}", r.path.display(), r.error);
    }
    let not_built: Vec<_> = crate::load::discover::system_plugins()
        .into_iter()
        .filter(|p| !p.built)
        .collect();
    if !not_built.is_empty() {
        let names: Vec<&str> = not_built.iter().map(|p| p.name.as_str()).collect();
        let mut apt: Vec<&str> = not_built
            .iter()
            .flat_map(|p| p.apt.split_whitespace())
            .collect();
        apt.sort();
        apt.dedup();
        println!(
            "not built: {} (apt-get install -y {}, then host/contrib/build-system-plugins.sh; see README, More renderers)",
            names.join(", "),
            apt.join(" ")
        );
    }
    Ok(())
}

fn knob_range(kind: &vgpu_plugin_api::KnobKind) -> String {
    use vgpu_plugin_api::KnobKind as K;
    match kind {
        K::Bool { .. } => "on/off".into(),
        K::Int { choices, .. } => choices
            .iter()
            .map(|c| c.to_string())
            .collect::<Vec<_>>()
            .join("/"),
        K::Float { min, max, .. } => format!("{min} ..= {max}"),
        K::Choice { choices, .. } => choices
            .iter()
            .map(|c| c.to_string())
            .collect::<Vec<_>>()
            .join("/"),
    }
}

fn scenes(args: &ScenesArgs) -> Result<()> {
    let files = plan::scene_files(&args.scenes.roots()?);
    let entries = plan::load_scenes(&files, &args.scenes.options());
    let mut t = comfy_table::Table::new();
    t.load_preset(comfy_table::presets::UTF8_FULL_CONDENSED);
    let mut header = vec!["scene", "size", "paths", "commands", "status"];
    if args.features {
        header.push("features");
    }
    t.set_header(header);
    for e in &entries {
        let mut row = match &e.loaded {
            Ok(s) => vec![
                e.name.clone(),
                format!("{} x {}", s.scene.width, s.scene.height),
                s.scene.paths.len().to_string(),
                s.scene.commands.len().to_string(),
                "ok".to_string(),
            ],
            Err(err) => vec![
                e.name.clone(),
                "-".into(),
                "-".into(),
                "-".into(),
                format!("error: {err}"),
            ],
        };
        if args.features {
            row.push(
                e.loaded
                    .as_ref()
                    .map(|s| s.scene.features.to_string())
                    .unwrap_or_default(),
            );
        }
        t.add_row(row);
    }
    println!("{t}");
    Ok(())
}

/// A fresh results folder `<out>/<UTC timestamp>[-N]`.
pub fn create_run_dir(out: &Path) -> Result<(String, PathBuf)> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let stamp = chrono::Utc::now().format("%Y%m%d-%H%M%S").to_string();
    for n in 0..1000 {
        let id = if n == 0 {
            stamp.clone()
        } else {
            format!("{stamp}-{n}")
        };
        let dir = out.join(&id);
        match std::fs::create_dir(&dir) {
            Ok(()) => return Ok((id, dir)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e).with_context(|| format!("cannot create {}", dir.display())),
        }
    }
    bail!("cannot find a free run folder name in {}", out.display())
}

/// Reads `run.json` of a run folder.
fn run(plugin_args: &PluginArgs, given: &RunArgs) -> Result<()> {
    let resumed = match &given.resume {
        Some(dir) => {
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
    plan::check_knob_names(&plugins, &args.knobs)?;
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
        None => (create_run_dir(&args.out)?.1, None),
    };
    let mut scenes = plan::load_scenes(&files, &args.scenes.options());
    for s in &scenes {
        if let Err(e) = &s.loaded {
            eprintln!("host: {}: {e}", s.path.display());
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
        )?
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
        )?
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
                        job.label.suite = "sweep".into();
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
                    .find(|r| r.label.suite == "render" && r.scene == jobs[i].scene)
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
                name: "tessellate",
                scenes: &asset_scenes,
                settings: &[],
                measure_error: false,
            },
        ),
        (
            suites.scaling,
            plan::TessSuite {
                name: "scaling",
                scenes: &scaling_scenes,
                settings: &[],
                measure_error: false,
            },
        ),
        (
            suites.tolerance,
            plan::TessSuite {
                name: "tolerance",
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
    let plugin_list = plugins.clone();
    let renderers = plugin_list;
    let machine = MachineInfo::collect();
    let memory_limit = args.memory_limit.bytes(machine.memory_bytes);
    let (run_dir, mut info, done) = match resumed.map(|info| (run_dir.clone(), info)) {
        Some((dir, mut info)) => {
            let done = report::read_rows(&dir.join("measurements.jsonl"))?;
            for row in &done {
                let same = jobs.get(row.label.job.0 as usize).is_some_and(|j| {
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
            eprintln!(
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
            let info = new_run_info(run_id, args, machine, &renderers, &scenes)?;
            (run_dir, info, Vec::new())
        }
    };
    let sandbox = crate::run::sandbox::Setting::for_scenes(&scenes, &args.scenes.options());
    eprintln!("host: sandbox: {}", sandbox.describe());
    info.options.insert("sandbox".into(), sandbox.describe());
    info.write(&run_dir)?;
    let profile: Vec<report::ProfileLine<'_>> = scenes
        .iter()
        .map(|s| report::ProfileLine {
            scene: &s.name,
            profile: s
                .loaded
                .as_ref()
                .ok()
                .map(|l| crate::scene::profile(&l.scene)),
            features: s
                .loaded
                .as_ref()
                .map(|l| l.scene.features.names())
                .unwrap_or_default(),
        })
        .collect();
    report::write_profile_csv(&run_dir.join("profile.csv"), &profile)?;
    let interrupt = Arc::new(AtomicBool::new(false));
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
                println!("{}", cost.line());
                info.host_cost = Some(cost);
            }
            Err(e) => eprintln!("host: host cost not measured: {e:#}"),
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
    println!("report: {}", report.display());
    println!("results: {}", run_dir.display());
    if interrupted {
        eprintln!(
            "host: run interrupted; finish it with: host run --resume {}",
            run_dir.display()
        );
        std::process::exit(130);
    }
    Ok(())
}

/// The knob values as text.
fn knob_map(knobs: &[vgpu_plugin_api::KnobSetting]) -> std::collections::BTreeMap<String, String> {
    knobs
        .iter()
        .map(|k| (k.name.to_string(), k.value.to_string()))
        .collect()
}

/// One record per role a plugin plays.
fn plugin_records(p: &LoadedPlugin, overrides: &[(String, String)]) -> Vec<PluginRecord> {
    let mut out = Vec::new();
    if let Some(r) = &p.renderer {
        out.push(PluginRecord {
            name: r.name.to_string(),
            role: "renderer".into(),
            version: r.version.to_string(),
            kind: r.kind.name().into(),
            input: r.input.name().into(),
            path: p.path.clone(),
            features: r.features.names(),
            knobs: knob_map(&plan::knob_settings(r, overrides).unwrap_or_default()),
            device: Default::default(),
        });
    }
    if let Some(t) = &p.tessellator {
        let mut features = vec![];
        if t.fill {
            features.push("fill".to_string());
        }
        if t.stroke {
            features.push("stroke".to_string());
        }
        out.push(PluginRecord {
            name: t.name.to_string(),
            role: "tessellator".into(),
            version: t.version.to_string(),
            kind: "cpu".into(),
            input: "scene".into(),
            path: p.path.clone(),
            features,
            knobs: knob_map(&plan::tess_knob_settings(t, overrides).unwrap_or_default()),
            device: Default::default(),
        });
    }
    out
}

/// A knob's default as the sweep writes its values (`on`, `4`, `area`, `0.1`).
fn knob_default_text(kind: &vgpu_plugin_api::KnobKind) -> String {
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

/// The tolerances of the tolerance sweep.
pub const TOLERANCE_SWEEP: [f64; 7] = [1.0, 0.5, 0.25, 0.1, 0.05, 0.01, 0.001];

/// Primitive counts of the scaling suite: a low series 1..1000 and a high series 1000..max,
/// log-spaced (1, 2, 5 per decade).
pub fn scaling_counts(max: usize) -> Vec<usize> {
    let mut out = vec![];
    let mut decade = 1usize;
    while decade <= max {
        for m in [1, 2, 5] {
            let n = decade * m;
            if n <= max {
                out.push(n);
            }
        }
        decade *= 10;
    }
    out
}

/// Generates scenes of each kind and count into `dir` and loads them into `scenes`; returns
/// their indices.
fn generated_scenes(
    dir: &Path,
    counts: &[usize],
    kinds: &[(Primitive, generate::Layout)],
    seed: u64,
    scene_args: &SceneArgs,
    scenes: &mut Vec<plan::SceneEntry>,
) -> Result<Vec<usize>> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let mut files = vec![];
    let mut meta = vec![];
    for &(kind, layout) in kinds {
        let mut seen = std::collections::BTreeSet::new();
        for &n in counts {
            // The thesis grid draws floor(sqrt n)^2: counts that draw the same are one scene.
            let drawn = layout.drawn(n);
            if drawn == 0 || !seen.insert(drawn) {
                continue;
            }
            let label = plan::primitive_label(kind, layout);
            let path = dir.join(format!("{label}-{drawn}.svg"));
            let options = GenerateOptions {
                layout,
                ..GenerateOptions::new(kind, drawn, seed)
            };
            std::fs::write(&path, generate::generate(&options))
                .with_context(|| format!("cannot write {}", path.display()))?;
            let name = format!(
                "{}/{label}-{drawn}.svg",
                dir.file_name().unwrap_or_default().to_string_lossy(),
            );
            files.push((name, path));
            meta.push((kind, drawn, layout));
        }
    }
    let first = scenes.len();
    let mut loaded = plan::load_scenes(&files, &scene_args.options());
    for (entry, m) in loaded.iter_mut().zip(meta) {
        entry.generated = Some(m);
    }
    scenes.extend(loaded);
    Ok((first..scenes.len()).collect())
}

fn new_run_info(
    run_id: String,
    args: &RunArgs,
    machine: MachineInfo,
    renderers: &[crate::load::LoadedPlugin],
    scenes: &[plan::SceneEntry],
) -> Result<RunInfo> {
    Ok(RunInfo {
        host_cost: None,
        run_id,
        state: "running".into(),
        host_version: crate::HOST_VERSION.into(),
        abi_version: vgpu_plugin_api::ABI_VERSION.into(),
        git_revision: crate::git_revision(),
        started: chrono::Utc::now().to_rfc3339(),
        finished: None,
        command: std::env::args().collect(),
        args: serde_json::to_value(args)?,
        machine,
        options: [
            (
                "frames",
                args.frames.map_or_else(
                    || format!("adaptive (at most 200, {} precision)", args.precision),
                    |n| n.to_string(),
                ),
            ),
            (
                "dry",
                args.dry
                    .map_or_else(|| "adaptive (at most 30)".to_string(), |n| n.to_string()),
            ),
            ("warmup", args.warmup.to_string()),
            ("size", args.size.to_string()),
            ("timeout_s", args.timeout.to_string()),
        ]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect(),
        plugins: renderers
            .iter()
            .flat_map(|p| plugin_records(p, &args.knobs))
            .collect(),
        scenes: scenes
            .iter()
            .map(|s| SceneRecord {
                name: s.name.clone(),
                path: s.path.clone(),
                status: match &s.loaded {
                    Ok(_) => "ok".into(),
                    Err(e) => format!("error: {e}"),
                },
                features: s
                    .loaded
                    .as_ref()
                    .map(|l| l.scene.features.names())
                    .unwrap_or_default(),
                paths: s.loaded.as_ref().map(|l| l.scene.paths.len()).unwrap_or(0),
                commands: s
                    .loaded
                    .as_ref()
                    .map(|l| l.scene.commands.len())
                    .unwrap_or(0),
                size: s
                    .loaded
                    .as_ref()
                    .ok()
                    .map(|l| (l.scene.width, l.scene.height)),
            })
            .collect(),
    })
}
