//! `report.html`: one self-contained page per run (no external files, no scripts): what ran
//! where, the result tables the terminal prints, the plots inline, and the images (each
//! output beside its diff against the reference) embedded as data URIs.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use base64::Engine as _;

use crate::measure::Row;
use crate::report::RunInfo;

/// Text made safe for HTML element content and attribute values.
fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A comfy table as an HTML table (its header and cells, as text).
fn table_html(t: &comfy_table::Table) -> String {
    let mut out = String::from("<table>\n");
    if let Some(h) = t.header() {
        out += "<tr>";
        for c in h.cell_iter() {
            let _ = write!(out, "<th>{}</th>", esc(&c.content()));
        }
        out += "</tr>\n";
    }
    for r in t.row_iter() {
        out += "<tr>";
        for c in r.cell_iter() {
            let _ = write!(out, "<td>{}</td>", esc(&c.content()));
        }
        out += "</tr>\n";
    }
    out + "</table>\n"
}

/// A list of key/value pairs as a two-column table.
fn pairs_html(pairs: &[(&str, String)]) -> String {
    let mut out = String::from("<table class=\"kv\">\n");
    for (k, v) in pairs {
        let _ = writeln!(out, "<tr><th>{}</th><td>{}</td></tr>", esc(k), esc(v));
    }
    out + "</table>\n"
}

fn png_data_uri(path: &Path) -> Option<String> {
    let bytes = std::fs::read(path).ok()?;
    Some(format!(
        "data:image/png;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(bytes)
    ))
}

const STYLE: &str = "body{font:14px/1.4 system-ui,sans-serif;margin:2em;color:#222}\
h1{font-size:1.5em}h2{font-size:1.2em;margin-top:2em;border-bottom:1px solid #ccc}\
table{border-collapse:collapse;margin:.5em 0}th,td{border:1px solid #ddd;padding:2px 6px;\
text-align:left;font-variant-numeric:tabular-nums}th{background:#f4f4f4}\
.kv th{width:12em}figure{display:inline-block;margin:.5em;vertical-align:top}\
figure.out img{width:384px}figure.diff img{width:1536px}summary{cursor:pointer}\
.heat{display:inline-block;width:8em;height:.8em;vertical-align:middle;border:1px solid #999;\
background:linear-gradient(90deg,#fff,#ffeda0 25%,#feb24c 50%,#f03b20 75%,#800026)}\
figure img{max-width:100%;border:1px solid #ddd;background:\
repeating-conic-gradient(#eee 0 25%,#fff 0 50%) 0 0/16px 16px}\
figcaption{font-size:12px;color:#555;max-width:32em}.plot svg{max-width:100%;height:auto}\
.bad{color:#a00}table{display:block;max-width:100%;overflow-x:auto}\
@media (max-width:700px){body{margin:.6em}figure.out img{width:100%}}";

/// The page's head, title and the run's facts: state, times, host, command, machine, host
/// cost and the plugins.
/// The page's start: its head and title.
fn open(title: &str) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\
         <title>{title}</title><style>{STYLE}</style></head><body>\n\
         <h1>{title}</h1>\n",
        title = esc(title)
    )
}

/// The run's facts (state, times, host, command, machine, host cost) and its plugins.
fn facts(info: &RunInfo) -> String {
    let mut h = String::new();
    let m = &info.machine;
    h += &pairs_html(&[
        ("state", info.state.clone()),
        ("started", info.started.clone()),
        (
            "finished",
            info.finished.clone().unwrap_or_else(|| "-".into()),
        ),
        (
            "host",
            format!(
                "{} (plugin-api {}){}",
                info.host_version,
                info.abi_version,
                info.git_revision
                    .as_ref()
                    .map(|r| format!(", git {r}"))
                    .unwrap_or_default()
            ),
        ),
        ("command", info.command.join(" ")),
        (
            "machine",
            format!(
                "{}, {} logical CPUs, {:.1} GiB, {} (kernel {})",
                m.cpu,
                m.logical_cpus,
                m.memory_bytes as f64 / (1u64 << 30) as f64,
                m.os,
                m.kernel
            ),
        ),
    ]);
    if let Some(cost) = &info.host_cost {
        let _ = writeln!(h, "<p>{}</p>", esc(&cost.line()));
    }

    h += "<h2>Plugins</h2>\n<table><tr><th>name</th><th>role</th><th>version</th><th>kind</th>\
          <th>input</th><th>device</th><th>file</th></tr>\n";
    for p in &info.plugins {
        let device: Vec<String> = p.device.iter().map(|(k, v)| format!("{k}: {v}")).collect();
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            esc(&p.name),
            esc(&p.role),
            esc(&p.version),
            esc(&p.kind),
            esc(&p.input),
            esc(&device.join(", ")),
            esc(&p.path.display().to_string())
        );
    }
    h += "</table>\n";
    h
}

