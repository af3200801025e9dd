//! `host check-plugin`: passes on good plugins (Rust, C v1, C v2), and names the problem in
//! one line on each way an author's plugin can be broken.

use std::path::Path;

use crate::support::{c_library, c_plugin, ensure_plugins, host_bin, plugin_file, root};

/// Runs `host check-plugin path` (with `env` set); the exit code and stdout.
fn check(path: &Path, env: Option<(&str, &str)>) -> (Option<i32>, String) {
    ensure_plugins();
    let mut cmd = std::process::Command::new(host_bin());
    cmd.current_dir(root())
        .env_remove("VGPU_PLUGIN_PATH")
        .env("VGPU_NO_HOST_COST", "1")
        .args(["check-plugin", path.to_str().unwrap(), "--timeout", "10"]);
    if let Some((k, v)) = env {
        cmd.env(k, v);
    }
    let o = cmd.output().unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stdout).into_owned(),
    )
}

#[test]
fn check_plugin_passes_good_plugins_in_rust_and_in_c() {
    for path in [
        plugin_file("vgpu_resvg"),
        plugin_file("vgpu_vello_cpu"),
        plugin_file("vgpu_lyon"),
        c_plugin(&[]),
        c_library(
            "tests/fixtures/c-renderer/scene.c",
            "libvgpu_fixture_c_scene.so",
            &[],
        ),
    ] {
        let (code, out) = check(&path, None);
        assert_eq!(code, Some(0), "{}: {out}", path.display());
        assert!(out.lines().any(|l| l.starts_with("pass  load: ")), "{out}");
        assert!(out.contains(" passed, 0 failed"), "{out}");
    }
    // Undeclared features are skipped, not failed: the C rectangles declare fills only.
    let (_, out) = check(&c_plugin(&[]), None);
    assert!(
        out.lines()
            .any(|l| l.starts_with("skip  stroke: not declared, refused by the host")),
        "{out}"
    );
}

#[test]
fn check_plugin_names_each_broken_contract_in_one_line() {
    let scene_c = |define| {
        c_library(
            "tests/fixtures/c-renderer/scene.c",
            "libvgpu_fixture_c_scene.so",
            &[define],
        )
    };
    let faulty = plugin_file("vgpu_fixture_faulty");
    for (path, env, expected) in [
        (
            scene_c("VGPU_FIXTURE_BAD_FEATURES"),
            None,
            "FAIL  load: bad C plugin table: unknown features `fill`, `gradient:linear`",
        ),
        (
            c_plugin(&["VGPU_FIXTURE_NO_RENDER"]),
            None,
            "FAIL  load: bad C plugin table: `render` is NULL",
        ),
        (
            scene_c("VGPU_FIXTURE_MISSING_SYMBOL"),
            None,
            "FAIL  load: unresolved symbol `vgpu_fixture_not_linked`",
        ),
        (
            faulty.clone(),
            Some(("VGPU_FAULTY_RENDER", "wrong_size@read_pixels")),
            ": invalid output: pixel buffer is",
        ),
        (
            faulty,
            Some(("VGPU_FAULTY_RENDER", "panic@prepare")),
            ": panicked: deliberate panic in prepare",
        ),
    ] {
        let (code, out) = check(&path, env);
        assert_eq!(code, Some(1), "{expected}: {out}");
        assert!(
            out.lines()
                .any(|l| l.starts_with("FAIL  ") && l.contains(expected)),
            "{expected}: {out}"
        );
    }
}

#[test]
fn both_templates_build_out_of_tree_and_pass_check_plugin() {
    // The C template, compiled as its header comment says.
    let c = c_library(
        "plugin-api/templates/c-renderer/renderer.c",
        "libmy_c_renderer.so",
        &[],
    );
    let (code, out) = check(&c, None);
    assert_eq!(code, Some(0), "{out}");
    assert!(out.contains("pass  fill-evenodd"), "{out}");

    // The Rust template, copied out of the tree with its dependency line pointing back here.
    let dir = tempfile::tempdir().unwrap();
    let crate_dir = dir.path().join("my-renderer");
    std::fs::create_dir_all(crate_dir.join("src")).unwrap();
    let template = root().join("plugin-api/templates/rust-renderer");
    let manifest = std::fs::read_to_string(template.join("Cargo.toml"))
        .unwrap()
        .replace(
            "path = \"../..\"",
            &format!("path = {:?}", root().join("plugin-api")),
        );
    std::fs::write(crate_dir.join("Cargo.toml"), manifest).unwrap();
    std::fs::copy(template.join("src/lib.rs"), crate_dir.join("src/lib.rs")).unwrap();
    // Same dependency versions as the workspace, resolved without the network.
    std::fs::copy(root().join("Cargo.lock"), crate_dir.join("Cargo.lock")).unwrap();
    // Shares the old-ABI fixture's target folder: abi_stable and serde are built once.
    let target = root().join("target/abi-fixture/target");
    let status = std::process::Command::new(env!("CARGO"))
        .args(["build", "--release", "--offline"])
        .current_dir(&crate_dir)
        .env("CARGO_TARGET_DIR", &target)
        .env_remove("RUSTFLAGS")
        .status()
        .unwrap();
    assert!(
        status.success(),
        "the Rust template does not build out of tree"
    );
    let (code, out) = check(&target.join("release/libmy_renderer.so"), None);
    assert_eq!(code, Some(0), "{out}");
    assert!(out.contains("pass  stroke-dash"), "{out}");
}
