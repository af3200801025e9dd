//! Third-party code in a box: hostile plugins get the right status, leave nothing running,
//! and are refused what the sandbox withholds; resvg beside them stays `ok`.

use std::path::Path;

use crate::support::{c_plugin, host_with, only_run_dir, plugin_file, rows};

use crate::support::SQUARE;

/// Hostile faults of the faulty fixture and the status (prefix) each must produce.
const HOSTILE: &[(&str, &str)] = &[
    ("fork_crash@render", "crashed: SIGSEGV"),
    ("fork_leave@render", "ok"),
    ("fork_escape@render", "ok"),
    ("stop@render", "stopped (SIGSTOP)"),
    ("fork_bomb@render", "too many processes: "),
    (
        "read_secret@init",
        "error: sandbox denied reading /etc/shadow: cannot read /etc/shadow",
    ),
    (
        "socket@init",
        "error: sandbox denied the network: cannot connect to 127.0.0.1:9",
    ),
    ("write_outside@init", "error: sandbox denied writing "),
    ("spin_thread@render", "left running: a thread kept"),
    ("exit0@render", "exited 0"),
    ("close_stdio@render", "ok"),
    ("flood@render", "ok"),
];

fn scenes(names: &[&str]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for name in names {
        std::fs::write(dir.path().join(format!("{name}.svg")), SQUARE).unwrap();
    }
    dir
}

fn run(
    plugins: &[&str],
    scenes: &Path,
    out: &Path,
    extra: &[&str],
    env: &[(&str, &str)],
) -> crate::support::Run {
    let mut args = vec!["run", "--suite", "render"];
    for p in plugins {
        args.extend(["--plugin", p]);
    }
    args.extend(["--assets", scenes.to_str().unwrap()]);
    args.extend([
        "--timeout",
        "20",
        "--frames",
        "3",
        "--dry",
        "2",
        "--size",
        "32",
    ]);
    args.extend(["--out", out.to_str().unwrap()]);
    args.extend(extra);
    host_with(&args, None, env)
}

fn status_of<'a>(rows: &'a [serde_json::Value], plugin: &str, scene: &str) -> &'a str {
    rows.iter()
        .find(|r| r["plugin"] == plugin && r["scene"] == scene)
        .unwrap_or_else(|| panic!("no row for {plugin} / {scene}"))["status"]
        .as_str()
        .unwrap()
}

fn escapes() -> Vec<std::path::PathBuf> {
    let home = std::env::var("HOME").unwrap_or_else(|_| "/root".into());
    std::fs::read_dir(home)
        .map(|d| {
            d.flatten()
                .map(|e| e.path())
                .filter(|p| {
                    p.file_name()
                        .is_some_and(|n| n.to_string_lossy().starts_with("vgpu-escape-"))
                })
                .collect()
        })
        .unwrap_or_default()
}

#[test]
fn hostile_plugins_get_their_status_and_leave_nothing_running() {
    let faulty = plugin_file("vgpu_fixture_faulty");
    let mut names: Vec<&str> = HOSTILE.iter().map(|h| h.0).collect();
    names.push("ok");
    let scenes = scenes(&names);
    let out = tempfile::tempdir().unwrap();
    let before = escapes();
    let r = run(
        &[faulty.to_str().unwrap(), "resvg"],
        scenes.path(),
        out.path(),
        &[],
        &[],
    );
    r.ok();
    let rows = rows(&only_run_dir(out.path()));
    assert_eq!(rows.len(), 2 * names.len(), "one row per job");
    for (scene, expected) in HOSTILE {
        let status = status_of(&rows, "faulty", &format!("{scene}.svg"));
        assert!(
            status.starts_with(expected),
            "{scene}: expected `{expected}`, got `{status}`"
        );
    }
    for name in &names {
        let status = status_of(&rows, "resvg", &format!("{name}.svg"));
        assert_eq!(status, "ok", "resvg on {name}");
    }
    // Rows say the sandbox they ran in, and what a plugin left running.
    let leave = rows
        .iter()
        .find(|r| r["plugin"] == "faulty" && r["scene"] == "fork_leave@render.svg")
        .unwrap();
    assert!(
        leave["device"]["left_processes"]
            .as_str()
            .is_some_and(|s| s == "1 (killed after the job)"),
        "{leave}"
    );
    assert!(
        leave["device"]["sandbox"]
            .as_str()
            .is_some_and(|s| s.starts_with("landlock ABI")),
        "{leave}"
    );
    let stderr = r.stderr();
    assert!(
        stderr.contains("sandbox: faulty was denied reading /etc/shadow"),
        "{stderr}"
    );
    assert!(
        stderr.contains("sandbox: faulty was denied the network"),
        "{stderr}"
    );
    assert_eq!(escapes(), before, "a file was written outside the results");
    r.assert_nothing_left();
}

