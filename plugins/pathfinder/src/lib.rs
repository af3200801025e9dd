//! pathfinder: Pathfinder 3 (the pathfinder 0.5 crates), the GPU path renderer the thesis
//! compared, on OpenGL 3.3 core through EGL. EGL is loaded at run time (libEGL.so.1), so the
//! workspace builds on a machine without GL development packages; without a GL driver `init`
//! says so in one line. On a headless machine Mesa's llvmpipe serves, through EGL's
//! surfaceless platform and a pbuffer-capable config.
//!
//! `prepare` builds a `pathfinder_renderer::Scene` in output pixels: outlines (strokes turned
//! into fills on the CPU, dashes cut first), paints and clip paths, and an RGBA8 framebuffer.
//! `render` is one Pathfinder frame as an application runs it: the scene is built (tiled on
//! the CPU, single-threaded) and its commands drawn, then `glFinish`; `read_pixels` reads the
//! framebuffer back.
//!
//! # Features
//! Fills (both rules), strokes (width, caps, miter/round/bevel joins, dashes; the dashes cut by
//! kurbo), solid paints, linear gradients (pad spread), clip paths of one shape on a layer with
//! no other effect, text (as paths).
//!
//! # Limitations
//! Pathfinder 0.5's gradients have no spread modes and no transform: linear gradients are
//! mapped into output space exactly. Radial gradients are not declared: Pathfinder 0.5 paints
//! their fully covered tiles black on Mesa llvmpipe (edge tiles are right). No group opacity, masks, blend modes,
//! images, patterns or filters (they need Pathfinder's render targets, not wired up here),
//! no `miter-clip` joins and no `shape-rendering="crispEdges"`: `info()` does not declare them.
//! Clip paths of several shapes, nested clip paths and clipped layers inside clipped layers are
//! refused in `prepare`.

use std::sync::{Arc, Mutex};

use khronos_egl as egl;
use pathfinder_color::{ColorF, ColorU};
use pathfinder_content::fill::FillRule;
use pathfinder_content::gradient::Gradient;
use pathfinder_content::outline::{Contour, Outline};
use pathfinder_content::stroke::{LineCap, LineJoin, OutlineStrokeToFill, StrokeStyle};
use pathfinder_geometry::line_segment::LineSegment2F;
use pathfinder_geometry::rect::{RectF, RectI};
use pathfinder_geometry::transform2d::{Matrix2x2F, Transform2F};
use pathfinder_geometry::vector::{Vector2F, Vector2I};
use pathfinder_gl::{GLDevice, GLFramebuffer, GLVersion};
use pathfinder_gpu::{Device, RenderTarget, TextureData, TextureFormat};
use pathfinder_renderer::concurrent::executor::SequentialExecutor;
use pathfinder_renderer::gpu::options::{DestFramebuffer, RendererOptions};
use pathfinder_renderer::gpu::renderer::Renderer;
use pathfinder_renderer::gpu_data::RenderCommand;
use pathfinder_renderer::options::BuildOptions;
use pathfinder_renderer::paint::Paint;
use pathfinder_renderer::scene::{ClipPath, ClipPathId, DrawPath, Scene as PfScene};
use pathfinder_resources::embedded::EmbeddedResourceLoader;
use vgpu_plugin_api as api;
use vgpu_plugin_api::{
    Command, Counter, Feature, Features, InitOptions, KnobSetting, Pixels, PluginError, Property,
    RendererInfo, RendererKind, RendererPlugin, Scene, SceneInput,
};
use vgpu_vello_common::bez_path;
use vgpu_vello_common::peniko::kurbo::{self, PathEl};

/// EGL's surfaceless platform (EGL_MESA_platform_surfaceless).
const PLATFORM_SURFACELESS_MESA: egl::Enum = 0x31DD;

/// The renderer.
#[derive(Default)]
pub struct Pathfinder {
    gl: Option<Gl>,
    frame: Option<Prepared>,
}

/// The EGL context, current on the calling thread, and Pathfinder's renderer on it.
struct Gl {
    egl: egl::DynamicInstance<egl::EGL1_4>,
    display: egl::Display,
    context: egl::Context,
    surface: egl::Surface,
    renderer: Renderer<GLDevice>,
}

