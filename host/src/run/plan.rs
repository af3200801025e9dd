//! Planning: which (renderer, scene, knobs) jobs a run has, and which are settled before they
//! run (a scene that failed to load, a scene that needs features the renderer lacks).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use vgpu_plugin_api::{KnobSetting, KnobValue, RendererInfo};

use crate::load::LoadedPlugin;
use crate::measure::{JobLabel, Status};
use crate::run::protocol::JobId;
use crate::scene::generate::Primitive;
use crate::scene::{self, LoadedScene, SceneError};
use vgpu_plugin_api::{Command, TessellatorInfo};

/// A scene of the run: where it came from and what loading it gave.
#[derive(Debug)]
pub struct SceneEntry {
    /// Name shown in reports: the path relative to its assets folder.
    pub name: String,
    /// The file.
    pub path: PathBuf,
    /// The lowered scene, or why it could not be loaded.
    pub loaded: Result<LoadedScene, SceneError>,
    /// For generated scenes: the primitive kind, how many were drawn, and the layout.
    pub generated: Option<(Primitive, usize, crate::scene::generate::Layout)>,
    /// An exact output size (conformance renders at the reference image's size).
    pub size: Option<(u32, u32)>,
}

/// Lists the SVG files under each folder (recursively), sorted; a file is taken as is.
pub fn scene_files(roots: &[PathBuf]) -> Vec<(String, PathBuf)> {
    fn walk(dir: &Path, root: &Path, out: &mut Vec<(String, PathBuf)>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        let mut paths: Vec<PathBuf> = entries.filter_map(Result::ok).map(|e| e.path()).collect();
        paths.sort();
        for p in paths {
            if p.is_dir() {
                walk(&p, root, out);
            } else if p
                .extension()
                .and_then(|e| e.to_str())
                .is_some_and(|e| e.eq_ignore_ascii_case("svg") || e.eq_ignore_ascii_case("svgz"))
            {
                let name = p
                    .strip_prefix(root)
                    .unwrap_or(&p)
                    .to_string_lossy()
                    .into_owned();
                out.push((name, p));
            }
        }
    }
    let mut out = Vec::new();
    for root in roots {
        if root.is_file() {
            let name = root
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            out.push((name, root.clone()));
        } else {
            walk(root, root, &mut out);
        }
    }
    out
}

/// Loads every scene file.
pub fn load_scenes(files: &[(String, PathBuf)], options: &scene::SceneOptions) -> Vec<SceneEntry> {
    let fontdb = scene::font_database(options);
    files
        .iter()
        .map(|(name, path)| load_one(name, path, &fontdb, options))
        .collect()
}

/// [`load_scenes`] on every core, for tool runs that time nothing (their rows' parse and
/// lowering times are then measured beside other parses).
pub fn load_scenes_parallel(
    files: &[(String, PathBuf)],
    options: &scene::SceneOptions,
) -> Vec<SceneEntry> {
    let fontdb = scene::font_database(options);
    crate::analyze::par_map(files, |(name, path)| load_one(name, path, &fontdb, options))
}

pub(crate) fn load_one(
    name: &str,
    path: &Path,
    fontdb: &std::sync::Arc<usvg::fontdb::Database>,
    options: &scene::SceneOptions,
) -> SceneEntry {
    SceneEntry {
        name: name.to_string(),
        path: path.to_path_buf(),
        loaded: scene::load_with(path, fontdb, &options.resource_roots),
        generated: None,
        size: None,
    }
}

/// A generated scene's primitive as rows name it: `triangle`, or `thesis-triangle` in the
/// thesis' grid layout.
pub fn primitive_label(kind: Primitive, layout: crate::scene::generate::Layout) -> String {
    match layout {
        crate::scene::generate::Layout::Random => kind.name().to_string(),
        crate::scene::generate::Layout::Thesis => format!("thesis-{}", kind.name()),
    }
}

/// What a job measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JobKind {
    /// The renderer suite: init, cold, dry, wet, readback.
    Render,
    /// Tessellation timings; with `measure_error`, the geometric error of the fills too.
    Tessellate {
        /// Whether meshes come back for the error measurement.
        measure_error: bool,
    },
}

