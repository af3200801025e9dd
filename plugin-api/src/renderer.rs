//! The Renderer interface: turn a scene into pixels, with each stage timed apart.
//!
//! Call order, enforced by the host: `info`, `init` once, then per scene `prepare` followed by
//! any number of `render`, `read_pixels` and `stats` calls. `prepare` may be called again for
//! another scene or other knob values.

use abi_stable::{
    sabi_trait,
    std_types::{RBox, RResult, RSlice, RString, RVec},
    StableAbi,
};
use serde::{Deserialize, Serialize};

use crate::{
    guard::{self, Poison},
    Counter, Features, KnobSetting, KnobSpec, PluginError, Property, Scene,
};

/// Where a renderer does its work.
#[repr(transparent)]
#[derive(StableAbi, Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct RendererKind(pub u8);

impl RendererKind {
    /// On the CPU.
    pub const CPU: RendererKind = RendererKind(0);
    /// On a GPU (possibly a software adapter).
    pub const GPU: RendererKind = RendererKind(1);

    /// `cpu`, `gpu` or `unknown`.
    pub fn name(self) -> &'static str {
        match self {
            RendererKind::CPU => "cpu",
            RendererKind::GPU => "gpu",
            _ => "unknown",
        }
    }
}

/// What a renderer reads from the [`Scene`].
#[repr(transparent)]
#[derive(StableAbi, Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct SceneInput(pub u8);

impl SceneInput {
    /// The display list (`paths`, `commands`, ...).
    pub const SCENE: SceneInput = SceneInput(0);
    /// The SVG source (`svg`, `base_dir`), parsed by the renderer itself.
    pub const SVG: SceneInput = SceneInput(1);

    /// `scene`, `svg` or `unknown`.
    pub fn name(self) -> &'static str {
        match self {
            SceneInput::SCENE => "scene",
            SceneInput::SVG => "svg",
            _ => "unknown",
        }
    }
}

/// Static description of a renderer. Must be cheap: no device is touched.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RendererInfo {
    /// Short unique name, used on the command line (`resvg`, `wgpu-tess`).
    pub name: RString,
    /// The renderer's own version (of the library it wraps, where that is what matters).
    pub version: RString,
    /// CPU or GPU.
    pub kind: RendererKind,
    /// Display list or SVG source.
    pub input: SceneInput,
    /// Every feature it renders correctly; scenes using others are not given to it.
    pub features: Features,
    /// Its quality knobs.
    pub knobs: RVec<KnobSpec>,
}

/// Options for `init`.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct InitOptions {
    /// Folders of font files, for renderers that lay out text themselves.
    pub font_dirs: RVec<RString>,
    /// Whether system fonts are loaded as well.
    pub system_fonts: bool,
    /// Further options as key/value pairs (e.g. `backend` = `vulkan`). The host adds `scene`:
    /// the file name of the scene the instance will be prepared with first (for logs).
    pub properties: RVec<Property>,
}

/// The channel order of [`Pixels::data`].
#[repr(transparent)]
#[derive(StableAbi, Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct PixelFormat(pub u8);

impl PixelFormat {
    /// Red, green, blue, alpha: one byte each.
    pub const RGBA8: PixelFormat = PixelFormat(0);
    /// Blue, green, red, alpha (cairo, Skia, Blend2D and Qt's native order on little-endian
    /// machines). The host converts it to RGBA8 after the timed readback and records the
    /// conversion apart.
    pub const BGRA8: PixelFormat = PixelFormat(1);

    /// `rgba8`, `bgra8` or `unknown`.
    pub fn name(self) -> &'static str {
        match self {
            PixelFormat::RGBA8 => "rgba8",
            PixelFormat::BGRA8 => "bgra8",
            _ => "unknown",
        }
    }
}

/// A rendered frame read back to the host.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, PartialEq)]
pub struct Pixels {
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Whether colour channels are premultiplied by alpha.
    pub premultiplied: bool,
    /// The channel order of `data`.
    pub format: PixelFormat,
    /// `width * height * 4` bytes in `format`, rows top to bottom, no padding.
    pub data: RVec<u8>,
}

