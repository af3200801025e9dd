//! Renderers built from system packages by `host/contrib/build-system-plugins.sh` (cairo): run
//! and judged like every other renderer where they are built (CI builds them), and named by
//! `host list` as not built where they are not.

use crate::support::{host, only_run_dir, root, rows, scene_dir};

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

/// Whether `plugins/libvgpu_<name>.so` is built; when not, checks that `host list` names it
/// as not built and says the test is skipped.
fn built_or_named(name: &str) -> bool {
    if root().join(format!("plugins/libvgpu_{name}.so")).is_file() {
        return true;
    }
    let list = host(&["list"], None).ok();
    assert!(
        list.lines()
            .any(|l| l.starts_with("not built: ") && l.contains(name)),
        "{list}"
    );
    eprintln!("skipped: {name} is not built here (host/contrib/build-system-plugins.sh)");
    false
}

/// `plugin` and resvg on the scenes of `dir`, at 256 px (with `extra` arguments); the rows.
fn beside_resvg(plugin: &str, dir: &std::path::Path, extra: &[&str]) -> Vec<serde_json::Value> {
    let out = tempfile::tempdir().unwrap();
    let mut args = vec![
        "run",
        "--plugin",
        plugin,
        "--plugin",
        "resvg",
        "--suite",
        "render",
        "--assets",
        dir.to_str().unwrap(),
        "--frames",
        "3",
        "--dry",
        "1",
        "--size",
        "256",
        "--out",
        out.path().to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    host(&args, None).ok();
    rows(&only_run_dir(out.path()))
}

/// Asserts that `plugin` drew `scene` (status ok) within twice resvg's error plus `margin`, or
/// within `absolute` when given; the row.
fn drawn_like_resvg<'a>(
    rows: &'a [serde_json::Value],
    plugin: &str,
    scene: &str,
    margin: f64,
    absolute: Option<f64>,
) -> &'a serde_json::Value {
    let r = row(rows, plugin, scene);
    assert_eq!(r["status"], "ok", "{plugin} / {scene}: {r}");
    let limit = absolute.unwrap_or_else(|| 2.0 * mae_share(row(rows, "resvg", scene)) + margin);
    let mae = mae_share(r);
    assert!(
        mae < limit,
        "{plugin} / {scene}: mean error {mae}, limit {limit}"
    );
    r
}

#[test]
fn cairo_draws_the_display_list_within_resvg_s_error_or_is_named_as_not_built() {
    if !built_or_named("cairo") {
        return;
    }
    let pixel = std::fs::read(root().join("tests/fixtures/pixel.png")).unwrap();
    let crisp = br##"<svg xmlns="http://www.w3.org/2000/svg" width="64" height="64"><circle cx="32" cy="32" r="20" fill="#333" shape-rendering="crispEdges"/></svg>"##;
    let dir = scene_dir(
        &[
            "shapes.svg",
            "strokes.svg",
            "gradients.svg",
            "layers.svg",
            "effects.svg",
        ],
        &[
            ("layered.svg", crate::vello::LAYERED.as_bytes()),
            ("pixel.png", &pixel),
            ("crisp.svg", crisp),
        ],
    );
    let rows = beside_resvg("cairo", dir.path(), &[]);
    for scene in [
        "shapes.svg",
        "strokes.svg",
        "gradients.svg",
        "layers.svg",
        "effects.svg",
        "layered.svg",
        "crisp.svg",
    ] {
        let r = drawn_like_resvg(&rows, "cairo", scene, 0.002, None);
        // cairo's premultiplied BGRA is converted after the timed readback.
        assert!(r["convert_ns"]["n"].as_u64().unwrap() > 0, "{scene}: {r}");
    }
    let first = row(&rows, "cairo", "shapes.svg");
    assert_eq!(first["device"]["abi"], "C table v2");
    assert!(first["plugin_version"]
        .as_str()
        .unwrap()
        .contains("cairo 1."));
    assert!(
        row(&rows, "cairo", "layers.svg")["counters"]["layers"]
            .as_f64()
            .unwrap()
            > 0.0
    );
}

