//! `host check-plugin PATH`: a renderer author's contract check. The file is loaded as `host
//! list` loads it (every load refusal is one failed check), then run through the ordinary
//! render suite, in a worker like any other, on one tiny scene per feature: each declared
//! feature must render close to the reference, undeclared ones must be refused by the host
//! (skipped), and a crash, panic, error, wrong pixel buffer or timeout is a failed check.
//! Tessellators get the tessellate suite on the same scenes.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context, Result};

use crate::load::Registry;

/// One tiny scene per feature (or feature group), 64 x 64 CSS px, in the plainest syntax
/// (`#rrggbb` colours, absolute coordinates) so that a young parser can read them.
const SCENES: &[(&str, &str)] = &[
    (
        "fill-nonzero",
        r##"<rect x="8" y="12" width="44.5" height="36.25" fill="#cc3300"/>"##,
    ),
    (
        "fill-evenodd",
        r##"<path d="M32 4 L50 60 L4 24 L60 24 L14 60 Z" fill="#330066" fill-rule="evenodd"/>"##,
    ),
    (
        "stroke",
        r##"<path d="M8 56 L24 8 L40 56 L56 8" fill="none" stroke="#003366" stroke-width="4"/>"##,
    ),
    (
        "stroke-dash",
        r##"<path d="M8 32 C20 4 44 60 56 32" fill="none" stroke="#003366" stroke-width="3" stroke-dasharray="6 3" stroke-dashoffset="2"/>"##,
    ),
    (
        "join-round",
        r##"<path d="M8 56 L32 8 L56 56" fill="none" stroke="#006633" stroke-width="8" stroke-linejoin="round"/>"##,
    ),
    (
        "join-bevel",
        r##"<path d="M8 56 L32 8 L56 56" fill="none" stroke="#006633" stroke-width="8" stroke-linejoin="bevel"/>"##,
    ),
    (
        "join-miter-clip",
        r##"<path d="M8 56 L32 8 L56 56" fill="none" stroke="#006633" stroke-width="8" stroke-linejoin="miter-clip" stroke-miterlimit="1.5"/>"##,
    ),
    (
        "cap-round",
        r##"<path d="M12 32 L52 32" stroke="#663300" stroke-width="10" stroke-linecap="round"/>"##,
    ),
    (
        "cap-square",
        r##"<path d="M12 32 L52 32" stroke="#663300" stroke-width="10" stroke-linecap="square"/>"##,
    ),
    (
        "linear-gradient",
        r##"<defs><linearGradient id="g" x1="0" x2="1"><stop offset="0" stop-color="#ff0000"/><stop offset="1" stop-color="#0000ff"/></linearGradient></defs><rect x="4" y="4" width="56" height="56" fill="url(#g)"/>"##,
    ),
    (
        "radial-gradient",
        r##"<defs><radialGradient id="g" fx="0.3" fy="0.3"><stop offset="0" stop-color="#ffffff"/><stop offset="1" stop-color="#003366"/></radialGradient></defs><circle cx="32" cy="32" r="28" fill="url(#g)"/>"##,
    ),
    (
        "spread-reflect",
        r##"<defs><linearGradient id="g" x1="0.4" x2="0.6" spreadMethod="reflect"><stop offset="0" stop-color="#006633"/><stop offset="1" stop-color="#99ff99"/></linearGradient></defs><rect x="4" y="4" width="56" height="56" fill="url(#g)"/>"##,
    ),
    (
        "spread-repeat",
        r##"<defs><radialGradient id="g" r="0.2" spreadMethod="repeat"><stop offset="0" stop-color="#ff8800"/><stop offset="1" stop-color="#442200"/></radialGradient></defs><rect x="4" y="4" width="56" height="56" fill="url(#g)"/>"##,
    ),
    (
        "group-opacity",
        r##"<g opacity="0.5"><rect x="8" y="8" width="32" height="32" fill="#cc0000"/><rect x="24" y="24" width="32" height="32" fill="#0000cc"/></g>"##,
    ),
    (
        "clip-path",
        r##"<defs><clipPath id="c"><circle cx="32" cy="32" r="20"/></clipPath></defs><rect x="4" y="4" width="56" height="56" fill="#00aa66" clip-path="url(#c)"/>"##,
    ),
    (
        "mask",
        r##"<defs><mask id="m"><rect x="0" y="0" width="64" height="32" fill="white"/><rect x="0" y="32" width="64" height="32" fill="#666666"/></mask></defs><circle cx="32" cy="32" r="26" fill="#aa00aa" mask="url(#m)"/>"##,
    ),
    (
        "blend-multiply",
        r##"<rect x="4" y="4" width="40" height="40" fill="#00ccff"/><g style="mix-blend-mode:multiply"><circle cx="40" cy="40" r="20" fill="#ffcc00"/></g>"##,
    ),
    (
        "image",
        r##"<image x="8" y="8" width="48" height="48" href="check-image.png"/>"##,
    ),
    (
        "pattern",
        r##"<defs><pattern id="p" width="8" height="8" patternUnits="userSpaceOnUse"><rect width="4" height="4" fill="#333333"/></pattern></defs><rect x="4" y="4" width="56" height="56" fill="url(#p)"/>"##,
    ),
    (
        "filter-blur",
        r##"<defs><filter id="b"><feGaussianBlur stdDeviation="2"/></filter></defs><rect x="16" y="16" width="32" height="32" fill="#0088ff" filter="url(#b)"/>"##,
    ),
    (
        "no-anti-alias",
        r##"<circle cx="32" cy="32" r="20" fill="#333333" shape-rendering="crispEdges"/>"##,
    ),
];

