//! The vello plugins: vello-cpu everywhere, vello on whatever adapter the machine has (Mesa
//! lavapipe in CI; skipped, saying why, without one). Both draw the host's display list
//! through the shared lowering, so every layer path (clip of several shapes, nested clips,
//! luminance and alpha masks, a mask on a mask, blend modes, images) is checked against the
//! 4x supersampled resvg reference.

use std::path::{Path, PathBuf};

use vgpu_host::analyze::image::compare;

use crate::support::{host, only_run_dir, read_png, root, rows, scene_dir};

/// Mean absolute error allowed per channel (share of full scale) against the reference, on top
/// of twice resvg's own: vello's area coverage and resvg's differ only at edges.
const MAE_MARGIN: f64 = 0.002;

/// An absolute bound for scenes with no resvg row to compare with.
const MAE_LIMIT: f64 = 0.01;

/// Every layer path of the lowering in one scene.
pub(crate) const LAYERED: &str = r##"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="128" height="128">
  <defs>
    <clipPath id="two"><circle cx="40" cy="40" r="24"/><path d="M60 20 h40 v40 h-40 z"/></clipPath>
    <clipPath id="inner" clip-path="url(#outer)"><rect x="8" y="72" width="56" height="48"/></clipPath>
    <clipPath id="outer"><circle cx="36" cy="96" r="26"/></clipPath>
    <mask id="alpha" mask-type="alpha"><rect x="72" y="72" width="48" height="48" fill="#000" fill-opacity="0.5"/></mask>
    <mask id="inner-mask"><rect x="0" y="0" width="128" height="100" fill="white"/></mask>
    <mask id="lum" mask="url(#inner-mask)"><rect x="72" y="72" width="48" height="48" fill="white"/></mask>
  </defs>
  <rect width="128" height="128" fill="#dde"/>
  <rect x="8" y="8" width="112" height="60" fill="#c30" clip-path="url(#two)"/>
  <rect x="0" y="64" width="72" height="64" fill="#06c" clip-path="url(#inner)"/>
  <g mask="url(#alpha)"><circle cx="96" cy="96" r="22" fill="#090"/></g>
  <g mask="url(#lum)" opacity="0.8"><rect x="76" y="76" width="40" height="40" fill="#909"/></g>
  <g style="mix-blend-mode:multiply"><circle cx="64" cy="64" r="14" fill="#fc0"/></g>
  <image x="100" y="4" width="24" height="24" xlink:href="pixel.png"/>
</svg>"##;

/// Features neither vello plugin declares: a pattern and a filter.
const UNSUPPORTED: &str = r##"<svg xmlns="http://www.w3.org/2000/svg" width="64" height="64">
  <defs>
    <pattern id="p" width="8" height="8" patternUnits="userSpaceOnUse"><rect width="4" height="4" fill="#000"/></pattern>
    <filter id="b"><feGaussianBlur stdDeviation="2"/></filter>
  </defs>
  <rect width="64" height="32" fill="url(#p)"/>
  <rect y="32" width="64" height="32" fill="#08f" filter="url(#b)"/>
</svg>"##;

const CRISP: &str = r##"<svg xmlns="http://www.w3.org/2000/svg" width="64" height="64"><circle cx="32" cy="32" r="20" fill="#333" shape-rendering="crispEdges"/></svg>"##;

fn scenes() -> tempfile::TempDir {
    let pixel = std::fs::read(root().join("tests/fixtures/pixel.png")).unwrap();
    scene_dir(
        &["shapes.svg", "strokes.svg", "gradients.svg", "layers.svg"],
        &[
            ("layered.svg", LAYERED.as_bytes()),
            ("pixel.png", &pixel),
            ("unsupported.svg", UNSUPPORTED.as_bytes()),
            ("crisp.svg", CRISP.as_bytes()),
        ],
    )
}

fn run(plugins: &[&str], scenes: &Path, extra: &[&str]) -> (PathBuf, Vec<serde_json::Value>) {
    let out = tempfile::tempdir().unwrap().keep();
    let mut args = vec!["run", "--suite", "render"];
    for p in plugins {
        args.extend(["--plugin", p]);
    }
    args.extend([
        "--assets",
        scenes.to_str().unwrap(),
        "--frames",
        "3",
        "--dry",
        "1",
        "--warmup",
        "1",
        "--size",
        "256",
        "--out",
        out.to_str().unwrap(),
    ]);
    args.extend_from_slice(extra);
    host(&args, None).ok();
    let dir = only_run_dir(&out);
    let rows = rows(&dir);
    (dir, rows)
}

fn row<'a>(rows: &'a [serde_json::Value], plugin: &str, scene: &str) -> &'a serde_json::Value {
    rows.iter()
        .find(|r| r["plugin"] == plugin && r["scene"] == scene)
        .unwrap_or_else(|| panic!("no row for {plugin} / {scene}"))
}

fn mae_share(r: &serde_json::Value) -> f64 {
    r["accuracy"]["mae_0_255"]
        .as_f64()
        .expect("an accuracy figure")
        / 255.0
}

