//! The tessellation suites' planning: the scaling suite's counts, layouts and generated scenes,
//! and the tolerance sweep's values.

use std::path::Path;

use anyhow::Result;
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

/// Generates scenes of each kind and count into `dir` and loads them into `scenes`; returns
/// their indices.
pub(crate) fn generated_scenes(
    dir: &Path,
    counts: &[usize],
    kinds: &[(Primitive, generate::Layout)],
    seed: u64,
    scene_args: &SceneArgs,
    scenes: &mut Vec<plan::SceneEntry>,
) -> Result<Vec<usize>> {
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
    let options = scene_args.options();
    let done = crate::analyze::par_map(&order, |&i| {
        let (kind, drawn, layout) = todo[i];
        let label = plan::primitive_label(kind, layout);
        let file = format!("{label}-{drawn}.svg");
        let path = dir.join(&file);
        let generate = GenerateOptions {
            layout,
            ..GenerateOptions::new(kind, drawn, seed)
        };
        let scene = crate::scene::generated_scene(&generate, &path, &options.resource_roots);
        let entry = plan::SceneEntry {
            name: format!(
                "{}/{file}",
                dir.file_name().unwrap_or_default().to_string_lossy(),
            ),
            path,
            loaded: Ok(scene),
            generated: None,
            size: None,
        };
        anyhow::Ok((i, entry))
    });
    // Back in the order of `todo`: each series climbs from its smallest count.
    let mut done = done.into_iter().collect::<Result<Vec<_>>>()?;
    done.sort_by_key(|d| d.0);
    let mut loaded: Vec<plan::SceneEntry> = done.into_iter().map(|d| d.1).collect();
    let meta = todo;
    let first = scenes.len();
    for (entry, m) in loaded.iter_mut().zip(meta) {
        entry.generated = Some(m);
    }
    scenes.extend(loaded);
    Ok((first..scenes.len()).collect())
}
