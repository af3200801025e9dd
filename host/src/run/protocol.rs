//! The protocols of the host's children, JSON lines each: the plugin worker's (requests and
//! replies between the runner and `host worker`), the monitor worker's ([`MonitorReply`]) and
//! the load probe's ([`Probe`]).
//!
//! Requests go to the worker's stdin. Replies come back on the file descriptor that was the
//! worker's stdout when it started; the worker points its own fd 1 at stderr before loading a
//! plugin, so whatever a plugin prints cannot corrupt the channel.

use crate::run::gauge::CoreGauge;
use std::path::PathBuf;

use serde::{Deserialize, Serialize};
use vgpu_plugin_api::{
    Counter, InitOptions, KnobSetting, Mesh, MonitorInfo, Property, RendererInfo, TessellatorInfo,
};

/// A job's id, unique within a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(transparent)]
pub struct JobId(pub u64);

impl std::fmt::Display for JobId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "#{}", self.0)
    }
}

/// How many samples of each stage to take.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SampleCounts {
    /// Dry samples: a fresh `prepare` plus the first frame after it.
    pub dry: usize,
    /// Frames rendered and discarded before wet samples.
    pub warmup: usize,
    /// Wet samples: frames after `prepare`, each timed.
    pub wet: usize,
    /// Readback samples.
    pub readback: usize,
    /// Once this many milliseconds have passed since the cold frame, sampling stops early
    /// (keeping at least 3 dry and 5 wet samples), so that a renderer taking a second per
    /// frame (vello on a software adapter) costs seconds, not its timeout; 0: no limit.
    #[serde(default)]
    pub budget_ms: u64,
    /// Adaptive sampling: a series stops once its median's 95% confidence interval is
    /// within this share of the median (`dry` and `wet` are then the most samples it may
    /// take); 0: exactly `dry` and `wet` samples (no early stop).
    #[serde(default)]
    pub target_ci: f64,
}

impl Default for SampleCounts {
    fn default() -> Self {
        SampleCounts {
            dry: 10,
            warmup: 5,
            wet: 50,
            readback: 5,
            budget_ms: 0,
            target_ci: 0.0,
        }
    }
}

/// One render job as the worker sees it.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RenderJob {
    /// The renderer's name (for trace ranges that begin before `info` can be asked).
    #[serde(default)]
    pub plugin: String,
    /// The job's id.
    pub job: JobId,
    /// The lowered scene, serialized (bincode) by the runner.
    pub scene_file: PathBuf,
    /// Output width in pixels.
    pub width: u32,
    /// Output height in pixels.
    pub height: u32,
    /// Knob values passed to `prepare`.
    pub knobs: Vec<KnobSetting>,
    /// Sample counts.
    pub samples: SampleCounts,
    /// Options passed to `init`.
    pub init: InitOptions,
    /// Where to write the last frame as PNG, if anywhere.
    pub image_out: Option<PathBuf>,
}

/// One tessellation job as the worker sees it.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TessJob {
    /// The tessellator's name (for trace ranges).
    #[serde(default)]
    pub plugin: String,
    /// The job's id.
    pub job: JobId,
    /// The lowered scene, serialized (bincode) by the runner.
    pub scene_file: PathBuf,
    /// Knob values passed to `tessellate`.
    pub knobs: Vec<KnobSetting>,
    /// Calls discarded before the timed ones.
    pub warmup: usize,
    /// Timed `tessellate` calls, at most.
    pub samples: usize,
    /// Once this many milliseconds of calls are spent, sampling stops (after at least 3), so
    /// that huge scenes cost seconds, not minutes.
    pub budget_ms: u64,
    /// Adaptive sampling: stop once the median's 95% interval is within this share of it
    /// (after at least 5 calls); 0: `samples` calls, within the budget.
    #[serde(default)]
    pub target_ci: f64,
    /// Whether the meshes of the last call are sent back (for geometry checks).
    pub return_meshes: bool,
}

/// A request to a worker.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(tag = "request", rename_all = "snake_case")]
pub enum Request {
    /// Measure one (renderer, scene, knobs) job.
    Render(RenderJob),
    /// Measure one (tessellator, scene, knobs) job.
    Tessellate(TessJob),
    /// Exit cleanly.
    Exit,
}

/// A stage of a job, for progress and for saying where a job failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    /// Loading the plugin or the scene in the worker.
    Load,
    /// `init`.
    Init,
    /// `prepare`.
    Prepare,
    /// `render`.
    Render,
    /// `read_pixels`.
    Readback,
    /// `stats`.
    Stats,
    /// `tessellate`.
    Tessellate,
}

impl std::fmt::Display for Stage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Stage::Load => "load",
            Stage::Init => "init",
            Stage::Prepare => "prepare",
            Stage::Render => "render",
            Stage::Readback => "readback",
            Stage::Stats => "stats",
            Stage::Tessellate => "tessellate",
        })
    }
}