struct Prepared {
    scene: PfScene,
    size: Vector2I,
    counters: Vec<(&'static str, f64)>,
    frames: u64,
}

impl Drop for Gl {
    fn drop(&mut self) {
        let _ = self.egl.make_current(self.display, None, None, None);
        let _ = self.egl.destroy_surface(self.display, self.surface);
        let _ = self.egl.destroy_context(self.display, self.context);
    }
}

fn device_error(what: &str, e: impl std::fmt::Display) -> PluginError {
    PluginError::device(format!("{what}: {e}"))
}

impl Gl {
    fn new() -> Result<(Gl, Vec<Property>), PluginError> {
        // SAFETY: loading libEGL runs its initialisers; it is the system's EGL loader.
        let egl = unsafe { egl::DynamicInstance::<egl::EGL1_4>::load_required() }.map_err(|e| {
            PluginError::device(format!(
                "no GL driver: cannot load libEGL.so.1 ({e}); install libegl1 libegl-mesa0 libgl1-mesa-dri for Mesa's llvmpipe"
            ))
        })?;
        let display = surfaceless_display(&egl)
            // SAFETY: EGL_DEFAULT_DISPLAY is always a valid native display id.
            .or_else(|| unsafe { egl.get_display(egl::DEFAULT_DISPLAY) })
            .ok_or_else(|| PluginError::device("no EGL display (surfaceless or default): no GL driver; install libegl-mesa0 libgl1-mesa-dri for Mesa's llvmpipe"))?;
        egl.initialize(display)
            .map_err(|e| device_error("cannot initialise EGL", e))?;
        egl.bind_api(egl::OPENGL_API)
            .map_err(|e| device_error("EGL has no desktop OpenGL", e))?;
        let config = egl
            .choose_first_config(
                display,
                &[
                    egl::SURFACE_TYPE,
                    egl::PBUFFER_BIT,
                    egl::RENDERABLE_TYPE,
                    egl::OPENGL_BIT,
                    egl::RED_SIZE,
                    8,
                    egl::GREEN_SIZE,
                    8,
                    egl::BLUE_SIZE,
                    8,
                    egl::ALPHA_SIZE,
                    8,
                    egl::NONE,
                ],
            )
            .map_err(|e| device_error("cannot choose an EGL config", e))?
            .ok_or_else(|| PluginError::device("no EGL config with pbuffers and OpenGL"))?;
        let context = egl
            .create_context(
                display,
                config,
                None,
                &[
                    egl::CONTEXT_MAJOR_VERSION,
                    3,
                    egl::CONTEXT_MINOR_VERSION,
                    3,
                    egl::CONTEXT_OPENGL_PROFILE_MASK,
                    egl::CONTEXT_OPENGL_CORE_PROFILE_BIT,
                    egl::NONE,
                ],
            )
            .map_err(|e| device_error("cannot create an OpenGL 3.3 core context", e))?;
        let surface = egl
            .create_pbuffer_surface(display, config, &[egl::WIDTH, 1, egl::HEIGHT, 1, egl::NONE])
            .map_err(|e| device_error("cannot create a pbuffer", e))?;
        egl.make_current(display, Some(surface), Some(surface), Some(context))
            .map_err(|e| device_error("cannot make the context current", e))?;
        gl::load_with(|name| {
            egl.get_proc_address(name)
                .map_or(std::ptr::null(), |f| f as *const std::ffi::c_void)
        });
        let string = |name| {
            // SAFETY: the context is current; GetString returns a static NUL-terminated string
            // or NULL.
            unsafe {
                let p = gl::GetString(name);
                if p.is_null() {
                    String::new()
                } else {
                    std::ffi::CStr::from_ptr(p as *const std::ffi::c_char)
                        .to_string_lossy()
                        .into_owned()
                }
            }
        };
        let props = vec![
            Property::new("adapter", string(gl::RENDERER)),
            Property::new("backend", "OpenGL (EGL)"),
            Property::new(
                "driver",
                format!("{} {}", string(gl::VENDOR), string(gl::VERSION)),
            ),
        ];
        let device = GLDevice::new(GLVersion::GL3, 0);
        let size = Vector2I::new(1, 1);
        let fb = framebuffer(&device, size);
        let renderer = Renderer::new(
            device,
            &EmbeddedResourceLoader::new(),
            DestFramebuffer::Other(fb),
            RendererOptions {
                background_color: Some(ColorF::transparent_black()),
            },
        );
        Ok((
            Gl {
                egl,
                display,
                context,
                surface,
                renderer,
            },
            props,
        ))
    }
}

fn surfaceless_display(egl: &egl::DynamicInstance<egl::EGL1_4>) -> Option<egl::Display> {
    // EGL 1.5's eglGetPlatformDisplay, when the library has it.
    let egl15 = egl.upcast::<egl::EGL1_5>()?;
    // SAFETY: the surfaceless platform takes EGL_DEFAULT_DISPLAY as its native display.
    unsafe {
        egl15
            .get_platform_display(
                PLATFORM_SURFACELESS_MESA,
                egl::DEFAULT_DISPLAY,
                &[egl::ATTRIB_NONE],
            )
            .ok()
    }
}

fn framebuffer(device: &GLDevice, size: Vector2I) -> GLFramebuffer {
    let texture = device.create_texture(TextureFormat::RGBA8, size);
    device.create_framebuffer(texture)
}

fn supported_features() -> Features {
    Features::common().without(&[
        Feature::PAINT_RADIAL,
        Feature::SPREAD_REFLECT,
        Feature::SPREAD_REPEAT,
        Feature::GROUP_OPACITY,
        Feature::MASK,
    ])
}

fn transform(t: &api::Transform) -> Transform2F {
    Transform2F {
        matrix: Matrix2x2F::row_major(t.a, t.c, t.b, t.d),
        vector: Vector2F::new(t.e, t.f),
    }
}

/// A Pathfinder outline from kurbo path elements. Contours of a single point are dropped:
/// Pathfinder 0.5 panics on them (an index of -1 in its tiler; resvg's `M-L-M` test), and
/// they enclose nothing (a zero-length subpath's round or square cap is lost).
fn outline_from(elements: impl IntoIterator<Item = PathEl>) -> Outline {
    let v = |p: kurbo::Point| Vector2F::new(p.x as f32, p.y as f32);
    let mut out = Outline::new();
    let mut contour = Contour::new();
    let flush = |c: &mut Contour, out: &mut Outline| {
        let c = std::mem::replace(c, Contour::new());
        if c.len() >= 2 {
            out.push_contour(c);
        }
    };
    for el in elements {
        match el {
            PathEl::MoveTo(p) => {
                flush(&mut contour, &mut out);
                contour.push_endpoint(v(p));
            }
            PathEl::LineTo(p) => contour.push_endpoint(v(p)),
            PathEl::QuadTo(c, p) => contour.push_quadratic(v(c), v(p)),
            PathEl::CurveTo(c1, c2, p) => contour.push_cubic(v(c1), v(c2), v(p)),
            PathEl::ClosePath => contour.close(),
        }
    }
    flush(&mut contour, &mut out);
    out
}

fn outline(path: &api::Path) -> Outline {
    outline_from(bez_path(path).elements().iter().copied())
}

fn color(c: &api::Color, opacity: f32) -> ColorU {
    ColorF::new(c.r, c.g, c.b, (c.a * opacity).clamp(0.0, 1.0)).to_u8()
}

fn with_stops(mut g: Gradient, stops: &[api::GradientStop], opacity: f32) -> Gradient {
    for s in stops {
        g.add_color_stop(color(&s.color, opacity), s.offset.clamp(0.0, 1.0));
    }
    g
}

/// A paint in output space; `to_output` maps the paint's own space (gradient space after its
/// transform) to output pixels.
fn paint(p: &api::Paint, opacity: f32, path_to_output: &Transform2F) -> Result<Paint, PluginError> {
    let last = |s: &[api::GradientStop]| {
        Paint::from_color(
            s.last()
                .map_or(ColorU::transparent_black(), |s| color(&s.color, opacity)),
        )
    };
    match p {
        api::Paint::Solid(c) => Ok(Paint::from_color(color(c, opacity))),
        api::Paint::LinearGradient(g) => {
            if g.spread != api::SpreadMode::PAD {
                return Err(PluginError::unsupported("spread:reflect or spread:repeat"));
            }
            if g.stops.len() < 2 || g.start == g.end {
                return Ok(last(&g.stops));
            }
            let m = *path_to_output * transform(&g.transform);
            let Some(line) = linear_line(
                Vector2F::new(g.start.x, g.start.y),
                Vector2F::new(g.end.x, g.end.y),
                &m,
            ) else {
                return Ok(last(&g.stops));
            };
            Ok(Paint::from_gradient(with_stops(
                Gradient::linear(line),
                &g.stops,
                opacity,
            )))
        }
        // Pathfinder 0.5 paints the fully covered (solid) tiles of a radial gradient black on
        // Mesa llvmpipe, while its edge tiles are right: refused rather than drawn wrong.
        api::Paint::RadialGradient(_) => Err(PluginError::unsupported("paint:radial-gradient")),
        api::Paint::Pattern(_) => Err(PluginError::unsupported("pattern")),
    }
}

/// The output-space line of a linear gradient running from `start` to `end` in gradient space,
/// where `m` maps gradient space to output pixels; `None` when `m` collapses it.
///
/// t(p) = dot(p - start, d) / |d|^2 in gradient space, d = end - start. Under p' = M p + e the
/// isolines stay parallel lines: in output space t grows from M start + e along
/// n = M^-T d / |d|^2, reaching 1 at (M start + e) + n / |n|^2.
fn linear_line(start: Vector2F, end: Vector2F, m: &Transform2F) -> Option<LineSegment2F> {
    let d = end - start;
    let inv = m.matrix.inverse();
    // M^-T d, with inv = [[m11, m12], [m21, m22]] (row-major).
    let n = Vector2F::new(
        inv.m11() * d.x() + inv.m21() * d.y(),
        inv.m12() * d.x() + inv.m22() * d.y(),
    ) * (1.0 / d.square_length());
    let len2 = n.square_length();
    if !(len2.is_finite() && len2 > 0.0) {
        return None;
    }
    let s = *m * start;
    Some(LineSegment2F::new(s, s + n * (1.0 / len2)))
}

fn stroke_style(s: &api::StrokeStyle) -> Result<StrokeStyle, PluginError> {
    Ok(StrokeStyle {
        line_width: s.width,
        line_cap: match s.cap {
            api::LineCap::BUTT => LineCap::Butt,
            api::LineCap::ROUND => LineCap::Round,
            api::LineCap::SQUARE => LineCap::Square,
            other => return Err(PluginError::unsupported(format!("line cap {}", other.0))),
        },
        line_join: match s.join {
            api::LineJoin::MITER => LineJoin::Miter(s.miter_limit.max(1.0)),
            api::LineJoin::ROUND => LineJoin::Round,
            api::LineJoin::BEVEL => LineJoin::Bevel,
            api::LineJoin::MITER_CLIP => return Err(PluginError::unsupported("join:miter-clip")),
            other => return Err(PluginError::unsupported(format!("line join {}", other.0))),
        },
    })
}

fn fill_rule(r: api::FillRule) -> FillRule {
    if r == api::FillRule::EVEN_ODD {
        FillRule::EvenOdd
    } else {
        FillRule::Winding
    }
}

/// Builds the Pathfinder scene for output `size`.
fn build_scene(scene: &Scene, size: Vector2I) -> Result<(PfScene, u64), PluginError> {
    let mut pf = PfScene::new();
    pf.set_view_box(RectF::new(Vector2F::zero(), size.to_f32()));
    let view = Transform2F::from_scale(Vector2F::new(
        size.x() as f32 / scene.width.max(1e-9),
        size.y() as f32 / scene.height.max(1e-9),
    ));
    let path = |i: u32| {
        scene
            .paths
            .get(i as usize)
            .ok_or_else(|| PluginError::invalid_input(format!("path index {i} out of range")))
    };
    // The clip in force for each open layer (`None`: the layer clips nothing).
    let mut layers: Vec<Option<ClipPathId>> = Vec::new();
    let mut draws = 0u64;
    for cmd in scene.commands.iter() {
        let clip = layers.iter().rev().find_map(|c| *c);
        match cmd {
            Command::Fill(f) => {
                let to_output = view * transform(&f.transform);
                let mut o = outline(path(f.path)?);
                o.transform(&to_output);
                let id = pf.push_paint(&paint(&f.paint, f.opacity, &to_output)?);
                let mut draw = DrawPath::new(o, id);
                draw.set_fill_rule(fill_rule(f.rule));
                draw.set_clip_path(clip);
                pf.push_path(draw);
                draws += 1;
            }
            Command::Stroke(s) => {
                if !(s.style.width > 0.0 && s.style.width.is_finite()) {
                    continue;
                }
                let to_output = view * transform(&s.transform);
                let sum: f32 = s.style.dashes.iter().sum();
                let o = if !s.style.dashes.is_empty() && sum > 0.0 && sum.is_finite() {
                    // kurbo cuts the dashes: Pathfinder 0.5's OutlineDash starts every pattern
                    // one dash late, runs one pattern across all subpaths (SVG restarts it per
                    // subpath) and measures curves by their chord.
                    let dashes: Vec<f64> = s.style.dashes.iter().map(|d| *d as f64).collect();
                    let bez = bez_path(path(s.path)?);
                    outline_from(kurbo::dash(
                        bez.elements().iter().copied(),
                        s.style.dash_offset as f64,
                        &dashes,
                    ))
                } else {
                    outline(path(s.path)?)
                };
                // Widened in path space, then mapped: right under non-uniform transforms.
                let mut stroker = OutlineStrokeToFill::new(&o, stroke_style(&s.style)?);
                stroker.offset();
                let mut o = stroker.into_outline();
                o.transform(&to_output);
                let id = pf.push_paint(&paint(&s.paint, s.opacity, &to_output)?);
                let mut draw = DrawPath::new(o, id);
                draw.set_clip_path(clip);
                pf.push_path(draw);
                draws += 1;
            }
            Command::PushLayer(l) => {
                if l.opacity < 1.0 {
                    return Err(PluginError::unsupported("group-opacity"));
                }
                if l.blend != api::BlendMode::NORMAL {
                    return Err(PluginError::unsupported("a blend mode"));
                }
                if l.mask.is_some() {
                    return Err(PluginError::unsupported("mask"));
                }
                if !l.filters.is_empty() {
                    return Err(PluginError::unsupported("filters"));
                }
                let id = match l.clip.into_option() {
                    None => None,
                    Some(c) => {
                        if clip.is_some() {
                            return Err(PluginError::unsupported("a clip path inside a clip path"));
                        }
                        let cp = scene.clips.get(c as usize).ok_or_else(|| {
                            PluginError::invalid_input(format!("clip {c} out of range"))
                        })?;
                        if cp.shapes.len() != 1 || cp.clip.is_some() {
                            return Err(PluginError::unsupported(
                                "a clip path of several shapes, or a clipped clip path",
                            ));
                        }
                        let shape = &cp.shapes[0];
                        let mut o = outline(path(shape.path)?);
                        o.transform(&(view * transform(&shape.transform)));
                        let mut clip_path = ClipPath::new(o);
                        clip_path.set_fill_rule(fill_rule(shape.rule));
                        Some(pf.push_clip_path(clip_path))
                    }
                };
                layers.push(id);
            }
            Command::PopLayer => {
                layers
                    .pop()
                    .ok_or_else(|| PluginError::invalid_input("PopLayer without PushLayer"))?;
            }
            Command::Image(_) => return Err(PluginError::unsupported("image")),
        }
    }
    Ok((pf, draws))
}

impl RendererPlugin for Pathfinder {
    fn info(&self) -> RendererInfo {
        RendererInfo {
            name: "pathfinder".into(),
            version: format!("{} (pathfinder 0.5, OpenGL 3.3)", env!("CARGO_PKG_VERSION")).into(),
            kind: RendererKind::GPU,
            input: SceneInput::SCENE,
            features: supported_features(),
            knobs: Vec::new().into(),
        }
    }

