//! Fit for scripts and CI: JSON documents of a documented shape, named runs with a `latest`
//! link, usage errors (exit 2) before anything is created.

use std::path::Path;

use serde_json::Value;

use crate::support::{host, root, run_dirs, scene_dir};

/// The shape of a JSON document: every value replaced by its type, arrays by the merged
/// shape of their elements (`[]` when empty), objects' keys sorted.
fn shape(v: &Value) -> Value {
    match v {
        Value::Null => "null".into(),
        Value::Bool(_) => "bool".into(),
        Value::Number(_) => "number".into(),
        Value::String(_) => "string".into(),
        Value::Array(a) => match a.iter().map(shape).reduce(|x, y| merge(&x, &y)) {
            Some(m) => Value::Array(vec![m]),
            None => "[]".into(),
        },
        Value::Object(o) => Value::Object(o.iter().map(|(k, v)| (k.clone(), shape(v))).collect()),
    }
}

fn merge(a: &Value, b: &Value) -> Value {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let mut out = x.clone();
            for (k, v) in y {
                let m = match x.get(k) {
                    Some(u) => merge(u, v),
                    None => v.clone(),
                };
                out.insert(k.clone(), m);
            }
            Value::Object(out)
        }
        (Value::Array(x), Value::Array(y)) => Value::Array(vec![merge(&x[0], &y[0])]),
        (Value::String(s), _) if s == "[]" => b.clone(),
        (_, Value::String(s)) if s == "[]" => a.clone(),
        _ if a == b => a.clone(),
        (Value::String(x), Value::String(y)) => {
            let mut parts: Vec<&str> = x.split('|').chain(y.split('|')).collect();
            parts.sort();
            parts.dedup();
            parts.join("|").into()
        }
        _ => panic!("cannot merge {a} and {b}"),
    }
}

fn json_of(args: &[&str], plugin_path: Option<&Path>) -> Value {
    let out = host(args, plugin_path).ok();
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("not JSON ({e}): {out}"))
}

