//! C plugins: the versioned function table of `plugin-api/include/vgpu_plugin.h`, exercised
//! with a renderer written in C and built by the C compiler.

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
    assert_eq!(rects["wet"]["n"], 5);
    assert_eq!(rects["device"]["abi"], "C table v1");
    // Exact-coverage rectangles: close to the supersampled reference.
    let mae = rects["accuracy"]["mae"].as_f64().unwrap() / 255.0 * 100.0;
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
    let so = c_plugin(&["VGPU_FIXTURE_ABI=2"]);
    let dir = so.parent().unwrap().to_str().unwrap();
    let list = host(&["list", "--plugin-dir", dir], None).ok();
    let line = list
        .lines()
        .find(|l| l.starts_with("refused: ") && l.contains("libvgpu_fixture_c_rects.so"))
        .unwrap_or_else(|| panic!("{list}"));
    assert!(
        line.ends_with(
            "C ABI version mismatch: host reads vgpu_plugin_v1 tables (version 1), plugin's table is version 2"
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
