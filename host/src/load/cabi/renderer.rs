//! C renderer instances (tables v1 and v2) behind plugin-api's `RendererPlugin`.

use std::ffi::{c_char, c_int, c_void, CStr, CString};

use vgpu_plugin_api::{
    Counter, ErrorKind, InitOptions, KnobKind, KnobSetting, KnobValue, PixelFormat, Pixels,
    PluginError, Property, RendererBox, RendererInfo, RendererPlugin, Scene,
};

use super::ffi::{self, ErrorBuf};
use super::scene::CScene;
use crate::load::error::LoadError;

impl ErrorBuf {
    fn new() -> Self {
        ErrorBuf { message: [0; 512] }
    }

    fn text(&mut self) -> String {
        fixed_text(&mut self.message)
    }
}

/// A fixed-size C string buffer's text; a plugin may fill it without a terminator.
fn fixed_text(buf: &mut [c_char]) -> String {
    if let Some(last) = buf.last_mut() {
        *last = 0;
    }
    // SAFETY: NUL-terminated within the buffer (just ensured).
    unsafe { CStr::from_ptr(buf.as_ptr()) }
        .to_string_lossy()
        .into_owned()
}

/// A return code and the error buffer as a `PluginError`.
fn check(call: &str, rc: c_int, err: &mut ErrorBuf) -> Result<(), PluginError> {
    if rc == 0 {
        return Ok(());
    }
    let kind = match rc {
        1 => ErrorKind::UNSUPPORTED,
        2 => ErrorKind::INVALID_INPUT,
        3 => ErrorKind::DEVICE,
        _ => ErrorKind::INTERNAL,
    };
    let message = err.text();
    let message = if message.is_empty() {
        format!("{call} returned {rc}")
    } else {
        message
    };
    Err(PluginError::new(kind, message))
}

fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "")).expect("NULs removed")
}

/// A version 1 renderer: SVG source in, straight or premultiplied RGBA8 out.
pub fn v1(t: &'static ffi::PluginV1, info: RendererInfo) -> Result<RendererBox, LoadError> {
    let create = t.create.expect("checked in open");
    // SAFETY: the plugin's constructor.
    let instance = unsafe { create() };
    if instance.is_null() {
        return Err(LoadError::Factory {
            role: "renderer".into(),
            message: "create() returned NULL".into(),
        });
    }
    Ok(vgpu_plugin_api::GuardedRenderer::boxed(CRendererV1 {
        t,
        instance,
        info,
        size: (0, 0),
    }))
}

struct CRendererV1 {
    t: &'static ffi::PluginV1,
    instance: *mut c_void,
    info: RendererInfo,
    size: (u32, u32),
}

impl RendererPlugin for CRendererV1 {
    fn info(&self) -> RendererInfo {
        self.info.clone()
    }

    fn init(&mut self, _options: &InitOptions) -> Result<Vec<Property>, PluginError> {
        let mut err = ErrorBuf::new();
        let init = self.t.init.expect("checked in open");
        // SAFETY: the instance came from `create`; `err` outlives the call.
        let rc = unsafe { init(self.instance, &mut err) };
        check("init", rc, &mut err)?;
        Ok(vec![Property::new("abi", "C table v1")])
    }

    fn prepare(
        &mut self,
        scene: &Scene,
        width: u32,
        height: u32,
        _knobs: &[KnobSetting],
    ) -> Result<(), PluginError> {
        let base = c_string(&scene.base_dir);
        let mut err = ErrorBuf::new();
        let prepare = self.t.prepare.expect("checked in open");
        // SAFETY: the SVG bytes and the base folder outlive the call.
        let rc = unsafe {
            prepare(
                self.instance,
                scene.svg.as_ptr(),
                scene.svg.len(),
                base.as_ptr(),
                width,
                height,
                &mut err,
            )
        };
        check("prepare", rc, &mut err)?;
        self.size = (width, height);
        Ok(())
    }

    fn render(&mut self) -> Result<(), PluginError> {
        let mut err = ErrorBuf::new();
        let render = self.t.render.expect("checked in open");
        // SAFETY: as in `init`.
        let rc = unsafe { render(self.instance, &mut err) };
        check("render", rc, &mut err)
    }

    fn read_pixels(&mut self) -> Result<Pixels, PluginError> {
        let (w, h) = self.size;
        let mut data = vec![0u8; w as usize * h as usize * 4];
        let mut premultiplied: c_int = 0;
        let mut err = ErrorBuf::new();
        let read = self.t.read_pixels.expect("checked in open");
        // SAFETY: `data` has exactly the length passed.
        let rc = unsafe {
            read(
                self.instance,
                data.as_mut_ptr(),
                data.len(),
                &mut premultiplied,
                &mut err,
            )
        };
        check("read_pixels", rc, &mut err)?;
        Ok(Pixels {
            width: w,
            height: h,
            premultiplied: premultiplied != 0,
            format: PixelFormat::RGBA8,
            data: data.into(),
        })
    }
}

