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

use vgpu_lyon_common::SceneTessellator;
use vgpu_plugin_api::{
    knob, Command, Counter, Feature, Features, InitOptions, KnobKind, KnobSetting, KnobSpec,
    KnobValue, Pixels, PluginError, Property, RendererInfo, RendererKind, RendererPlugin, Scene,
    SceneInput,
};

pub mod affine;
pub mod gpu;
pub mod batch;

use crate::batch::{Builder, Ctx, Item, Prepared};
use crate::gpu::{DrawData, Globals, Gpu, Vertex, FORMAT};

/// The renderer.
#[derive(Default)]
pub struct WgpuTess {
    gpu: Option<Gpu>,
    frame: Option<Prepared>,
    tess: SceneTessellator,
}

fn supported_features() -> Features {
    Features::common().with(&[Feature::JOIN_MITER_CLIP])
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
