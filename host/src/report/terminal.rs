//! The terminal: progress while a run runs, and the tables and lines at its end.

use std::io::IsTerminal;

use crate::analyze::fit::{scaling_fits, THESIS_FITS};
use crate::measure::Row;
use crate::report::csvfiles::{counter, ms, scaling_points};
use crate::report::summary::{job_line, machine_line, scene_summary_table, wall_line};
use crate::report::sweep::{identical_settings, sweep_points, SweepPoint};
pub(crate) use crate::report::table::short;
pub use crate::report::table::{new_table, table};
use crate::run::event::{Event, Reporter};
use std::collections::BTreeMap;

/// The sweep table.
pub fn sweep_table(points: &[SweepPoint]) -> comfy_table::Table {
    let mut t = table(&[
        "renderer",
        "setting",
        "scenes",
        "wet ms",
        "dry ms",
        "error (mae %)",
        "pixels > 1 (%)",
        "pareto",
    ]);
    for p in points {
        let f = |v: f64, d: usize| {
            if v.is_nan() {
                "-".to_string()
            } else {
                format!("{v:.d$}")
            }
        };
        t.add_row([
            p.plugin.clone(),
            match (&p.same_as, &p.same_frames_as) {
                (Some(other), _) => format!("{} (renders as {other})", p.setting),
                (None, Some(other)) => format!("{} (same frames as {other})", p.setting),
                _ => p.setting.clone(),
            },
            if p.failed > 0 {
                format!("{} ({} not run)", p.scenes, p.failed)
            } else {
                p.scenes.to_string()
            },
            f(p.wet_ms, 3),
            f(p.dry_ms, 3),
            f(p.error_pct, 4),
            f(p.differing_pct, 2),
            if p.pareto { "*".into() } else { String::new() },
        ]);
    }
    t
}

/// Progress on the terminal (only when stderr is a terminal) and the summary table.
pub struct TerminalReporter {
    bar: indicatif::ProgressBar,
    tables: bool,
    /// One plain line per finished job on stdout (off a terminal, or with `-v`).
    lines: bool,
    done: usize,
    total: usize,
    /// With `--monitor-table`: the scene whose per-second CPU split is tabled, and the `sys`
    /// samples of each renderer's render job on it.
    cpu_table: Option<(
        String,
        BTreeMap<String, Vec<crate::run::monitor::MonitorSample>>,
    )>,
}

impl TerminalReporter {
    /// A reporter that draws progress only on a terminal.
    pub fn new() -> TerminalReporter {
        let bar = if std::io::stderr().is_terminal() && !crate::out::quiet() {
            let bar = indicatif::ProgressBar::new(0);
            bar.set_style(
                indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} {elapsed} {msg}")
                    .expect("valid template"),
            );
            bar
        } else {
            indicatif::ProgressBar::hidden()
        };
        TerminalReporter {
            bar,
            tables: true,
            lines: !crate::out::quiet()
                && (!std::io::stdout().is_terminal() || crate::out::verbose()),
            done: 0,
            total: 0,
            cpu_table: None,
        }
    }

    /// Also prints the thesis-style table: the system's CPU split, second by second, while each
    /// renderer renders `scene`.
    pub fn with_cpu_table(mut self, scene: String) -> TerminalReporter {
        self.cpu_table = Some((scene, BTreeMap::new()));
        self
    }

    /// Progress and status counts, without the per-job tables (for runs of a thousand jobs).
    pub fn quiet_summary() -> TerminalReporter {
        TerminalReporter {
            tables: false,
            ..TerminalReporter::new()
        }
    }
}

impl Default for TerminalReporter {
    fn default() -> Self {
        TerminalReporter::new()
    }
}

/// The summary table: one line per job.
/// One result table: a short title, the caption the terminal prints above it (empty for the
/// render summary), and the table.
pub struct ResultTable {
    /// Short title (`Render suite`, `What accuracy costs`, ...).
    pub title: &'static str,
    /// What the table shows.
    pub caption: String,
    /// The table.
    pub table: comfy_table::Table,
}