/// Mean error (share of full scale) a declared feature may have against the reference: enough
/// for another anti-aliasing method at 128 px, far too little for a missing effect.
const MAE_LIMIT: f64 = 0.03;

/// Writes the check scenes into `dir`.
fn write_scenes(dir: &Path) -> Result<()> {
    for (name, body) in SCENES {
        let svg = format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="64" height="64" viewBox="0 0 64 64">{body}</svg>"#
        );
        std::fs::write(dir.join(format!("{name}.svg")), svg)?;
    }
    // A 4 x 4 image: two colours, one half transparent.
    let mut rgba = Vec::new();
    for y in 0..4u8 {
        for x in 0..4u8 {
            rgba.extend_from_slice(if (x + y) % 2 == 0 {
                &[200, 40, 40, 255]
            } else {
                &[40, 40, 200, 128]
            });
        }
    }
    crate::imagefile::write(&dir.join("check-image.png"), 4, 4, &rgba)?;
    Ok(())
}

/// The outcome of one check, as printed.
struct Check {
    pass: bool,
    skipped: bool,
    what: String,
    detail: String,
}

fn judge(row: &serde_json::Value) -> Check {
    let scene = row["scene"].as_str().unwrap_or("?").to_string();
    let status = row["status"].as_str().unwrap_or("?").to_string();
    let what = scene.trim_end_matches(".svg").to_string();
    if status.starts_with("unsupported: needs ") {
        return Check {
            pass: true,
            skipped: true,
            what,
            detail: format!("not declared, refused by the host ({status})"),
        };
    }
    if status != "ok" {
        return Check {
            pass: false,
            skipped: false,
            what,
            detail: status,
        };
    }
    let Some(mae) = row["accuracy"]["mae"].as_f64().map(|m| m / 255.0) else {
        // Tessellation rows have no image: rendering fine is the check.
        return Check {
            pass: true,
            skipped: false,
            what,
            detail: "ok".into(),
        };
    };
    let dry = row["dry"]["n"].as_u64().unwrap_or(0);
    Check {
        pass: mae <= MAE_LIMIT,
        skipped: false,
        what,
        detail: format!(
            "{}mean error {:.2}% against the reference (limit {:.0}%), {dry} repeated prepares",
            if mae <= MAE_LIMIT {
                ""
            } else {
                "drawn wrong: "
            },
            mae * 100.0,
            MAE_LIMIT * 100.0
        ),
    }
}

