//! thorvg: ThorVG 1.1 (through the `thorvg` 0.6 crate, which vendors it) on its software
//! canvas, drawing the host's display list.
//!
//! `prepare` builds ThorVG's paint tree once (shapes with their paths, paints and strokes;
//! scenes for layers, with opacity, blend method, a clip shape and a luminance or alpha mask)
//! and attaches the target buffer; `render` is `update` + `draw` + `sync`, ThorVG's frame;
//! `read_pixels` copies the premultiplied RGBA8 buffer (`ABGR8888` words).
//!
//! # Knobs
//! - `loader` (`display-list`, `svg`; default `display-list`): draw the host's display list,
//!   or hand ThorVG the SVG source and let its own SVG loader build the tree (scaled to the
//!   output size). The declared features are the display list's in both modes.
//!
//! # Limitations
//! No clip paths of several shapes or clipped clip paths, no masks on masks, no images,
//! patterns, filters, `miter-clip` joins or crispEdges, no `plus-lighter` blend: not
//! declared (or refused in `prepare` where the feature bit cannot say it).

use std::cell::Cell;

use thorvg as tvg;
use thorvg::Paint as _;
use vgpu_plugin_api as api;
use vgpu_plugin_api::{
    knob, Command, Feature, Features, InitOptions, KnobKind, KnobSetting, KnobSpec, KnobValue,
    PixelFormat, Pixels, PluginError, Property, RendererInfo, RendererKind, RendererPlugin, Scene,
    SceneInput,
};

thread_local! {
    /// ThorVG's engine, initialised once per process (single-threaded) and never terminated:
    /// every canvas and paint borrows it, and plugin libraries are never unloaded.
    static ENGINE: Cell<Option<&'static tvg::Thorvg>> = const { Cell::new(None) };
}

fn engine() -> Result<&'static tvg::Thorvg, PluginError> {
    ENGINE.with(|e| {
        if let Some(engine) = e.get() {
            return Ok(engine);
        }
        let engine: &'static tvg::Thorvg = Box::leak(Box::new(
            tvg::Thorvg::init(0).map_err(|err| tvg_err("init", err))?,
        ));
        e.set(Some(engine));
        Ok(engine)
    })
}

fn tvg_err(what: &str, e: tvg::Error) -> PluginError {
    PluginError::internal(format!("thorvg {what}: {e:?}"))
}

/// The renderer.
#[derive(Default)]
pub struct ThorVg {
    canvas: Option<tvg::SwCanvas<'static>>,
    /// The target, on the heap so that it never moves while the canvas holds it.
    buffer: Box<[u32]>,
    size: (u32, u32),
    paints: u64,
}

