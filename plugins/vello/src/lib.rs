//! vello: the GPU compute renderer (vello 0.12 on wgpu 30), the successor of the piet-gpu the
//! thesis cites. `prepare` lowers the display list into a `vello::Scene` (its encoding: the
//! pre-computation); `render` runs vello's compute pipeline (flatten, bin, coarse, fine) into
//! an RGBA8 storage texture and waits for the GPU; `read_pixels` copies the texture back.
//!
//! vello re-uploads the scene encoding every frame: that is how vello works, so a wet frame
//! here includes the upload (counter `encoding_bytes`). Its pipelines are created for one
//! anti-aliasing method at a time, on the first `prepare` that asks for it; shader compilation
//! (seconds on Mesa lavapipe, which compiles lazily on the first dispatch) thus lands in the
//! cold first frame, never in dry or wet.
//!
//! # Features
//! Fills (both rules), strokes (width, caps, joins, miter limit, dashes), solid, linear and
//! two-point radial paints (pad, reflect, repeat), group opacity, every blend mode, clip paths
//! (nested, and of several shapes), luminance and alpha masks, images, text (as paths).
//!
//! # Knobs
//! - `aa` (`area`, `msaa8`, `msaa16`; default `area`): vello's anti-aliasing method. Area
//!   integrates coverage analytically (conflation artefacts where shapes abut); the MSAA
//!   methods sample 8 or 16 points per pixel in the fine shader.
//!
//! # Limitations
//! No patterns, filters, `miter-clip` joins or `shape-rendering="crispEdges"` (vello has no
//! per-draw anti-aliasing switch): `info()` does not declare them, so such scenes are not run.

use std::collections::HashMap;
use std::num::NonZeroUsize;

use vello::kurbo::Affine;
use vello::peniko::{self, Fill};
use vgpu_plugin_api::{
    knob, Counter, Features, InitOptions, KnobKind, KnobSetting, KnobSpec, KnobValue, Pixels,
    PluginError, Property, RendererInfo, RendererKind, RendererPlugin, Scene, SceneInput,
};
use vgpu_vello_common::{
    lowered_features, ClipDraw, FillDraw, ImageDraw, Lowering, LoweringStats, MaskContent,
    MaskMode, Paint, Painter, StrokeDraw,
};

const AA_METHODS: [&str; 3] = ["area", "msaa8", "msaa16"];

/// The renderer.
#[derive(Default)]
pub struct Vello {
    gpu: Option<Gpu>,
    frame: Option<Prepared>,
}

struct Gpu {
    device: wgpu::Device,
    queue: wgpu::Queue,
    /// One vello renderer per anti-aliasing method used so far (pipelines are per method).
    renderers: HashMap<&'static str, vello::Renderer>,
}

struct Prepared {
    scene: vello::Scene,
    width: u32,
    height: u32,
    aa: &'static str,
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    readback: vgpu_wgpu_common::Readback,
    counters: Vec<(&'static str, f64)>,
    frames: u64,
}

fn aa_config(name: &str) -> (vello::AaConfig, vello::AaSupport) {
    match name {
        "msaa8" => (
            vello::AaConfig::Msaa8,
            vello::AaSupport {
                area: false,
                msaa8: true,
                msaa16: false,
            },
        ),
        "msaa16" => (
            vello::AaConfig::Msaa16,
            vello::AaSupport {
                area: false,
                msaa8: false,
                msaa16: true,
            },
        ),
        _ => (vello::AaConfig::Area, vello::AaSupport::area_only()),
    }
}

/// Plays the lowered display list into a `vello::Scene`.
struct ScenePainter<'a> {
    scene: &'a mut vello::Scene,
    canvas: vello::kurbo::Rect,
}

fn brush(paint: &Paint) -> peniko::Brush {
    match paint {
        Paint::Solid(c) => peniko::Brush::Solid(*c),
        Paint::Gradient(g) => peniko::Brush::Gradient(g.clone()),
    }
}

