//! `host conformance`: its options and its driver, from the tests to the tables, the failure
//! images, the baseline gate and `report.html`.

use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::{bail, Result};
use clap::Args;
use vgpu_plugin_api::{InitOptions, Property};

use super::gate::{self, Filter, Gate};
use super::{Outcome as TestOutcome, Verdict};
use crate::report::create_run_dir;
use crate::run::plan::{self, PlanOptions};
use crate::run::protocol::SampleCounts;
use crate::run::runner::RunOptions;
use crate::suite::options::*;
use crate::suite::{finish_run_info, run_tool_jobs_on, tool_run_info, Outcome};

/// `host conformance`.
#[derive(Debug, Args)]
pub struct ConformanceArgs {
    /// Renderer to judge, by name or path (repeatable).
    #[arg(short, long = "plugin", value_name = "NAME", required = true)]
    pub plugins: Vec<String>,
    /// The suite: a folder with `tests/<category>/**/name.svg` + `name.png`, `fonts/` and
    /// `resources/` (the resvg test suite's layout).
    #[arg(long)]
    pub corpus: PathBuf,
    /// Only these tests (repeatable; a test runs when any matches): a path prefix under
    /// `tests/` that ends at a folder or file (`shapes/rect`, `text/`), or a glob (`*` within
    /// one folder, `**` across folders: `**/simple-case.svg`).
    #[arg(long, value_name = "PATH|GLOB", value_parser = Filter::parse)]
    pub filter: Vec<Filter>,
    /// Set a knob on every renderer that has it (repeatable).
    #[arg(long = "knob", value_name = "NAME=VALUE", value_parser = parse_knob)]
    pub knobs: Vec<(String, String)>,
    /// Time limit of one test in seconds.
    #[arg(long, default_value_t = 30, value_parser = parse_seconds)]
    pub timeout: u64,
    /// Folder the results folder is created in.
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
    /// Name the run folder (`<out>/NAME` instead of a timestamp; refused if it exists).
    #[arg(long, value_name = "NAME", value_parser = crate::report::parse_run_name)]
    pub name: Option<String>,
    /// Judge one shard of the tests (`K/N`, `hash:K/N` or `count:K/N`, by test path): each
    /// shard gates on its own tests; `host merge` puts the shards' verdicts together.
    #[arg(long, value_name = "K/N", value_parser = crate::suite::partition::parse_partition)]
    pub partition: Option<crate::suite::partition::Partition>,
    /// Skip the in-process resvg baseline (run when the resvg plugin is judged).
    #[arg(long)]
    pub no_direct: bool,
    /// Jobs at once, one worker each (nothing here is timed). Default: the core count.
    #[arg(long, default_value_t = default_jobs())]
    pub jobs: std::num::NonZeroUsize,
    /// The expected verdict of each test, from `--save-baseline`: exit 3 when a test does
    /// worse than it says (passed before and not now, or failed before and now crashes, times
    /// out or errors).
    #[arg(long, value_name = "FILE")]
    pub baseline: Option<PathBuf>,
    /// Write this run's verdicts as a baseline file (CSV: plugin, test, verdict).
    #[arg(long, value_name = "FILE")]
    pub save_baseline: Option<PathBuf>,
    /// How many failing tests the terminal lists (worst first); every one is in
    /// `conformance.csv` and `report.html`.
    #[arg(long, default_value_t = 20, value_name = "N")]
    pub list: usize,
}

/// The non-passing tests, worst first: crashes, time-outs and errors, then failures by mean
/// error, then unsupported ones.
fn worst_first(outcomes: &[TestOutcome]) -> Vec<&TestOutcome> {
    let mut v: Vec<&TestOutcome> = outcomes.iter().filter(|o| !o.verdict.passed()).collect();
    let order = |o: &TestOutcome| match o.verdict {
        Verdict::Crashed => 0,
        Verdict::TimedOut => 1,
        Verdict::Error => 2,
        Verdict::Failed => 3,
        _ => 4,
    };
    v.sort_by(|a, b| {
        order(a)
            .cmp(&order(b))
            .then(
                b.mean_error_pct
                    .unwrap_or(0.0)
                    .total_cmp(&a.mean_error_pct.unwrap_or(0.0)),
            )
            .then(a.test.cmp(&b.test))
    });
    v
}

