//! The C types of `plugin-api/include/vgpu_plugin.h`, field for field. Leaf types (points,
//! transforms, colours, stops) share plugin-api's `repr(C)` layouts, so paths and stops are
//! handed to C without copying.

use std::ffi::{c_char, c_int, c_void};

use vgpu_plugin_api as api;

/// `vgpu_error`.
#[repr(C)]
pub struct ErrorBuf {
    pub message: [c_char; 512],
}

/// `vgpu_plugin_v1`.
#[repr(C)]
pub struct PluginV1 {
    pub abi_version: u32,
    pub struct_size: u32,
    pub name: *const c_char,
    pub version: *const c_char,
    pub kind: u32,
    pub features: *const c_char,
    pub create: Option<unsafe extern "C" fn() -> *mut c_void>,
    pub destroy: Option<unsafe extern "C" fn(*mut c_void)>,
    pub init: Option<unsafe extern "C" fn(*mut c_void, *mut ErrorBuf) -> c_int>,
    pub prepare: Option<
        unsafe extern "C" fn(
            *mut c_void,
            *const u8,
            usize,
            *const c_char,
            u32,
            u32,
            *mut ErrorBuf,
        ) -> c_int,
    >,
    pub render: Option<unsafe extern "C" fn(*mut c_void, *mut ErrorBuf) -> c_int>,
    pub read_pixels: Option<
        unsafe extern "C" fn(*mut c_void, *mut u8, usize, *mut c_int, *mut ErrorBuf) -> c_int,
    >,
}

/// `vgpu_path`.
#[repr(C)]
pub struct Path {
    pub verbs: *const u8,
    pub verb_count: usize,
    pub points: *const api::Point,
    pub point_count: usize,
}

/// `vgpu_paint`.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct Paint {
    pub kind: u32,
    pub spread: u32,
    pub color: api::Color,
    pub start: api::Point,
    pub end: api::Point,
    pub focal: api::Point,
    pub center: api::Point,
    pub focal_radius: f32,
    pub radius: f32,
    pub stops: *const api::GradientStop,
    pub stop_count: usize,
    pub transform: api::Transform,
}

/// `vgpu_stroke_style`.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct StrokeStyle {
    pub width: f32,
    pub cap: u32,
    pub join: u32,
    pub miter_limit: f32,
    pub dashes: *const f32,
    pub dash_count: usize,
    pub dash_offset: f32,
}

/// `vgpu_command`.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct Command {
    pub kind: u32,
    pub path: u32,
    pub transform: api::Transform,
    pub paint: Paint,
    pub opacity: f32,
    pub fill_rule: u32,
    pub anti_alias: u32,
    pub stroke: StrokeStyle,
    pub blend: u32,
    pub clip: i32,
    pub mask: i32,
    pub image_width: u32,
    pub image_height: u32,
    pub rgba8: *const u8,
    pub smooth: u32,
}

/// `vgpu_clip_shape`.
#[repr(C)]
pub struct ClipShape {
    pub path: u32,
    pub transform: api::Transform,
    pub rule: u32,
}

/// `vgpu_clip`.
#[repr(C)]
pub struct Clip {
    pub shapes: *const ClipShape,
    pub shape_count: usize,
    pub clip: i32,
}

/// `vgpu_mask`.
#[repr(C)]
pub struct Mask {
    pub kind: u32,
    pub x: f32,
    pub y: f32,
    pub width: f32,
    pub height: f32,
    pub transform: api::Transform,
    pub commands: *const Command,
    pub command_count: usize,
    pub mask: i32,
}

/// `vgpu_scene`.
#[repr(C)]
pub struct Scene {
    pub width: f32,
    pub height: f32,
    pub paths: *const Path,
    pub path_count: usize,
    pub commands: *const Command,
    pub command_count: usize,
    pub clips: *const Clip,
    pub clip_count: usize,
    pub masks: *const Mask,
    pub mask_count: usize,
    pub svg: *const u8,
    pub svg_len: usize,
    pub file_name: *const c_char,
    pub base_dir: *const c_char,
    pub resource_roots: *const *const c_char,
    pub resource_root_count: usize,
}

/// `vgpu_property`.
#[repr(C)]
pub struct Property {
    pub key: *const c_char,
    pub value: *const c_char,
}

/// `vgpu_init_options`.
#[repr(C)]
pub struct InitOptions {
    pub font_dirs: *const *const c_char,
    pub font_dir_count: usize,
    pub system_fonts: u32,
    pub properties: *const Property,
    pub property_count: usize,
}

/// `vgpu_property_out`.
#[repr(C)]
pub struct PropertyOut {
    pub key: [c_char; 64],
    pub value: [c_char; 256],
}

/// `vgpu_counter`.
#[repr(C)]
pub struct CounterOut {
    pub name: [c_char; 64],
    pub value: f64,
}

/// `vgpu_knob_spec`.
#[repr(C)]
pub struct KnobSpec {
    pub name: *const c_char,
    pub doc: *const c_char,
    pub kind: u32,
    pub int_choices: *const i64,
    pub int_choice_count: usize,
    pub min: f64,
    pub max: f64,
    pub log_scale: u32,
    pub choices: *const *const c_char,
    pub choice_count: usize,
    pub default_value: f64,
}

/// `vgpu_knob_value`.
#[repr(C)]
pub struct KnobValue {
    pub name: *const c_char,
    pub kind: u32,
    pub int_value: i64,
    pub float_value: f64,
    pub text: *const c_char,
}

/// `vgpu_plugin_v2`.
#[repr(C)]
pub struct PluginV2 {
    pub abi_version: u32,
    pub struct_size: u32,
    pub name: *const c_char,
    pub version: *const c_char,
    pub kind: u32,
    pub input: u32,
    pub features: *const c_char,
    pub knobs: *const KnobSpec,
    pub knob_count: usize,
    pub pixel_format: u32,
    pub alpha: u32,
    pub create: Option<unsafe extern "C" fn(*mut ErrorBuf) -> *mut c_void>,
    pub destroy: Option<unsafe extern "C" fn(*mut c_void)>,
    pub init: Option<
        unsafe extern "C" fn(
            *mut c_void,
            *const InitOptions,
            *mut PropertyOut,
            usize,
            *mut usize,
            *mut ErrorBuf,
        ) -> c_int,
    >,
    pub prepare: Option<
        unsafe extern "C" fn(
            *mut c_void,
            *const Scene,
            u32,
            u32,
            *const KnobValue,
            usize,
            *mut ErrorBuf,
        ) -> c_int,
    >,
    pub render: Option<unsafe extern "C" fn(*mut c_void, *mut ErrorBuf) -> c_int>,
    pub read_pixels: Option<
        unsafe extern "C" fn(*mut c_void, *mut *const u8, *mut usize, *mut ErrorBuf) -> c_int,
    >,
    pub stats: Option<
        unsafe extern "C" fn(
            *mut c_void,
            *mut CounterOut,
            usize,
            *mut usize,
            *mut ErrorBuf,
        ) -> c_int,
    >,
}
