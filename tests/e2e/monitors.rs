//! Monitors: sampled from the orchestrator, each at its frequency, deadlines accounted.

use crate::support::{only_run_dir, plugin_file, rows};

const SQUARE: &[u8] = br#"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="20"><rect width="10" height="10"/></svg>"#;

/// `host run` of the faulty renderer on `scenes` (one frame, no dry or warm-up frames) with
/// `monitors` (`cpu=20hz`, ... each passed as `--monitor`; `--monitor-table` as it is) and
/// extra environment.
fn run_monitored(
    scenes: &std::path::Path,
    out: &std::path::Path,
    monitors: &[&str],
    env: &[(&str, &str)],
) -> std::process::Output {
    crate::support::ensure_plugins();
    let faulty = plugin_file("vgpu_fixture_faulty");
    let mut cmd = std::process::Command::new(crate::support::host_bin());
    cmd.current_dir(crate::support::root())
        .env_remove("VGPU_PLUGIN_PATH")
        .args([
            "run",
            "--plugin",
            faulty.to_str().unwrap(),
            "--suite",
            "render",
        ])
        .args(["--assets", scenes.to_str().unwrap(), "--frames", "1"])
        .args([
            "--dry",
            "0",
            "--warmup",
            "0",
            "--out",
            out.to_str().unwrap(),
        ]);
    for m in monitors {
        if m.starts_with("--") {
            cmd.arg(m);
        } else {
            cmd.args(["--monitor", m]);
        }
    }
    for (k, v) in env {
        cmd.env(k, v);
    }
    cmd.output().expect("run host")
}