/// The result tables of a run's rows, in the order the terminal prints them and
/// `report.html` shows them.
pub fn result_tables(rows: &[Row]) -> Vec<ResultTable> {
    let mut out = Vec::new();
    let mut add = |title, caption: &str, table| {
        out.push(ResultTable {
            title,
            caption: caption.to_string(),
            table,
        })
    };
    let render: Vec<Row> = rows
        .iter()
        .filter(|r| r.label.suite == crate::measure::Suite::Render)
        .cloned()
        .collect();
    if !render.is_empty() {
        let renderers: std::collections::BTreeSet<&str> =
            render.iter().map(|r| r.label.plugin.as_str()).collect();
        if renderers.len() > 1 {
            add(
                "Summary",
                "per scene: the fastest renderer whose frame is right (a wrong image is never the fastest), by redraw (wet) and from the scene (dry: prepare + frame, where a retained renderer does its work), and the most accurate",
                scene_summary_table(&render),
            );
        }
        add("Render suite", "", summary_table(&render));
    }
    let has = |suite: crate::measure::Suite| rows.iter().any(|r| r.label.suite == suite);
    if has(crate::measure::Suite::Sweep) {
        add("What accuracy costs", "what accuracy costs: each knob setting (others at defaults), means over the scenes; * = Pareto front (nothing both faster and more accurate)", sweep_table(&sweep_points(rows)));
    }
    if has(crate::measure::Suite::Tessellate) {
        add(
            "Tessellation",
            "tessellation (parse and lowering are timed apart, see tessellation.csv)",
            tessellation_table(rows),
        );
    }
    if has(crate::measure::Suite::Scaling) {
        add(
            "Scaling",
            "scaling: tessellation time against primitive count (lines fitted to the median times, at one core speed; core Nx: every point measured at N times the run's fastest core)",
            fits_table(rows),
        );
    }
    if has(crate::measure::Suite::Tolerance) {
        add("Tolerance sweep", "tolerance sweep: what accuracy costs (error = largest distance between a fill's mesh outline and its true outline, path units)", tolerance_table(rows));
    }
    out
}

/// The render summary: one line per (renderer, scene).
pub fn summary_table(rows: &[Row]) -> comfy_table::Table {
    let mut t = crate::report::terminal::new_table();
    t.set_header([
        "plugin",
        "scene",
        "status",
        "init ms",
        "cold ms",
        "dry ms",
        "wet ms (95% CI)",
        "samples",
        "p95/med",
        "readback ms",
        "error vs ref",
    ]);
    let f = |v: Option<f64>| v.map(ms).unwrap_or_else(|| "-".into());
    for r in rows {
        let mut samples = match (&r.wet, &r.sampling) {
            (Some(e), Some(s)) if s.wet.starts_with("capped") => format!("{} capped", e.n),
            (Some(e), _) => e.n.to_string(),
            _ => "-".into(),
        };
        if let Some(n) = r.sittings.as_ref().map(|s| s.count()).filter(|&n| n > 1) {
            samples += &format!(" in {n} sittings");
        }
        let wet = r.wet.as_ref().map(|e| {
            format!(
                "{} ({}..{})",
                ms(e.median),
                ms(e.median_ci_low),
                ms(e.median_ci_high)
            )
        });
        let stability = r
            .wet
            .as_ref()
            .filter(|e| e.median > 0.0)
            .map(|e| format!("{:.2}", e.p95 / e.median));
        let mut status = status_cell(r);
        if status.chars().count() > 60 {
            status = status.chars().take(57).collect::<String>() + "...";
        }
        t.add_row([
            r.label.plugin.clone(),
            r.label.scene.clone(),
            status,
            f(r.init_ns.map(|v| v as f64)),
            f(r.cold_ns().map(|v| v as f64)),
            f(r.dry.as_ref().map(|e| e.median)),
            wet.unwrap_or_else(|| "-".into()),
            samples,
            stability.unwrap_or_else(|| "-".into()),
            f(r.readback.as_ref().map(|e| e.median)),
            r.accuracy
                .as_ref()
                .map(|a| {
                    format!(
                        "{:.3}% mae, {:.1}% px",
                        a.mae_fraction() * 100.0,
                        a.differing_share * 100.0
                    )
                })
                .unwrap_or_else(|| "-".into()),
        ]);
    }
    t
}