/// Checks every drawable scene against the reference (within twice resvg's error plus a margin;
/// `loose` scenes within 2%), and the refusals.
fn check_renderer(rows: &[serde_json::Value], plugin: &str, loose: &[&str]) {
    for scene in [
        "shapes.svg",
        "strokes.svg",
        "gradients.svg",
        "layers.svg",
        "layered.svg",
    ] {
        let r = row(rows, plugin, scene);
        assert_eq!(r["status"], "ok", "{plugin} / {scene}: {r}");
        let mae = mae_share(r);
        let limit = if loose.contains(&scene) {
            0.02
        } else {
            2.0 * mae_share(row(rows, "resvg", scene)) + MAE_MARGIN
        };
        assert!(
            mae < limit,
            "{plugin} / {scene}: mean error {mae}, limit {limit}"
        );
        assert!(
            r["cold_render_ns"].as_u64().unwrap() > 0,
            "{plugin}: cold frame"
        );
        assert_eq!(r["wet_ns"]["n"], 3, "{plugin} / {scene}: wet frames");
    }
    let status = row(rows, plugin, "unsupported.svg")["status"]
        .as_str()
        .unwrap()
        .to_string();
    assert!(
        status.starts_with("unsupported: needs ")
            && status.contains("pattern")
            && status.contains("filter:feGaussianBlur"),
        "{plugin}: {status}"
    );
}

#[test]
fn vello_cpu_matches_the_reference_on_every_layer_path() {
    let dir = scenes();
    let (_, rows) = run(&["vello-cpu", "resvg"], dir.path(), &[]);
    check_renderer(&rows, "vello-cpu", &[]);
    // vello_cpu has a per-draw aliasing threshold, so crispEdges is rendered, not refused.
    let crisp = row(&rows, "vello-cpu", "crisp.svg");
    assert_eq!(crisp["status"], "ok");
    assert!(mae_share(crisp) < MAE_LIMIT, "{crisp}");
    let layered = &row(&rows, "vello-cpu", "layered.svg")["counters"];
    // Two clip paths become masks (the union of two shapes, and the masks themselves).
    assert!(layered["mask_layers"].as_f64().unwrap() >= 3.0, "{layered}");
    assert_eq!(
        row(&rows, "vello-cpu", "shapes.svg")["counters"]["layers"],
        0.0
    );
}

#[test]
fn vello_cpu_threads_and_f32_pipeline_draw_the_same_picture() {
    let dir = scene_dir(&["layers.svg", "gradients.svg"], &[]);
    let image = |knobs: &[&str]| {
        let (run_dir, rows) = run(&["vello-cpu"], dir.path(), knobs);
        let r = row(&rows, "vello-cpu", "layers.svg");
        assert_eq!(r["status"], "ok", "{r}");
        (
            read_png(&run_dir.join(r["image"].as_str().unwrap())),
            r["counters"].clone(),
        )
    };
    let (single, _) = image(&[]);
    let (threaded, counters) = image(&["--knob", "threads=2"]);
    assert_eq!(counters["threads"], 2.0);
    let (f32_pipeline, _) = image(&["--knob", "pipeline=f32"]);
    for other in [&threaded, &f32_pipeline] {
        let c = compare(&single, other, 2).unwrap();
        assert!(c.mae < 0.5, "mean difference {} levels", c.mae);
    }
}

#[test]
fn vello_matches_the_reference_on_the_adapter() {
    let dir = scenes();
    let (_, rows) = run(&["vello", "resvg"], dir.path(), &[]);
    let first = row(&rows, "vello", "shapes.svg");
    let status = first["status"].as_str().unwrap();
    if status.contains("no GPU adapter found") || status.contains("no compute shaders") {
        eprintln!("skipped: vello has no usable adapter here ({status})");
        return;
    }
    // vello 0.12's gradient ramps differ from resvg's by a few levels almost everywhere (and a
    // wedge of a focal radial gradient is off on lavapipe), where vello-cpu, fed the same
    // gradients, is within bounds: a finding about vello, recorded in the README.
    check_renderer(&rows, "vello", &["gradients.svg"]);
    // vello has no per-draw anti-aliasing switch: crispEdges is refused, not drawn wrong.
    assert_eq!(
        row(&rows, "vello", "crisp.svg")["status"],
        "unsupported: needs no-anti-alias"
    );
    assert!(first["device"]["adapter"].is_string(), "{first}");
    assert!(first["counters"]["encoding_bytes"].as_f64().unwrap() > 0.0);
    // The MSAA methods are their own pipelines, created on first use.
    let (_, rows16) = run(&["vello"], dir.path(), &["--knob", "aa=msaa16"]);
    let r = row(&rows16, "vello", "layered.svg");
    assert_eq!(r["status"], "ok", "{r}");
    assert!(mae_share(r) < MAE_LIMIT, "{r}");
}

#[test]
fn regression_job_budget_stops_sampling_a_slow_renderer_early() {
    // vello takes 0.5 s per frame of the city map on lavapipe: 66 frames ran past the 30 s job
    // timeout. The faulty fixture's `sleep1s@render.svg` sleeps a second per frame: with a
    // budget of 2 s the job keeps the minimum of 3 dry and 5 wet samples and ends well inside
    // its timeout, instead of taking 65 s.
    let dir = scene_dir(&[], &[("sleep1s@render.svg", CRISP.as_bytes())]);
    let out = tempfile::tempdir().unwrap();
    let faulty = crate::support::plugin_file("vgpu_fixture_faulty");
    host(
        &[
            "run",
            "--plugin",
            faulty.to_str().unwrap(),
            "--suite",
            "render",
            "--assets",
            dir.path().to_str().unwrap(),
            "--frames",
            "50",
            "--job-budget",
            "2",
            "--timeout",
            "40",
            "--size",
            "32",
            "--no-images",
            "--out",
            out.path().to_str().unwrap(),
        ],
        None,
    )
    .ok();
    let rows = rows(&only_run_dir(out.path()));
    let r = &rows[0];
    assert_eq!(r["status"], "ok", "{r}");
    // Its cold frame alone took over a tenth of the budget: the floors are 1 dry, 3 wet.
    assert_eq!(r["dry_ns"]["n"], 1, "{r}");
    assert_eq!(r["wet_ns"]["n"], 3, "{r}");
    assert_eq!(r["sampling"]["wet"], "capped (time)", "{r}");
}
