//! `host render SCENE.svg -o out.png`: one frame of one scene by one renderer, through the
//! same worker, sandbox and scene loading as a run; with `--diff`, the reference and a diff
//! beside it and the error figures. The first thing to try when an image looks wrong.

use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::{bail, Context, Result};
use clap::Args;

use crate::run::event::Fanout;
use crate::run::plan::{self, PlanOptions};
use crate::run::protocol::SampleCounts;
use crate::run::runner::{RunOptions, Runner};
use crate::suite::options::*;

/// `host render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// The SVG (or .svgz) to render.
    pub scene: PathBuf,
    /// The PNG to write (unpremultiplied RGBA8).
    #[arg(short, long, value_name = "PNG")]
    pub output: PathBuf,
    /// Renderer, by name or path.
    #[arg(short, long, default_value = "resvg", value_name = "NAME")]
    pub plugin: String,
    /// Longest output side in pixels (the scene's aspect ratio is kept).
    #[arg(long, default_value_t = 512, value_parser = parse_size)]
    pub size: u32,
    /// Set a knob of the renderer (repeatable).
    #[arg(long = "knob", value_name = "NAME=VALUE", value_parser = parse_knob)]
    pub knobs: Vec<(String, String)>,
    /// Also write the 4x supersampled reference (`OUT.reference.png`) and reference | mask |
    /// heat map | output (`OUT.diff.png`), and print the error figures.
    #[arg(long)]
    pub diff: bool,
    /// Folder of fonts for text (repeatable).
    #[arg(long = "font-dir", value_name = "DIR")]
    pub font_dirs: Vec<PathBuf>,
    /// Do not load the system's fonts.
    #[arg(long)]
    pub no_system_fonts: bool,
    /// GPU backend for GPU renderers (`vulkan`, `gl`, ...).
    #[arg(long)]
    pub backend: Option<String>,
    /// Folder (besides the scene's own) that `<image href>` may read from (repeatable).
    #[arg(long = "resources", value_name = "DIR")]
    pub resource_roots: Vec<PathBuf>,
    /// Time limit in seconds.
    #[arg(long, default_value_t = 30, value_parser = parse_seconds)]
    pub timeout: u64,
}

/// `OUT.<what>.png` beside `OUT.png`.
fn beside(output: &Path, what: &str) -> PathBuf {
    output.with_extension(format!("{what}.png"))
}

/// Runs `host render`.
pub fn run(plugin_args: &PluginArgs, args: &RenderArgs) -> Result<()> {
    if !args.scene.is_file() {
        return Err(UsageError(format!("{}: no such file", args.scene.display())).into());
    }
    let reg = plugin_args.registry(std::slice::from_ref(&args.plugin));
    let renderers = reg.select(
        std::slice::from_ref(&args.plugin),
        crate::load::Role::Renderer,
    )?;
    plan::check_knobs(&renderers, &args.knobs)?;
    let scene_args = SceneArgs {
        assets: vec![args.scene.clone()],
        font_dirs: args.font_dirs.clone(),
        no_system_fonts: args.no_system_fonts,
        backend: args.backend.clone(),
        resource_roots: args.resource_roots.clone(),
    };
    let options = scene_args.options();
    let name = args
        .scene
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scene.svg".into());
    let scenes = plan::load_scenes(&[(name, args.scene.clone())], &options);
    if let Err(e) = &scenes[0].loaded {
        bail!("{}: {e}", args.scene.display());
    }
    let jobs = plan::plan_render(
        &renderers,
        &scenes,
        &PlanOptions {
            size: args.size,
            knobs: args.knobs.clone(),
        },
    )?;
    // The worker writes into a scratch run folder; the image is copied out of it.
    let scratch = tempfile::Builder::new().prefix("vgpu-render-").tempdir()?;
    let samples = SampleCounts {
        dry: 0,
        warmup: 0,
        wet: 0,
        readback: 1,
        budget_ms: 0,
        target_ci: 0.0,
    };
    let machine = crate::machine::MachineInfo::collect();
    let run_options = RunOptions {
        timeout: Duration::from_secs(args.timeout),
        init: scene_args.init_options(),
        save_images: true,
        accuracy: args.diff,
        sandbox: plan::sandbox_for(&scenes, &options),
        scene_options: options,
        memory_limit: MemoryLimit::Fraction(0.5).bytes(machine.memory_bytes),
        ..RunOptions::new(scratch.path().to_path_buf(), samples)
    };
    let (rows, _) = {
        let mut runner = Runner::new(&renderers, &scenes, run_options)?;
        runner.run(&jobs, vec![], &mut Fanout(vec![]))
    };
    let row = rows.into_iter().next().context("the job left no row")?;
    if !row.is_ok() {
        bail!(
            "{} could not render {}: {}",
            row.label.plugin,
            args.scene.display(),
            row.status
        );
    }
    let image = scratch.path().join(row.image.as_ref().context("no image")?);
    if let Some(parent) = args.output.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent)
            .with_context(|| format!("cannot create {}", parent.display()))?;
    }
    std::fs::copy(&image, &args.output)
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    crate::outln!(
        "{}: {} x {} by {} {}{}",
        args.output.display(),
        row.label.width,
        row.label.height,
        row.label.plugin,
        row.label.plugin_version,
        row.cold_render_ns
            .map(|ns| format!(", first frame {:.3} ms", ns as f64 / 1e6))
            .unwrap_or_default()
    );
    if args.diff {
        let out = crate::imagefile::read(&image)?;
        let reference_path =
            scratch
                .path()
                .join("references")
                .join(crate::run::reference::file_name(
                    &row.label.scene,
                    out.width,
                    out.height,
                ));
        let reference = crate::imagefile::read(&reference_path).with_context(|| {
            format!(
                "no reference for {} (resvg could not render it)",
                args.scene.display()
            )
        })?;
        let ref_out = beside(&args.output, "reference");
        std::fs::copy(&reference_path, &ref_out)
            .with_context(|| format!("cannot write {}", ref_out.display()))?;
        let strip = crate::analyze::image::diff_image(&reference, &out, 1)?;
        let diff_out = beside(&args.output, "diff");
        crate::imagefile::write(&diff_out, strip.width, strip.height, &strip.data)?;
        let d = crate::analyze::image::compare(&reference, &out, 1)?;
        crate::outln!(
            "against resvg at 4x supersampling: mean error {:.3}% of full scale, {:.3}% of pixels more than 1 off, {:.3}% visibly off (> {} of 255), largest channel difference {}, PSNR {:.1} dB",
            d.mae_fraction() * 100.0,
            d.differing_share * 100.0,
            d.large_share() * 100.0,
            crate::analyze::image::LARGE_DIFF,
            d.max_channel,
            d.psnr
        );
        crate::outln!(
            "{}: the reference; {}: {} (heat scale 0 to {} levels)",
            ref_out.display(),
            diff_out.display(),
            crate::report::html::DIFF_LEGEND,
            d.max_channel
        );
    }
    Ok(())
}