enum Node {
    Shape(tvg::Shape<'static>),
    Scene(tvg::Scene<'static>),
}

fn matrix(t: &api::Transform) -> tvg::Matrix {
    tvg::Matrix {
        e11: t.a,
        e12: t.c,
        e13: t.e,
        e21: t.b,
        e22: t.d,
        e23: t.f,
        e31: 0.0,
        e32: 0.0,
        e33: 1.0,
    }
}

fn then(outer: &api::Transform, inner: &api::Transform) -> api::Transform {
    outer.then_apply_to(inner)
}

fn rgba(c: &api::Color, opacity: f32) -> tvg::Rgba {
    let q = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    tvg::Rgba::new(q(c.r), q(c.g), q(c.b), q(c.a * opacity))
}

fn append_path(shape: &mut tvg::Shape<'static>, p: &api::Path) -> Result<(), PluginError> {
    let mut pts = p.points.iter();
    let (mut cx, mut cy) = (0.0f32, 0.0f32);
    let e = |e| tvg_err("path", e);
    for verb in p.verbs.iter() {
        match *verb {
            api::Verb::MOVE_TO => {
                let Some(q) = pts.next() else { break };
                shape.move_to(q.x, q.y).map_err(e)?;
                (cx, cy) = (q.x, q.y);
            }
            api::Verb::LINE_TO => {
                let Some(q) = pts.next() else { break };
                shape.line_to(q.x, q.y).map_err(e)?;
                (cx, cy) = (q.x, q.y);
            }
            api::Verb::QUAD_TO => {
                let (Some(c), Some(q)) = (pts.next(), pts.next()) else {
                    break;
                };
                // The cubic with controls 2/3 of the way to the quadratic's control point.
                shape
                    .cubic_to(
                        cx + 2.0 / 3.0 * (c.x - cx),
                        cy + 2.0 / 3.0 * (c.y - cy),
                        q.x + 2.0 / 3.0 * (c.x - q.x),
                        q.y + 2.0 / 3.0 * (c.y - q.y),
                        q.x,
                        q.y,
                    )
                    .map_err(e)?;
                (cx, cy) = (q.x, q.y);
            }
            api::Verb::CUBIC_TO => {
                let (Some(c1), Some(c2), Some(q)) = (pts.next(), pts.next(), pts.next()) else {
                    break;
                };
                shape
                    .cubic_to(c1.x, c1.y, c2.x, c2.y, q.x, q.y)
                    .map_err(e)?;
                (cx, cy) = (q.x, q.y);
            }
            api::Verb::CLOSE => shape.close().map_err(e)?,
            _ => break,
        }
    }
    Ok(())
}

fn stops(s: &[api::GradientStop], opacity: f32) -> Vec<tvg::ColorStop> {
    s.iter()
        .map(|s| tvg::ColorStop::new(s.offset.clamp(0.0, 1.0), rgba(&s.color, opacity)))
        .collect()
}

fn spread(s: api::SpreadMode) -> tvg::FillSpread {
    match s {
        api::SpreadMode::REFLECT => tvg::FillSpread::Reflect,
        api::SpreadMode::REPEAT => tvg::FillSpread::Repeat,
        _ => tvg::FillSpread::Pad,
    }
}

/// Sets a fill (`stroke` false) or stroke paint on `shape`.
fn set_paint(
    shape: &mut tvg::Shape<'static>,
    paint: &api::Paint,
    opacity: f32,
    stroke: bool,
) -> Result<(), PluginError> {
    let eng = engine()?;
    let e = |e| tvg_err("paint", e);
    let last = |s: &[api::GradientStop]| {
        s.last()
            .map_or(tvg::Rgba::new(0, 0, 0, 0), |s| rgba(&s.color, opacity))
    };
    let solid = |shape: &mut tvg::Shape<'static>, c: tvg::Rgba| {
        if stroke {
            shape.set_stroke_color(c)
        } else {
            shape.set_fill_color(c)
        }
    };
    match paint {
        api::Paint::Solid(c) => solid(shape, rgba(c, opacity)).map_err(e),
        api::Paint::LinearGradient(g) => {
            if g.stops.len() < 2 || g.start == g.end {
                return solid(shape, last(&g.stops)).map_err(e);
            }
            let mut grad = eng.linear_gradient().map_err(e)?;
            grad.set_bounds(g.start.x, g.start.y, g.end.x, g.end.y)
                .map_err(e)?;
            grad.set_color_stops(&stops(&g.stops, opacity)).map_err(e)?;
            grad.set_spread(spread(g.spread)).map_err(e)?;
            grad.set_transform(&matrix(&g.transform)).map_err(e)?;
            if stroke {
                shape.set_stroke_linear_gradient(grad).map_err(e)
            } else {
                shape.set_linear_gradient(grad).map_err(e)
            }
        }
        api::Paint::RadialGradient(g) => {
            if g.stops.len() < 2 || g.radius <= 0.0 {
                return solid(shape, last(&g.stops)).map_err(e);
            }
            let mut grad = eng.radial_gradient().map_err(e)?;
            grad.set_radial(
                g.center.x,
                g.center.y,
                g.radius,
                g.focal.x,
                g.focal.y,
                g.focal_radius.max(0.0),
            )
            .map_err(e)?;
            grad.set_color_stops(&stops(&g.stops, opacity)).map_err(e)?;
            grad.set_spread(spread(g.spread)).map_err(e)?;
            grad.set_transform(&matrix(&g.transform)).map_err(e)?;
            if stroke {
                shape.set_stroke_radial_gradient(grad).map_err(e)
            } else {
                shape.set_radial_gradient(grad).map_err(e)
            }
        }
        api::Paint::Pattern(_) => Err(PluginError::unsupported("pattern")),
    }
}

fn blend(b: api::BlendMode) -> Result<tvg::BlendMethod, PluginError> {
    use tvg::BlendMethod as B;
    Ok(match b {
        api::BlendMode::NORMAL => B::Normal,
        api::BlendMode::MULTIPLY => B::Multiply,
        api::BlendMode::SCREEN => B::Screen,
        api::BlendMode::OVERLAY => B::Overlay,
        api::BlendMode::DARKEN => B::Darken,
        api::BlendMode::LIGHTEN => B::Lighten,
        api::BlendMode::COLOR_DODGE => B::ColorDodge,
        api::BlendMode::COLOR_BURN => B::ColorBurn,
        api::BlendMode::HARD_LIGHT => B::HardLight,
        api::BlendMode::SOFT_LIGHT => B::SoftLight,
        api::BlendMode::DIFFERENCE => B::Difference,
        api::BlendMode::EXCLUSION => B::Exclusion,
        api::BlendMode::HUE => B::Hue,
        api::BlendMode::SATURATION => B::Saturation,
        api::BlendMode::COLOR => B::Color,
        api::BlendMode::LUMINOSITY => B::Luminosity,
        other => return Err(PluginError::unsupported(format!("blend mode {}", other.0))),
    })
}

/// Builds the paints of `commands` (the display list, or a mask's) under `view`.
struct Builder<'a> {
    scene: &'a Scene,
    view: api::Transform,
    paints: u64,
}