/// A report page built section by section: the run's facts first, then whatever the suite
/// adds; [`Page::write`] makes it `report.html`.
pub struct Page {
    h: String,
    /// The run's facts, written at the end: the page opens with its results.
    facts: String,
}

impl Page {
    /// A page titled `title`: one line on the machine, the sections, then the run's facts.
    pub fn new(info: &RunInfo, title: &str) -> Page {
        let mut h = open(title);
        let _ = writeln!(
            h,
            "<p>{}, {} logical CPUs; {} (the run's facts are at the end)</p>",
            esc(&info.machine.cpu),
            info.machine.logical_cpus,
            esc(&info.state)
        );
        Page {
            h,
            facts: facts(info),
        }
    }

    /// A section heading.
    pub fn heading(&mut self, title: &str) -> &mut Page {
        let _ = writeln!(self.h, "<h2>{}</h2>", esc(title));
        self
    }

    /// A paragraph of text.
    pub fn text(&mut self, text: &str) -> &mut Page {
        let _ = writeln!(self.h, "<p>{}</p>", esc(text));
        self
    }

    /// Lines of text, one per line.
    pub fn lines(&mut self, lines: &[String]) -> &mut Page {
        if !lines.is_empty() {
            self.h += "<p>";
            for l in lines {
                let _ = write!(self.h, "{}<br>", esc(l));
            }
            self.h += "</p>\n";
        }
        self
    }

    /// Preformatted text (a terminal table as it prints).
    pub fn pre(&mut self, text: &str) -> &mut Page {
        let _ = writeln!(self.h, "<pre>{}</pre>", esc(text));
        self
    }

    /// An SVG document, inline (the host's own plots).
    pub fn svg(&mut self, svg: &str) -> &mut Page {
        if let Some(i) = svg.find("<svg") {
            let _ = writeln!(self.h, "<div class=\"plot\">{}</div>", &svg[i..]);
        }
        self
    }

    /// Writes the page as `path`.
    pub fn write_to(&mut self, path: &Path) -> std::io::Result<()> {
        self.h += "<h2>Run</h2>\n";
        self.h += &std::mem::take(&mut self.facts);
        self.h += "</body></html>\n";
        std::fs::write(path, &self.h)
    }

    /// A table.
    pub fn table(&mut self, t: &comfy_table::Table) -> &mut Page {
        self.h += &table_html(t);
        self
    }

    /// A table folded under a summary line.
    pub fn folded_table(&mut self, summary: &str, t: &comfy_table::Table) -> &mut Page {
        let _ = writeln!(self.h, "<details><summary>{}</summary>", esc(summary));
        self.h += &table_html(t);
        self.h += "</details>\n";
        self
    }

    /// Every SVG plot under `run_dir/plots`, inline, under a "Plots" heading.
    pub fn plots(&mut self, run_dir: &Path) -> &mut Page {
        self.h += &plots_html(run_dir);
        self
    }

    /// A PNG, embedded, with its caption; `wide` for a reference | mask | heat | output
    /// strip, whose heat map runs from 0 to `heat_max` levels (drawn as a scale bar).
    pub fn figure(&mut self, png: &Path, caption: &str, heat_max: Option<u8>) -> &mut Page {
        if let Some(uri) = png_data_uri(png) {
            let _ = writeln!(
                self.h,
                "<figure class=\"{class}\"><img src=\"{uri}\" alt=\"{c}\"><figcaption>{c}{scale}</figcaption></figure>",
                class = if heat_max.is_some() { "diff" } else { "out" },
                c = esc(caption),
                scale = heat_max.map(heat_scale).unwrap_or_default()
            );
        }
        self
    }

    /// Writes the page as `run_dir/report.html`; returns its path.
    pub fn write(&mut self, run_dir: &Path) -> std::io::Result<PathBuf> {
        self.h += "</body></html>\n";
        let path = run_dir.join("report.html");
        std::fs::write(&path, &self.h)?;
        Ok(path)
    }
}

