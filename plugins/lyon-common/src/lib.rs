//! What the lyon-based plugins share (lyon, wgpu-tess): converting scene paths to lyon paths,
//! dashing, and tessellating fills and strokes into [`Mesh`]es in path space.
//!
//! Not a plugin itself: a library linked into each plugin that needs it.

use lyon::math::point;
use lyon::path::iterator::PathIterator;
use lyon::path::Path as LyonPath;
use lyon::tessellation::{
    BuffersBuilder, FillOptions, FillTessellator, FillVertex, StrokeOptions, StrokeTessellator,
    StrokeVertex, VertexBuffers,
};
use vgpu_plugin_api as api;
use vgpu_plugin_api::{Command, Mesh, PluginError, Scene};

/// The `tolerance` knob of the lyon-based tessellators (path units, default 0.1).
pub fn tolerance_knob() -> vgpu_plugin_api::KnobSpec {
    vgpu_plugin_api::KnobSpec {
        name: "tolerance".into(),
        doc: "largest distance between a curve and its flattening, in path units".into(),
        kind: vgpu_plugin_api::KnobKind::Float {
            min: 1e-4,
            max: 10.0,
            default: 0.1,
            log_scale: true,
        },
    }
}

/// The `tolerance` setting (0.1 when absent); refuses a non-positive value.
pub fn tolerance_of(knobs: &[vgpu_plugin_api::KnobSetting]) -> Result<f32, PluginError> {
    let t = match vgpu_plugin_api::knob(knobs, "tolerance") {
        Some(vgpu_plugin_api::KnobValue::Float(t)) => *t as f32,
        _ => 0.1,
    };
    if t.is_nan() || t <= 0.0 {
        return Err(PluginError::invalid_input(format!(
            "tolerance {t} is not positive"
        )));
    }
    Ok(t)
}

/// lyon's point type, re-exported for plugins that do not depend on lyon themselves.
pub use lyon::math::Point as LyonPoint;

/// Builds a lyon path from a scene path. Unknown verbs are an error.
pub fn to_lyon(path: &api::Path) -> Result<LyonPath, PluginError> {
    let mut b = LyonPath::builder().with_svg();
    let pts = &path.points;
    let mut i = 0usize;
    let p = |k: usize| -> Result<lyon::math::Point, PluginError> {
        pts.get(k)
            .map(|q| point(q.x, q.y))
            .ok_or_else(|| PluginError::invalid_input("path has fewer points than its verbs need"))
    };
    for v in path.verbs.iter() {
        match *v {
            api::Verb::MOVE_TO => {
                b.move_to(p(i)?);
                i += 1;
            }
            api::Verb::LINE_TO => {
                b.line_to(p(i)?);
                i += 1;
            }
            api::Verb::QUAD_TO => {
                b.quadratic_bezier_to(p(i)?, p(i + 1)?);
                i += 2;
            }
            api::Verb::CUBIC_TO => {
                b.cubic_bezier_to(p(i)?, p(i + 1)?, p(i + 2)?);
                i += 3;
            }
            api::Verb::CLOSE => b.close(),
            other => {
                return Err(PluginError::unsupported(format!(
                    "unknown path verb {}",
                    other.0
                )))
            }
        }
    }
    Ok(b.build())
}

/// Cuts a path into dashes: flattens it at `tolerance`, then walks the dash pattern
/// (`dashes` alternate on/off lengths, starting `offset` into the pattern).
pub fn dash(path: &LyonPath, dashes: &[f32], offset: f32, tolerance: f32) -> LyonPath {
    let total: f32 = dashes.iter().sum();
    if dashes.is_empty()
        || total.is_nan()
        || total <= 0.0
        || dashes.iter().any(|d| *d < 0.0 || !d.is_finite())
    {
        return path.clone();
    }
    let mut out = LyonPath::builder();
    // Pattern state: index of the current dash, distance left in it, whether it is "on".
    let start = offset.rem_euclid(total);
    let mut idx = 0usize;
    let mut left = dashes[0];
    let mut skip = start;
    while skip > 0.0 {
        if skip >= left {
            skip -= left;
            idx = (idx + 1) % dashes.len();
            left = dashes[idx];
        } else {
            left -= skip;
            skip = 0.0;
        }
    }
    let state0 = (idx, left);
    for poly in flatten(path, tolerance) {
        // Each subpath restarts the pattern (SVG semantics).
        let (mut idx, mut left) = state0;
        let mut drawing = false;
        for w in poly.windows(2) {
            let (a, b) = (w[0], w[1]);
            let seg = (b - a).length();
            let mut t0 = 0.0f32;
            while seg > 0.0 && t0 < seg {
                let on = idx % 2 == 0;
                let step = left.min(seg - t0);
                let pa = a + (b - a) * (t0 / seg);
                let pb = a + (b - a) * ((t0 + step) / seg);
                if on {
                    if !drawing {
                        out.begin(pa);
                        drawing = true;
                    }
                    out.line_to(pb);
                } else if drawing {
                    out.end(false);
                    drawing = false;
                }
                t0 += step;
                left -= step;
                if left <= 1e-6 {
                    if on && drawing {
                        out.end(false);
                        drawing = false;
                    }
                    idx = (idx + 1) % dashes.len();
                    left = dashes[idx];
                }
            }
        }
        if drawing {
            out.end(false);
        }
    }
    out.build()
}

