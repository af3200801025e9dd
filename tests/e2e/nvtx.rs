//! NVTX: what a profiler attached to the workers sees, read through an NVTX injection library
//! (the mechanism Nsight uses), so it is checked on machines without NVIDIA tools.

use crate::support::{ensure_plugins, host_bin, only_run_dir, plugin_file, root, rows};

const SQUARE: &[u8] = br#"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="20"><rect width="10" height="10"/></svg>"#;

#[test]
fn every_stage_is_a_range_named_for_the_tool_and_samples_are_marks() {
    ensure_plugins();
    let scenes = crate::support::scene_dir(&[], &[("plain.svg", SQUARE)]);
    let out = tempfile::tempdir().unwrap();
    let log = out.path().join("nvtx.log");
    let o = std::process::Command::new(host_bin())
        .current_dir(root())
        .env_remove("VGPU_PLUGIN_PATH")
        .env(
            "NVTX_INJECTION64_PATH",
            plugin_file("vgpu_fixture_nvtx_inject"),
        )
        .env("VGPU_NVTX_LOG", &log)
        .env("VGPU_NO_HOST_COST", "1")
        .args([
            "run",
            "--plugin",
            plugin_file("vgpu_fixture_null").to_str().unwrap(),
        ])
        .args([
            "--plugin",
            "lyon",
            "--suite",
            "render",
            "--suite",
            "tessellate",
        ])
        .args(["--assets", scenes.path().to_str().unwrap()])
        .args(["--frames", "3", "--dry", "2", "--warmup", "1"])
        .args(["--tess-samples", "4", "--out", out.path().to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(rows(&only_run_dir(out.path()))
        .iter()
        .all(|r| r["status"] == "ok"));
    let text = std::fs::read_to_string(&log).expect("the injection library was loaded");
    let lines: Vec<&str> = text.lines().collect();
    // One worker per plugin, each injected once; every event carries the tool's prefix.
    assert_eq!(
        lines.iter().filter(|l| l.starts_with("injected")).count(),
        2
    );
    let ranges: Vec<&str> = lines
        .iter()
        .filter_map(|l| l.strip_prefix("push (default) "))
        .collect();
    assert!(!ranges.is_empty(), "{text}");
    assert!(
        ranges.iter().all(|r| r.starts_with("vgpu-bench: ")),
        "{text}"
    );
    let pops = lines.iter().filter(|l| **l == "pop (default)").count();
    assert_eq!(ranges.len(), pops, "every range is closed");
    let count = |name: &str| {
        ranges
            .iter()
            .filter(|r| **r == format!("vgpu-bench: {name}"))
            .count()
    };
    // plugin/scene/stage for init, prepare, each frame and each readback.
    assert_eq!(count("null/plain.svg/init"), 1);
    assert_eq!(count("null/plain.svg/prepare (cold)"), 1);
    assert_eq!(count("null/plain.svg/render (cold)"), 1);
    // Two dry samples: a range per (prepare, frame) pair, or one per sample when batched.
    let dry_batch = rows(&only_run_dir(out.path()))
        .iter()
        .find(|r| r["plugin"] == "null")
        .and_then(|r| r["sampling"]["dry_batch"].as_u64())
        .unwrap_or(1);
    if dry_batch == 1 {
        assert_eq!(count("null/plain.svg/render (dry)"), 2);
    } else {
        assert_eq!(count("null/plain.svg/dry (batch)"), 2);
        assert_eq!(count("null/plain.svg/render (dry)"), 0);
    }
    assert_eq!(count("null/plain.svg/render (warm-up)"), 1);
    assert_eq!(count("null/plain.svg/render"), 3);
    assert!(count("null/plain.svg/readback") >= 1);
    assert_eq!(count("lyon/plain.svg/init"), 1);
    assert_eq!(count("lyon/plain.svg/tessellate (cold)"), 1);
    assert_eq!(count("lyon/plain.svg/tessellate"), 4);
    // Sample boundaries are marks.
    let marks: Vec<&str> = lines
        .iter()
        .filter_map(|l| l.strip_prefix("mark (default) vgpu-bench: "))
        .collect();
    for m in [
        "null/plain.svg/dry sample 0",
        "null/plain.svg/dry sample 1",
        "null/plain.svg/wet sample 2",
        "lyon/plain.svg/sample 3",
    ] {
        assert!(marks.contains(&m), "{m} in {marks:?}");
    }
}
