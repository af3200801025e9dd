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
