//! The command line: the top-level flags, the subcommands and the dispatch to each suite (whose
//! options live with the suite) or to a small command in [`commands`]. No suite logic here.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::{Args, Parser, Subcommand};

use crate::report::RunInfo;
use crate::scene::generate::{self, Primitive};

pub mod commands;

use crate::suite::bench::{BenchArgs, BenchTessArgs};
use crate::suite::conformance::ConformanceArgs;
use crate::suite::effects::EffectsArgs;
use crate::suite::options::*;
use crate::suite::stability::StabilityArgs;
use crate::suite::standard::RunArgs;
use crate::suite::Outcome;
use commands::*;

/// Benchmarks 2D vector renderers and tessellators loaded as plugins.
#[derive(Debug, Parser)]
#[command(name = "host", version, about, long_about = None)]
pub struct Cli {
    /// Where plugins are looked for.
    #[command(flatten)]
    pub plugins: PluginArgs,
    /// No progress (no bar, no per-job lines) and no notes on stderr: results and errors only.
    #[arg(short, long, global = true, conflicts_with = "verbose")]
    pub quiet: bool,
    /// More: the per-job lines on a terminal too, with full statuses (`host list -v`: each
    /// renderer's features and knobs).
    #[arg(short, long, global = true)]
    pub verbose: bool,
    /// What to do.
    #[command(subcommand)]
    pub command: Commands,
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
    /// Render one scene to a PNG with one renderer; `--diff` adds the reference, a diff and
    /// the error figures.
    Render(crate::suite::render::RenderArgs),
    /// What each effect costs: scene pairs identical but for one effect, frame-time ratios.
    Effects(EffectsArgs),
    /// Hard cases and metamorphic checks: what stays stable, and where each plugin breaks.
    Stability(StabilityArgs),
    /// What changed between two runs: real slowdowns and speedups (not noise), broken and
    /// fixed jobs, lost accuracy. Exits 3 when something got worse.
    Compare(CompareArgs),
    /// Write (again) a run folder's self-contained `report.html`.
    Report(ReportArgs),
    /// One run folder from the shards of one plan (`host run --partition K/N`), from one
    /// machine or several (side by side).
    Merge(crate::suite::merge::MergeArgs),
    /// Check a plugin file against the contract: loading, then one tiny scene per feature
    /// (declared ones must render close to the reference); exit 0 only when it passes.
    CheckPlugin(CheckPluginArgs),
    /// Whether this machine is steady enough now to time on and compare runs: its core's
    /// speed, the hypervisor's steal and other processes, watched for a few seconds; exit 4
    /// when not.
    CheckMachine(crate::suite::machine_check::CheckMachineArgs),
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
    #[arg(long, default_value_t = 30, value_parser = parse_seconds)]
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
    /// The baseline run: a folder, or a run's name in `--results` (`latest`, a `--name`).
    pub old: PathBuf,
    /// The run folder to judge against it (a folder, or a run's name in `--results`).
    pub new: PathBuf,
    /// Another run of the baseline, the same command at another time (repeatable): its rows
    /// join OLD's as sittings (see `host run --sittings`), so that intervals span what
    /// repeats between runs.
    #[arg(long, value_name = "RUN")]
    pub also_old: Vec<PathBuf>,
    /// Another run of the judged side, as `--also-old` (repeatable).
    #[arg(long, value_name = "RUN")]
    pub also_new: Vec<PathBuf>,
    /// Relative change of a median that counts: `5%` or `0.05`.
    #[arg(long, default_value = "5%", value_parser = parse_fraction)]
    pub threshold: f64,
    /// Increase of the mean error vs the reference that counts, in percentage points of full
    /// scale.
    #[arg(long, default_value_t = 0.05, value_parser = parse_positive)]
    pub accuracy_threshold: f64,
    /// Show every compared timing, not only the changed ones.
    #[arg(long)]
    pub all: bool,
    /// Judge rows measured under interference too (by default a `noisy` row is never
    /// called slower or faster).
    #[arg(long)]
    pub judge_noisy: bool,
    /// Judge each timing's ratio as measured. By default it is divided by the two rows' gauge
    /// ratio of the worker's core first (at equal core speed; see the README's Noise).
    #[arg(long)]
    pub raw_speed: bool,
    /// Print one JSON document instead of the text (see the README's "Machine-readable
    /// output").
    #[arg(long)]
    pub json: bool,
    /// Where run names (`latest`, a `--name`) are looked up when OLD or NEW is not a folder.
    #[arg(long, default_value = "results", value_name = "DIR")]
    pub results: PathBuf,
    /// Also write the comparison as an HTML page: the new run's facts, the changes, and a
    /// plot of every timing's new/old ratio with its interval.
    #[arg(long, value_name = "FILE")]
    pub report: Option<PathBuf>,
    /// Also write the comparison to this CSV file: every timing, status change, accuracy
    /// pair and one-sided job.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
}