impl Drop for CRendererV1 {
    fn drop(&mut self) {
        let destroy = self.t.destroy.expect("checked in open");
        // SAFETY: the instance came from `create` and is destroyed once.
        unsafe { destroy(self.instance) };
    }
}

/// A version 2 renderer.
pub fn v2(t: &'static ffi::PluginV2, info: RendererInfo) -> Result<RendererBox, LoadError> {
    let create = t.create.expect("checked in open");
    let mut err = ErrorBuf::new();
    // SAFETY: the plugin's constructor; `err` outlives the call.
    let instance = unsafe { create(&mut err) };
    if instance.is_null() {
        let message = err.text();
        return Err(LoadError::Factory {
            role: "renderer".into(),
            message: if message.is_empty() {
                "create() returned NULL".into()
            } else {
                message
            },
        });
    }
    Ok(vgpu_plugin_api::GuardedRenderer::boxed(CRendererV2 {
        t,
        instance,
        info,
        scene: None,
        knob_strings: Vec::new(),
        knobs: Vec::new(),
        size: (0, 0),
    }))
}

struct CRendererV2 {
    t: &'static ffi::PluginV2,
    instance: *mut c_void,
    info: RendererInfo,
    /// The prepared scene in C form: valid until the next prepare (the header's rule).
    scene: Option<CScene>,
    knob_strings: Vec<CString>,
    knobs: Vec<ffi::KnobValue>,
    size: (u32, u32),
}

/// How many properties and counters a plugin may report.
const REPORT_CAP: usize = 64;

impl CRendererV2 {
    /// Every declared knob's value, defaults included, in the declared order.
    fn knob_values(&mut self, settings: &[KnobSetting]) {
        self.knob_strings.clear();
        let mut values = Vec::with_capacity(self.info.knobs.len());
        for spec in self.info.knobs.iter() {
            let value = vgpu_plugin_api::knob(settings, spec.name.as_str())
                .cloned()
                .unwrap_or_else(|| spec.kind.default_value());
            let name = c_string(&spec.name);
            let mut v = ffi::KnobValue {
                name: name.as_ptr(),
                kind: 0,
                int_value: 0,
                float_value: 0.0,
                text: std::ptr::null(),
            };
            self.knob_strings.push(name);
            match (&spec.kind, value) {
                (KnobKind::Bool { .. }, KnobValue::Bool(b)) => v.int_value = b as i64,
                (KnobKind::Int { .. }, KnobValue::Int(i)) => {
                    v.kind = 1;
                    v.int_value = i;
                }
                (KnobKind::Float { .. }, KnobValue::Float(f)) => {
                    v.kind = 2;
                    v.float_value = f;
                }
                (KnobKind::Choice { choices, .. }, KnobValue::Text(t)) => {
                    v.kind = 3;
                    v.int_value = choices.iter().position(|c| *c == t).unwrap_or(0) as i64;
                    let text = c_string(&t);
                    v.text = text.as_ptr();
                    self.knob_strings.push(text);
                }
                // The host parsed the value against this very spec.
                _ => {}
            }
            values.push(v);
        }
        self.knobs = values;
    }
}

impl RendererPlugin for CRendererV2 {
    fn info(&self) -> RendererInfo {
        self.info.clone()
    }

    fn init(&mut self, options: &InitOptions) -> Result<Vec<Property>, PluginError> {
        let dirs: Vec<CString> = options.font_dirs.iter().map(|d| c_string(d)).collect();
        let dir_ptrs: Vec<*const c_char> = dirs.iter().map(|d| d.as_ptr()).collect();
        let strings: Vec<(CString, CString)> = options
            .properties
            .iter()
            .map(|p| (c_string(&p.key), c_string(&p.value)))
            .collect();
        let props: Vec<ffi::Property> = strings
            .iter()
            .map(|(k, v)| ffi::Property {
                key: k.as_ptr(),
                value: v.as_ptr(),
            })
            .collect();
        let c_options = ffi::InitOptions {
            font_dirs: dir_ptrs.as_ptr(),
            font_dir_count: dir_ptrs.len(),
            system_fonts: options.system_fonts as u32,
            properties: props.as_ptr(),
            property_count: props.len(),
        };
        let mut out: Vec<ffi::PropertyOut> = (0..REPORT_CAP)
            .map(|_| ffi::PropertyOut {
                key: [0; 64],
                value: [0; 256],
            })
            .collect();
        let mut count = 0usize;
        let mut err = ErrorBuf::new();
        let init = self.t.init.expect("checked in open");
        // SAFETY: every pointer lives until the call returns; `out` has REPORT_CAP entries.
        let rc = unsafe {
            init(
                self.instance,
                &c_options,
                out.as_mut_ptr(),
                REPORT_CAP,
                &mut count,
                &mut err,
            )
        };
        check("init", rc, &mut err)?;
        let mut device = vec![Property::new("abi", "C table v2")];
        for p in out.iter_mut().take(count.min(REPORT_CAP)) {
            let key = fixed_text(&mut p.key);
            if !key.is_empty() {
                device.push(Property::new(key, fixed_text(&mut p.value)));
            }
        }
        Ok(device)
    }

