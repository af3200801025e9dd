//! Fault tolerance: misbehaving plugins, hostile inputs, interrupted runs. Nothing is lost.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::support::{host, host_bin, only_run_dir, plugin_file, root, rows};

use crate::support::SQUARE;

/// Each fault scene of the faulty fixture and the status (prefix) it must produce.
const MATRIX: &[(&str, &str)] = &[
    ("ok", "ok"),
    ("error@prepare", "error: deliberate error in prepare"),
    ("panic@init", "panicked: deliberate panic in init"),
    ("panic@render", "panicked: deliberate panic in render"),
    (
        "panic_uncaught@prepare",
        "panicked: deliberate uncaught panic (uncaught: the worker aborted)",
    ),
    ("segfault@init", "crashed: SIGSEGV"),
    ("segfault@prepare", "crashed: SIGSEGV"),
    ("segfault@render", "crashed: SIGSEGV"),
    ("segfault@read_pixels", "crashed: SIGSEGV"),
    ("abort@render", "aborted"),
    ("exit@init", "exited 3"),
    ("loop@render", "timed out after 4 s"),
    ("sleep@prepare", "timed out after 4 s"),
    ("alloc@prepare", "out of memory"),
    ("wrong_size@read_pixels", "invalid output: pixel buffer is"),
    (
        "nan_counter@stats",
        "invalid output: counter `frames` is NaN",
    ),
    (
        "negative_counter@stats",
        "invalid output: counter `frames` is -1",
    ),
    ("stdout@render", "ok"),
    ("third_frame@render", "error: deliberate failure on frame 3"),
];

fn matrix_scenes() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for (name, _) in MATRIX {
        std::fs::write(dir.path().join(format!("{name}.svg")), SQUARE).unwrap();
    }
    dir
}

fn run_args<'a>(scenes: &'a Path, out: &'a Path, plugins: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec!["run", "--suite", "render"];
    for p in plugins {
        args.extend(["--plugin", p]);
    }
    args.extend([
        "--assets",
        scenes.to_str().unwrap(),
        // 4 s and 200M: a loaded 2-core CI machine once took over 2 s to fault in 300 MB.
        "--timeout",
        "4",
        "--memory-limit",
        "200M",
        "--frames",
        "5",
        "--dry",
        "2",
        "--size",
        "32",
        "--out",
        out.to_str().unwrap(),
    ]);
    args
}

#[test]
fn fault_matrix_in_one_run_records_every_job_once_with_its_status() {
    let faulty = plugin_file("vgpu_fixture_faulty");
    let scenes = matrix_scenes();
    let out = tempfile::tempdir().unwrap();
    let run = host(
        &run_args(
            scenes.path(),
            out.path(),
            &[faulty.to_str().unwrap(), "resvg"],
        ),
        None,
    );
    run.ok();
    let dir = only_run_dir(out.path());
    let rows = rows(&dir);
    assert_eq!(rows.len(), 2 * MATRIX.len(), "exactly one row per job");
    let mut seen = BTreeMap::new();
    for r in &rows {
        *seen
            .entry((
                r["plugin"].as_str().unwrap().to_string(),
                r["scene"].as_str().unwrap().to_string(),
            ))
            .or_insert(0) += 1;
    }
    assert!(seen.values().all(|&n| n == 1), "{seen:?}");
    for (scene, expected) in MATRIX {
        let file = format!("{scene}.svg");
        let r = rows
            .iter()
            .find(|r| r["plugin"] == "faulty" && r["scene"] == file.as_str())
            .unwrap();
        let status = r["status"].as_str().unwrap();
        assert!(
            status.starts_with(expected),
            "{scene}: expected `{expected}`, got `{status}`"
        );
    }
    // A plugin printing to stdout did not corrupt the protocol, and its words were kept.
    let logs: String = std::fs::read_dir(dir.join("workers"))
        .unwrap()
        .map(|e| std::fs::read_to_string(e.unwrap().path()).unwrap())
        .collect();
    assert!(
        logs.contains("printed by a plugin"),
        "worker stderr logs keep plugin output"
    );
    let stdout = run.stdout();
    assert!(stdout.contains("faulty: 1 aborted, 4 crashed"), "{stdout}");

    // The healthy plugin's rows are complete and as many as in a clean run of it alone.
    let healthy: Vec<_> = rows.iter().filter(|r| r["plugin"] == "resvg").collect();
    assert!(
        healthy
            .iter()
            .all(|r| r["status"] == "ok" && r["wet_ns"]["n"] == 5),
        "resvg rows must all be ok"
    );
    let clean_out = tempfile::tempdir().unwrap();
    host(&run_args(scenes.path(), clean_out.path(), &["resvg"]), None).ok();
    let clean = crate::support::rows(&only_run_dir(clean_out.path()));
    assert_eq!(clean.len(), healthy.len());
    run.assert_nothing_left();
}

