//! wgpu-tess: the thesis' render-kit, done well. Every fill and stroke is tessellated with lyon
//! in `prepare`, packed into one vertex and one index buffer (per-draw transform and paint in
//! a storage buffer), uploaded once; `render` draws it in as few draw calls as the scene
//! allows (one per pass: one for a scene without layers) into an offscreen MSAA texture and
//! waits for the GPU; `read_pixels` copies the resolved texture back.
//!
//! # Features
//! Fills (both rules), strokes (width, caps, joins, miter limit, dashes), solid, linear and
//! radial paints (pad, reflect, repeat), group opacity, clip paths and masks (offscreen layers,
//! allocated only for scenes that have them), text (as paths).
//!
//! # Knobs
//! - `msaa` (1, 2, 4, 8, 16; default 4): samples per pixel; counts the adapter lacks for
//!   RGBA8 are refused as unsupported in `prepare`.
//! - `tolerance` (default 0.1): flattening tolerance in output pixels.
//!
//! # Limitations
//! No patterns, images, filters, non-normal blend modes, nested clip paths or masks on masks,
//! no per-path `shape-rendering`: `info()` does not declare them, so such scenes are not run.

use std::collections::HashMap;
use std::ops::Range;

use bytemuck::{Pod, Zeroable};
use vgpu_lyon_common::{SceneTessellator, TessOptions};
use vgpu_plugin_api as api;
use vgpu_plugin_api::{
    knob, Command, Counter, Feature, Features, InitOptions, KnobKind, KnobSetting, KnobSpec,
    KnobValue, Paint, Pixels, PluginError, Property, RendererInfo, RendererKind, RendererPlugin,
    Scene, SceneInput,
};

const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// The renderer.
#[derive(Default)]
pub struct WgpuTess {
    gpu: Option<Gpu>,
    frame: Option<Prepared>,
    tess: SceneTessellator,
}

