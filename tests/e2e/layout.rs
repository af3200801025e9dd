//! The host's layout, read from its source: which module uses which (`crate::` paths), so a
//! change that adds an import loop, a forbidden arrow or I/O in the pure analysis fails here.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use crate::support::root;

/// Every `.rs` file under `dir`.
fn sources(dir: &Path) -> Vec<PathBuf> {
    let mut out = vec![];
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(sources(&p));
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
    out
}

/// `host/src/run/runner.rs` -> `run::runner`; `load/mod.rs` -> `load`.
fn module_of(src: &Path, file: &Path) -> String {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let parts: Vec<String> = rel
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .filter(|p| p != "mod")
        .collect();
    parts.join("::")
}

/// The code of a file without its `#[cfg(test)]` module (tests may reach anywhere).
fn code(file: &Path) -> String {
    let text = std::fs::read_to_string(file).unwrap();
    match text.find("#[cfg(test)]\nmod tests") {
        Some(i) => text[..i].to_string(),
        None => text,
    }
}

/// Module -> the modules it names through `crate::` paths (the longest that is a file).
fn graph() -> BTreeMap<String, BTreeSet<String>> {
    let src = root().join("host/src");
    let files = sources(&src);
    let modules: BTreeSet<String> = files.iter().map(|f| module_of(&src, f)).collect();
    let mut edges = BTreeMap::new();
    for f in &files {
        let m = module_of(&src, f);
        if m == "lib" || m == "main" {
            continue;
        }
        let text = code(f);
        let mut out = BTreeSet::new();
        for (i, _) in text.match_indices("crate::") {
            let rest = &text[i + "crate::".len()..];
            let path: String = rest
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_' || *c == ':')
                .collect();
            let parts: Vec<&str> = path.split("::").filter(|p| !p.is_empty()).collect();
            for k in (1..=parts.len()).rev() {
                let cand = parts[..k].join("::");
                if modules.contains(&cand) {
                    if cand != m {
                        out.insert(cand);
                    }
                    break;
                }
            }
        }
        edges.insert(m, out);
    }
    edges
}

/// A cycle through `from`, if any (depth-first).
fn cycle(edges: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        m: &str,
        edges: &BTreeMap<String, BTreeSet<String>>,
        stack: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(i) = stack.iter().position(|s| s == m) {
            let mut c = stack[i..].to_vec();
            c.push(m.to_string());
            return Some(c);
        }
        if done.contains(m) {
            return None;
        }
        stack.push(m.to_string());
        for n in edges.get(m).into_iter().flatten() {
            if let Some(c) = visit(n, edges, stack, done) {
                return Some(c);
            }
        }
        stack.pop();
        done.insert(m.to_string());
        None
    }
    let mut done = BTreeSet::new();
    for m in edges.keys() {
        if let Some(c) = visit(m, edges, &mut vec![], &mut done) {
            return Some(c);
        }
    }
    None
}

#[test]
fn the_host_has_no_import_loop() {
    let edges = graph();
    assert!(edges.len() > 30, "modules found: {:?}", edges.keys());
    assert_eq!(cycle(&edges), None);
}

#[test]
fn no_arrow_goes_against_the_pipeline() {
    let edges = graph();
    // (from, to): a module under `from` may not use one under `to`.
    let forbidden = [
        ("analyze", "run"),
        ("analyze", "report"),
        ("analyze", "load"),
        ("report", "run::runner"),
        ("report", "run::worker"),
        ("run::worker", "report"),
        ("measure", "run::runner"),
        ("measure", "report"),
        ("load", "run::runner"),
        ("scene", "run"),
        ("run", "suite"),
        ("report", "suite"),
        ("run", "cli"),
        ("suite", "cli"),
    ];
    let under = |m: &str, p: &str| m == p || m.starts_with(&format!("{p}::"));
    let mut bad = vec![];
    for (m, uses) in &edges {
        for u in uses {
            for (from, to) in forbidden {
                if under(m, from) && under(u, to) {
                    bad.push(format!("{m} -> {u}"));
                }
            }
        }
    }
    assert!(bad.is_empty(), "{bad:?}");
}

#[test]
fn the_analysis_does_no_io() {
    let src = root().join("host/src/analyze");
    for f in sources(&src) {
        let text = code(&f);
        for io in [
            "std::fs",
            "std::process",
            "std::net",
            "File::",
            "std::io::stdin",
        ] {
            assert!(
                !text.contains(io),
                "{} uses {io}: analysis is pure",
                f.display()
            );
        }
    }
}

#[test]
fn plugins_and_the_api_do_not_depend_on_the_host() {
    let mut manifests = vec![root().join("plugin-api/Cargo.toml")];
    for dir in ["plugins", "tests/fixtures"] {
        for e in std::fs::read_dir(root().join(dir)).unwrap().flatten() {
            let m = e.path().join("Cargo.toml");
            if m.exists() {
                manifests.push(m);
            }
        }
    }
    assert!(manifests.len() > 5);
    for m in manifests {
        let text = std::fs::read_to_string(&m).unwrap();
        assert!(
            !text.contains("vgpu-host"),
            "{} depends on the host",
            m.display()
        );
    }
}
