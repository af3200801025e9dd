//! Measurement rows: a job's raw samples (or its failure) become one [`Row`] with estimates.

pub mod records;
pub mod sittings;
#[cfg(test)]
mod testing;

use std::collections::BTreeMap;
use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::analyze::geometry;
use crate::analyze::image::ImageDiff;
use crate::analyze::{estimate, Estimate};
use crate::run::protocol::{Failure, FailureKind, JobId, RenderSamples, Stage, TessSamples};

/// The largest outline error over every fill mesh of a scene (path units); truth is sampled
/// with chords 1/100 of the tessellation's smallest feature of interest (at most 1e-5).
/// Time one job's host-side geometry analyses (outline distance, exact areas) may take; past
/// it the row says `analysis skipped: over budget (N edges)`.
pub const ANALYSIS_BUDGET: std::time::Duration = std::time::Duration::from_secs(5);

/// Chord of the true outline's sampling for a tessellation at `tolerance`: a hundredth of it,
/// so the sampling's own error stays under 1% of what is measured.
fn chord_for(tolerance: f64) -> f64 {
    (tolerance * 0.01).clamp(1e-9, 1e-3)
}

fn fill_error(
    scene: &vgpu_plugin_api::Scene,
    meshes: &[vgpu_plugin_api::Mesh],
    tolerance: f64,
    deadline: std::time::Instant,
) -> Result<Option<f64>, geometry::OverBudget> {
    let mut worst: Option<f64> = None;
    for m in meshes {
        if std::time::Instant::now() > deadline {
            return Err(geometry::OverBudget {
                edges: m.indices.len(),
            });
        }
        let Some(vgpu_plugin_api::Command::Fill(f)) = scene.commands.get(m.command as usize) else {
            continue;
        };
        let Some(path) = scene.paths.get(f.path as usize) else {
            continue;
        };
        if let Some(e) = geometry::fill_error(path, m, chord_for(tolerance)) {
            worst = Some(worst.map_or(e, |w: f64| w.max(e)));
        }
    }
    Ok(worst)
}

/// The share of visibly-off pixels past which a frame is a wrong image.
pub const WRONG_IMAGE: f64 = 0.10;

/// How a job ended. Displayed as the `status` column.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Status {
    /// Measured.
    Ok,
    /// The plugin (or the input) returned an error.
    Error(String),
    /// The plugin panicked and the panic was caught.
    Panicked(String),
    /// The worker died of a signal.
    Crashed(String),
    /// The worker aborted (SIGABRT; also an uncaught panic inside abi_stable).
    Aborted,
    /// The worker exited by itself with a code.
    Exited(i32),
    /// The job ran past its time limit and was killed.
    TimedOut(u64),
    /// The worker ran out of memory.
    OutOfMemory,
    /// The worker was stopped by this signal (`SIGSTOP`, `SIGTSTP`) and killed.
    Stopped(String),
    /// The worker's process group grew past this many processes (a fork bomb) and was killed.
    TooManyProcesses(usize),
    /// The job returned but the plugin left work running (a busy thread); said how.
    LeftRunning(String),
    /// The plugin's output broke the contract.
    InvalidOutput(String),
    /// The scene needs features the renderer lacks.
    Unsupported(Vec<String>),
    /// The plugin refused the scene or setting in its own words (`ErrorKind::UNSUPPORTED`).
    UnsupportedBy(String),
    /// Not run, and why (a scaling series that stopped climbing below this count).
    Skipped(String),
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Status::Ok => f.write_str("ok"),
            Status::Error(m) => write!(f, "error: {m}"),
            Status::Panicked(m) => write!(f, "panicked: {m}"),
            Status::Crashed(sig) => write!(f, "crashed: {sig}"),
            Status::Aborted => f.write_str("aborted"),
            Status::Exited(code) => write!(f, "exited {code}"),
            Status::TimedOut(s) => write!(f, "timed out after {s} s"),
            Status::OutOfMemory => f.write_str("out of memory"),
            Status::Stopped(sig) => write!(f, "stopped ({sig})"),
            Status::TooManyProcesses(n) => write!(
                f,
                "too many processes: {n} in the worker's group, over the limit of {}",
                crate::run::process::MAX_PROCESSES
            ),
            Status::LeftRunning(what) => write!(f, "left running: {what}"),
            Status::InvalidOutput(m) => write!(f, "invalid output: {m}"),
            Status::Unsupported(needs) => write!(f, "unsupported: needs {}", needs.join(", ")),
            Status::UnsupportedBy(reason) => write!(f, "unsupported: {reason}"),
            Status::Skipped(why) => write!(f, "skipped: {why}"),
        }
    }
}