struct Gpu {
    device: wgpu::Device,
    queue: wgpu::Queue,
    adapter: wgpu::Adapter,
    fill_module: wgpu::ShaderModule,
    composite_module: wgpu::ShaderModule,
    fill_layout: wgpu::BindGroupLayout,
    composite_layout: wgpu::BindGroupLayout,
    fill_pipelines: HashMap<u32, wgpu::RenderPipeline>,
    composite_pipelines: HashMap<u32, wgpu::RenderPipeline>,
    pipelines_created: u64,
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Vertex {
    pos: [f32; 2],
    draw: u32,
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, Default)]
struct DrawData {
    m: [f32; 4],
    t: [f32; 2],
    kind: u32,
    spread: u32,
    p0: [f32; 4],
    p1: [f32; 4],
    g: [f32; 4],
    gt: [f32; 2],
    stop_first: u32,
    stop_count: u32,
    opacity: f32,
    _pad: [f32; 3],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Globals {
    size: [f32; 2],
    _pad: [f32; 2],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct CompositeData {
    opacity: f32,
    mask_kind: u32,
    has_clip: u32,
    _pad: u32,
    mi: [f32; 4],
    mt: [f32; 2],
    _pad2: [f32; 2],
    rect: [f32; 4],
}

/// An offscreen render target: an MSAA texture (when samples > 1) resolving into a
/// single-sample one.
struct Target {
    msaa: Option<wgpu::TextureView>,
    resolve_tex: wgpu::Texture,
    resolve: wgpu::TextureView,
}

enum Item {
    Draws(Range<u32>),
    Composite(usize),
}

struct Pass {
    target: usize,
    clear: bool,
    items: Vec<Item>,
}

struct Prepared {
    width: u32,
    height: u32,
    msaa: u32,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    fill_bind: wgpu::BindGroup,
    composite_binds: Vec<wgpu::BindGroup>,
    targets: Vec<Target>,
    passes: Vec<Pass>,
    readback: vgpu_wgpu_common::Readback,
    counters: Vec<(&'static str, f64)>,
    frames: u64,
}

/// An affine map as (a, b, c, d, e, f).
type Affine = [f32; 6];

fn affine(t: &api::Transform) -> Affine {
    [t.a, t.b, t.c, t.d, t.e, t.f]
}

fn mul(s: Affine, t: Affine) -> Affine {
    [
        s[0] * t[0] + s[2] * t[1],
        s[1] * t[0] + s[3] * t[1],
        s[0] * t[2] + s[2] * t[3],
        s[1] * t[2] + s[3] * t[3],
        s[0] * t[4] + s[2] * t[5] + s[4],
        s[1] * t[4] + s[3] * t[5] + s[5],
    ]
}

fn invert(t: Affine) -> Option<Affine> {
    let det = t[0] * t[3] - t[1] * t[2];
    if det.abs() < 1e-12 || !det.is_finite() {
        return None;
    }
    let (a, b, c, d) = (t[3] / det, -t[1] / det, -t[2] / det, t[0] / det);
    Some([a, b, c, d, -(a * t[4] + c * t[5]), -(b * t[4] + d * t[5])])
}

/// The largest stretch of a linear map (its largest singular value bound).
fn max_scale(t: Affine) -> f32 {
    (t[0].hypot(t[1])).max(t[2].hypot(t[3])).max(1e-6)
}

fn supported_features() -> Features {
    [
        Feature::FILL_NONZERO,
        Feature::FILL_EVENODD,
        Feature::STROKE,
        Feature::STROKE_DASH,
        Feature::JOIN_MITER,
        Feature::JOIN_MITER_CLIP,
        Feature::JOIN_ROUND,
        Feature::JOIN_BEVEL,
        Feature::CAP_BUTT,
        Feature::CAP_ROUND,
        Feature::CAP_SQUARE,
        Feature::PAINT_SOLID,
        Feature::PAINT_LINEAR,
        Feature::PAINT_RADIAL,
        Feature::SPREAD_PAD,
        Feature::SPREAD_REFLECT,
        Feature::SPREAD_REPEAT,
        Feature::GROUP_OPACITY,
        Feature::CLIP_PATH,
        Feature::MASK,
        Feature::TEXT,
    ]
    .into_iter()
    .collect()
}

impl Gpu {
    fn new(options: &InitOptions) -> Result<(Gpu, Vec<Property>), PluginError> {
        let vgpu_wgpu_common::Gpu {
            adapter,
            device,
            queue,
            properties: props,
        } = vgpu_wgpu_common::Gpu::open(options, "wgpu-tess", |a| {
            wgpu::Limits::downlevel_defaults().using_resolution(a.limits())
        })?;
        let fill_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("fill"),
            source: wgpu::ShaderSource::Wgsl(include_str!("shader.wgsl").into()),
        });
        let composite_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("composite"),
            source: wgpu::ShaderSource::Wgsl(include_str!("composite.wgsl").into()),
        });
        let entry = |binding, visibility, ty| wgpu::BindGroupLayoutEntry {
            binding,
            visibility,
            ty,
            count: None,
        };
        let vf = wgpu::ShaderStages::VERTEX_FRAGMENT;
        let storage = wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only: true },
            has_dynamic_offset: false,
            min_binding_size: None,
        };
        let uniform = wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        };
        let fill_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("fill"),
            entries: &[
                entry(0, vf, uniform),
                entry(1, vf, storage),
                entry(2, vf, storage),
            ],
        });
        let tex = wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: false },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        };
        let fs = wgpu::ShaderStages::FRAGMENT;
        let composite_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("composite"),
            entries: &[
                entry(0, fs, tex),
                entry(1, fs, tex),
                entry(2, fs, tex),
                entry(3, fs, uniform),
            ],
        });
        Ok((
            Gpu {
                device,
                queue,
                adapter,
                fill_module,
                composite_module,
                fill_layout,
                composite_layout,
                fill_pipelines: HashMap::new(),
                composite_pipelines: HashMap::new(),
                pipelines_created: 0,
            },
            props,
        ))
    }

    /// A render pipeline drawing premultiplied RGBA8 with source-over blending.
    fn pipeline(
        &mut self,
        label: &str,
        composite: bool,
        buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
        msaa: u32,
    ) -> wgpu::RenderPipeline {
        let (module, bind_layout, vs, fs) = if composite {
            (
                &self.composite_module,
                &self.composite_layout,
                "vs_fullscreen",
                "fs_composite",
            )
        } else {
            (&self.fill_module, &self.fill_layout, "vs_main", "fs_main")
        };
        let layout = self
            .device
            .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(label),
                bind_group_layouts: &[Some(bind_layout)],
                immediate_size: 0,
            });
        self.pipelines_created += 1;
        self.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module,
                    entry_point: Some(vs),
                    compilation_options: Default::default(),
                    buffers,
                },
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: None,
                multisample: wgpu::MultisampleState {
                    count: msaa,
                    ..Default::default()
                },
                fragment: Some(wgpu::FragmentState {
                    module,
                    entry_point: Some(fs),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: FORMAT,
                        blend: Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
    }

    fn fill_pipeline(&mut self, msaa: u32) -> &wgpu::RenderPipeline {
        if !self.fill_pipelines.contains_key(&msaa) {
            let vertex = wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<Vertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &wgpu::vertex_attr_array![0 => Float32x2, 1 => Uint32],
            };
            let p = self.pipeline("fill", false, &[Some(vertex)], msaa);
            self.fill_pipelines.insert(msaa, p);
        }
        &self.fill_pipelines[&msaa]
    }

    fn composite_pipeline(&mut self, msaa: u32) -> &wgpu::RenderPipeline {
        if !self.composite_pipelines.contains_key(&msaa) {
            let p = self.pipeline("composite", true, &[], msaa);
            self.composite_pipelines.insert(msaa, p);
        }
        &self.composite_pipelines[&msaa]
    }

    fn target(&self, width: u32, height: u32, msaa: u32) -> Target {
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let resolve_tex = self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("target"),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let msaa = (msaa > 1).then(|| {
            self.device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some("target msaa"),
                    size,
                    mip_level_count: 1,
                    sample_count: msaa,
                    dimension: wgpu::TextureDimension::D2,
                    format: FORMAT,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&Default::default())
        });
        Target {
            msaa,
            resolve: resolve_tex.create_view(&Default::default()),
            resolve_tex,
        }
    }
}

