//! blend2d: Blend2D's JIT-compiled CPU rasteriser, as vendored by the `blend2d` 0.3 crate: a
//! **2019 beta** of Blend2D (the crate has not been updated since), drawing the host's display
//! list. Its C++ is compiled for AVX2, so `init` refuses cleanly on a CPU without it.
//!
//! `prepare` converts the paths (in path space) and paints once; `render` creates a context
//! on the premultiplied 32-bit target, draws every command (group opacity and blend modes
//! through offscreen images blitted with the layer's alpha and composition operator) and
//! ends it; `read_pixels` copies the rows out (premultiplied BGRA8 on a little-endian
//! machine; the host converts).
//!
//! # Limitations
//! The beta clips only to rectangles: no clip paths, masks, images, patterns or filters; its
//! stroker ignores dash arrays (`host check-plugin` found the dashed line drawn solid, 11.5%
//! off), so dashes are not declared; no radial gradients with a focal radius; no hue, saturation, color, luminosity or
//! plus-lighter blends, no crispEdges. None of these is declared.

use blend2d::context::{CompOp, Context};
use blend2d::geometry::{FillRule, PointI};
use blend2d::gradient::{Gradient, GradientStop, LinearGradientValues, RadialGradientValues};
use blend2d::image::{Image, ImageFormat};
use blend2d::matrix::{Matrix2D, MatrixTransform};
use blend2d::path::{Path, StrokeCap, StrokeJoin};
use blend2d::ExtendMode;
use vgpu_plugin_api as api;
use vgpu_plugin_api::{
    Command, Counter, Feature, Features, InitOptions, KnobSetting, PixelFormat, Pixels,
    PluginError, Property, RendererInfo, RendererKind, RendererPlugin, Scene, SceneInput,
};

/// The renderer.
#[derive(Default)]
pub struct Blend2D {
    frame: Option<Prepared>,
}

struct Prepared {
    width: i32,
    height: i32,
    target: Image,
    list: Vec<Op>,
    layers: u64,
}

enum Paint {
    Solid(u64),
    Linear(Gradient<blend2d::gradient::Linear>),
    Radial(Gradient<blend2d::gradient::Radial>),
}

enum Op {
    Fill(Path, Matrix2D, Paint, FillRule),
    Stroke(Path, Matrix2D, Paint, api::StrokeStyle),
    Layer(f32, CompOp, Vec<Op>),
}

fn matrix(t: &api::Transform) -> Matrix2D {
    Matrix2D::new(
        t.a as f64, t.b as f64, t.c as f64, t.d as f64, t.e as f64, t.f as f64,
    )
}

/// 16 bits per channel, straight alpha: 0xAAAA_RRRR_GGGG_BBBB.
fn rgba64(c: &api::Color, opacity: f32) -> u64 {
    let q = |v: f32| (v.clamp(0.0, 1.0) * 65535.0).round() as u64;
    (q(c.a * opacity) << 48) | (q(c.r) << 32) | (q(c.g) << 16) | q(c.b)
}

fn extend(s: api::SpreadMode) -> ExtendMode {
    match s {
        api::SpreadMode::REFLECT => ExtendMode::ReflectXReflectY,
        api::SpreadMode::REPEAT => ExtendMode::RepeatXRepeatY,
        _ => ExtendMode::PadXPadY,
    }
}

fn stops(s: &[api::GradientStop], opacity: f32) -> Vec<GradientStop> {
    s.iter()
        .map(|s| GradientStop {
            offset: s.offset.clamp(0.0, 1.0) as f64,
            rgba: rgba64(&s.color, opacity),
        })
        .collect()
}

