//! Shared by the vello plugins (`vello` on the GPU, `vello-cpu` on the CPU): the host's display
//! list lowered to kurbo paths, kurbo strokes and peniko paints, and played in paint order onto
//! a [`Painter`]. Both renderers thus draw exactly the same geometry and paints; only the
//! painter (a `vello::Scene` or a `vello_cpu::RenderContext`) differs.
//!
//! # What the lowering does
//! - Paths become `kurbo::BezPath`s in f64, once per scene.
//! - Every transform is `view * command.transform`, where `view` maps the scene canvas to the
//!   output size; paints keep their own transform (`paint_transform`, relative to the path's).
//! - Layers: group opacity and blend modes are one painter layer; a clip path of one shape is
//!   a clip on that layer; a clip path of several shapes (their union) and every mask are
//!   applied as a [`Painter::mask_layer`] inside an isolating layer, after the layer's content,
//!   so that the painter multiplies what it drew by their coverage. Nested clip paths are
//!   further layers (intersection); a mask on a mask masks the mask's content.
//!
//! # Limitations
//! Patterns, filters and `miter-clip` joins are refused as unsupported (the renderers do not
//! declare them, so the host never sends such scenes).

use peniko::kurbo::{self, Affine, BezPath, Point, Rect};
use peniko::{BlendMode, Color, ColorStop, Compose, Extend, Fill, Gradient, Mix};
use vgpu_plugin_api as api;
use vgpu_plugin_api::{Command, Feature, Features, PluginError, Scene};

pub use peniko;

/// A fill or stroke paint, in the path's space (before `paint_transform`).
#[derive(Clone, Debug)]
pub enum Paint {
    /// One colour, opacity folded in.
    Solid(Color),
    /// A linear or two-point radial gradient, opacity folded into its stops.
    Gradient(Gradient),
}

/// One path to fill.
pub struct FillDraw<'a> {
    /// The outline, in path space.
    pub path: &'a BezPath,
    /// Path space to output pixels.
    pub transform: Affine,
    /// Non-zero or even-odd.
    pub rule: Fill,
    /// The paint.
    pub paint: &'a Paint,
    /// Paint space to path space, for gradients.
    pub paint_transform: Option<Affine>,
    /// Whether anti-aliasing is wanted (`shape-rendering`).
    pub anti_alias: bool,
}

/// One path to stroke.
pub struct StrokeDraw<'a> {
    /// The centre line, in path space.
    pub path: &'a BezPath,
    /// Path space to output pixels (the stroke is widened in path space).
    pub transform: Affine,
    /// Width, joins, caps, dashes, with SVG's defaults made explicit.
    pub style: &'a kurbo::Stroke,
    /// The paint.
    pub paint: &'a Paint,
    /// Paint space to path space, for gradients.
    pub paint_transform: Option<Affine>,
    /// Whether anti-aliasing is wanted (`shape-rendering`).
    pub anti_alias: bool,
}

/// One raster image to draw.
pub struct ImageDraw<'a> {
    /// The pixels (RGBA8, straight alpha).
    pub image: &'a peniko::ImageData,
    /// Pixel space (`0..width x 0..height`) to output pixels.
    pub transform: Affine,
    /// Bilinear (true) or nearest (false) sampling.
    pub smooth: bool,
}

/// A clip shape of a layer.
pub struct ClipDraw<'a> {
    /// The outline, in path space.
    pub path: &'a BezPath,
    /// Path space to output pixels.
    pub transform: Affine,
    /// Clip rule.
    pub rule: Fill,
}

/// What a mask layer takes from its content.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MaskMode {
    /// Luminance (SVG's linear coefficients) times alpha.
    Luminance,
    /// Alpha.
    Alpha,
}

/// Draws the content of a mask onto the painter it is given.
pub type MaskContent<'a> = dyn FnMut(&mut dyn Painter) -> Result<(), PluginError> + 'a;

