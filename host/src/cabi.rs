//! C plugins: the versioned function table of `plugin-api/include/vgpu_plugin.h`, adapted to
//! the Rust renderer interface, so that workers measure a C renderer exactly as they measure
//! any other (and its panics-that-are-crashes cost only its worker).
//!
//! Version 1 carries a renderer that takes SVG source. The host checks `abi_version` and
//! `struct_size` before reading anything else, and every function pointer before calling one.

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::Path;

use vgpu_plugin_api::{
    ErrorKind, Feature, Features, InitOptions, KnobSetting, Pixels, PluginError, Property,
    RendererBox, RendererInfo, RendererKind, RendererPlugin, Scene, SceneInput,
};

use crate::load::LoadError;

/// The table version this host reads (`VGPU_C_ABI_VERSION`).
pub const C_ABI_VERSION: u32 = 1;

/// The symbol a C plugin exports.
const ENTRY: &[u8] = b"vgpu_plugin_entry\0";

/// `vgpu_error`.
#[repr(C)]
struct ErrorBuf {
    message: [c_char; 512],
}

impl ErrorBuf {
    fn new() -> Self {
        ErrorBuf { message: [0; 512] }
    }

    fn text(&mut self) -> String {
        // A plugin may fill the buffer without a terminator.
        let last = self.message.len() - 1;
        self.message[last] = 0;
        // SAFETY: NUL-terminated within the buffer (just ensured).
        unsafe { CStr::from_ptr(self.message.as_ptr()) }
            .to_string_lossy()
            .into_owned()
    }
}

/// `vgpu_plugin_v1`.
#[repr(C)]
struct PluginV1 {
    abi_version: u32,
    struct_size: u32,
    name: *const c_char,
    version: *const c_char,
    kind: u32,
    features: *const c_char,
    create: Option<unsafe extern "C" fn() -> *mut c_void>,
    destroy: Option<unsafe extern "C" fn(*mut c_void)>,
    init: Option<unsafe extern "C" fn(*mut c_void, *mut ErrorBuf) -> c_int>,
    prepare: Option<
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
    render: Option<unsafe extern "C" fn(*mut c_void, *mut ErrorBuf) -> c_int>,
    read_pixels: Option<
        unsafe extern "C" fn(*mut c_void, *mut u8, usize, *mut c_int, *mut ErrorBuf) -> c_int,
    >,
}

/// A checked C plugin table. Libraries are never unloaded, so it lives as long as the process.
#[derive(Clone, Copy)]
pub struct CTable(&'static PluginV1);

// SAFETY: the table is immutable static data of a library that is never unloaded.
unsafe impl Send for CTable {}
// SAFETY: as above.
unsafe impl Sync for CTable {}

impl std::fmt::Debug for CTable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CTable")
            .field("abi_version", &self.0.abi_version)
            .finish_non_exhaustive()
    }
}

/// The C table of `path`, or `None` when the library does not export `vgpu_plugin_entry` (or
/// does not open: the abi_stable loader then gives the reason).
pub fn open(path: &Path) -> Result<Option<CTable>, LoadError> {
    // SAFETY: loading a library runs its initialisers; plugins are trusted this far, and this
    // runs only in probe and worker processes.
    let Ok(lib) = (unsafe { libloading::Library::new(path) }) else {
        return Ok(None);
    };
    type Entry = unsafe extern "C" fn() -> *const PluginV1;
    // SAFETY: the symbol's type is the one the header declares.
    let entry: Entry = match unsafe { lib.get::<Entry>(ENTRY) } {
        Ok(sym) => *sym,
        Err(_) => return Ok(None),
    };
    // Never unloaded: the table and its functions stay valid.
    std::mem::forget(lib);
    // SAFETY: the plugin's entry point, declared without arguments.
    let table = unsafe { entry() };
    if table.is_null() {
        return Err(LoadError::CTable {
            detail: "vgpu_plugin_entry returned NULL".into(),
        });
    }
    // SAFETY: non-null; the first two fields exist in every version.
    let (version, size) = unsafe { ((*table).abi_version, (*table).struct_size) };
    if version != C_ABI_VERSION {
        return Err(LoadError::CAbiMismatch {
            expected: C_ABI_VERSION,
            found: version,
        });
    }
    let needed = std::mem::size_of::<PluginV1>();
    if (size as usize) < needed {
        return Err(LoadError::CTable {
            detail: format!("struct_size is {size} bytes; version 1 has {needed}"),
        });
    }
    // SAFETY: the version and size say the whole v1 table is there.
    let t: &'static PluginV1 = unsafe { &*table };
    let missing = [
        ("create", t.create.is_none()),
        ("destroy", t.destroy.is_none()),
        ("init", t.init.is_none()),
        ("prepare", t.prepare.is_none()),
        ("render", t.render.is_none()),
        ("read_pixels", t.read_pixels.is_none()),
    ];
    if let Some((name, _)) = missing.iter().find(|m| m.1) {
        return Err(LoadError::CTable {
            detail: format!("`{name}` is NULL"),
        });
    }
    Ok(Some(CTable(t)))
}

/// A C string field, or `None` when it is NULL.
fn text(p: *const c_char) -> Option<String> {
    // SAFETY: non-null strings in the table are NUL-terminated static data (the header's rule).
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

impl CTable {
    /// The renderer's description.
    pub fn info(&self) -> Result<RendererInfo, LoadError> {
        let t = self.0;
        let name = text(t.name).unwrap_or_default();
        if name.trim().is_empty() {
            return Err(LoadError::EmptyName);
        }
        let mut features = Features::default();
        let list = text(t.features).unwrap_or_default();
        for f in list.split([' ', ',', '\t', '\n']).filter(|f| !f.is_empty()) {
            let feature = Feature::from_name(f).ok_or_else(|| LoadError::CTable {
                detail: format!("unknown feature `{f}` in `features`"),
            })?;
            features.insert(feature);
        }
        let kind = match t.kind {
            0 => RendererKind::CPU,
            1 => RendererKind::GPU,
            k => {
                return Err(LoadError::CTable {
                    detail: format!("unknown kind {k}"),
                })
            }
        };
        Ok(RendererInfo {
            name: name.into(),
            version: text(t.version).unwrap_or_default().into(),
            kind,
            input: SceneInput::SVG,
            features,
            knobs: Default::default(),
        })
    }

    /// A new renderer instance behind the same boxed interface as a Rust plugin's.
    pub fn new_renderer(&self) -> Result<RendererBox, LoadError> {
        let info = self.info()?;
        let create = self.0.create.expect("checked in open");
        // SAFETY: the plugin's constructor.
        let instance = unsafe { create() };
        if instance.is_null() {
            return Err(LoadError::Factory {
                role: "renderer".into(),
                message: "create() returned NULL".into(),
            });
        }
        Ok(vgpu_plugin_api::GuardedRenderer::boxed(CRenderer {
            t: self.0,
            instance,
            info,
            size: (0, 0),
        }))
    }
}

/// One C renderer instance.
struct CRenderer {
    t: &'static PluginV1,
    instance: *mut c_void,
    info: RendererInfo,
    size: (u32, u32),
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

impl RendererPlugin for CRenderer {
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
        let base = CString::new(scene.base_dir.as_str().replace('\0', "")).expect("NULs removed");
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
            data: data.into(),
        })
    }
}

impl Drop for CRenderer {
    fn drop(&mut self) {
        let destroy = self.t.destroy.expect("checked in open");
        // SAFETY: the instance came from `create` and is destroyed once.
        unsafe { destroy(self.instance) };
    }
}
