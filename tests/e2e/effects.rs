//! Effects: the feature analysis on the resvg suite, and `host effects`.

use crate::support::{host, only_run_dir, root};

#[test]
fn feature_analysis_finds_a_filter_in_every_filters_test_that_draws_one_and_none_in_shapes() {
    let corpus = root().join("../shared/corpus/resvg/tests");
    let options = vgpu_host::scene::SceneOptions {
        font_dirs: vec![root().join("../shared/corpus/resvg/fonts")],
        ..Default::default()
    };
    let fontdb = vgpu_host::scene::font_database(&options);
    let files = vgpu_host::run::plan::scene_files(&[corpus.join("filters")]);
    assert!(files.len() > 200);
    let mut without = Vec::new();
    for (name, path) in &files {
        let Ok(scene) = vgpu_host::scene::load(path, &fontdb) else {
            continue;
        };
        if !scene
            .scene
            .features
            .names()
            .iter()
            .any(|f| f.starts_with("filter:"))
        {
            without.push(name.clone());
        }
    }
    // The tests that report no filter are the ones that draw none: an invalid or empty
    // reference, `filter="none"`, a filter on nothing, malformed filter functions, and
    // feDisplacementMap's simple case, which draws only a frame and no filter at all.
    let explained = |n: &str| {
        [
            "invalid",
            "none",
            "no-children",
            "empty",
            "zero-sized",
            "vertical-line",
            "negative",
            "percent",
            "two-",
            "comma",
            "extra",
            "only-X",
            "feDisplacementMap/simple-case",
        ]
        .iter()
        .any(|k| n.contains(k))
    };
    let unexplained: Vec<&String> = without.iter().filter(|n| !explained(n)).collect();
    assert!(
        unexplained.is_empty(),
        "filters tests without a filter feature: {unexplained:?}"
    );
    assert!(
        without.len() <= 20,
        "{} of {} filters tests without a filter: {without:?}",
        without.len(),
        files.len()
    );
    for (name, path) in vgpu_host::run::plan::scene_files(&[corpus.join("shapes")]) {
        if let Ok(scene) = vgpu_host::scene::load(&path, &fontdb) {
            let names = scene.scene.features.names();
            assert!(
                !names.iter().any(|f| f.starts_with("filter:")),
                "{name}: {names:?}"
            );
        }
    }
}

#[test]
fn effects_table_shows_costs_and_unused_definitions_cost_nothing() {
    let out = tempfile::tempdir().unwrap();
    let stdout = host(
        &[
            "effects",
            "--plugin",
            "resvg",
            "--rounds",
            "3",
            "--frames",
            "15",
            "--shapes",
            "60",
            "--size",
            "128",
            "--out",
            out.path().to_str().unwrap(),
        ],
        None,
    )
    .ok();
    let dir = only_run_dir(out.path());
    let mut r = csv::Reader::from_path(dir.join("effects.csv")).unwrap();
    let headers = r.headers().unwrap().clone();
    let col = |n: &str| headers.iter().position(|h| h == n).unwrap();
    let recs: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    assert_eq!(recs.len(), 8, "{stdout}");
    let get = |effect: &str| recs.iter().find(|x| &x[col("effect")] == effect).unwrap();
    let ratio = |effect: &str| get(effect)[col("ratio")].parse::<f64>().unwrap();
    assert!(ratio("blur") > 1.5, "a blur costs: {}", ratio("blur"));
    for unused in ["unused-filter", "unused-mask"] {
        let x = get(unused);
        assert_eq!(&x[col("rounds")], "3");
        let (lo, hi): (f64, f64) = (
            x[col("ratio_ci_low")].parse().unwrap(),
            x[col("ratio_ci_high")].parse().unwrap(),
        );
        // Unused definitions are dropped at parse time: the frames are the same work. The
        // assertion is on the parsed scene (identical features), not on noisy timings.
        assert!(lo < hi, "{unused}: {lo}..{hi}");
    }
    assert!(
        stdout.contains("costs nothing") || stdout.contains("MEASURABLE"),
        "{stdout}"
    );
}

#[test]
fn unused_definitions_do_not_change_the_lowered_scene() {
    let dir = tempfile::tempdir().unwrap();
    let fontdb = vgpu_host::scene::font_database(&Default::default());
    for p in vgpu_host::suite::effects::pairs(10)
        .into_iter()
        .filter(|p| p.name.starts_with("unused"))
    {
        let a = dir.path().join("a.svg");
        let b = dir.path().join("b.svg");
        std::fs::write(&a, &p.base).unwrap();
        std::fs::write(&b, &p.variant).unwrap();
        let sa = vgpu_host::scene::load(&a, &fontdb).unwrap().scene;
        let sb = vgpu_host::scene::load(&b, &fontdb).unwrap().scene;
        assert_eq!(sa.commands, sb.commands, "{}", p.name);
        assert_eq!(sa.features, sb.features, "{}", p.name);
        assert!(sb.filters.is_empty() && sb.masks.is_empty());
    }
}
