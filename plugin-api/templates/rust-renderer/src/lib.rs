//! A minimal display-list renderer for vgpu-bench, on tiny-skia: fills (both rules), strokes
//! (width, caps, joins, miter limit, dashes), solid paints and linear gradients. Everything
//! else it leaves out of `info().features`, so the host never sends it such a scene.
//!
//! `prepare` converts the paths once; `render` clears the pixmap and draws every command;
//! `read_pixels` copies the premultiplied RGBA8 pixels out.

use tiny_skia as sk;
use vgpu_plugin_api::{
    Command, Feature, Features, InitOptions, KnobSetting, Paint, PixelFormat, Pixels,
    PluginError, Property, RendererInfo, RendererKind, RendererPlugin, Scene, SceneInput, Verb,
};

#[derive(Default)]
struct MyRenderer {
    /// The scene's commands in tiny-skia terms, built by `prepare`.
    draws: Vec<Draw>,
    pixmap: Option<sk::Pixmap>,
}

enum Draw {
    Fill(sk::Path, sk::Paint<'static>, sk::FillRule, sk::Transform),
    Stroke(sk::Path, sk::Paint<'static>, sk::Stroke, sk::Transform),
}

fn path(p: &vgpu_plugin_api::Path) -> Option<sk::Path> {
    let mut b = sk::PathBuilder::new();
    let mut pts = p.points.iter();
    for verb in p.verbs.iter() {
        match *verb {
            Verb::MOVE_TO => pts.next().map(|q| b.move_to(q.x, q.y))?,
            Verb::LINE_TO => pts.next().map(|q| b.line_to(q.x, q.y))?,
            Verb::QUAD_TO => {
                let (c, q) = (pts.next()?, pts.next()?);
                b.quad_to(c.x, c.y, q.x, q.y);
            }
            Verb::CUBIC_TO => {
                let (c1, c2, q) = (pts.next()?, pts.next()?, pts.next()?);
                b.cubic_to(c1.x, c1.y, c2.x, c2.y, q.x, q.y);
            }
            Verb::CLOSE => b.close(),
            _ => return None,
        }
    }
    b.finish()
}

fn transform(t: &vgpu_plugin_api::Transform) -> sk::Transform {
    sk::Transform::from_row(t.a, t.b, t.c, t.d, t.e, t.f)
}

fn color(c: &vgpu_plugin_api::Color, opacity: f32) -> sk::Color {
    sk::Color::from_rgba(c.r, c.g, c.b, (c.a * opacity).clamp(0.0, 1.0))
        .unwrap_or(sk::Color::TRANSPARENT)
}

fn paint(p: &Paint, opacity: f32) -> Result<sk::Paint<'static>, PluginError> {
    let mut out = sk::Paint::default();
    match p {
        Paint::Solid(c) => out.set_color(color(c, opacity)),
        Paint::LinearGradient(g) => {
            let stops = g
                .stops
                .iter()
                .map(|s| sk::GradientStop::new(s.offset, color(&s.color, opacity)))
                .collect();
            let spread = match g.spread {
                vgpu_plugin_api::SpreadMode::REFLECT => sk::SpreadMode::Reflect,
                vgpu_plugin_api::SpreadMode::REPEAT => sk::SpreadMode::Repeat,
                _ => sk::SpreadMode::Pad,
            };
            out.shader = sk::LinearGradient::new(
                sk::Point::from_xy(g.start.x, g.start.y),
                sk::Point::from_xy(g.end.x, g.end.y),
                stops,
                spread,
                transform(&g.transform),
            )
            // A gradient without length paints its last stop (SVG).
            .unwrap_or_else(|| {
                let last = g.stops.last().map_or(sk::Color::TRANSPARENT, |s| {
                    color(&s.color, opacity)
                });
                sk::Shader::SolidColor(last)
            });
        }
        _ => return Err(PluginError::unsupported("this paint")),
    }
    Ok(out)
}

impl RendererPlugin for MyRenderer {
    fn info(&self) -> RendererInfo {
        // What most renderers draw, less what this one does not (yet).
        let features = Features::common().without(&[
            Feature::PAINT_RADIAL,
            Feature::GROUP_OPACITY,
            Feature::CLIP_PATH,
            Feature::MASK,
            Feature::TEXT,
        ]);
        RendererInfo {
            name: "my-renderer".into(),
            version: "0.1.0 (tiny-skia 0.12)".into(),
            kind: RendererKind::CPU,
            input: SceneInput::SCENE,
            features,
            knobs: Default::default(),
        }
    }

