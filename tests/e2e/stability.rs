//! Numerical stability: the hard cases, the area check and the metamorphic checks.

use crate::support::{host, only_run_dir, root};

#[test]
fn every_hard_case_parses_and_says_what_it_exercises() {
    let files = vgpu_host::run::plan::scene_files(&[root().join("assets/hard")]);
    assert!(files.len() >= 40, "{} hard cases", files.len());
    let fontdb = vgpu_host::scene::font_database(&Default::default());
    for (name, path) in files {
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            text.contains("<!-- exercises:") && text.contains("<!-- correct:"),
            "{name} lacks its comment"
        );
        vgpu_host::scene::load(&path, &fontdb).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

#[test]
fn stability_survives_every_case_and_reports_where_renderers_break() {
    let out = tempfile::tempdir().unwrap();
    let run = host(
        &[
            "stability",
            "--plugin",
            "resvg",
            "--plugin",
            "lyon",
            "--out",
            out.path().to_str().unwrap(),
        ],
        None,
    );
    let stdout = run.ok();
    let dir = only_run_dir(out.path());
    let mut r = csv::Reader::from_path(dir.join("stability.csv")).unwrap();
    let recs: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    let cases = vgpu_host::run::plan::scene_files(&[root().join("assets/hard")]).len();
    for plugin in ["resvg", "lyon"] {
        let n = recs
            .iter()
            .filter(|x| &x[0] == plugin && !x[2].starts_with("metamorphic"))
            .count();
        assert_eq!(n, cases, "{plugin}: one verdict per case");
    }
    // lyon conserves area on every fill of every case (exact area in f64, tolerance bound).
    for x in recs.iter().filter(|x| &x[0] == "lyon") {
        assert_eq!(&x[4], "stable", "{:?}", x);
    }
    // The translation check passes at small offsets for resvg.
    let line = stdout
        .lines()
        .find(|l| l.starts_with("resvg: translate:"))
        .unwrap_or_else(|| panic!("{stdout}"));
    assert!(line.contains("holds up to d = 1e"), "{line}");
    let ok_small = recs
        .iter()
        .find(|x| &x[0] == "resvg" && &x[2] == "metamorphic d = 1e1")
        .unwrap();
    assert_eq!(&ok_small[4], "same");
    assert!(
        stdout.contains("resvg: scale up:") && stdout.contains("resvg: scale down:"),
        "{stdout}"
    );
    // The breakdown is plotted too: a translate and a scale series per renderer, the
    // threshold, and the plot is in the report.
    let svg = std::fs::read_to_string(dir.join("plots/metamorphic.svg")).unwrap();
    for label in ["resvg translate", "resvg scale", "threshold 1%"] {
        assert!(svg.contains(label), "{label} not in the metamorphic plot");
    }
    assert!(!svg.contains("lyon translate"), "lyon renders nothing");
    for plot in ["metamorphic.svg", "stability.svg"] {
        let text = std::fs::read_to_string(dir.join("plots").join(plot)).unwrap();
        let clash = crate::report::overlapping(&crate::report::text_boxes(&text));
        assert!(clash.is_none(), "{plot}: labels overlap: {clash:?}");
    }
    let page = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(page.contains("metamorphic breakdown: error of each"));
}

/// A logo with curves scaled by 260 in its coordinates (lyon's own kind of test) once took the
/// area check minutes; now its areas are exact and the case is one ordinary row.
#[test]
fn a_logo_scaled_by_260_gets_exact_areas() {
    let out = tempfile::tempdir().unwrap();
    let logo = root().join("assets/hard/logo-scaled-x260.svg");
    host(
        &[
            "stability",
            "--plugin",
            "lyon",
            "--assets",
            logo.to_str().unwrap(),
            "--out",
            out.path().to_str().unwrap(),
        ],
        None,
    )
    .ok();
    let dir = only_run_dir(out.path());
    let rows = crate::support::rows(&dir);
    let row = rows
        .iter()
        .find(|r| r["scene"] == "logo-scaled-x260.svg" && r["area"].is_object())
        .expect("an area-checked row for the logo");
    assert!(row["analysis"].is_null(), "{row}");
    let area = &row["area"];
    assert_eq!(area["fills"], 2);
    assert_eq!(area["violations"], 0, "{area}");
    // The gear with its hole dominates: tens of millions of square units.
    let exact = area["worst_exact"].as_f64().unwrap();
    assert!(exact > 1e6, "{area}");
}