    fn prepare(
        &mut self,
        scene: &Scene,
        width: u32,
        height: u32,
        knobs: &[KnobSetting],
    ) -> Result<(), PluginError> {
        // The worker keeps `scene` alive and unmoved for the whole job, so the C form built
        // on the first prepare serves the dry prepares of the same scene too.
        if self
            .scene
            .as_ref()
            .is_none_or(|c| !std::ptr::eq(c.source, scene))
        {
            let display_list = self.info.input == vgpu_plugin_api::SceneInput::SCENE;
            self.scene = Some(CScene::new(scene, display_list)?);
        }
        self.knob_values(knobs);
        let c = self.scene.as_ref().expect("built above");
        let mut err = ErrorBuf::new();
        let prepare = self.t.prepare.expect("checked in open");
        // SAFETY: the C scene, the Rust scene it points into and the knob values all outlive
        // the call and stay valid until the next prepare.
        let rc = unsafe {
            prepare(
                self.instance,
                &c.scene,
                width,
                height,
                self.knobs.as_ptr(),
                self.knobs.len(),
                &mut err,
            )
        };
        check("prepare", rc, &mut err)?;
        self.size = (width, height);
        Ok(())
    }

    fn render(&mut self) -> Result<(), PluginError> {
        let mut err = ErrorBuf::new();
        let render = self.t.render.expect("checked in open");
        // SAFETY: the instance came from `create`; `err` outlives the call.
        let rc = unsafe { render(self.instance, &mut err) };
        check("render", rc, &mut err)
    }

    fn read_pixels(&mut self) -> Result<Pixels, PluginError> {
        let (w, h) = self.size;
        let mut pixels: *const u8 = std::ptr::null();
        let mut stride = 0usize;
        let mut err = ErrorBuf::new();
        let read = self.t.read_pixels.expect("checked in open");
        // SAFETY: out-pointers to locals.
        let rc = unsafe { read(self.instance, &mut pixels, &mut stride, &mut err) };
        check("read_pixels", rc, &mut err)?;
        let row = w as usize * 4;
        if pixels.is_null() {
            return Err(PluginError::internal("read_pixels gave a NULL pointer"));
        }
        if stride < row {
            return Err(PluginError::internal(format!(
                "read_pixels gave a stride of {stride} bytes for rows of {row}"
            )));
        }
        let mut data = Vec::with_capacity(row * h as usize);
        for y in 0..h as usize {
            // SAFETY: the plugin hands out `h` rows of `stride` bytes (the header's rule).
            let line = unsafe { std::slice::from_raw_parts(pixels.add(y * stride), row) };
            data.extend_from_slice(line);
        }
        Ok(Pixels {
            width: w,
            height: h,
            premultiplied: self.t.alpha == 1,
            format: PixelFormat(self.t.pixel_format as u8),
            data: data.into(),
        })
    }

    fn stats(&self) -> Vec<Counter> {
        let Some(stats) = self.t.stats else {
            return vec![];
        };
        let mut out: Vec<ffi::CounterOut> = (0..REPORT_CAP)
            .map(|_| ffi::CounterOut {
                name: [0; 64],
                value: 0.0,
            })
            .collect();
        let mut count = 0usize;
        let mut err = ErrorBuf::new();
        // SAFETY: `out` has REPORT_CAP entries; out-pointers to locals.
        let rc = unsafe {
            stats(
                self.instance,
                out.as_mut_ptr(),
                REPORT_CAP,
                &mut count,
                &mut err,
            )
        };
        if rc != 0 {
            return vec![];
        }
        out.iter_mut()
            .take(count.min(REPORT_CAP))
            .filter_map(|c| {
                let name = fixed_text(&mut c.name);
                (!name.is_empty()).then(|| Counter::new(name, c.value))
            })
            .collect()
    }
}

impl Drop for CRendererV2 {
    fn drop(&mut self) {
        let destroy = self.t.destroy.expect("checked in open");
        // SAFETY: the instance came from `create` and is destroyed once.
        unsafe { destroy(self.instance) };
    }
}