impl Painter for ScenePainter<'_> {
    fn fill(&mut self, d: &FillDraw<'_>) {
        self.scene.fill(
            d.rule,
            d.transform,
            &brush(d.paint),
            d.paint_transform,
            d.path,
        );
    }

    fn stroke(&mut self, d: &StrokeDraw<'_>) {
        self.scene.stroke(
            d.style,
            d.transform,
            &brush(d.paint),
            d.paint_transform,
            d.path,
        );
    }

    fn image(&mut self, d: &ImageDraw<'_>) -> Result<(), PluginError> {
        let quality = if d.smooth {
            peniko::ImageQuality::Medium
        } else {
            peniko::ImageQuality::Low
        };
        let brush = peniko::ImageBrush {
            image: d.image.clone(),
            sampler: peniko::ImageSampler {
                quality,
                ..Default::default()
            },
        };
        self.scene.draw_image(&brush, d.transform);
        Ok(())
    }

    fn push_layer(&mut self, blend: peniko::BlendMode, alpha: f32, clip: Option<&ClipDraw<'_>>) {
        match clip {
            Some(c) => self
                .scene
                .push_layer(c.rule, blend, alpha, c.transform, c.path),
            None => {
                self.scene
                    .push_layer(Fill::NonZero, blend, alpha, Affine::IDENTITY, &self.canvas)
            }
        }
    }

    fn pop_layer(&mut self) {
        self.scene.pop_layer();
    }

    fn mask_layer(
        &mut self,
        mode: MaskMode,
        content: &mut MaskContent<'_>,
    ) -> Result<(), PluginError> {
        match mode {
            MaskMode::Luminance => self.scene.push_luminance_mask_layer(
                Fill::NonZero,
                1.0,
                Affine::IDENTITY,
                &self.canvas,
            ),
            MaskMode::Alpha => self.scene.push_layer(
                Fill::NonZero,
                peniko::BlendMode::new(peniko::Mix::Normal, peniko::Compose::DestIn),
                1.0,
                Affine::IDENTITY,
                &self.canvas,
            ),
        }
        let result = content(self);
        self.scene.pop_layer();
        result
    }
}

impl Gpu {
    fn new(options: &InitOptions) -> Result<(Gpu, Vec<Property>), PluginError> {
        // vello binds many storage buffers per stage: ask for everything the adapter has.
        let base = vgpu_wgpu_common::Gpu::open(options, "vello", |a| a.limits())?;
        if !base
            .adapter
            .get_downlevel_capabilities()
            .flags
            .contains(wgpu::DownlevelFlags::COMPUTE_SHADERS)
        {
            let info = base.adapter.get_info();
            return Err(PluginError::device(format!(
                "{} ({:?}) has no compute shaders, which vello needs",
                info.name, info.backend
            )));
        }
        Ok((
            Gpu {
                device: base.device,
                queue: base.queue,
                renderers: HashMap::new(),
            },
            base.properties,
        ))
    }

    /// The vello renderer for `aa`, created (pipelines compiled) on first use.
    fn renderer(&mut self, aa: &'static str) -> Result<&mut vello::Renderer, PluginError> {
        if !self.renderers.contains_key(aa) {
            let renderer = vello::Renderer::new(
                &self.device,
                vello::RendererOptions {
                    use_cpu: false,
                    antialiasing_support: aa_config(aa).1,
                    num_init_threads: NonZeroUsize::new(1),
                    pipeline_cache: None,
                },
            )
            .map_err(|e| PluginError::device(format!("cannot create vello's pipelines: {e}")))?;
            self.renderers.insert(aa, renderer);
        }
        Ok(self.renderers.get_mut(aa).expect("inserted above"))
    }

    fn wait(&self) -> Result<(), PluginError> {
        vgpu_wgpu_common::wait(&self.device)
    }
}

fn encoding_bytes(e: &vello::Scene) -> usize {
    let e = e.encoding();
    std::mem::size_of_val(e.path_tags.as_slice())
        + std::mem::size_of_val(e.path_data.as_slice())
        + std::mem::size_of_val(e.draw_tags.as_slice())
        + std::mem::size_of_val(e.draw_data.as_slice())
        + std::mem::size_of_val(e.transforms.as_slice())
        + std::mem::size_of_val(e.styles.as_slice())
}

impl RendererPlugin for Vello {
    fn info(&self) -> RendererInfo {
        RendererInfo {
            name: "vello".into(),
            version: format!("{} (vello 0.12, wgpu 30)", env!("CARGO_PKG_VERSION")).into(),
            kind: RendererKind::GPU,
            input: SceneInput::SCENE,
            features: supported_features(),
            knobs: vec![KnobSpec {
                name: "aa".into(),
                doc: "anti-aliasing method: area coverage, or 8 or 16 samples per pixel".into(),
                kind: KnobKind::Choice {
                    choices: AA_METHODS.iter().map(|m| (*m).into()).collect(),
                    default: 0,
                },
            }]
            .into(),
        }
    }