/// A status without its detail, as `status_kind` in files (`ok`, `timed out`, ...).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum StatusKind {
    /// Measured.
    #[serde(rename = "ok")]
    Ok,
    /// The plugin returned an error.
    #[serde(rename = "error")]
    Error,
    /// The plugin panicked.
    #[serde(rename = "panicked")]
    Panicked,
    /// The worker died of a signal.
    #[serde(rename = "crashed")]
    Crashed,
    /// The worker aborted.
    #[serde(rename = "aborted")]
    Aborted,
    /// The worker exited by itself.
    #[serde(rename = "exited")]
    Exited,
    /// The job ran past its time limit.
    #[serde(rename = "timed out")]
    TimedOut,
    /// The worker ran out of memory.
    #[serde(rename = "out of memory")]
    OutOfMemory,
    /// The worker was stopped by a signal.
    #[serde(rename = "stopped")]
    Stopped,
    /// The worker's group grew past the process limit.
    #[serde(rename = "too many processes")]
    TooManyProcesses,
    /// The plugin left work running after the job.
    #[serde(rename = "left running")]
    LeftRunning,
    /// The output broke the contract.
    #[serde(rename = "invalid output")]
    InvalidOutput,
    /// The renderer cannot draw the scene or setting.
    #[serde(rename = "unsupported")]
    Unsupported,
    /// Not run.
    #[serde(rename = "skipped")]
    Skipped,
}

impl StatusKind {
    /// The name, as written in files.
    pub fn as_str(self) -> &'static str {
        match self {
            StatusKind::Ok => "ok",
            StatusKind::Error => "error",
            StatusKind::Panicked => "panicked",
            StatusKind::Crashed => "crashed",
            StatusKind::Aborted => "aborted",
            StatusKind::Exited => "exited",
            StatusKind::TimedOut => "timed out",
            StatusKind::OutOfMemory => "out of memory",
            StatusKind::Stopped => "stopped",
            StatusKind::TooManyProcesses => "too many processes",
            StatusKind::LeftRunning => "left running",
            StatusKind::InvalidOutput => "invalid output",
            StatusKind::Unsupported => "unsupported",
            StatusKind::Skipped => "skipped",
        }
    }
}

impl std::fmt::Display for StatusKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl Status {
    /// The status without its detail (`ok`, `error`, `crashed`, ...), for counting.
    pub fn kind(&self) -> StatusKind {
        match self {
            Status::Ok => StatusKind::Ok,
            Status::Error(_) => StatusKind::Error,
            Status::Panicked(_) => StatusKind::Panicked,
            Status::Crashed(_) => StatusKind::Crashed,
            Status::Aborted => StatusKind::Aborted,
            Status::Exited(_) => StatusKind::Exited,
            Status::TimedOut(_) => StatusKind::TimedOut,
            Status::OutOfMemory => StatusKind::OutOfMemory,
            Status::Stopped(_) => StatusKind::Stopped,
            Status::TooManyProcesses(_) => StatusKind::TooManyProcesses,
            Status::LeftRunning(_) => StatusKind::LeftRunning,
            Status::InvalidOutput(_) => StatusKind::InvalidOutput,
            Status::Unsupported(_) | Status::UnsupportedBy(_) => StatusKind::Unsupported,
            Status::Skipped(_) => StatusKind::Skipped,
        }
    }