/// Raw timings of one render job, in nanoseconds.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RenderSamples {
    /// Instance creation plus `init`.
    pub init_ns: u64,
    /// The very first `prepare` after `init`.
    pub cold_prepare_ns: u64,
    /// The very first frame after that.
    pub cold_render_ns: u64,
    /// Dry samples: `prepare` + first frame.
    pub dry_ns: Vec<u64>,
    /// The `prepare` part of each dry sample.
    pub prepare_ns: Vec<u64>,
    /// Wet samples: one frame each, in order.
    pub wet_ns: Vec<u64>,
    /// `read_pixels` samples.
    pub readback_ns: Vec<u64>,
    /// The host's conversion of each readback to RGBA8 (plugins that hand out BGRA8 only).
    #[serde(default)]
    pub convert_ns: Vec<u64>,
    /// Counters after the last frame.
    pub counters: Vec<Counter>,
    /// Adapter and device properties from `init`.
    pub device: Vec<Property>,
    /// Whether the plugin's pixels were premultiplied.
    pub premultiplied: bool,
    /// Where the last frame was written.
    pub image: Option<PathBuf>,
    /// Frames timed together per wet sample (sub-millisecond frames are batched so a sample
    /// stays well above timer and scheduler noise); `wet_ns` holds per-frame times.
    #[serde(default = "one")]
    pub batch: u32,
    /// How the dry series ended: `converged`, `capped (time)`, `capped (count)` or `fixed`.
    #[serde(default)]
    pub dry_end: String,
    /// How the wet series ended.
    #[serde(default)]
    pub wet_end: String,
    /// The sampling budget the job had, in ms (adaptive sampling only; a GPU renderer on a
    /// software adapter gets half the suite's).
    #[serde(default)]
    pub budget_ms: Option<u64>,
    /// (prepare + frame) pairs timed together per dry sample; `dry_ns` holds per-pair times.
    #[serde(default = "one")]
    pub dry_batch: u32,
    /// The worker's core during the wet samples (see [`crate::run::gauge`]).
    #[serde(default)]
    pub core: Option<CoreGauge>,
}

fn one() -> u32 {
    1
}

/// Raw timings of one tessellation job, in nanoseconds.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TessSamples {
    /// Instance creation.
    pub create_ns: u64,
    /// The first `tessellate` call (cold caches, first allocations).
    pub cold_ns: u64,
    /// Timed `tessellate` calls.
    pub times_ns: Vec<u64>,
    /// Counters of the last call.
    pub counters: Vec<Counter>,
    /// Vertices over every mesh of the last call.
    pub vertices: usize,
    /// Triangles over every mesh of the last call.
    pub triangles: usize,
    /// The meshes of the last call, when asked for.
    pub meshes: Option<Vec<Mesh>>,
    /// The worker's core during the timed calls (see [`crate::run::gauge`]).
    #[serde(default)]
    pub core: Option<CoreGauge>,
}

/// The samples of a job of either kind.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Samples {
    /// A render job.
    Render(RenderSamples),
    /// A tessellation job.
    Tessellate(TessSamples),
}

/// What kind of failure ended a job inside the worker.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FailureKind {
    /// The plugin returned an error.
    Error,
    /// The plugin panicked and caught it at the boundary.
    Panicked,
    /// The plugin reported it does not support the input.
    Unsupported,
    /// The plugin's output broke its contract (wrong buffer size, NaN counter).
    InvalidOutput,
}

/// A failure inside the worker (the worker itself survived).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Failure {
    /// Where it happened.
    pub stage: Stage,
    /// What kind.
    pub kind: FailureKind,
    /// The message.
    pub message: String,
}

/// A reply from a worker.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(tag = "reply", rename_all = "snake_case")]
#[expect(
    clippy::large_enum_variant,
    reason = "one reply per job stage, parsed from JSON: boxing the samples buys nothing"
)]
pub enum Reply {
    /// The worker loaded its plugin and waits for jobs.
    Ready {
        /// What its sandbox enforces (`landlock ABI 7, network namespace (privileged)`), when it
        /// entered one.
        #[serde(default)]
        sandbox: Option<String>,
    },
    /// The worker could not load its plugin.
    LoadFailed {
        /// Why.
        message: String,
    },
    /// A job entered a stage.
    StageStarted {
        /// The job.
        job: JobId,
        /// The stage.
        stage: Stage,
    },
    /// A job finished.
    Finished {
        /// The job.
        job: JobId,
        /// Samples, or where it failed.
        result: Result<Samples, Failure>,
    },
}

/// What a monitor plugin's worker (`host worker --monitor`) answers.
#[derive(Debug, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MonitorReply {
    /// Loaded; these are its channels.
    Ready {
        /// Channel names.
        channels: Vec<String>,
    },
    /// Could not load or construct the monitor.
    Failed {
        /// Why.
        message: String,
    },
    /// One poll's values.
    Samples {
        /// Channel values.
        values: Vec<(String, f64)>,
    },
    /// The poll returned an error.
    Error {
        /// Why.
        message: String,
    },
}

/// What a plugin file provides, as read by a probe.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Probe {
    /// Renderer description, if it is one.
    pub renderer: Option<RendererInfo>,
    /// Tessellator description, if it is one.
    pub tessellator: Option<TessellatorInfo>,
    /// Monitor description, if it is one.
    pub monitor: Option<MonitorInfo>,
}
