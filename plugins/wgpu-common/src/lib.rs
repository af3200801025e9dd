//! Shared by the wgpu plugins (`wgpu-tess`, `vello`): the adapter and device they run on, with
//! the same backend choice and the same one-line errors, waiting for the GPU, and reading an
//! RGBA8 texture back to host memory.

use vgpu_plugin_api::{InitOptions, PluginError, Property};

/// A device on the chosen adapter, and what `init` reports about it.
pub struct Gpu {
    /// The adapter the device was created on.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// `adapter`, `backend`, `driver`, `device_type`, for `run.json`.
    pub properties: Vec<Property>,
}

impl Gpu {
    /// Opens the high-performance adapter of the backends asked for (`WGPU_BACKEND`, else the
    /// `backend` init property, else all), and a device on it with `limits(adapter)`.
    pub fn open(
        options: &InitOptions,
        label: &str,
        limits: impl FnOnce(&wgpu::Adapter) -> wgpu::Limits,
    ) -> Result<Gpu, PluginError> {
        let wanted = options
            .properties
            .iter()
            .find(|p| p.key.as_str() == "backend")
            .map(|p| wgpu::Backends::from_comma_list(p.value.as_str()));
        let backends = wgpu::Backends::from_env()
            .or(wanted)
            .unwrap_or(wgpu::Backends::all());
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends,
            ..wgpu::InstanceDescriptor::new_without_display_handle_from_env()
        });
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            apply_limit_buckets: false,
        }))
        .map_err(|e| {
            PluginError::device(format!(
                "no GPU adapter found ({e}); on a headless machine install mesa-vulkan-drivers for a software one"
            ))
        })?;
        let info = adapter.get_info();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some(label),
            required_features: wgpu::Features::empty(),
            required_limits: limits(&adapter),
            ..Default::default()
        }))
        .map_err(|e| {
            PluginError::device(format!("cannot create a device on {}: {e}", info.name))
        })?;
        let properties = vec![
            Property::new("adapter", info.name.clone()),
            Property::new("backend", format!("{:?}", info.backend)),
            Property::new(
                "driver",
                format!("{} {}", info.driver, info.driver_info)
                    .trim()
                    .to_string(),
            ),
            Property::new("device_type", format!("{:?}", info.device_type)),
        ];
        Ok(Gpu {
            adapter,
            device,
            queue,
            properties,
        })
    }
}

/// Blocks until `device` has finished everything submitted to it.
pub fn wait(device: &wgpu::Device) -> Result<(), PluginError> {
    device
        .poll(wgpu::PollType::Wait {
            submission_index: None,
            timeout: None,
        })
        .map(|_| ())
        .map_err(|e| PluginError::device(format!("waiting for the GPU: {e}")))
}

/// A buffer an RGBA8 texture of one size is copied into, rows padded as wgpu wants them.
pub struct Readback {
    buffer: wgpu::Buffer,
    padded_row: u32,
    width: u32,
    height: u32,
}

impl Readback {
    /// A readback buffer for `width x height` RGBA8 textures.
    pub fn new(device: &wgpu::Device, width: u32, height: u32) -> Readback {
        let padded_row = (width * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
            * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: padded_row as u64 * height as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Readback {
            buffer,
            padded_row,
            width,
            height,
        }
    }

    /// Copies `texture` back: `width * height * 4` bytes, rows top to bottom, no padding.
    pub fn read(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        texture: &wgpu::Texture,
    ) -> Result<Vec<u8>, PluginError> {
        let mut enc = device.create_command_encoder(&Default::default());
        enc.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &self.buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded_row),
                    rows_per_image: Some(self.height),
                },
            },
            wgpu::Extent3d {
                width: self.width,
                height: self.height,
                depth_or_array_layers: 1,
            },
        );
        queue.submit([enc.finish()]);
        let slice = self.buffer.slice(..);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        wait(device)?;
        rx.recv()
            .map_err(|_| PluginError::device("readback was never mapped"))?
            .map_err(|e| PluginError::device(format!("cannot map the readback buffer: {e}")))?;
        let mut data = Vec::with_capacity(self.width as usize * self.height as usize * 4);
        {
            let view = slice.get_mapped_range().map_err(|e| {
                PluginError::device(format!("cannot read the readback buffer: {e}"))
            })?;
            for row in view
                .chunks(self.padded_row as usize)
                .take(self.height as usize)
            {
                data.extend_from_slice(&row[..self.width as usize * 4]);
            }
        }
        self.buffer.unmap();
        Ok(data)
    }
}
