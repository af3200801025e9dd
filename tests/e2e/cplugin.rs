//! C plugins: the versioned function tables of `plugin-api/include/vgpu_plugin.h`, exercised
//! with renderers written in C and built by the C compiler: `renderer.c` (a v1 table, SVG
//! source in) and `scene.c` (a v2 table: the display list, knobs, counters, init options and
//! premultiplied BGRA8 rows with padding).

use crate::support::{c_plugin, ensure_plugins, host, host_bin, only_run_dir, root, rows};

const RECTS: &[u8] = br##"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="80">
  <rect x="10" y="10" width="50.5" height="30.25" fill="#ff0000"/>
  <rect x="30" y="20" width="60" height="50" fill="#0000ff" fill-opacity="0.5"/>
</svg>"##;

const CIRCLE_WITH_STROKE: &[u8] = br##"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="20"><circle cx="10" cy="10" r="5" stroke="black"/></svg>"##;

#[test]
fn a_c_renderer_is_listed_and_measured_like_any_other() {
    let so = c_plugin(&[]);
    let dir = so.parent().unwrap().to_str().unwrap();
    let list = host(&["list", "-v", "--plugin-dir", dir], None).ok();
    let line = list
        .lines()
        .find(|l| l.contains("c-rects"))
        .unwrap_or_else(|| panic!("{list}"));
    assert!(
        line.contains("renderer") && line.contains("cpu") && line.contains("svg"),
        "{line}"
    );
    assert!(
        list.contains("c-rects features: fill:nonzero, paint:solid"),
        "{list}"
    );

    let scenes = crate::support::scene_dir(
        &[],
        &[("rects.svg", RECTS), ("stroked.svg", CIRCLE_WITH_STROKE)],
    );
    let out = tempfile::tempdir().unwrap();
    host(
        &[
            "run",
            "--plugin",
            so.to_str().unwrap(),
            "--suite",
            "render",
            "--assets",
            scenes.path().to_str().unwrap(),
            "--frames",
            "5",
            "--out",
            out.path().to_str().unwrap(),
        ],
        None,
    )
    .ok();
    let rows = rows(&only_run_dir(out.path()));
    let rects = rows.iter().find(|r| r["scene"] == "rects.svg").unwrap();
    assert_eq!(rects["status"], "ok", "{rects}");
    assert_eq!(rects["wet_ns"]["n"], 5);
    assert_eq!(rects["device"]["abi"], "C table v1");
    // Exact-coverage rectangles: close to the supersampled reference.
    let mae = rects["accuracy"]["mae_0_255"].as_f64().unwrap() / 255.0 * 100.0;
    assert!(mae < 0.2, "mean error {mae}%");
    // It declared no strokes, so the stroked scene never reached it.
    let stroked = rows.iter().find(|r| r["scene"] == "stroked.svg").unwrap();
    let status = stroked["status"].as_str().unwrap();
    assert!(status.starts_with("unsupported: needs stroke"), "{status}");
}

#[test]
fn a_failing_or_crashing_c_renderer_costs_one_row() {
    ensure_plugins();
    let so = c_plugin(&[]);
    for (fault, expected) in [
        ("segfault@render", "crashed: SIGSEGV"),
        ("error@prepare", "error: deliberate error in prepare"),
        (
            "null@create",
            "error: renderer factory failed: create() returned NULL",
        ),
    ] {
        let scenes = crate::support::scene_dir(&[], &[("rects.svg", RECTS)]);
        let out = tempfile::tempdir().unwrap();
        let o = std::process::Command::new(host_bin())
            .current_dir(root())
            .env_remove("VGPU_PLUGIN_PATH")
            .env("VGPU_NO_HOST_COST", "1")
            .env("VGPU_C_FAULT", fault)
            .args(["run", "--plugin", so.to_str().unwrap(), "--suite", "render"])
            .args(["--assets", scenes.path().to_str().unwrap()])
            .args(["--out", out.path().to_str().unwrap()])
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{fault}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let rows = rows(&only_run_dir(out.path()));
        assert_eq!(rows.len(), 1);
        let status = rows[0]["status"].as_str().unwrap();
        assert!(status.starts_with(expected), "{fault}: {status}");
    }
}

#[test]
fn a_c_table_of_another_version_is_refused_naming_both() {
    let so = c_plugin(&["VGPU_FIXTURE_ABI=3"]);
    let dir = so.parent().unwrap().to_str().unwrap();
    let list = host(&["list", "--plugin-dir", dir], None).ok();
    let line = list
        .lines()
        .find(|l| l.starts_with("refused: ") && l.contains("libvgpu_fixture_c_rects.so"))
        .unwrap_or_else(|| panic!("{list}"));
    assert!(
        line.ends_with(
            "C ABI version mismatch: host reads vgpu_plugin_v1 and vgpu_plugin_v2 tables (versions 1 and 2), plugin's table is version 3"
        ),
        "{line}"
    );
}

#[test]
fn a_c_table_with_a_null_function_is_refused_naming_it() {
    let so = c_plugin(&["VGPU_FIXTURE_NO_RENDER"]);
    let dir = so.parent().unwrap().to_str().unwrap();
    let list = host(&["list", "--plugin-dir", dir], None).ok();
    assert!(
        list.lines().any(|l| l.starts_with("refused: ")
            && l.ends_with("libvgpu_fixture_c_rects.so: bad C plugin table: `render` is NULL")),
        "{list}"
    );
}