/// The path flattened into polylines, one per subpath (closed ones repeat their first point).
pub fn flatten(path: &LyonPath, tolerance: f32) -> Vec<Vec<lyon::math::Point>> {
    use lyon::path::Event;
    let mut polys = Vec::new();
    let mut cur: Vec<lyon::math::Point> = Vec::new();
    for e in path.iter().flattened(tolerance) {
        match e {
            Event::Begin { at } => {
                cur = vec![at];
            }
            Event::Line { to, .. } => cur.push(to),
            Event::End { first, close, .. } => {
                if close {
                    cur.push(first);
                }
                polys.push(std::mem::take(&mut cur));
            }
            _ => {}
        }
    }
    polys
}

/// Which commands to tessellate.
#[derive(Clone, Copy, Debug)]
pub struct TessOptions {
    /// Maximum distance between a curve and its flattening, in path units.
    pub tolerance: f32,
    /// Whether strokes are tessellated (fills always are).
    pub strokes: bool,
}

/// Totals of one scene's tessellation.
#[derive(Clone, Copy, Debug, Default)]
pub struct Totals {
    /// Vertices over every mesh.
    pub vertices: usize,
    /// Triangles over every mesh.
    pub triangles: usize,
    /// Triangles of fills.
    pub fill_triangles: usize,
    /// Triangles of strokes.
    pub stroke_triangles: usize,
    /// Strokes not tessellated.
    pub skipped_strokes: usize,
}

/// Reusable lyon tessellators.
#[derive(Default)]
pub struct SceneTessellator {
    fill: FillTessellator,
    stroke: StrokeTessellator,
}

fn fill_rule(rule: api::FillRule) -> Result<lyon::tessellation::FillRule, PluginError> {
    match rule {
        api::FillRule::NON_ZERO => Ok(lyon::tessellation::FillRule::NonZero),
        api::FillRule::EVEN_ODD => Ok(lyon::tessellation::FillRule::EvenOdd),
        other => Err(PluginError::unsupported(format!(
            "unknown fill rule {}",
            other.0
        ))),
    }
}

/// lyon stroke options for a stroke style.
pub fn stroke_options(style: &api::StrokeStyle, tolerance: f32) -> StrokeOptions {
    use lyon::tessellation::{LineCap, LineJoin};
    let cap = match style.cap {
        api::LineCap::ROUND => LineCap::Round,
        api::LineCap::SQUARE => LineCap::Square,
        _ => LineCap::Butt,
    };
    let join = match style.join {
        api::LineJoin::ROUND => LineJoin::Round,
        api::LineJoin::BEVEL => LineJoin::Bevel,
        api::LineJoin::MITER_CLIP => LineJoin::MiterClip,
        _ => LineJoin::Miter,
    };
    StrokeOptions::tolerance(tolerance)
        .with_line_width(style.width)
        .with_line_cap(cap)
        .with_line_join(join)
        .with_miter_limit(style.miter_limit.max(1.0))
}

impl SceneTessellator {
    /// Tessellates one fill or stroke of `scene`; `None` for other commands.
    pub fn command(
        &mut self,
        scene: &Scene,
        index: usize,
        options: TessOptions,
    ) -> Option<Result<Mesh, PluginError>> {
        let cmd = scene.commands.get(index)?;
        self.command_mesh(&scene.paths, cmd, index, options)
    }

