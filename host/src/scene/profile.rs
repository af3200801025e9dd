//! A scene's profile: counts of paths, segments, commands and features, for `profile.csv`,
//! and the output size a scene renders at.

use vgpu_plugin_api as api;

/// Output size for a scene: the longest side becomes `max_side` pixels, aspect kept.
pub fn output_size(scene: &api::Scene, max_side: u32) -> (u32, u32) {
    let (w, h) = (scene.width as f64, scene.height as f64);
    let s = max_side as f64 / w.max(h);
    let px = |v: f64| ((v * s).round() as u32).max(1);
    (px(w), px(h))
}

/// What a scene is made of (the thesis' path-command profile).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Profile {
    /// Paths (fills, strokes and clip shapes share them).
    pub paths: usize,
    /// Fill and stroke commands.
    pub draws: usize,
    /// Move-to verbs.
    pub move_to: usize,
    /// Line-to verbs.
    pub line_to: usize,
    /// Quadratic-curve verbs.
    pub quad_to: usize,
    /// Cubic-curve verbs.
    pub cubic_to: usize,
    /// Close verbs.
    pub close: usize,
    /// Points.
    pub points: usize,
}

/// Counts a scene's paths, verbs by type and points.
pub fn profile(scene: &api::Scene) -> Profile {
    let mut p = Profile {
        paths: scene.paths.len(),
        draws: scene
            .commands
            .iter()
            .filter(|c| matches!(c, api::Command::Fill(_) | api::Command::Stroke(_)))
            .count(),
        ..Profile::default()
    };
    for path in scene.paths.iter() {
        p.points += path.points.len();
        for v in path.verbs.iter() {
            match *v {
                api::Verb::MOVE_TO => p.move_to += 1,
                api::Verb::LINE_TO => p.line_to += 1,
                api::Verb::QUAD_TO => p.quad_to += 1,
                api::Verb::CUBIC_TO => p.cubic_to += 1,
                api::Verb::CLOSE => p.close += 1,
                _ => {}
            }
        }
    }
    p
}
