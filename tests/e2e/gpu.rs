//! wgpu-tess on whatever adapter the machine has (Mesa lavapipe in CI): it renders what resvg
//! renders, within a stated tolerance, and pays for layers only when a scene has them. Without
//! any adapter the tests say they were skipped and why.

use std::path::{Path, PathBuf};

use vgpu_host::analyze::image::compare;

use crate::support::{host, only_run_dir, read_png, root, rows, scene_dir};

/// Mean absolute error allowed per channel, as a share of full scale, against resvg at msaa 4.
/// The two differ in anti-aliasing (4 samples vs analytic coverage) and in gradient
/// interpolation details, so edges and ramps differ by a few levels.
const MAE_LIMIT: f64 = 0.015;

const EVENODD: &str = r##"<svg xmlns="http://www.w3.org/2000/svg" width="128" height="128"><path d="M64 8 L96 120 L8 48 L120 48 L32 120 Z" fill="#a0a" fill-rule="evenodd"/><path d="M64 8 L96 120 L8 48 L120 48 L32 120 Z" fill="none" stroke="#000" stroke-width="1" transform="translate(0 0)"/></svg>"##;

/// Runs both renderers on `scenes`; `None` (after saying why) when there is no GPU adapter.
fn render_both(scenes: &Path, extra: &[&str]) -> Option<(PathBuf, Vec<serde_json::Value>)> {
    let out = tempfile::tempdir().unwrap().keep();
    let mut args = vec![
        "run",
        "--plugin",
        "wgpu-tess",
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
        "--size",
        "256",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    host(&args, None).ok();
    let dir = only_run_dir(&out);
    let rows = rows(&dir);
    if let Some(r) = rows.iter().find(|r| {
        r["plugin"] == "wgpu-tess"
            && r["status"]
                .as_str()
                .unwrap()
                .contains("no GPU adapter found")
    }) {
        eprintln!(
            "skipped: wgpu-tess has no adapter here ({}); install mesa-vulkan-drivers for lavapipe",
            r["status"]
        );
        return None;
    }
    Some((dir, rows))
}

fn row<'a>(rows: &'a [serde_json::Value], plugin: &str, scene: &str) -> &'a serde_json::Value {
    rows.iter()
        .find(|r| r["plugin"] == plugin && r["scene"] == scene)
        .unwrap_or_else(|| panic!("no row for {plugin} / {scene}"))
}

#[test]
fn wgpu_tess_matches_resvg_on_basic_scenes() {
    let scenes = scene_dir(
        &["shapes.svg", "gradients.svg", "strokes.svg", "effects.svg"],
        &[("evenodd.svg", EVENODD.as_bytes())],
    );
    let Some((dir, rows)) = render_both(scenes.path(), &[]) else {
        return;
    };
    for scene in [
        "shapes.svg",
        "gradients.svg",
        "strokes.svg",
        "effects.svg",
        "evenodd.svg",
    ] {
        let gpu = row(&rows, "wgpu-tess", scene);
        assert_eq!(gpu["status"], "ok", "{scene}: {gpu}");
        let reference = read_png(&dir.join(row(&rows, "resvg", scene)["image"].as_str().unwrap()));
        let out = read_png(&dir.join(gpu["image"].as_str().unwrap()));
        let d = compare(&reference, &out, 1).unwrap();
        eprintln!(
            "{scene}: mae {:.3} ({:.3}%), max {}, differing {:.2}%",
            d.mae,
            d.mae_fraction() * 100.0,
            d.max_channel,
            d.differing_share * 100.0
        );
        assert!(
            d.mae_fraction() <= MAE_LIMIT,
            "{scene}: mean absolute error {:.4} > {MAE_LIMIT}",
            d.mae_fraction()
        );
    }
    assert!(row(&rows, "wgpu-tess", "effects.svg")["device"]["adapter"].is_string());
}

#[test]
fn layers_are_allocated_only_for_scenes_that_need_them() {
    let scenes = scene_dir(&["shapes.svg", "effects.svg"], &[]);
    let Some((_, rows)) = render_both(scenes.path(), &[]) else {
        return;
    };
    let plain = &row(&rows, "wgpu-tess", "shapes.svg")["counters"];
    assert_eq!(plain["layers_allocated"], 0.0, "{plain}");
    assert_eq!(
        plain["pipelines_created"], 1.0,
        "only the fill pipeline: {plain}"
    );
    assert_eq!(
        plain["draw_calls"], 1.0,
        "one draw call for a scene without layers: {plain}"
    );
    let layered = &row(&rows, "wgpu-tess", "effects.svg")["counters"];
    assert!(
        layered["layers_allocated"].as_f64().unwrap() >= 1.0,
        "{layered}"
    );
    assert_eq!(
        layered["pipelines_created"], 2.0,
        "fill + composite: {layered}"
    );
}