    fn init(&mut self, _options: &InitOptions) -> Result<Vec<Property>, PluginError> {
        Ok(vec![])
    }

    fn prepare(
        &mut self,
        scene: &Scene,
        width: u32,
        height: u32,
        _knobs: &[KnobSetting],
    ) -> Result<(), PluginError> {
        // The canvas (scene.width x scene.height) scaled to the output size.
        let view = sk::Transform::from_scale(width as f32 / scene.width, height as f32 / scene.height);
        let paths: Vec<Option<sk::Path>> = scene.paths.iter().map(path).collect();
        let get = |i: u32| paths.get(i as usize).cloned().flatten();
        self.draws.clear();
        for cmd in scene.commands.iter() {
            match cmd {
                Command::Fill(f) => {
                    let Some(p) = get(f.path) else { continue };
                    let rule = if f.rule == vgpu_plugin_api::FillRule::EVEN_ODD {
                        sk::FillRule::EvenOdd
                    } else {
                        sk::FillRule::Winding
                    };
                    let t = view.pre_concat(transform(&f.transform));
                    self.draws.push(Draw::Fill(p, paint(&f.paint, f.opacity)?, rule, t));
                }
                Command::Stroke(s) => {
                    let Some(p) = get(s.path) else { continue };
                    let st = &s.style;
                    let stroke = sk::Stroke {
                        width: st.width,
                        miter_limit: st.miter_limit,
                        line_cap: match st.cap {
                            vgpu_plugin_api::LineCap::ROUND => sk::LineCap::Round,
                            vgpu_plugin_api::LineCap::SQUARE => sk::LineCap::Square,
                            _ => sk::LineCap::Butt,
                        },
                        line_join: match st.join {
                            vgpu_plugin_api::LineJoin::ROUND => sk::LineJoin::Round,
                            vgpu_plugin_api::LineJoin::BEVEL => sk::LineJoin::Bevel,
                            _ => sk::LineJoin::Miter,
                        },
                        dash: sk::StrokeDash::new(st.dashes.to_vec(), st.dash_offset),
                    };
                    let t = view.pre_concat(transform(&s.transform));
                    self.draws.push(Draw::Stroke(p, paint(&s.paint, s.opacity)?, stroke, t));
                }
                // Not declared, so the host never sends them; refuse rather than draw wrong.
                _ => return Err(PluginError::unsupported("layers and images")),
            }
        }
        self.pixmap = Some(
            sk::Pixmap::new(width, height)
                .ok_or_else(|| PluginError::invalid_input("empty output size"))?,
        );
        Ok(())
    }

    fn render(&mut self) -> Result<(), PluginError> {
        let pixmap = self
            .pixmap
            .as_mut()
            .ok_or_else(|| PluginError::internal("render before prepare"))?;
        pixmap.fill(sk::Color::TRANSPARENT);
        for d in &self.draws {
            match d {
                Draw::Fill(p, paint, rule, t) => pixmap.fill_path(p, paint, *rule, *t, None),
                Draw::Stroke(p, paint, stroke, t) => pixmap.stroke_path(p, paint, stroke, *t, None),
            }
        }
        Ok(())
    }

    fn read_pixels(&mut self) -> Result<Pixels, PluginError> {
        let pixmap = self
            .pixmap
            .as_ref()
            .ok_or_else(|| PluginError::internal("read_pixels before prepare"))?;
        Ok(Pixels {
            width: pixmap.width(),
            height: pixmap.height(),
            premultiplied: true,
            format: PixelFormat::RGBA8,
            data: pixmap.data().to_vec().into(),
        })
    }
}

vgpu_plugin_api::export_plugin! {
    renderer: MyRenderer::default(),
}
