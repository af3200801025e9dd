//! Conformance as a gate: which tests to run (`--filter`), the expected verdict of each test
//! (`--baseline`, written by `--save-baseline`), and what changed against it.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{bail, Context, Result};

use super::{Outcome, Verdict};

/// One `--filter`: a glob when it has `*`, `?` or `[`, else a path prefix that ends at a
/// folder or file boundary (`text` keeps `text/...` and `text.svg`, not `textPath/...`).
#[derive(Clone, Debug)]
pub struct Filter {
    /// As written.
    pub text: String,
    kind: FilterKind,
}

#[derive(Clone, Debug)]
enum FilterKind {
    /// `shapes/rect`, `text/`, `structure/style/important.svg`.
    Prefix(String),
    /// `**/simple-case.svg`, `shapes/*/zero*`: `*` stays inside one folder, `**` crosses them.
    Glob(glob::Pattern),
}

impl Filter {
    /// Parses a `--filter` value.
    pub fn parse(s: &str) -> std::result::Result<Filter, String> {
        if s.trim().is_empty() {
            return Err("an empty filter matches nothing".into());
        }
        let kind = if s.contains(['*', '?', '[']) {
            FilterKind::Glob(glob::Pattern::new(s).map_err(|e| format!("not a glob: {e}"))?)
        } else {
            FilterKind::Prefix(s.trim_start_matches("./").to_string())
        };
        Ok(Filter {
            text: s.to_string(),
            kind,
        })
    }

    /// Whether a test's path under `tests/` (e.g. `shapes/rect/simple-case.svg`) matches.
    pub fn matches(&self, name: &str) -> bool {
        match &self.kind {
            FilterKind::Prefix(p) => {
                let p = p.trim_end_matches('/');
                match name.strip_prefix(p) {
                    Some(rest) => rest.is_empty() || rest.starts_with('/') || rest == ".svg",
                    None => false,
                }
            }
            FilterKind::Glob(g) => g.matches_with(
                name,
                glob::MatchOptions {
                    case_sensitive: true,
                    require_literal_separator: true,
                    require_literal_leading_dot: false,
                },
            ),
        }
    }
}

/// Whether `name` passes every filter's test: any filter matches, or there are none.
pub fn selected(filters: &[Filter], name: &str) -> bool {
    filters.is_empty() || filters.iter().any(|f| f.matches(name))
}

/// The expected verdicts: (renderer, test) to verdict.
pub type Baseline = BTreeMap<(String, String), Verdict>;

/// The baseline file's header; the file is a CSV, one line per (plugin, test).
const HEADER: [&str; 3] = ["plugin", "test", "verdict"];

/// Writes `outcomes` as a baseline file.
pub fn save(path: &Path, outcomes: &[Outcome]) -> Result<()> {
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent)
            .with_context(|| format!("cannot create {}", parent.display()))?;
    }
    let mut w = csv::Writer::from_path(path)
        .with_context(|| format!("cannot write the baseline {}", path.display()))?;
    w.write_record(HEADER)?;
    let mut lines: Vec<&Outcome> = outcomes.iter().collect();
    lines.sort_by(|a, b| (&a.plugin, &a.test).cmp(&(&b.plugin, &b.test)));
    for o in lines {
        w.write_record([o.plugin.as_str(), o.test.as_str(), o.verdict.key()])?;
    }
    w.flush()?;
    Ok(())
}

/// Reads a baseline file written by [`save`].
pub fn load(path: &Path) -> Result<Baseline> {
    let mut r = csv::Reader::from_path(path)
        .with_context(|| format!("cannot read the baseline {}", path.display()))?;
    let header = r
        .headers()
        .with_context(|| format!("{}: no header", path.display()))?;
    if header.iter().collect::<Vec<_>>() != HEADER {
        bail!(
            "{}: not a conformance baseline (its header is not {})",
            path.display(),
            HEADER.join(",")
        );
    }
    let mut out = Baseline::new();
    for (i, rec) in r.records().enumerate() {
        let rec = rec.with_context(|| format!("{}: line {}", path.display(), i + 2))?;
        let verdict = Verdict::from_key(&rec[2]).with_context(|| {
            format!(
                "{}: line {}: unknown verdict {:?} (known: {})",
                path.display(),
                i + 2,
                &rec[2],
                Verdict::ALL.map(Verdict::key).join(", ")
            )
        })?;
        out.insert((rec[0].to_string(), rec[1].to_string()), verdict);
    }
    Ok(out)
}

