//! The command line: every flag with its docs, and the glue that turns parsed flags into the
//! pipeline's objects.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use anyhow::{bail, Context, Result};
use clap::{Args, Parser, Subcommand};
use serde::{Deserialize, Serialize};
use vgpu_plugin_api::{InitOptions, Property};

use crate::discover::{self, DiscoverOptions};
use crate::event::Fanout;
use crate::load::{Registry, Role};
use crate::machine::MachineInfo;
use crate::plan::{self, PlanOptions};
use crate::protocol::SampleCounts;
use crate::report::{self, FileReporter, PluginRecord, RunInfo, SceneRecord, TerminalReporter};
use crate::runner::{RunOptions, Runner};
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
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Commands {
    /// List every plugin found, and every file refused with the reason.
    List(ListArgs),
    /// Run the renderer suite: init, cold, dry, wet and readback timings per scene.
    Run(RunArgs),
    /// List the scenes of an assets folder with what each uses.
    Scenes(ScenesArgs),
    /// Measure the host's own cost: resvg in-process vs through the worker, and a null plugin.
    BenchOverhead(BenchArgs),
    /// Internal: the worker process that runs one plugin.
    #[command(hide = true)]
    Worker(WorkerArgs),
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
    /// Wet frames measured per scene (frames after prepare).
    #[arg(long, default_value_t = 50)]
    pub frames: usize,
    /// Dry samples per scene (a fresh prepare plus the first frame).
    #[arg(long, default_value_t = 10)]
    pub dry: usize,
    /// Frames rendered and discarded before the wet samples.
    #[arg(long, default_value_t = 5)]
    pub warmup: usize,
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
    /// Do not write each job's last frame to images/.
    #[arg(long)]
    pub no_images: bool,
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

/// `host worker`.
#[derive(Debug, Args)]
pub struct WorkerArgs {
    /// The plugin file to load.
    #[arg(long)]
    pub plugin_file: PathBuf,
    /// Only load the plugin and print what it provides.
    #[arg(long)]
    pub probe: bool,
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
            properties: Vec::<Property>::new().into(),
        }
    }
}

/// Runs the parsed command line.
pub fn execute(cli: Cli) -> Result<()> {
    match cli.command {
        Commands::List(args) => list(&cli.plugins, &args),
        Commands::Run(args) => run(&cli.plugins, &args),
        Commands::Scenes(args) => scenes(&args),
        Commands::BenchOverhead(args) => crate::bench::overhead(&cli.plugins, &args),
        Commands::Worker(args) if args.probe => crate::worker::probe(&args.plugin_file),
        Commands::Worker(args) => crate::worker::run(&args.plugin_file),
    }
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
        }
    }
    for r in &reg.refused {
        println!("refused: {}: {}", r.path.display(), r.error);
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
fn read_run_info(dir: &Path) -> Result<RunInfo> {
    let path = dir.join("run.json");
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("cannot read {}", path.display()))?;
    serde_json::from_str(&text)
        .with_context(|| format!("{} is not a vgpu-bench run.json", path.display()))
}

fn run(plugin_args: &PluginArgs, given: &RunArgs) -> Result<()> {
    let resumed = match &given.resume {
        Some(dir) => {
            let info = read_run_info(dir)?;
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
    let renderers = reg.select(&args.plugins, Role::Renderer)?;
    if renderers.is_empty() {
        bail!("no renderer plugins found (build them with `cargo build --release --workspace`, or see `host list`)");
    }
    let roots = args.scenes.roots()?;
    let files = plan::scene_files(&roots);
    if files.is_empty() {
        bail!("no .svg files in {roots:?}");
    }
    let scenes = plan::load_scenes(&files, &args.scenes.options());
    for s in &scenes {
        if let Err(e) = &s.loaded {
            eprintln!("host: {}: {e}", s.path.display());
        }
    }
    let plan_options = PlanOptions {
        size: args.size.max(1),
        knobs: args.knobs.clone(),
    };
    let jobs = plan::plan(&renderers, &scenes, &plan_options)?;
    let machine = MachineInfo::collect();
    let memory_limit = args.memory_limit.bytes(machine.memory_bytes);
    let (run_dir, mut info, done) = match resumed {
        Some((dir, mut info, _)) => {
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
            let (run_id, run_dir) = create_run_dir(&args.out)?;
            let info = new_run_info(run_id, args, machine, &renderers, &scenes)?;
            (run_dir, info, Vec::new())
        }
    };
    info.write(&run_dir)?;
    let interrupt = Arc::new(AtomicBool::new(false));
    {
        let flag = interrupt.clone();
        // A second Ctrl-C while the first is being handled ends the host at once.
        let _ = ctrlc::set_handler(move || {
            if flag.swap(true, Ordering::SeqCst) {
                std::process::exit(130);
            }
        });
    }
    let options = RunOptions {
        samples: SampleCounts {
            dry: args.dry,
            warmup: args.warmup,
            wet: args.frames.max(1),
            readback: 5,
        },
        timeout: Duration::from_secs(args.timeout.max(1)),
        init: args.scenes.init_options(),
        run_dir: run_dir.clone(),
        save_images: !args.no_images,
        memory_limit,
        interrupt,
    };
    let mut files_out = FileReporter::resume(&run_dir, &done)?;
    let mut terminal = TerminalReporter::new();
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

fn new_run_info(
    run_id: String,
    args: &RunArgs,
    machine: MachineInfo,
    renderers: &[crate::load::LoadedPlugin],
    scenes: &[plan::SceneEntry],
) -> Result<RunInfo> {
    Ok(RunInfo {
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
            ("frames", args.frames.to_string()),
            ("dry", args.dry.to_string()),
            ("warmup", args.warmup.to_string()),
            ("size", args.size.to_string()),
            ("timeout_s", args.timeout.to_string()),
        ]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect(),
        plugins: renderers
            .iter()
            .map(|p| {
                let r = p.renderer.as_ref().expect("renderers only");
                let knobs = plan::knob_settings(r, &args.knobs).unwrap_or_default();
                PluginRecord {
                    name: r.name.to_string(),
                    version: r.version.to_string(),
                    kind: r.kind.name().into(),
                    input: r.input.name().into(),
                    path: p.path.clone(),
                    features: r.features.names(),
                    knobs: knobs
                        .iter()
                        .map(|k| (k.name.to_string(), k.value.to_string()))
                        .collect(),
                    device: Default::default(),
                }
            })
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