/// A renderer instance, as seen through the ABI.
///
/// Plugin authors implement [`RendererPlugin`] instead and export it with
/// [`export_plugin!`](crate::export_plugin), which adds panic containment.
#[sabi_trait]
pub trait Renderer {
    /// Static description.
    fn info(&self) -> RResult<RendererInfo, PluginError>;
    /// Creates devices and loads resources; returns adapter details as properties.
    fn init(&mut self, options: &InitOptions) -> RResult<RVec<Property>, PluginError>;
    /// Pre-computation for one scene at one output size: tessellation, encoding, upload.
    fn prepare(
        &mut self,
        scene: &Scene,
        width: u32,
        height: u32,
        knobs: RSlice<'_, KnobSetting>,
    ) -> RResult<(), PluginError>;
    /// Renders one complete frame; a GPU renderer waits until the GPU has finished.
    fn render(&mut self) -> RResult<(), PluginError>;
    /// Copies the last frame to host memory.
    fn read_pixels(&mut self) -> RResult<Pixels, PluginError>;
    /// Counters describing the prepared scene and the last frame.
    #[sabi(last_prefix_field)]
    fn stats(&self) -> RResult<RVec<Counter>, PluginError>;
}

/// A boxed renderer trait object, as returned by a plugin's factory.
pub type RendererBox = Renderer_TO<'static, RBox<()>>;

/// The renderer interface in plain Rust, for plugin authors. See [`Renderer`] for the contract.
pub trait RendererPlugin: 'static {
    /// Static description.
    fn info(&self) -> RendererInfo;
    /// Creates devices and loads resources; returns adapter details.
    fn init(&mut self, options: &InitOptions) -> Result<Vec<Property>, PluginError>;
    /// Pre-computation for one scene at one output size.
    fn prepare(
        &mut self,
        scene: &Scene,
        width: u32,
        height: u32,
        knobs: &[KnobSetting],
    ) -> Result<(), PluginError>;
    /// Renders one complete frame.
    fn render(&mut self) -> Result<(), PluginError>;
    /// Copies the last frame to host memory.
    fn read_pixels(&mut self) -> Result<Pixels, PluginError>;
    /// Counters.
    fn stats(&self) -> Vec<Counter> {
        Vec::new()
    }
}

/// Adapts a [`RendererPlugin`] to the ABI, catching every panic.
pub struct GuardedRenderer<T> {
    inner: T,
    poison: Poison,
}

impl<T: RendererPlugin> GuardedRenderer<T> {
    /// Wraps `inner`.
    pub fn new(inner: T) -> Self {
        GuardedRenderer {
            inner,
            poison: Poison::default(),
        }
    }

    /// Wraps `inner` into the boxed trait object a factory returns.
    pub fn boxed(inner: T) -> RendererBox {
        Renderer_TO::from_value(
            GuardedRenderer::new(inner),
            abi_stable::sabi_trait::TD_Opaque,
        )
    }
}

impl<T: RendererPlugin> Renderer for GuardedRenderer<T> {
    fn info(&self) -> RResult<RendererInfo, PluginError> {
        // `info` takes `&self`, so a panic here cannot poison; it is still contained.
        guard::construct(|| Ok(self.inner.info()))
    }

    fn init(&mut self, options: &InitOptions) -> RResult<RVec<Property>, PluginError> {
        let inner = &mut self.inner;
        guard::call(&mut self.poison, || inner.init(options).map(RVec::from))
    }

    fn prepare(
        &mut self,
        scene: &Scene,
        width: u32,
        height: u32,
        knobs: RSlice<'_, KnobSetting>,
    ) -> RResult<(), PluginError> {
        let inner = &mut self.inner;
        guard::call(&mut self.poison, || {
            inner.prepare(scene, width, height, knobs.as_slice())
        })
    }

    fn render(&mut self) -> RResult<(), PluginError> {
        let inner = &mut self.inner;
        guard::call(&mut self.poison, || inner.render())
    }

    fn read_pixels(&mut self) -> RResult<Pixels, PluginError> {
        let inner = &mut self.inner;
        guard::call(&mut self.poison, || inner.read_pixels())
    }

    fn stats(&self) -> RResult<RVec<Counter>, PluginError> {
        guard::construct(|| Ok(RVec::from(self.inner.stats())))
    }
}