/// `host list`.
#[derive(Debug, Args)]
pub struct ListArgs {
    /// Print one JSON document instead of the table (see the README's "Machine-readable
    /// output").
    #[arg(long)]
    pub json: bool,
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
    /// Print one JSON document instead of the table (see the README's "Machine-readable
    /// output").
    #[arg(long)]
    pub json: bool,
}

/// `host generate`.
#[derive(Debug, Args)]
pub struct GenerateArgs {
    /// Primitive kind.
    #[arg(long, value_enum)]
    pub kind: Primitive,
    /// How many primitives (repeatable or comma-separated: one file per count).
    #[arg(long = "count", value_delimiter = ',', required = true, value_parser = parse_count)]
    pub counts: Vec<usize>,
    /// Seed of positions, rotations and colours.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Layout: `random` (default) or `thesis` (the thesis' svg-generator grid).
    #[arg(long, value_enum, default_value_t = generate::Layout::Random)]
    pub layout: generate::Layout,
    /// Canvas side in pixels.
    #[arg(long, default_value_t = 512.0, value_parser = parse_positive)]
    pub size: f64,
    /// Radius of each primitive in pixels.
    #[arg(long, default_value_t = 8.0, value_parser = parse_positive)]
    pub scale: f64,
    /// Output file (one count) or folder (`<kind>-<count>.svg` per count).
    #[arg(short, long)]
    pub out: PathBuf,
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

/// Runs the parsed command line.
pub fn execute(cli: Cli) -> Result<Outcome> {
    if cli.plugins.no_sandbox {
        crate::run::sandbox::disable();
    }
    crate::out::set_verbosity(match (cli.quiet, cli.verbose) {
        (true, _) => 0,
        (false, false) => 1,
        (false, true) => 2,
    });
    crate::run::process::child::set_randomize_layout(cli.plugins.randomize_layout);
    if !matches!(cli.command, Commands::Worker(_)) {
        crate::run::process::adopt_orphans();
    }
    let done = |r: Result<()>| r.map(|()| Outcome::Done);
    match cli.command {
        Commands::List(args) => done(list(&cli.plugins, &args, cli.verbose)),
        Commands::Run(args) => crate::suite::standard::run(&cli.plugins, &args),
        Commands::Sweep(mut args) => {
            args.suites = vec!["sweep".into()];
            crate::suite::standard::run(&cli.plugins, &args)
        }
        Commands::Scenes(args) => done(scenes(&args)),
        Commands::BenchOverhead(args) => done(crate::suite::bench::overhead(&cli.plugins, &args)),
        Commands::BenchTessellation(args) => {
            done(crate::suite::bench::tessellation(&cli.plugins, &args))
        }
        Commands::Generate(args) => done(generate_files(&args)),
        Commands::Render(args) => done(crate::suite::render::run(&cli.plugins, &args)),
        Commands::Conformance(args) => crate::suite::conformance::run(&cli.plugins, &args),
        Commands::Effects(args) => done(crate::suite::effects::run(&cli.plugins, &args)),
        Commands::Stability(args) => done(crate::suite::stability::run(&cli.plugins, &args)),
        Commands::Compare(args) => compare_runs(&args),
        Commands::Merge(args) => crate::suite::merge::run(&args),
        Commands::Report(args) => {
            let info = RunInfo::read(&args.run_dir)?;
            let rows = crate::report::read_rows(&args.run_dir.join("measurements.jsonl"))?;
            // The plots that come from the rows alone are drawn again too.
            crate::report::charts::write_run_charts(&args.run_dir, &rows)
                .and_then(|()| crate::report::sweep::write_sweep(&args.run_dir, &rows))
                .with_context(|| format!("cannot write {}/plots", args.run_dir.display()))?;
            let path = crate::report::html::write_report(&args.run_dir, &info, &rows)
                .with_context(|| format!("cannot write {}/report.html", args.run_dir.display()))?;
            crate::outln!("report: {}", path.display());
            Ok(Outcome::Done)
        }
        Commands::CheckPlugin(args) => {
            if crate::suite::check::check_plugin(&args.path, args.timeout)? {
                Ok(Outcome::Done)
            } else {
                bail!("{} does not pass its checks", args.path.display())
            }
        }
        Commands::CheckMachine(args) => crate::suite::machine_check::run(&args),
        Commands::Worker(args) if args.probe => done(crate::run::worker::probe(
            &args.plugin_file,
            args.sandbox.as_ref(),
        )),
        Commands::Worker(args) if args.monitor => done(crate::run::worker::monitor(
            &args.plugin_file,
            args.sandbox.as_ref(),
        )),
        Commands::Worker(args) => done(crate::run::worker::run(
            &args.plugin_file,
            args.sandbox.as_ref(),
        )),
    }
}