impl Builder<'_> {
    fn path(&self, i: u32) -> Result<&api::Path, PluginError> {
        self.scene
            .paths
            .get(i as usize)
            .ok_or_else(|| PluginError::invalid_input(format!("path index {i} out of range")))
    }

    fn shape(&mut self, path: u32, t: &api::Transform) -> Result<tvg::Shape<'static>, PluginError> {
        let mut shape = engine()?.shape().map_err(|e| tvg_err("shape", e))?;
        append_path(&mut shape, self.path(path)?)?;
        shape
            .set_transform(&matrix(&then(&self.view, t)))
            .map_err(|e| tvg_err("transform", e))?;
        self.paints += 1;
        Ok(shape)
    }

    /// The nodes of `commands[..]`, layers folded into scenes.
    fn nodes(&mut self, commands: &[Command]) -> Result<Vec<Node>, PluginError> {
        let mut stack: Vec<(Vec<Node>, Option<&api::Layer>)> = vec![(Vec::new(), None)];
        for cmd in commands {
            match cmd {
                Command::Fill(f) => {
                    let mut s = self.shape(f.path, &f.transform)?;
                    s.set_fill_rule(if f.rule == api::FillRule::EVEN_ODD {
                        tvg::FillRule::EvenOdd
                    } else {
                        tvg::FillRule::NonZero
                    })
                    .map_err(|e| tvg_err("fill rule", e))?;
                    set_paint(&mut s, &f.paint, f.opacity, false)?;
                    stack.last_mut().expect("root").0.push(Node::Shape(s));
                }
                Command::Stroke(st) => {
                    if st.style.width.is_nan() || st.style.width <= 0.0 {
                        continue;
                    }
                    let mut s = self.shape(st.path, &st.transform)?;
                    let style = &st.style;
                    let e = |e| tvg_err("stroke", e);
                    s.set_stroke_width(style.width).map_err(e)?;
                    s.set_stroke_cap(match style.cap {
                        api::LineCap::ROUND => tvg::StrokeCap::Round,
                        api::LineCap::SQUARE => tvg::StrokeCap::Square,
                        _ => tvg::StrokeCap::Butt,
                    })
                    .map_err(e)?;
                    s.set_stroke_join(match style.join {
                        api::LineJoin::ROUND => tvg::StrokeJoin::Round,
                        api::LineJoin::BEVEL => tvg::StrokeJoin::Bevel,
                        api::LineJoin::MITER => tvg::StrokeJoin::Miter,
                        _ => return Err(PluginError::unsupported("join:miter-clip")),
                    })
                    .map_err(e)?;
                    s.set_stroke_miterlimit(style.miter_limit.max(1.0))
                        .map_err(e)?;
                    let sum: f32 = style.dashes.iter().sum();
                    if !style.dashes.is_empty() && sum > 0.0 {
                        s.set_stroke_dash(&style.dashes, style.dash_offset)
                            .map_err(e)?;
                    }
                    set_paint(&mut s, &st.paint, st.opacity, true)?;
                    stack.last_mut().expect("root").0.push(Node::Shape(s));
                }
                Command::PushLayer(l) => stack.push((Vec::new(), Some(l))),
                Command::PopLayer => {
                    let (children, layer) = stack
                        .pop()
                        .filter(|(_, l)| l.is_some())
                        .ok_or_else(|| PluginError::invalid_input("PopLayer without PushLayer"))?;
                    let node = self.layer(children, layer.expect("filtered"))?;
                    stack
                        .last_mut()
                        .ok_or_else(|| PluginError::invalid_input("unbalanced layers"))?
                        .0
                        .push(node);
                }
                Command::Image(_) => return Err(PluginError::unsupported("image")),
            }
        }
        if stack.len() != 1 {
            return Err(PluginError::invalid_input("PushLayer without PopLayer"));
        }
        Ok(stack.pop().expect("root").0)
    }

    fn layer(&mut self, children: Vec<Node>, l: &api::Layer) -> Result<Node, PluginError> {
        if !l.filters.is_empty() {
            return Err(PluginError::unsupported("filters"));
        }
        let e = |e| tvg_err("layer", e);
        let mut scene = engine()?.scene().map_err(e)?;
        for child in children {
            add(&mut scene, child)?;
        }
        scene
            .set_opacity((l.opacity.clamp(0.0, 1.0) * 255.0).round() as u8)
            .map_err(e)?;
        scene.set_blend(blend(l.blend)?).map_err(e)?;
        if let Some(c) = l.clip.into_option() {
            let clip = self
                .scene
                .clips
                .get(c as usize)
                .ok_or_else(|| PluginError::invalid_input(format!("clip {c} out of range")))?;
            if clip.shapes.len() != 1 || clip.clip.is_some() {
                return Err(PluginError::unsupported(
                    "a clip path of several shapes, or a clipped clip path",
                ));
            }
            let sh = &clip.shapes[0];
            let mut shape = self.shape(sh.path, &sh.transform)?;
            shape
                .set_fill_rule(if sh.rule == api::FillRule::EVEN_ODD {
                    tvg::FillRule::EvenOdd
                } else {
                    tvg::FillRule::NonZero
                })
                .map_err(e)?;
            scene.set_clip(shape).map_err(e)?;
        }
        if let Some(m) = l.mask.into_option() {
            let mask = self
                .scene
                .masks
                .get(m as usize)
                .ok_or_else(|| PluginError::invalid_input(format!("mask {m} out of range")))?;
            if mask.mask.is_some() {
                return Err(PluginError::unsupported("a mask on a mask"));
            }
            let mut content = engine()?.scene().map_err(e)?;
            for node in self.nodes(&mask.commands)? {
                add(&mut content, node)?;
            }
            // Outside its rectangle a mask covers nothing.
            let mut rect = engine()?.shape().map_err(e)?;
            let r = &mask.rect;
            rect.move_to(r.x, r.y).map_err(e)?;
            rect.line_to(r.x + r.width, r.y).map_err(e)?;
            rect.line_to(r.x + r.width, r.y + r.height).map_err(e)?;
            rect.line_to(r.x, r.y + r.height).map_err(e)?;
            rect.close().map_err(e)?;
            rect.set_transform(&matrix(&then(&self.view, &mask.transform)))
                .map_err(e)?;
            content.set_clip(rect).map_err(e)?;
            let method = if mask.kind == api::MaskKind::ALPHA {
                tvg::MaskMethod::Alpha
            } else {
                tvg::MaskMethod::Luma
            };
            scene.set_mask(content, method).map_err(e)?;
        }
        self.paints += 1;
        Ok(Node::Scene(scene))
    }
}