/// One planned job.
#[derive(Clone, Debug)]
pub struct Job {
    /// What it measures.
    pub kind: JobKind,
    /// Identity, as reported.
    pub label: JobLabel,
    /// Index into the run's renderer plugins.
    pub plugin: usize,
    /// Index into the run's scenes.
    pub scene: usize,
    /// Knob values passed to `prepare`.
    pub knobs: Vec<KnobSetting>,
    /// Set when the job's outcome is known without running it.
    pub settled: Option<Status>,
    /// Sample counts for this job, when not the run's (sweeps take fewer).
    pub samples: Option<crate::run::protocol::SampleCounts>,
    /// The same measurement as this earlier job (a sweep's default point is the render
    /// suite's row): its row is reused, relabelled, instead of measuring twice.
    pub same_as: Option<crate::run::protocol::JobId>,
    /// A sweep point of a GPU renderer: skipped when the renderer's earlier rows say it ran
    /// on a software adapter (llvmpipe, lavapipe, SwiftShader), whose times are the CPU's.
    pub skip_on_software: bool,
}

/// The adapter's name when a row's device facts say it is a software rasteriser (a CPU
/// posing as a GPU: Mesa's llvmpipe/lavapipe/softpipe, SwiftShader, Microsoft's WARP).
pub fn software_adapter(device: &std::collections::BTreeMap<String, String>) -> Option<String> {
    let adapter = device.get("adapter").map(String::as_str).unwrap_or("");
    let named = [
        "llvmpipe",
        "lavapipe",
        "softpipe",
        "swiftshader",
        "basic render",
    ]
    .iter()
    .any(|n| adapter.to_ascii_lowercase().contains(n));
    let cpu = device
        .get("device_type")
        .is_some_and(|t| t.eq_ignore_ascii_case("cpu"));
    (named || cpu).then(|| {
        if adapter.is_empty() {
            "a CPU device".to_string()
        } else {
            adapter.to_string()
        }
    })
}

/// Knob values from the command line: `name=value`.
#[derive(Clone, Debug, Default)]
pub struct PlanOptions {
    /// Longest output side in pixels.
    pub size: u32,
    /// `--knob name=value` pairs, applied to every renderer that has the knob.
    pub knobs: Vec<(String, String)>,
}

/// Why the command-line knobs do not fit.
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    /// A `--knob` value is invalid for a renderer that has the knob.
    #[error("knob `{name}` of `{plugin}`: {message}")]
    BadKnob {
        /// Renderer.
        plugin: String,
        /// Knob.
        name: String,
        /// What is wrong.
        message: String,
    },
    /// No selected plugin has the knob.
    #[error("no selected plugin has a knob `{name}` ({known})")]
    UnknownKnob {
        /// Knob.
        name: String,
        /// The knobs each selected plugin has.
        known: String,
    },
}

/// Knob settings: each knob's default, overridden by the last matching `name=value`.
fn settings(
    plugin: &str,
    knobs: &[vgpu_plugin_api::KnobSpec],
    overrides: &[(String, String)],
) -> Result<Vec<KnobSetting>, PlanError> {
    knobs
        .iter()
        .map(|spec| {
            let value = match overrides
                .iter()
                .rev()
                .find(|(n, _)| n == spec.name.as_str())
            {
                Some((_, text)) => spec
                    .kind
                    .parse(text)
                    .map_err(|message| PlanError::BadKnob {
                        plugin: plugin.to_string(),
                        name: spec.name.to_string(),
                        message,
                    })?,
                None => spec.kind.default_value(),
            };
            Ok(KnobSetting::new(spec.name.as_str(), value))
        })
        .collect()
}

/// The knob settings for one renderer: defaults, overridden by the command line.
pub fn knob_settings(
    info: &RendererInfo,
    overrides: &[(String, String)],
) -> Result<Vec<KnobSetting>, PlanError> {
    settings(info.name.as_str(), &info.knobs, overrides)
}

fn knob_text(knobs: &[KnobSetting]) -> BTreeMap<String, String> {
    knobs
        .iter()
        .map(|k| (k.name.to_string(), display(&k.value)))
        .collect()
}

fn display(v: &KnobValue) -> String {
    v.to_string()
}

/// Checks that every `--knob` name belongs to at least one selected plugin, and that each
/// value parses for every plugin with that knob: a command refuses them before it creates its
/// run folder.
pub fn check_knobs(plugins: &[LoadedPlugin], knobs: &[(String, String)]) -> Result<(), PlanError> {
    for (name, _) in knobs {
        let known = plugins.iter().any(|p| {
            p.renderer
                .iter()
                .any(|r| r.knobs.iter().any(|k| k.name.as_str() == name))
                || p.tessellator
                    .iter()
                    .any(|t| t.knobs.iter().any(|k| k.name.as_str() == name))
        });
        if !known {
            return Err(PlanError::UnknownKnob {
                name: name.clone(),
                known: known_knobs(plugins),
            });
        }
    }
    for p in plugins {
        if let Some(r) = &p.renderer {
            knob_settings(r, knobs)?;
        }
        if let Some(t) = &p.tessellator {
            tess_knob_settings(t, knobs)?;
        }
    }
    Ok(())
}