#[test]
fn librsvg_reads_the_svg_itself_within_resvg_s_error_or_is_named_as_not_built() {
    if !built_or_named("librsvg") {
        return;
    }
    // A filter and a pattern: the C display list cannot carry them, SVG input can.
    let filtered = br##"<svg xmlns="http://www.w3.org/2000/svg" width="64" height="64"><defs><filter id="b"><feGaussianBlur stdDeviation="2"/></filter><pattern id="p" width="8" height="8" patternUnits="userSpaceOnUse"><rect width="4" height="4"/></pattern></defs><rect width="64" height="32" fill="url(#p)"/><rect y="36" width="64" height="24" fill="#08f" filter="url(#b)"/></svg>"##;
    let dir = scene_dir(
        &["shapes.svg", "strokes.svg", "layers.svg"],
        &[("filtered.svg", filtered)],
    );
    let rows = beside_resvg("librsvg", dir.path(), &[]);
    for scene in ["shapes.svg", "strokes.svg", "layers.svg", "filtered.svg"] {
        drawn_like_resvg(&rows, "librsvg", scene, 0.003, None);
    }
}

#[test]
fn qpainter_draws_the_display_list_within_resvg_s_error_or_is_named_as_not_built() {
    if !built_or_named("qpainter") {
        return;
    }
    let pixel = std::fs::read(root().join("tests/fixtures/pixel.png")).unwrap();
    let dir = scene_dir(
        &[
            "shapes.svg",
            "strokes.svg",
            "gradients.svg",
            "layers.svg",
            "effects.svg",
        ],
        &[
            ("layered.svg", crate::vello::LAYERED.as_bytes()),
            ("pixel.png", &pixel),
        ],
    );
    let rows = beside_resvg("qpainter", dir.path(), &[]);
    for scene in [
        "shapes.svg",
        "strokes.svg",
        "gradients.svg",
        "layers.svg",
        "effects.svg",
        "layered.svg",
    ] {
        // Qt's gradients differ from the reference by a few levels (interpolation): 2%.
        let absolute = (scene == "gradients.svg").then_some(0.02);
        drawn_like_resvg(&rows, "qpainter", scene, 0.002, absolute);
    }
    assert!(row(&rows, "qpainter", "shapes.svg")["plugin_version"]
        .as_str()
        .unwrap()
        .starts_with("Qt 5."));
}

#[test]
fn thorvg_draws_the_display_list_within_resvg_s_error_or_is_named_as_not_built() {
    if !built_or_named("thorvg") {
        return;
    }
    let dir = scene_dir(
        &[
            "shapes.svg",
            "strokes.svg",
            "gradients.svg",
            "layers.svg",
            "effects.svg",
        ],
        &[],
    );
    let rows = beside_resvg("thorvg", dir.path(), &[]);
    for scene in [
        "shapes.svg",
        "strokes.svg",
        "gradients.svg",
        "layers.svg",
        "effects.svg",
    ] {
        drawn_like_resvg(&rows, "thorvg", scene, 0.002, None);
    }
    assert!(row(&rows, "thorvg", "shapes.svg")["plugin_version"]
        .as_str()
        .unwrap()
        .starts_with("ThorVG 1."));
    // Its second input mode: ThorVG's own SVG loader on the source.
    let svg = beside_resvg("thorvg", dir.path(), &["--knob", "loader=svg"]);
    for scene in ["shapes.svg", "strokes.svg", "layers.svg"] {
        let r = drawn_like_resvg(&svg, "thorvg", scene, 0.002, None);
        assert_eq!(r["counters"]["paints"], 1.0, "one picture: {r}");
    }
}

#[test]
fn blend2d_draws_what_it_declares_within_resvg_s_error_or_is_named_as_not_built() {
    if !built_or_named("blend2d") {
        return;
    }
    let dir = scene_dir(&["shapes.svg", "gradients.svg", "strokes.svg"], &[]);
    let rows = beside_resvg("blend2d", dir.path(), &[]);
    for scene in ["shapes.svg", "gradients.svg"] {
        drawn_like_resvg(&rows, "blend2d", scene, 0.002, None);
    }
    // The 2019 beta's stroker ignores dash arrays: not declared, so refused, never drawn solid.
    assert_eq!(
        row(&rows, "blend2d", "strokes.svg")["status"],
        "unsupported: needs stroke:dash"
    );
}