fn paint(p: &api::Paint, opacity: f32) -> Result<Paint, PluginError> {
    let last =
        |s: &[api::GradientStop]| Paint::Solid(s.last().map_or(0, |s| rgba64(&s.color, opacity)));
    Ok(match p {
        api::Paint::Solid(c) => Paint::Solid(rgba64(c, opacity)),
        api::Paint::LinearGradient(g) => {
            if g.stops.len() < 2 || g.start == g.end {
                return Ok(last(&g.stops));
            }
            let values = LinearGradientValues {
                x0: g.start.x as f64,
                y0: g.start.y as f64,
                x1: g.end.x as f64,
                y1: g.end.y as f64,
            };
            Paint::Linear(Gradient::new_linear(
                &values,
                extend(g.spread),
                &stops(&g.stops, opacity),
                Some(&matrix(&g.transform)),
            ))
        }
        api::Paint::RadialGradient(g) => {
            if g.stops.len() < 2 || g.radius <= 0.0 {
                return Ok(last(&g.stops));
            }
            if g.focal_radius > 0.0 {
                return Err(PluginError::unsupported(
                    "a radial gradient with a focal radius (Blend2D's has one radius)",
                ));
            }
            let values = RadialGradientValues {
                x0: g.center.x as f64,
                y0: g.center.y as f64,
                x1: g.focal.x as f64,
                y1: g.focal.y as f64,
                r0: g.radius as f64,
            };
            Paint::Radial(Gradient::new_radial(
                &values,
                extend(g.spread),
                &stops(&g.stops, opacity),
                Some(&matrix(&g.transform)),
            ))
        }
        api::Paint::Pattern(_) => return Err(PluginError::unsupported("pattern")),
    })
}

fn path(p: &api::Path) -> Path {
    let mut out = Path::new();
    let mut pts = p.points.iter().map(|q| (q.x as f64, q.y as f64));
    for verb in p.verbs.iter() {
        match *verb {
            api::Verb::MOVE_TO => {
                let Some((x, y)) = pts.next() else { break };
                out.move_to(x, y);
            }
            api::Verb::LINE_TO => {
                let Some((x, y)) = pts.next() else { break };
                out.line_to(x, y);
            }
            api::Verb::QUAD_TO => {
                let (Some(c), Some(q)) = (pts.next(), pts.next()) else {
                    break;
                };
                out.quad_to(c.0, c.1, q.0, q.1);
            }
            api::Verb::CUBIC_TO => {
                let (Some(c1), Some(c2), Some(q)) = (pts.next(), pts.next(), pts.next()) else {
                    break;
                };
                out.cubic_to(c1.0, c1.1, c2.0, c2.1, q.0, q.1);
            }
            api::Verb::CLOSE => out.close(),
            _ => break,
        }
    }
    out
}

fn comp_op(b: api::BlendMode) -> Result<CompOp, PluginError> {
    Ok(match b {
        api::BlendMode::NORMAL => CompOp::SrcOver,
        api::BlendMode::MULTIPLY => CompOp::Multiply,
        api::BlendMode::SCREEN => CompOp::Screen,
        api::BlendMode::OVERLAY => CompOp::Overlay,
        api::BlendMode::DARKEN => CompOp::Darken,
        api::BlendMode::LIGHTEN => CompOp::Lighten,
        api::BlendMode::COLOR_DODGE => CompOp::ColorDodge,
        api::BlendMode::COLOR_BURN => CompOp::ColorBurn,
        api::BlendMode::HARD_LIGHT => CompOp::HardLight,
        api::BlendMode::SOFT_LIGHT => CompOp::SoftLight,
        api::BlendMode::DIFFERENCE => CompOp::Difference,
        api::BlendMode::EXCLUSION => CompOp::Exclusion,
        other => return Err(PluginError::unsupported(format!("blend mode {}", other.0))),
    })
}