    fn init(&mut self, _options: &InitOptions) -> Result<Vec<Property>, PluginError> {
        let (gl, props) = Gl::new()?;
        self.gl = Some(gl);
        Ok(props)
    }

    fn prepare(
        &mut self,
        scene: &Scene,
        width: u32,
        height: u32,
        _knobs: &[KnobSetting],
    ) -> Result<(), PluginError> {
        let gl = self
            .gl
            .as_mut()
            .ok_or_else(|| PluginError::internal("prepare before init"))?;
        let size = Vector2I::new(width as i32, height as i32);
        let (pf, draws) = build_scene(scene, size)?;
        let same_size = self.frame.as_ref().is_some_and(|f| f.size == size);
        if !same_size {
            let fb = framebuffer(&gl.renderer.device, size);
            gl.renderer
                .replace_dest_framebuffer(DestFramebuffer::Other(fb));
            gl.renderer.set_main_framebuffer_size(size);
        }
        self.frame = Some(Prepared {
            scene: pf,
            size,
            counters: vec![("draws", draws as f64)],
            frames: 0,
        });
        Ok(())
    }

    fn render(&mut self) -> Result<(), PluginError> {
        let gl = self
            .gl
            .as_mut()
            .ok_or_else(|| PluginError::internal("render before init"))?;
        let f = self
            .frame
            .as_mut()
            .ok_or_else(|| PluginError::internal("render before prepare"))?;
        let commands: Arc<Mutex<Vec<RenderCommand>>> = Arc::default();
        let sink = commands.clone();
        f.scene.build(
            BuildOptions::default(),
            Box::new(move |c| sink.lock().unwrap_or_else(|e| e.into_inner()).push(c)),
            &SequentialExecutor,
        );
        let commands = std::mem::take(&mut *commands.lock().unwrap_or_else(|e| e.into_inner()));
        gl.renderer.begin_scene();
        for c in &commands {
            gl.renderer.render_command(c);
        }
        gl.renderer.end_scene();
        // SAFETY: the context is current on this thread.
        unsafe { gl::Finish() };
        f.frames += 1;
        Ok(())
    }

