//! The pathfinder plugin on whatever GL driver the machine has (Mesa llvmpipe through EGL in
//! CI; skipped, saying why, without one): what it draws matches the reference, what it cannot
//! draw is refused with the reason, and a machine without a working EGL gets one clear error
//! per job while the suite goes on.

use std::path::Path;

use crate::support::{host, only_run_dir, rows, scene_dir};

/// A linear gradient under a skew and a non-uniform scale (Pathfinder 0.5's gradients have no
/// transform, so the plugin maps the gradient line into output space itself), and a clip.
const SKEWED: &str = r##"<svg xmlns="http://www.w3.org/2000/svg" width="128" height="128">
  <defs>
    <linearGradient id="g" x1="0" y1="0" x2="1" y2="0" gradientTransform="skewX(30)">
      <stop offset="0" stop-color="#f00"/><stop offset="1" stop-color="#00f"/>
    </linearGradient>
    <clipPath id="c"><circle cx="96" cy="96" r="28"/></clipPath>
  </defs>
  <g transform="scale(1 0.5)"><rect x="8" y="8" width="112" height="100" fill="url(#g)"/></g>
  <rect x="64" y="64" width="64" height="64" fill="#c80" clip-path="url(#c)"/>
</svg>"##;

/// A radial gradient: Pathfinder 0.5 paints its fully covered tiles black on llvmpipe, so the
/// plugin does not declare radial gradients.
const RADIAL: &str = r##"<svg xmlns="http://www.w3.org/2000/svg" width="64" height="64"><defs><radialGradient id="r"><stop offset="0" stop-color="#fff"/><stop offset="1" stop-color="#000"/></radialGradient></defs><g transform="scale(1 0.5)"><rect width="64" height="128" fill="url(#r)"/></g></svg>"##;

/// A subpath of a single point (resvg's `shapes/path/M-L-M.svg`): Pathfinder 0.5's tiler
/// panicked on it.
const TRAILING_MOVE: &str = r##"<svg xmlns="http://www.w3.org/2000/svg" width="64" height="64"><path d="M 8 8 L 56 56 M 60 60" fill="none" stroke="#000" stroke-width="4"/><path d="M 8 56 L 56 56 L 32 8 Z M 60 4" fill="#08c"/></svg>"##;

fn run(scenes: &Path, env: Option<(&str, &str)>) -> Vec<serde_json::Value> {
    let out = tempfile::tempdir().unwrap().keep();
    let args = [
        "run",
        "--plugin",
        "pathfinder",
        "--plugin",
        "resvg",
        "--suite",
        "render",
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
    ];
    match env {
        None => {
            host(&args, None).ok();
        }
        Some((k, v)) => {
            let status = std::process::Command::new(crate::support::host_bin())
                .args(args)
                .current_dir(crate::support::root())
                .env_remove("VGPU_PLUGIN_PATH")
                .env(k, v)
                .status()
                .unwrap();
            assert!(status.success(), "host run failed");
        }
    }
    rows(&only_run_dir(&out))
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

#[test]
fn pathfinder_matches_the_reference_and_refuses_what_it_lacks() {
    crate::support::ensure_plugins();
    let dir = scene_dir(
        &["shapes.svg", "strokes.svg", "layers.svg"],
        &[
            ("skewed.svg", SKEWED.as_bytes()),
            ("radial.svg", RADIAL.as_bytes()),
            ("trailing-move.svg", TRAILING_MOVE.as_bytes()),
        ],
    );
    let rows = run(dir.path(), None);
    let first = row(&rows, "pathfinder", "shapes.svg");
    let status = first["status"].as_str().unwrap();
    if status.starts_with("error:") && status.contains("EGL") || status.contains("no GL driver") {
        eprintln!("skipped: pathfinder has no GL driver here ({status})");
        return;
    }
    for scene in [
        "shapes.svg",
        "strokes.svg",
        "skewed.svg",
        "trailing-move.svg",
    ] {
        let r = row(&rows, "pathfinder", scene);
        assert_eq!(r["status"], "ok", "{scene}: {r}");
        let limit = 2.0 * mae_share(row(&rows, "resvg", scene)) + 0.002;
        let mae = mae_share(r);
        assert!(mae < limit, "{scene}: mean error {mae}, limit {limit}");
    }
    assert!(first["device"]["adapter"].is_string(), "{first}");
    assert!(first["counters"]["alpha_tiles"].as_f64().unwrap() > 0.0);
    assert_eq!(
        row(&rows, "pathfinder", "layers.svg")["status"],
        "unsupported: needs group-opacity, mask, blend:multiply"
    );
    assert_eq!(
        row(&rows, "pathfinder", "radial.svg")["status"],
        "unsupported: needs paint:radial-gradient"
    );
}

#[test]
fn pathfinder_without_a_gl_driver_says_so_and_the_suite_goes_on() {
    crate::support::ensure_plugins();
    let dir = scene_dir(&["shapes.svg"], &[]);
    // glvnd's libEGL with no vendor library: EGL loads but has no display.
    let rows = run(
        dir.path(),
        Some((
            "__EGL_VENDOR_LIBRARY_FILENAMES",
            "/nonexistent/egl_vendor.json",
        )),
    );
    let status = row(&rows, "pathfinder", "shapes.svg")["status"]
        .as_str()
        .unwrap()
        .to_string();
    assert!(
        status.starts_with("error: ") && (status.contains("EGL") || status.contains("GL driver")),
        "{status}"
    );
    assert_eq!(row(&rows, "resvg", "shapes.svg")["status"], "ok");
}