/// Where the lowered scene is drawn. Calls arrive in paint order; every `push_layer` is matched
/// by one `pop_layer`.
pub trait Painter {
    /// Fills a path.
    fn fill(&mut self, draw: &FillDraw<'_>);
    /// Strokes a path.
    fn stroke(&mut self, draw: &StrokeDraw<'_>);
    /// Draws an image.
    fn image(&mut self, draw: &ImageDraw<'_>) -> Result<(), PluginError>;
    /// Starts an isolated layer, composited at its pop with `blend` and `alpha`, clipped to
    /// `clip` (or to the whole output when `None`).
    fn push_layer(&mut self, blend: BlendMode, alpha: f32, clip: Option<&ClipDraw<'_>>);
    /// Ends the innermost layer.
    fn pop_layer(&mut self);
    /// Multiplies everything drawn so far in the innermost layer by the coverage (`mode`) of
    /// what `content` draws; outside that content the layer becomes transparent.
    fn mask_layer(
        &mut self,
        mode: MaskMode,
        content: &mut MaskContent<'_>,
    ) -> Result<(), PluginError>;
}

/// The features the lowering renders; a painter may support fewer.
pub fn lowered_features() -> Features {
    let mut f: Features = Features::common().with(&[Feature::IMAGE]);
    for mode in 1..api::BlendMode::NAMES.len() as u8 {
        if let Some(b) = Feature::blend(api::BlendMode(mode)) {
            f.insert(b);
        }
    }
    f
}

/// Figures about one lowering, for the plugins' counters.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LoweringStats {
    /// Fills and strokes drawn (clip and mask shapes included).
    pub draws: u64,
    /// Layers pushed.
    pub layers: u64,
    /// Mask layers applied (masks and clip paths of several shapes).
    pub masks: u64,
    /// Path segments in the scene's paths.
    pub segments: u64,
}

/// A scene prepared for lowering at one output size: paths converted once.
pub struct Lowering<'a> {
    scene: &'a Scene,
    view: Affine,
    paths: Vec<BezPath>,
    images: Vec<peniko::ImageData>,
    /// Output size in pixels.
    pub size: (u32, u32),
}

/// An open layer of the display list: how many painter layers it pushed, and the masks to
/// apply before the pop of each.
struct Open {
    pushes: Vec<Vec<Deferred>>,
}

#[derive(Clone, Copy)]
enum Deferred {
    Mask(u32),
    ClipUnion(u32),
}

/// A BezPath from a display-list path.
pub fn bez_path(path: &api::Path) -> BezPath {
    let mut out = BezPath::new();
    let mut pts = path
        .points
        .iter()
        .map(|p| Point::new(p.x as f64, p.y as f64));
    for verb in path.verbs.iter() {
        match *verb {
            api::Verb::MOVE_TO => pts.next().into_iter().for_each(|p| out.move_to(p)),
            api::Verb::LINE_TO => pts.next().into_iter().for_each(|p| out.line_to(p)),
            api::Verb::QUAD_TO => {
                if let (Some(c), Some(p)) = (pts.next(), pts.next()) {
                    out.quad_to(c, p);
                }
            }
            api::Verb::CUBIC_TO => {
                if let (Some(c1), Some(c2), Some(p)) = (pts.next(), pts.next(), pts.next()) {
                    out.curve_to(c1, c2, p);
                }
            }
            api::Verb::CLOSE => out.close_path(),
            _ => {}
        }
    }
    out
}

/// A kurbo affine map from an ABI transform.
pub fn affine(t: &api::Transform) -> Affine {
    Affine::new([
        t.a as f64, t.b as f64, t.c as f64, t.d as f64, t.e as f64, t.f as f64,
    ])
}

fn color(c: &api::Color, opacity: f32) -> Color {
    Color::new([c.r, c.g, c.b, (c.a * opacity).clamp(0.0, 1.0)])
}

fn extend(s: api::SpreadMode) -> Result<Extend, PluginError> {
    match s {
        api::SpreadMode::PAD => Ok(Extend::Pad),
        api::SpreadMode::REFLECT => Ok(Extend::Reflect),
        api::SpreadMode::REPEAT => Ok(Extend::Repeat),
        other => Err(PluginError::unsupported(format!("spread mode {}", other.0))),
    }
}

fn stops(stops: &[api::GradientStop], opacity: f32) -> Vec<ColorStop> {
    stops
        .iter()
        .map(|s| ColorStop::from((s.offset.clamp(0.0, 1.0), color(&s.color, opacity))))
        .collect()
}

/// SVG interpolates stops in sRGB with straight alpha (peniko's default is premultiplied, as
/// CSS does): a stop at half opacity then keeps its colour instead of fading towards black.
fn svg_interpolation(mut g: Gradient) -> Gradient {
    g.interpolation_alpha_space = peniko::InterpolationAlphaSpace::Unpremultiplied;
    g
}

/// A paint and its transform (gradient space to path space).
pub fn paint(p: &api::Paint, opacity: f32) -> Result<(Paint, Option<Affine>), PluginError> {
    let last = |s: &[api::GradientStop]| {
        s.last()
            .map(|s| Paint::Solid(color(&s.color, opacity)))
            .unwrap_or(Paint::Solid(Color::TRANSPARENT))
    };
    match p {
        api::Paint::Solid(c) => Ok((Paint::Solid(color(c, opacity)), None)),
        api::Paint::LinearGradient(g) => {
            // SVG: a gradient whose vector has no length paints its last stop.
            if g.stops.len() < 2 || g.start == g.end {
                return Ok((last(&g.stops), None));
            }
            let grad = Gradient::new_linear(
                (g.start.x as f64, g.start.y as f64),
                (g.end.x as f64, g.end.y as f64),
            )
            .with_extend(extend(g.spread)?)
            .with_stops(stops(&g.stops, opacity).as_slice());
            Ok((
                Paint::Gradient(svg_interpolation(grad)),
                Some(affine(&g.transform)),
            ))
        }
        api::Paint::RadialGradient(g) => {
            if g.stops.len() < 2 || g.radius <= 0.0 {
                return Ok((last(&g.stops), None));
            }
            let grad = Gradient::new_two_point_radial(
                (g.focal.x as f64, g.focal.y as f64),
                g.focal_radius.max(0.0),
                (g.center.x as f64, g.center.y as f64),
                g.radius,
            )
            .with_extend(extend(g.spread)?)
            .with_stops(stops(&g.stops, opacity).as_slice());
            Ok((
                Paint::Gradient(svg_interpolation(grad)),
                Some(affine(&g.transform)),
            ))
        }
        api::Paint::Pattern(_) => Err(PluginError::unsupported("pattern")),
    }
}

/// A kurbo stroke with every SVG property set explicitly (kurbo's own defaults are round joins
/// and caps; SVG's are miter joins, limit 4, and butt caps).
pub fn stroke_style(s: &api::StrokeStyle) -> Result<kurbo::Stroke, PluginError> {
    let join = match s.join {
        api::LineJoin::MITER => kurbo::Join::Miter,
        api::LineJoin::ROUND => kurbo::Join::Round,
        api::LineJoin::BEVEL => kurbo::Join::Bevel,
        api::LineJoin::MITER_CLIP => return Err(PluginError::unsupported("join:miter-clip")),
        other => return Err(PluginError::unsupported(format!("line join {}", other.0))),
    };
    let cap = match s.cap {
        api::LineCap::BUTT => kurbo::Cap::Butt,
        api::LineCap::ROUND => kurbo::Cap::Round,
        api::LineCap::SQUARE => kurbo::Cap::Square,
        other => return Err(PluginError::unsupported(format!("line cap {}", other.0))),
    };
    let mut stroke = kurbo::Stroke::new(s.width as f64)
        .with_join(join)
        .with_miter_limit(s.miter_limit.max(1.0) as f64)
        .with_caps(cap);
    let sum: f32 = s.dashes.iter().sum();
    if !s.dashes.is_empty() && sum > 0.0 && sum.is_finite() {
        stroke = stroke.with_dashes(s.dash_offset as f64, s.dashes.iter().map(|d| *d as f64));
    }
    Ok(stroke)
}

/// The peniko blend mode of an ABI blend mode.
pub fn blend_mode(b: api::BlendMode) -> Result<BlendMode, PluginError> {
    let mix = match b {
        api::BlendMode::NORMAL => Mix::Normal,
        api::BlendMode::MULTIPLY => Mix::Multiply,
        api::BlendMode::SCREEN => Mix::Screen,
        api::BlendMode::OVERLAY => Mix::Overlay,
        api::BlendMode::DARKEN => Mix::Darken,
        api::BlendMode::LIGHTEN => Mix::Lighten,
        api::BlendMode::COLOR_DODGE => Mix::ColorDodge,
        api::BlendMode::COLOR_BURN => Mix::ColorBurn,
        api::BlendMode::HARD_LIGHT => Mix::HardLight,
        api::BlendMode::SOFT_LIGHT => Mix::SoftLight,
        api::BlendMode::DIFFERENCE => Mix::Difference,
        api::BlendMode::EXCLUSION => Mix::Exclusion,
        api::BlendMode::HUE => Mix::Hue,
        api::BlendMode::SATURATION => Mix::Saturation,
        api::BlendMode::COLOR => Mix::Color,
        api::BlendMode::LUMINOSITY => Mix::Luminosity,
        api::BlendMode::PLUS_LIGHTER => {
            return Ok(BlendMode::new(Mix::Normal, Compose::PlusLighter))
        }
        other => return Err(PluginError::unsupported(format!("blend mode {}", other.0))),
    };
    Ok(BlendMode::new(mix, Compose::SrcOver))
}

fn fill_rule(r: api::FillRule) -> Fill {
    if r == api::FillRule::EVEN_ODD {
        Fill::EvenOdd
    } else {
        Fill::NonZero
    }
}

/// The normal blend mode (`Mix::Normal`, source-over).
pub const NORMAL: BlendMode = BlendMode {
    mix: Mix::Normal,
    compose: Compose::SrcOver,
};

/// The opaque paint clip shapes are drawn with when a clip becomes a mask.
const OPAQUE: Paint = Paint::Solid(Color::BLACK);

impl<'a> Lowering<'a> {
    /// Converts the scene's paths and images for output `width x height`.
    pub fn new(scene: &'a Scene, width: u32, height: u32) -> Lowering<'a> {
        let sx = width as f64 / (scene.width as f64).max(1e-9);
        let sy = height as f64 / (scene.height as f64).max(1e-9);
        let mut images = Vec::new();
        collect_images(&scene.commands, &mut images);
        for m in scene.masks.iter() {
            collect_images(&m.commands, &mut images);
        }
        Lowering {
            scene,
            view: Affine::scale_non_uniform(sx, sy),
            paths: scene.paths.iter().map(bez_path).collect(),
            images,
            size: (width, height),
        }
    }

    /// The whole output as a rectangle.
    pub fn canvas(&self) -> Rect {
        Rect::new(0.0, 0.0, self.size.0 as f64, self.size.1 as f64)
    }

    /// Figures about the scene, before any painting.
    pub fn segments(&self) -> u64 {
        self.paths.iter().map(|p| p.elements().len() as u64).sum()
    }

    fn path(&self, index: u32) -> Result<&BezPath, PluginError> {
        self.paths
            .get(index as usize)
            .ok_or_else(|| PluginError::invalid_input(format!("path index {index} out of range")))
    }

    /// Plays the whole display list onto `painter`.
    pub fn draw(&self, painter: &mut dyn Painter) -> Result<LoweringStats, PluginError> {
        let mut stats = LoweringStats {
            segments: self.segments(),
            ..Default::default()
        };
        let mut image_index = 0;
        self.commands(&self.scene.commands, painter, &mut stats, &mut image_index)?;
        Ok(stats)
    }

    fn commands(
        &self,
        commands: &[Command],
        painter: &mut dyn Painter,
        stats: &mut LoweringStats,
        image_index: &mut usize,
    ) -> Result<(), PluginError> {
        let mut open: Vec<Open> = Vec::new();
        for cmd in commands {
            match cmd {
                Command::Fill(f) => {
                    let (paint, paint_transform) = paint(&f.paint, f.opacity)?;
                    painter.fill(&FillDraw {
                        path: self.path(f.path)?,
                        transform: self.view * affine(&f.transform),
                        rule: fill_rule(f.rule),
                        paint: &paint,
                        paint_transform,
                        anti_alias: f.anti_alias,
                    });
                    stats.draws += 1;
                }
                Command::Stroke(s) => {
                    if !(s.style.width > 0.0 && s.style.width.is_finite()) {
                        continue;
                    }
                    let (paint, paint_transform) = paint(&s.paint, s.opacity)?;
                    painter.stroke(&StrokeDraw {
                        path: self.path(s.path)?,
                        transform: self.view * affine(&s.transform),
                        style: &stroke_style(&s.style)?,
                        paint: &paint,
                        paint_transform,
                        anti_alias: s.anti_alias,
                    });
                    stats.draws += 1;
                }
                Command::Image(img) => {
                    let data = self
                        .images
                        .get(*image_index)
                        .ok_or_else(|| PluginError::internal("image list out of step"))?;
                    *image_index += 1;
                    painter.image(&ImageDraw {
                        image: data,
                        transform: self.view * affine(&img.transform),
                        smooth: img.smooth,
                    })?;
                    stats.draws += 1;
                }
                Command::PushLayer(layer) => {
                    open.push(self.push(layer, painter, stats)?);
                }
                Command::PopLayer => {
                    let layer = open
                        .pop()
                        .ok_or_else(|| PluginError::invalid_input("PopLayer without PushLayer"))?;
                    self.pop(layer, painter, stats)?;
                }
            }
        }
        if !open.is_empty() {
            return Err(PluginError::invalid_input("PushLayer without PopLayer"));
        }
        Ok(())
    }

    fn push(
        &self,
        layer: &api::Layer,
        painter: &mut dyn Painter,
        stats: &mut LoweringStats,
    ) -> Result<Open, PluginError> {
        if !layer.filters.is_empty() {
            return Err(PluginError::unsupported("filters"));
        }
        let mut pushes = Vec::new();
        // The clip chain: the layer's clip path, then the clip path that clips it, and so on.
        let mut clips = Vec::new();
        let mut next = layer.clip.into_option();
        while let Some(c) = next {
            if clips.contains(&c) || clips.len() > 64 {
                return Err(PluginError::invalid_input(
                    "clip paths clip each other in a loop",
                ));
            }
            let clip = self
                .scene
                .clips
                .get(c as usize)
                .ok_or_else(|| PluginError::invalid_input(format!("clip {c} out of range")))?;
            clips.push(c);
            next = clip.clip.into_option();
        }
        let single = |c: u32| {
            let shapes = &self.scene.clips[c as usize].shapes;
            (shapes.len() == 1).then(|| &shapes[0])
        };
        // The layer itself, with its first clip when that is one shape.
        let first_single = clips.first().and_then(|c| single(*c));
        let clip_draw = match first_single {
            Some(s) => Some(ClipDraw {
                path: self.path(s.path)?,
                transform: self.view * affine(&s.transform),
                rule: fill_rule(s.rule),
            }),
            None => None,
        };
        painter.push_layer(blend_mode(layer.blend)?, layer.opacity, clip_draw.as_ref());
        stats.layers += 1;
        pushes.push(Vec::new());
        for (i, c) in clips.iter().enumerate() {
            if i == 0 && first_single.is_some() {
                continue;
            }
            match single(*c) {
                Some(s) => painter.push_layer(
                    NORMAL,
                    1.0,
                    Some(&ClipDraw {
                        path: self.path(s.path)?,
                        transform: self.view * affine(&s.transform),
                        rule: fill_rule(s.rule),
                    }),
                ),
                None => painter.push_layer(NORMAL, 1.0, None),
            }
            stats.layers += 1;
            pushes.push(match single(*c) {
                Some(_) => Vec::new(),
                None => vec![Deferred::ClipUnion(*c)],
            });
        }
        if let Some(m) = layer.mask.into_option() {
            let mask = self.mask(m)?;
            let rect =
                BezPath::from_vec(kurbo::Shape::path_elements(&rect(&mask.rect), 0.1).collect());
            painter.push_layer(
                NORMAL,
                1.0,
                Some(&ClipDraw {
                    path: &rect,
                    transform: self.view * affine(&mask.transform),
                    rule: Fill::NonZero,
                }),
            );
            stats.layers += 1;
            pushes.push(vec![Deferred::Mask(m)]);
        }
        Ok(Open { pushes })
    }

    fn pop(
        &self,
        layer: Open,
        painter: &mut dyn Painter,
        stats: &mut LoweringStats,
    ) -> Result<(), PluginError> {
        for deferred in layer.pushes.into_iter().rev() {
            for d in deferred {
                self.apply(d, painter, stats)?;
            }
            painter.pop_layer();
        }
        Ok(())
    }

    fn mask(&self, m: u32) -> Result<&api::Mask, PluginError> {
        self.scene
            .masks
            .get(m as usize)
            .ok_or_else(|| PluginError::invalid_input(format!("mask {m} out of range")))
    }

    fn apply(
        &self,
        d: Deferred,
        painter: &mut dyn Painter,
        stats: &mut LoweringStats,
    ) -> Result<(), PluginError> {
        stats.masks += 1;
        match d {
            Deferred::ClipUnion(c) => {
                let clip = &self.scene.clips[c as usize];
                let mut shapes = Vec::with_capacity(clip.shapes.len());
                for s in clip.shapes.iter() {
                    shapes.push((self.path(s.path)?, self.view * affine(&s.transform), s.rule));
                }
                stats.draws += shapes.len() as u64;
                painter.mask_layer(MaskMode::Alpha, &mut |p: &mut dyn Painter| {
                    for (path, transform, rule) in &shapes {
                        p.fill(&FillDraw {
                            path,
                            transform: *transform,
                            rule: fill_rule(*rule),
                            paint: &OPAQUE,
                            paint_transform: None,
                            anti_alias: true,
                        });
                    }
                    Ok(())
                })
            }
            Deferred::Mask(m) => {
                let mask = self.mask(m)?;
                let mode = if mask.kind == api::MaskKind::ALPHA {
                    MaskMode::Alpha
                } else {
                    MaskMode::Luminance
                };
                // The mask's images come after every image of the main list, in mask order.
                let mut index = self.mask_image_start(m);
                let mut inner = LoweringStats::default();
                let result = painter.mask_layer(mode, &mut |p: &mut dyn Painter| {
                    match mask.mask.into_option() {
                        // A mask on the mask: its content, masked in a layer of its own.
                        Some(inner_mask) => {
                            let wrapper = api::Layer {
                                opacity: 1.0,
                                blend: api::BlendMode::NORMAL,
                                clip: None.into(),
                                mask: Some(inner_mask).into(),
                                filters: Default::default(),
                            };
                            let open = self.push(&wrapper, p, &mut inner)?;
                            self.commands(&mask.commands, p, &mut inner, &mut index)?;
                            self.pop(open, p, &mut inner)
                        }
                        None => self.commands(&mask.commands, p, &mut inner, &mut index),
                    }
                });
                stats.draws += inner.draws;
                stats.layers += inner.layers;
                stats.masks += inner.masks;
                result
            }
        }
    }

    /// Index into `images` of the first image of mask `m`.
    fn mask_image_start(&self, m: u32) -> usize {
        let mut n = count_images(&self.scene.commands);
        for mask in self.scene.masks.iter().take(m as usize) {
            n += count_images(&mask.commands);
        }
        n
    }
}

fn rect(r: &api::Rect) -> Rect {
    Rect::new(
        r.x as f64,
        r.y as f64,
        (r.x + r.width) as f64,
        (r.y + r.height) as f64,
    )
}

fn count_images(commands: &[Command]) -> usize {
    commands
        .iter()
        .filter(|c| matches!(c, Command::Image(_)))
        .count()
}

fn collect_images(commands: &[Command], out: &mut Vec<peniko::ImageData>) {
    for c in commands {
        if let Command::Image(img) = c {
            out.push(peniko::ImageData {
                data: peniko::Blob::from(img.rgba8.to_vec()),
                format: peniko::ImageFormat::Rgba8,
                alpha_type: peniko::ImageAlphaType::Alpha,
                width: img.width,
                height: img.height,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn svg_stroke_defaults_are_explicit() {
        let s = stroke_style(&api::StrokeStyle {
            width: 2.0,
            cap: api::LineCap::BUTT,
            join: api::LineJoin::MITER,
            miter_limit: 4.0,
            dashes: vec![0.0, 0.0].into(),
            dash_offset: 0.0,
        })
        .unwrap();
        assert_eq!(s.join, kurbo::Join::Miter);
        assert_eq!(s.start_cap, kurbo::Cap::Butt);
        assert_eq!(s.end_cap, kurbo::Cap::Butt);
        assert_eq!(s.miter_limit, 4.0);
        // A dash pattern that sums to zero is a solid line (SVG).
        assert!(s.dash_pattern.is_empty());
    }

    #[test]
    fn zero_length_gradient_paints_its_last_stop() {
        let stop = |offset, r| api::GradientStop {
            offset,
            color: api::Color {
                r,
                g: 0.0,
                b: 0.0,
                a: 1.0,
            },
        };
        let g = api::Paint::LinearGradient(api::LinearGradient {
            start: api::Point { x: 1.0, y: 1.0 },
            end: api::Point { x: 1.0, y: 1.0 },
            stops: vec![stop(0.0, 0.0), stop(1.0, 1.0)].into(),
            spread: api::SpreadMode::PAD,
            transform: api::Transform::IDENTITY,
        });
        match paint(&g, 0.5).unwrap() {
            (Paint::Solid(c), None) => assert_eq!(c.components, [1.0, 0.0, 0.0, 0.5]),
            other => panic!("expected a solid paint, got {other:?}"),
        }
    }

    #[test]
    fn paths_keep_every_verb() {
        let p = api::Path {
            verbs: vec![
                api::Verb::MOVE_TO,
                api::Verb::LINE_TO,
                api::Verb::QUAD_TO,
                api::Verb::CUBIC_TO,
                api::Verb::CLOSE,
            ]
            .into(),
            points: (0..7)
                .map(|i| api::Point {
                    x: i as f32,
                    y: 0.0,
                })
                .collect::<Vec<_>>()
                .into(),
        };
        let b = bez_path(&p);
        assert_eq!(b.elements().len(), 5);
        assert_eq!(
            b.elements()[3],
            kurbo::PathEl::CurveTo((4.0, 0.0).into(), (5.0, 0.0).into(), (6.0, 0.0).into())
        );
    }

    #[test]
    fn every_blend_feature_maps_to_a_peniko_mode() {
        for mode in 0..api::BlendMode::NAMES.len() as u8 {
            assert!(blend_mode(api::BlendMode(mode)).is_ok(), "{mode}");
        }
        assert!(lowered_features().contains(Feature::blend(api::BlendMode::HUE).unwrap()));
        assert!(!lowered_features().contains(Feature::PATTERN));
        assert!(!lowered_features().contains(Feature::JOIN_MITER_CLIP));
    }
}
