//! `host compare OLD NEW`: real changes are flagged, identical runs are not.

use std::path::{Path, PathBuf};

use crate::support::{host, only_run_dir, scene_dir};

/// One resvg run on two small scenes.
fn baseline(out: &Path) -> PathBuf {
    let scenes = scene_dir(&["shapes.svg", "strokes.svg"], &[]);
    host(
        &[
            "run",
            "--plugin",
            "resvg",
            "--suite",
            "render",
            "--assets",
            scenes.path().to_str().unwrap(),
            "--frames",
            "20",
            "--out",
            out.to_str().unwrap(),
        ],
        None,
    )
    .ok();
    only_run_dir(out)
}

/// A copy of `run` whose rows are edited by `edit` (scene name, row).
fn edited(run: &Path, to: &Path, edit: impl Fn(&str, &mut serde_json::Value)) -> PathBuf {
    std::fs::create_dir_all(to).unwrap();
    std::fs::copy(run.join("run.json"), to.join("run.json")).unwrap();
    let text = std::fs::read_to_string(run.join("measurements.jsonl")).unwrap();
    let mut out = String::new();
    for line in text.lines() {
        let mut row: serde_json::Value = serde_json::from_str(line).unwrap();
        let scene = row["scene"].as_str().unwrap().to_string();
        edit(&scene, &mut row);
        out += &format!("{row}\n");
    }
    std::fs::write(to.join("measurements.jsonl"), out).unwrap();
    to.to_path_buf()
}

fn scale(v: &mut serde_json::Value, f: f64) {
    match v {
        serde_json::Value::Number(n) => *v = serde_json::json!(n.as_f64().unwrap() * f),
        serde_json::Value::Array(a) => a.iter_mut().for_each(|x| {
            *x = serde_json::json!((x.as_f64().unwrap() * f) as u64);
        }),
        _ => {}
    }
}

fn compare(old: &Path, new: &Path, extra: &[&str]) -> (Option<i32>, String) {
    // The runs are made beside other tests: their rows may be flagged noisy, which would
    // keep them from being judged; these tests are about the judging.
    let mut args = vec![
        "compare",
        old.to_str().unwrap(),
        new.to_str().unwrap(),
        "--judge-noisy",
    ];
    args.extend_from_slice(extra);
    let r = host(&args, None);
    (r.code(), r.stdout())
}

#[test]
fn a_run_compared_with_itself_has_no_change() {
    let out = tempfile::tempdir().unwrap();
    let run = baseline(out.path());
    let (code, stdout) = compare(&run, &run, &["--all"]);
    assert_eq!(code, Some(0), "{stdout}");
    assert!(
        stdout.contains("compared 4 timings at 5%")
            && stdout.contains("0 slower, 0 faster, 4 unchanged"),
        "{stdout}"
    );
    // Every ratio is exactly 1; the intervals (independent resamples) contain it.
    let rows: Vec<&str> = stdout.lines().filter(|l| l.contains("resvg /")).collect();
    assert_eq!(rows.len(), 4, "{stdout}");
    assert!(
        rows.iter()
            .all(|l| l.contains("1.000 (") && l.contains("unchanged")),
        "{stdout}"
    );
}

