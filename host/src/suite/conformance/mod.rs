//! Conformance against a tree laid out as the resvg test suite
//! (`tests/<category>/.../name.svg` + `name.png`, with `fonts/` and `resources/` beside):
//! each test is rendered at its reference PNG's size and judged by resvg's strict rule (no
//! pixel with a channel more than 1 off) and by a stated tolerant rule.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::analyze::image::{compare, ImageDiff, Rgba};
use crate::measure::Row;
use crate::run::plan::SceneEntry;
use crate::scene::SceneOptions;

pub(crate) mod command;
pub mod gate;

pub use command::{run, ConformanceArgs};
pub use gate::Filter;

/// The tolerant rule: mean absolute error at most this share of full scale ...
pub const TOLERANT_MAE: f64 = 0.01;
/// ... and at most this share of pixels differing by more than 1.
pub const TOLERANT_PIXELS: f64 = 0.02;

/// The generic families resvg's own test harness sets.
pub fn resvg_families() -> Vec<(String, String)> {
    [
        ("serif", "Noto Serif"),
        ("sans-serif", "Noto Sans"),
        ("cursive", "Yellowtail"),
        ("fantasy", "Sedgwick Ave Display"),
        ("monospace", "Noto Mono"),
    ]
    .into_iter()
    .map(|(a, b)| (a.to_string(), b.to_string()))
    .collect()
}

/// One test of the suite.
#[derive(Clone, Debug)]
pub struct TestCase {
    /// Path under `tests/`, e.g. `shapes/rect/simple-case.svg`.
    pub name: String,
    /// Top-level category (`shapes`, `filters`, ...).
    pub category: String,
    /// The SVG.
    pub svg: PathBuf,
    /// The reference PNG.
    pub png: PathBuf,
}

/// Every test with a reference image under `<corpus>/tests` that the filters select, sorted.
pub fn collect(corpus: &Path, filters: &[Filter]) -> Vec<TestCase> {
    let root = corpus.join("tests");
    let files = crate::run::plan::scene_files(std::slice::from_ref(&root));
    files
        .into_iter()
        .filter_map(|(name, svg)| {
            let png = svg.with_extension("png");
            if !png.is_file() || !gate::selected(filters, &name) {
                return None;
            }
            let category = name.split('/').next().unwrap_or("").to_string();
            Some(TestCase {
                name,
                category,
                svg,
                png,
            })
        })
        .collect()
}

/// Scene loading options matching resvg's harness: the corpus fonts (no system fonts), the
/// generic families, images read from anywhere in the corpus.
pub fn scene_options(corpus: &Path) -> SceneOptions {
    SceneOptions {
        font_dirs: vec![corpus.join("fonts")],
        system_fonts: false,
        resource_roots: vec![corpus.to_path_buf()],
        generic_families: resvg_families(),
    }
}

/// A test's verdict.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// No pixel differs by more than 1.
    Strict,
    /// Within the tolerant rule.
    Tolerant,
    /// Rendered, but differs.
    Failed,
    /// The worker crashed or aborted.
    Crashed,
    /// Ran past the time limit.
    TimedOut,
    /// Needs features the renderer lacks.
    Unsupported,
    /// Another error (load error, plugin error, invalid output, no image).
    Error,
}

impl Verdict {
    /// Every verdict, in table order.
    pub const ALL: [Verdict; 7] = [
        Verdict::Strict,
        Verdict::Tolerant,
        Verdict::Failed,
        Verdict::Crashed,
        Verdict::TimedOut,
        Verdict::Unsupported,
        Verdict::Error,
    ];

    /// Its name in `conformance.csv` and baseline files.
    pub fn key(self) -> &'static str {
        match self {
            Verdict::Strict => "strict",
            Verdict::Tolerant => "tolerant",
            Verdict::Failed => "failed",
            Verdict::Crashed => "crashed",
            Verdict::TimedOut => "timed_out",
            Verdict::Unsupported => "unsupported",
            Verdict::Error => "error",
        }
    }

    /// The verdict named `key`.
    pub fn from_key(key: &str) -> Option<Verdict> {
        Verdict::ALL.into_iter().find(|v| v.key() == key)
    }

    /// Whether the test passed (strict or tolerant).
    pub fn passed(self) -> bool {
        matches!(self, Verdict::Strict | Verdict::Tolerant)
    }

    /// How bad it is for a gate: 0 passed (strict or tolerant), 1 did not pass (failed or
    /// unsupported), 2 broke (crashed, timed out, error). A higher rank than the baseline's is
    /// a regression.
    pub fn rank(self) -> u8 {
        match self {
            Verdict::Strict | Verdict::Tolerant => 0,
            Verdict::Failed | Verdict::Unsupported => 1,
            Verdict::Crashed | Verdict::TimedOut | Verdict::Error => 2,
        }
    }

    /// Column name.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Strict => "passed (strict)",
            Verdict::Tolerant => "passed (tolerant)",
            Verdict::Failed => "failed",
            Verdict::Crashed => "crashed",
            Verdict::TimedOut => "timed out",
            Verdict::Unsupported => "unsupported",
            Verdict::Error => "error",
        }
    }
}

/// Judges a difference.
pub fn judge(d: &ImageDiff) -> Verdict {
    if d.differing == 0 {
        Verdict::Strict
    } else if d.mae_fraction() <= TOLERANT_MAE && d.differing_share <= TOLERANT_PIXELS {
        Verdict::Tolerant
    } else {
        Verdict::Failed
    }
}