fn add(scene: &mut tvg::Scene<'static>, node: Node) -> Result<(), PluginError> {
    match node {
        Node::Shape(s) => scene.add(s),
        Node::Scene(s) => scene.add(s),
    }
    .map_err(|e| tvg_err("add", e))
}

fn supported_features() -> Features {
    let mut f: Features = Features::common();
    for mode in 1..=15u8 {
        if let Some(b) = Feature::blend(api::BlendMode(mode)) {
            f.insert(b);
        }
    }
    f
}

impl RendererPlugin for ThorVg {
    fn info(&self) -> RendererInfo {
        let version = tvg::Thorvg::version()
            .map(|v| v.3)
            .unwrap_or_else(|_| "?".into());
        RendererInfo {
            name: "thorvg".into(),
            version: format!("ThorVG {version} (thorvg crate 0.6, software canvas)").into(),
            kind: RendererKind::CPU,
            input: SceneInput::SCENE,
            features: supported_features(),
            knobs: vec![KnobSpec {
                name: "loader".into(),
                doc: "draw the host's display list, or parse the SVG with ThorVG's own loader"
                    .into(),
                kind: KnobKind::Choice {
                    choices: vec!["display-list".into(), "svg".into()].into(),
                    default: 0,
                },
            }]
            .into(),
        }
    }

