//! Numerical stability: verdicts on the hard cases, and metamorphic checks (the same scene
//! translated far away or scaled, with the view following, must render the same).

use crate::analyze::image::ImageDiff;
use crate::measure::Row;

/// A render is `stable` when at most this share of its pixels differ visibly from the
/// reference ([`ImageDiff::large`](crate::analyze::image::ImageDiff::large): a channel off by
/// more than a quarter of full scale, still so at half resolution, and not matched by a pixel
/// one step away). Anti-aliasing differences at edges and hairlines, which every renderer has
/// against a supersampled reference, stay under it; a missing, extra or wrongly filled shape
/// does not. The mean error and the share of pixels off by more than 1 are reported beside
/// the verdict but do not decide it: on a scene of thin lines they measure anti-aliasing.
pub const STABLE_PIXELS: f64 = 0.01;
/// A metamorphic variant passes when its mean error against the untransformed rendering is at
/// most this share ...
pub const META_MAE: f64 = 0.01;
/// ... and at most this share of pixels differ by more than 1.
pub const META_PIXELS: f64 = 0.05;

/// Translations tried: 10^1 .. 10^8 user units.
pub const TRANSLATIONS: [i32; 8] = [1, 2, 3, 4, 5, 6, 7, 8];
/// Scales tried: 10^-6 .. 10^6 (10^0 is the base).
pub const SCALES: [i32; 12] = [-6, -5, -4, -3, -2, -1, 1, 2, 3, 4, 5, 6];

/// The content every metamorphic variant draws, in a 100 x 100 user space.
const CONTENT: &str = r##"<path d="M50 5 L79 95 L2 39 L98 39 L21 95 Z" fill="#2a7" fill-rule="evenodd"/>
<circle cx="30" cy="30" r="18" fill="#c30" fill-opacity="0.8"/>
<path d="M10 80 C30 50 70 110 90 70" fill="none" stroke="#125" stroke-width="3"/>"##;

fn wrap(view: String, transform: String) -> String {
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"100\" height=\"100\" viewBox=\"{view}\">\n<g transform=\"{transform}\">\n{CONTENT}\n</g>\n</svg>\n"
    )
}

/// The metamorphic scenes: (name, svg text). The first is the base.
pub fn metamorphic_scenes() -> Vec<(String, String)> {
    let mut out = vec![(
        "base".to_string(),
        wrap("0 0 100 100".into(), "translate(0 0)".into()),
    )];
    for k in TRANSLATIONS {
        let d = 10f64.powi(k);
        out.push((
            format!("translate-1e{k}"),
            wrap(format!("{d} {d} 100 100"), format!("translate({d} {d})")),
        ));
    }
    for k in SCALES {
        let s = 10f64.powi(k);
        let v = 100.0 * s;
        out.push((
            format!("scale-1e{k}"),
            wrap(format!("0 0 {v} {v}"), format!("scale({s})")),
        ));
    }
    out
}

/// A verdict on one (plugin, case).
pub fn render_verdict(row: &Row) -> String {
    if row.status_kind == "unsupported" {
        return row.status.clone();
    }
    if !row.is_ok() {
        return format!("failed ({})", row.status);
    }
    match &row.accuracy {
        Some(a) if a.large_share() <= STABLE_PIXELS => "stable".into(),
        Some(a) => format!(
            "inaccurate (mean error {:.2}%, {:.1}% of pixels visibly off, {:.1}% off by more than 1)",
            a.mae_fraction() * 100.0,
            a.large_share() * 100.0,
            a.differing_share * 100.0
        ),
        None => "stable (no reference)".into(),
    }
}

/// A verdict on one (tessellator, case).
pub fn tess_verdict(row: &Row) -> String {
    if row.status_kind == "unsupported" {
        return row.status.clone();
    }
    if !row.is_ok() {
        return format!("failed ({})", row.status);
    }
    if let Some(skipped) = &row.analysis {
        return skipped.clone();
    }
    match &row.area {
        Some(a) if a.violations == 0 => "stable".into(),
        Some(a) => format!(
            "inaccurate ({} of {} fills off in area by up to {:.4} (exact {:.4}, bound {:.2e}))",
            a.violations, a.fills, a.worst_diff, a.worst_exact, a.worst_bound
        ),
        None => "stable (no fills)".into(),
    }
}

/// Whether a metamorphic variant matches the base.
pub fn meta_pass(d: &ImageDiff) -> bool {
    d.mae_fraction() <= META_MAE && d.differing_share <= META_PIXELS
}

/// "holds up to X" / "breaks at X (mean error E%)" for a sequence of (label, diff) in the
/// order tried; `None` diffs are failed renders.
pub fn breakdown(steps: &[(String, Option<ImageDiff>)]) -> String {
    let mut last_ok: Option<&str> = None;
    for (label, d) in steps {
        match d {
            Some(d) if meta_pass(d) => last_ok = Some(label),
            Some(d) => {
                return format!(
                    "breaks at {label} (mean error {:.2}%, {:.1}% of pixels off){}",
                    d.mae_fraction() * 100.0,
                    d.differing_share * 100.0,
                    last_ok
                        .map(|l| format!("; holds up to {l}"))
                        .unwrap_or_default()
                )
            }
            None => {
                return format!(
                    "breaks at {label} (render failed){}",
                    last_ok
                        .map(|l| format!("; holds up to {l}"))
                        .unwrap_or_default()
                )
            }
        }
    }
    match last_ok {
        Some(l) => format!("holds up to {l}"),
        None => "nothing tried".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metamorphic_scenes_follow_the_view() {
        let scenes = metamorphic_scenes();
        assert_eq!(scenes.len(), 1 + TRANSLATIONS.len() + SCALES.len());
        let t = &scenes.iter().find(|s| s.0 == "translate-1e3").unwrap().1;
        assert!(t.contains("viewBox=\"1000 1000 100 100\"") && t.contains("translate(1000 1000)"));
    }
}