    fn read_pixels(&mut self) -> Result<Pixels, PluginError> {
        let gl = self
            .gl
            .as_ref()
            .ok_or_else(|| PluginError::internal("read_pixels before init"))?;
        let f = self
            .frame
            .as_ref()
            .ok_or_else(|| PluginError::internal("read_pixels before prepare"))?;
        let DestFramebuffer::Other(fb) = gl.renderer.dest_framebuffer() else {
            return Err(PluginError::internal("no offscreen framebuffer"));
        };
        let device = &gl.renderer.device;
        let receiver = device.read_pixels(
            &RenderTarget::Framebuffer(fb),
            RectI::new(Vector2I::zero(), f.size),
        );
        let TextureData::U8(data) = device.recv_texture_data(&receiver) else {
            return Err(PluginError::internal("the framebuffer is not RGBA8"));
        };
        // Pathfinder draws offscreen framebuffers with y pointing down in memory (its own
        // convention for render targets), so GL's bottom-up rows are already top-down here.
        Ok(Pixels {
            width: f.size.x() as u32,
            height: f.size.y() as u32,
            premultiplied: true,
            format: vgpu_plugin_api::PixelFormat::RGBA8,
            data: data.into(),
        })
    }

    fn stats(&self) -> Vec<Counter> {
        let Some(f) = &self.frame else {
            return vec![];
        };
        let mut c: Vec<Counter> = f
            .counters
            .iter()
            .map(|(n, v)| Counter::new(*n, *v))
            .collect();
        if let Some(gl) = &self.gl {
            let s = &gl.renderer.stats;
            c.push(Counter::new("paths", s.path_count as f64));
            c.push(Counter::new("fills", s.fill_count as f64));
            c.push(Counter::new("alpha_tiles", s.alpha_tile_count as f64));
            c.push(Counter::new("solid_tiles", s.solid_tile_count as f64));
        }
        c.push(Counter::new("frames", f.frames as f64));
        c
    }
}

vgpu_plugin_api::export_plugin! {
    renderer: Pathfinder::default(),
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The gradient parameter of output point `q` for the output-space line.
    fn t_out(line: LineSegment2F, q: Vector2F) -> f32 {
        let v = line.to() - line.from();
        (q - line.from()).dot(v) / v.square_length()
    }

    #[test]
    fn linear_gradients_keep_their_parameter_under_skew_and_non_uniform_scale() {
        let (start, end) = (Vector2F::new(10.0, 5.0), Vector2F::new(60.0, 25.0));
        let m = Transform2F {
            matrix: Matrix2x2F::row_major(2.0, 0.8, 0.0, 0.5),
            vector: Vector2F::new(7.0, -3.0),
        };
        let line = linear_line(start, end, &m).unwrap();
        let d = end - start;
        for p in [
            Vector2F::new(0.0, 0.0),
            Vector2F::new(30.0, 40.0),
            Vector2F::new(-20.0, 12.0),
            end,
        ] {
            let expected = (p - start).dot(d) / d.square_length();
            let got = t_out(line, m * p);
            assert!((got - expected).abs() < 1e-4, "{p:?}: {got} vs {expected}");
        }
    }

    #[test]
    fn a_collapsing_transform_has_no_line() {
        let m = Transform2F {
            matrix: Matrix2x2F::row_major(1.0, 2.0, 2.0, 4.0),
            vector: Vector2F::zero(),
        };
        assert!(linear_line(Vector2F::zero(), Vector2F::new(1.0, 0.0), &m).is_none());
    }
}