/// One line about a test that did not pass.
fn failure_line(o: &TestOutcome) -> String {
    let figures = match (o.mean_error_pct, o.differing_pct) {
        (Some(mae), Some(share)) => format!("{mae:.2}% mean error, {share:.1}% of pixels off"),
        _ => crate::report::terminal::short(&status_text(o)),
    };
    format!("{} {} [{}]: {figures}", o.plugin, o.test, o.verdict.key())
}

/// A test's status without the path of its SVG (the line names the test already).
fn status_text(o: &TestOutcome) -> String {
    let marker = format!("{}: ", o.test);
    match o.status.find(&marker) {
        Some(i) => {
            let head = o.status[..i].rsplit_once(' ').map(|(h, _)| h).unwrap_or("");
            format!("{head} {}", &o.status[i + marker.len()..])
                .trim()
                .to_string()
        }
        None => o.status.clone(),
    }
}

/// The failing-tests table (worst first), for the terminal and the report.
fn failures_table(failures: &[&TestOutcome]) -> comfy_table::Table {
    let mut t = crate::report::terminal::table(&[
        "renderer",
        "test",
        "verdict",
        "mean error %",
        "pixels off %",
        "status",
    ]);
    for o in failures {
        t.add_row(vec![
            o.plugin.clone(),
            o.test.clone(),
            o.verdict.key().to_string(),
            o.mean_error_pct
                .map(|m| format!("{m:.3}"))
                .unwrap_or_default(),
            o.differing_pct
                .map(|s| format!("{s:.2}"))
                .unwrap_or_default(),
            status_text(o),
        ]);
    }
    t
}

/// Writes `images/<renderer>/<test>.diff.png` (reference | mask | heat | output) beside each failed
/// test's output; returns how many were written.
fn write_failure_images(
    rows: &[crate::measure::Row],
    outcomes: &[TestOutcome],
    cases: &[super::TestCase],
    jobs: &[plan::Job],
    run_dir: &Path,
) -> usize {
    let todo: Vec<(PathBuf, PathBuf)> = rows
        .iter()
        .zip(outcomes)
        .zip(jobs)
        .filter(|((_, o), _)| o.verdict == Verdict::Failed)
        .filter_map(|((r, _), j)| {
            let out = run_dir.join(r.image.as_ref()?);
            Some((out, cases[j.scene].png.clone()))
        })
        .collect();
    let written = crate::analyze::par_map(&todo, |(out, png)| {
        let (Ok(o), Ok(reference)) = (crate::imagefile::read(out), crate::imagefile::read(png))
        else {
            return false;
        };
        match crate::analyze::image::diff_image(&reference, &o, 1) {
            Ok(d) => {
                crate::imagefile::write(&out.with_extension("diff.png"), d.width, d.height, &d.data)
                    .is_ok()
            }
            Err(_) => false,
        }
    });
    written.into_iter().filter(|w| *w).count()
}

/// The tests where the plugin's strict verdict and resvg's own disagree.
fn direct_mismatches(
    outcomes: &[TestOutcome],
    cases: &[super::TestCase],
    direct: &[bool],
) -> Vec<String> {
    let through_host: std::collections::BTreeMap<&str, bool> = outcomes
        .iter()
        .filter(|o| o.plugin == "resvg")
        .map(|o| (o.test.as_str(), o.verdict == Verdict::Strict))
        .collect();
    cases
        .iter()
        .zip(direct)
        .filter(|(c, d)| through_host.get(c.name.as_str()).is_some_and(|h| h != *d))
        .map(|(c, d)| {
            format!(
                "{}: resvg called directly {}, through the host {}",
                c.name,
                if *d { "passes" } else { "fails" },
                if *d { "fails" } else { "passes" }
            )
        })
        .collect()
}