    /// The status for a failure reported by a live worker.
    pub fn from_failure(f: &Failure) -> Status {
        match f.kind {
            FailureKind::Error => Status::Error(f.message.clone()),
            FailureKind::Panicked => Status::Panicked(f.message.clone()),
            FailureKind::Unsupported => Status::UnsupportedBy(f.message.clone()),
            FailureKind::InvalidOutput => Status::InvalidOutput(f.message.clone()),
        }
    }
}

/// What the host knows about a job before it runs.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct JobLabel {
    /// The job's id.
    pub job: JobId,
    /// Renderer name.
    pub plugin: String,
    /// Renderer version.
    pub plugin_version: String,
    /// Plugin file.
    pub plugin_path: PathBuf,
    /// Scene name (path relative to its assets folder).
    pub scene: String,
    /// Scene file.
    pub scene_path: PathBuf,
    /// Knob values, as text.
    pub knobs: BTreeMap<String, String>,
    /// Output width (render jobs).
    pub width: u32,
    /// Output height (render jobs).
    pub height: u32,
    /// The suite the job belongs to.
    #[serde(default)]
    pub suite: Suite,
    /// Generated scenes: the primitive kind.
    #[serde(default)]
    pub primitive: Option<String>,
    /// Generated scenes: how many primitives.
    #[serde(default)]
    pub primitives: Option<usize>,
    /// Sweep jobs: the knob setting this job varies (`msaa=4`).
    #[serde(default)]
    pub setting: Option<String>,
}

/// Which suite a row belongs to; written as its lowercase name.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Suite {
    /// The renderers' standard suite.
    #[default]
    Render,
    /// A knob setting of a renderer (`host sweep`, and `host run`'s sweep).
    Sweep,
    /// Tessellation of the scenes.
    Tessellate,
    /// Tessellation time against primitive count.
    Scaling,
    /// Tessellation against tolerance.
    Tolerance,
    /// `host effects`' paired scenes.
    Effects,
    /// `host stability`'s hard cases.
    Stability,
}

impl Suite {
    /// The name, as written in files.
    pub fn as_str(self) -> &'static str {
        match self {
            Suite::Render => "render",
            Suite::Sweep => "sweep",
            Suite::Tessellate => "tessellate",
            Suite::Scaling => "scaling",
            Suite::Tolerance => "tolerance",
            Suite::Effects => "effects",
            Suite::Stability => "stability",
        }
    }
}

