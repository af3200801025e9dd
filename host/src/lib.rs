//! vgpu-bench host: loads renderer and tessellator plugins and runs one standard suite on each.
//!
//! The pipeline, one folder per stage:
//!
//! ```text
//! cli (what the user typed)  ->  suite (one file per suite: its options, plan, driver, results)
//!   load (discover -> load -> cabi: LoadedPlugin)      scene (usvg -> lower: LoadedScene)
//!   run  (plan: Job -> runner --JSON lines--> worker, in a child process; process, sandbox,
//!         monitor, noise, reference, event)
//!   measure (Row: statuses + estimates)  ->  analyze (pure statistics, fits, image metrics)
//!   report (run folder, CSVs, terminal, html, plot, compare: reads rows and events only)
//! ```
//!
//! A stage uses the stages before it and never one after it: `tests/e2e/layout.rs` fails on an
//! import loop, on I/O in `analyze`, on `report` reaching the runner or worker, and on the
//! worker reaching `report`. `trace`, `machine` and `imagefile` are leaves every stage may use.

pub mod out;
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
