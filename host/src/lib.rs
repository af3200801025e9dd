//! vgpu-bench host: loads renderer and tessellator plugins and runs one standard suite on each.
//!
//! ```text
//! discover (PluginCandidate) -> load (LoadedPlugin) -> scene (LoadedScene)
//!   -> plan (Job) -> runner --JSON lines--> worker (RenderSamples, in a child process)
//!   -> measure (Row: statuses + estimates from analyze) -> event -> report (files, terminal)
//! ```
//!
//! Each stage takes the previous stage's type and never calls back up the chain. Analysis is
//! pure; reporting reads rows and events only; the worker knows nothing of reporting.

pub mod discover;
pub mod load;
pub mod cabi;
pub mod scene;
pub mod generate;
pub mod plan;
pub mod protocol;
pub mod monitor;
pub mod process;
pub mod noise;
pub mod sandbox;
pub mod runner;
pub mod worker;
pub mod trace;
pub mod imagefile;
pub mod reference;
pub mod measure;
pub mod analyze;
pub mod event;
pub mod report;
pub mod html;
pub mod plot;
pub mod conformance;
pub mod effects;
pub mod stability;
pub mod compare;
pub mod check;
pub mod machine;
pub mod bench;
pub mod cli;

/// The host's version.
pub const HOST_VERSION: &str = env!("CARGO_PKG_VERSION");

/// Git revision of this build (empty when built outside a git checkout).
pub fn git_revision() -> Option<String> {
    let rev = env!("VGPU_GIT_REVISION");
    (!rev.is_empty()).then(|| rev.to_string())
}