impl std::fmt::Display for Suite {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Where a row of a merged run was measured.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Origin {
    /// The machine's name.
    pub machine: String,
    /// The shard (`hash:2/3`, `1/1`).
    pub shard: String,
    /// The run folder it came from.
    pub run: String,
}

/// One measured (or failed) job: a line of `measurements.jsonl`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Row {
    /// Identity of the job.
    #[serde(flatten)]
    pub label: JobLabel,
    /// How it ended, as text (`ok`, `crashed: SIGSEGV`, ...).
    pub status: String,
    /// The status without detail.
    pub status_kind: StatusKind,
    /// The stage it was in when it failed.
    pub stage: Option<Stage>,
    /// Host-side SVG parse time (ns).
    pub parse_ns: Option<u64>,
    /// Host-side lowering time (ns).
    pub lower_ns: Option<u64>,
    /// Instance creation + `init` (ns).
    pub init_ns: Option<u64>,
    /// First `prepare` after `init` (ns).
    pub cold_prepare_ns: Option<u64>,
    /// First frame after that (ns).
    pub cold_render_ns: Option<u64>,
    /// Dry samples: `prepare` + first frame (ns).
    #[serde(rename = "dry_ns", alias = "dry")]
    pub dry: Option<Estimate>,
    /// The `prepare` part of the dry samples (ns).
    #[serde(rename = "prepare_ns", alias = "prepare")]
    pub prepare: Option<Estimate>,
    /// Wet samples: frames after `prepare` (ns).
    #[serde(rename = "wet_ns", alias = "wet")]
    pub wet: Option<Estimate>,
    /// `read_pixels` (ns).
    #[serde(rename = "readback_ns", alias = "readback")]
    pub readback: Option<Estimate>,
    /// The host's BGRA8 to RGBA8 conversion after each readback (ns); not part of `readback`.
    #[serde(default, rename = "convert_ns", alias = "convert")]
    pub convert: Option<Estimate>,
    /// Every wet frame time in order (ns).
    pub frames_ns: Vec<u64>,
    /// Plugin counters.
    pub counters: BTreeMap<String, f64>,
    /// Adapter and device properties.
    pub device: BTreeMap<String, String>,
    /// The last frame, relative to the run folder.
    pub image: Option<String>,
    /// Tessellation: instance creation (ns).
    #[serde(default)]
    pub create_ns: Option<u64>,
    /// Tessellation: the first call (ns).
    #[serde(default)]
    pub cold_ns: Option<u64>,
    /// Tessellation: timed calls (ns).
    #[serde(default, rename = "tessellate_ns", alias = "tessellate")]
    pub tessellate: Option<Estimate>,
    /// Tessellation: vertices of the output.
    #[serde(default)]
    pub vertices: Option<usize>,
    /// Tessellation: triangles of the output.
    #[serde(default)]
    pub triangles: Option<usize>,
    /// Tolerance sweep: the largest distance between a fill's mesh outline and its true
    /// outline, in path units.
    #[serde(default, rename = "outline_error_svg_units", alias = "error")]
    pub error: Option<f64>,
    /// Render jobs: the last frame against the reference (resvg, 4x supersampled).
    #[serde(default)]
    pub accuracy: Option<ImageDiff>,
    /// Tessellation jobs with meshes: the triangles' area against each fill's exact area.
    #[serde(default)]
    pub area: Option<AreaCheck>,
    /// What the monitors saw (when any ran).
    #[serde(default)]
    pub monitor: Option<crate::measure::records::MonitorSummary>,
    /// Set when a host-side analysis of the row ran past its budget and was skipped.
    #[serde(default)]
    pub analysis: Option<String>,
    /// How the render job's series ended (adaptive sampling) and how frames were batched.
    #[serde(default)]
    pub sampling: Option<Sampling>,
    /// Set when the job was measured under interference: why (`other processes used 95% of
    /// a core`, `drift: second half 12% slower`). `compare` calls no noisy row slower or
    /// faster.
    #[serde(default)]
    pub noisy: Option<String>,
    /// What the machine did during the job (load, other processes, steal).
    #[serde(default)]
    pub interference: Option<crate::measure::records::Interference>,
    /// Measured twice (`--remeasure-noisy`): what the first measurement was flagged with, and
    /// whether this row is the second (clean) one or the first (the second was noisy too).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub remeasured: Option<String>,
    /// Measured in several sittings (`--sittings N`): each one's medians.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sittings: Option<crate::measure::records::Sittings>,
    /// A hash of the last frame's pixels (sweeps see settings that render the same).
    #[serde(default)]
    pub frame_hash: Option<String>,
    /// What the job cost the run, wall clock (ns): worker start-up where it needed one,
    /// init, every sample, readback and the host's checks (accuracy, audit).
    #[serde(default)]
    pub wall_ns: Option<u64>,
    /// Where a merged row was measured (`host merge`): its machine, shard and run folder.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub origin: Option<Origin>,
}

/// How a render job's sample series ended.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sampling {
    /// Frames timed together per wet sample.
    pub batch: u32,
    /// The dry series: `converged`, `capped (time)`, `capped (count)` or `fixed`.
    pub dry: String,
    /// The wet series, likewise.
    pub wet: String,
    /// The sampling budget the job had, in ms: absent with fixed counts; half the suite's for
    /// a GPU renderer on a software adapter.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub budget_ms: Option<u64>,
    /// (prepare + frame) pairs timed together per dry sample.
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub dry_batch: u32,
}

fn one() -> u32 {
    1
}

fn is_one(v: &u32) -> bool {
    *v == 1
}