/// The stdout of a run that must have succeeded.
fn ok(o: &std::process::Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn cpu_monitor_tells_a_busy_plugin_from_a_sleeping_one() {
    let scenes = crate::support::scene_dir(
        &[],
        &[
            ("spin1s@render.svg", SQUARE),
            ("sleep1s@render.svg", SQUARE),
        ],
    );
    let out = tempfile::tempdir().unwrap();
    let stdout = ok(&run_monitored(
        scenes.path(),
        out.path(),
        &["cpu=20hz", "mem=10hz", "sys=2hz"],
        &[],
    ));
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
    let scenes = crate::support::scene_dir(&[], &[("sleep1s@render.svg", SQUARE)]);
    let out = tempfile::tempdir().unwrap();
    ok(&run_monitored(
        scenes.path(),
        out.path(),
        &["heartbeat=1000hz"],
        &[],
    ));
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
    let scenes = crate::support::scene_dir(&[], &[("spin1s@render.svg", SQUARE)]);
    let out = tempfile::tempdir().unwrap();
    let stdout = ok(&run_monitored(
        scenes.path(),
        out.path(),
        &["--monitor-table"],
        &[],
    ));
    assert!(
        stdout.contains("CPU split per second while rendering spin1s@render.svg"),
        "{stdout}"
    );
    let line = stdout
        .lines()
        .find(|l| l.contains("faulty") && l.starts_with('|') && l.split('|').count() == 11);
    assert!(line.is_some(), "a row per second: {stdout}");
    let mut r = csv::Reader::from_path(only_run_dir(out.path()).join("monitors/sys.csv")).unwrap();
    assert!(r.headers().unwrap().iter().any(|h| h == "iowait"));
}

#[test]
fn the_bundled_pressure_monitor_plugin_is_sampled_during_jobs() {
    let scenes = crate::support::scene_dir(&[], &[("sleep1s@render.svg", SQUARE)]);
    let out = tempfile::tempdir().unwrap();
    let o = run_monitored(scenes.path(), out.path(), &["pressure=20hz"], &[]);
    ok(&o);
    let dir = only_run_dir(out.path());
    let mut r = csv::Reader::from_path(dir.join("monitors/pressure.csv")).unwrap();
    let headers = r.headers().unwrap().clone();
    assert!(headers.iter().any(|h| h == "load1"), "{headers:?}");
    let col = headers.iter().position(|h| h == "load1").unwrap();
    let records: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    // About 2 s at 20 Hz; the load average is a real, non-negative number in every sample.
    assert!(records.len() >= 20, "{} samples", records.len());
    for rec in &records {
        let load: f64 = rec[col].parse().unwrap();
        assert!(load >= 0.0);
    }
    // With PSI, the stall shares are percentages.
    if let Some(c) = headers.iter().position(|h| h == "cpu_some_pct") {
        for rec in &records {
            let v: f64 = rec[c].parse().unwrap();
            assert!((0.0..=100.0).contains(&v), "{v}");
        }
    }
}

#[test]
fn a_monitor_plugin_is_polled_at_its_frequency_in_its_own_process() {
    let scenes = crate::support::scene_dir(&[], &[("sleep1s@render.svg", SQUARE)]);
    let out = tempfile::tempdir().unwrap();
    let o = run_monitored(scenes.path(), out.path(), &["faulty=50hz"], &[]);
    ok(&o);
    let dir = only_run_dir(out.path());
    let mut r = csv::Reader::from_path(dir.join("monitors/faulty.csv")).unwrap();
    let polls: Vec<f64> = r
        .records()
        .map(|rec| rec.unwrap()[5].parse().unwrap())
        .collect();
    // A ~2 s job at 50 Hz, counted by the plugin itself: the count rises by one per poll
    // (the first poll of a job is a discarded baseline).
    assert!(polls.len() >= 80, "{} samples", polls.len());
    assert!(polls.windows(2).all(|w| w[1] == w[0] + 1.0), "{polls:?}");
    let rows = rows(&dir);
    assert_eq!(rows[0]["status"], "ok");
    assert!(rows[0]["monitor"].get("failures").is_none());
}

#[test]
fn a_monitor_plugin_that_crashes_or_hangs_costs_its_samples_and_nothing_else() {
    for (fault, cause) in [
        ("segfault@5", "its worker died (crashed: SIGSEGV)"),
        // Poll 1 is the baseline taken before the job starts.
        ("segfault@1", "its worker died (crashed: SIGSEGV)"),
        ("hang@5", "did not answer within 1000 ms"),
        ("error@5", "poll failed: deliberate error in poll"),
        ("panic@5", "poll failed: "),
    ] {
        let scenes = crate::support::scene_dir(
            &[],
            // The second job lasts past a heartbeat period, so each job has its samples.
            &[
                ("sleep1s@render.svg", SQUARE),
                ("sleep100ms@render.svg", SQUARE),
            ],
        );
        let out = tempfile::tempdir().unwrap();
        let o = run_monitored(
            scenes.path(),
            out.path(),
            &["faulty=50hz", "heartbeat=50hz"],
            &[("VGPU_FAULTY_MONITOR", fault)],
        );
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{fault}: {stderr}");
        let lines: Vec<&str> = stderr
            .lines()
            .filter(|l| {
                l.contains("monitor `faulty` (")
                    && l.contains("libvgpu_fixture_faulty.so) stopped: ")
            })
            .collect();
        assert_eq!(lines.len(), 1, "{fault}: one line: {stderr}");
        assert!(lines[0].contains(cause), "{fault}: {}", lines[0]);
        let dir = only_run_dir(out.path());
        let rows = rows(&dir);
        // Both jobs ran; the row of the job it stopped in records why.
        assert_eq!(rows.len(), 2, "{fault}");
        assert!(
            rows.iter().all(|r| r["status"] == "ok"),
            "{fault}: {rows:?}"
        );
        let failures: Vec<&serde_json::Value> = rows
            .iter()
            .filter_map(|r| r["monitor"].get("failures"))
            .collect();
        assert_eq!(failures.len(), 1, "{fault}");
        assert!(failures[0][0].as_str().unwrap().contains(cause));
        // The other monitor kept sampling in both jobs.
        let mut r = csv::Reader::from_path(dir.join("monitors/heartbeat.csv")).unwrap();
        let jobs: std::collections::BTreeSet<String> =
            r.records().map(|rec| rec.unwrap()[0].to_string()).collect();
        assert_eq!(jobs.len(), 2, "{fault}");
    }
}

#[test]
fn gpu_monitor_without_nvml_says_so_in_one_line() {
    let scenes = crate::support::scene_dir(&[], &[("plain.svg", SQUARE)]);
    let out = tempfile::tempdir().unwrap();
    let o = run_monitored(scenes.path(), out.path(), &["gpu=10hz", "mem=10hz"], &[]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    let has_nvml = std::path::Path::new("/proc/driver/nvidia").exists();
    if has_nvml {
        eprintln!("an NVIDIA driver is present: the gpu monitor's samples are checked instead");
        let dir = only_run_dir(out.path());
        assert!(dir.join("monitors/gpu.csv").exists());
    } else {
        let lines: Vec<&str> = stderr
            .lines()
            .filter(|l| l.contains("GPU monitor"))
            .collect();
        assert_eq!(
            lines,
            ["host: no NVIDIA GPU monitor: libnvidia-ml not found"]
        );
    }
}

#[test]
fn gpu_monitor_reads_utilisation_memory_clocks_and_power_through_nvml() {
    // A stand-in libnvidia-ml.so.1 with fixed readings, found through LD_LIBRARY_PATH the way
    // the driver's is found on the loader path.
    let nvml =
        crate::support::c_library("tests/fixtures/fake-nvml/nvml.c", "libnvidia-ml.so.1", &[]);
    let scenes = crate::support::scene_dir(&[], &[("sleep1s@render.svg", SQUARE)]);
    for devices in ["1", "2"] {
        let out = tempfile::tempdir().unwrap();
        let o = run_monitored(
            scenes.path(),
            out.path(),
            &["gpu=20hz"],
            &[
                ("LD_LIBRARY_PATH", nvml.parent().unwrap().to_str().unwrap()),
                ("FAKE_NVML_DEVICES", devices),
            ],
        );
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{stderr}");
        assert!(!stderr.contains("GPU monitor"), "{stderr}");
        let dir = only_run_dir(out.path());
        let mut r = csv::Reader::from_path(dir.join("monitors/gpu.csv")).unwrap();
        let headers = r.headers().unwrap().clone();
        let records: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
        assert!(records.len() >= 20, "{} samples", records.len());
        let value = |name: &str| -> f64 {
            let c = headers
                .iter()
                .position(|h| h == name)
                .unwrap_or_else(|| panic!("no column {name} in {headers:?}"));
            records[0][c].parse().unwrap()
        };
        let p = if devices == "1" { "" } else { "gpu1_" };
        // Units converted: milliwatts to watts, bytes kept.
        assert_eq!(value(&format!("{p}power_w")), 123.456);
        assert_eq!(value(&format!("{p}mem_used_bytes")), 1073741824.0);
        assert_eq!(value(&format!("{p}sm_clock_mhz")), 1410.0);
        assert_eq!(value(&format!("{p}mem_clock_mhz")), 1593.0);
        assert_eq!(value(&format!("{p}temp_c")), 55.0);
        let rows = rows(&dir);
        let m = &rows[0]["monitor"];
        // The busiest device: 37% on one, 38% on the second of two.
        let util = if devices == "1" { 37.0 } else { 38.0 };
        assert_eq!(m["gpu_util_mean_pct"].as_f64().unwrap(), util);
        assert_eq!(m["gpu_mem_peak_bytes"].as_u64().unwrap(), 1 << 30);
        let stdout = String::from_utf8_lossy(&o.stdout);
        assert!(
            stdout.contains(&format!("mean GPU use {util:.1}%")),
            "{stdout}"
        );
    }
}