/// What `prepare` builds before it touches the GPU: geometry, draws and the pass list.
#[derive(Default)]
struct Builder {
    vertices: Vec<Vertex>,
    indices: Vec<u32>,
    draws: Vec<DrawData>,
    stops: Vec<[f32; 4]>,
    passes: Vec<Pass>,
    composites: Vec<(CompositeData, usize, Option<usize>, Option<usize>)>,
    /// (role, depth) -> target index; index 0 is the output.
    targets: HashMap<(u8, usize), usize>,
    target_count: usize,
    triangles: usize,
}

const ROLE_LAYER: u8 = 0;
const ROLE_CLIP: u8 = 1;
const ROLE_MASK: u8 = 2;

impl Builder {
    /// The offscreen target for a role at a nesting depth, allocated on first use (index 0
    /// is the output).
    fn target(&mut self, role: u8, depth: usize) -> usize {
        if let Some(&i) = self.targets.get(&(role, depth)) {
            return i;
        }
        self.target_count += 1;
        self.targets.insert((role, depth), self.target_count);
        self.target_count
    }

    fn open(&mut self, target: usize, clear: bool) {
        self.passes.push(Pass {
            target,
            clear,
            items: Vec::new(),
        });
    }

    fn push_range(&mut self, range: Range<u32>) {
        let pass = self.passes.last_mut().expect("a pass is open");
        if let Some(Item::Draws(last)) = pass.items.last_mut() {
            if last.end == range.start {
                last.end = range.end;
                return;
            }
        }
        pass.items.push(Item::Draws(range));
    }
}