/// A row's status as tables show it: `ok`, and what qualifies its numbers (`ok · noisy`,
/// `ok · wrong image`).
pub fn status_cell(r: &Row) -> String {
    let mut s = r.status.clone();
    if r.wrong_image().is_some() {
        s += " · wrong image";
    }
    if r.noisy.is_some() {
        s += " · noisy";
    }
    s
}

/// One line per row whose numbers are qualified: measured under interference, or timing a
/// wrong picture.
pub fn qualified_lines(rows: &[Row]) -> Vec<String> {
    qualified(rows, usize::MAX)
}

/// [`qualified_lines`] for the terminal: a plugin's noisy rows of one kind of reason (the
/// reason, numbers aside) past 3 are one line, with their count and the first one's reason
/// (a slow stretch flags hundreds; the report lists each).
fn terminal_qualified(rows: &[Row]) -> Vec<String> {
    qualified(rows, 3)
}

/// The noisy and wrong-image lines of the rows, a plugin's noisy rows of one kind past `each`
/// in one line.
fn qualified(rows: &[Row], each: usize) -> Vec<String> {
    let kind = |why: &str| -> String {
        why.chars()
            .map(|c| if c.is_ascii_digit() { '#' } else { c })
            .collect()
    };
    let mut groups: Vec<((String, String), Vec<String>)> = Vec::new();
    let mut wrong = Vec::new();
    // A sweep point that is the render suite's row is said once, under the render row.
    for r in rows.iter().filter(|r| !r.is_reused()) {
        let what = match &r.label.setting {
            Some(s) => format!("{} / {} [{s}]", r.label.plugin, r.label.scene),
            None => format!("{} / {}", r.label.plugin, r.label.scene),
        };
        if let Some(why) = &r.noisy {
            let key = (r.label.plugin.clone(), kind(why));
            let line = format!("{what}: {why}");
            match groups.iter_mut().find(|(k, _)| *k == key) {
                Some((_, lines)) => lines.push(line),
                None => groups.push((key, vec![line])),
            }
        }
        if let Some(why) = r.wrong_image() {
            wrong.push(format!(
                "wrong image: {what}: {why} (its timings time a wrong picture; `compare` does not judge them)"
            ));
        }
    }
    let mut noisy = Vec::new();
    for ((plugin, _), lines) in groups {
        if lines.len() <= each {
            noisy.extend(lines.iter().map(|l| format!("noisy: {l}")));
        } else {
            noisy.push(format!(
                "noisy: {plugin}: {} jobs for one reason, the first {} (report.html lists each)",
                lines.len(),
                lines[0]
            ));
        }
    }
    noisy.extend(wrong);
    noisy
}

/// The tessellation table: one line per (tessellator, scene) of the `tessellate` suite.
pub fn tessellation_table(rows: &[Row]) -> comfy_table::Table {
    let mut t = table(&[
        "tessellator",
        "scene",
        "status",
        "triangles",
        "vertices",
        "cold ms",
        "ms (95% CI)",
        "skipped strokes",
    ]);
    for r in rows
        .iter()
        .filter(|r| r.label.suite == crate::measure::Suite::Tessellate)
    {
        let e = r.tessellate.as_ref();
        t.add_row([
            r.label.plugin.clone(),
            r.label.scene.clone(),
            short(&r.status),
            r.triangles
                .map(|v| v.to_string())
                .unwrap_or_else(|| "-".into()),
            r.vertices
                .map(|v| v.to_string())
                .unwrap_or_else(|| "-".into()),
            r.cold_ns
                .map(|v| ms(v as f64))
                .unwrap_or_else(|| "-".into()),
            e.map(|e| {
                format!(
                    "{} ({}..{})",
                    ms(e.median),
                    ms(e.median_ci_low),
                    ms(e.median_ci_high)
                )
            })
            .unwrap_or_else(|| "-".into()),
            counter(r, "skipped_strokes"),
        ]);
    }
    t
}