/// The knobs each plugin has, as one line: `resvg: anti_alias; lyon: tolerance, ...`.
fn known_knobs(plugins: &[LoadedPlugin]) -> String {
    let mut parts = Vec::new();
    for p in plugins {
        let specs = p
            .renderer
            .iter()
            .flat_map(|r| r.knobs.iter().map(move |k| (r.name.as_str(), k)))
            .chain(
                p.tessellator
                    .iter()
                    .flat_map(|t| t.knobs.iter().map(move |k| (t.name.as_str(), k))),
            );
        let mut by_name: Vec<(&str, Vec<&str>)> = Vec::new();
        for (plugin, k) in specs {
            match by_name.iter_mut().find(|(n, _)| *n == plugin) {
                Some((_, v)) => v.push(k.name.as_str()),
                None => by_name.push((plugin, vec![k.name.as_str()])),
            }
        }
        for (plugin, names) in by_name {
            parts.push(format!("{plugin}: {}", names.join(", ")));
        }
    }
    if parts.is_empty() {
        "the selected plugins have no knobs".into()
    } else {
        format!("knobs: {}", parts.join("; "))
    }
}

/// Plans every (renderer, scene) job, renderer by renderer.
pub fn plan_render(
    renderers: &[LoadedPlugin],
    scenes: &[SceneEntry],
    options: &PlanOptions,
) -> Result<Vec<Job>, PlanError> {
    let mut jobs = Vec::new();
    for (pi, plugin) in renderers.iter().enumerate() {
        let info = plugin.renderer.as_ref().expect("renderers only");
        let knobs = knob_settings(info, &options.knobs)?;
        for (si, entry) in scenes.iter().enumerate() {
            let (width, height) = match (&entry.loaded, entry.size) {
                (_, Some(size)) => size,
                (Ok(s), None) => scene::profile::output_size(&s.scene, options.size),
                (Err(_), None) => (0, 0),
            };
            let settled = match &entry.loaded {
                Err(e) => Some(Status::Error(format!("{}: {e}", entry.path.display()))),
                Ok(s) => {
                    let missing = s.scene.features.difference(&info.features);
                    (!missing.is_empty()).then(|| Status::Unsupported(missing.names()))
                }
            };
            jobs.push(Job {
                label: JobLabel {
                    job: JobId(jobs.len() as u64),
                    plugin: info.name.to_string(),
                    plugin_version: info.version.to_string(),
                    plugin_path: plugin.path.clone(),
                    scene: entry.name.clone(),
                    scene_path: entry.path.clone(),
                    knobs: knob_text(&knobs),
                    width,
                    height,
                    suite: crate::measure::Suite::Render,
                    primitive: entry.generated.map(|g| primitive_label(g.0, g.2)),
                    primitives: entry.generated.map(|g| g.1),
                    setting: None,
                },
                kind: JobKind::Render,
                plugin: pi,
                scene: si,
                knobs: knobs.clone(),
                settled,
                same_as: None,
                samples: None,
                skip_on_software: false,
            });
        }
    }
    Ok(jobs)
}

/// The knob settings for one tessellator: defaults, overridden by the command line.
pub fn tess_knob_settings(
    info: &TessellatorInfo,
    overrides: &[(String, String)],
) -> Result<Vec<KnobSetting>, PlanError> {
    settings(info.name.as_str(), &info.knobs, overrides)
}

/// Why a tessellator cannot take a scene, if it cannot.
fn tess_unsupported(info: &TessellatorInfo, s: &vgpu_plugin_api::Scene) -> Option<Status> {
    let fills = s.commands.iter().any(|c| matches!(c, Command::Fill(_)));
    let strokes = s.commands.iter().any(|c| matches!(c, Command::Stroke(_)));
    if !fills && !strokes {
        return Some(Status::Unsupported(vec!["fill or stroke".into()]));
    }
    if !fills && strokes && !info.stroke {
        return Some(Status::Unsupported(vec!["stroke".into()]));
    }
    if fills && !strokes && !info.fill {
        return Some(Status::Unsupported(vec!["fill".into()]));
    }
    None
}