/// Area conservation of a tessellation: for each fill, the summed triangle area against the
/// path's exact area under its fill rule (f64, on the outline sampled with chords of a
/// hundredth of the tolerance).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AreaCheck {
    /// Fills checked.
    pub fills: usize,
    /// Fills whose area is off by more than the bound.
    pub violations: usize,
    /// The largest |mesh area - exact area|.
    pub worst_diff: f64,
    /// The exact area of that fill.
    pub worst_exact: f64,
    /// The bound for that fill: perimeter x (tolerance + 4 ulps of its largest coordinate).
    pub worst_bound: f64,
}

/// Checks every fill mesh's area.
pub fn area_check(
    scene: &vgpu_plugin_api::Scene,
    meshes: &[vgpu_plugin_api::Mesh],
    tolerance: f64,
    deadline: std::time::Instant,
) -> Result<AreaCheck, geometry::OverBudget> {
    let mut c = AreaCheck {
        fills: 0,
        violations: 0,
        worst_diff: 0.0,
        worst_exact: 0.0,
        worst_bound: 0.0,
    };
    let mut worst_ratio = -1.0;
    for m in meshes {
        let Some(vgpu_plugin_api::Command::Fill(f)) = scene.commands.get(m.command as usize) else {
            continue;
        };
        let Some(path) = scene.paths.get(f.path as usize) else {
            continue;
        };
        let polys = geometry::sample_outline(path, chord_for(tolerance));
        let rule = if f.rule == vgpu_plugin_api::FillRule::EVEN_ODD {
            geometry::Rule::EvenOdd
        } else {
            geometry::Rule::NonZero
        };
        let exact = geometry::fill_area_within(&polys, rule, Some(deadline))?;
        let got = geometry::mesh_area(m);
        let big = path
            .points
            .iter()
            .map(|p| p.x.abs().max(p.y.abs()))
            .fold(0.0f32, f32::max) as f64;
        let ulp = big * f32::EPSILON as f64;
        let bound = geometry::perimeter(&polys) * (tolerance + 4.0 * ulp) + 1e-9;
        let diff = (got - exact).abs();
        c.fills += 1;
        if diff.is_nan() || diff > bound {
            c.violations += 1;
        }
        let ratio = if bound > 0.0 {
            diff / bound
        } else {
            f64::INFINITY
        };
        if ratio > worst_ratio {
            worst_ratio = ratio;
            c.worst_diff = diff;
            c.worst_exact = exact;
            c.worst_bound = bound;
        }
    }
    Ok(c)
}

fn series(v: &[u64]) -> Option<Estimate> {
    let xs: Vec<f64> = v.iter().map(|&x| x as f64).collect();
    estimate(&xs)
}

impl Row {
    /// A row with no measurements.
    pub fn failed(label: JobLabel, status: &Status, stage: Option<Stage>) -> Row {
        Row {
            label,
            status: status.to_string(),
            status_kind: status.kind(),
            stage,
            parse_ns: None,
            lower_ns: None,
            init_ns: None,
            cold_prepare_ns: None,
            cold_render_ns: None,
            dry: None,
            prepare: None,
            wet: None,
            readback: None,
            convert: None,
            frames_ns: Vec::new(),
            counters: BTreeMap::new(),
            device: BTreeMap::new(),
            image: None,
            create_ns: None,
            cold_ns: None,
            tessellate: None,
            vertices: None,
            triangles: None,
            error: None,
            accuracy: None,
            area: None,
            monitor: None,
            analysis: None,
            sampling: None,
            noisy: None,
            interference: None,
            remeasured: None,
            sittings: None,
            frame_hash: None,
            wall_ns: None,
            origin: None,
        }
    }

