//! `run.json` for a `host run`: what ran, where, with which options, before the first job.

use anyhow::Result;

use crate::machine::MachineInfo;
use crate::report::{RunInfo, SceneRecord};
use crate::run::plan;
use crate::suite::plugin_records;
use crate::suite::standard::RunArgs;

impl RunArgs {
    /// The run's `run.json` as it starts (`running`, no rows yet).
    pub(crate) fn new_run_info(
        &self,
        run_id: String,
        machine: MachineInfo,
        renderers: &[crate::load::LoadedPlugin],
        scenes: &[plan::SceneEntry],
    ) -> Result<RunInfo> {
        Ok(RunInfo {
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
            args: serde_json::to_value(self)?,
            machine,
            options: [
                (
                    "frames",
                    self.frames.map_or_else(
                        || format!("adaptive (at most 200, {} precision)", self.precision),
                        |n| n.to_string(),
                    ),
                ),
                (
                    "dry",
                    self.dry
                        .map_or_else(|| "adaptive (at most 30)".to_string(), |n| n.to_string()),
                ),
                ("warmup", self.warmup.to_string()),
                ("size", self.size.to_string()),
                ("timeout_s", self.timeout.to_string()),
            ]
            .into_iter()
            .map(|(k, v)| (k.to_string(), v))
            .collect(),
            plugins: renderers
                .iter()
                .flat_map(|p| plugin_records(p, &self.knobs))
                .collect(),
            scenes: scenes
                .iter()
                .map(|s| SceneRecord {
                    name: s.name.clone(),
                    path: s.path.clone(),
                    status: match &s.loaded {
                        Ok(_) => "ok".into(),
                        Err(e) => format!("error: {e}"),
                    },
                    features: s
                        .loaded
                        .as_ref()
                        .map(|l| l.scene.features.names())
                        .unwrap_or_default(),
                    paths: s.loaded.as_ref().map(|l| l.scene.paths.len()).unwrap_or(0),
                    commands: s
                        .loaded
                        .as_ref()
                        .map(|l| l.scene.commands.len())
                        .unwrap_or(0),
                    size: s
                        .loaded
                        .as_ref()
                        .ok()
                        .map(|l| (l.scene.width, l.scene.height)),
                })
                .collect(),
        })
    }
}
