//! Measurement you can trust: adaptive sampling, noise flags, no double measurement, untimed
//! suites on every core.

use crate::support::{host, only_run_dir, rows};

fn run(extra: &[&str], out: &std::path::Path) -> Vec<serde_json::Value> {
    run_with_output(extra, out).0
}

/// [`run`], with what the host printed.
fn run_with_output(extra: &[&str], out: &std::path::Path) -> (Vec<serde_json::Value>, String) {
    let mut args = vec!["run", "--plugin", "resvg", "--suite", "render"];
    args.extend([
        "--assets",
        "assets/shapes.svg",
        "--assets",
        "assets/strokes.svg",
    ]);
    args.extend(["--size", "128", "--out", out.to_str().unwrap()]);
    args.extend(extra);
    let r = host(&args, None);
    let printed = r.ok() + &r.stderr();
    (rows(&only_run_dir(out)), printed)
}

/// One busy loop per core.
fn busy_loops() -> Vec<std::process::Child> {
    let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
    (0..cores)
        .map(|_| {
            std::process::Command::new("sh")
                .args(["-c", "while :; do :; done"])
                .spawn()
                .unwrap()
        })
        .collect()
}

/// Sittings, make-ups and the rows they leave noisy never count past the jobs announced
/// (`[21/20]` was printed for rows judged noisy at the end, after their make-ups).
fn counts_within_total(printed: &str) {
    for line in printed.lines().filter(|l| l.starts_with('[')) {
        let Some((done, total)) = line[1..]
            .split_once(']')
            .and_then(|(c, _)| c.split_once('/'))
        else {
            continue;
        };
        let (done, total): (u32, u32) = (done.parse().unwrap(), total.parse().unwrap());
        assert!(done <= total, "{line}\n{printed}");
    }
}

