//! Tessellation: the lyon and libtess2 plugins, the generator, the suites and their files.

use crate::support::{host, only_run_dir, root, rows};

const UNIT_SQUARE: &str = r#"<svg xmlns="http://www.w3.org/2000/svg" width="1" height="1"><path d="M0 0 H1 V1 H0 Z"/></svg>"#;

#[test]
fn unit_square_is_two_triangles_for_both_tessellators() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("square.svg"), UNIT_SQUARE).unwrap();
    let out = tempfile::tempdir().unwrap();
    host(
        &[
            "run",
            "--plugin",
            "lyon",
            "--plugin",
            "libtess2",
            "--suite",
            "tessellate",
            "--assets",
            dir.path().to_str().unwrap(),
            "--tess-samples",
            "3",
            "--out",
            out.path().to_str().unwrap(),
        ],
        None,
    )
    .ok();
    let rows = rows(&only_run_dir(out.path()));
    assert_eq!(rows.len(), 2);
    for r in &rows {
        assert_eq!(r["status"], "ok", "{r}");
        assert_eq!(r["triangles"], 2, "{}: {r}", r["plugin"]);
        assert_eq!(r["vertices"], 4, "{}", r["plugin"]);
    }
}

#[test]
fn tolerance_sweep_error_stays_within_tolerance() {
    let out = tempfile::tempdir().unwrap();
    let stdout = host(
        &[
            "run",
            "--plugin",
            "lyon",
            "--plugin",
            "libtess2",
            "--suite",
            "tolerance",
            "--tess-samples",
            "3",
            "--out",
            out.path().to_str().unwrap(),
        ],
        None,
    )
    .ok();
    assert!(stdout.contains("tolerance sweep"), "{stdout}");
    let rows = rows(&only_run_dir(out.path()));
    assert_eq!(
        rows.len(),
        2 * 3 * 7,
        "2 tessellators x 3 curve kinds x 7 tolerances"
    );
    // lyon's contract: the flattening is within the tolerance. The vertices are f32, so the
    // measurement allows 4 ulps of the largest coordinate (512 px canvas): 2.4e-4 px.
    let f32_allowance = 4.0 * 512.0 * f32::EPSILON as f64;
    let mut by_tolerance: std::collections::BTreeMap<String, Vec<f64>> = Default::default();
    for r in &rows {
        assert_eq!(r["status"], "ok", "{r}");
        let tol: f64 = r["knobs"]["tolerance"].as_str().unwrap().parse().unwrap();
        let err = r["outline_error_svg_units"]
            .as_f64()
            .unwrap_or_else(|| panic!("no error measured: {r}"));
        assert!(
            err <= tol + f32_allowance,
            "{} {} at tolerance {tol}: error {err}",
            r["plugin"],
            r["primitive"]
        );
        assert!(err > 0.0);
        by_tolerance
            .entry(format!("{}/{}", r["plugin"], r["primitive"]))
            .or_default()
            .push(r["triangles"].as_f64().unwrap());
    }
    // Finer tolerance never gives fewer triangles.
    for (key, tris) in by_tolerance {
        assert!(tris.windows(2).all(|w| w[0] <= w[1]), "{key}: {tris:?}");
    }
}

