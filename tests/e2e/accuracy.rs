//! Accuracy: references for every render row, the accuracy-cost sweep, and conformance.

use crate::support::{host, only_run_dir, rows, scene_dir};

#[test]
fn render_rows_carry_error_against_a_supersampled_reference() {
    let scenes = scene_dir(&["shapes.svg", "strokes.svg"], &[]);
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
            "2",
            "--dry",
            "1",
            "--size",
            "128",
            "--out",
            out.path().to_str().unwrap(),
        ],
        None,
    )
    .ok();
    let dir = only_run_dir(out.path());
    for r in rows(&dir) {
        let a = &r["accuracy"];
        let mae = a["mae_0_255"]
            .as_f64()
            .unwrap_or_else(|| panic!("no accuracy: {r}"));
        // resvg against its own 4x supersampled rendering: close, but not identical at edges.
        assert!(mae > 0.0 && mae < 0.02 * 255.0, "{}: {a}", r["scene"]);
        assert_eq!(a["threshold"], 1);
    }
    assert!(dir.join("references/shapes-128x128.png").is_file());
    let diffs: Vec<_> = std::fs::read_dir(dir.join("images/resvg"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".diff.png"))
        .collect();
    assert!(!diffs.is_empty(), "diff images for the worst cases");
}

#[test]
fn sweep_prints_the_accuracy_cost_table_with_a_pareto_front() {
    let scenes = scene_dir(&["shapes.svg"], &[]);
    let out = tempfile::tempdir().unwrap();
    let stdout = host(
        &[
            "sweep",
            "--plugin",
            "resvg",
            "--assets",
            scenes.path().to_str().unwrap(),
            "--frames",
            "3",
            "--dry",
            "1",
            "--size",
            "128",
            "--out",
            out.path().to_str().unwrap(),
        ],
        None,
    )
    .ok();
    assert!(stdout.contains("what accuracy costs"), "{stdout}");
    let dir = only_run_dir(out.path());
    // Per job in accuracy_cost.csv, per setting in accuracy_cost_summary.csv.
    let mut r = csv::Reader::from_path(dir.join("accuracy_cost.csv")).unwrap();
    let per_job: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    assert_eq!(per_job.len(), 2, "one scene at two settings: {per_job:?}");
    assert!(per_job.iter().all(|x| &x[2] == "shapes.svg"));
    let mut r = csv::Reader::from_path(dir.join("accuracy_cost_summary.csv")).unwrap();
    let h = r.headers().unwrap().clone();
    let col = |n: &str| h.iter().position(|x| x == n).unwrap();
    let all: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    assert_eq!(all.len(), 2, "anti_alias on and off");
    let on = all.iter().find(|x| &x[1] == "anti_alias=on").unwrap();
    let off = all.iter().find(|x| &x[1] == "anti_alias=off").unwrap();
    let err = |x: &csv::StringRecord| x[col("mean_error_pct")].parse::<f64>().unwrap();
    assert!(
        err(on) < err(off),
        "anti-aliasing is closer to the reference"
    );
    assert!(
        all.iter().any(|x| &x[col("pareto")] == "true"),
        "someone is on the front"
    );
    assert_eq!(&on[col("scenes")], "1");
    assert!(dir.join("plots/accuracy_cost.svg").is_file());
}

#[test]
fn conformance_resvg_through_the_host_equals_resvg_direct() {
    let run = crate::support::conformance("resvg", &[]);
    let (stdout, recs, dir) = (&run.stdout, &run.recs, &run.dir);
    let line = stdout
        .lines()
        .find(|l| l.starts_with("resvg strict passes:"))
        .unwrap_or_else(|| panic!("{stdout}"));
    assert!(line.ends_with("the host changes nothing"), "{line}");
    let strict = recs.iter().filter(|x| &x[3] == "strict").count();
    assert!(
        strict as f64 >= 0.95 * recs.len() as f64,
        "{strict} of {}",
        recs.len()
    );
    let chart = std::fs::read_to_string(dir.join("plots/conformance.svg")).unwrap();
    let clash = crate::report::overlapping(&crate::report::text_boxes(&chart));
    assert!(
        clash.is_none(),
        "conformance chart labels overlap: {clash:?}"
    );
}

#[test]
fn conformance_counts_unsupported_apart_from_failed() {
    let run = crate::support::conformance("wgpu-tess", &["--filter", "filters/feFlood"]);
    let recs = &run.recs;
    assert!(!recs.is_empty());
    if recs.iter().all(|x| x[4].contains("no GPU adapter")) {
        eprintln!("skipped: no GPU adapter here");
        return;
    }
    assert!(
        recs.iter()
            .all(|x| &x[3] == "unsupported" && x[4].contains("filter:feFlood")),
        "{recs:?}"
    );
}