    /// A row from a finished tessellation; `scene` is given when the geometric error should be
    /// measured (the samples then carry meshes).
    pub fn tessellated(
        label: JobLabel,
        s: TessSamples,
        scene: Option<&vgpu_plugin_api::Scene>,
    ) -> Row {
        let mut row = Row::failed(label, &Status::Ok, None);
        row.create_ns = Some(s.create_ns);
        row.cold_ns = Some(s.cold_ns);
        row.tessellate = series(&s.times_ns);
        row.vertices = Some(s.vertices);
        row.triangles = Some(s.triangles);
        row.counters = s
            .counters
            .into_iter()
            .map(|c| (c.name.into(), c.value))
            .collect();
        if let (Some(scene), Some(meshes)) = (scene, &s.meshes) {
            let tolerance = row
                .label
                .knobs
                .get("tolerance")
                .and_then(|t| t.parse().ok())
                .unwrap_or(0.1);
            let deadline = std::time::Instant::now() + ANALYSIS_BUDGET;
            let analysed = fill_error(scene, meshes, tolerance, deadline).and_then(|e| {
                row.error = e;
                area_check(scene, meshes, tolerance, deadline)
            });
            match analysed {
                Ok(a) => row.area = Some(a),
                Err(over) => {
                    row.analysis = Some(format!(
                        "analysis skipped: over budget ({} edges, {} s)",
                        over.edges,
                        ANALYSIS_BUDGET.as_secs()
                    ))
                }
            }
        }
        row
    }

    /// A row from a finished measurement.
    pub fn measured(label: JobLabel, s: RenderSamples, image: Option<String>) -> Row {
        let mut row = Row::failed(label, &Status::Ok, None);
        row.init_ns = Some(s.init_ns);
        row.cold_prepare_ns = Some(s.cold_prepare_ns);
        row.cold_render_ns = Some(s.cold_render_ns);
        row.dry = series(&s.dry_ns);
        row.prepare = series(&s.prepare_ns);
        row.wet = series(&s.wet_ns);
        row.readback = series(&s.readback_ns);
        row.convert = series(&s.convert_ns);
        row.frames_ns = s.wet_ns;
        row.counters = s
            .counters
            .into_iter()
            .map(|c| (c.name.into(), c.value))
            .collect();
        row.device = s
            .device
            .into_iter()
            .map(|p| (p.key.into(), p.value.into()))
            .collect();
        row.image = image;
        row.sampling = Some(Sampling {
            batch: s.batch.max(1),
            dry: s.dry_end,
            wet: s.wet_end,
            budget_ms: s.budget_ms,
            dry_batch: s.dry_batch.max(1),
        });
        row
    }

    /// Why the job's frame is wrong, when it is: more than [`WRONG_IMAGE`] of its pixels
    /// visibly off the reference (a missing, extra or wrongly filled shape; anti-aliasing
    /// stays under it). Its timings then time the wrong picture.
    pub fn wrong_image(&self) -> Option<String> {
        let a = self.accuracy.as_ref()?;
        (a.large_share() > WRONG_IMAGE).then(|| {
            format!(
                "{:.0}% of its pixels are visibly off the reference",
                a.large_share() * 100.0
            )
        })
    }

    /// Whether the job measured successfully.
    pub fn is_ok(&self) -> bool {
        self.status_kind == StatusKind::Ok
    }

    /// Milliseconds of the main timing: wet frames for render jobs, calls for tessellation.
    pub fn main_median_ms(&self) -> Option<f64> {
        self.wet
            .as_ref()
            .or(self.tessellate.as_ref())
            .map(|e| e.median / 1e6)
    }

    /// Cold first frame: first prepare + first render (ns).
    pub fn cold_ns(&self) -> Option<u64> {
        Some(self.cold_prepare_ns? + self.cold_render_ns?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statuses_read_as_documented() {
        assert_eq!(
            Status::Crashed("SIGSEGV".into()).to_string(),
            "crashed: SIGSEGV"
        );
        assert_eq!(Status::TimedOut(30).to_string(), "timed out after 30 s");
        assert_eq!(
            Status::Unsupported(vec!["mask".into(), "filter:feGaussianBlur".into()]).to_string(),
            "unsupported: needs mask, filter:feGaussianBlur"
        );
        assert_eq!(Status::Aborted.kind().as_str(), "aborted");
    }
}