struct Ctx<'a> {
    scene: &'a Scene,
    /// Canvas -> output pixels.
    view: Affine,
    tolerance: f32,
}

impl WgpuTess {
    fn paint(b: &mut Builder, paint: &Paint, opacity: f32) -> Result<DrawData, PluginError> {
        let mut d = DrawData {
            opacity,
            g: [1.0, 0.0, 0.0, 1.0],
            ..Default::default()
        };
        let stops = |b: &mut Builder, stops: &[api::GradientStop]| -> (u32, u32) {
            let first = (b.stops.len() / 2) as u32;
            for s in stops {
                b.stops.push([s.offset, 0.0, 0.0, 0.0]);
                b.stops.push([s.color.r, s.color.g, s.color.b, s.color.a]);
            }
            (first, stops.len() as u32)
        };
        let gradient = |d: &mut DrawData, t: &api::Transform| -> bool {
            match invert(affine(t)) {
                Some(g) => {
                    d.g = [g[0], g[1], g[2], g[3]];
                    d.gt = [g[4], g[5]];
                    true
                }
                None => false,
            }
        };
        match paint {
            Paint::Solid(c) => {
                d.kind = 0;
                d.p0 = [c.r, c.g, c.b, c.a];
            }
            Paint::LinearGradient(l) => {
                d.kind = 1;
                d.spread = l.spread.0 as u32;
                d.p0 = [l.start.x, l.start.y, l.end.x, l.end.y];
                (d.stop_first, d.stop_count) = stops(b, &l.stops);
                if !gradient(&mut d, &l.transform) || l.stops.is_empty() {
                    d.opacity = 0.0;
                }
            }
            Paint::RadialGradient(r) => {
                d.kind = 2;
                d.spread = r.spread.0 as u32;
                d.p0 = [r.center.x, r.center.y, r.radius, r.focal_radius];
                d.p1 = [r.focal.x, r.focal.y, 0.0, 0.0];
                (d.stop_first, d.stop_count) = stops(b, &r.stops);
                if !gradient(&mut d, &r.transform) || r.stops.is_empty() {
                    d.opacity = 0.0;
                }
            }
            Paint::Pattern(_) => return Err(PluginError::unsupported("pattern paint")),
        }
        Ok(d)
    }

    /// Tessellates one fill or stroke and appends it as a draw; returns its index range.
    fn draw(
        &mut self,
        b: &mut Builder,
        ctx: &Ctx<'_>,
        command: &Command,
        data: Option<DrawData>,
    ) -> Result<Option<Range<u32>>, PluginError> {
        let (transform, paint, opacity) = match command {
            Command::Fill(f) => (affine(&f.transform), &f.paint, f.opacity),
            Command::Stroke(s) => (affine(&s.transform), &s.paint, s.opacity),
            _ => return Ok(None),
        };
        let m = mul(ctx.view, transform);
        let tolerance = ctx.tolerance / max_scale(m);
        // Hairlines: a stroke thinner than one output pixel is drawn one pixel wide with its
        // opacity scaled by its width (as Skia and resvg do), instead of breaking up under MSAA.
        let mut hairline = 1.0f32;
        let widened;
        let command = match command {
            Command::Stroke(s) => {
                let device_width = s.style.width * (m[0] * m[3] - m[1] * m[2]).abs().sqrt();
                if device_width > 0.0 && device_width < 1.0 {
                    hairline = device_width;
                    let mut wide = s.clone();
                    wide.style.width = s.style.width / device_width;
                    widened = Command::Stroke(wide);
                    &widened
                } else {
                    command
                }
            }
            _ => command,
        };
        let mesh = match self.tess.command_mesh(
            &ctx.scene.paths,
            command,
            0,
            TessOptions {
                tolerance,
                strokes: true,
            },
        ) {
            Some(m) => m?,
            None => return Ok(None),
        };
        let mut d = match data {
            Some(d) => d,
            None => WgpuTess::paint(b, paint, opacity * hairline)?,
        };
        d.m = [m[0], m[1], m[2], m[3]];
        d.t = [m[4], m[5]];
        let draw = b.draws.len() as u32;
        b.draws.push(d);
        let base = b.vertices.len() as u32;
        b.vertices.extend(mesh.vertices.iter().map(|p| Vertex {
            pos: [p.x, p.y],
            draw,
        }));
        let start = b.indices.len() as u32;
        b.indices.extend(mesh.indices.iter().map(|i| i + base));
        b.triangles += mesh.indices.len() / 3;
        Ok(Some(start..b.indices.len() as u32))
    }

