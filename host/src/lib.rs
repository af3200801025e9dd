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

pub mod trace;
pub mod machine;
pub mod imagefile;
pub mod load;
pub mod scene;
pub mod run;
pub mod measure;
pub mod analyze;
pub mod report;
pub mod suite;
pub mod cli;

/// The host's version.
pub const HOST_VERSION: &str = env!("CARGO_PKG_VERSION");

/// Git revision of this build (empty when built outside a git checkout).
pub fn git_revision() -> Option<String> {
    let rev = env!("VGPU_GIT_REVISION");
    (!rev.is_empty()).then(|| rev.to_string())
}