#[test]
fn msaa_knob_changes_the_edges_and_unsupported_counts_are_refused() {
    let scenes = scene_dir(&["shapes.svg"], &[]);
    let Some((dir1, rows1)) = render_both(scenes.path(), &["--knob", "msaa=1"]) else {
        return;
    };
    let (dir4, rows4) =
        render_both(scenes.path(), &["--knob", "msaa=4"]).expect("adapter seen above");
    let img = |dir: &Path, rows: &[serde_json::Value]| {
        read_png(
            &dir.join(
                row(rows, "wgpu-tess", "shapes.svg")["image"]
                    .as_str()
                    .unwrap(),
            ),
        )
    };
    let reference = read_png(
        &dir4.join(
            row(&rows4, "resvg", "shapes.svg")["image"]
                .as_str()
                .unwrap(),
        ),
    );
    let e1 = compare(&reference, &img(&dir1, &rows1), 1).unwrap();
    let e4 = compare(&reference, &img(&dir4, &rows4), 1).unwrap();
    assert!(
        e4.mae < e1.mae,
        "4 samples are closer to the reference than 1: {} vs {}",
        e4.mae,
        e1.mae
    );
    assert_eq!(
        row(&rows1, "wgpu-tess", "shapes.svg")["counters"]["msaa"],
        1.0
    );
    let (_, rows16) =
        render_both(scenes.path(), &["--knob", "msaa=16"]).expect("adapter seen above");
    let r = row(&rows16, "wgpu-tess", "shapes.svg");
    let status = r["status"].as_str().unwrap();
    assert!(
        status == "ok" || status.starts_with("unsupported: needs msaa 16 on"),
        "{status}"
    );
}

#[test]
fn unsupported_effects_get_a_row_saying_what_is_missing() {
    let scenes = scene_dir(&["layers.svg"], &[]);
    let Some((_, rows)) = render_both(scenes.path(), &[]) else {
        return;
    };
    assert_eq!(
        row(&rows, "wgpu-tess", "layers.svg")["status"],
        "unsupported: needs blend:multiply"
    );
    assert_eq!(row(&rows, "resvg", "layers.svg")["status"], "ok");
    let _ = root();
}

#[test]
fn regression_wgpu_tess_scene_whose_geometry_vanishes_renders_empty() {
    // A flat cubic and a zero-width stroke tessellate to no triangles; the plugin used to bind
    // an empty index buffer and panic.
    let flat = br#"<svg xmlns="http://www.w3.org/2000/svg" width="50" height="50"><path d="M10 25 C20 25 30 25 40 25 Z"/><path d="M0 0 L50 50" stroke="black" stroke-width="0"/></svg>"#;
    let scenes = scene_dir(&[], &[("vanishing.svg", flat)]);
    let Some((_, rows)) = render_both(scenes.path(), &[]) else {
        return;
    };
    assert_eq!(row(&rows, "wgpu-tess", "vanishing.svg")["status"], "ok");
}

#[test]
fn regression_zero_length_gradient_paints_its_last_stop() {
    let svg = br#"<svg xmlns="http://www.w3.org/2000/svg" width="50" height="50"><defs><linearGradient id="g" x1="0.5" x2="0.5"><stop offset="0" stop-color="red"/><stop offset="1" stop-color="blue"/></linearGradient></defs><rect width="50" height="50" fill="url(#g)"/></svg>"#;
    let scenes = scene_dir(&[], &[("zero-gradient.svg", svg)]);
    let Some((dir, rows)) = render_both(scenes.path(), &[]) else {
        return;
    };
    let img = read_png(
        &dir.join(
            row(&rows, "wgpu-tess", "zero-gradient.svg")["image"]
                .as_str()
                .unwrap(),
        ),
    );
    let centre = ((img.height / 2 * img.width + img.width / 2) * 4) as usize;
    assert_eq!(
        &img.data[centre..centre + 4],
        &[0, 0, 255, 255],
        "blue, the last stop"
    );
}