    fn init(&mut self, options: &InitOptions) -> Result<Vec<Property>, PluginError> {
        let (gpu, props) = Gpu::new(options)?;
        self.gpu = Some(gpu);
        Ok(props)
    }

    fn prepare(
        &mut self,
        scene: &Scene,
        width: u32,
        height: u32,
        knobs: &[KnobSetting],
    ) -> Result<(), PluginError> {
        let aa = match knob(knobs, "aa") {
            Some(KnobValue::Text(t)) => AA_METHODS
                .iter()
                .copied()
                .find(|m| *m == t.as_str())
                .ok_or_else(|| PluginError::invalid_input(format!("aa `{t}`")))?,
            _ => AA_METHODS[0],
        };
        let gpu = self
            .gpu
            .as_mut()
            .ok_or_else(|| PluginError::internal("prepare before init"))?;
        gpu.renderer(aa)?;
        let lowering = Lowering::new(scene, width, height);
        // Reuse the previous scene's allocations, as an application redrawing would.
        let mut vscene = match self.frame.take() {
            Some(mut f) => {
                f.scene.reset();
                f.scene
            }
            None => vello::Scene::new(),
        };
        let stats: LoweringStats = lowering.draw(&mut ScenePainter {
            scene: &mut vscene,
            canvas: lowering.canvas(),
        })?;
        let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("vello target"),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8Unorm,
            usage: wgpu::TextureUsages::STORAGE_BINDING | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&Default::default());
        let readback = vgpu_wgpu_common::Readback::new(&gpu.device, width, height);
        let enc = vscene.encoding();
        let counters = vec![
            ("paths", enc.n_paths as f64),
            ("path_segments", enc.n_path_segments as f64),
            ("clips", enc.n_clips as f64),
            ("draws", stats.draws as f64),
            ("layers", stats.layers as f64),
            ("mask_layers", stats.masks as f64),
            ("encoding_bytes", encoding_bytes(&vscene) as f64),
            ("pipelines_created", gpu.renderers.len() as f64),
        ];
        self.frame = Some(Prepared {
            scene: vscene,
            width,
            height,
            aa,
            texture,
            view,
            readback,
            counters,
            frames: 0,
        });
        Ok(())
    }

    fn render(&mut self) -> Result<(), PluginError> {
        let gpu = self
            .gpu
            .as_mut()
            .ok_or_else(|| PluginError::internal("render before init"))?;
        let f = self
            .frame
            .as_mut()
            .ok_or_else(|| PluginError::internal("render before prepare"))?;
        let params = vello::RenderParams {
            base_color: peniko::Color::TRANSPARENT,
            width: f.width,
            height: f.height,
            antialiasing_method: aa_config(f.aa).0,
        };
        let renderer = gpu
            .renderers
            .get_mut(f.aa)
            .ok_or_else(|| PluginError::internal("no renderer for the prepared method"))?;
        renderer
            .render_to_texture(&gpu.device, &gpu.queue, &f.scene, &f.view, &params)
            .map_err(|e| PluginError::device(format!("vello render: {e}")))?;
        gpu.wait()?;
        f.frames += 1;
        Ok(())
    }

    fn read_pixels(&mut self) -> Result<Pixels, PluginError> {
        let gpu = self
            .gpu
            .as_ref()
            .ok_or_else(|| PluginError::internal("read_pixels before init"))?;
        let f = self
            .frame
            .as_ref()
            .ok_or_else(|| PluginError::internal("read_pixels before prepare"))?;
        let data = f.readback.read(&gpu.device, &gpu.queue, &f.texture)?;
        // vello's fine stage stores un-premultiplied colour.
        Ok(Pixels {
            width: f.width,
            height: f.height,
            premultiplied: false,
            format: vgpu_plugin_api::PixelFormat::RGBA8,
            data: data.into(),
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

/// Everything the shared lowering renders: vello has a painter for all of it.
fn supported_features() -> Features {
    lowered_features()
}

vgpu_plugin_api::export_plugin! {
    renderer: Vello::default(),
}