/// The v2 fixture (`tests/fixtures/c-renderer/scene.c`), built with `defines`.
fn c_scene_plugin(defines: &[&str]) -> std::path::PathBuf {
    crate::support::c_library(
        "tests/fixtures/c-renderer/scene.c",
        "libvgpu_fixture_c_scene.so",
        defines,
    )
}

/// Runs `plugins` on `scenes` (with VGPU_C_FAULT=`fault` when given); the rows.
fn run_c(
    plugins: &[&str],
    scenes: &std::path::Path,
    fault: Option<&str>,
    extra: &[&str],
) -> Vec<serde_json::Value> {
    ensure_plugins();
    let out = tempfile::tempdir().unwrap();
    let mut cmd = std::process::Command::new(host_bin());
    cmd.current_dir(root())
        .env_remove("VGPU_PLUGIN_PATH")
        .env("VGPU_NO_HOST_COST", "1");
    if let Some(f) = fault {
        cmd.env("VGPU_C_FAULT", f);
    }
    cmd.args(["run", "--suite", "render", "--frames", "3", "--dry", "2"]);
    for p in plugins {
        cmd.args(["--plugin", p]);
    }
    cmd.args(["--assets", scenes.to_str().unwrap()])
        .args(["--out", out.path().to_str().unwrap()])
        .args(extra);
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    rows(&only_run_dir(out.path()))
}

#[test]
fn a_v2_display_list_renderer_gets_the_scene_options_and_knobs_and_hands_back_bgra() {
    let so = c_scene_plugin(&[]);
    let dir = so.parent().unwrap().to_str().unwrap();
    let list = host(&["list", "-v", "--plugin-dir", dir], None).ok();
    let line = list
        .lines()
        .find(|l| l.contains("c-scene"))
        .unwrap_or_else(|| panic!("{list}"));
    assert!(line.contains("scene"), "{line}");
    assert!(
        list.contains("knob coverage = exact (exact/center)"),
        "{list}"
    );

    let scenes = crate::support::scene_dir(&[], &[("rects.svg", RECTS)]);
    let rows = run_c(&[so.to_str().unwrap()], scenes.path(), None, &[]);
    let r = &rows[0];
    assert_eq!(r["status"], "ok", "{r}");
    assert_eq!(r["device"]["abi"], "C table v2");
    assert_eq!(r["device"]["adapter"], "c-scene fixture");
    // Init options reached C: the generic families the host sets for every renderer.
    assert!(r["device"]["serif"].as_str().is_some(), "{r}");
    assert_eq!(r["counters"]["rects"], 2.0);
    // BGRA rows with padding, converted by the host after the timed readback.
    assert!(r["readback_ns"]["n"].as_u64().unwrap() > 0);
    assert_eq!(r["convert_ns"]["n"], r["readback_ns"]["n"], "{r}");
    let mae = r["accuracy"]["mae_0_255"].as_f64().unwrap() / 255.0 * 100.0;
    assert!(
        mae < 0.2,
        "mean error {mae}% (channels swapped or rows misread?)"
    );

    // The knob reaches prepare: pixel-centre coverage is aliased, so less accurate.
    let centre = run_c(
        &[so.to_str().unwrap()],
        scenes.path(),
        None,
        &["--knob", "coverage=center"],
    );
    let aliased = centre[0]["accuracy"]["mae_0_255"].as_f64().unwrap() / 255.0 * 100.0;
    assert!(aliased > mae, "center {aliased}% vs exact {mae}%");
}

#[test]
fn v2_errors_keep_their_words_and_escaped_exceptions_say_what_they_were() {
    let so = c_scene_plugin(&[]);
    let scenes = crate::support::scene_dir(&[], &[("rects.svg", RECTS)]);
    for (fault, expected) in [
        (
            "error@create",
            "error: renderer factory failed: no licence for this renderer",
        ),
        // VGPU_ERR_UNSUPPORTED's text is kept as the plugin wrote it.
        ("unsupported@prepare", "unsupported: scenes on a Tuesday"),
        (
            "cpp_exception@render",
            "panicked: C++ exception std::runtime_error: the canvas went away (uncaught: the worker aborted)",
        ),
    ] {
        let rows = run_c(&[so.to_str().unwrap()], scenes.path(), Some(fault), &[]);
        assert_eq!(rows[0]["status"], expected, "{fault}");
    }
}

#[test]
fn bad_v2_tables_are_refused_with_every_reason_on_one_line() {
    for (define, expected) in [
        (
            "VGPU_FIXTURE_BAD_FEATURES",
            "bad C plugin table: unknown features `fill`, `gradient:linear` in `features` (known: fill:nonzero",
        ),
        (
            "VGPU_FIXTURE_MISSING_SYMBOL",
            "unresolved symbol `vgpu_fixture_not_linked`",
        ),
    ] {
        let so = c_scene_plugin(&[define]);
        let dir = so.parent().unwrap().to_str().unwrap();
        let list = host(&["list", "--plugin-dir", dir], None).ok();
        let line = list
            .lines()
            .find(|l| l.starts_with("refused: ") && l.contains("libvgpu_fixture_c_scene.so"))
            .unwrap_or_else(|| panic!("{define}: {list}"));
        assert!(line.contains(expected), "{define}: {line}");
    }
}
