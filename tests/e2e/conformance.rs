//! Conformance as a CI gate: baselines, exit codes, failing-test lists, diffs, filters and the
//! report.

use std::path::Path;
use std::process::Command;

use crate::support::{ensure_plugins, host_bin, plugin_file, root};

/// A two-test corpus in the resvg suite's layout: `structure/empty.svg` draws nothing and
/// `shapes/square.svg` a teal square, each with its exact reference image.
fn tiny_corpus(dir: &Path) {
    let write = |name: &str, svg: &str, square: bool| {
        let svg_path = dir.join("tests").join(name);
        std::fs::create_dir_all(svg_path.parent().unwrap()).unwrap();
        std::fs::write(&svg_path, svg).unwrap();
        let mut px = vec![0u8; 20 * 20 * 4];
        if square {
            for y in 0..10 {
                for x in 0..10 {
                    px[(y * 20 + x) * 4..(y * 20 + x) * 4 + 4].copy_from_slice(&[0, 128, 128, 255]);
                }
            }
        }
        vgpu_host::imagefile::write(&svg_path.with_extension("png"), 20, 20, &px).unwrap();
    };
    write(
        "structure/empty.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="20"/>"#,
        false,
    );
    write("shapes/square.svg", crate::support::SQUARE, true);
    std::fs::create_dir_all(dir.join("fonts")).unwrap();
}

/// Runs the CI script `tests/scripts/conformance-gate.sh` for `plugin`.
fn gate(
    corpus: &Path,
    baseline: &Path,
    out: &Path,
    plugin: &str,
    env: &[(&str, &str)],
) -> std::process::Output {
    ensure_plugins();
    Command::new("sh")
        .arg(root().join("tests/scripts/conformance-gate.sh"))
        .args([
            host_bin().as_os_str(),
            corpus.as_os_str(),
            baseline.as_os_str(),
        ])
        .arg(out)
        .arg(plugin)
        .arg("--no-direct")
        .current_dir(root())
        .env("VGPU_NO_HOST_COST", "1")
        .env_remove("VGPU_PLUGIN_PATH")
        .envs(env.iter().copied())
        .output()
        .unwrap()
}

#[test]
fn a_baseline_gates_the_build_and_names_the_test_that_regressed() {
    let dir = tempfile::tempdir().unwrap();
    let corpus = dir.path().join("suite");
    tiny_corpus(&corpus);
    let baseline = dir.path().join("ci/resvg-baseline.csv");
    let out = dir.path().join("results");
    let text = |o: &std::process::Output| {
        format!(
            "{}{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        )
    };

    // First CI run: no baseline yet, so it is written.
    let first = gate(&corpus, &baseline, &out, "resvg", &[]);
    assert_eq!(first.status.code(), Some(0), "{}", text(&first));
    let saved = std::fs::read_to_string(&baseline).unwrap();
    assert_eq!(
        saved,
        "plugin,test,verdict\nresvg,shapes/square.svg,strict\nresvg,structure/empty.svg,strict\n"
    );

    // The same renderer again: nothing regressed.
    let again = gate(&corpus, &baseline, &out, "resvg", &[]);
    assert_eq!(again.status.code(), Some(0), "{}", text(&again));
    assert!(text(&again).contains("0 regressions"), "{}", text(&again));

    // A renderer that fails one more test (the faulty fixture draws nothing, so the empty
    // test still passes), under the baseline's name: exit 3, naming that test alone.
    let faulty = plugin_file("vgpu_fixture_faulty");
    let worse = gate(
        &corpus,
        &baseline,
        &out,
        faulty.to_str().unwrap(),
        &[("VGPU_FAULTY_NAME", "resvg")],
    );
    let t = text(&worse);
    assert_eq!(worse.status.code(), Some(3), "{t}");
    assert!(
        t.contains("REGRESSION resvg shapes/square.svg: strict -> failed"),
        "{t}"
    );
    assert!(!t.contains("REGRESSION resvg structure/empty.svg"), "{t}");
    assert!(t.contains("1 regressions"), "{t}");
    // The failure is listed, and its reference | diff | output strip written and reported.
    assert!(t.contains("failing tests, worst first (1 of 1)"), "{t}");
    let runs = crate::support::run_dirs(&out);
    let last = runs.last().unwrap();
    let gate_csv = std::fs::read_to_string(last.join("gate.csv")).unwrap();
    assert_eq!(
        gate_csv,
        "plugin,test,change,baseline_verdict,verdict\nresvg,shapes/square.svg,regression,strict,failed\n"
    );
    let diff = crate::support::read_png(&last.join("images/resvg/shapes__square.diff.png"));
    assert_eq!(
        (diff.width, diff.height),
        (80, 20),
        "reference | mask | heat | output"
    );
    let html = std::fs::read_to_string(last.join("report.html")).unwrap();
    assert!(html.contains("vgpu-bench conformance"), "{html}");
    assert!(html.contains("REGRESSION resvg shapes/square.svg"));
    assert!(html.contains("<svg"), "the per-category chart is inline");
    assert!(
        html.contains("data:image/png;base64,"),
        "the failure's diff is embedded"
    );
}

#[test]
fn a_baseline_that_is_not_one_is_refused_before_anything_runs() {
    let dir = tempfile::tempdir().unwrap();
    let corpus = dir.path().join("suite");
    tiny_corpus(&corpus);
    let bogus = dir.path().join("baseline.csv");
    std::fs::write(&bogus, "plugin,scene\nx,y\n").unwrap();
    let out = dir.path().join("results");
    let run = crate::support::host(
        &[
            "conformance",
            "--plugin",
            "resvg",
            "--corpus",
            corpus.to_str().unwrap(),
            "--baseline",
            bogus.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(run.code(), Some(1), "{}", run.stderr());
    assert!(
        run.stderr().contains("not a conformance baseline"),
        "{}",
        run.stderr()
    );
    assert!(
        !out.exists(),
        "no run folder for a command that could not start"
    );
}

#[test]
fn filters_are_path_prefixes_and_globs() {
    // `text/` used to match `painting/context/...text...` too.
    let run = crate::support::conformance("resvg", &["--filter", "text/", "--no-direct"]);
    assert!(!run.recs.is_empty());
    // Nothing is timed: the machine's speed is not probed around the jobs.
    let rows = crate::support::rows(&run.dir);
    assert!(
        rows.iter()
            .all(|r| r["interference"]["compute_ns"].is_null()),
        "{:?}",
        rows.first().map(|r| &r["interference"])
    );
    assert!(
        run.recs.iter().all(|r| r[1].starts_with("text/")),
        "{:?}",
        run.recs
            .iter()
            .map(|r| r[1].to_string())
            .collect::<Vec<_>>()
    );
    let run = crate::support::conformance(
        "resvg",
        &[
            "--filter",
            "shapes/*/simple-case.svg",
            "--filter",
            "structure/style/important",
            "--no-direct",
        ],
    );
    let mut names: Vec<String> = run.recs.iter().map(|r| r[1].to_string()).collect();
    names.sort();
    assert!(
        names.contains(&"structure/style/important.svg".to_string()),
        "{names:?}"
    );
    assert!(
        names.contains(&"shapes/rect/simple-case.svg".to_string()),
        "{names:?}"
    );
    assert!(
        names.iter().all(|n| n == "structure/style/important.svg"
            || (n.starts_with("shapes/") && n.ends_with("/simple-case.svg"))),
        "{names:?}"
    );
}