/// The fits of the scaling suite (time against primitive count), beside the thesis' figures.
pub fn fits_table(rows: &[Row]) -> comfy_table::Table {
    let mut t = table(&[
        "tessellator",
        "primitive",
        "series",
        "slope us/prim (95% CI)",
        "intercept ms (95% CI)",
        "r2",
        "us/triangle",
        "us/vertex",
        "thesis (lyon)",
    ]);
    let fits = scaling_fits(&scaling_points(rows), crate::run::gauge::SLOW_CORE);
    for f in fits
        .iter()
        .filter(|f| f.x == "primitives" && f.series != "all")
    {
        // The thesis measured its own generator's shrinking grid: compared on those terms only.
        let thesis = match f.primitive.strip_prefix("thesis-") {
            Some(kind) => THESIS_FITS
                .iter()
                .find(|(p, ..)| *p == kind)
                .map(|(_, s, i, r2)| format!("{:.3} us, {i:+.4} ms, r2 {r2}", s * 1e3))
                .unwrap_or_else(|| "-".into()),
            None => "other generator".into(),
        };
        let per = |x: &str| {
            fits.iter()
                .find(|g| g.x == x && g.plugin == f.plugin && g.primitive == f.primitive)
                .map(|g| format!("{:.4} (r2 {:.3})", g.fit.slope * 1e3, g.fit.r2))
                .unwrap_or_else(|| "-".into())
        };
        t.add_row([
            f.plugin.clone(),
            f.primitive.clone(),
            f.series.clone(),
            format!("{:.4} ± {:.4}", f.fit.slope * 1e3, f.fit.slope_ci * 1e3),
            format!("{:+.4} ± {:.4}", f.fit.intercept, f.fit.intercept_ci),
            {
                let mut r2 = format!("{:.4}", f.fit.r2);
                if let Some(r) = f.core_ratio.filter(|&r| r > crate::run::gauge::SLOW_CORE) {
                    r2 += &format!(" (core {r:.2}x)");
                }
                if !f.drew_nothing.is_empty() {
                    let n: Vec<String> = f.drew_nothing.iter().map(|n| n.to_string()).collect();
                    r2 += &format!(" (without {}: drew nothing)", n.join(", "));
                }
                r2
            },
            per("triangles"),
            per("vertices"),
            thesis,
        ]);
    }
    t
}

/// The tolerance sweep: triangles, time and measured error per tolerance.
pub fn tolerance_table(rows: &[Row]) -> comfy_table::Table {
    let mut t = table(&[
        "tessellator",
        "primitive",
        "tolerance",
        "triangles",
        "ms (95% CI)",
        "max error",
        "status",
    ]);
    for r in rows
        .iter()
        .filter(|r| r.label.suite == crate::measure::Suite::Tolerance)
    {
        let e = r.tessellate.as_ref();
        t.add_row([
            r.label.plugin.clone(),
            r.label.primitive.clone().unwrap_or_default(),
            r.label.knobs.get("tolerance").cloned().unwrap_or_default(),
            r.triangles
                .map(|v| v.to_string())
                .unwrap_or_else(|| "-".into()),
            e.map(|e| {
                format!(
                    "{} ({}..{})",
                    ms(e.median),
                    ms(e.median_ci_low),
                    ms(e.median_ci_high)
                )
            })
            .unwrap_or_else(|| "-".into()),
            r.error
                .map(|v| format!("{v:.5}"))
                .unwrap_or_else(|| "-".into()),
            short(&r.status),
        ]);
    }
    t
}

