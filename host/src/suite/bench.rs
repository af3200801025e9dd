//! `host bench-overhead`: what the host itself costs.
//!
//! Side by side in one run, alternating round by round: resvg rendering a scene directly in
//! this process, the same through the resvg plugin in a worker (the `host run` path), and the
//! null plugin whose calls do nothing (the per-frame cost of the ABI call and the timer).

use crate::report::HostCost;
use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::Args;

use crate::load::LoadedPlugin;
use crate::run::plan::{self, PlanOptions};
use crate::run::protocol::SampleCounts;
use crate::run::runner::{RunOptions, Runner};
use crate::scene::SceneOptions;
use crate::suite::options::*;

use std::time::Instant;

use crate::analyze::{estimate, quantile};
use crate::load::discover::{workspace_root, FIXTURE_PREFIX};
use crate::load::{self, Role};
use crate::run::event::{Event, Reporter};
use crate::run::plan::SceneEntry;
use crate::scene;

struct Silent;

impl Reporter for Silent {
    fn event(&mut self, _: &Event<'_>) {}
}

/// Wet-frame median (ns) of resvg rendering `svg` in this process, as the plugin does.
fn direct_round(
    svg: &[u8],
    base: &std::path::Path,
    width: u32,
    height: u32,
    warmup: usize,
    frames: usize,
) -> Result<f64> {
    let mut db = usvg::fontdb::Database::new();
    db.load_system_fonts();
    crate::scene::fill_missing_generics(&mut db);
    let opt = usvg::Options {
        resources_dir: Some(base.to_path_buf()),
        fontdb: std::sync::Arc::new(db),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_data(svg, &opt).context("parse scene")?;
    let mut pixmap = resvg::tiny_skia::Pixmap::new(width, height).context("pixmap")?;
    let size = tree.size();
    let ts = resvg::tiny_skia::Transform::from_scale(
        width as f32 / size.width(),
        height as f32 / size.height(),
    );
    let mut frame = || {
        pixmap.fill(resvg::tiny_skia::Color::TRANSPARENT);
        resvg::render(&tree, ts, &mut pixmap.as_mut());
    };
    for _ in 0..warmup {
        frame();
    }
    let mut samples = Vec::with_capacity(frames);
    for _ in 0..frames {
        let t = Instant::now();
        frame();
        samples.push(t.elapsed().as_nanos() as f64);
    }
    Ok(estimate(&samples).expect("frames > 0").median)
}

/// Wet-frame median and cold frame (ns) of `plugin` rendering the scene through a worker,
/// sandboxed or not.
fn worker_round(
    plugin: &LoadedPlugin,
    scenes: &[SceneEntry],
    size: u32,
    samples: SampleCounts,
    sandboxed: bool,
) -> Result<(f64, f64)> {
    let plugins = std::slice::from_ref(plugin);
    let jobs = plan::plan_render(
        plugins,
        scenes,
        &PlanOptions {
            size,
            knobs: vec![],
        },
    )?;
    let dir = tempfile::tempdir()?;
    let options = RunOptions {
        timeout: std::time::Duration::from_secs(120),
        sandbox: if sandboxed {
            crate::run::plan::sandbox_for(scenes, &SceneOptions::default())
        } else {
            crate::run::sandbox::Setting::Off
        },
        ..RunOptions::new(dir.path().to_path_buf(), samples)
    };
    let (rows, _) = Runner::new(plugins, scenes, options)?.run(&jobs, vec![], &mut Silent);
    let row = &rows[0];
    match (&row.wet, row.cold_render_ns) {
        (Some(e), Some(cold)) if row.is_ok() => Ok((e.median, cold as f64)),
        _ => bail!("{} failed: {}", row.label.plugin, row.status),
    }
}

fn null_plugin_path(explicit: &Option<PathBuf>) -> Result<PathBuf> {
    if let Some(p) = explicit {
        return Ok(p.clone());
    }
    let exe_dir = std::env::current_exe()?.parent().map(PathBuf::from);
    let mut dirs: Vec<PathBuf> = exe_dir.into_iter().collect();
    if let Some(root) = workspace_root() {
        dirs.push(root.join("target/release"));
        dirs.push(root.join("target/debug"));
    }
    let name = format!("{FIXTURE_PREFIX}null.so");
    dirs.iter()
        .map(|d| d.join(&name))
        .find(|p| p.is_file())
        .with_context(|| format!("{name} not found; build the workspace (`cargo build --release --workspace`) or pass --null-plugin"))
}

/// The scene given, or the thesis' Ghostscript_Tiger.svg from ../shared/corpus.
fn tiger_or(scene: &Option<PathBuf>) -> Result<PathBuf> {
    match scene {
        Some(p) => Ok(p.clone()),
        None => workspace_root()
            .map(|r| r.join("../shared/corpus/thesis/Ghostscript_Tiger.svg"))
            .filter(|p| p.is_file())
            .context("Ghostscript_Tiger.svg not found in ../shared/corpus/thesis; pass --scene"),
    }
}

impl HostCost {
    /// One line for the terminal.
    pub fn line(&self) -> String {
        let mut l = format!(
            "host cost in this run: null plugin {:.1} ns per frame (an ABI call), {:.2} ms per job round trip through a worker",
            self.null_frame_ns, self.job_round_trip_ms
        );
        if let (Some(r), Some(s)) = (self.resvg_worker_ratio, &self.scene) {
            l += &format!(", resvg worker / in-process {r:.3} on {s}");
        }
        l
    }
}

/// Records when each job started and finished.
struct Clock(Vec<(Option<Instant>, Option<Instant>)>);

impl Reporter for Clock {
    fn event(&mut self, e: &Event<'_>) {
        match e {
            Event::JobStarted { .. } => self.0.push((Some(Instant::now()), None)),
            Event::JobFinished { .. } => {
                if let Some(last) = self.0.last_mut() {
                    last.1 = Some(Instant::now());
                }
            }
            _ => {}
        }
    }
}

/// Measures [`HostCost`] with the null fixture (required) and resvg on the thesis' tiger
/// (when both are there): a few seconds.
pub fn host_cost(reg: &load::Registry) -> Result<HostCost> {
    let null_path = null_plugin_path(&None)?;
    let null = load::load(&crate::load::discover::PluginCandidate {
        path: std::fs::canonicalize(&null_path)?,
        origin: crate::load::discover::Origin::Explicit,
    })
    .with_context(|| format!("cannot load {}", null_path.display()))?;
    let tiger = tiger_or(&None).ok();
    let scene_path = match &tiger {
        Some(t) => t.clone(),
        None => workspace_root()
            .map(|r| r.join("assets/shapes.svg"))
            .context("no scene to measure on")?,
    };
    let name = scene_path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let options = SceneOptions {
        system_fonts: true,
        ..SceneOptions::default()
    };
    let scenes = plan::load_scenes(&[(name.clone(), scene_path.clone())], &options);
    let fixed = |wet: usize| SampleCounts {
        dry: 1,
        warmup: 5,
        wet,
        readback: 1,
        budget_ms: 0,
        target_ci: 0.0,
    };
    let (null_frame_ns, _) = worker_round(&null, &scenes, 256, fixed(200), true)?;
    // Two null jobs in one runner: the second's wall time is the round trip of a job.
    let twice = plan::load_scenes(
        &[
            (name.clone(), scene_path.clone()),
            (name.clone(), scene_path.clone()),
        ],
        &options,
    );
    let plugins = std::slice::from_ref(&null);
    let jobs = plan::plan_render(
        plugins,
        &twice,
        &PlanOptions {
            size: 64,
            knobs: vec![],
        },
    )?;
    let dir = tempfile::tempdir()?;
    let samples = SampleCounts {
        dry: 0,
        warmup: 0,
        wet: 1,
        readback: 1,
        budget_ms: 0,
        target_ci: 0.0,
    };
    let run_options = RunOptions {
        timeout: std::time::Duration::from_secs(60),
        scene_options: options.clone(),
        sandbox: crate::run::plan::sandbox_for(&twice, &options),
        ..RunOptions::new(dir.path().to_path_buf(), samples)
    };
    let mut clock = Clock(Vec::new());
    Runner::new(plugins, &twice, run_options)?.run(&jobs, vec![], &mut clock);
    let job_round_trip_ms = match clock.0.get(1) {
        Some((Some(a), Some(b))) => b.duration_since(*a).as_secs_f64() * 1e3,
        _ => bail!("the null plugin's jobs did not finish"),
    };
    let resvg = reg
        .select(&["resvg".to_string()], Role::Renderer)
        .ok()
        .map(|mut v| v.remove(0));
    let resvg_worker_ratio = match (&resvg, &tiger) {
        (Some(resvg), Some(_)) => {
            let loaded = scenes[0]
                .loaded
                .as_ref()
                .map_err(|e| anyhow::anyhow!("{}: {e}", scene_path.display()))?;
            let (w, h) = scene::profile::output_size(&loaded.scene, 512);
            let svg = std::fs::read(&scene_path)?;
            let base = scene_path.parent().map(PathBuf::from).unwrap_or_default();
            let mut ratios = Vec::new();
            // Three interleaved rounds of 15 frames each way; the median ratio.
            for _ in 0..3 {
                let d = direct_round(&svg, &base, w, h, 5, 15)?;
                let (wk, _) = worker_round(resvg, &scenes, 512, fixed(15), true)?;
                ratios.push(wk / d);
            }
            ratios.sort_by(f64::total_cmp);
            Some(ratios[1])
        }
        _ => None,
    };
    Ok(HostCost {
        null_frame_ns,
        job_round_trip_ms,
        scene: resvg_worker_ratio.map(|_| name),
        resvg_worker_ratio,
    })
}

/// Runs the benchmark and prints the table.
pub fn overhead(plugin_args: &PluginArgs, args: &BenchArgs) -> Result<()> {
    let scene_path = tiger_or(&args.scene)?;
    let reg = plugin_args.registry(&[]);
    let resvg = reg
        .select(&["resvg".to_string()], Role::Renderer)?
        .remove(0);
    let null_path = null_plugin_path(&args.null_plugin)?;
    let null = load::load(&crate::load::discover::PluginCandidate {
        path: std::fs::canonicalize(&null_path)?,
        origin: crate::load::discover::Origin::Explicit,
    })
    .with_context(|| format!("cannot load {}", null_path.display()))?;
    let name = scene_path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let scenes = plan::load_scenes(
        &[(name.clone(), scene_path.clone())],
        &SceneOptions {
            system_fonts: true,
            ..SceneOptions::default()
        },
    );
    let loaded = scenes[0]
        .loaded
        .as_ref()
        .map_err(|e| anyhow::anyhow!("{}: {e}", scene_path.display()))?;
    let (w, h) = scene::profile::output_size(&loaded.scene, args.size);
    let svg = std::fs::read(&scene_path)?;
    let base = scene_path.parent().map(PathBuf::from).unwrap_or_default();
    let samples = SampleCounts {
        dry: 1,
        warmup: 5,
        wet: args.frames.max(1),
        readback: 1,
        budget_ms: 0,
        target_ci: 0.0,
    };
    crate::outln!(
        "scene {name} at {w}x{h}, {} wet frames per round, {} rounds",
        samples.wet,
        args.rounds
    );
    let sandbox = crate::run::plan::sandbox_for(&scenes, &SceneOptions::default());
    let sandboxed = sandbox.policy().is_some();
    crate::outln!("sandbox: {}", sandbox.describe());
    let mut t = crate::report::terminal::new_table();
    let mut header = vec![
        "round",
        "in-process ms",
        "worker ms",
        "ratio",
        "null plugin ns/frame",
    ];
    if sandboxed {
        header.extend([
            "unconfined worker ms",
            "sandbox ratio",
            "cold ms (boxed / not)",
        ]);
    }
    t.set_header(header);
    let (mut direct, mut worker, mut nulls, mut ratios) = (vec![], vec![], vec![], vec![]);
    let (mut free, mut box_ratios, mut colds, mut free_colds) = (vec![], vec![], vec![], vec![]);
    let mut csv_rows = vec![];
    for round in 0..args.rounds.max(1) {
        let d = direct_round(&svg, &base, w, h, samples.warmup, samples.wet)?;
        let (wk, cold) = worker_round(&resvg, &scenes, args.size, samples, sandboxed)?;
        let (n, _) = worker_round(&null, &scenes, args.size, samples, sandboxed)?;
        let mut line = vec![
            round.to_string(),
            format!("{:.3}", d / 1e6),
            format!("{:.3}", wk / 1e6),
            format!("{:.4}", wk / d),
            format!("{n:.0}"),
        ];
        let mut record = vec![
            round.to_string(),
            d.to_string(),
            wk.to_string(),
            (wk / d).to_string(),
            n.to_string(),
        ];
        if sandboxed {
            // The same worker path unconfined, in the same round.
            let (f, free_cold) = worker_round(&resvg, &scenes, args.size, samples, false)?;
            line.extend([
                format!("{:.3}", f / 1e6),
                format!("{:.4}", wk / f),
                format!("{:.3} / {:.3}", cold / 1e6, free_cold / 1e6),
            ]);
            record.extend([f.to_string(), (wk / f).to_string()]);
            free.push(f);
            box_ratios.push(wk / f);
            colds.push(cold);
            free_colds.push(free_cold);
        }
        t.add_row(line);
        csv_rows.push(record);
        direct.push(d);
        worker.push(wk);
        nulls.push(n);
        ratios.push(wk / d);
    }
    let med = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        quantile(v, 0.5)
    };
    let (d, wk, n, r) = (
        med(&mut direct),
        med(&mut worker),
        med(&mut nulls),
        med(&mut ratios),
    );
    let mut line = vec![
        "median".into(),
        format!("{:.3}", d / 1e6),
        format!("{:.3}", wk / 1e6),
        format!("{r:.4}"),
        format!("{n:.0}"),
    ];
    let sandbox_ratio = sandboxed.then(|| {
        let (f, b, c, fc) = (
            med(&mut free),
            med(&mut box_ratios),
            med(&mut colds),
            med(&mut free_colds),
        );
        line.extend([
            format!("{:.3}", f / 1e6),
            format!("{b:.4}"),
            format!("{:.3} / {:.3}", c / 1e6, fc / 1e6),
        ]);
        b
    });
    t.add_row(line);
    crate::outln!("{t}");
    let verdict = if r <= 1.05 { "within" } else { "OVER" };
    crate::outln!(
        "worker / in-process wet-frame median ratio: {r:.4} ({verdict} the 1.05 target); null plugin: {n:.0} ns per frame"
    );
    if let Some(b) = sandbox_ratio {
        crate::outln!("sandboxed / unconfined worker wet-frame median ratio: {b:.4}");
    }
    if let Some(path) = &args.csv {
        let mut w = csv::Writer::from_path(path)?;
        let mut header = vec!["round", "in_process_ns", "worker_ns", "ratio", "null_ns"];
        if sandboxed {
            header.extend(["unconfined_worker_ns", "sandbox_ratio"]);
        }
        w.write_record(header)?;
        for row in csv_rows {
            w.write_record(row)?;
        }
        w.flush()?;
    }
    Ok(())
}

/// Median time (ns) of lyon tessellating every fill of `scene` in this process, building the
/// same vertex and index buffers as the lyon plugin.
fn lyon_direct_round(
    scene: &vgpu_plugin_api::Scene,
    tolerance: f32,
    samples: usize,
) -> Result<(f64, usize)> {
    use lyon::tessellation::{
        BuffersBuilder, FillOptions, FillTessellator, FillVertex, VertexBuffers,
    };
    use vgpu_plugin_api::{Command, FillRule, Mesh, Point, Verb};
    let mut tess = FillTessellator::new();
    let mut once = || -> Result<usize> {
        let mut meshes: Vec<Mesh> = Vec::new();
        let mut triangles = 0;
        for (i, cmd) in scene.commands.iter().enumerate() {
            let Command::Fill(f) = cmd else { continue };
            let path = &scene.paths[f.path as usize];
            let mut b = lyon::path::Path::builder().with_svg();
            let mut k = 0;
            let p = |k: usize| lyon::math::point(path.points[k].x, path.points[k].y);
            for v in path.verbs.iter() {
                match *v {
                    Verb::MOVE_TO => {
                        b.move_to(p(k));
                        k += 1;
                    }
                    Verb::LINE_TO => {
                        b.line_to(p(k));
                        k += 1;
                    }
                    Verb::QUAD_TO => {
                        b.quadratic_bezier_to(p(k), p(k + 1));
                        k += 2;
                    }
                    Verb::CUBIC_TO => {
                        b.cubic_bezier_to(p(k), p(k + 1), p(k + 2));
                        k += 3;
                    }
                    _ => b.close(),
                }
            }
            let lp = b.build();
            let rule = if f.rule == FillRule::EVEN_ODD {
                lyon::tessellation::FillRule::EvenOdd
            } else {
                lyon::tessellation::FillRule::NonZero
            };
            // As the lyon plugin does: `VertexBuffers::new()` reserves 8 KB per mesh.
            let mut buffers: VertexBuffers<Point, u32> = VertexBuffers::with_capacity(0, 0);
            tess.tessellate_path(
                &lp,
                &FillOptions::tolerance(tolerance).with_fill_rule(rule),
                &mut BuffersBuilder::new(&mut buffers, |v: FillVertex| Point {
                    x: v.position().x,
                    y: v.position().y,
                }),
            )
            .map_err(|e| anyhow::anyhow!("lyon: {e:?}"))?;
            triangles += buffers.indices.len() / 3;
            meshes.push(Mesh {
                command: i as u32,
                vertices: buffers.vertices.into(),
                indices: buffers.indices.into(),
            });
        }
        std::hint::black_box(&meshes);
        Ok(triangles)
    };
    let triangles = once()?;
    once()?;
    let mut times = Vec::with_capacity(samples);
    for _ in 0..samples {
        let t = Instant::now();
        once()?;
        times.push(t.elapsed().as_nanos() as f64);
    }
    Ok((estimate(&times).expect("samples > 0").median, triangles))
}

/// Median time (ns) and triangles of the lyon plugin on the scene, fills only, via a worker.
fn lyon_worker_round(
    plugin: &LoadedPlugin,
    scenes: &[SceneEntry],
    tolerance: f64,
    samples: usize,
) -> Result<(f64, usize)> {
    let plugins = std::slice::from_ref(plugin);
    let knobs = vec![
        ("tolerance".to_string(), tolerance.to_string()),
        ("strokes".to_string(), "off".to_string()),
    ];
    let suite = plan::TessSuite {
        suite: crate::measure::Suite::Tessellate,
        scenes: &[0],
        settings: &[],
        measure_error: false,
    };
    let jobs = plan::plan_tessellation(&[(0, plugin)], scenes, &suite, &knobs, 0)?;
    let dir = tempfile::tempdir()?;
    let options = RunOptions {
        timeout: std::time::Duration::from_secs(300),
        tess_samples: samples,
        tess_warmup: 1,
        tess_budget_ms: u64::MAX / 4,
        sandbox: crate::run::plan::sandbox_for(scenes, &SceneOptions::default()),
        ..RunOptions::new(dir.path().to_path_buf(), SampleCounts::default())
    };
    let (rows, _) = Runner::new(plugins, scenes, options)?.run(&jobs, vec![], &mut Silent);
    let row = &rows[0];
    match (&row.tessellate, row.triangles) {
        (Some(e), Some(t)) if row.is_ok() => Ok((e.median, t)),
        _ => bail!("{} failed: {}", row.label.plugin, row.status),
    }
}

/// Runs `host bench-tessellation` and prints the table.
pub fn tessellation(plugin_args: &PluginArgs, args: &BenchTessArgs) -> Result<()> {
    let scene_path = tiger_or(&args.scene)?;
    let reg = plugin_args.registry(&[]);
    let lyon = reg
        .select(&["lyon".to_string()], Role::Tessellator)?
        .remove(0);
    let name = scene_path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let scenes = plan::load_scenes(
        &[(name.clone(), scene_path.clone())],
        &SceneOptions::default(),
    );
    let loaded = scenes[0]
        .loaded
        .as_ref()
        .map_err(|e| anyhow::anyhow!("{}: {e}", scene_path.display()))?;
    let fills = loaded
        .scene
        .commands
        .iter()
        .filter(|c| matches!(c, vgpu_plugin_api::Command::Fill(_)))
        .count();
    crate::outln!(
        "scene {name}: {fills} filled paths, tolerance {}, {} calls per round, {} rounds",
        args.tolerance,
        args.samples,
        args.rounds
    );
    let mut t = crate::report::terminal::new_table();
    t.set_header(["round", "in-process ms", "plugin ms", "ratio", "triangles"]);
    let (mut ratios, mut direct, mut plugin) = (vec![], vec![], vec![]);
    let mut csv_rows = vec![];
    for round in 0..args.rounds.max(1) {
        let (d, td) = lyon_direct_round(&loaded.scene, args.tolerance as f32, args.samples.max(1))?;
        let (p, tp) = lyon_worker_round(&lyon, &scenes, args.tolerance, args.samples.max(1))?;
        if td != tp {
            bail!("in-process lyon made {td} triangles, the plugin {tp}: not the same work");
        }
        t.add_row([
            round.to_string(),
            format!("{:.3}", d / 1e6),
            format!("{:.3}", p / 1e6),
            format!("{:.4}", p / d),
            td.to_string(),
        ]);
        csv_rows.push([
            round.to_string(),
            d.to_string(),
            p.to_string(),
            (p / d).to_string(),
            td.to_string(),
        ]);
        ratios.push(p / d);
        direct.push(d);
        plugin.push(p);
    }
    let med = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        quantile(v, 0.5)
    };
    let (d, p, r) = (med(&mut direct), med(&mut plugin), med(&mut ratios));
    t.add_row([
        "median".into(),
        format!("{:.3}", d / 1e6),
        format!("{:.3}", p / 1e6),
        format!("{r:.4}"),
        String::new(),
    ]);
    crate::outln!("{t}");
    let verdict = if r <= 1.05 { "within" } else { "OVER" };
    crate::outln!(
        "plugin / in-process tessellation median ratio: {r:.4} ({verdict} the 1.05 target)"
    );
    if let Some(path) = &args.csv {
        let mut w = csv::Writer::from_path(path)?;
        w.write_record(["round", "in_process_ns", "plugin_ns", "ratio", "triangles"])?;
        for row in csv_rows {
            w.write_record(row)?;
        }
        w.flush()?;
    }
    Ok(())
}

/// `host bench-overhead`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// The scene to render. Default: the thesis' Ghostscript_Tiger.svg from ../shared/corpus.
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Longest output side in pixels.
    #[arg(long, default_value_t = 512, value_parser = parse_size)]
    pub size: u32,
    /// Wet frames per round.
    #[arg(long, default_value_t = 50, value_parser = parse_count)]
    pub frames: usize,
    /// Rounds; in-process and worker measurements alternate.
    #[arg(long, default_value_t = 5, value_parser = parse_count)]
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
    #[arg(long, default_value_t = 0.1, value_parser = parse_positive)]
    pub tolerance: f64,
    /// Timed calls per round.
    #[arg(long, default_value_t = 50, value_parser = parse_count)]
    pub samples: usize,
    /// Rounds; in-process and plugin measurements alternate.
    #[arg(long, default_value_t = 5, value_parser = parse_count)]
    pub rounds: usize,
    /// Write the table as CSV here too.
    #[arg(long)]
    pub csv: Option<PathBuf>,
}