    /// Appends the passes that draw `commands` into `target`.
    fn encode(
        &mut self,
        b: &mut Builder,
        ctx: &Ctx<'_>,
        commands: &[Command],
        target: usize,
        clear: bool,
        depth: usize,
    ) -> Result<(), PluginError> {
        b.open(target, clear);
        let mut i = 0;
        while i < commands.len() {
            match &commands[i] {
                Command::Fill(_) | Command::Stroke(_) => {
                    if let Some(r) = self.draw(b, ctx, &commands[i], None)? {
                        b.push_range(r);
                    }
                }
                Command::PushLayer(layer) => {
                    let end = matching_pop(commands, i)?;
                    if layer.blend != api::BlendMode::NORMAL {
                        return Err(PluginError::unsupported(format!(
                            "blend mode {}",
                            layer.blend.0
                        )));
                    }
                    if !layer.filters.is_empty() {
                        return Err(PluginError::unsupported("filters"));
                    }
                    let layer_target = b.target(ROLE_LAYER, depth);
                    self.encode(b, ctx, &commands[i + 1..end], layer_target, true, depth + 1)?;
                    let clip = match layer.clip {
                        abi_stable::std_types::ROption::RSome(ci) => {
                            let clip = ctx.scene.clips.get(ci as usize).ok_or_else(|| {
                                PluginError::invalid_input("layer names a missing clip")
                            })?;
                            if clip.clip.is_some() {
                                return Err(PluginError::unsupported("nested clip-path"));
                            }
                            let t = b.target(ROLE_CLIP, depth);
                            b.open(t, true);
                            let white = DrawData {
                                opacity: 1.0,
                                p0: [1.0; 4],
                                g: [1.0, 0.0, 0.0, 1.0],
                                ..Default::default()
                            };
                            for shape in clip.shapes.iter() {
                                let fill = Command::Fill(api::Fill {
                                    path: shape.path,
                                    transform: shape.transform,
                                    paint: Paint::Solid(api::Color {
                                        r: 1.0,
                                        g: 1.0,
                                        b: 1.0,
                                        a: 1.0,
                                    }),
                                    opacity: 1.0,
                                    rule: shape.rule,
                                    anti_alias: true,
                                });
                                if let Some(r) = self.draw(b, ctx, &fill, Some(white))? {
                                    b.push_range(r);
                                }
                            }
                            Some(t)
                        }
                        abi_stable::std_types::ROption::RNone => None,
                    };
                    let mut comp = CompositeData {
                        opacity: layer.opacity,
                        mask_kind: 0,
                        has_clip: clip.is_some() as u32,
                        _pad: 0,
                        mi: [1.0, 0.0, 0.0, 1.0],
                        mt: [0.0, 0.0],
                        _pad2: [0.0, 0.0],
                        rect: [0.0; 4],
                    };
                    let mask = match layer.mask {
                        abi_stable::std_types::ROption::RSome(mi) => {
                            let mask = ctx.scene.masks.get(mi as usize).ok_or_else(|| {
                                PluginError::invalid_input("layer names a missing mask")
                            })?;
                            if mask.mask.is_some() {
                                return Err(PluginError::unsupported("mask on a mask"));
                            }
                            let t = b.target(ROLE_MASK, depth);
                            let commands: Vec<Command> = mask.commands.iter().cloned().collect();
                            self.encode(b, ctx, &commands, t, true, depth + 1)?;
                            comp.mask_kind = if mask.kind == api::MaskKind::ALPHA {
                                2
                            } else {
                                1
                            };
                            let inv =
                                invert(mul(ctx.view, affine(&mask.transform))).unwrap_or([0.0; 6]);
                            comp.mi = [inv[0], inv[1], inv[2], inv[3]];
                            comp.mt = [inv[4], inv[5]];
                            comp.rect =
                                [mask.rect.x, mask.rect.y, mask.rect.width, mask.rect.height];
                            Some(t)
                        }
                        abi_stable::std_types::ROption::RNone => None,
                    };
                    b.composites.push((comp, layer_target, clip, mask));
                    b.open(target, false);
                    b.passes
                        .last_mut()
                        .expect("just opened")
                        .items
                        .push(Item::Composite(b.composites.len() - 1));
                    i = end;
                }
                Command::PopLayer => return Err(PluginError::invalid_input("unbalanced PopLayer")),
                Command::Image(_) => return Err(PluginError::unsupported("image")),
            }
            i += 1;
        }
        Ok(())
    }
}

