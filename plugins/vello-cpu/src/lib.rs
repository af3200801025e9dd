//! vello-cpu: vello's CPU sparse-strip renderer (vello_cpu 0.5), drawing the same lowered
//! display list as the `vello` GPU plugin (through `vgpu-vello-common`).
//!
//! `prepare` records the scene into a `vello_cpu::RenderContext`: flattening, strip generation
//! and coarse rasterisation happen there, the way vello_cpu works; `render` runs the fine
//! rasteriser into a pixmap (cleared first); `read_pixels` copies it out (premultiplied RGBA8).
//! Masks (and clip paths of several shapes) are rendered into a mask pixmap in `prepare`.
//!
//! # Features
//! Fills (both rules), strokes (width, caps, joins, miter limit, dashes), solid, linear and
//! two-point radial paints (pad, reflect, repeat), group opacity, every blend mode, clip paths
//! (nested, and of several shapes), luminance and alpha masks, images, text (as paths), and
//! `shape-rendering="crispEdges"` (aliased drawing with a 50% coverage threshold).
//!
//! # Knobs
//! - `threads` (0, 1, 2, 4, 8; default 0): 0 renders on the calling thread, as resvg does, so
//!   the two compare fairly; N > 0 uses vello_cpu's dispatcher with N worker threads.
//! - `pipeline` (`u8`, `f32`; default `u8`): vello_cpu's fast u8/u16 fine pipeline, or its f32
//!   one (`RenderMode::OptimizeQuality`).
//!
//! # Limitations
//! No patterns, filters or `miter-clip` joins: `info()` does not declare them.

use vello_cpu::kurbo::{Affine, Rect};
use vello_cpu::peniko::{BlendMode, Color, Compose, Fill, Mix};
use vello_cpu::{
    Image, ImageSource, Mask, PaintType, Pixmap, RasterizerSettings, RenderContext, RenderMode,
    RenderSettings, Resources,
};
use vgpu_plugin_api::{
    knob, Counter, Feature, Features, InitOptions, KnobKind, KnobSetting, KnobSpec, KnobValue,
    Pixels, PluginError, Property, RendererInfo, RendererKind, RendererPlugin, Scene, SceneInput,
};
use vgpu_vello_common::{
    lowered_features, ClipDraw, FillDraw, ImageDraw, Lowering, MaskContent, MaskMode, Paint,
    Painter, StrokeDraw,
};

const THREADS: [i64; 5] = [0, 1, 2, 4, 8];
const PIPELINES: [&str; 2] = ["u8", "f32"];
/// Coverage above which an aliased (`crispEdges`) pixel is painted: half of 255.
const ALIASING_THRESHOLD: u8 = 127;

/// The renderer.
#[derive(Default)]
pub struct VelloCpu {
    frame: Option<Prepared>,
    resources: Resources,
}

struct Prepared {
    ctx: RenderContext,
    pixmap: Pixmap,
    threads: u16,
    mode: RenderMode,
    counters: Vec<(&'static str, f64)>,
    frames: u64,
}

/// Plays the lowered display list into a `RenderContext`.
struct ContextPainter<'a> {
    ctx: &'a mut RenderContext,
    settings: RenderSettings,
    canvas: Rect,
}

fn paint_type(p: &Paint) -> PaintType {
    match p {
        Paint::Solid(c) => PaintType::Solid(*c),
        Paint::Gradient(g) => PaintType::Gradient(g.clone()),
    }
}

impl ContextPainter<'_> {
    fn set_paint(&mut self, paint: &Paint, transform: Affine, paint_transform: Option<Affine>) {
        self.ctx.set_transform(transform);
        self.ctx.set_paint(paint_type(paint));
        self.ctx
            .set_paint_transform(paint_transform.unwrap_or(Affine::IDENTITY));
    }

    fn set_anti_alias(&mut self, on: bool) {
        self.ctx
            .set_aliasing_threshold((!on).then_some(ALIASING_THRESHOLD));
    }
}