/// The per-second CPU split table.
pub fn cpu_split_table(
    by: &BTreeMap<String, Vec<crate::run::monitor::MonitorSample>>,
) -> comfy_table::Table {
    let channels = ["user", "nice", "system", "idle", "iowait", "irq", "softirq"];
    let mut header = vec!["renderer", "second"];
    header.extend(channels);
    let mut t = table(&header);
    for (plugin, samples) in by {
        for s in samples {
            let mut row = vec![plugin.clone(), format!("{:.0}", s.due_ms / 1000.0)];
            for c in channels {
                row.push(
                    s.values
                        .iter()
                        .find(|v| v.0 == c)
                        .map(|v| format!("{:.1}", v.1))
                        .unwrap_or_else(|| "-".into()),
                );
            }
            t.add_row(row);
        }
    }
    t
}

/// Per plugin: mean CPU and peak resident memory of its workers, and missed monitor
/// deadlines (printed only when monitors ran).
pub fn monitor_lines(rows: &[Row]) {
    let mut by: BTreeMap<&str, Vec<&crate::measure::records::MonitorSummary>> = BTreeMap::new();
    for r in rows {
        if let Some(m) = &r.monitor {
            by.entry(&r.label.plugin).or_default().push(m);
        }
    }
    for (plugin, ms) in by {
        let cpu: Vec<f64> = ms.iter().filter_map(|m| m.cpu_mean_pct).collect();
        let rss = ms.iter().filter_map(|m| m.rss_peak_bytes).max();
        let (samples, missed): (usize, usize) = ms
            .iter()
            .fold((0, 0), |a, m| (a.0 + m.samples, a.1 + m.missed_deadlines));
        let mut line = format!("{plugin}: monitors took {samples} samples");
        if !cpu.is_empty() {
            line += &format!(
                ", mean CPU {:.1}% of a core",
                cpu.iter().sum::<f64>() / cpu.len() as f64
            );
        }
        if let Some(b) = rss {
            line += &format!(", peak RSS {:.1} MB", b as f64 / 1048576.0);
        }
        let gpu: Vec<f64> = ms.iter().filter_map(|m| m.gpu_util_mean_pct).collect();
        if !gpu.is_empty() {
            line += &format!(
                ", mean GPU use {:.1}%",
                gpu.iter().sum::<f64>() / gpu.len() as f64
            );
        }
        if let Some(b) = ms.iter().filter_map(|m| m.gpu_mem_peak_bytes).max() {
            line += &format!(", peak GPU memory {:.1} MB", b as f64 / 1048576.0);
        }
        crate::outln!("{line}");
        if missed > 0 {
            crate::errln!("host: warning: monitors of `{plugin}` missed {missed} deadlines (sampled late by more than one period)");
        }
    }
}

/// Status counts per plugin: `resvg: 7 ok, 1 error`.
pub fn status_counts(rows: &[Row]) -> Vec<String> {
    let mut by_plugin: BTreeMap<&str, BTreeMap<&str, usize>> = BTreeMap::new();
    for r in rows {
        *by_plugin
            .entry(&r.label.plugin)
            .or_default()
            .entry(r.status_kind.as_str())
            .or_default() += 1;
    }
    by_plugin
        .into_iter()
        .map(|(p, counts)| {
            let parts: Vec<String> = counts
                .into_iter()
                .map(|(k, n)| format!("{n} {k}"))
                .collect();
            format!("{p}: {}", parts.join(", "))
        })
        .collect()
}

