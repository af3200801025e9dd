//! Monitors: sampled from the orchestrator, each at its frequency, deadlines accounted.

use crate::support::{host, only_run_dir, plugin_file, rows};

const SQUARE: &[u8] = br#"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="20"><rect width="10" height="10"/></svg>"#;

#[test]
fn cpu_monitor_tells_a_busy_plugin_from_a_sleeping_one() {
    let faulty = plugin_file("vgpu_fixture_faulty");
    let scenes = crate::support::scene_dir(
        &[],
        &[
            ("spin1s@render.svg", SQUARE),
            ("sleep1s@render.svg", SQUARE),
        ],
    );
    let out = tempfile::tempdir().unwrap();
    let stdout = host(
        &[
            "run",
            "--plugin",
            faulty.to_str().unwrap(),
            "--suite",
            "render",
            "--assets",
            scenes.path().to_str().unwrap(),
            "--frames",
            "1",
            "--dry",
            "0",
            "--warmup",
            "0",
            "--monitor",
            "cpu=20hz",
            "--monitor",
            "mem=10hz",
            "--monitor",
            "sys=2hz",
            "--out",
            out.path().to_str().unwrap(),
        ],
        None,
    )
    .ok();
    assert!(
        stdout.contains("mean CPU") && stdout.contains("peak RSS"),
        "{stdout}"
    );
    let dir = only_run_dir(out.path());
    let rows = rows(&dir);
    let cpu = |scene: &str| {
        rows.iter().find(|r| r["scene"] == scene).unwrap()["monitor"]["cpu_mean_pct"]
            .as_f64()
            .unwrap()
    };
    let (busy, idle) = (cpu("spin1s@render.svg"), cpu("sleep1s@render.svg"));
    assert!(
        busy > 40.0 && idle < 10.0 && busy > 4.0 * idle.max(1.0),
        "busy {busy}%, idle {idle}%"
    );
    for name in ["cpu", "mem", "sys"] {
        let mut r = csv::Reader::from_path(dir.join(format!("monitors/{name}.csv"))).unwrap();
        assert!(r.headers().unwrap().iter().any(|h| h == "late_ms"));
        assert!(r.records().count() > 0, "{name}.csv has samples");
    }
    let rss = rows[0]["monitor"]["rss_peak_bytes"].as_u64().unwrap();
    assert!(rss > 1 << 20, "{rss}");
}

#[test]
fn a_1000hz_monitor_reports_missed_deadlines_instead_of_drifting() {
    let faulty = plugin_file("vgpu_fixture_faulty");
    let scenes = crate::support::scene_dir(&[], &[("sleep1s@render.svg", SQUARE)]);
    let out = tempfile::tempdir().unwrap();
    host(
        &[
            "run",
            "--plugin",
            faulty.to_str().unwrap(),
            "--suite",
            "render",
            "--assets",
            scenes.path().to_str().unwrap(),
            "--frames",
            "1",
            "--dry",
            "0",
            "--warmup",
            "0",
            "--monitor",
            "heartbeat=1000hz",
            "--out",
            out.path().to_str().unwrap(),
        ],
        None,
    )
    .ok();
    let rows = rows(&only_run_dir(out.path()));
    let m = &rows[0]["monitor"];
    let (samples, missed) = (
        m["samples"].as_u64().unwrap(),
        m["missed_deadlines"].as_u64().unwrap(),
    );
    // The job lasts about 2 s (two 1 s frames); every due tick is either sampled or counted as
    // missed, so together they account for the whole job at 1000 Hz.
    assert!(
        samples + missed >= 1800,
        "{samples} samples + {missed} missed"
    );
    assert!(samples > 0);
}

#[test]
fn monitor_table_prints_the_cpu_split_per_second() {
    let faulty = plugin_file("vgpu_fixture_faulty");
    let scenes = crate::support::scene_dir(&[], &[("spin1s@render.svg", SQUARE)]);
    let out = tempfile::tempdir().unwrap();
    let stdout = host(
        &[
            "run",
            "--plugin",
            faulty.to_str().unwrap(),
            "--suite",
            "render",
            "--assets",
            scenes.path().to_str().unwrap(),
            "--frames",
            "1",
            "--dry",
            "0",
            "--warmup",
            "0",
            "--monitor-table",
            "--out",
            out.path().to_str().unwrap(),
        ],
        None,
    )
    .ok();
    assert!(
        stdout.contains("CPU split per second while rendering spin1s@render.svg"),
        "{stdout}"
    );
    let line = stdout
        .lines()
        .find(|l| l.contains("faulty") && l.contains('┆') && l.split('┆').count() == 9);
    assert!(line.is_some(), "a row per second: {stdout}");
    let mut r = csv::Reader::from_path(only_run_dir(out.path()).join("monitors/sys.csv")).unwrap();
    assert!(r.headers().unwrap().iter().any(|h| h == "iowait"));
}
