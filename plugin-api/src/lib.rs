//! vgpu-plugin-api: the stable ABI between the vgpu-bench host and its plugins.
//!
//! ```text
//! host: SVG -> usvg -> Scene (display list) --prepare--> plugin --render--> Pixels
//!                                            --tessellate--> Tessellation
//! ```
//!
//! A plugin is a `cdylib` that exports one [`PluginModule`] (with [`export_plugin!`]) holding
//! optional factories for a [`Renderer`], a [`Tessellator`] and a [`Monitor`]. Plugin authors
//! implement the plain-Rust traits [`RendererPlugin`], [`TessellatorPlugin`] and
//! [`MonitorPlugin`]; the exported objects wrap them and catch every panic at the boundary.
//!
//! # Stability
//! The ABI version is this crate's version ([`ABI_VERSION`]); the host refuses a plugin built
//! against an incompatible one (another minor version while at 0.x), naming both versions.
//! Type names, field names and field order are part of the ABI and do not change within a
//! version. Integer-newtype enums (`FillRule`, `BlendMode`, `Feature`, ...) may gain values in
//! a compatible version; treat unknown values as unsupported.
//!
//! # C plugins
//! A renderer written in C (or anything with a C ABI) implements the versioned function table
//! of `include/vgpu_plugin.h` instead: one exported `vgpu_plugin_entry()` returning a static
//! `vgpu_plugin_v1` (`abi_version`, `struct_size`, name, kind, features, and `create`,
//! `destroy`, `init`, `prepare`, `render`, `read_pixels`). Version 1 carries a renderer that
//! takes SVG source; tessellators and monitors are Rust-only.

pub mod guard;

mod common;
mod features;
mod module;
#[expect(non_local_definitions, reason = "abi_stable's sabi_trait expansion")]
mod monitor;
#[expect(non_local_definitions, reason = "abi_stable's sabi_trait expansion")]
mod renderer;
mod scene;
#[expect(non_local_definitions, reason = "abi_stable's sabi_trait expansion")]
mod tessellator;
mod wire;

pub use common::{
    knob, Counter, ErrorKind, KnobKind, KnobSetting, KnobSpec, KnobValue, PluginError, Property,
};
pub use features::{Feature, Features};
pub use module::{
    NewMonitor, NewRenderer, NewTessellator, PluginModule, PluginModuleRef, ABI_VERSION,
};
pub use monitor::{
    GuardedMonitor, Monitor, MonitorBox, MonitorInfo, MonitorPlugin, Monitor_TO, Sample,
};
pub use renderer::{
    GuardedRenderer, InitOptions, PixelFormat, Pixels, Renderer, RendererBox, RendererInfo,
    RendererKind, RendererPlugin, Renderer_TO, SceneInput,
};
pub use scene::{
    generic_family_fallbacks, missing_generic_families, resolve_resource, BlendMode, ClipPath,
    ClipShape, Color, Command, Fill, FillRule, Filter, FilterKind, FilterPrimitive, GradientStop,
    Image, Layer, LineCap, LineJoin, LinearGradient, Mask, MaskKind, Paint, Path, Pattern, Point,
    RadialGradient, Rect, Scene, SpreadMode, Stroke, StrokeStyle, Transform, Verb,
};
pub use tessellator::{
    GuardedTessellator, Mesh, Tessellation, Tessellator, TessellatorBox, TessellatorInfo,
    TessellatorPlugin, Tessellator_TO,
};

/// Re-exported so plugins name the same abi_stable as this crate.
pub use abi_stable;
pub use wire::SceneWithoutSvg;