/// One tessellation suite to plan.
pub struct TessSuite<'a> {
    /// `tessellate`, `scaling`, `tolerance` or `stability`.
    pub suite: crate::measure::Suite,
    /// The scenes (indices into the run's scenes).
    pub scenes: &'a [usize],
    /// Knob values set per job on top of the command line (`tolerance` for the sweep); each
    /// entry makes one job per scene. Empty means one job with the plain settings.
    pub settings: &'a [(String, String)],
    /// Whether the geometric error is measured.
    pub measure_error: bool,
}

/// Plans tessellation jobs: every tessellator on every scene of the suite. `first_id` is the
/// next free job id. Tessellators lacking a knob a setting needs are skipped for that suite.
pub fn plan_tessellation(
    tessellators: &[(usize, &LoadedPlugin)],
    scenes: &[SceneEntry],
    suite: &TessSuite<'_>,
    overrides: &[(String, String)],
    first_id: u64,
) -> Result<Vec<Job>, PlanError> {
    let mut jobs = Vec::new();
    for &(pi, plugin) in tessellators {
        let info = plugin.tessellator.as_ref().expect("tessellators only");
        let variants: Vec<Vec<(String, String)>> = if suite.settings.is_empty() {
            vec![overrides.to_vec()]
        } else {
            let has = |name: &str| info.knobs.iter().any(|k| k.name.as_str() == name);
            if !suite.settings.iter().all(|(n, _)| has(n)) {
                continue;
            }
            suite
                .settings
                .iter()
                .map(|kv| {
                    let mut o = overrides.to_vec();
                    o.push(kv.clone());
                    o
                })
                .collect()
        };
        for over in variants {
            let knobs = tess_knob_settings(info, &over)?;
            for &si in suite.scenes {
                let entry = &scenes[si];
                let settled = match &entry.loaded {
                    Err(e) => Some(Status::Error(format!("{}: {e}", entry.path.display()))),
                    Ok(s) => tess_unsupported(info, &s.scene),
                };
                jobs.push(Job {
                    label: JobLabel {
                        job: JobId(first_id + jobs.len() as u64),
                        plugin: info.name.to_string(),
                        plugin_version: info.version.to_string(),
                        plugin_path: plugin.path.clone(),
                        scene: entry.name.clone(),
                        scene_path: entry.path.clone(),
                        knobs: knob_text(&knobs),
                        width: 0,
                        height: 0,
                        suite: suite.suite,
                        primitive: entry.generated.map(|g| primitive_label(g.0, g.2)),
                        primitives: entry.generated.map(|g| g.1),
                        setting: None,
                    },
                    kind: JobKind::Tessellate {
                        measure_error: suite.measure_error,
                    },
                    plugin: pi,
                    scene: si,
                    knobs: knobs.clone(),
                    settled,
                    same_as: None,
                    samples: None,
                    skip_on_software: false,
                });
            }
        }
    }
    Ok(jobs)
}

/// The sandbox for a run over `scenes`: on where the kernel has Landlock, unless
/// `--no-sandbox` ([`crate::run::sandbox::disable`]) said otherwise; the scenes' folders are
/// readable.
pub fn sandbox_for(
    scenes: &[SceneEntry],
    options: &crate::scene::SceneOptions,
) -> crate::run::sandbox::Setting {
    let paths: Vec<std::path::PathBuf> = scenes.iter().map(|e| e.path.clone()).collect();
    crate::run::sandbox::Setting::for_run(crate::run::sandbox::disabled(), &paths, options)
}

#[cfg(test)]
mod tests {
    use super::software_adapter;

    #[test]
    fn software_adapters_are_recognised_by_name_or_device_type() {
        let facts = |pairs: &[(&str, &str)]| {
            pairs
                .iter()
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect::<std::collections::BTreeMap<_, _>>()
        };
        let lavapipe = facts(&[("adapter", "llvmpipe (LLVM 15.0.6, 256 bits)")]);
        assert_eq!(
            software_adapter(&lavapipe).as_deref(),
            Some("llvmpipe (LLVM 15.0.6, 256 bits)")
        );
        let typed = facts(&[("device_type", "Cpu")]);
        assert_eq!(software_adapter(&typed).as_deref(), Some("a CPU device"));
        let real = facts(&[
            ("adapter", "NVIDIA H100 80GB HBM3"),
            ("device_type", "DiscreteGpu"),
        ]);
        assert_eq!(software_adapter(&real), None);
        assert_eq!(software_adapter(&facts(&[])), None);
    }
}
