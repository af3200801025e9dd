//! The suites, one file each: each owns its options, its planning, its driver and its result
//! type.

/// How a command ended when it did not fail; `main` turns it into the exit code.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// It finished (a run whose rows include failures still finished: they are results). 0.
    Done,
    /// `host compare` found a regression. 3.
    Regressed,
    /// Ctrl-C stopped a run; what was measured is kept and `--resume` finishes it. 130.
    Interrupted,
    /// `host check-machine` found the machine unsteady. 4.
    Unsteady,
}

impl Outcome {
    /// The process exit code.
    pub fn code(self) -> i32 {
        match self {
            Outcome::Done => 0,
            Outcome::Regressed => 3,
            Outcome::Interrupted => 130,
            Outcome::Unsteady => 4,
        }
    }
}

use std::path::Path;

use anyhow::{bail, Result};

use crate::load::LoadedPlugin;
use crate::machine::MachineInfo;
use crate::report::files::FileReporter;
use crate::report::terminal::TerminalReporter;
use crate::report::{PluginRecord, RunInfo};
use crate::run::event::Fanout;
use crate::run::plan;
use crate::run::runner::{RunOptions, Runner};

pub mod options;
pub mod standard;
pub mod partition;
pub mod merge;
pub mod runinfo;
pub mod tessellation;
pub mod conformance;
pub mod effects;
pub mod stability;
pub mod check;
pub mod render;
pub mod bench;
pub mod machine_check;

/// Runs the jobs of a tool (conformance, effects, stability): files as usual, progress and
/// status counts on the terminal; the tool prints its own tables.
pub(crate) fn run_tool_jobs(
    plugins: &[LoadedPlugin],
    scenes: &[plan::SceneEntry],
    jobs: &[plan::Job],
    options: RunOptions,
) -> Result<Vec<crate::measure::Row>> {
    run_tool_jobs_on(plugins, scenes, jobs, options, 1)
}

/// Forwards finished rows to the thread that reports them.
pub(crate) struct RowSender(std::sync::mpsc::Sender<crate::measure::Row>);

impl crate::run::event::Reporter for RowSender {
    fn event(&mut self, event: &crate::run::event::Event<'_>) {
        if let crate::run::event::Event::JobFinished { row } = event {
            let _ = self.0.send((*row).clone());
        }
    }
}

/// Runs untimed jobs on `parallel` runners at once (one worker per plugin each), each taking
/// the next job when it is free; rows are reported as they finish and returned in job order.
/// With 1, one runner in this thread, as timed suites need.
pub(crate) fn run_tool_jobs_on(
    plugins: &[LoadedPlugin],
    scenes: &[plan::SceneEntry],
    jobs: &[plan::Job],
    options: RunOptions,
    parallel: usize,
) -> Result<Vec<crate::measure::Row>> {
    let run_dir = options.run_dir.clone();
    let mut files_out = FileReporter::create(&run_dir)?;
    let mut terminal = TerminalReporter::quiet_summary();
    use crate::run::event::Reporter as _;
    let parallel = parallel.clamp(1, jobs.len().max(1));
    let (rows, _) = if parallel == 1 {
        let mut runner = Runner::new(plugins, scenes, options)?;
        let mut fan = Fanout(vec![&mut files_out, &mut terminal]);
        runner.run(jobs, vec![], &mut fan)
    } else {
        let mut fan = Fanout(vec![&mut files_out, &mut terminal]);
        fan.event(&crate::run::event::Event::RunStarted {
            run_dir: &run_dir,
            jobs: jobs.len(),
        });
        let (tx, rx) = std::sync::mpsc::channel();
        let next = std::sync::atomic::AtomicUsize::new(0);
        let mut rows = std::thread::scope(|scope| -> Result<Vec<crate::measure::Row>> {
            let mut handles = Vec::new();
            for _ in 0..parallel {
                let (options, tx, next) = (options.clone(), tx.clone(), &next);
                handles.push(scope.spawn(move || -> std::io::Result<()> {
                    let mut runner = Runner::new(plugins, scenes, options)?;
                    runner.run_shared(jobs, next, vec![], &mut RowSender(tx));
                    Ok(())
                }));
            }
            drop(tx);
            let mut rows = Vec::with_capacity(jobs.len());
            for row in rx {
                fan.event(&crate::run::event::Event::JobFinished { row: &row });
                rows.push(row);
            }
            for h in handles {
                h.join()
                    .map_err(|_| anyhow::anyhow!("a runner thread panicked"))??;
            }
            Ok(rows)
        })?;
        rows.sort_by_key(|r| r.label.job);
        fan.event(&crate::run::event::Event::RunFinished {
            rows: &rows,
            interrupted: false,
        });
        (rows, false)
    };
    if let Some(e) = files_out.error {
        bail!("results in {} are incomplete: {e}", run_dir.display());
    }
    Ok(rows)
}

/// `run.json` of a tool run (conformance, effects, stability), state `running`.
pub(crate) fn tool_run_info(
    run_id: String,
    args: serde_json::Value,
    plugins: &[LoadedPlugin],
    knobs: &[(String, String)],
) -> RunInfo {
    RunInfo {
        schema_version: crate::report::SCHEMA_VERSION,
        host_cost: None,
        plan: None,
        merged: Vec::new(),
        run_id,
        state: "running".into(),
        host_version: crate::HOST_VERSION.into(),
        abi_version: vgpu_plugin_api::ABI_VERSION.into(),
        git_revision: crate::git_revision(),
        started: chrono::Utc::now().to_rfc3339(),
        finished: None,
        command: std::env::args().collect(),
        args,
        machine: MachineInfo::collect(),
        options: Default::default(),
        plugins: plugins
            .iter()
            .flat_map(|p| plugin_records(p, knobs))
            .collect(),
        scenes: vec![],
    }
}

/// Marks a run complete in its `run.json`.
pub(crate) fn finish_run_info(mut info: RunInfo, run_dir: &Path) -> Result<RunInfo> {
    info.state = "complete".into();
    info.finished = Some(chrono::Utc::now().to_rfc3339());
    info.write(run_dir)?;
    Ok(info)
}

/// The knob values as text.
pub(crate) fn knob_map(
    knobs: &[vgpu_plugin_api::KnobSetting],
) -> std::collections::BTreeMap<String, String> {
    knobs
        .iter()
        .map(|k| (k.name.to_string(), k.value.to_string()))
        .collect()
}

/// One record per role a plugin plays.
pub(crate) fn plugin_records(
    p: &LoadedPlugin,
    overrides: &[(String, String)],
) -> Vec<PluginRecord> {
    let mut out = Vec::new();
    if let Some(r) = &p.renderer {
        out.push(PluginRecord {
            name: r.name.to_string(),
            role: "renderer".into(),
            version: r.version.to_string(),
            kind: r.kind.name().into(),
            input: r.input.name().into(),
            path: p.path.clone(),
            features: r.features.names(),
            knobs: knob_map(&plan::knob_settings(r, overrides).unwrap_or_default()),
            device: Default::default(),
        });
    }
    if let Some(t) = &p.tessellator {
        let mut features = vec![];
        if t.fill {
            features.push("fill".to_string());
        }
        if t.stroke {
            features.push("stroke".to_string());
        }
        out.push(PluginRecord {
            name: t.name.to_string(),
            role: "tessellator".into(),
            version: t.version.to_string(),
            kind: "cpu".into(),
            input: "scene".into(),
            path: p.path.clone(),
            features,
            knobs: knob_map(&plan::tess_knob_settings(t, overrides).unwrap_or_default()),
            device: Default::default(),
        });
    }
    out
}