/// One quick resvg run on `scenes` into `out`, named `name`.
fn quick_run(scenes: &Path, out: &Path, name: Option<&str>) -> crate::support::Run {
    let mut args = vec![
        "run",
        "--plugin",
        "resvg",
        "--suite",
        "render",
        "--frames",
        "3",
        "--dry",
        "1",
        "--assets",
        scenes.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    if let Some(n) = name {
        args.extend(["--name", n]);
    }
    host(&args, None)
}

#[test]
fn json_documents_keep_their_documented_shape() {
    // `list`: the workspace's plugins and one refused file, so no array is empty.
    let extra = tempfile::tempdir().unwrap();
    std::fs::write(extra.path().join("libnot_a_plugin.so"), b"not ELF").unwrap();
    let mut list = json_of(&["list", "--json"], Some(extra.path()));
    assert_eq!(list["schema"], "vgpu-bench/list");
    assert_eq!(list["schema_version"], 1);
    // Which system renderers are built differs between machines: checked apart.
    let not_built = list.as_object_mut().unwrap().remove("not_built").unwrap();
    for p in not_built.as_array().unwrap() {
        assert!(p["name"].is_string() && p["apt"].is_array(), "{p}");
    }
    assert!(list["refused"][0]["error"].is_string());

    let scenes = scene_dir(
        &["shapes.svg", "gradients.svg"],
        &[(
            "malformed.svg",
            b"<svg xmlns=\"http://www.w3.org/2000/svg\"><rect",
        )],
    );
    let scenes_doc = json_of(
        &[
            "scenes",
            "--json",
            "--assets",
            scenes.path().to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(scenes_doc["scenes"].as_array().unwrap().len(), 3);

    let out = tempfile::tempdir().unwrap();
    let one = scene_dir(&["shapes.svg"], &[]);
    quick_run(one.path(), out.path(), Some("old")).ok();
    quick_run(one.path(), out.path(), Some("new")).ok();
    let run = host(
        &[
            "compare",
            "--results",
            out.path().to_str().unwrap(),
            "--judge-noisy",
            "--json",
            "old",
            "new",
        ],
        None,
    );
    let compare: Value =
        serde_json::from_str(&run.stdout()).unwrap_or_else(|e| panic!("{e}: {}", run.stdout()));
    assert_eq!(compare["schema"], "vgpu-bench/compare");
    assert!(compare["timings"].as_array().unwrap().len() >= 2);

    // `check-machine`: its reasons are empty on a steady machine, so checked apart.
    let m = host(&["check-machine", "--seconds", "1", "--json"], None).stdout();
    let mut machine: Value = serde_json::from_str(&m).unwrap_or_else(|e| panic!("{e}: {m}"));
    assert_eq!(machine["schema"], "vgpu-bench/machine");
    let reasons = machine.as_object_mut().unwrap().remove("reasons").unwrap();
    assert!(
        reasons.as_array().unwrap().iter().all(Value::is_string),
        "{reasons}"
    );

    let doc = serde_json::json!({
        "list": shape(&list),
        "scenes": shape(&scenes_doc),
        "compare": shape(&compare),
        "machine": shape(&machine),
    });
    let text = serde_json::to_string_pretty(&doc).unwrap() + "\n";
    let snapshot = root().join("tests/snapshots/json-shapes.json");
    if std::env::var_os("VGPU_UPDATE_SNAPSHOTS").is_some() {
        std::fs::write(&snapshot, &text).unwrap();
    }
    let expected = std::fs::read_to_string(&snapshot).unwrap_or_default();
    assert_eq!(
        text, expected,
        "a --json document changed shape: raise report::SCHEMA_VERSION if a field was renamed or removed, update the README's Machine-readable output, and rerun with VGPU_UPDATE_SNAPSHOTS=1"
    );
}

#[test]
fn runs_have_names_a_latest_link_and_compare_takes_names() {
    let out = tempfile::tempdir().unwrap();
    let scenes = scene_dir(&["shapes.svg"], &[]);
    quick_run(scenes.path(), out.path(), Some("baseline")).ok();
    quick_run(scenes.path(), out.path(), None).ok();
    let dirs = run_dirs(out.path());
    assert_eq!(dirs.len(), 2, "{dirs:?}");
    assert!(out.path().join("baseline/run.json").is_file());
    let stamped = dirs.iter().find(|d| !d.ends_with("baseline")).unwrap();
    let latest = std::fs::read_link(out.path().join("latest")).unwrap();
    assert_eq!(
        out.path().join(latest),
        *stamped,
        "latest is the newest run"
    );
    let info: Value =
        serde_json::from_str(&std::fs::read_to_string(stamped.join("run.json")).unwrap()).unwrap();
    assert_eq!(info["schema_version"], 1);

    // By name, from the results folder.
    let r = host(
        &[
            "compare",
            "--results",
            out.path().to_str().unwrap(),
            "baseline",
            "latest",
        ],
        None,
    );
    assert!(matches!(r.code(), Some(0 | 3)), "{}", r.stderr());
    assert!(r.stdout().contains("compared "), "{}", r.stdout());
    let r = host(
        &[
            "compare",
            "--results",
            out.path().to_str().unwrap(),
            "baseline",
            "nope",
        ],
        None,
    );
    assert_eq!(r.code(), Some(1));
    assert!(r.stderr().contains("no run folder nope"), "{}", r.stderr());

    // A name is not reused, and `latest` is not a name.
    let again = quick_run(scenes.path(), out.path(), Some("baseline"));
    assert_eq!(again.code(), Some(1), "{}", again.stderr());
    assert!(again.stderr().contains("exists"), "{}", again.stderr());
    let bad = quick_run(scenes.path(), out.path(), Some("latest"));
    assert_eq!(bad.code(), Some(2), "{}", bad.stderr());
    assert_eq!(run_dirs(out.path()).len(), 2, "nothing created");
}

#[test]
fn usage_errors_exit_2_and_create_nothing() {
    let out = tempfile::tempdir().unwrap();
    let o = out.path().to_str().unwrap();
    for (args, says) in [
        (vec!["run", "--size", "0"], "0 is outside 8..=16384 pixels"),
        (vec!["run", "--frames", "0"], "must be at least 1"),
        (vec!["run", "--precision", "1.5"], "outside 0 < share < 1"),
        (vec!["run", "--timeout", "0"], "outside 1..=86400 seconds"),
        (vec!["run", "--job-budget=-1"], "greater than 0"),
        (vec!["stability", "--size", "99999"], "outside 8..=16384"),
        (vec!["effects", "--rounds", "0"], "must be at least 1"),
        (
            vec!["generate", "--kind", "cubic", "--count", "0", "--out", o],
            "must be at least 1",
        ),
        (vec!["run", "--plugin", "nope"], "plugin `nope` not found"),
        (
            vec![
                "run", "--plugin", "resvg", "--plugin", "lyon", "--knob", "bogus=1",
            ],
            "no selected plugin has a knob `bogus` (knobs: resvg: anti_alias; lyon: tolerance",
        ),
    ] {
        let mut a = args.clone();
        if a[0] != "generate" {
            a.extend(["--out", o]);
        }
        let r = host(&a, None);
        assert_eq!(r.code(), Some(2), "{a:?}: {}", r.stderr());
        assert!(r.stderr().contains(says), "{a:?}: {}", r.stderr());
    }
    assert_eq!(
        std::fs::read_dir(out.path()).unwrap().count(),
        0,
        "a command refused for its arguments creates nothing"
    );
}

#[test]
fn piped_tables_are_ascii_and_piped_runs_log_one_line_per_job() {
    let out = host(&["scenes", "--features"], None).ok();
    assert!(out.starts_with("+-"), "{out}");
    assert!(
        !out.contains(['│', '┆', '═', '┌']),
        "box drawing in a pipe: {out}"
    );
    let results = tempfile::tempdir().unwrap();
    let scenes = scene_dir(&["shapes.svg", "strokes.svg"], &[]);
    let log = quick_run(scenes.path(), results.path(), None).ok();
    let lines: Vec<&str> = log.lines().filter(|l| l.starts_with('[')).collect();
    assert_eq!(lines.len(), 2, "{log}");
    assert!(
        lines[0].starts_with("[1/2] resvg shapes.svg render: ok, wet median ")
            && lines[0].ends_with(" ms"),
        "{log}"
    );
    let quiet = host(
        &[
            "-q",
            "run",
            "--plugin",
            "resvg",
            "--suite",
            "render",
            "--frames",
            "3",
            "--assets",
            scenes.path().to_str().unwrap(),
            "--out",
            results.path().to_str().unwrap(),
        ],
        None,
    );
    assert!(
        !quiet.ok().lines().any(|l| l.starts_with('[')),
        "-q: no job lines"
    );
    assert!(
        !quiet.stderr().contains("host: sandbox"),
        "{}",
        quiet.stderr()
    );
}

#[test]
fn render_writes_one_frame_and_with_diff_the_reference_and_the_error() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("out/shapes.png");
    let scene = root().join("assets/shapes.svg");
    let out = host(
        &[
            "render",
            scene.to_str().unwrap(),
            "-o",
            png.to_str().unwrap(),
            "--size",
            "200",
        ],
        None,
    )
    .ok();
    assert!(out.contains("by resvg"), "{out}");
    let img = crate::support::read_png(&png);
    assert_eq!(img.width.max(img.height), 200);
    assert!(img.data.chunks(4).any(|p| p[3] > 0), "something is drawn");

    let out = host(
        &[
            "render",
            scene.to_str().unwrap(),
            "-o",
            png.to_str().unwrap(),
            "--plugin",
            "vello-cpu",
            "--size",
            "200",
            "--diff",
        ],
        None,
    )
    .ok();
    assert!(out.contains("by vello-cpu"), "{out}");
    assert!(
        out.contains("against resvg at 4x supersampling: mean error "),
        "{out}"
    );
    let strip = crate::support::read_png(&dir.path().join("out/shapes.diff.png"));
    assert_eq!(
        strip.width,
        img.width * 4,
        "reference | mask | heat | output"
    );
    let reference = crate::support::read_png(&dir.path().join("out/shapes.reference.png"));
    assert_eq!((reference.width, reference.height), (img.width, img.height));

    let r = host(
        &["render", "/no/such.svg", "-o", png.to_str().unwrap()],
        None,
    );
    assert_eq!(r.code(), Some(2), "{}", r.stderr());
    let r = host(
        &[
            "render",
            scene.to_str().unwrap(),
            "-o",
            png.to_str().unwrap(),
            "--plugin",
            "nope",
        ],
        None,
    );
    assert_eq!(r.code(), Some(2), "{}", r.stderr());
}

/// The README's list of results files: file name to its documented columns (`knob_<name>`
/// where knob columns follow).
fn documented_columns() -> std::collections::BTreeMap<String, Vec<String>> {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let mut out = std::collections::BTreeMap::new();
    for line in readme.lines() {
        let Some(rest) = line.strip_prefix("- `") else {
            continue;
        };
        let Some((file, cols)) = rest.split_once('`') else {
            continue;
        };
        if !file.ends_with(".csv") && !file.ends_with("--csv") {
            continue;
        }
        let Some((_, cols)) = cols.split_once(": ") else {
            continue;
        };
        let names: Vec<String> = cols
            .split('`')
            .skip(1)
            .step_by(2)
            .map(str::to_string)
            .collect();
        out.insert(file.to_string(), names);
    }
    out
}

/// Checks `path`'s header against the documented columns of `file`.
fn check_header(path: &Path, file: &str, docs: &std::collections::BTreeMap<String, Vec<String>>) {
    let want = docs
        .get(file)
        .unwrap_or_else(|| panic!("{file} is written but not in the README's results list"));
    let mut r = csv::Reader::from_path(path).unwrap();
    let got: Vec<String> = r.headers().unwrap().iter().map(str::to_string).collect();
    let fixed: Vec<&String> = want.iter().filter(|c| *c != "knob_<name>").collect();
    assert_eq!(
        got.iter().take(fixed.len()).collect::<Vec<_>>(),
        fixed,
        "{}: header differs from the README",
        path.display()
    );
    let extra = &got[fixed.len()..];
    if want.iter().any(|c| c == "knob_<name>") {
        assert!(
            extra.iter().all(|c| c.starts_with("knob_")),
            "{file}: {extra:?}"
        );
    } else {
        assert!(extra.is_empty(), "{file}: undocumented columns {extra:?}");
    }
    assert!(r.records().next().is_some(), "{file} is header-only");
}

#[test]
fn every_results_file_has_the_columns_the_readme_lists() {
    let docs = documented_columns();
    assert!(docs.len() >= 17, "{docs:?}");
    let out = tempfile::tempdir().unwrap();
    let o = |sub: &str| out.path().join(sub).to_str().unwrap().to_string();
    let scenes = scene_dir(&["shapes.svg", "strokes.svg"], &[]);
    let s = scenes.path().to_str().unwrap();
    for args in [
        vec![
            "run",
            "--plugin",
            "resvg",
            "--plugin",
            "lyon",
            "--assets",
            s,
            "--frames",
            "3",
            "--dry",
            "1",
            "--scaling-max",
            "1000",
            "--tess-samples",
            "3",
            "--out",
            &o("run"),
        ],
        vec![
            "stability",
            "--plugin",
            "resvg",
            "--plugin",
            "lyon",
            "--out",
            &o("stability"),
        ],
        vec![
            "effects",
            "--plugin",
            "resvg",
            "--rounds",
            "1",
            "--frames",
            "2",
            "--shapes",
            "10",
            "--out",
            &o("effects"),
        ],
    ] {
        host(&args, None).ok();
    }
    let corpus = root().join("../shared/corpus/resvg");
    let base = out.path().join("baseline.csv");
    // The second run has tests the baseline does not know: gate.csv lists them.
    for (flag, more) in [
        ("--save-baseline", "shapes/rect"),
        ("--baseline", "shapes/line"),
    ] {
        host(
            &[
                "conformance",
                "--plugin",
                "resvg",
                "--corpus",
                corpus.to_str().unwrap(),
                "--filter",
                "shapes/rect",
                "--filter",
                more,
                "--out",
                &o("conformance"),
                flag,
                base.to_str().unwrap(),
            ],
            None,
        )
        .ok();
    }
    let compare = out.path().join("compare.csv");
    let run = run_dirs(&out.path().join("run")).remove(0);
    let r = host(
        &[
            "compare",
            run.to_str().unwrap(),
            run.to_str().unwrap(),
            "--csv",
            compare.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(r.code(), Some(0), "{}", r.stderr());
    check_header(&compare, "compare --csv", &docs);
    check_header(&base, "baseline.csv", &docs);
    // The same plan on a second "machine", merged side by side with the first.
    let run_args = [
        "run",
        "--plugin",
        "resvg",
        "--assets",
        s,
        "--frames",
        "3",
        "--dry",
        "1",
        "--suite",
        "render",
        "--no-host-cost",
        "--out",
    ];
    let m = o("machines");
    host(&[&run_args[..], &[&m, "--name", "a"]].concat(), None).ok();
    host(
        &[&run_args[..], &[&m, "--name", "b", "--machine", "other"]].concat(),
        None,
    )
    .ok();
    let merged = out.path().join("merged");
    host(
        &[
            "merge",
            merged.to_str().unwrap(),
            &format!("{m}/a"),
            &format!("{m}/b"),
        ],
        None,
    )
    .ok();
    let mut seen = std::collections::BTreeSet::from(["baseline.csv".to_string()]);
    for name in ["side_by_side.csv", "machines.csv"] {
        check_header(&merged.join(name), name, &docs);
        seen.insert(name.to_string());
    }
    for sub in ["run", "stability", "effects", "conformance"] {
        for dir in run_dirs(&out.path().join(sub)) {
            for e in std::fs::read_dir(&dir).unwrap() {
                let path = e.unwrap().path();
                let name = path.file_name().unwrap().to_str().unwrap().to_string();
                if name.ends_with(".csv") {
                    check_header(&path, &name, &docs);
                    seen.insert(name);
                }
            }
        }
    }
    for file in docs.keys().filter(|f| f.ends_with(".csv")) {
        assert!(
            seen.contains(file),
            "{file} is documented but no run wrote it: {seen:?}"
        );
    }
    // A resvg-only run writes no tessellation files.
    let only = run_dirs(&out.path().join("conformance")).remove(0);
    for f in [
        "tessellation.csv",
        "scaling.csv",
        "tolerance.csv",
        "fits.csv",
        "accuracy_cost.csv",
    ] {
        assert!(!only.join(f).exists(), "{f} in a conformance run");
    }
}
