//! The small commands: `list`, `scenes`, `generate`, `compare`.

use anyhow::{Context, Result};

use crate::cli::*;
use crate::run::plan;
use crate::scene::generate::{self, GenerateOptions};
use crate::suite::options::*;

pub(crate) fn parse_fraction(s: &str) -> Result<f64, String> {
    let v = match s.strip_suffix('%') {
        Some(p) => p.trim().parse::<f64>().map(|v| v / 100.0),
        None => s.trim().parse::<f64>(),
    }
    .map_err(|_| format!("`{s}` is not a fraction (5% or 0.05)"))?;
    if !(v > 0.0 && v < 10.0) {
        return Err(format!("{s} is outside 0 < t < 1000%"));
    }
    Ok(v)
}

pub(crate) fn compare_runs(args: &CompareArgs) -> Result<crate::suite::Outcome> {
    let old = crate::report::resolve_run(&args.old, &args.results)?;
    let new = crate::report::resolve_run(&args.new, &args.results)?;
    let (mut old_rows, old_info) = crate::report::compare::read_run(&old)?;
    let (mut new_rows, new_info) = crate::report::compare::read_run(&new)?;
    for (rows, also) in [
        (&mut old_rows, &args.also_old),
        (&mut new_rows, &args.also_new),
    ] {
        for dir in also {
            let dir = crate::report::resolve_run(dir, &args.results)?;
            let (more, _) = crate::report::compare::read_run(&dir)?;
            crate::report::compare::join_sittings(rows, more);
        }
    }
    let caveats = crate::report::compare::caveats(&old_info, &new_info);
    let th = crate::report::compare::Thresholds {
        time: args.threshold,
        accuracy_pct: args.accuracy_threshold,
        resamples: crate::analyze::BOOTSTRAP_RESAMPLES,
        judge_noisy: args.judge_noisy,
        raw_speed: args.raw_speed,
    };
    let c = crate::report::compare::compare(&old_rows, &new_rows, th);
    if args.json {
        let doc = crate::report::compare::to_json(&c, th, &old, &new, &caveats);
        crate::outln!("{}", serde_json::to_string_pretty(&doc)?);
    } else {
        for c in &caveats {
            crate::errln!("host: warning: {c}");
        }
        crate::out!("{}", crate::report::compare::render(&c, th, args.all));
    }
    if let Some(path) = &args.report {
        let text = crate::report::compare::render(&c, th, false);
        let svg =
            crate::report::suitecharts::compare_chart(&c, th.time).map_err(anyhow::Error::msg)?;
        crate::report::html::Page::new(
            &new_info,
            &format!("vgpu-bench compare {} -> {}", old.display(), new.display()),
        )
        .lines(&caveats)
        .heading("What changed")
        .pre(&text)
        .svg(&svg)
        .write_to(path)
        .with_context(|| format!("cannot write {}", path.display()))?;
    }
    if let Some(path) = &args.csv {
        crate::report::compare::write_csv(path, &c, th)
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok(if c.regressed() {
        crate::suite::Outcome::Regressed
    } else {
        crate::suite::Outcome::Done
    })
}

pub(crate) fn generate_files(args: &GenerateArgs) -> Result<()> {
    let one = args.counts.len() == 1 && args.out.extension().is_some();
    if !one {
        std::fs::create_dir_all(&args.out)
            .with_context(|| format!("cannot create {}", args.out.display()))?;
    }
    for &n in &args.counts {
        let options = GenerateOptions {
            kind: args.kind,
            count: n,
            seed: args.seed,
            size: args.size,
            scale: args.scale,
            layout: args.layout,
        };
        let path = if one {
            args.out.clone()
        } else {
            args.out.join(format!("{}-{n}.svg", args.kind.name()))
        };
        std::fs::write(&path, generate::generate(&options))
            .with_context(|| format!("cannot write {}", path.display()))?;
        crate::outln!("{}", path.display());
    }
    Ok(())
}

/// A knob as `host list --json` writes it.
fn knob_json(k: &vgpu_plugin_api::KnobSpec) -> serde_json::Value {
    serde_json::json!({
        "name": k.name.as_str(),
        "default": crate::suite::standard::knob_default_text(&k.kind),
        "values": knob_range(&k.kind),
        "doc": k.doc.as_str(),
    })
}

/// `host list --json`: every plugin found, every file refused, the system renderers not built.
fn list_json(reg: &crate::load::Registry) -> serde_json::Value {
    use serde_json::json;
    let mut plugins = Vec::new();
    for p in &reg.plugins {
        let file = p.path.display().to_string();
        if let Some(r) = &p.renderer {
            plugins.push(json!({
                "name": r.name.as_str(),
                "role": "renderer",
                "kind": r.kind.name(),
                "input": r.input.name(),
                "version": r.version.as_str(),
                "file": file,
                "features": r.features.names(),
                "knobs": r.knobs.iter().map(knob_json).collect::<Vec<_>>(),
            }));
        }
        if let Some(t) = &p.tessellator {
            plugins.push(json!({
                "name": t.name.as_str(),
                "role": "tessellator",
                "kind": "cpu",
                "input": "scene",
                "version": t.version.as_str(),
                "file": file,
                "fill": t.fill,
                "stroke": t.stroke,
                "knobs": t.knobs.iter().map(knob_json).collect::<Vec<_>>(),
            }));
        }
        if let Some(m) = &p.monitor {
            plugins.push(json!({
                "name": m.name.as_str(),
                "role": "monitor",
                "version": m.version.as_str(),
                "file": file,
                "channels": m.channels.iter().map(|c| c.as_str()).collect::<Vec<_>>(),
                "default_hz": m.default_hz,
            }));
        }
    }
    let refused: Vec<_> = reg
        .refused
        .iter()
        .map(|r| json!({ "file": r.path, "error": r.error.to_string() }))
        .collect();
    let not_built: Vec<_> = crate::load::discover::system_plugins()
        .into_iter()
        .filter(|p| !p.built)
        .map(|p| json!({ "name": p.name, "apt": p.apt.split_whitespace().collect::<Vec<_>>() }))
        .collect();
    json!({
        "schema": "vgpu-bench/list",
        "schema_version": crate::report::SCHEMA_VERSION,
        "plugins": plugins,
        "refused": refused,
        "not_built": not_built,
    })
}

pub(crate) fn list(plugin_args: &PluginArgs, args: &ListArgs, verbose: bool) -> Result<()> {
    let reg = plugin_args.registry(&[]);
    if args.json {
        crate::outln!("{}", serde_json::to_string_pretty(&list_json(&reg))?);
        return Ok(());
    }
    let mut t = crate::report::terminal::new_table();
    t.set_header(["name", "role", "kind", "input", "version", "file"]);
    for p in &reg.plugins {
        let file = p.path.display().to_string();
        if let Some(r) = &p.renderer {
            t.add_row([
                r.name.to_string(),
                "renderer".into(),
                r.kind.name().into(),
                r.input.name().into(),
                r.version.to_string(),
                file.clone(),
            ]);
        }
        if let Some(tess) = &p.tessellator {
            t.add_row([
                tess.name.to_string(),
                "tessellator".into(),
                "cpu".into(),
                "scene".into(),
                tess.version.to_string(),
                file.clone(),
            ]);
        }
        if let Some(m) = &p.monitor {
            t.add_row([
                m.name.to_string(),
                "monitor".into(),
                "-".into(),
                "-".into(),
                m.version.to_string(),
                file.clone(),
            ]);
        }
    }
    if reg.plugins.is_empty() {
        crate::outln!("no plugins found (build them with `cargo build --release --workspace`)");
    } else {
        crate::outln!("{t}");
    }
    if verbose {
        for p in &reg.plugins {
            if let Some(r) = &p.renderer {
                crate::outln!("\n{} features: {}", r.name, r.features);
                for k in r.knobs.iter() {
                    crate::outln!(
                        "  knob {} = {} ({})  {}",
                        k.name,
                        k.kind.default_value(),
                        knob_range(&k.kind),
                        k.doc
                    );
                }
            }
            if let Some(tess) = &p.tessellator {
                crate::outln!(
                    "\n{} tessellates: fill {}, stroke {}",
                    tess.name,
                    tess.fill,
                    tess.stroke
                );
                for k in tess.knobs.iter() {
                    crate::outln!(
                        "  knob {} = {} ({})  {}",
                        k.name,
                        k.kind.default_value(),
                        knob_range(&k.kind),
                        k.doc
                    );
                }
            }
            if let Some(m) = &p.monitor {
                let channels: Vec<&str> = m.channels.iter().map(|c| c.as_str()).collect();
                crate::outln!(
                    "\n{} monitors: {} (suggested {} Hz: --monitor {}={}hz)",
                    m.name,
                    channels.join(", "),
                    m.default_hz,
                    m.name,
                    m.default_hz
                );
            }
        }
    }
    for r in &reg.refused {
        crate::outln!("refused: {}: {}", r.path.display(), r.error);
    }
    let not_built: Vec<_> = crate::load::discover::system_plugins()
        .into_iter()
        .filter(|p| !p.built)
        .collect();
    if !not_built.is_empty() {
        let names: Vec<&str> = not_built.iter().map(|p| p.name.as_str()).collect();
        let mut apt: Vec<&str> = not_built
            .iter()
            .flat_map(|p| p.apt.split_whitespace())
            .collect();
        apt.sort();
        apt.dedup();
        crate::outln!(
            "not built: {} (apt-get install -y {}, then host/contrib/build-system-plugins.sh; see README, More renderers)",
            names.join(", "),
            apt.join(" ")
        );
    }
    Ok(())
}

pub(crate) fn knob_range(kind: &vgpu_plugin_api::KnobKind) -> String {
    use vgpu_plugin_api::KnobKind as K;
    match kind {
        K::Bool { .. } => "on/off".into(),
        K::Int { choices, .. } => choices
            .iter()
            .map(|c| c.to_string())
            .collect::<Vec<_>>()
            .join("/"),
        K::Float { min, max, .. } => format!("{min} ..= {max}"),
        K::Choice { choices, .. } => choices
            .iter()
            .map(|c| c.to_string())
            .collect::<Vec<_>>()
            .join("/"),
    }
}

/// `host scenes --json`.
fn scenes_json(entries: &[plan::SceneEntry]) -> serde_json::Value {
    use serde_json::json;
    let scenes: Vec<_> = entries
        .iter()
        .map(|e| match &e.loaded {
            Ok(s) => json!({
                "name": e.name,
                "path": e.path,
                "status": "ok",
                "width": s.scene.width,
                "height": s.scene.height,
                "paths": s.scene.paths.len(),
                "commands": s.scene.commands.len(),
                "features": s.scene.features.names(),
            }),
            Err(err) => json!({
                "name": e.name,
                "path": e.path,
                "status": "error",
                "error": err.to_string(),
            }),
        })
        .collect();
    json!({
        "schema": "vgpu-bench/scenes",
        "schema_version": crate::report::SCHEMA_VERSION,
        "scenes": scenes,
    })
}

pub(crate) fn scenes(args: &ScenesArgs) -> Result<()> {
    let files = plan::scene_files(&args.scenes.roots()?);
    let entries = plan::load_scenes(&files, &args.scenes.options());
    if args.json {
        crate::outln!("{}", serde_json::to_string_pretty(&scenes_json(&entries))?);
        return Ok(());
    }
    let mut t = crate::report::terminal::new_table();
    let mut header = vec!["scene", "size", "paths", "commands", "status"];
    if args.features {
        header.push("features");
    }
    t.set_header(header);
    for e in &entries {
        let mut row = match &e.loaded {
            Ok(s) => vec![
                e.name.clone(),
                format!("{} x {}", s.scene.width, s.scene.height),
                s.scene.paths.len().to_string(),
                s.scene.commands.len().to_string(),
                "ok".to_string(),
            ],
            Err(err) => vec![
                e.name.clone(),
                "-".into(),
                "-".into(),
                "-".into(),
                format!("error: {err}"),
            ],
        };
        if args.features {
            row.push(
                e.loaded
                    .as_ref()
                    .map(|s| s.scene.features.to_string())
                    .unwrap_or_default(),
            );
        }
        t.add_row(row);
    }
    crate::outln!("{t}");
    Ok(())
}