/// The gate's lines: a summary, then each regression (all of them) and the improvements.
fn gate_lines(g: &Gate, baseline: &Path) -> Vec<String> {
    let mut out = vec![format!(
        "baseline {}: {} regressions, {} now better, {} tests new, {} of its tests not run",
        baseline.display(),
        g.regressions.len(),
        g.improvements.len(),
        g.new.len(),
        g.missing.len()
    )];
    const MAX: usize = 50;
    for c in g.regressions.iter().take(MAX) {
        out.push(format!(
            "REGRESSION {} {}: {} -> {}",
            c.plugin,
            c.test,
            c.was.key(),
            c.now.key()
        ));
    }
    if g.regressions.len() > MAX {
        out.push(format!(
            "... and {} more regressions (all in gate.csv)",
            g.regressions.len() - MAX
        ));
    }
    for c in g.improvements.iter().take(20) {
        out.push(format!(
            "better {} {}: {} -> {}",
            c.plugin,
            c.test,
            c.was.key(),
            c.now.key()
        ));
    }
    if g.improvements.len() > 20 {
        out.push(format!("... and {} more better", g.improvements.len() - 20));
    }
    if !g.improvements.is_empty() {
        out.push("(--save-baseline FILE records the new verdicts)".into());
    }
    out
}