impl Reporter for TerminalReporter {
    fn event(&mut self, event: &Event<'_>) {
        match event {
            Event::RunStarted { jobs, .. } => {
                self.total = *jobs;
                self.bar.set_length(*jobs as u64)
            }
            Event::Remeasuring { jobs, why } => {
                self.total += jobs;
                self.bar.set_length(self.total as u64);
                self.bar
                    .suspend(|| crate::errln!("host: measuring again ({why}): {jobs} rows"));
            }
            Event::JobStarted { title, .. } => self.bar.set_message(title.clone()),
            Event::JobFinished { row } => {
                self.done += 1;
                if self.lines {
                    let line = job_line(row, self.done, self.total);
                    self.bar.suspend(|| crate::outln!("{line}"));
                }
                self.bar.inc(1)
            }
            // The tables at the end show the final rows.
            Event::Rejudged { .. } => {}
            Event::Monitored { row, samples } => {
                if let Some((scene, by)) = &mut self.cpu_table {
                    if &row.label.scene == scene && row.label.suite == crate::measure::Suite::Render
                    {
                        by.entry(row.label.plugin.clone())
                            .or_default()
                            .extend(samples.iter().filter(|s| s.monitor == "sys").cloned());
                    }
                }
            }
            Event::MonitorStopped { message } | Event::Warned { message } => {
                self.bar.suspend(|| crate::errln!("host: {message}"));
            }
            Event::WorkerLost { plugin, reason } => {
                self.bar.suspend(|| {
                    crate::errln!("host: worker of `{plugin}` lost: {reason}; restarting")
                });
            }
            Event::RunFinished { rows, interrupted } => {
                self.bar.finish_and_clear();
                if !self.tables {
                    for line in status_counts(rows) {
                        crate::outln!("{line}");
                    }
                    return;
                }
                for t in result_tables(rows) {
                    if !t.caption.is_empty() {
                        crate::outln!("{}", t.caption);
                    }
                    crate::outln!("{}", t.table);
                }
                for line in status_counts(rows) {
                    crate::outln!("{line}");
                }
                for line in wall_line(rows).into_iter().chain(machine_line(rows)) {
                    crate::outln!("{line}");
                }
                for line in terminal_qualified(rows) {
                    crate::outln!("{line}");
                }
                for line in identical_settings(&sweep_points(rows)) {
                    crate::outln!("{line}");
                }
                monitor_lines(rows);
                if let Some((scene, by)) = &self.cpu_table {
                    crate::outln!("CPU split per second while rendering {scene} (% of all cores, from /proc/stat)");
                    crate::outln!("{}", cpu_split_table(by));
                }
                if *interrupted {
                    crate::outln!("interrupted: {} jobs finished", rows.len());
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measure::{JobLabel, Status, Suite};

    #[test]
    fn a_plugins_many_rows_noisy_for_one_reason_are_one_terminal_line() {
        let row = |k: u64, plugin: &str, why: String| {
            let label = JobLabel::for_test(k, plugin, &format!("s{k}.svg"), Suite::Render);
            let mut r = Row::failed(label, &Status::Ok, None);
            r.noisy = Some(why);
            r
        };
        let slow = |r: f64| format!("the worker's core was slow: it took {r:.2}x");
        let mut rows: Vec<Row> = (0..5)
            .map(|k| row(k, "lyon", slow(1.3 + k as f64)))
            .collect();
        rows.push(row(5, "resvg", slow(1.5)));
        rows.push(row(6, "lyon", "other processes used 80% of a core".into()));
        let lines = terminal_qualified(&rows);
        assert_eq!(lines.len(), 3, "{lines:#?}");
        assert_eq!(
            lines[0],
            "noisy: lyon: 5 jobs for one reason, the first lyon / s0.svg: the worker's core was \
             slow: it took 1.30x (report.html lists each)"
        );
        assert!(lines[1].starts_with("noisy: resvg / s5.svg: "));
        assert!(lines[2].starts_with("noisy: lyon / s6.svg: other processes"));
        // The report lists every row.
        assert_eq!(qualified_lines(&rows).len(), 7);
    }
}
