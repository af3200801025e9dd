//! A generated drawing ([`super::generate::Drawing`]) written two ways from the same
//! primitives: as SVG text (`host generate`), and straight as the display list usvg and the
//! lowering would make of that text (the scaling and tolerance suites), without writing and
//! parsing megabytes of SVG first. A unit test holds the two to the same scene.

use std::fmt::Write;
use std::path::{Path, PathBuf};

use vgpu_plugin_api as api;
use vgpu_plugin_api::{Feature, Features};

use super::generate::{Drawing, Fx, Seg};

/// `n` in units of `10^-digits`, with exactly `digits` decimals.
fn write_fixed(s: &mut String, n: i64, digits: u32) {
    let unit = 10u64.pow(digits);
    let a = n.unsigned_abs();
    let sign = if n < 0 { "-" } else { "" };
    let _ = write!(
        s,
        "{sign}{}.{:0w$}",
        a / unit,
        a % unit,
        w = digits as usize
    );
}

fn write_point(s: &mut String, p: Fx, digits: u32) {
    write_fixed(s, p.0, digits);
    s.push(' ');
    write_fixed(s, p.1, digits);
}

/// The drawing as an SVG document.
pub(crate) fn svg_text(d: &Drawing) -> String {
    let mut s = String::with_capacity(d.shapes.len() * 96 + 256);
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{0}" height="{0}" viewBox="0 0 {1} {1}">"#,
        d.size, d.view_box
    );
    let _ = writeln!(s, "<!-- {} -->", d.comment);
    for shape in &d.shapes {
        s.push_str(r#"<path d=""#);
        for seg in &shape.segs {
            let points: &[Fx] = match seg {
                Seg::Move(p) => {
                    s.push('M');
                    &[*p]
                }
                Seg::Line(p) => {
                    s.push('L');
                    &[*p]
                }
                Seg::Quad(c, p) => {
                    s.push('Q');
                    &[*c, *p]
                }
                Seg::Cubic(c1, c2, p) => {
                    s.push('C');
                    &[*c1, *c2, *p]
                }
                Seg::Close => {
                    s.push('Z');
                    &[]
                }
            };
            for (i, &p) in points.iter().enumerate() {
                if i > 0 {
                    s.push(' ');
                }
                write_point(&mut s, p, d.digits);
            }
        }
        let [r, g, b] = shape.rgb;
        match shape.stroke {
            Some(width) => {
                let _ = write!(
                    s,
                    r##"" fill="none" stroke="#{r:02x}{g:02x}{b:02x}" stroke-width=""##
                );
                write_fixed(&mut s, width, d.digits);
                s.push_str("\"/>\n");
            }
            None => {
                let _ = writeln!(s, r##"" fill="#{r:02x}{g:02x}{b:02x}"/>"##);
            }
        }
    }
    s.push_str("</svg>\n");
    s
}

/// The drawing as the scene [`super::load_with`] would make of its SVG text at `path`:
/// the same paths, paints, transform and features. `svg` is left empty: only tessellators take
/// generated scenes, and they work from the display list.
pub(crate) fn scene(d: &Drawing, path: &Path, extra_roots: &[PathBuf]) -> api::Scene {
    // The text's numbers, as its parser reads them: the decimal to the nearest f64, then f32.
    let unit = 10f64.powi(d.digits as i32);
    let value = |n: i64| (n as f64 / unit) as f32;
    let point = |p: Fx| api::Point {
        x: value(p.0),
        y: value(p.1),
    };
    // The viewBox maps user units onto the canvas.
    let k = d.size as f32 / d.view_box as f32;
    let transform = api::Transform {
        a: k,
        d: k,
        ..api::Transform::IDENTITY
    };
    let mut features = Features::EMPTY;
    let mut paths = Vec::with_capacity(d.shapes.len());
    let mut commands = Vec::with_capacity(d.shapes.len());
    for (i, shape) in d.shapes.iter().enumerate() {
        let mut verbs = Vec::with_capacity(shape.segs.len());
        let mut points = Vec::with_capacity(shape.segs.len() * 3);
        for seg in &shape.segs {
            match *seg {
                Seg::Move(p) => {
                    verbs.push(api::Verb::MOVE_TO);
                    points.push(point(p));
                }
                Seg::Line(p) => {
                    verbs.push(api::Verb::LINE_TO);
                    points.push(point(p));
                }
                Seg::Quad(c, p) => {
                    verbs.push(api::Verb::QUAD_TO);
                    points.extend([point(c), point(p)]);
                }
                Seg::Cubic(c1, c2, p) => {
                    verbs.push(api::Verb::CUBIC_TO);
                    points.extend([point(c1), point(c2), point(p)]);
                }
                Seg::Close => verbs.push(api::Verb::CLOSE),
            }
        }
        paths.push(api::Path {
            verbs: verbs.into(),
            points: points.into(),
        });
        let [r, g, b] = shape.rgb;
        let paint = api::Paint::Solid(super::lower::color(usvg::Color::new_rgb(r, g, b), 1.0));
        features.insert(Feature::PAINT_SOLID);
        commands.push(match shape.stroke {
            None => {
                features.insert(Feature::FILL_NONZERO);
                api::Command::Fill(api::Fill {
                    path: i as u32,
                    transform,
                    paint,
                    opacity: 1.0,
                    rule: api::FillRule::NON_ZERO,
                    anti_alias: true,
                })
            }
            Some(width) => {
                for f in [Feature::STROKE, Feature::CAP_BUTT, Feature::JOIN_MITER] {
                    features.insert(f);
                }
                api::Command::Stroke(api::Stroke {
                    path: i as u32,
                    transform,
                    paint,
                    opacity: 1.0,
                    style: api::StrokeStyle {
                        width: value(width),
                        cap: api::LineCap::BUTT,
                        join: api::LineJoin::MITER,
                        miter_limit: 4.0,
                        dashes: Default::default(),
                        dash_offset: 0.0,
                    },
                    anti_alias: true,
                })
            }
        });
    }
    let (base_dir, roots) = super::folders(path, extra_roots);
    let source = super::Source::of(path, &base_dir, &roots);
    api::Scene {
        width: d.size as f32,
        height: d.size as f32,
        paths: paths.into(),
        commands: commands.into(),
        clips: Default::default(),
        masks: Default::default(),
        patterns: Default::default(),
        filters: Default::default(),
        features,
        svg: Default::default(),
        file_name: source.file_name,
        base_dir: source.base_dir,
        resource_roots: source.resource_roots,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::generate::{drawing, GenerateOptions, Layout, Primitive};

    /// Every kind in both layouts, at counts that make the thesis grid and the random layout
    /// differ: the display list built straight is the one the SVG text lowers to.
    #[test]
    fn a_drawing_built_straight_is_the_scene_its_svg_text_lowers_to() {
        let dir = tempfile::tempdir().unwrap();
        let fontdb = std::sync::Arc::new(usvg::fontdb::Database::new());
        for layout in [Layout::Random, Layout::Thesis] {
            for kind in Primitive::ALL {
                for count in [1, 7, 50] {
                    let o = GenerateOptions {
                        layout,
                        ..GenerateOptions::new(kind, count, 5)
                    };
                    let d = drawing(&o);
                    let path = dir.path().join(format!("{kind:?}-{layout:?}-{count}.svg"));
                    let text = svg_text(&d);
                    std::fs::write(&path, &text).unwrap();
                    let mut parsed = crate::scene::load(&path, &fontdb).unwrap().scene;
                    assert_eq!(parsed.svg.as_slice(), text.as_bytes());
                    parsed.svg = Default::default();
                    let straight = scene(&d, &path, &[]);
                    assert_eq!(straight, parsed, "{kind:?} {layout:?} {count}");
                }
            }
        }
    }

    #[test]
    fn fixed_points_are_written_with_every_decimal() {
        let mut s = String::new();
        write_point(&mut s, (0, 125_000), 4);
        s.push(',');
        write_point(&mut s, (-1250, 63), 3);
        assert_eq!(s, "0.0000 12.5000,-1.250 0.063");
    }
}
