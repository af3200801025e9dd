//! `host run`: the renderer suite, its files, and bad input.

use std::path::Path;

use crate::support::{host, only_run_dir, plugin_file, rows, scene_dir};

#[test]
fn run_resvg_writes_every_result_file_and_a_row_per_scene() {
    let scenes = scene_dir(
        &["shapes.svg", "gradients.svg"],
        &[
            (
                "malformed.svg",
                b"<svg xmlns=\"http://www.w3.org/2000/svg\"><rect",
            ),
            ("empty.svg", b""),
            (
                "zero.svg",
                b"<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"0\" height=\"0\"/>",
            ),
        ],
    );
    let out = tempfile::tempdir().unwrap();
    let run = host(
        &[
            "run",
            "--suite",
            "render",
            "--plugin",
            "resvg",
            "--assets",
            scenes.path().to_str().unwrap(),
            "--frames",
            "7",
            "--dry",
            "3",
            "--size",
            "64",
            "--out",
            out.path().to_str().unwrap(),
        ],
        None,
    );
    let stdout = run.ok();
    assert!(stdout.contains("resvg: 3 error, 2 ok"), "{stdout}");
    let dir = only_run_dir(out.path());

    let rows = rows(&dir);
    assert_eq!(rows.len(), 5, "one row per scene");
    let row = |scene: &str| {
        rows.iter()
            .find(|r| r["scene"] == scene)
            .unwrap_or_else(|| panic!("no row for {scene}"))
    };
    for good in ["shapes.svg", "gradients.svg"] {
        let r = row(good);
        assert_eq!(r["status"], "ok", "{r}");
        assert_eq!(r["wet_ns"]["n"], 7);
        assert_eq!(r["dry_ns"]["n"], 3);
        assert_eq!(r["frames_ns"].as_array().unwrap().len(), 7);
        let wet = &r["wet_ns"];
        let (min, med, max) = (
            wet["min"].as_f64().unwrap(),
            wet["median"].as_f64().unwrap(),
            wet["max"].as_f64().unwrap(),
        );
        assert!(0.0 < min && min <= med && med <= max, "{wet}");
        assert!(
            wet["median_ci_low"].as_f64().unwrap() <= med
                && med <= wet["median_ci_high"].as_f64().unwrap()
        );
        assert!(r["init_ns"].as_u64().unwrap() > 0);
        assert!(r["readback_ns"]["median"].as_f64().unwrap() > 0.0);
        assert_eq!(
            (r["width"].as_u64(), r["height"].as_u64()),
            (Some(64), Some(64))
        );
        let image = dir.join(r["image"].as_str().unwrap());
        let decoder = png::Decoder::new(std::io::BufReader::new(
            std::fs::File::open(&image).unwrap(),
        ));
        let info = decoder.read_info().unwrap();
        assert_eq!((info.info().width, info.info().height), (64, 64));
    }
    let status = |s: &str| row(s)["status"].as_str().unwrap().to_string();
    assert!(
        status("malformed.svg").starts_with("error: ")
            && status("malformed.svg").contains("malformed.svg: cannot parse SVG"),
        "{}",
        status("malformed.svg")
    );
    assert!(
        status("empty.svg").ends_with("empty.svg: empty file"),
        "{}",
        status("empty.svg")
    );
    assert!(
        status("zero.svg").contains("zero.svg"),
        "{}",
        status("zero.svg")
    );
    // The bad scenes are named once each on stderr too.
    let stderr = run.stderr();
    for bad in ["malformed.svg", "empty.svg", "zero.svg"] {
        assert_eq!(
            stderr.lines().filter(|l| l.contains(bad)).count(),
            1,
            "{stderr}"
        );
    }

    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
    assert_eq!(info["state"], "complete");
    assert_eq!(info["abi_version"], "0.2.0");
    assert!(info["machine"]["logical_cpus"].as_u64().unwrap() >= 1);
    assert!(info["machine"]["timer_resolution_ns"].as_u64().unwrap() >= 1);
    assert_eq!(info["plugins"][0]["name"], "resvg");
    assert_eq!(info["plugins"][0]["kind"], "cpu");
    assert_eq!(info["plugins"][0]["device"]["device"], "cpu (tiny-skia)");
    assert_eq!(info["scenes"].as_array().unwrap().len(), 5);

    let mut summary = csv::Reader::from_path(dir.join("summary.csv")).unwrap();
    let headers = summary.headers().unwrap().clone();
    let records: Vec<csv::StringRecord> = summary.records().map(Result::unwrap).collect();
    assert_eq!(records.len(), 5);
    let col = |name: &str| headers.iter().position(|h| h == name).unwrap();
    for r in records.iter().filter(|r| &r[col("status")] == "ok") {
        let wet: f64 = r[col("wet_median_ms")].parse().unwrap();
        assert!(wet > 0.0);
    }
    let mut frames = csv::Reader::from_path(dir.join("frames.csv")).unwrap();
    assert_eq!(frames.records().count(), 2 * 7);
    assert!(dir.join("workers").is_dir());
}