/// A test whose verdict changed against the baseline.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Change {
    /// Renderer.
    pub plugin: String,
    /// Test.
    pub test: String,
    /// Its baseline verdict.
    pub was: Verdict,
    /// Its verdict now.
    pub now: Verdict,
}

/// What changed against a baseline.
#[derive(Clone, Debug, Default)]
pub struct Gate {
    /// Tests that got worse (see [`Verdict::rank`]): these fail the gate.
    pub regressions: Vec<Change>,
    /// Tests that got better: the baseline can be updated.
    pub improvements: Vec<Change>,
    /// Tests run now that the baseline does not name (for a renderer it names).
    pub new: Vec<(String, String)>,
    /// Tests of the baseline (for a renderer judged now, among the tests selected now) that
    /// did not run.
    pub missing: Vec<(String, String)>,
}

/// Compares `outcomes` with `baseline`. Only renderers the baseline names are judged; the
/// baseline's tests outside this run's selection (`selected`) are not missing.
pub fn judge(outcomes: &[Outcome], baseline: &Baseline, selected: impl Fn(&str) -> bool) -> Gate {
    let mut g = Gate::default();
    let mut seen = std::collections::BTreeSet::new();
    let judged: std::collections::BTreeSet<&str> =
        baseline.keys().map(|(p, _)| p.as_str()).collect();
    for o in outcomes {
        seen.insert((o.plugin.clone(), o.test.clone()));
        let Some(&was) = baseline.get(&(o.plugin.clone(), o.test.clone())) else {
            if judged.contains(o.plugin.as_str()) {
                g.new.push((o.plugin.clone(), o.test.clone()));
            }
            continue;
        };
        let change = Change {
            plugin: o.plugin.clone(),
            test: o.test.clone(),
            was,
            now: o.verdict,
        };
        if o.verdict.rank() > was.rank() {
            g.regressions.push(change);
        } else if o.verdict.rank() < was.rank() {
            g.improvements.push(change);
        }
    }
    let run: std::collections::BTreeSet<&str> =
        outcomes.iter().map(|o| o.plugin.as_str()).collect();
    for (plugin, test) in baseline.keys() {
        if run.contains(plugin.as_str())
            && selected(test)
            && !seen.contains(&(plugin.clone(), test.clone()))
        {
            g.missing.push((plugin.clone(), test.clone()));
        }
    }
    g
}