impl Painter for ContextPainter<'_> {
    fn fill(&mut self, d: &FillDraw<'_>) {
        self.set_paint(d.paint, d.transform, d.paint_transform);
        self.set_anti_alias(d.anti_alias);
        self.ctx.set_fill_rule(d.rule);
        self.ctx.fill_path(d.path);
    }

    fn stroke(&mut self, d: &StrokeDraw<'_>) {
        self.set_paint(d.paint, d.transform, d.paint_transform);
        self.set_anti_alias(d.anti_alias);
        self.ctx.set_stroke(d.style.clone());
        self.ctx.stroke_path(d.path);
    }

    fn image(&mut self, d: &ImageDraw<'_>) -> Result<(), PluginError> {
        if d.image.width > u16::MAX as u32 || d.image.height > u16::MAX as u32 {
            return Err(PluginError::unsupported(format!(
                "an image of {}x{} pixels (vello_cpu takes up to 65535 per side)",
                d.image.width, d.image.height
            )));
        }
        let quality = if d.smooth {
            vello_cpu::peniko::ImageQuality::Medium
        } else {
            vello_cpu::peniko::ImageQuality::Low
        };
        let image = Image {
            image: ImageSource::from_peniko_image_data(d.image),
            sampler: vello_cpu::peniko::ImageSampler {
                quality,
                ..Default::default()
            },
        };
        self.ctx.set_transform(d.transform);
        self.ctx.set_paint(PaintType::Image(image));
        self.ctx.set_paint_transform(Affine::IDENTITY);
        self.set_anti_alias(true);
        self.ctx.set_fill_rule(Fill::NonZero);
        self.ctx.fill_rect(&Rect::new(
            0.0,
            0.0,
            d.image.width as f64,
            d.image.height as f64,
        ));
        Ok(())
    }

    fn push_layer(&mut self, blend: BlendMode, alpha: f32, clip: Option<&ClipDraw<'_>>) {
        self.set_anti_alias(true);
        match clip {
            Some(c) => {
                self.ctx.set_transform(c.transform);
                self.ctx.set_fill_rule(c.rule);
                self.ctx
                    .push_layer(Some(c.path), Some(blend), Some(alpha), None, None);
            }
            None => {
                self.ctx.set_transform(Affine::IDENTITY);
                self.ctx
                    .push_layer(None, Some(blend), Some(alpha), None, None);
            }
        }
    }

    fn pop_layer(&mut self) {
        self.ctx.pop_layer();
    }

    fn mask_layer(
        &mut self,
        mode: MaskMode,
        content: &mut MaskContent<'_>,
    ) -> Result<(), PluginError> {
        let (w, h) = (self.ctx.width(), self.ctx.height());
        // The mask's content, rendered on its own (single-threaded: it is part of `prepare`).
        let mut mask_ctx = RenderContext::new_with(
            w,
            h,
            RenderSettings {
                num_threads: 0,
                ..self.settings
            },
        );
        content(&mut ContextPainter {
            ctx: &mut mask_ctx,
            settings: self.settings,
            canvas: self.canvas,
        })?;
        mask_ctx.flush();
        let mut pixmap = Pixmap::new(w, h);
        mask_ctx.render(&mut pixmap, &mut Resources::new());
        let mask = match mode {
            MaskMode::Luminance => Mask::new_luminance(&pixmap),
            MaskMode::Alpha => Mask::new_alpha(&pixmap),
        };
        // An opaque canvas, masked, composited destination-in: the layer keeps its content
        // where the mask covers it.
        self.set_anti_alias(true);
        self.ctx.set_transform(Affine::IDENTITY);
        self.ctx.push_layer(
            None,
            Some(BlendMode::new(Mix::Normal, Compose::DestIn)),
            None,
            Some(mask),
            None,
        );
        self.ctx.set_paint(PaintType::Solid(Color::BLACK));
        self.ctx.set_paint_transform(Affine::IDENTITY);
        self.ctx.set_fill_rule(Fill::NonZero);
        self.ctx.fill_rect(&self.canvas);
        self.ctx.pop_layer();
        Ok(())
    }
}

fn supported_features() -> Features {
    let mut f = lowered_features();
    f.insert(Feature::NO_ANTI_ALIAS);
    f
}

impl RendererPlugin for VelloCpu {
    fn info(&self) -> RendererInfo {
        RendererInfo {
            name: "vello-cpu".into(),
            version: format!("{} (vello_cpu 0.5)", env!("CARGO_PKG_VERSION")).into(),
            kind: RendererKind::CPU,
            input: SceneInput::SCENE,
            features: supported_features(),
            knobs: vec![
                KnobSpec {
                    name: "threads".into(),
                    doc: "worker threads (0: on the calling thread, like resvg)".into(),
                    kind: KnobKind::Int {
                        choices: THREADS.to_vec().into(),
                        default: 0,
                    },
                },
                KnobSpec {
                    name: "pipeline".into(),
                    doc: "fine rasteriser: u8 (fast) or f32 (more precise colour)".into(),
                    kind: KnobKind::Choice {
                        choices: PIPELINES.iter().map(|p| (*p).into()).collect(),
                        default: 0,
                    },
                },
            ]
            .into(),
        }
    }