#[test]
fn the_c_table_reports_each_misbehaviour_as_what_it_was() {
    let so = c_plugin(&[]);
    let rects = scenes(&["rects"]);
    for (fault, expected) in [
        ("fork_segfault@render", "crashed: SIGSEGV"),
        ("stop@render", "stopped (SIGSTOP)"),
        ("exit0@render", "exited 0"),
        ("close_stdio@render", "ok"),
        ("flood@render", "ok"),
        (
            "shadow@init",
            "error: sandbox denied reading /etc/shadow: cannot open /etc/shadow: Permission denied",
        ),
    ] {
        let out = tempfile::tempdir().unwrap();
        let r = run(
            &[so.to_str().unwrap(), "resvg"],
            rects.path(),
            out.path(),
            &[],
            &[("VGPU_C_FAULT", fault)],
        );
        r.ok();
        let rows = rows(&only_run_dir(out.path()));
        let c = rows.iter().find(|r| r["plugin"] != "resvg").unwrap();
        let status = c["status"].as_str().unwrap();
        assert!(status.starts_with(expected), "{fault}: {status}");
        assert_eq!(status_of(&rows, "resvg", "rects.svg"), "ok", "{fault}");
        r.assert_nothing_left();
    }
}

#[test]
fn no_sandbox_says_so_and_lets_the_plugin_read_what_the_user_can() {
    let faulty = plugin_file("vgpu_fixture_faulty");
    let scenes = scenes(&["read_secret@init"]);
    let out = tempfile::tempdir().unwrap();
    let r = run(
        &[faulty.to_str().unwrap()],
        scenes.path(),
        out.path(),
        &["--no-sandbox"],
        &[],
    );
    r.ok();
    assert!(
        r.stderr().contains("host: sandbox: off (--no-sandbox)"),
        "{}",
        r.stderr()
    );
    let dir = only_run_dir(out.path());
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
    assert!(
        info["options"]["sandbox"]
            .as_str()
            .is_some_and(|s| s.starts_with("off")),
        "{info}"
    );
    let rows = rows(&dir);
    assert_eq!(rows[0]["device"]["sandbox"], "off");
    let status = rows[0]["status"].as_str().unwrap();
    // Unconfined, the plugin gets what the user gets: root reads /etc/shadow, others are
    // refused by the file's mode, which is not the sandbox's doing and is not called so.
    let readable = std::fs::File::open("/etc/shadow").is_ok();
    if readable {
        assert_eq!(status, "ok");
    } else {
        assert!(
            status.starts_with("error: cannot read /etc/shadow"),
            "{status}"
        );
    }
}

#[test]
fn ctrl_c_takes_down_what_a_plugin_forked_even_outside_its_group() {
    let faulty = plugin_file("vgpu_fixture_faulty");
    let scenes = scenes(&["fork_escape@render", "fork_leave@render"]);
    let out = tempfile::tempdir().unwrap();
    let tag = crate::support::new_tag();
    let child = std::process::Command::new(crate::support::host_bin())
        .current_dir(crate::support::root())
        .env_remove("VGPU_PLUGIN_PATH")
        .env("VGPU_E2E_RUN", &tag)
        .args([
            "run",
            "--suite",
            "render",
            "--plugin",
            faulty.to_str().unwrap(),
        ])
        .args(["--assets", scenes.path().to_str().unwrap()])
        .args([
            "--frames",
            "100000",
            "--job-budget",
            "60",
            "--timeout",
            "60",
        ])
        .args(["--out", out.path().to_str().unwrap()])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until the plugin has forked (a worker and its child share the worker's command
    // line), then interrupt.
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(30);
    let workers = || {
        crate::support::leftovers(&tag)
            .iter()
            .filter(|l| l.contains(" worker ") && !l.contains("--probe"))
            .count()
    };
    while workers() < 2 {
        assert!(
            std::time::Instant::now() < deadline,
            "the plugin never forked"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    // SAFETY: SIGINT to our own child.
    unsafe { libc_kill(child.id() as i32, 2) };
    let output = child.wait_with_output().unwrap();
    assert_eq!(output.status.code(), Some(130));
    let left = crate::support::leftovers(&tag);
    assert!(left.is_empty(), "processes outlived the run: {left:?}");
}

unsafe extern "C" {
    #[link_name = "kill"]
    fn libc_kill(pid: i32, sig: i32) -> i32;
}