/// Writes `gate.csv`: every test whose verdict changed against the baseline, and every
/// baseline test that did not run (`change`: regression, better, new or not run); nothing
/// when nothing changed.
pub fn write_changes(path: &Path, g: &Gate) -> Result<()> {
    if g.regressions.is_empty()
        && g.improvements.is_empty()
        && g.new.is_empty()
        && g.missing.is_empty()
    {
        return Ok(());
    }
    let mut w = csv::Writer::from_path(path)?;
    w.write_record(["plugin", "test", "change", "baseline_verdict", "verdict"])?;
    for (kind, list) in [("regression", &g.regressions), ("better", &g.improvements)] {
        for c in list {
            w.write_record([&c.plugin, &c.test, kind, c.was.key(), c.now.key()])?;
        }
    }
    for (p, t) in &g.new {
        w.write_record([p.as_str(), t.as_str(), "new", "", ""])?;
    }
    for (p, t) in &g.missing {
        w.write_record([p.as_str(), t.as_str(), "not run", "", ""])?;
    }
    w.flush()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn outcome(plugin: &str, test: &str, verdict: Verdict) -> Outcome {
        Outcome {
            plugin: plugin.into(),
            test: test.into(),
            category: test.split('/').next().unwrap().into(),
            verdict,
            status: "ok".into(),
            mean_error_pct: None,
            differing_pixels: None,
            differing_pct: None,
            max_channel_error_0_255: None,
        }
    }

    #[test]
    fn filters_are_path_prefixes_or_globs() {
        let f = |s: &str| Filter::parse(s).unwrap();
        assert!(f("text/").matches("text/tspan/a.svg"));
        assert!(f("text").matches("text/tspan/a.svg"));
        assert!(!f("text/").matches("painting/context/text.svg"));
        assert!(!f("text").matches("textPath/a.svg"));
        assert!(f("shapes/rect").matches("shapes/rect/simple-case.svg"));
        assert!(!f("shapes/rect").matches("shapes/rectangle/x.svg"));
        assert!(f("shapes/rect/simple-case").matches("shapes/rect/simple-case.svg"));
        assert!(f("shapes/rect/simple-case.svg").matches("shapes/rect/simple-case.svg"));
        assert!(f("**/simple-case.svg").matches("shapes/rect/simple-case.svg"));
        assert!(f("shapes/*/simple-case.svg").matches("shapes/rect/simple-case.svg"));
        assert!(!f("shapes/*.svg").matches("shapes/rect/simple-case.svg"));
        assert!(!f("filters/fe[CF]*").matches("filters/feFlood/a.svg"));
        assert!(f("filters/fe[CF]*/**").matches("filters/feFlood/a.svg"));
        assert!(Filter::parse("").is_err());
        assert!(Filter::parse("[").is_err());
        assert!(selected(&[], "anything"));
    }

    #[test]
    fn a_test_that_passed_and_now_fails_is_a_regression() {
        let baseline: Baseline = [
            (("r".into(), "a/1.svg".into()), Verdict::Strict),
            (("r".into(), "a/2.svg".into()), Verdict::Failed),
            (("r".into(), "a/3.svg".into()), Verdict::Tolerant),
            (("r".into(), "b/4.svg".into()), Verdict::Strict),
            (("r".into(), "a/5.svg".into()), Verdict::Failed),
        ]
        .into();
        let now = [
            outcome("r", "a/1.svg", Verdict::Failed),
            outcome("r", "a/2.svg", Verdict::Strict),
            outcome("r", "a/3.svg", Verdict::Strict),
            outcome("r", "a/5.svg", Verdict::Crashed),
            outcome("r", "a/6.svg", Verdict::Strict),
            outcome("other", "a/1.svg", Verdict::Failed),
        ];
        let g = judge(&now, &baseline, |t| t.starts_with("a/"));
        let names = |v: &[Change]| v.iter().map(|c| c.test.clone()).collect::<Vec<_>>();
        assert_eq!(names(&g.regressions), ["a/1.svg", "a/5.svg"]);
        assert_eq!(
            names(&g.improvements),
            ["a/2.svg"],
            "strict after tolerant is no change"
        );
        assert_eq!(g.new, [("r".to_string(), "a/6.svg".to_string())]);
        assert!(g.missing.is_empty(), "b/4.svg is outside the selection");
        let g = judge(&now[1..], &baseline, |_| true);
        assert_eq!(
            g.missing,
            [
                ("r".to_string(), "a/1.svg".to_string()),
                ("r".to_string(), "b/4.svg".to_string())
            ]
        );
    }

    #[test]
    fn baselines_round_trip_and_reject_other_files() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("sub/baseline.csv");
        let outcomes = [
            outcome("r", "a/1.svg", Verdict::TimedOut),
            outcome("r", "a/0.svg", Verdict::Strict),
        ];
        save(&path, &outcomes).unwrap();
        let b = load(&path).unwrap();
        assert_eq!(b.len(), 2);
        assert_eq!(b[&("r".into(), "a/1.svg".into())], Verdict::TimedOut);
        std::fs::write(&path, "plugin,scene\nx,y\n").unwrap();
        let e = load(&path).unwrap_err().to_string();
        assert!(e.contains("not a conformance baseline"), "{e}");
        std::fs::write(&path, "plugin,test,verdict\nr,a.svg,great\n").unwrap();
        let e = format!("{:#}", load(&path).unwrap_err());
        assert!(e.contains("unknown verdict \"great\""), "{e}");
    }
}
