//! The GPU side: adapter and device, the pipelines (fill, composite) and their bind groups,
//! offscreen targets, and the buffer layouts the shaders read.

use bytemuck::{Pod, Zeroable};
use std::collections::HashMap;
use vgpu_plugin_api::{InitOptions, PluginError, Property};

pub(crate) const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

pub(crate) struct Gpu {
    pub(crate) device: wgpu::Device,
    pub(crate) queue: wgpu::Queue,
    pub(crate) adapter: wgpu::Adapter,
    pub(crate) fill_module: wgpu::ShaderModule,
    pub(crate) composite_module: wgpu::ShaderModule,
    pub(crate) fill_layout: wgpu::BindGroupLayout,
    pub(crate) composite_layout: wgpu::BindGroupLayout,
    pub(crate) fill_pipelines: HashMap<u32, wgpu::RenderPipeline>,
    pub(crate) composite_pipelines: HashMap<u32, wgpu::RenderPipeline>,
    pub(crate) pipelines_created: u64,
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(crate) struct Vertex {
    pub(crate) pos: [f32; 2],
    pub(crate) draw: u32,
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, Default)]
pub(crate) struct DrawData {
    pub(crate) m: [f32; 4],
    pub(crate) t: [f32; 2],
    pub(crate) kind: u32,
    pub(crate) spread: u32,
    pub(crate) p0: [f32; 4],
    pub(crate) p1: [f32; 4],
    pub(crate) g: [f32; 4],
    pub(crate) gt: [f32; 2],
    pub(crate) stop_first: u32,
    pub(crate) stop_count: u32,
    pub(crate) opacity: f32,
    pub(crate) _pad: [f32; 3],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(crate) struct Globals {
    pub(crate) size: [f32; 2],
    pub(crate) _pad: [f32; 2],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(crate) struct CompositeData {
    pub(crate) opacity: f32,
    pub(crate) mask_kind: u32,
    pub(crate) has_clip: u32,
    pub(crate) _pad: u32,
    pub(crate) mi: [f32; 4],
    pub(crate) mt: [f32; 2],
    pub(crate) _pad2: [f32; 2],
    pub(crate) rect: [f32; 4],
}

/// An offscreen render target: an MSAA texture (when samples > 1) resolving into a
/// single-sample one.
pub(crate) struct Target {
    pub(crate) msaa: Option<wgpu::TextureView>,
    pub(crate) resolve_tex: wgpu::Texture,
    pub(crate) resolve: wgpu::TextureView,
}

impl Gpu {
    pub(crate) fn new(options: &InitOptions) -> Result<(Gpu, Vec<Property>), PluginError> {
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
    pub(crate) fn pipeline(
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

    pub(crate) fn fill_pipeline(&mut self, msaa: u32) -> &wgpu::RenderPipeline {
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

    pub(crate) fn composite_pipeline(&mut self, msaa: u32) -> &wgpu::RenderPipeline {
        if !self.composite_pipelines.contains_key(&msaa) {
            let p = self.pipeline("composite", true, &[], msaa);
            self.composite_pipelines.insert(msaa, p);
        }
        &self.composite_pipelines[&msaa]
    }

    pub(crate) fn target(&self, width: u32, height: u32, msaa: u32) -> Target {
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