/// Runs `host conformance`: every test of the corpus on each renderer, judged against its
/// reference image, with the direct resvg check beside and the baseline gate after.
pub fn run(plugin_args: &PluginArgs, args: &ConformanceArgs) -> Result<Outcome> {
    use crate::suite::conformance as conf;
    if !args.corpus.join("tests").is_dir() {
        bail!(
            "{} has no tests/ folder (expected the resvg test suite's layout)",
            args.corpus.display()
        );
    }
    let reg = plugin_args.registry(&args.plugins);
    let renderers = reg.select(&args.plugins, crate::load::Role::Renderer)?;
    let baseline = args.baseline.as_deref().map(gate::load).transpose()?;
    let mut cases = conf::collect(&args.corpus, &args.filter);
    let all_tests = cases.len();
    let plugin_names: Vec<(String, String)> = renderers
        .iter()
        .filter_map(|p| p.renderer.as_ref())
        .map(|r| (r.name.to_string(), r.version.to_string()))
        .collect();
    let plan_file = conformance_plan(&cases, &plugin_names, &args.knobs, &args.filter);
    if let Some(p) = args.partition {
        let names: Vec<String> = cases.iter().map(|c| c.name.clone()).collect();
        let keep = crate::suite::partition::in_shard(&names, p);
        let mut it = keep.into_iter();
        cases.retain(|_| it.next().unwrap_or(false));
        crate::noteln!("host: partition {p}: {} of {all_tests} tests", cases.len());
    }
    let shard: std::collections::HashSet<String> = cases.iter().map(|c| c.name.clone()).collect();
    if cases.is_empty() {
        bail!(
            "no tests with reference images in {}{}",
            args.corpus.join("tests").display(),
            if args.filter.is_empty() {
                ""
            } else {
                " match the --filter"
            }
        );
    }
    plan::check_knobs(&renderers, &args.knobs)?;
    let options = conf::scene_options(&args.corpus);
    crate::noteln!("host: {} tests; loading scenes", cases.len());
    let scenes = conf::scenes(&cases, &options);
    let jobs = plan::plan_render(
        &renderers,
        &scenes,
        &PlanOptions {
            size: 300,
            knobs: args.knobs.clone(),
        },
    )?;
    let (run_id, run_dir) = create_run_dir(&args.out, args.name.as_deref())?;
    let filters: Vec<&str> = args.filter.iter().map(|f| f.text.as_str()).collect();
    let mut info = tool_run_info(
        run_id,
        serde_json::json!({ "corpus": args.corpus, "filter": filters, "plugins": args.plugins,
            "baseline": args.baseline }),
        &renderers,
        &args.knobs,
    );
    info.plan = Some(crate::report::PlanRecord {
        fingerprint: plan_file.fingerprint.clone(),
        jobs: all_tests * renderers.len(),
        partition: args
            .partition
            .map_or_else(|| "1/1".to_string(), |p| p.to_string()),
        shard_jobs: cases.len() * renderers.len(),
    });
    info.write(&run_dir)?;
    std::fs::write(
        run_dir.join("plan.json"),
        serde_json::to_string_pretty(&plan_file)?,
    )?;
    let mut properties: Vec<Property> = conf::resvg_families()
        .into_iter()
        .map(|(g, f)| Property::new(format!("font_family.{g}"), f))
        .collect();
    properties.shrink_to_fit();
    // The cold frame is the image judged: nothing is timed, nothing rendered twice.
    let samples = SampleCounts {
        dry: 0,
        warmup: 0,
        wet: 0,
        readback: 1,
        budget_ms: 0,
        target_ci: 0.0,
    };
    let run_options = RunOptions {
        timeout: Duration::from_secs(args.timeout),
        init: InitOptions {
            font_dirs: vec![args
                .corpus
                .join("fonts")
                .to_string_lossy()
                .into_owned()
                .into()]
            .into(),
            system_fonts: false,
            properties: properties.into(),
        },
        save_images: true,
        scene_options: options.clone(),
        memory_limit: MemoryLimit::Fraction(0.5).bytes(info.machine.memory_bytes),
        sandbox: crate::run::plan::sandbox_for(&scenes, &options),
        // Nothing is timed: images only.
        timed: false,
        ..RunOptions::new(run_dir.clone(), samples)
    };
    let names: Vec<String> = renderers
        .iter()
        .filter_map(|p| p.renderer.as_ref().map(|r| r.name.to_string()))
        .collect();
    // resvg called directly, beside the plugin's jobs (nothing here is timed).
    let want_direct = names.iter().any(|n| n == "resvg") && !args.no_direct;
    let (rows, direct) = std::thread::scope(|scope| {
        let direct = want_direct.then(|| scope.spawn(|| conf::direct_resvg(&cases, &args.corpus)));
        let rows = run_tool_jobs_on(&renderers, &scenes, &jobs, run_options, args.jobs.get());
        (
            rows,
            direct.map(|d| d.join().expect("the direct resvg check panicked")),
        )
    });
    let rows = rows?;
    let pairs: Vec<(&crate::measure::Row, &plan::Job)> = rows.iter().zip(jobs.iter()).collect();
    let outcomes: Vec<TestOutcome> = crate::analyze::par_map(&pairs, |(row, job)| {
        conf::outcome(row, &cases[job.scene], &run_dir)
    });
    let mut w = csv::Writer::from_path(run_dir.join("conformance.csv"))?;
    for o in &outcomes {
        w.serialize(o)?;
    }
    w.flush()?;
    let diffs = write_failure_images(&rows, &outcomes, &cases, &jobs, &run_dir);

    let tally = conf::tally(&outcomes);
    let mut categories: Vec<String> = cases.iter().map(|c| c.category.clone()).collect();
    categories.sort();
    categories.dedup();
    let t = verdict_table(&names, &categories, &tally);
    crate::outln!("{t}");
    let rule = verdict_rule();
    crate::outln!("{rule}");

    let failures = worst_first(&outcomes);
    let unsupported = failures
        .iter()
        .filter(|o| o.verdict == Verdict::Unsupported)
        .count();
    let listed: Vec<&&TestOutcome> = failures
        .iter()
        .filter(|o| o.verdict != Verdict::Unsupported)
        .collect();
    if !listed.is_empty() && args.list > 0 {
        crate::outln!(
            "failing tests, worst first ({} of {}{}):",
            listed.len().min(args.list),
            listed.len(),
            if unsupported > 0 {
                format!("; {unsupported} unsupported not listed")
            } else {
                String::new()
            }
        );
        for o in listed.iter().take(args.list) {
            crate::outln!("  {}", failure_line(o));
        }
    }

    let cat_sizes: Vec<(String, usize)> = categories
        .iter()
        .map(|c| (c.clone(), cases.iter().filter(|x| &x.category == c).count()))
        .collect();
    write_chart(&run_dir, &names, &cat_sizes, &tally)?;

    let mut outcome = Outcome::Done;
    let mut direct_lines = Vec::new();
    if let Some(direct) = direct {
        let direct_pass = direct.iter().filter(|p| **p).count();
        let plugin_pass = outcomes
            .iter()
            .filter(|o| o.plugin == "resvg" && o.verdict == Verdict::Strict)
            .count();
        let mismatches = direct_mismatches(&outcomes, &cases, &direct);
        direct_lines.push(format!(
            "resvg strict passes: plugin through the host {plugin_pass}, resvg called directly {direct_pass} (of {}): {}",
            cases.len(),
            if mismatches.is_empty() { "the host changes nothing".to_string() } else { format!("MISMATCH on {} tests", mismatches.len()) }
        ));
        direct_lines.extend(mismatches.iter().take(20).map(|m| format!("  {m}")));
        if !mismatches.is_empty() {
            outcome = Outcome::Regressed;
        }
        let mut w = csv::Writer::from_path(run_dir.join("conformance-direct.csv"))?;
        w.write_record(["test", "direct_strict_pass"])?;
        for (c, p) in cases.iter().zip(&direct) {
            w.write_record([c.name.as_str(), if *p { "true" } else { "false" }])?;
        }
        w.flush()?;
    }
    for l in &direct_lines {
        crate::outln!("{l}");
    }
    let mut gate_text = Vec::new();
    if let (Some(b), Some(path)) = (&baseline, &args.baseline) {
        let g = gate::judge(&outcomes, b, |t| {
            gate::selected(&args.filter, t) && (args.partition.is_none() || shard.contains(t))
        });
        gate_text = gate_lines(&g, path);
        for l in &gate_text {
            crate::outln!("{l}");
        }
        if !g.regressions.is_empty() {
            outcome = Outcome::Regressed;
        }
        gate::write_changes(&run_dir.join("gate.csv"), &g)?;
    }
    if let Some(path) = &args.save_baseline {
        gate::save(path, &outcomes)?;
        crate::outln!(
            "baseline written: {} ({} verdicts)",
            path.display(),
            outcomes.len()
        );
    }

    let info = finish_run_info(info, &run_dir)?;
    let mut lines = direct_lines;
    lines.extend(gate_text);
    let report = write_page(&run_dir, &info, &t, &rule, &lines, &failures)?;
    crate::outln!(
        "results: {} ({} failure diffs in images/; report: {})",
        run_dir.display(),
        diffs,
        report.display()
    );
    Ok(outcome)
}