#[test]
fn unknown_plugin_names_the_known_ones() {
    let run = host(&["run", "--plugin", "nope", "--frames", "1"], None);
    assert_eq!(run.code(), Some(2), "a usage error");
    // System-package renderers (cairo, ...) join the list where they are built.
    let err = run.stderr();
    let known = err
        .split("plugin `nope` not found (known plugins: ")
        .nth(1)
        .and_then(|rest| rest.split(')').next())
        .unwrap_or_else(|| panic!("{err}"));
    let names: Vec<&str> = known.split(", ").collect();
    for bundled in [
        "libtess2",
        "lyon",
        "pathfinder",
        "resvg",
        "vello",
        "vello-cpu",
        "wgpu-tess",
    ] {
        assert!(names.contains(&bundled), "{bundled} missing: {err}");
    }
    let mut sorted = names.clone();
    sorted.sort();
    assert_eq!(names, sorted, "listed in order: {err}");
}

#[test]
fn bad_knob_value_is_refused_before_running() {
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().to_str().unwrap();
    let run = host(
        &[
            "run",
            "--plugin",
            "resvg",
            "--knob",
            "anti_alias=maybe",
            "--out",
            dir,
        ],
        None,
    );
    assert_eq!(run.code(), Some(2), "a usage error");
    // Refused before the run folder is made (an empty one was left behind).
    assert_eq!(std::fs::read_dir(out.path()).unwrap().count(), 0);
    assert!(
        run.stderr()
            .contains("knob `anti_alias` of `resvg`: `maybe` is not on/off"),
        "{}",
        run.stderr()
    );
}

#[test]
fn a_plugin_named_by_path_runs_without_discovery() {
    let null = plugin_file("vgpu_fixture_null");
    let scenes = scene_dir(&["shapes.svg"], &[]);
    let out = tempfile::tempdir().unwrap();
    host(
        &[
            "run",
            "--suite",
            "render",
            "--plugin",
            null.to_str().unwrap(),
            "--assets",
            scenes.path().to_str().unwrap(),
            "--frames",
            "3",
            "--dry",
            "1",
            "--out",
            out.path().to_str().unwrap(),
            "--no-images",
        ],
        None,
    )
    .ok();
    let rows = rows(&only_run_dir(out.path()));
    assert_eq!(rows.len(), 1);
    assert_eq!(rows[0]["plugin"], "null");
    assert_eq!(rows[0]["status"], "ok");
    assert!(rows[0]["image"].is_null());
}

#[test]
fn anti_alias_knob_changes_the_image() {
    let scenes = scene_dir(&["shapes.svg"], &[]);
    let mut images = vec![];
    for aa in ["on", "off"] {
        let out = tempfile::tempdir().unwrap();
        host(
            &[
                "run",
                "--suite",
                "render",
                "--plugin",
                "resvg",
                "--assets",
                scenes.path().to_str().unwrap(),
                "--frames",
                "1",
                "--dry",
                "1",
                "--size",
                "64",
                "--knob",
                &format!("anti_alias={aa}"),
                "--out",
                out.path().to_str().unwrap(),
            ],
            None,
        )
        .ok();
        let dir = only_run_dir(out.path());
        let r = &rows(&dir)[0];
        assert_eq!(r["knobs"]["anti_alias"], aa);
        images.push(std::fs::read(dir.join(r["image"].as_str().unwrap())).unwrap());
    }
    assert_ne!(images[0], images[1]);
}