/// The most images a run's page embeds (the rest stay in `images/`, and the page says how
/// many).
pub const MAX_IMAGES: usize = 60;

/// What the four panels of a diff strip are.
pub const DIFF_LEGEND: &str = "reference | mask (red: a channel more than 1 off, grey: less, white: equal) | heat map of each pixel's largest channel difference (white: none, to dark red: the image's largest) | output";

/// A diff strip's heat scale bar, as HTML: 0 to `max` levels of 255.
fn heat_scale(max: u8) -> String {
    format!("<br>heat: 0 <span class=\"heat\"></span> {max} of 255")
}

/// A diff's figures, for a caption.
pub fn diff_figures(a: &crate::analyze::image::ImageDiff) -> String {
    format!(
        "{:.3}% mean error, {:.2}% of pixels more than 1 off, {:.3}% visibly off, largest difference {}",
        a.mae_fraction() * 100.0,
        a.differing_share * 100.0,
        a.large_share() * 100.0,
        a.max_channel
    )
}

/// The plots under `run_dir/plots`, inline (empty when there are none).
fn plots_html(run_dir: &Path) -> String {
    let mut h = String::new();
    let mut plots: Vec<PathBuf> = std::fs::read_dir(run_dir.join("plots"))
        .map(|d| {
            d.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "svg"))
                .collect()
        })
        .unwrap_or_default();
    plots.sort();
    if !plots.is_empty() {
        h += "<h2>Plots</h2>\n";
        for p in plots {
            if let Ok(svg) = std::fs::read_to_string(&p) {
                // The plots are the host's own SVG; the XML declaration is not allowed inline.
                let body = svg.find("<svg").map(|i| &svg[i..]).unwrap_or("");
                let _ = writeln!(h, "<div class=\"plot\">{body}</div>");
            }
        }
    }
    h
}