/// One line of `conformance.csv`.
#[derive(Clone, Debug, Serialize, serde::Deserialize)]
pub struct Outcome {
    /// Renderer.
    pub plugin: String,
    /// Test name.
    pub test: String,
    /// Category.
    pub category: String,
    /// Verdict.
    pub verdict: Verdict,
    /// The row's status.
    pub status: String,
    /// Mean absolute error per channel, in percent of full scale, when rendered.
    pub mean_error_pct: Option<f64>,
    /// Pixels differing by more than 1.
    pub differing_pixels: Option<usize>,
    /// Their share, in percent.
    pub differing_pct: Option<f64>,
    /// Largest channel difference (0..=255).
    pub max_channel_error_0_255: Option<u8>,
}

/// Reads a reference image.
pub fn reference(png: &Path) -> Option<Rgba> {
    crate::imagefile::read(png).ok()
}

/// The verdict of one finished row.
pub fn outcome(row: &Row, case: &TestCase, run_dir: &Path) -> Outcome {
    let mut o = Outcome {
        plugin: row.label.plugin.clone(),
        test: case.name.clone(),
        category: case.category.clone(),
        verdict: Verdict::Error,
        status: row.status.clone(),
        mean_error_pct: None,
        differing_pixels: None,
        differing_pct: None,
        max_channel_error_0_255: None,
    };
    o.verdict = match row.status_kind.as_str() {
        "ok" => {
            let diff = row
                .image
                .as_ref()
                .and_then(|i| crate::imagefile::read(&run_dir.join(i)).ok())
                .zip(reference(&case.png))
                .and_then(|(out, reference)| compare(&reference, &out, 1).ok());
            match diff {
                Some(d) => {
                    o.mean_error_pct = Some(d.mae_fraction() * 100.0);
                    o.differing_pixels = Some(d.differing);
                    o.differing_pct = Some(d.differing_share * 100.0);
                    o.max_channel_error_0_255 = Some(d.max_channel);
                    judge(&d)
                }
                None => Verdict::Error,
            }
        }
        "crashed" | "aborted" | "exited" | "out of memory" | "stopped" | "too many processes" => {
            Verdict::Crashed
        }
        "timed out" => Verdict::TimedOut,
        "unsupported" => Verdict::Unsupported,
        _ => Verdict::Error,
    };
    o
}

/// Counts of verdicts per (plugin, category).
pub type Tally = BTreeMap<(String, String), BTreeMap<Verdict, usize>>;

/// Tallies outcomes per plugin and category, plus a `total` category.
pub fn tally(outcomes: &[Outcome]) -> Tally {
    let mut t: Tally = BTreeMap::new();
    for o in outcomes {
        for cat in [o.category.as_str(), "total"] {
            *t.entry((o.plugin.clone(), cat.to_string()))
                .or_default()
                .entry(o.verdict)
                .or_default() += 1;
        }
    }
    t
}

/// resvg called directly, exactly as its own test harness does: the strict verdict of each
/// test (`true` = pass), for checking that the host changes nothing.
pub fn direct_resvg(cases: &[TestCase], corpus: &Path) -> Vec<bool> {
    let fontdb = crate::scene::font_database(&scene_options(corpus));
    crate::analyze::par_map(cases, |case| {
        let render = || -> Option<bool> {
            let data = std::fs::read(&case.svg).ok()?;
            let opt = usvg::Options {
                fontdb: fontdb.clone(),
                resources_dir: case.svg.parent().map(Path::to_path_buf),
                ..usvg::Options::default()
            };
            let tree = usvg::Tree::from_data(&data, &opt).ok()?;
            let reference = reference(&case.png)?;
            let mut pixmap = resvg::tiny_skia::Pixmap::new(reference.width, reference.height)?;
            let ts = resvg::tiny_skia::Transform::from_scale(
                reference.width as f32 / tree.size().width(),
                reference.height as f32 / tree.size().height(),
            );
            resvg::render(&tree, ts, &mut pixmap.as_mut());
            let mut out = pixmap.take();
            crate::analyze::unpremultiply(&mut out);
            let out = Rgba {
                width: reference.width,
                height: reference.height,
                data: out,
            };
            Some(compare(&reference, &out, 1).ok()?.differing == 0)
        };
        // resvg may panic on a hostile test: that test fails, the host goes on.
        crate::run::process::catch_panic(render)
            .flatten()
            .unwrap_or(false)
    })
}

/// The scenes of the suite, each at its reference's size.
pub fn scenes(cases: &[TestCase], options: &SceneOptions) -> Vec<SceneEntry> {
    let files: Vec<(String, PathBuf)> = cases
        .iter()
        .map(|c| (c.name.clone(), c.svg.clone()))
        .collect();
    let mut entries = crate::run::plan::load_scenes_parallel(&files, options);
    let sizes = crate::analyze::par_map(cases, |c| crate::imagefile::size(&c.png).ok());
    for (e, size) in entries.iter_mut().zip(sizes) {
        e.size = size;
    }
    entries
}

#[cfg(test)]
mod tests {
    use super::*;

    fn diff(differing: usize, pixels: usize, mae: f64) -> ImageDiff {
        ImageDiff {
            pixels,
            mae,
            psnr: 0.0,
            max_channel: 0,
            differing,
            differing_share: differing as f64 / pixels as f64,
            threshold: 1,
            large: 0,
        }
    }

    #[test]
    fn verdict_rules() {
        assert_eq!(judge(&diff(0, 100, 0.0)), Verdict::Strict);
        assert_eq!(judge(&diff(1, 100, 0.5)), Verdict::Tolerant);
        assert_eq!(
            judge(&diff(3, 100, 0.5)),
            Verdict::Failed,
            "3% of pixels is past 2%"
        );
        assert_eq!(
            judge(&diff(1, 100, 3.0)),
            Verdict::Failed,
            "mean error past 1%"
        );
    }
}