/// The ops of a display list, layers folded.
fn ops(scene: &Scene, view: &api::Transform) -> Result<(Vec<Op>, u64), PluginError> {
    let path_of = |i: u32| {
        scene
            .paths
            .get(i as usize)
            .map(path)
            .ok_or_else(|| PluginError::invalid_input(format!("path index {i} out of range")))
    };
    let mut stack: Vec<(Vec<Op>, f32, CompOp)> = vec![(Vec::new(), 1.0, CompOp::SrcOver)];
    let mut layers = 0;
    for cmd in scene.commands.iter() {
        let top = &mut stack.last_mut().expect("root").0;
        match cmd {
            Command::Fill(f) => {
                let rule = if f.rule == api::FillRule::EVEN_ODD {
                    FillRule::EvenOdd
                } else {
                    FillRule::NonZero
                };
                let m = matrix(&view.then_apply_to(&f.transform));
                top.push(Op::Fill(
                    path_of(f.path)?,
                    m,
                    paint(&f.paint, f.opacity)?,
                    rule,
                ));
            }
            Command::Stroke(s) => {
                if s.style.width.is_nan() || s.style.width <= 0.0 {
                    continue;
                }
                let m = matrix(&view.then_apply_to(&s.transform));
                top.push(Op::Stroke(
                    path_of(s.path)?,
                    m,
                    paint(&s.paint, s.opacity)?,
                    s.style.clone(),
                ));
            }
            Command::PushLayer(l) => {
                if l.clip.is_some() || l.mask.is_some() || !l.filters.is_empty() {
                    return Err(PluginError::unsupported("clip paths, masks or filters"));
                }
                layers += 1;
                stack.push((Vec::new(), l.opacity, comp_op(l.blend)?));
            }
            Command::PopLayer => {
                if stack.len() < 2 {
                    return Err(PluginError::invalid_input("PopLayer without PushLayer"));
                }
                let (children, alpha, op) = stack.pop().expect("checked");
                stack
                    .last_mut()
                    .expect("root")
                    .0
                    .push(Op::Layer(alpha, op, children));
            }
            Command::Image(_) => return Err(PluginError::unsupported("image")),
        }
    }
    if stack.len() != 1 {
        return Err(PluginError::invalid_input("PushLayer without PopLayer"));
    }
    Ok((stack.pop().expect("root").0, layers))
}

fn err(what: &str, e: impl std::fmt::Debug) -> PluginError {
    PluginError::internal(format!("blend2d {what}: {e:?}"))
}

fn set_paint(ctx: &mut Context, p: &Paint, stroke: bool) {
    match (p, stroke) {
        (Paint::Solid(c), false) => ctx.set_fill_style_rgba64(*c),
        (Paint::Solid(c), true) => ctx.set_stroke_style_rgba64(*c),
        (Paint::Linear(g), false) => ctx.set_fill_style_gradient(g),
        (Paint::Linear(g), true) => ctx.set_stroke_style_gradient(g),
        (Paint::Radial(g), false) => ctx.set_fill_style_gradient(g),
        (Paint::Radial(g), true) => ctx.set_stroke_style_gradient(g),
    }
}

fn draw(ctx: &mut Context, list: &[Op], w: i32, h: i32) -> Result<(), PluginError> {
    for op in list {
        match op {
            Op::Fill(p, m, paint, rule) => {
                ctx.set_matrix(m);
                ctx.set_fill_rule(*rule);
                set_paint(ctx, paint, false);
                ctx.fill_path(p).map_err(|e| err("fill", e))?;
            }
            Op::Stroke(p, m, paint, s) => {
                ctx.set_matrix(m);
                ctx.set_stroke_width(s.width as f64);
                ctx.set_stroke_miter_limit(s.miter_limit as f64);
                ctx.set_stroke_join(match s.join {
                    api::LineJoin::ROUND => StrokeJoin::Round,
                    api::LineJoin::BEVEL => StrokeJoin::Bevel,
                    api::LineJoin::MITER_CLIP => StrokeJoin::MiterClip,
                    _ => StrokeJoin::MiterBevel,
                });
                ctx.set_stroke_caps(match s.cap {
                    api::LineCap::ROUND => StrokeCap::Round,
                    api::LineCap::SQUARE => StrokeCap::Square,
                    _ => StrokeCap::Butt,
                });
                set_paint(ctx, paint, true);
                ctx.stroke_path(p).map_err(|e| err("stroke", e))?;
            }
            Op::Layer(alpha, op, children) => {
                let mut layer =
                    Image::new(w, h, ImageFormat::PRgb32).map_err(|e| err("layer", e))?;
                {
                    let mut lc = Context::new(&mut layer).map_err(|e| err("layer", e))?;
                    lc.clear_all().map_err(|e| err("clear", e))?;
                    draw(&mut lc, children, w, h)?;
                    lc.end().map_err(|e| err("layer end", e))?;
                }
                ctx.reset_matrix();
                ctx.set_comp_op(*op);
                ctx.set_global_alpha(*alpha as f64);
                ctx.blit_image(&PointI { x: 0, y: 0 }, &layer, None)
                    .map_err(|e| err("blit", e))?;
                ctx.set_comp_op(CompOp::SrcOver);
                ctx.set_global_alpha(1.0);
            }
        }
    }
    Ok(())
}