    fn init(&mut self, _options: &InitOptions) -> Result<Vec<Property>, PluginError> {
        let level = vello_cpu::Level::try_detect().unwrap_or(vello_cpu::Level::baseline());
        Ok(vec![Property::new("simd", format!("{level:?}"))])
    }

    fn prepare(
        &mut self,
        scene: &Scene,
        width: u32,
        height: u32,
        knobs: &[KnobSetting],
    ) -> Result<(), PluginError> {
        let threads = match knob(knobs, "threads") {
            Some(KnobValue::Int(n)) if THREADS.contains(n) => *n as u16,
            Some(other) => return Err(PluginError::invalid_input(format!("threads {other}"))),
            None => 0,
        };
        let mode = match knob(knobs, "pipeline") {
            Some(KnobValue::Text(t)) if t.as_str() == "f32" => RenderMode::OptimizeQuality,
            Some(KnobValue::Text(t)) if t.as_str() == "u8" => RenderMode::OptimizeSpeed,
            Some(other) => return Err(PluginError::invalid_input(format!("pipeline {other}"))),
            None => RenderMode::OptimizeSpeed,
        };
        let (w, h) = match (u16::try_from(width), u16::try_from(height)) {
            (Ok(w), Ok(h)) => (w, h),
            _ => {
                return Err(PluginError::unsupported(format!(
                    "an output of {width}x{height} (vello_cpu takes up to 65535 per side)"
                )))
            }
        };
        let settings = RenderSettings {
            num_threads: threads,
            ..RenderSettings::default()
        };
        // Reuse the context (and its thread pool) when nothing but the scene changed.
        let mut ctx = match self.frame.take() {
            Some(f) if f.ctx.width() == w && f.ctx.height() == h && f.threads == threads => {
                let mut ctx = f.ctx;
                ctx.reset();
                ctx
            }
            _ => RenderContext::new_with(w, h, settings),
        };
        let lowering = Lowering::new(scene, width, height);
        let stats = lowering.draw(&mut ContextPainter {
            ctx: &mut ctx,
            settings,
            canvas: lowering.canvas(),
        })?;
        ctx.flush();
        let counters = vec![
            ("path_segments", stats.segments as f64),
            ("draws", stats.draws as f64),
            ("layers", stats.layers as f64),
            ("mask_layers", stats.masks as f64),
            ("threads", threads as f64),
        ];
        self.frame = Some(Prepared {
            ctx,
            pixmap: Pixmap::new(w, h),
            threads,
            mode,
            counters,
            frames: 0,
        });
        Ok(())
    }

    fn render(&mut self) -> Result<(), PluginError> {
        let f = self
            .frame
            .as_mut()
            .ok_or_else(|| PluginError::internal("render before prepare"))?;
        let settings = RasterizerSettings {
            render_mode: f.mode,
            ..RasterizerSettings::default()
        };
        f.ctx
            .render_with(&mut f.pixmap, &mut self.resources, settings);
        f.frames += 1;
        Ok(())
    }

    fn read_pixels(&mut self) -> Result<Pixels, PluginError> {
        let f = self
            .frame
            .as_ref()
            .ok_or_else(|| PluginError::internal("read_pixels before prepare"))?;
        Ok(Pixels {
            width: f.pixmap.width() as u32,
            height: f.pixmap.height() as u32,
            premultiplied: true,
            format: vgpu_plugin_api::PixelFormat::RGBA8,
            data: f.pixmap.data_as_u8_slice().to_vec().into(),
        })
    }

    fn stats(&self) -> Vec<Counter> {
        match &self.frame {
            Some(f) => f
                .counters
                .iter()
                .map(|(n, v)| Counter::new(*n, *v))
                .chain([Counter::new("frames", f.frames as f64)])
                .collect(),
            None => vec![],
        }
    }
}

vgpu_plugin_api::export_plugin! {
    renderer: VelloCpu::default(),
}