#[test]
fn a_gpu_renderer_on_a_software_adapter_has_its_sweep_skipped_unless_asked() {
    let scenes = scene_dir(&[], &[("star.svg", EVENODD.as_bytes())]);
    let out = tempfile::tempdir().unwrap();
    let base = [
        "run",
        "--plugin",
        "wgpu-tess",
        "--suite",
        "render",
        "--suite",
        "sweep",
        "--assets",
        scenes.path().to_str().unwrap(),
        "--frames",
        "2",
        "--dry",
        "1",
        "--size",
        "64",
        "--no-host-cost",
        "--out",
        out.path().to_str().unwrap(),
    ];
    let run = host(&[&base[..], &["--name", "plain"]].concat(), None);
    run.ok();
    let rows = rows_of(&out.path().join("plain"));
    if !ok_on_software_adapter(row(&rows, "wgpu-tess", "star.svg")) {
        return;
    }
    let sweep: Vec<_> = rows.iter().filter(|r| r["suite"] == "sweep").collect();
    // The render suite's own setting reuses its row; every other setting is skipped.
    let reused = sweep
        .iter()
        .filter(|r| r["device"]["measured_as"].is_string())
        .count();
    assert!(reused >= 1, "{sweep:?}");
    let skipped: Vec<_> = sweep
        .iter()
        .filter(|r| r["status"].as_str().unwrap().contains("software adapter"))
        .collect();
    assert_eq!(skipped.len() + reused, sweep.len(), "{sweep:?}");
    assert!(
        run.stderr()
            .contains("wgpu-tess runs on a software adapter")
            && run.stderr().contains("--software-sweep"),
        "{}",
        run.stderr()
    );
    // Asked for, the settings run.
    host(
        &[&base[..], &["--name", "asked", "--software-sweep"]].concat(),
        None,
    )
    .ok();
    let rows = rows_of(&out.path().join("asked"));
    assert!(!rows
        .iter()
        .any(|r| r["status"].as_str().unwrap().contains("software adapter")));
    assert!(
        rows.iter()
            .filter(|r| r["suite"] == "sweep" && r["status"] == "ok")
            .count()
            > reused
    );
}

#[test]
fn a_gpu_renderer_on_a_software_adapter_samples_a_quarter_budget_and_no_dry_after_a_slow_cold_frame(
) {
    let scenes = scene_dir(&[], &[("star.svg", EVENODD.as_bytes())]);
    let out = tempfile::tempdir().unwrap();
    // A 40 ms job budget: 10 ms on a software adapter, under any cold frame of llvmpipe.
    host(
        &[
            "run",
            "--plugin",
            "wgpu-tess",
            "--plugin",
            "resvg",
            "--suite",
            "render",
            "--assets",
            scenes.path().to_str().unwrap(),
            "--job-budget",
            "0.04",
            "--size",
            "64",
            "--no-host-cost",
            "--out",
            out.path().to_str().unwrap(),
            "--name",
            "quarter",
        ],
        None,
    )
    .ok();
    let rows = rows_of(&out.path().join("quarter"));
    let gpu = row(&rows, "wgpu-tess", "star.svg");
    if !ok_on_software_adapter(gpu) {
        return;
    }
    let cold_ms = gpu["cold_render_ns"].as_f64().unwrap() / 1e6;
    assert_eq!(gpu["sampling"]["budget_ms"], 10, "{}", gpu["sampling"]);
    if cold_ms > 10.0 {
        assert_eq!(
            gpu["sampling"]["dry"], "skipped (slow on a software adapter)",
            "{}",
            gpu["sampling"]
        );
        assert!(gpu["dry_ns"].is_null(), "{}", gpu["dry_ns"]);
    }
    // Its floor: 2 wet frames when a frame took a tenth of its budget, else 5.
    let floor = if cold_ms > 1.0 { 2 } else { 5 };
    assert!(
        gpu["wet_ns"]["n"].as_u64().unwrap() >= floor,
        "{}",
        gpu["wet_ns"]
    );
    // A CPU renderer beside it keeps the whole budget and its dry samples.
    let cpu = row(&rows, "resvg", "star.svg");
    assert_eq!(cpu["sampling"]["budget_ms"], 40, "{}", cpu["sampling"]);
    assert!(
        cpu["dry_ns"]["n"].as_u64().unwrap() >= 3,
        "{}",
        cpu["dry_ns"]
    );
}

/// Whether wgpu-tess's row is ok on a software adapter (llvmpipe); says it skips otherwise.
fn ok_on_software_adapter(r: &serde_json::Value) -> bool {
    let software = r["device"]["device_type"] == "Cpu"
        || r["device"]["adapter"]
            .as_str()
            .is_some_and(|a| a.contains("llvmpipe"));
    let ok = r["status"].as_str().unwrap().starts_with("ok") && software;
    if !ok {
        eprintln!(
            "skipped: wgpu-tess is not on a software adapter here ({})",
            r["device"]
        );
    }
    ok
}

fn rows_of(dir: &Path) -> Vec<serde_json::Value> {
    rows(dir)
}