fn supported_features() -> Features {
    let mut f: Features = Features::common().with(&[Feature::JOIN_MITER_CLIP]).without(&[Feature::STROKE_DASH, Feature::CLIP_PATH, Feature::MASK]);
    for mode in 1..=11u8 {
        if let Some(b) = Feature::blend(api::BlendMode(mode)) {
            f.insert(b);
        }
    }
    f
}

impl RendererPlugin for Blend2D {
    fn info(&self) -> RendererInfo {
        RendererInfo {
            name: "blend2d".into(),
            version: "Blend2D 2019 beta (blend2d crate 0.3)".into(),
            kind: RendererKind::CPU,
            input: SceneInput::SCENE,
            features: supported_features(),
            knobs: Default::default(),
        }
    }

    fn init(&mut self, _options: &InitOptions) -> Result<Vec<Property>, PluginError> {
        #[cfg(target_arch = "x86_64")]
        if !std::is_x86_feature_detected!("avx2") {
            return Err(PluginError::device(
                "this CPU has no AVX2, which the vendored Blend2D is compiled for",
            ));
        }
        Ok(vec![Property::new(
            "backend",
            "Blend2D JIT pipelines (CPU)",
        )])
    }

    fn prepare(
        &mut self,
        scene: &Scene,
        width: u32,
        height: u32,
        _knobs: &[KnobSetting],
    ) -> Result<(), PluginError> {
        let view = api::Transform::scale(
            width as f32 / scene.width.max(1e-9),
            height as f32 / scene.height.max(1e-9),
        );
        let (list, layers) = ops(scene, &view)?;
        let (w, h) = (width as i32, height as i32);
        let target = match self.frame.take() {
            Some(f) if f.width == w && f.height == h => f.target,
            _ => Image::new(w, h, ImageFormat::PRgb32).map_err(|e| err("target", e))?,
        };
        self.frame = Some(Prepared {
            width: w,
            height: h,
            target,
            list,
            layers,
        });
        Ok(())
    }

    fn render(&mut self) -> Result<(), PluginError> {
        let f = self
            .frame
            .as_mut()
            .ok_or_else(|| PluginError::internal("render before prepare"))?;
        let mut ctx = Context::new(&mut f.target).map_err(|e| err("context", e))?;
        ctx.clear_all().map_err(|e| err("clear", e))?;
        draw(&mut ctx, &f.list, f.width, f.height)?;
        ctx.end().map_err(|e| err("end", e))
    }

    fn read_pixels(&mut self) -> Result<Pixels, PluginError> {
        let f = self
            .frame
            .as_ref()
            .ok_or_else(|| PluginError::internal("read_pixels before prepare"))?;
        let data = f.target.data();
        // blend2d 0.3's `ImageData::stride` is the row pitch divided by the width; the slice
        // spans `height` rows of the real pitch.
        let pitch = data.data.len() / f.height.max(1) as usize;
        let row = f.width as usize * 4;
        let mut out = Vec::with_capacity(row * f.height as usize);
        for y in 0..f.height as usize {
            out.extend_from_slice(&data.data[y * pitch..y * pitch + row]);
        }
        Ok(Pixels {
            width: f.width as u32,
            height: f.height as u32,
            premultiplied: true,
            format: PixelFormat::BGRA8,
            data: out.into(),
        })
    }

    fn stats(&self) -> Vec<Counter> {
        match &self.frame {
            Some(f) => vec![Counter::new("layers", f.layers as f64)],
            None => vec![],
        }
    }
}

vgpu_plugin_api::export_plugin! {
    renderer: Blend2D::default(),
}
