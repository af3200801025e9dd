//! Running jobs: the plan (jobs from plugins, scenes and settings), the runner and its worker
//! processes, the protocol they speak, process lifetimes, the sandbox, monitors, noise probes
//! and the events a run reports.

pub mod plan;
pub mod protocol;
pub mod process;
pub mod sampling;
pub mod sandbox;
pub mod noise;
pub mod gauge;
pub mod monitor;
pub mod event;
pub mod reference;
pub mod runner;
pub mod worker;