/// Checks the plugin at `path`; Ok(true) when every check passed.
pub fn check_plugin(path: &Path, timeout_s: u64) -> Result<bool> {
    let path = std::fs::canonicalize(path).with_context(|| format!("{}", path.display()))?;
    let candidate = crate::load::discover::PluginCandidate {
        path: path.clone(),
        origin: crate::load::discover::Origin::Explicit,
    };
    let reg = Registry::load_all(&[candidate]);
    crate::outln!("checking {}", path.display());
    if let Some(r) = reg.refused.first() {
        crate::outln!("FAIL  load: {}", r.error);
        crate::outln!("1 check failed: the file does not load");
        return Ok(false);
    }
    let Some(plugin) = reg.plugins.first() else {
        bail!("{}: nothing loaded and nothing refused", path.display());
    };
    let suite = match (&plugin.renderer, &plugin.tessellator) {
        (Some(r), _) => {
            crate::outln!(
                "pass  load: renderer `{}` {} ({}, {} input), {} features, {} knobs",
                r.name,
                r.version,
                r.kind.name(),
                r.input.name(),
                r.features.iter().count(),
                r.knobs.len()
            );
            "render"
        }
        (None, Some(t)) => {
            crate::outln!("pass  load: tessellator `{}` {}", t.name, t.version);
            "tessellate"
        }
        (None, None) => {
            crate::outln!("pass  load: a monitor; nothing more to check here");
            return Ok(true);
        }
    };
    let scenes = tempfile::tempdir()?;
    write_scenes(scenes.path())?;
    let out = tempfile::tempdir()?;
    let exe = std::env::current_exe()?;
    let mut cmd = Command::new(exe);
    if crate::run::sandbox::disabled() {
        cmd.arg("--no-sandbox");
    }
    cmd.arg("run")
        .arg("--plugin")
        .arg(&path)
        .args(["--suite", suite, "--assets"])
        .arg(scenes.path())
        .args([
            "--frames", "3", "--dry", "2", "--warmup", "1", "--size", "128",
        ])
        .args([
            "--timeout",
            &timeout_s.max(1).to_string(),
            "--job-budget",
            "5",
        ])
        .args(["--tess-samples", "2", "--no-host-cost"])
        .arg("--out")
        .arg(out.path())
        .stdout(std::process::Stdio::null());
    // A group of its own, registered, so the run's children are killed with it.
    let mut run = crate::run::process::Group::spawn(&mut cmd)
        .context("cannot start `host run` for the checks")?
        .group;
    let status = run
        .wait_exit(std::time::Duration::from_secs(30 * 86_400))
        .context("`host run` for the checks did not end")?;
    if !status.success() {
        bail!("`host run` for the checks failed ({status})");
    }
    let run_dir: PathBuf = std::fs::read_dir(out.path())?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .find(|p| p.is_dir())
        .context("the check run left no run folder")?;
    let rows = crate::report::read_rows(&run_dir.join("measurements.jsonl"))?;
    let rows: Vec<serde_json::Value> = rows
        .iter()
        .map(serde_json::to_value)
        .collect::<Result<_, _>>()?;
    let mut checks: Vec<Check> = rows.iter().map(judge).collect();
    checks.sort_by(|a, b| a.what.cmp(&b.what));
    let (mut failed, mut skipped) = (0, 0);
    for c in &checks {
        let tag = if !c.pass {
            failed += 1;
            "FAIL"
        } else if c.skipped {
            skipped += 1;
            "skip"
        } else {
            "pass"
        };
        crate::outln!("{tag}  {}: {}", c.what, c.detail);
    }
    let passed = checks.len() - failed - skipped;
    crate::outln!(
        "{passed} passed, {failed} failed, {skipped} skipped (features not declared){}",
        if failed > 0 {
            format!("; the run is kept in {}", run_dir.display())
        } else {
            String::new()
        }
    );
    if failed > 0 {
        // Keep the evidence: images, worker logs.
        let _ = out.keep();
    }
    Ok(failed == 0)
}