fn stop(loops: Vec<std::process::Child>) {
    for mut l in loops {
        let _ = l.kill();
        let _ = l.wait();
    }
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
        // Each sitting takes 5 to 200 (these short jobs are measured in two).
        let sittings = r["sittings"]["wet_ns"].as_array().map_or(1, |s| s.len()) as u64;
        let n = r["wet_ns"]["n"].as_u64().unwrap();
        assert!((5..=200 * sittings).contains(&n), "{r}");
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
    let loops = busy_loops();
    let busy_out = tempfile::tempdir().unwrap();
    let (busy, printed) = run_with_output(&[], busy_out.path());
    stop(loops);
    counts_within_total(&printed);
    let noisy: Vec<&serde_json::Value> = busy.iter().filter(|r| r["noisy"].is_string()).collect();
    assert!(!noisy.is_empty(), "no row saw the busy loops: {busy:?}");
    for r in &noisy {
        let why = r["noisy"].as_str().unwrap();
        // Busy loops on every core also slow the worker's own core (a virtual CPU beside a
        // busy one runs slower): its gauge may say so first.
        assert!(
            why.contains("other processes used")
                || why.starts_with("drift")
                || why.starts_with("the worker's core was slow"),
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
fn remeasure_noisy_measures_each_noisy_job_again_and_one_row_per_job_stands() {
    let out = tempfile::tempdir().unwrap();
    let dir = out.path().to_path_buf();
    // Busy loops beside the first pass, stopped once its last row is written, so that the
    // second measurement may be clean (or noisy again: both are recorded).
    let loops = busy_loops();
    let runner = std::thread::spawn(move || {
        let args = [
            "run",
            "--plugin",
            "resvg",
            "--suite",
            "render",
            "--suite",
            "sweep",
            "--assets",
            "assets/shapes.svg",
            "--assets",
            "assets/strokes.svg",
            "--size",
            "128",
            "--remeasure-noisy",
            // Each job measured once before the re-measurement (not in the short jobs' two
            // sittings), so that its first line is the measurement judged.
            "--short-sittings",
            "1",
            "--out",
            dir.to_str().unwrap(),
        ];
        host(&args, None)
    });
    // 2 render jobs and 4 sweep jobs, 2 of them the render rows reused.
    let first_pass = 6;
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    while std::time::Instant::now() < deadline && !runner.is_finished() {
        let lines = crate::support::run_dirs(out.path())
            .first()
            .and_then(|d| std::fs::read_to_string(d.join("measurements.jsonl")).ok())
            .map_or(0, |t| t.lines().count());
        if lines >= first_pass {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    stop(loops);
    let printed = runner.join().unwrap();
    counts_within_total(&(printed.ok() + &printed.stderr()));
    let lines = rows(&only_run_dir(out.path()));
    let mut by_job: std::collections::BTreeMap<u64, Vec<&serde_json::Value>> = Default::default();
    for r in &lines {
        by_job
            .entry(r["job"].as_u64().unwrap())
            .or_default()
            .push(r);
    }
    assert_eq!(by_job.len(), first_pass, "{lines:?}");
    let again: Vec<_> = by_job.values().filter(|v| v.len() > 1).collect();
    assert!(!again.is_empty(), "no row saw the busy loops: {lines:?}");
    for rows in again {
        let (first, last) = (rows[0], rows[rows.len() - 1]);
        assert!(
            first["noisy"].is_string(),
            "only noisy jobs run again: {first}"
        );
        let note = last["remeasured"].as_str().unwrap();
        if note.starts_with("second measurement") {
            assert!(last["noisy"].is_null(), "{last}");
            assert!(note.contains(first["noisy"].as_str().unwrap()), "{note}");
        } else {
            assert!(note.starts_with("measured again"), "{note}");
            assert_eq!(
                last["wet_ns"], first["wet_ns"],
                "the first measurement stands"
            );
        }
    }
    // Readers keep the last row of each job: compare sees each job once.
    let d = only_run_dir(out.path());
    let c = host(
        &[
            "compare",
            d.to_str().unwrap(),
            d.to_str().unwrap(),
            "--json",
        ],
        None,
    );
    let v: serde_json::Value = serde_json::from_str(&c.ok()).unwrap();
    let timings = v["timings"].as_array().unwrap();
    let pairs: std::collections::BTreeSet<(String, String)> = timings
        .iter()
        .map(|t| (t["job"].to_string(), t["metric"].to_string()))
        .collect();
    assert_eq!(
        pairs.len(),
        timings.len(),
        "a job compared twice: {timings:?}"
    );
    assert!(
        timings
            .iter()
            .all(|t| t["verdict"] == "unchanged" || t["verdict"] == "noisy"),
        "a run against itself: {timings:?}"
    );
}

/// `host run` of resvg's render suite on `shapes.svg` at 96 px, with `extra`, into `out`:
/// the run and its folder (the newest in `out`).
fn newest_run(out: &std::path::Path, extra: &[&str]) -> (crate::support::Run, std::path::PathBuf) {
    newest_run_of(
        out,
        &[&["--assets", "assets/shapes.svg", "--size", "96"], extra].concat(),
    )
}

/// resvg's render suite with `args` into `out`, and the run's newest folder.
fn newest_run_of(
    out: &std::path::Path,
    args: &[&str],
) -> (crate::support::Run, std::path::PathBuf) {
    let mut all = vec!["run", "--plugin", "resvg", "--suite", "render"];
    all.extend(["--out", out.to_str().unwrap()]);
    all.extend(args);
    let run = host(&all, None);
    let newest = crate::support::run_dirs(out).into_iter().max().unwrap();
    (run, newest)
}

#[test]
fn sittings_measure_every_job_again_and_compare_joins_runs_as_sittings() {
    let out = tempfile::tempdir().unwrap();
    let rows_of = |extra: &[&str]| {
        let suites = [
            "--plugin",
            "lyon",
            "--suite",
            "sweep",
            "--suite",
            "tessellate",
        ];
        let (run, newest) = newest_run(out.path(), &[&suites[..], extra].concat());
        run.ok();
        (newest.clone(), rows(&newest))
    };
    let (two, lines) = rows_of(&["--sittings", "2"]);
    let mut last = std::collections::BTreeMap::new();
    for r in &lines {
        last.insert(r["job"].as_u64().unwrap(), r.clone());
    }
    // resvg: render, sweep on (the render row reused), sweep off; lyon: tessellate.
    assert_eq!(last.len(), 4, "{lines:?}");
    for r in last.values() {
        let s = &r["sittings"];
        let (est, medians) = if r["suite"] == "tessellate" {
            (&r["tessellate_ns"], &s["tessellate_ns"])
        } else {
            (&r["wet_ns"], &s["wet_ns"])
        };
        if r["noisy"].is_string() {
            continue; // both sittings noisy
        }
        let m: Vec<f64> = medians
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        // Two clean sittings: a noisy one is left out and made up once, and a row left with
        // one clean sitting is noisy (skipped above).
        assert_eq!(m.len(), 2, "{r}");
        let (lo, hi) = (
            est["median_ci_low"].as_f64().unwrap(),
            est["median_ci_high"].as_f64().unwrap(),
        );
        assert!(
            m.iter().all(|&x| lo <= x && x <= hi),
            "the interval spans both sittings: {r}"
        );
    }
    let reused = last
        .values()
        .find(|r| r["suite"] == "sweep" && r["setting"] == "anti_alias=on")
        .unwrap();
    let render = last.values().find(|r| r["suite"] == "render").unwrap();
    assert_eq!(
        reused["wet_ns"], render["wet_ns"],
        "the sweep's default point takes the merged row"
    );
    // Two runs of each side joined: a run against runs of the same command.
    let (one, _) = rows_of(&[]);
    let c = host(
        &[
            "compare",
            one.to_str().unwrap(),
            two.to_str().unwrap(),
            "--also-old",
            one.to_str().unwrap(),
            "--also-new",
            two.to_str().unwrap(),
            "--json",
        ],
        None,
    );
    let v: serde_json::Value = serde_json::from_str(&c.ok()).unwrap();
    let timings = v["timings"].as_array().unwrap();
    assert!(!timings.is_empty());
    for t in timings {
        let (lo, hi) = (
            t["ratio_ci_low"].as_f64().unwrap(),
            t["ratio_ci_high"].as_f64().unwrap(),
        );
        assert!(
            lo <= t["ratio"].as_f64().unwrap() && t["ratio"].as_f64().unwrap() <= hi,
            "{t}"
        );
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
    // A ratio of two timings taken on a machine other tests load: only a sane one (it read
    // 0.49 once under that load).
    let ratio = cost["resvg_worker_ratio"].as_f64().unwrap();
    assert!(ratio > 0.1 && ratio < 10.0, "{cost}");
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(html.contains("host cost in this run"));
}

#[test]
fn short_jobs_are_measured_in_fresh_sittings_by_default_tiny_ones_in_three_and_fixed_counts_once() {
    let out = tempfile::tempdir().unwrap();
    let run = |extra: &[&str]| {
        let (o, newest) = newest_run(out.path(), extra);
        let mut last = std::collections::BTreeMap::new();
        for r in rows(&newest) {
            last.insert(r["job"].as_u64().unwrap(), r);
        }
        (o, last.into_values().collect::<Vec<_>>())
    };
    let (o, rows) = run(&[]);
    let text = o.ok();
    for pass in [
        "the short jobs' sitting 2 of 2, in fresh workers",
        "the tiny jobs' sitting 3, in fresh workers",
    ] {
        assert!(o.stderr().contains(pass), "{pass}: {}", o.stderr());
    }
    assert_eq!(rows.len(), 1);
    let r = &rows[0];
    // Every series under a millisecond: a tiny job, one sitting more than a short one.
    for series in ["wet_ns", "dry_ns"] {
        assert!(
            r[series]["median"].as_f64().unwrap() < 1e6,
            "a tiny job: {r}"
        );
    }
    if r["noisy"].is_null() {
        let s = r["sittings"]["wet_ns"].as_array().unwrap().len();
        let left_out = r["sittings"]["left_out"].as_u64().unwrap_or(0) as usize;
        // Three planned; one of them left out is not made up (two are a short job's).
        assert!(s >= 2 && s + left_out >= 3, "{r}");
        let says = format!("in {s} sittings");
        assert!(text.contains(&says), "the table says {says}: {text}");
    }
    // `--frames N` means exactly N: one sitting.
    let (_, rows) = run(&["--frames", "7"]);
    assert!(rows[0]["sittings"].is_null(), "{}", rows[0]);
    assert_eq!(rows[0]["wet_ns"]["n"], 7);
}

#[test]
fn long_render_jobs_get_a_second_sitting_too() {
    let out = tempfile::tempdir().unwrap();
    // Tens of milliseconds a frame at the default size: a long job.
    let hard = ["--assets", "assets/hard/dash-tiny-period.svg"];
    let (o, newest) = newest_run_of(out.path(), &hard);
    let text = o.ok();
    let r = rows(&newest).pop().unwrap();
    assert!(
        r["wet_ns"]["median"].as_f64().unwrap() >= 10e6,
        "a long job: {r}"
    );
    if r["noisy"].is_null() {
        let s = r["sittings"]["wet_ns"].as_array().unwrap();
        assert_eq!(s.len(), 2, "{r}");
        assert!(text.contains("in 2 sittings"), "the table says so: {text}");
    }
}

#[test]
fn frames_whose_thread_lost_its_cpu_are_left_out_and_counted() {
    // The faulty renderer spins 1 ms a frame on its CPU, and every tenth frame sleeps 4 ms
    // first: a sample holding that frame was off its CPU for most of it.
    crate::support::ensure_plugins();
    let square: &[u8] = br#"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="20"><rect width="10" height="10"/></svg>"#;
    let scenes = crate::support::scene_dir(&[], &[("stall@render.svg", square)]);
    let out = tempfile::tempdir().unwrap();
    let faulty = crate::support::plugin_file("vgpu_fixture_faulty");
    let args = [
        "run",
        "--plugin",
        faulty.to_str().unwrap(),
        "--suite",
        "render",
        "--assets",
        scenes.path().to_str().unwrap(),
        "--short-sittings",
        "1",
        "--out",
        out.path().to_str().unwrap(),
    ];
    host(&args, None).ok();
    let row = &rows(&only_run_dir(out.path()))[0];
    let interrupted = row["interference"]["interrupted_samples"]
        .as_u64()
        .unwrap_or(0);
    let frames: Vec<u64> = row["frames_ns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_u64().unwrap())
        .collect();
    // On a machine so busy (other tests) that most samples lost the CPU, none is judged so,
    // or too few were left to leave the rest out: the row says it is noisy instead.
    if interrupted == 0 && row["noisy"].is_string() {
        return;
    }
    assert!(interrupted > 0, "{row}");
    // A kept sample holds no sleep: its frames average under the 2.5 ms that one sleeping
    // frame in a batch of two gives (alone in a sample, 5 ms).
    assert!(frames.iter().all(|&f| f < 2_500_000), "{frames:?}");
    assert!(
        row["interference"]["slow_core_samples"].as_u64().unwrap() >= interrupted,
        "{row}"
    );
}

#[test]
fn check_machine_reads_the_core_and_calls_a_machine_with_busy_loops_unsteady() {
    let json = |r: &crate::support::Run| -> serde_json::Value {
        serde_json::from_str(&r.stdout()).unwrap_or_else(|e| panic!("{e}: {}", r.stdout()))
    };
    // Whatever the machine does, one second gives its slices and a verdict that agrees with
    // the exit code.
    let r = host(&["check-machine", "--seconds", "1", "--json"], None);
    let doc = json(&r);
    assert_eq!(doc["schema"], "vgpu-bench/machine");
    assert!(doc["slices"].as_u64().unwrap() > 100, "{doc}");
    let (fast, median) = (
        doc["fast_ns"].as_f64().unwrap(),
        doc["median_ns"].as_f64().unwrap(),
    );
    assert!(fast > 0.0 && median >= fast, "{doc}");
    let steady = doc["steady"].as_bool().unwrap();
    assert_eq!(r.code(), Some(if steady { 0 } else { 4 }), "{doc}");
    assert_eq!(
        doc["reasons"].as_array().unwrap().is_empty(),
        steady,
        "{doc}"
    );

    // One busy loop per core: other processes take a core or more, and it says so.
    let loops = busy_loops();
    let r = host(&["check-machine", "--seconds", "2", "--json"], None);
    stop(loops);
    let doc = json(&r);
    assert_eq!(r.code(), Some(4), "{doc}");
    assert!(doc["others_cores"].as_f64().unwrap() >= 0.25, "{doc}");
    let reasons = doc["reasons"].to_string();
    assert!(reasons.contains("other processes used"), "{doc}");
    let text = host(&["check-machine", "--seconds", "1"], None).stdout();
    assert!(text.contains("a burst at its fast speed"), "{text}");
}
