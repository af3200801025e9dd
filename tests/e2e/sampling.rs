//! Measurement you can trust: adaptive sampling, noise flags, no double measurement, untimed
//! suites on every core.

use crate::support::{host, only_run_dir, rows};

fn run(extra: &[&str], out: &std::path::Path) -> Vec<serde_json::Value> {
    let mut args = vec!["run", "--plugin", "resvg", "--suite", "render"];
    args.extend([
        "--assets",
        "assets/shapes.svg",
        "--assets",
        "assets/strokes.svg",
    ]);
    args.extend(["--size", "128", "--out", out.to_str().unwrap()]);
    args.extend(extra);
    host(&args, None).ok();
    rows(&only_run_dir(out))
}

#[test]
fn series_sample_until_their_interval_converges_or_say_they_were_capped() {
    let out = tempfile::tempdir().unwrap();
    for r in run(&[], out.path()) {
        let s = &r["sampling"];
        let wet = s["wet"].as_str().unwrap();
        assert!(
            wet == "converged" || wet.starts_with("capped ("),
            "adaptive rows end converged or capped: {r}"
        );
        let n = r["wet_ns"]["n"].as_u64().unwrap();
        assert!((5..=200).contains(&n), "{r}");
        let e = &r["wet_ns"];
        let width = (e["median_ci_high"].as_f64().unwrap() - e["median_ci_low"].as_f64().unwrap())
            / e["median"].as_f64().unwrap();
        assert!(width.is_finite() && width >= 0.0, "{r}");
        // Frames under a millisecond are timed in batches of at least 2 ms.
        let batch = s["batch"].as_u64().unwrap();
        let median_ms = e["median"].as_f64().unwrap() / 1e6;
        if median_ms * batch as f64 >= 2.5 {
            assert!(batch == 1 || median_ms < 1.0, "{r}");
        }
    }
}

#[test]
fn frames_n_means_exactly_n() {
    let out = tempfile::tempdir().unwrap();
    for r in run(&["--frames", "7", "--dry", "4"], out.path()) {
        assert_eq!(r["wet_ns"]["n"], 7, "{r}");
        assert_eq!(r["dry_ns"]["n"], 4, "{r}");
        assert_eq!(r["sampling"]["wet"], "fixed", "{r}");
    }
}

#[test]
fn a_busy_machine_flags_its_rows_noisy_and_compare_does_not_judge_them() {
    let quiet_out = tempfile::tempdir().unwrap();
    run(&[], quiet_out.path());
    // One busy loop per core beside the second run.
    let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
    let mut loops: Vec<std::process::Child> = (0..cores)
        .map(|_| {
            std::process::Command::new("sh")
                .args(["-c", "while :; do :; done"])
                .spawn()
                .unwrap()
        })
        .collect();
    let busy_out = tempfile::tempdir().unwrap();
    let busy = run(&[], busy_out.path());
    for l in &mut loops {
        let _ = l.kill();
        let _ = l.wait();
    }
    let noisy: Vec<&serde_json::Value> = busy.iter().filter(|r| r["noisy"].is_string()).collect();
    assert!(!noisy.is_empty(), "no row saw the busy loops: {busy:?}");
    for r in &noisy {
        let why = r["noisy"].as_str().unwrap();
        assert!(
            why.contains("other processes used") || why.starts_with("drift"),
            "{why}"
        );
        assert!(r["interference"]["others_cores"].as_f64().is_some(), "{r}");
    }
    let csv = busy_out.path().join("compare.csv");
    let c = host(
        &[
            "compare",
            only_run_dir(quiet_out.path()).to_str().unwrap(),
            only_run_dir(busy_out.path()).to_str().unwrap(),
            "--csv",
            csv.to_str().unwrap(),
        ],
        None,
    );
    let mut r = csv::Reader::from_path(&csv).unwrap();
    let h = r.headers().unwrap().clone();
    let col = |n: &str| h.iter().position(|x| x == n).unwrap();
    let (job, kind, verdict) = (col("job"), col("kind"), col("verdict"));
    let verdicts: Vec<(String, String)> = r
        .records()
        .map(|x| x.unwrap())
        .filter(|x| &x[kind] == "timing")
        .map(|x| (x[job].to_string(), x[verdict].to_string()))
        .collect();
    for r in &noisy {
        let scene = r["scene"].as_str().unwrap();
        for (job, verdict) in verdicts.iter().filter(|(j, _)| j.contains(scene)) {
            assert_eq!(verdict, "noisy", "{job}: {}", c.stdout());
        }
    }
}

#[test]
fn the_sweeps_default_point_is_the_render_row_measured_once() {
    let out = tempfile::tempdir().unwrap();
    host(
        &[
            "run",
            "--plugin",
            "resvg",
            "--suite",
            "render",
            "--suite",
            "sweep",
            "--assets",
            "assets/shapes.svg",
            "--size",
            "64",
            "--out",
            out.path().to_str().unwrap(),
        ],
        None,
    )
    .ok();
    let rows = rows(&only_run_dir(out.path()));
    let render = rows.iter().find(|r| r["suite"] == "render").unwrap();
    let default = rows
        .iter()
        .find(|r| r["suite"] == "sweep" && r["setting"] == "anti_alias=on")
        .unwrap();
    assert_eq!(
        default["device"]["measured_as"],
        format!("job #{} (render suite)", render["job"]),
        "{default}"
    );
    assert_eq!(default["frames_ns"], render["frames_ns"]);
    let other = rows
        .iter()
        .find(|r| r["suite"] == "sweep" && r["setting"] == "anti_alias=off")
        .unwrap();
    assert!(other["device"]["measured_as"].is_null(), "{other}");
}

#[test]
fn conformance_on_every_core_gives_the_same_verdicts() {
    let verdicts = |jobs: &str| -> Vec<String> {
        let run =
            crate::support::conformance("resvg", &["--filter", "structure/style", "--jobs", jobs]);
        let mut v: Vec<String> = run
            .recs
            .iter()
            .map(|x| format!("{} {} {}", &x[0], &x[1], &x[3]))
            .collect();
        v.sort();
        v
    };
    let one = verdicts("1");
    assert!(one.len() > 5, "{one:?}");
    assert_eq!(one, verdicts("2"));
}

#[test]
fn the_host_cost_is_measured_beside_the_results() {
    let out = tempfile::tempdir().unwrap();
    let r = crate::support::host_with(
        &[
            "run",
            "--plugin",
            "resvg",
            "--suite",
            "render",
            "--assets",
            "assets/shapes.svg",
            "--size",
            "64",
            "--out",
            out.path().to_str().unwrap(),
        ],
        None,
        &[("VGPU_NO_HOST_COST", "0")],
    );
    let stdout = r.ok();
    assert!(
        stdout.contains("host cost in this run: null plugin"),
        "{stdout}"
    );
    let dir = only_run_dir(out.path());
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
    let cost = &info["host_cost"];
    assert!(cost["null_frame_ns"].as_f64().unwrap() > 0.0, "{cost}");
    assert!(cost["job_round_trip_ms"].as_f64().unwrap() > 0.0, "{cost}");
    assert!(cost["resvg_worker_ratio"].as_f64().unwrap() > 0.5, "{cost}");
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(html.contains("host cost in this run"));
}