/// Runs `host args` with its stdout (and stderr when `both`) read by a pipe that closes after
/// the first line, as `host ... | head -1` does.
pub(crate) fn host_into_closed_pipe(
    args: &[&str],
    both: bool,
) -> (std::process::ExitStatus, String) {
    use std::io::BufRead;
    let mut cmd = std::process::Command::new(crate::support::host_bin());
    cmd.current_dir(crate::support::root())
        .args(args)
        .env("VGPU_NO_HOST_COST", "1")
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped());
    let mut child = cmd.spawn().unwrap();
    let stdout = child.stdout.take().unwrap();
    let stderr = child.stderr.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut first = String::new();
        let _ = std::io::BufReader::new(stdout).read_line(&mut first);
        // The pipe closes here, with the rest of the output unread.
    });
    let err = std::thread::spawn(move || {
        let mut text = String::new();
        let mut r = std::io::BufReader::new(stderr);
        if both {
            let _ = r.read_line(&mut text);
        } else {
            let _ = std::io::Read::read_to_string(&mut r, &mut text);
        }
        text
    });
    reader.join().unwrap();
    let text = err.join().unwrap();
    (child.wait().unwrap(), text)
}

#[test]
fn a_closed_pipe_ends_the_output_not_the_command() {
    // More output than a pipe holds (64 KiB), so the writes after the reader left fail.
    let many = tempfile::tempdir().unwrap();
    for i in 0..1000 {
        std::fs::write(
            many.path()
                .join(format!("scene-with-a-long-name-{i:04}.svg")),
            crate::support::SQUARE,
        )
        .unwrap();
    }
    let (status, stderr) = host_into_closed_pipe(
        &["scenes", "--assets", many.path().to_str().unwrap()],
        false,
    );
    assert!(status.success(), "{status:?}: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    // `host run | head -1`: off a terminal each finished job is one line on stdout; the
    // reader leaves after the first, so the run stops as at Ctrl-C, quietly (exit 0, as
    // ripgrep), its folder `interrupted`, and `--resume` finishes it.
    let out = tempfile::tempdir().unwrap();
    let square = crate::support::SQUARE.as_bytes();
    let scenes = crate::support::scene_dir(
        &[],
        &[("a.svg", square), ("b.svg", square), ("c.svg", square)],
    );
    let (status, stderr) = host_into_closed_pipe(
        &[
            "run",
            "--plugin",
            "resvg",
            "--suite",
            "render",
            "--frames",
            "2",
            "--dry",
            "1",
            "--assets",
            scenes.path().to_str().unwrap(),
            "--out",
            out.path().to_str().unwrap(),
        ],
        false,
    );
    assert!(status.success(), "{status:?}: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(
        stderr.contains("run stopped: its output was closed; finish it with: host run --resume"),
        "{stderr}"
    );
    let dir = only_run_dir(out.path());
    let state = |dir: &Path| -> serde_json::Value {
        serde_json::from_str::<serde_json::Value>(
            &std::fs::read_to_string(dir.join("run.json")).unwrap(),
        )
        .unwrap()["state"]
            .clone()
    };
    assert_eq!(state(&dir), "interrupted");
    let before = crate::support::rows(&dir).len();
    assert!(
        before < 3,
        "{before} rows: the run went on after its reader left"
    );
    // Resumed by the results folder's `latest` link.
    let run = host(
        &[
            "run",
            "--out",
            out.path().to_str().unwrap(),
            "--resume",
            "latest",
        ],
        None,
    );
    run.ok();
    assert_eq!(state(&dir), "complete");
    let mut scenes: Vec<String> = crate::support::rows(&dir)
        .iter()
        .map(|r| r["scene"].as_str().unwrap().to_string())
        .collect();
    scenes.sort();
    assert_eq!(scenes, ["a.svg", "b.svg", "c.svg"], "every job once");
    assert!(dir.join("report.html").exists());
}