#[test]
fn full_tessellation_run_writes_every_file_and_prints_fits() {
    let out = tempfile::tempdir().unwrap();
    let stdout = host(
        &[
            "run",
            "--plugin",
            "lyon",
            "--plugin",
            "libtess2",
            "--scaling-max",
            "200",
            "--tess-samples",
            "3",
            "--out",
            out.path().to_str().unwrap(),
        ],
        None,
    )
    .ok();
    assert!(stdout.contains("slope us/prim"), "{stdout}");
    assert!(
        stdout.contains("0.440 us, -0.1022 ms, r2 0.993"),
        "thesis figures beside the fits: {stdout}"
    );
    let dir = only_run_dir(out.path());
    let read = |name: &str| -> Vec<csv::StringRecord> {
        let mut r =
            csv::Reader::from_path(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        r.records().map(Result::unwrap).collect()
    };
    let assets = std::fs::read_dir(root().join("assets"))
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "svg")
        })
        .count();
    assert_eq!(read("tessellation.csv").len(), 2 * assets);
    // 1, 2, 5, 10, 20, 50, 100, 200 for each of 6 kinds and 2 tessellators, and the thesis'
    // grid of triangles, quadratics and cubics, which draws floor(sqrt n)^2: 1, 4, 9, 16,
    // 49, 100, 196 (1 and 2 both draw one).
    let scaling = read("scaling.csv");
    assert_eq!(scaling.len(), 2 * (6 * 8 + 3 * 7));
    let thesis: Vec<_> = scaling
        .iter()
        .filter(|r| r[2].starts_with("thesis-"))
        .collect();
    assert_eq!(thesis.len(), 2 * 3 * 7);
    assert!(thesis
        .iter()
        .any(|r| &r[2] == "thesis-quad" && &r[3] == "196"));
    let line_rows: Vec<_> = scaling
        .iter()
        .filter(|r| &r[1] == "libtess2" && &r[2] == "line")
        .collect();
    assert!(
        line_rows
            .iter()
            .all(|r| r[4].starts_with("unsupported: needs stroke")),
        "libtess2 cannot stroke lines"
    );
    let fits = read("fits.csv");
    assert!(fits
        .iter()
        .any(|f| &f[0] == "lyon" && &f[1] == "cubic" && &f[2] == "low" && &f[3] == "primitives"));
    assert!(fits.iter().any(|f| &f[0] == "lyon" && &f[3] == "triangles"));
    for f in &fits {
        let r2: f64 = f[9].parse().unwrap();
        assert!(r2.is_finite() && r2 <= 1.0 + 1e-9, "{f:?}");
        let slope: f64 = f[5].parse().unwrap();
        assert!(slope > 0.0, "more primitives cost more time: {f:?}");
    }
    assert_eq!(read("tolerance.csv").len(), 2 * 3 * 7);
    let profile = read("profile.csv");
    let city = profile.iter().find(|p| &p[0] == "city-map.svg").unwrap();
    assert!(
        city[1].parse::<usize>().unwrap() > 3000,
        "city map paths: {city:?}"
    );
    let generated = profile
        .iter()
        .find(|p| &p[0] == "scaling/cubic-200.svg")
        .unwrap();
    assert_eq!(
        (&generated[1], &generated[6]),
        ("200", "400"),
        "200 paths of 2 cubics each: {generated:?}"
    );
}

#[test]
fn generate_writes_deterministic_files() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a");
    let b = dir.path().join("b");
    for d in [&a, &b] {
        host(
            &[
                "generate",
                "--kind",
                "bezigon",
                "--count",
                "10,100",
                "--seed",
                "3",
                "--out",
                d.to_str().unwrap(),
            ],
            None,
        )
        .ok();
    }
    for name in ["bezigon-10.svg", "bezigon-100.svg"] {
        let x = std::fs::read(a.join(name)).unwrap();
        assert_eq!(x, std::fs::read(b.join(name)).unwrap());
    }
    let text = std::fs::read_to_string(a.join("bezigon-100.svg")).unwrap();
    assert_eq!(text.matches("<path ").count(), 100);
    let scenes = host(&["scenes", "--assets", a.to_str().unwrap()], None).ok();
    assert!(
        scenes.contains("bezigon-100.svg") && scenes.contains(" ok "),
        "{scenes}"
    );
}

#[test]
fn a_scaling_series_stops_climbing_past_the_call_cap() {
    let out = tempfile::tempdir().unwrap();
    let run = host(
        &[
            "run",
            "--plugin",
            "lyon",
            "--suite",
            "scaling",
            "--scaling-layout",
            "random",
            "--scaling-max",
            "20",
            "--scaling-call-ms",
            "0.000001",
            "--tess-samples",
            "3",
            "--out",
            out.path().to_str().unwrap(),
        ],
        None,
    );
    run.ok();
    let rows = rows(&only_run_dir(out.path()));
    // 1, 2, 5, 10, 20 of 6 kinds: each series runs its first count (whose call is over the
    // cap) and skips the rest, saying where and why.
    assert_eq!(rows.len(), 6 * 5);
    for r in &rows {
        let n = r["primitives"].as_u64().unwrap();
        let status = r["status"].as_str().unwrap();
        if n == 1 {
            assert_eq!(status, "ok", "{r}");
        } else {
            assert_eq!(r["status_kind"], "skipped", "{r}");
            assert!(
                status.contains("stopped at 1 primitives") && status.contains("--scaling-call-ms"),
                "{status}"
            );
        }
    }
    let stderr = run.stderr();
    assert_eq!(
        stderr.matches("stopped climbing at 1 primitives").count(),
        6,
        "one line per series: {stderr}"
    );
    assert!(
        run.stdout().contains("lyon: 6 ok, 24 skipped"),
        "{}",
        run.stdout()
    );
}
