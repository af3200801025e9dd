//! Test helpers for rows and labels.

use super::{JobLabel, Suite};

impl JobLabel {
    /// A label for unit tests: job `job` of `plugin` on `scene` in `suite`, 8 x 8, nothing
    /// else set.
    pub fn for_test(job: u64, plugin: &str, scene: &str, suite: Suite) -> JobLabel {
        JobLabel {
            job: crate::run::protocol::JobId(job),
            plugin: plugin.into(),
            plugin_version: "1".into(),
            plugin_path: Default::default(),
            scene: scene.into(),
            scene_path: Default::default(),
            knobs: Default::default(),
            width: 8,
            height: 8,
            suite,
            primitive: None,
            primitives: None,
            setting: None,
        }
    }
}

impl super::records::Interference {
    /// A quiet machine for unit tests: no load, no other processes, no probes.
    pub fn for_test() -> super::records::Interference {
        super::records::Interference {
            load_before: 0.0,
            load_after: 0.0,
            others_cores: 0.0,
            steal_cores: 0.0,
            memory_latency_ratio: None,
            compute_time_ratio: None,
            memory_ns: None,
            compute_ns: None,
            core_ns: None,
            core_ratio: None,
            slow_core_samples: 0,
            slow_core_kept: 0,
            interrupted_samples: 0,
            gauge_kind: None,
        }
    }
}