/// The verdict counts per renderer and category (and `total`), as the terminal prints them.
pub(crate) fn verdict_table(
    names: &[String],
    categories: &[String],
    tally: &super::Tally,
) -> comfy_table::Table {
    let mut t = crate::report::terminal::table(&["renderer", "category", "tests"]);
    let mut header = vec![
        "renderer".to_string(),
        "category".to_string(),
        "tests".to_string(),
    ];
    header.extend(Verdict::ALL.iter().map(|v| v.name().to_string()));
    t.set_header(header);
    for name in names {
        for cat in categories
            .iter()
            .chain(std::iter::once(&"total".to_string()))
        {
            let counts = tally
                .get(&(name.clone(), cat.clone()))
                .cloned()
                .unwrap_or_default();
            let total: usize = counts.values().sum();
            let mut row = vec![name.clone(), cat.clone(), total.to_string()];
            row.extend(
                Verdict::ALL
                    .iter()
                    .map(|v| counts.get(v).copied().unwrap_or(0).to_string()),
            );
            t.add_row(row);
        }
    }
    t
}

/// How the verdicts are decided, in one line.
pub(crate) fn verdict_rule() -> String {
    format!(
        "strict: no pixel differs by more than 1 on any channel (resvg's rule); tolerant: mean error <= {}% and <= {}% of pixels differ",
        super::TOLERANT_MAE * 100.0,
        super::TOLERANT_PIXELS * 100.0
    )
}

/// `plots/conformance.svg`: passes per category per renderer.
pub(crate) fn write_chart(
    run_dir: &std::path::Path,
    names: &[String],
    cat_sizes: &[(String, usize)],
    tally: &super::Tally,
) -> Result<()> {
    let bars: Vec<(String, Vec<(usize, usize)>)> = names
        .iter()
        .map(|n| {
            let counts = cat_sizes
                .iter()
                .map(|(c, _)| {
                    let m = tally
                        .get(&(n.clone(), c.clone()))
                        .cloned()
                        .unwrap_or_default();
                    (
                        m.get(&Verdict::Strict).copied().unwrap_or(0),
                        m.get(&Verdict::Tolerant).copied().unwrap_or(0),
                    )
                })
                .collect();
            (n.clone(), counts)
        })
        .collect();
    std::fs::create_dir_all(run_dir.join("plots"))?;
    crate::report::plot::conformance_chart(&run_dir.join("plots/conformance.svg"), cat_sizes, &bars)
        .map_err(|e| anyhow::anyhow!("plot: {e}"))
}

