//! `host bench-overhead`: it runs and reports both paths and the null plugin's cost.

use crate::support::{host, root};

#[test]
fn bench_overhead_reports_ratio_and_null_cost() {
    let scene = root().join("assets/shapes.svg");
    let csv_dir = tempfile::tempdir().unwrap();
    let csv_path = csv_dir.path().join("overhead.csv");
    let out = host(
        &[
            "bench-overhead",
            "--scene",
            scene.to_str().unwrap(),
            "--rounds",
            "2",
            "--frames",
            "5",
            "--size",
            "64",
            "--csv",
            csv_path.to_str().unwrap(),
        ],
        None,
    )
    .ok();
    assert!(
        out.contains("worker / in-process wet-frame median ratio: "),
        "{out}"
    );
    assert!(out.contains("ns per frame"), "{out}");
    let mut r = csv::Reader::from_path(&csv_path).unwrap();
    let rows: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 2);
    for row in rows {
        let direct: f64 = row[1].parse().unwrap();
        let worker: f64 = row[2].parse().unwrap();
        let null: f64 = row[4].parse().unwrap();
        assert!(direct > 0.0 && worker > 0.0 && null >= 0.0);
        assert!((row[3].parse::<f64>().unwrap() - worker / direct).abs() < 1e-9);
    }
}
