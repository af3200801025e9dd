//! The tessellation suites' planning: the scaling suite's counts, layouts and generated scenes,
//! and the tolerance sweep's values.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::run::plan;
use crate::scene::generate::{self, GenerateOptions, Primitive};
use crate::suite::options::*;

/// Which generator layouts the scaling suite uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ScalingLayout {
    /// Random placement, every primitive the same size.
    Random,
    /// The thesis' shrinking grid.
    Thesis,
    /// Both, side by side.
    Both,
}

/// The tolerances of the tolerance sweep.
pub const TOLERANCE_SWEEP: [f64; 7] = [1.0, 0.5, 0.25, 0.1, 0.05, 0.01, 0.001];

/// Primitive counts of the scaling suite: a low series 1..1000 and a high series 1000..max,
/// log-spaced (1, 2, 5 per decade).
pub fn scaling_counts(max: usize) -> Vec<usize> {
    let mut out = vec![];
    let mut decade = 1usize;
    while decade <= max {
        for m in [1, 2, 5] {
            let n = decade * m;
            if n <= max {
                out.push(n);
            }
        }
        decade *= 10;
    }
    out
}

/// Builds scenes of each kind and count, named as files of `dir` (none is written: see
/// below), into `scenes`; returns their indices.
pub(crate) fn generated_scenes(
    dir: &Path,
    counts: &[usize],
    kinds: &[(Primitive, generate::Layout)],
    seed: u64,
    scene_args: &SceneArgs,
    scenes: &mut Vec<plan::SceneEntry>,
) -> Vec<usize> {
    let mut todo = vec![];
    for &(kind, layout) in kinds {
        let mut seen = std::collections::BTreeSet::new();
        for &n in counts {
            // The thesis grid draws floor(sqrt n)^2: counts that draw the same are one scene.
            let drawn = layout.drawn(n);
            if drawn == 0 || !seen.insert(drawn) {
                continue;
            }
            todo.push((kind, drawn, layout));
        }
    }
    // Built straight as display lists (see scene::drawn), on every core, the largest first so
    // that no core is left with one at the end: no SVG text is written or parsed, so their rows
    // have no parse or lowering time. `host generate` writes any of them as SVG.
    let mut order: Vec<usize> = (0..todo.len()).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(todo[i].1));
    let roots = scene_args.options().resource_roots;
    let folder = dir.file_name().unwrap_or_default().to_string_lossy();
    let mut built = crate::analyze::par_map(&order, |&i| {
        let (kind, drawn, layout) = todo[i];
        let file = format!("{}-{drawn}.svg", plan::primitive_label(kind, layout));
        let path = dir.join(&file);
        let generate = GenerateOptions {
            layout,
            ..GenerateOptions::new(kind, drawn, seed)
        };
        let scene = crate::scene::generated_scene(&generate, &path, &roots);
        let entry = plan::SceneEntry {
            name: format!("{folder}/{file}"),
            path,
            loaded: Ok(scene),
            generated: Some(todo[i]),
            size: None,
        };
        (i, entry)
    });
    // Back in the order of `todo`: each series climbs from its smallest count.
    built.sort_by_key(|b| b.0);
    let first = scenes.len();
    scenes.extend(built.into_iter().map(|b| b.1));
    (first..scenes.len()).collect()
}