/// Writes `report.html` into `run_dir`; returns its path.
pub fn write_report(run_dir: &Path, info: &RunInfo, rows: &[Row]) -> std::io::Result<PathBuf> {
    let mut h = open(&format!("vgpu-bench run {}", info.run_id));
    // The answer first: the per-scene summary, then the run's facts and the details.
    let (summary, tables): (Vec<_>, Vec<_>) = crate::report::terminal::result_tables(rows)
        .into_iter()
        .partition(|t| t.title == "Summary");
    let _ = writeln!(
        h,
        "<p>{}, {} logical CPUs; {}</p>",
        esc(&info.machine.cpu),
        info.machine.logical_cpus,
        esc(&info.state)
    );
    for t in &summary {
        let _ = writeln!(h, "<h2>{}</h2>", esc(t.title));
        if !t.caption.is_empty() {
            let _ = writeln!(h, "<p>{}</p>", esc(&t.caption));
        }
        h += &table_html(&t.table);
    }
    h += "<p>";
    // Each renderer's counts, linked to the rows behind them: the jobs not measured, and the
    // rows measured under interference or timing a wrong image.
    let qualified_plugins: std::collections::BTreeSet<&str> = rows
        .iter()
        .filter(|r| r.noisy.is_some() || r.wrong_image().is_some())
        .map(|r| r.label.plugin.as_str())
        .collect();
    for line in crate::report::terminal::status_counts(rows) {
        let plugin = line.split(':').next().unwrap_or("");
        let mut links = String::new();
        if line.split(", ").any(|part| !part.ends_with(" ok")) {
            links += " <a href=\"#not-measured\">not measured</a>";
        }
        if qualified_plugins.contains(plugin) {
            links += " <a href=\"#qualified\">noisy or wrong image</a>";
        }
        let _ = write!(h, "{}{links}<br>", esc(&line));
    }
    h += "</p>\n";
    let identical =
        crate::report::sweep::identical_settings(&crate::report::sweep::sweep_points(rows));
    if !identical.is_empty() {
        h += "<p>";
        for line in identical {
            let _ = write!(h, "{}<br>", esc(&line));
        }
        h += "</p>\n";
    }
    let qualified = crate::report::terminal::qualified_lines(rows);
    if !qualified.is_empty() {
        let _ = write!(
            h,
            "<h2 id=\"qualified\">Qualified numbers</h2>\n<details><summary>{} rows measured under interference or timing a wrong image</summary>\n<p>",
            qualified.len()
        );
        for line in qualified {
            let _ = write!(h, "{}<br>", esc(&line));
        }
        h += "</p></details>\n";
    }
    h += "<h2>Run</h2>\n";
    h += &facts(info);
    if let Some(line) = crate::report::summary::machine_line(rows) {
        let _ = writeln!(h, "<p>{}</p>", esc(&line));
    }

    for t in tables {
        let _ = writeln!(h, "<h2>{}</h2>", esc(t.title));
        if !t.caption.is_empty() {
            let _ = writeln!(h, "<p>{}</p>", esc(&t.caption));
        }
        h += &table_html(&t.table);
    }

    let failed: Vec<&Row> = rows.iter().filter(|r| !r.is_ok()).collect();
    if !failed.is_empty() {
        let mut kinds: std::collections::BTreeMap<&str, usize> = Default::default();
        for r in &failed {
            *kinds.entry(r.status_kind.as_str()).or_default() += 1;
        }
        let kinds: Vec<String> = kinds.iter().map(|(k, n)| format!("{n} {k}")).collect();
        let _ = write!(
            h,
            "<h2 id=\"not-measured\">Not measured</h2>\n<details><summary>{} jobs: {}</summary>\n\
             <table><tr><th>plugin</th><th>scene</th><th>suite</th><th>status</th></tr>\n",
            failed.len(),
            esc(&kinds.join(", "))
        );
        for r in failed {
            let _ = writeln!(
                h,
                "<tr><td>{}</td><td>{}</td><td>{}</td><td class=\"bad\">{}</td></tr>",
                esc(&r.label.plugin),
                esc(&r.label.scene),
                esc(r.label.suite.as_str()),
                esc(&r.status)
            );
        }
        h += "</table></details>\n";
    }

    h += &plots_html(run_dir);

    let mut images: Vec<&Row> = rows
        .iter()
        .filter(|r| r.label.suite == crate::measure::Suite::Render && r.image.is_some())
        .collect();
    // A large run's page stays a few MB: the diffs first (worst error first), then the other
    // frames, up to MAX_IMAGES; the rest are only in images/.
    let diff_of = |r: &Row| {
        r.image
            .as_deref()
            .is_some_and(|i| run_dir.join(i).with_extension("diff.png").is_file())
    };
    images.sort_by(|a, b| {
        let e = |r: &Row| r.accuracy.as_ref().map_or(0.0, |a| a.mae);
        diff_of(b).cmp(&diff_of(a)).then(e(b).total_cmp(&e(a)))
    });
    let left_out = images.len().saturating_sub(MAX_IMAGES);
    images.truncate(MAX_IMAGES);
    if !images.is_empty() {
        let _ = writeln!(
            h,
            "<h2>Images</h2>\n<p>The last frame of each render job; where the host wrote one, \
             the diff against the reference instead: {}.{}</p>",
            esc(DIFF_LEGEND),
            if left_out > 0 {
                format!(
                    " The {MAX_IMAGES} shown are the diffs, worst first, then the frames with \
                     the largest error; {left_out} more are only in images/."
                )
            } else {
                String::new()
            }
        );
        for r in images {
            let rel = r.image.as_deref().expect("filtered");
            let out = run_dir.join(rel);
            let diff = out.with_extension("diff.png");
            let (shown, class) = if diff.is_file() {
                (&diff, "diff")
            } else {
                (&out, "out")
            };
            let Some(uri) = png_data_uri(shown) else {
                continue;
            };
            let error = r
                .accuracy
                .as_ref()
                .map(|a| format!(": {}", diff_figures(a)))
                .unwrap_or_default();
            let scale = match (&r.accuracy, class) {
                (Some(a), "diff") => heat_scale(a.max_channel),
                _ => String::new(),
            };
            let _ = writeln!(
                h,
                "<figure class=\"{class}\"><img src=\"{uri}\" alt=\"{alt}\"><figcaption>{alt}{error}{scale}</figcaption></figure>",
                alt = esc(&format!("{} / {}", r.label.plugin, r.label.scene)),
                error = esc(&error)
            );
        }
    }
    h += "</body></html>\n";
    let path = run_dir.join("report.html");
    std::fs::write(&path, h)?;
    Ok(path)
}