/// The index of the `PopLayer` closing the `PushLayer` at `start`.
fn matching_pop(commands: &[Command], start: usize) -> Result<usize, PluginError> {
    let mut depth = 0;
    for (i, c) in commands.iter().enumerate().skip(start) {
        match c {
            Command::PushLayer(_) => depth += 1,
            Command::PopLayer => {
                depth -= 1;
                if depth == 0 {
                    return Ok(i);
                }
            }
            _ => {}
        }
    }
    Err(PluginError::invalid_input("PushLayer without PopLayer"))
}

impl RendererPlugin for WgpuTess {
    fn info(&self) -> RendererInfo {
        RendererInfo {
            name: "wgpu-tess".into(),
            version: format!("{} (wgpu 30)", env!("CARGO_PKG_VERSION")).into(),
            kind: RendererKind::GPU,
            input: SceneInput::SCENE,
            features: supported_features(),
            knobs: vec![
                KnobSpec {
                    name: "msaa".into(),
                    doc: "samples per pixel (counts the adapter lacks are refused)".into(),
                    kind: KnobKind::Int {
                        choices: vec![1, 2, 4, 8, 16].into(),
                        default: 4,
                    },
                },
                KnobSpec {
                    name: "tolerance".into(),
                    doc: "flattening tolerance in output pixels".into(),
                    kind: KnobKind::Float {
                        min: 1e-4,
                        max: 10.0,
                        default: 0.1,
                        log_scale: true,
                    },
                },
            ]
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
        let msaa = match knob(knobs, "msaa") {
            Some(KnobValue::Int(n)) => *n as u32,
            _ => 4,
        };
        let tolerance = match knob(knobs, "tolerance") {
            Some(KnobValue::Float(t)) => *t as f32,
            _ => 0.1,
        };
        {
            let gpu = self
                .gpu
                .as_ref()
                .ok_or_else(|| PluginError::internal("prepare before init"))?;
            let flags = gpu.adapter.get_texture_format_features(FORMAT).flags;
            if !flags.sample_count_supported(msaa) {
                let ok: Vec<String> = [1u32, 2, 4, 8, 16]
                    .into_iter()
                    .filter(|n| flags.sample_count_supported(*n))
                    .map(|n| n.to_string())
                    .collect();
                return Err(PluginError::unsupported(format!(
                    "msaa {msaa} on {} (supported: {})",
                    gpu.adapter.get_info().name,
                    ok.join(", ")
                )));
            }
        }
        let ctx = Ctx {
            scene,
            view: [
                width as f32 / scene.width,
                0.0,
                0.0,
                height as f32 / scene.height,
                0.0,
                0.0,
            ],
            tolerance,
        };
        let mut b = Builder::default();
        let commands: Vec<Command> = scene.commands.iter().cloned().collect();
        self.encode(&mut b, &ctx, &commands, 0, true, 0)?;
        if b.stops.is_empty() {
            b.stops.push([0.0; 4]);
            b.stops.push([0.0; 4]);
        }
        if b.draws.is_empty() {
            b.draws.push(DrawData::default());
        }
        // Buffers may not be empty: a scene whose geometry vanished (a flat curve, a zero-width
        // stroke) still gets one degenerate triangle that no pass draws.
        if b.vertices.is_empty() {
            b.vertices.push(Vertex {
                pos: [0.0; 2],
                draw: 0,
            });
        }
        if b.indices.is_empty() {
            b.indices.extend([0, 0, 0]);
        }
        let gpu = self.gpu.as_mut().expect("checked above");
        use wgpu::util::DeviceExt;
        let dev = &gpu.device;
        let buf = |label, contents: &[u8], usage| {
            dev.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        let vertices = buf(
            "vertices",
            bytemuck::cast_slice(&b.vertices),
            wgpu::BufferUsages::VERTEX,
        );
        let indices = buf(
            "indices",
            bytemuck::cast_slice(&b.indices),
            wgpu::BufferUsages::INDEX,
        );
        let draws = buf(
            "draws",
            bytemuck::cast_slice(&b.draws),
            wgpu::BufferUsages::STORAGE,
        );
        let stops = buf(
            "stops",
            bytemuck::cast_slice(&b.stops),
            wgpu::BufferUsages::STORAGE,
        );
        let globals = buf(
            "globals",
            bytemuck::bytes_of(&Globals {
                size: [width as f32, height as f32],
                _pad: [0.0; 2],
            }),
            wgpu::BufferUsages::UNIFORM,
        );
        let bytes_uploaded = (b.vertices.len() * std::mem::size_of::<Vertex>()
            + b.indices.len() * 4
            + b.draws.len() * std::mem::size_of::<DrawData>()
            + b.stops.len() * 16
            + std::mem::size_of::<Globals>()) as f64;
        let fill_bind = dev.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("fill"),
            layout: &gpu.fill_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: globals.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: draws.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: stops.as_entire_binding(),
                },
            ],
        });
        // Offscreen targets exist only for scenes with layers.
        let mut targets = Vec::with_capacity(b.target_count + 1);
        for _ in 0..=b.target_count {
            targets.push(gpu.target(width, height, msaa));
        }
        let mut composite_binds = Vec::new();
        if !b.composites.is_empty() {
            let dummy = gpu.device.create_texture(&wgpu::TextureDescriptor {
                label: Some("dummy"),
                size: wgpu::Extent3d {
                    width: 1,
                    height: 1,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: FORMAT,
                usage: wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: &[],
            });
            let dummy = dummy.create_view(&Default::default());
            for (data, layer, clip, mask) in &b.composites {
                let ubuf = gpu
                    .device
                    .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some("composite"),
                        contents: bytemuck::bytes_of(data),
                        usage: wgpu::BufferUsages::UNIFORM,
                    });
                let view = |t: &Option<usize>| t.map(|i| &targets[i].resolve).unwrap_or(&dummy);
                composite_binds.push(gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("composite"),
                    layout: &gpu.composite_layout,
                    entries: &[
                        wgpu::BindGroupEntry {
                            binding: 0,
                            resource: wgpu::BindingResource::TextureView(&targets[*layer].resolve),
                        },
                        wgpu::BindGroupEntry {
                            binding: 1,
                            resource: wgpu::BindingResource::TextureView(view(clip)),
                        },
                        wgpu::BindGroupEntry {
                            binding: 2,
                            resource: wgpu::BindingResource::TextureView(view(mask)),
                        },
                        wgpu::BindGroupEntry {
                            binding: 3,
                            resource: ubuf.as_entire_binding(),
                        },
                    ],
                }));
            }
            gpu.composite_pipeline(msaa);
        }
        gpu.fill_pipeline(msaa);
        let readback = vgpu_wgpu_common::Readback::new(&gpu.device, width, height);
        let draw_calls: usize = b.passes.iter().map(|p| p.items.len()).sum();
        let counters = vec![
            ("triangles", b.triangles as f64),
            ("vertices", b.vertices.len() as f64),
            ("draws", b.draws.len() as f64),
            ("draw_calls", draw_calls as f64),
            ("passes", b.passes.len() as f64),
            ("layers_allocated", b.target_count as f64),
            ("pipelines_created", gpu.pipelines_created as f64),
            ("bytes_uploaded", bytes_uploaded),
            ("msaa", msaa as f64),
        ];
        self.frame = Some(Prepared {
            width,
            height,
            msaa,
            vertices,
            indices,
            fill_bind,
            composite_binds,
            targets,
            passes: b.passes,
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
        let fill = gpu.fill_pipeline(f.msaa).clone();
        let composite =
            (!f.composite_binds.is_empty()).then(|| gpu.composite_pipeline(f.msaa).clone());
        let mut enc = gpu.device.create_command_encoder(&Default::default());
        for pass in &f.passes {
            let t = &f.targets[pass.target];
            let (view, resolve) = match &t.msaa {
                Some(m) => (m, Some(&t.resolve)),
                None => (&t.resolve, None),
            };
            let mut rp = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("pass"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target: resolve,
                    ops: wgpu::Operations {
                        load: if pass.clear {
                            wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT)
                        } else {
                            wgpu::LoadOp::Load
                        },
                        store: wgpu::StoreOp::Store,
                    },
                })],
                ..Default::default()
            });
            let mut bound_fill = false;
            for item in &pass.items {
                match item {
                    Item::Draws(range) => {
                        if !bound_fill {
                            rp.set_pipeline(&fill);
                            rp.set_bind_group(0, &f.fill_bind, &[]);
                            rp.set_vertex_buffer(0, f.vertices.slice(..));
                            rp.set_index_buffer(f.indices.slice(..), wgpu::IndexFormat::Uint32);
                            bound_fill = true;
                        }
                        rp.draw_indexed(range.clone(), 0, 0..1);
                    }
                    Item::Composite(i) => {
                        let pipeline = composite.as_ref().expect("composite pipeline for layers");
                        rp.set_pipeline(pipeline);
                        rp.set_bind_group(0, &f.composite_binds[*i], &[]);
                        rp.draw(0..3, 0..1);
                        bound_fill = false;
                    }
                }
            }
        }
        gpu.queue.submit([enc.finish()]);
        vgpu_wgpu_common::wait(&gpu.device)?;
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
        let data = f
            .readback
            .read(&gpu.device, &gpu.queue, &f.targets[0].resolve_tex)?;
        Ok(Pixels {
            width: f.width,
            height: f.height,
            premultiplied: true,
            format: vgpu_plugin_api::PixelFormat::RGBA8,
            data: data.into(),
        })
    }

    fn stats(&self) -> Vec<Counter> {
        match &self.frame {
            Some(f) => {
                let mut c: Vec<Counter> = f
                    .counters
                    .iter()
                    .map(|(n, v)| Counter::new(*n, *v))
                    .collect();
                c.push(Counter::new("frames", f.frames as f64));
                c
            }
            None => vec![],
        }
    }
}

vgpu_plugin_api::export_plugin! {
    renderer: WgpuTess::default(),
}