#[test]
fn slowdowns_and_broken_jobs_are_flagged_and_exit_3() {
    let out = tempfile::tempdir().unwrap();
    let measured = baseline(&out.path().join("a0"));
    // The baseline's frames of shapes.svg made steady: measured beside other tests, the real
    // ones can be noisy enough to hide a 30% change, and this test is about the judging.
    let run = edited(&measured, &out.path().join("a"), |scene, row| {
        if scene == "shapes.svg" {
            let steady: Vec<u64> = (0..20).map(|i| 1_000_000 + (i % 5) * 2_000).collect();
            row["frames_ns"] = serde_json::json!(steady);
            row["wet_ns"]["median"] = serde_json::json!(1_004_000.0);
        }
    });
    let worse = edited(&run, &out.path().join("b"), |scene, row| {
        if scene == "shapes.svg" {
            // Every wet frame 30% slower.
            scale(&mut row["frames_ns"], 1.3);
            for k in ["median", "median_ci_low", "median_ci_high"] {
                scale(&mut row["wet_ns"][k], 1.3);
            }
            // And one level (of 255) more error on every channel of every pixel.
            let mae = row["accuracy"]["mae_0_255"].as_f64().unwrap();
            row["accuracy"]["mae_0_255"] = (mae + 1.0).into();
        } else {
            row["status"] = "crashed: SIGSEGV".into();
            row["status_kind"] = "crashed".into();
        }
    });
    let csv = out.path().join("compare.csv");
    let page = out.path().join("compare.html");
    let (code, stdout) = compare(
        &run,
        &worse,
        &[
            "--csv",
            csv.to_str().unwrap(),
            "--report",
            page.to_str().unwrap(),
        ],
    );
    // The page: the changes as printed and the ratio plot, one dot per timing.
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.contains("vgpu-bench compare"), "{html}");
    let svg = &html[html.find("<svg").expect("the ratio plot")..];
    usvg::Tree::from_str(
        &svg[..svg.find("</svg>").unwrap() + 6],
        &usvg::Options::default(),
    )
    .expect("valid SVG");
    let clash = crate::report::overlapping(&crate::report::text_boxes(svg));
    assert!(clash.is_none(), "compare plot labels overlap: {clash:?}");
    assert!(
        svg.contains("resvg / shapes.svg [anti_alias=on] (wet)"),
        "{svg:.300}"
    );
    assert_eq!(code, Some(3), "{stdout}");
    let line = stdout
        .lines()
        .find(|l| l.contains("shapes.svg") && l.contains("wet"))
        .unwrap_or_else(|| panic!("{stdout}"));
    assert!(line.contains("1.300") && line.contains("slower"), "{line}");
    // The dry timing of that job did not change and is not shown.
    assert!(!stdout
        .lines()
        .any(|l| l.contains("shapes.svg") && l.contains("dry")));
    assert!(
        stdout.contains("broke: resvg / strokes.svg [anti_alias=on]: ok -> crashed: SIGSEGV"),
        "{stdout}"
    );
    assert!(
        stdout.contains("less accurate: resvg / shapes.svg [anti_alias=on]: mean error"),
        "{stdout}"
    );
    assert!(
        stdout.contains("1 slower, 0 faster, 1 unchanged; 1 broke, 0 fixed, 1 less accurate"),
        "{stdout}"
    );
    // The CSV has every timing, the status that broke and the accuracy pair, by kind.
    let mut r = csv::Reader::from_path(&csv).unwrap();
    assert_eq!(
        r.headers().unwrap().iter().collect::<Vec<_>>(),
        [
            "job",
            "kind",
            "metric",
            "old",
            "new",
            "unit",
            "ratio",
            "ratio_ci_low",
            "ratio_ci_high",
            "core_ratio",
            "verdict"
        ]
    );
    let recs: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    let of =
        |kind: &str| -> Vec<&csv::StringRecord> { recs.iter().filter(|r| &r[1] == kind).collect() };
    assert_eq!(of("timing").len(), 2, "{recs:?}");
    let status = of("status");
    assert_eq!(status.len(), 1, "{recs:?}");
    assert_eq!(
        (&status[0][3], &status[0][4], &status[0][10]),
        ("ok", "crashed: SIGSEGV", "broke")
    );
    let accuracy = of("accuracy");
    assert_eq!(accuracy.len(), 1, "{recs:?}");
    assert_eq!(
        (&accuracy[0][5], &accuracy[0][10]),
        ("pct", "less accurate")
    );

    // The other way round it is a speedup and a fix: nothing got worse.
    let (code, stdout) = compare(&worse, &run, &[]);
    assert_eq!(code, Some(0), "{stdout}");
    assert!(stdout.contains("faster"), "{stdout}");
    assert!(
        stdout.contains("fixed: resvg / strokes.svg [anti_alias=on]: crashed: SIGSEGV -> ok"),
        "{stdout}"
    );

    // A 30% change does not count at a 50% threshold.
    let (code, stdout) = compare(&run, &worse, &["--threshold", "50%"]);
    assert!(
        stdout.contains("0 slower, 0 faster, 2 unchanged"),
        "{stdout}"
    );
    assert_eq!(code, Some(3), "the broken job still counts");
}

#[test]
fn a_folder_that_is_not_a_run_is_one_clear_line() {
    let dir = tempfile::tempdir().unwrap();
    let r = host(
        &[
            "compare",
            dir.path().to_str().unwrap(),
            dir.path().to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(r.code(), Some(1));
    assert!(r.stderr().contains("run.json"), "{}", r.stderr());
}

#[test]
fn a_pair_measured_on_a_machine_of_other_speed_is_not_judged() {
    let out = tempfile::tempdir().unwrap();
    let measured = baseline(&out.path().join("m"));
    // Steady frames, no interference flagged, and the machine's probes as given.
    let with_probes = |from: &Path, to: &str, slower: f64, compute_ns: f64| {
        edited(from, &out.path().join(to), move |_, row| {
            let steady: Vec<u64> = (0..20)
                .map(|i| ((1_000_000 + (i % 5) * 2_000) as f64 * slower) as u64)
                .collect();
            row["frames_ns"] = serde_json::json!(steady);
            row["wet_ns"]["median"] = serde_json::json!(1_004_000.0 * slower);
            row["dry_ns"] = serde_json::Value::Null;
            row["noisy"] = serde_json::Value::Null;
            row["interference"] = serde_json::json!({
                "load_before": 0.0, "load_after": 0.0, "others_cores": 0.0,
                "steal_cores": 0.0, "memory_ns": 120.0, "compute_ns": compute_ns,
            });
        })
    };
    let old = with_probes(&measured, "old", 1.0, 223_000.0);
    // 40% slower frames, on a machine whose burst of arithmetic took 1.4x as long.
    let slow_machine = with_probes(&measured, "slow-machine", 1.4, 312_000.0);
    let r = host(
        &[
            "compare",
            old.to_str().unwrap(),
            slow_machine.to_str().unwrap(),
        ],
        None,
    );
    assert!(
        r.stdout()
            .contains("0 slower, 0 faster, 0 unchanged, 2 noisy"),
        "{}",
        r.stdout()
    );
    // The same frames on a machine of the same speed are slower.
    let same_machine = with_probes(&measured, "same-machine", 1.4, 224_000.0);
    let r = host(
        &[
            "compare",
            old.to_str().unwrap(),
            same_machine.to_str().unwrap(),
        ],
        None,
    );
    assert!(r.stdout().contains("2 slower, 0 faster"), "{}", r.stdout());
}