#[test]
fn sigkill_mid_run_then_resume_gives_each_job_exactly_once() {
    let out = tempfile::tempdir().unwrap();
    let thesis = root().join("../shared/corpus/thesis");
    let assets = crate::support::scene_dir(
        &[
            "city-map.svg",
            "effects.svg",
            "gradients.svg",
            "layers.svg",
            "paths-300.svg",
            "shapes.svg",
            "strokes.svg",
        ],
        &[],
    );
    let assets = assets.path();
    let mut child = Command::new(host_bin())
        .args([
            "run",
            "--suite",
            "render",
            "--plugin",
            "resvg",
            "--assets",
            thesis.to_str().unwrap(),
            "--assets",
            assets.to_str().unwrap(),
            "--frames",
            "150",
            "--dry",
            "3",
            "--out",
            out.path().to_str().unwrap(),
        ])
        .current_dir(root())
        .env_remove("VGPU_PLUGIN_PATH")
        .env("VGPU_NO_HOST_COST", "1")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Kill it once at least one row is on disk and the run is not finished.
    let deadline = Instant::now() + Duration::from_secs(60);
    let dir = loop {
        assert!(Instant::now() < deadline, "no row appeared");
        let found = crate::support::run_dirs(out.path()).into_iter().next();
        if let Some(d) = found {
            let n = std::fs::read_to_string(d.join("measurements.jsonl"))
                .map(|t| t.lines().count())
                .unwrap_or(0);
            if n >= 1 {
                break d;
            }
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    child.kill().unwrap();
    child.wait().unwrap();
    let before = std::fs::read_to_string(dir.join("measurements.jsonl"))
        .unwrap()
        .lines()
        .count();
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
    assert_eq!(info["state"], "running", "killed mid-run");
    let scenes = info["scenes"].as_array().unwrap().len();
    assert!(
        before < scenes,
        "killed before the end ({before} of {scenes})"
    );

    let resumed = host(&["run", "--resume", dir.to_str().unwrap()], None);
    resumed.ok();
    assert!(
        resumed
            .stderr()
            .contains(&format!("{before} of {scenes} jobs already recorded")),
        "{}",
        resumed.stderr()
    );
    let rows = rows(&dir);
    let mut ids: Vec<u64> = rows.iter().map(|r| r["job"].as_u64().unwrap()).collect();
    ids.sort();
    assert_eq!(
        ids,
        (0..scenes as u64).collect::<Vec<_>>(),
        "each job exactly once"
    );
    assert!(rows.iter().all(|r| r["status"] == "ok"));
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
    assert_eq!(info["state"], "complete");
    let mut summary = csv::Reader::from_path(dir.join("summary.csv")).unwrap();
    assert_eq!(summary.records().count(), scenes);
    let mut frames = csv::Reader::from_path(dir.join("frames.csv")).unwrap();
    assert_eq!(
        frames.records().count(),
        scenes * 150,
        "frames.csv rebuilt without duplicates"
    );
}

#[test]
fn ctrl_c_stops_cleanly_and_marks_the_run_interrupted() {
    let out = tempfile::tempdir().unwrap();
    let thesis = root().join("../shared/corpus/thesis");
    let child = Command::new(host_bin())
        .args([
            "run",
            "--suite",
            "render",
            "--plugin",
            "resvg",
            "--assets",
            thesis.to_str().unwrap(),
            "--frames",
            "400",
            "--out",
            out.path().to_str().unwrap(),
        ])
        .current_dir(root())
        .env_remove("VGPU_PLUGIN_PATH")
        .env("VGPU_NO_HOST_COST", "1")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1500));
    // SAFETY: sending SIGINT to our own child.
    unsafe { libc_kill(child.id() as i32, 2) };
    let output = child.wait_with_output().unwrap();
    assert_eq!(output.status.code(), Some(130));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("host run --resume"), "{stderr}");
    let dir = only_run_dir(out.path());
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
    assert_eq!(info["state"], "interrupted");
    let done = rows(&dir).len();
    let mut summary = csv::Reader::from_path(dir.join("summary.csv")).unwrap();
    assert_eq!(
        summary.records().count(),
        done,
        "summary.csv holds the finished jobs"
    );
    host(&["run", "--resume", dir.to_str().unwrap()], None).ok();
    assert_eq!(rows(&dir).len(), 5);
}