    fn init(&mut self, _options: &InitOptions) -> Result<Vec<Property>, PluginError> {
        let canvas = engine()?
            .sw_canvas(tvg::EngineOption::None)
            .map_err(|e| tvg_err("canvas", e))?;
        self.canvas = Some(canvas);
        Ok(vec![Property::new("backend", "ThorVG software canvas")])
    }

    fn prepare(
        &mut self,
        scene: &Scene,
        width: u32,
        height: u32,
        knobs: &[KnobSetting],
    ) -> Result<(), PluginError> {
        let canvas = self
            .canvas
            .as_mut()
            .ok_or_else(|| PluginError::internal("prepare before init"))?;
        canvas.clear().map_err(|e| tvg_err("clear", e))?;
        if self.size != (width, height) {
            self.buffer = vec![0u32; width as usize * height as usize].into_boxed_slice();
            // SAFETY: the buffer lives on the heap, owned by `self`, and is replaced only
            // here, after which the canvas is pointed at the new one.
            unsafe {
                canvas.set_target(
                    &mut self.buffer,
                    width,
                    width,
                    height,
                    tvg::ColorSpace::ABGR8888,
                )
            }
            .map_err(|e| tvg_err("target", e))?;
            self.size = (width, height);
        }
        if matches!(knob(knobs, "loader"), Some(KnobValue::Text(t)) if t.as_str() == "svg") {
            let e = |e| tvg_err("svg loader", e);
            let mut picture = engine()?.picture().map_err(e)?;
            picture
                .load_data(
                    &scene.svg,
                    tvg::MimeType::Svg,
                    Some(scene.base_dir.as_str()),
                )
                .map_err(e)?;
            picture.set_size(width as f32, height as f32).map_err(e)?;
            canvas.add(picture).map_err(e)?;
            self.paints = 1;
            return Ok(());
        }
        let mut b = Builder {
            scene,
            view: api::Transform::scale(
                width as f32 / scene.width.max(1e-9),
                height as f32 / scene.height.max(1e-9),
            ),
            paints: 0,
        };
        for node in b.nodes(&scene.commands)? {
            match node {
                Node::Shape(s) => canvas.add(s),
                Node::Scene(s) => canvas.add(s),
            }
            .map_err(|e| tvg_err("add", e))?;
        }
        self.paints = b.paints;
        Ok(())
    }

    fn render(&mut self) -> Result<(), PluginError> {
        let canvas = self
            .canvas
            .as_mut()
            .ok_or_else(|| PluginError::internal("render before prepare"))?;
        canvas.update().map_err(|e| tvg_err("update", e))?;
        canvas.draw(true).map_err(|e| tvg_err("draw", e))?;
        canvas.sync().map_err(|e| tvg_err("sync", e))
    }

    fn read_pixels(&mut self) -> Result<Pixels, PluginError> {
        // ABGR8888 words are R, G, B, A bytes on a little-endian machine.
        let data: Vec<u8> = self.buffer.iter().flat_map(|w| w.to_le_bytes()).collect();
        Ok(Pixels {
            width: self.size.0,
            height: self.size.1,
            premultiplied: true,
            format: PixelFormat::RGBA8,
            data: data.into(),
        })
    }

    fn stats(&self) -> Vec<api::Counter> {
        vec![api::Counter::new("paints", self.paints as f64)]
    }
}

vgpu_plugin_api::export_plugin! {
    renderer: ThorVg::default(),
}