    /// Tessellates a fill or stroke whose paths index into `paths`; the mesh is labelled with
    /// `index`. `None` for other commands.
    pub fn command_mesh(
        &mut self,
        paths: &[api::Path],
        cmd: &Command,
        index: usize,
        options: TessOptions,
    ) -> Option<Result<Mesh, PluginError>> {
        let path_of = |i: u32| {
            paths
                .get(i as usize)
                .ok_or_else(|| {
                    PluginError::invalid_input(format!("command {index} names a missing path {i}"))
                })
                .and_then(to_lyon)
        };
        // Empty, not `VertexBuffers::new()`: that reserves 512 vertices and 1024 indices (8 KB)
        // per mesh, so a 100k-primitive scene allocated and faulted in 800 MB per call.
        let mut buffers: VertexBuffers<api::Point, u32> = VertexBuffers::with_capacity(0, 0);
        let result = match cmd {
            Command::Fill(f) => {
                let rule = match fill_rule(f.rule) {
                    Ok(r) => r,
                    Err(e) => return Some(Err(e)),
                };
                let path = match path_of(f.path) {
                    Ok(p) => p,
                    Err(e) => return Some(Err(e)),
                };
                let opts = FillOptions::tolerance(options.tolerance).with_fill_rule(rule);
                self.fill
                    .tessellate_path(
                        &path,
                        &opts,
                        &mut BuffersBuilder::new(&mut buffers, |v: FillVertex| {
                            let p = v.position();
                            api::Point { x: p.x, y: p.y }
                        }),
                    )
                    .map_err(|e| PluginError::internal(format!("lyon fill: {e:?}")))
            }
            Command::Stroke(s) if options.strokes => {
                let path = match path_of(s.path) {
                    Ok(p) => p,
                    Err(e) => return Some(Err(e)),
                };
                let path = dash(
                    &path,
                    &s.style.dashes,
                    s.style.dash_offset,
                    options.tolerance,
                );
                let opts = stroke_options(&s.style, options.tolerance);
                self.stroke
                    .tessellate_path(
                        &path,
                        &opts,
                        &mut BuffersBuilder::new(&mut buffers, |v: StrokeVertex| {
                            let p = v.position();
                            api::Point { x: p.x, y: p.y }
                        }),
                    )
                    .map_err(|e| PluginError::internal(format!("lyon stroke: {e:?}")))
            }
            _ => return None,
        };
        Some(result.map(|_| Mesh {
            command: index as u32,
            vertices: buffers.vertices.into(),
            indices: buffers.indices.into(),
        }))
    }

    /// Tessellates every fill (and stroke, if asked) of `scene`, in command order.
    pub fn scene(
        &mut self,
        scene: &Scene,
        options: TessOptions,
    ) -> Result<(Vec<Mesh>, Totals), PluginError> {
        let mut meshes = Vec::new();
        let mut t = Totals::default();
        for i in 0..scene.commands.len() {
            if !options.strokes && matches!(scene.commands[i], Command::Stroke(_)) {
                t.skipped_strokes += 1;
                continue;
            }
            if let Some(mesh) = self.command(scene, i, options) {
                let mesh = mesh?;
                let tris = mesh.indices.len() / 3;
                t.vertices += mesh.vertices.len();
                t.triangles += tris;
                match scene.commands[i] {
                    Command::Fill(_) => t.fill_triangles += tris,
                    _ => t.stroke_triangles += tris,
                }
                meshes.push(mesh);
            }
        }
        Ok((meshes, t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_small_mesh_holds_little_memory() {
        let p = |x: f32, y: f32| api::Point { x, y };
        let paths = vec![api::Path {
            verbs: vec![
                api::Verb::MOVE_TO,
                api::Verb::LINE_TO,
                api::Verb::LINE_TO,
                api::Verb::CLOSE,
            ]
            .into(),
            points: vec![p(0.0, 0.0), p(10.0, 0.0), p(0.0, 10.0)].into(),
        }];
        let fill = Command::Fill(api::Fill {
            path: 0,
            transform: api::Transform::IDENTITY,
            paint: api::Paint::Solid(api::Color::default()),
            opacity: 1.0,
            rule: api::FillRule::NON_ZERO,
            anti_alias: true,
        });
        let options = TessOptions {
            tolerance: 0.1,
            strokes: true,
        };
        let mesh = SceneTessellator::default()
            .command_mesh(&paths, &fill, 0, options)
            .expect("a fill")
            .expect("tessellates");
        assert_eq!((mesh.vertices.len(), mesh.indices.len()), (3, 3));
        // lyon's `VertexBuffers::new()` reserves 512 vertices and 1024 indices (8 KB): with
        // 100k primitives that was 800 MB a call, and the scaling suite timed page faults.
        assert!(
            mesh.vertices.capacity() <= 16,
            "{}",
            mesh.vertices.capacity()
        );
        assert!(mesh.indices.capacity() <= 16, "{}", mesh.indices.capacity());
    }

    #[test]
    fn dashing_keeps_on_lengths() {
        let mut b = LyonPath::builder();
        b.begin(point(0.0, 0.0));
        b.line_to(point(10.0, 0.0));
        b.end(false);
        let dashed = dash(&b.build(), &[2.0, 1.0], 0.0, 0.1);
        let polys = flatten(&dashed, 0.1);
        let lengths: Vec<f32> = polys
            .iter()
            .map(|p| (p[p.len() - 1] - p[0]).length())
            .collect();
        // 0-2, 3-5, 6-8, 9-10
        assert_eq!(polys.len(), 4, "{lengths:?}");
        assert!(
            (lengths.iter().sum::<f32>() - 7.0).abs() < 1e-4,
            "{lengths:?}"
        );
    }
}