unsafe extern "C" {
    #[link_name = "kill"]
    fn libc_kill(pid: i32, sig: i32) -> i32;
}

#[test]
fn hostile_svg_inputs_each_give_one_clear_row() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    let ns = r#"xmlns="http://www.w3.org/2000/svg""#;
    let scenes = p.join("scenes");
    std::fs::create_dir(&scenes).unwrap();
    let w = |name: &str, data: &[u8]| std::fs::write(scenes.join(name), data).unwrap();
    w("malformed.svg", format!("<svg {ns}><rect").as_bytes());
    w("empty.svg", b"");
    w(
        "zero.svg",
        format!(r#"<svg {ns} width="0" height="0"/>"#).as_bytes(),
    );
    w(
        "negative.svg",
        format!(r#"<svg {ns} width="-10" height="10"/>"#).as_bytes(),
    );
    w(
        "absurd.svg",
        format!(r#"<svg {ns} width="1e9" height="1e9"><rect width="1e8" height="1e8"/></svg>"#)
            .as_bytes(),
    );
    let mut bomb =
        String::from("<?xml version=\"1.0\"?>\n<!DOCTYPE svg [\n<!ENTITY a \"aaaaaaaaaa\">\n");
    for i in 0..9u8 {
        let (cur, prev) = ((b'b' + i) as char, (b'a' + i) as char);
        bomb += &format!("<!ENTITY {cur} \"{}\">\n", format!("&{prev};").repeat(10));
    }
    bomb += &format!("]>\n<svg {ns} width=\"10\" height=\"10\"><text>&j;</text></svg>");
    w("entity-bomb.svg", bomb.as_bytes());
    w(
        "deep.svg",
        format!(
            r#"<svg {ns} width="10" height="10">{}<rect width="5" height="5"/>{}</svg>"#,
            "<g>".repeat(10_000),
            "</g>".repeat(10_000)
        )
        .as_bytes(),
    );
    w("nan.svg", format!(r#"<svg {ns} width="10" height="10"><rect x="NaN" width="Infinity" height="5"/><path d="M0 0 L NaN 5 L 1e999 3"/><rect width="4" height="4"/></svg>"#).as_bytes());
    w("latin1.svg", b"<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"10\" height=\"10\"><title>caf\xe9</title></svg>");
    w(
        "many-segments.svg",
        format!(
            r#"<svg {ns} width="10" height="10"><path d="M0 0{}"/></svg>"#,
            " l1 1".repeat(5_000_000)
        )
        .as_bytes(),
    );
    // An image outside the scene's folder, which must not be read.
    let secret = p.join("secret.png");
    std::fs::copy(root().join("tests/fixtures/pixel.png"), &secret).unwrap();
    w("outside-image.svg", format!(r#"<svg {ns} width="10" height="10"><image href="../secret.png" width="10" height="10"/><image href="{}" width="10" height="10"/></svg>"#, secret.display()).as_bytes());
    let gz = |data: &[u8]| {
        use std::io::Write;
        let mut e = flate2_encoder();
        e.write_all(data).unwrap();
        e.finish().unwrap()
    };
    let good = gz(SQUARE.as_bytes());
    w("compressed.svgz", &good);
    w("truncated.svgz", &good[..good.len() / 2]);

    let out = p.join("out");
    let run = host(
        &[
            "run",
            "--suite",
            "render",
            "--plugin",
            "resvg",
            "--assets",
            scenes.to_str().unwrap(),
            "--frames",
            "2",
            "--dry",
            "1",
            "--size",
            "32",
            "--out",
            out.to_str().unwrap(),
        ],
        None,
    );
    run.ok();
    let rows = rows(&only_run_dir(&out));
    assert_eq!(rows.len(), 13);
    let status = |scene: &str| -> String {
        rows.iter()
            .find(|r| r["scene"] == scene)
            .unwrap_or_else(|| panic!("no row for {scene}"))["status"]
            .as_str()
            .unwrap()
            .to_string()
    };
    let expect = |scene: &str, part: &str| {
        let s = status(scene);
        assert!(s.contains(part), "{scene}: `{s}` lacks `{part}`");
    };
    expect("malformed.svg", "cannot parse SVG");
    expect("empty.svg", "empty file");
    expect("zero.svg", "cannot parse SVG: SVG has an invalid size");
    expect("negative.svg", "invalid size");
    expect(
        "absurd.svg",
        "canvas size 1000000000 x 1000000000 is outside",
    );
    expect("entity-bomb.svg", "entity reference loop");
    expect("deep.svg", "nodes limit reached");
    expect("latin1.svg", "UTF-8");
    expect(
        "many-segments.svg",
        "scene has 5000001 path segments, over the 4000000-segment limit",
    );
    expect("truncated.svgz", "cannot decompress .svgz");
    assert_eq!(status("compressed.svgz"), "ok");
    assert_eq!(status("nan.svg"), "ok");
    assert_eq!(status("outside-image.svg"), "ok");
    let outside = rows
        .iter()
        .find(|r| r["scene"] == "outside-image.svg")
        .unwrap();
    let info: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(only_run_dir(&out).join("run.json")).unwrap(),
    )
    .unwrap();
    let scene = info["scenes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["name"] == "outside-image.svg")
        .unwrap();
    assert!(
        !scene["features"]
            .as_array()
            .unwrap()
            .iter()
            .any(|f| f == "image"),
        "outside image was read: {scene}"
    );
    assert_eq!(outside["status"], "ok");
    assert!(
        run.stderr()
            .contains("is outside the scene's resource folders; not read"),
        "{}",
        run.stderr()
    );
}

fn flate2_encoder() -> flate2::write::GzEncoder<Vec<u8>> {
    flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default())
}

#[test]
fn hostile_plugin_files_are_refused_and_duplicate_names_are_ambiguous() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    let resvg = plugin_file("vgpu_resvg");
    let bytes = std::fs::read(&resvg).unwrap();
    std::fs::write(p.join("libtruncated.so"), &bytes[..bytes.len() / 3]).unwrap();
    std::fs::create_dir(p.join("folder.so")).unwrap();
    std::os::unix::fs::symlink(p.join("nowhere.so"), p.join("dangling.so")).unwrap();
    let faulty = plugin_file("vgpu_fixture_faulty");
    std::fs::copy(&faulty, p.join("libfaulty_a.so")).unwrap();
    std::fs::copy(&faulty, p.join("libfaulty_b.so")).unwrap();
    let out = host(&["list"], Some(p)).ok();
    let refusal = |name: &str| {
        out.lines()
            .find(|l| l.starts_with("refused: ") && l.contains(name))
            .unwrap_or_else(|| panic!("{name} not refused:\n{out}"))
            .to_string()
    };
    assert!(refusal("libtruncated.so").contains("not a shared library"));
    assert!(refusal("folder.so").ends_with("is a directory, not a shared library"));
    assert!(refusal("dangling.so").ends_with("no such file (dangling link?)"));
    assert!(
        out.contains("libfaulty_a.so") && out.contains("libfaulty_b.so"),
        "both duplicates listed:\n{out}"
    );

    let run = host(&["run", "--plugin", "faulty", "--frames", "1"], Some(p));
    assert_eq!(run.code(), Some(2), "an ambiguous name is a usage error");
    let err = run.stderr();
    assert!(
        err.contains("plugin name `faulty` is ambiguous")
            && err.contains("libfaulty_a.so")
            && err.contains("libfaulty_b.so"),
        "{err}"
    );

    // A plugin whose info() gives an empty name is refused.
    let only = tempfile::tempdir().unwrap();
    std::fs::copy(&faulty, only.path().join("libnameless.so")).unwrap();
    let mut cmd = Command::new(host_bin());
    cmd.args(["list"])
        .env("VGPU_PLUGIN_PATH", only.path())
        .env("VGPU_FAULTY_NAME", "");
    let o = cmd.output().unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.lines()
            .any(|l| l.contains("libnameless.so") && l.ends_with("plugin reports an empty name")),
        "{text}"
    );

    // A plugin that crashes while loading costs one refusal, not the host.
    let o = Command::new(host_bin())
        .args(["list"])
        .env("VGPU_PLUGIN_PATH", only.path())
        .env("VGPU_FAULTY_INFO", "segfault")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.lines().any(|l| l.contains("libnameless.so")
            && l.ends_with("crashed while loading: crashed: SIGSEGV")),
        "{text}"
    );
    assert!(text.contains("libvgpu_resvg.so"), "{text}");
}