/// `report.html` of a conformance run: the verdicts, `lines` (direct check, gate), the
/// chart, the failing tests and their diffs.
pub(crate) fn write_page(
    run_dir: &std::path::Path,
    info: &crate::report::RunInfo,
    t: &comfy_table::Table,
    rule: &str,
    lines: &[String],
    failures: &[&TestOutcome],
) -> Result<std::path::PathBuf> {
    let run_dir = run_dir.to_path_buf();
    let mut page =
        crate::report::html::Page::new(info, &format!("vgpu-bench conformance {}", info.run_id));
    page.heading("Verdicts").table(t).text(rule);
    page.lines(lines);
    page.plots(&run_dir);
    if !failures.is_empty() {
        page.heading(&format!("Tests that did not pass ({})", failures.len()))
            .folded_table(
                &format!("{} tests, worst first", failures.len()),
                &failures_table(failures),
            );
        let shown: Vec<&&TestOutcome> = failures
            .iter()
            .filter(|o| o.verdict == Verdict::Failed)
            .collect();
        const MAX_FIGURES: usize = 60;
        if !shown.is_empty() {
            page.heading("Failed tests: reference | mask | heat | output")
                .text(&format!(
                    "{}; the {} worst of {} failed tests{}",
                    crate::report::html::DIFF_LEGEND,
                    shown.len().min(MAX_FIGURES),
                    shown.len(),
                    if shown.len() > MAX_FIGURES {
                        " (every diff is in images/)"
                    } else {
                        ""
                    }
                ));
            for o in shown.iter().take(MAX_FIGURES) {
                let diff = run_dir
                    .join("images")
                    .join(&o.plugin)
                    .join(format!("{}.diff.png", crate::scene::file_stem(&o.test)));
                page.figure(
                    &diff,
                    &failure_line(o),
                    Some(o.max_channel_error_0_255.unwrap_or(0)),
                );
            }
        }
    }
    Ok(page.write(&run_dir)?)
}

/// The tests of a conformance run by category, worst first where they failed: for merges.
pub(crate) fn summarize(
    run_dir: &std::path::Path,
    info: &crate::report::RunInfo,
    outcomes: &[TestOutcome],
    lines: &[String],
) -> Result<std::path::PathBuf> {
    let mut names: Vec<String> = outcomes.iter().map(|o| o.plugin.clone()).collect();
    names.dedup();
    let mut sizes: std::collections::BTreeMap<String, std::collections::BTreeSet<&str>> =
        Default::default();
    for o in outcomes {
        sizes.entry(o.category.clone()).or_default().insert(&o.test);
    }
    let cat_sizes: Vec<(String, usize)> = sizes.iter().map(|(c, t)| (c.clone(), t.len())).collect();
    let categories: Vec<String> = sizes.keys().cloned().collect();
    let tally = super::tally(outcomes);
    let t = verdict_table(&names, &categories, &tally);
    let rule = verdict_rule();
    crate::outln!("{t}");
    crate::outln!("{rule}");
    write_chart(run_dir, &names, &cat_sizes, &tally)?;
    write_page(run_dir, info, &t, &rule, lines, &worst_first(outcomes))
}

/// The plan of a conformance run: every (plugin, test) of the selection, and its fingerprint
/// (plugins, tests and their contents, knobs, filters).
fn conformance_plan(
    cases: &[super::TestCase],
    plugins: &[(String, String)],
    knobs: &[(String, String)],
    filters: &[super::gate::Filter],
) -> crate::suite::partition::PlanFile {
    let tests: Vec<(String, Option<&std::path::Path>)> = cases
        .iter()
        .map(|c| (c.name.clone(), Some(c.svg.as_path())))
        .collect();
    let filters: Vec<&str> = filters.iter().map(|f| f.text.as_str()).collect();
    let options = serde_json::json!({ "suite": "conformance", "knobs": knobs, "filter": filters });
    let mut jobs = Vec::new();
    for (p, _) in plugins {
        for c in cases {
            jobs.push(crate::suite::partition::PlannedJob {
                job: jobs.len() as u64,
                key: format!("{p}|conformance|{}", c.name),
            });
        }
    }
    crate::suite::partition::PlanFile {
        fingerprint: crate::suite::partition::fingerprint(plugins, &tests, &options, &[]),
        jobs,
    }
}
