//! C plugins: the versioned function tables of `plugin-api/include/vgpu_plugin.h`, adapted to
//! the Rust renderer interface, so that workers measure a C renderer exactly as they measure
//! any other (and its panics-that-are-crashes cost only its worker).
//!
//! Version 1 carries a renderer that takes SVG source; version 2 adds the display list (as C
//! structs, built by the private `scene` module), init options, knobs, counters, device
//! properties, an error from `create` and a declared pixel format. The host checks
//! `abi_version` and `struct_size` before reading anything else, and every function pointer
//! before calling one.

mod ffi;
mod renderer;
mod scene;

use std::ffi::{c_char, CStr};
use std::path::Path;

use vgpu_plugin_api::{
    Feature, Features, KnobKind, KnobSpec, PixelFormat, RendererBox, RendererInfo, RendererKind,
    SceneInput,
};

use crate::load::error::LoadError;

/// The table versions this host reads (`VGPU_C_ABI_V1`, `VGPU_C_ABI_VERSION`).
pub const C_ABI_VERSIONS: [u32; 2] = [1, 2];

/// The symbol a C plugin exports.
const ENTRY: &[u8] = b"vgpu_plugin_entry\0";

/// A checked C plugin table. Libraries are never unloaded, so it lives as long as the process.
#[derive(Clone, Copy)]
pub struct CTable(Table);

#[derive(Clone, Copy)]
enum Table {
    V1(&'static ffi::PluginV1),
    V2(&'static ffi::PluginV2),
}

// SAFETY: the table is immutable static data of a library that is never unloaded.
unsafe impl Send for CTable {}
// SAFETY: as above.
unsafe impl Sync for CTable {}

impl std::fmt::Debug for CTable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let version = match self.0 {
            Table::V1(_) => 1,
            Table::V2(_) => 2,
        };
        f.debug_struct("CTable")
            .field("abi_version", &version)
            .finish_non_exhaustive()
    }
}

/// The symbol named in a dynamic loader's "undefined symbol" message.
fn undefined_symbol(message: &str) -> Option<String> {
    let rest = message.split("undefined symbol: ").nth(1)?;
    Some(
        rest.split([',', ' ', '\n', '\t'])
            .next()
            .unwrap_or(rest)
            .to_string(),
    )
}

/// The C table of `path`, or `None` when the library does not export `vgpu_plugin_entry` (or
/// does not open for another reason: the abi_stable loader then gives it).
///
/// The library is opened with every symbol bound at once (`RTLD_NOW`), so a plugin linked
/// without one of its libraries is refused here, naming the symbol, instead of dying in
/// every job.
pub fn open(path: &Path) -> Result<Option<CTable>, LoadError> {
    use libloading::os::unix::{Library, RTLD_LOCAL, RTLD_NOW};
    // SAFETY: loading a library runs its initialisers; plugins are trusted this far, and this
    // runs only in probe and worker processes.
    let lib = match unsafe { Library::open(Some(path), RTLD_NOW | RTLD_LOCAL) } {
        Ok(lib) => lib,
        Err(e) => {
            return match undefined_symbol(&e.to_string()) {
                Some(symbol) => Err(LoadError::UnresolvedSymbol { symbol }),
                None => Ok(None),
            }
        }
    };
    type Entry = unsafe extern "C" fn() -> *const u32;
    // SAFETY: the symbol's type is the one the header declares (a pointer to a table that
    // starts with two u32s).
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
    let (version, size) = unsafe { (*table, *table.add(1)) };
    let short = |needed: usize| LoadError::CTable {
        detail: format!("struct_size is {size} bytes; version {version} has {needed}"),
    };
    let table = match version {
        1 => {
            let needed = std::mem::size_of::<ffi::PluginV1>();
            if (size as usize) < needed {
                return Err(short(needed));
            }
            // SAFETY: the version and size say the whole v1 table is there.
            let t: &'static ffi::PluginV1 = unsafe { &*(table as *const ffi::PluginV1) };
            null_function(&[
                ("create", t.create.is_none()),
                ("destroy", t.destroy.is_none()),
                ("init", t.init.is_none()),
                ("prepare", t.prepare.is_none()),
                ("render", t.render.is_none()),
                ("read_pixels", t.read_pixels.is_none()),
            ])?;
            Table::V1(t)
        }
        2 => {
            let needed = std::mem::size_of::<ffi::PluginV2>();
            if (size as usize) < needed {
                return Err(short(needed));
            }
            // SAFETY: the version and size say the whole v2 table is there.
            let t: &'static ffi::PluginV2 = unsafe { &*(table as *const ffi::PluginV2) };
            null_function(&[
                ("create", t.create.is_none()),
                ("destroy", t.destroy.is_none()),
                ("init", t.init.is_none()),
                ("prepare", t.prepare.is_none()),
                ("render", t.render.is_none()),
                ("read_pixels", t.read_pixels.is_none()),
            ])?;
            Table::V2(t)
        }
        found => return Err(LoadError::CAbiMismatch { found }),
    };
    let table = CTable(table);
    // Everything `info` reads is checked here, once, so a bad table is one refusal line.
    table.info()?;
    Ok(Some(table))
}

fn null_function(missing: &[(&str, bool)]) -> Result<(), LoadError> {
    match missing.iter().find(|m| m.1) {
        Some((name, _)) => Err(LoadError::CTable {
            detail: format!("`{name}` is NULL"),
        }),
        None => Ok(()),
    }
}

/// A C string field, or `None` when it is NULL.
fn text(p: *const c_char) -> Option<String> {
    // SAFETY: non-null strings in the table are NUL-terminated static data (the header's rule).
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

/// A C array field as a slice (empty when NULL).
///
/// # Safety
/// `p` must point to `n` valid values for the life of the process (static table data).
unsafe fn slice<T>(p: *const T, n: usize) -> &'static [T] {
    if p.is_null() || n == 0 {
        &[]
    } else {
        // SAFETY: the caller's promise.
        unsafe { std::slice::from_raw_parts(p, n) }
    }
}

/// Parses a space-separated feature list, naming every unknown name at once.
fn parse_features(list: &str, input: SceneInput) -> Result<Features, LoadError> {
    let mut features = Features::default();
    let mut unknown = Vec::new();
    for f in list.split([' ', ',', '\t', '\n']).filter(|f| !f.is_empty()) {
        match Feature::from_name(f) {
            Some(feature) => features.insert(feature),
            None => unknown.push(format!("`{f}`")),
        }
    }
    if !unknown.is_empty() {
        let known: Vec<String> = Feature::all().map(|f| f.name()).collect();
        return Err(LoadError::CTable {
            detail: format!(
                "unknown feature{} {} in `features` (known: {})",
                if unknown.len() > 1 { "s" } else { "" },
                unknown.join(", "),
                known.join(" ")
            ),
        });
    }
    // The C display list carries no patterns and no filter parameters.
    if input == SceneInput::SCENE {
        let carried: Vec<String> = features
            .iter()
            .filter(|f| *f == Feature::PATTERN || f.name().starts_with("filter:"))
            .map(|f| format!("`{}`", f.name()))
            .collect();
        if !carried.is_empty() {
            return Err(LoadError::CTable {
                detail: format!(
                    "a display-list C plugin cannot declare {}: the C display list carries no patterns or filters (take SVG input to draw them)",
                    carried.join(", ")
                ),
            });
        }
    }
    Ok(features)
}

fn kind(k: u32) -> Result<RendererKind, LoadError> {
    match k {
        0 => Ok(RendererKind::CPU),
        1 => Ok(RendererKind::GPU),
        k => Err(LoadError::CTable {
            detail: format!("unknown kind {k}"),
        }),
    }
}

/// A C knob declaration as a plugin-api knob.
fn knob(k: &ffi::KnobSpec) -> Result<KnobSpec, LoadError> {
    let name = text(k.name).unwrap_or_default();
    let bad = |why: String| LoadError::CTable {
        detail: format!("knob `{name}`: {why}"),
    };
    if name.is_empty() {
        return Err(LoadError::CTable {
            detail: "a knob has no name".into(),
        });
    }
    let kind = match k.kind {
        0 => KnobKind::Bool {
            default: k.default_value != 0.0,
        },
        1 => {
            // SAFETY: the header's rule: `int_choice_count` values, static.
            let choices = unsafe { slice(k.int_choices, k.int_choice_count) }.to_vec();
            let default = k.default_value as i64;
            if !choices.is_empty() && !choices.contains(&default) {
                return Err(bad(format!("default {default} is not one of its choices")));
            }
            KnobKind::Int {
                choices: choices.into(),
                default,
            }
        }
        2 => {
            if !(k.min <= k.default_value && k.default_value <= k.max) {
                return Err(bad(format!(
                    "default {} is outside {} ..= {}",
                    k.default_value, k.min, k.max
                )));
            }
            KnobKind::Float {
                min: k.min,
                max: k.max,
                default: k.default_value,
                log_scale: k.log_scale != 0,
            }
        }
        3 => {
            // SAFETY: as above, `choice_count` static strings.
            let choices: Vec<_> = unsafe { slice(k.choices, k.choice_count) }
                .iter()
                .map(|c| text(*c).unwrap_or_default().into())
                .collect();
            let default = k.default_value as u32;
            if (default as usize) >= choices.len() {
                return Err(bad(format!(
                    "default index {default} but {} choices",
                    choices.len()
                )));
            }
            KnobKind::Choice {
                choices: choices.into(),
                default,
            }
        }
        other => return Err(bad(format!("unknown kind {other}"))),
    };
    Ok(KnobSpec {
        name: name.clone().into(),
        doc: text(k.doc).unwrap_or_default().into(),
        kind,
    })
}

impl CTable {
    /// The renderer's description.
    pub fn info(&self) -> Result<RendererInfo, LoadError> {
        let (name, version, k, input, features, knobs) = match self.0 {
            Table::V1(t) => (
                t.name,
                t.version,
                t.kind,
                SceneInput::SVG,
                t.features,
                vec![],
            ),
            Table::V2(t) => {
                let input = match t.input {
                    0 => SceneInput::SCENE,
                    1 => SceneInput::SVG,
                    i => {
                        return Err(LoadError::CTable {
                            detail: format!("unknown input {i}"),
                        })
                    }
                };
                // SAFETY: the header's rule: `knob_count` static specs.
                let specs = unsafe { slice(t.knobs, t.knob_count) };
                let knobs = specs.iter().map(knob).collect::<Result<Vec<_>, _>>()?;
                if PixelFormat(t.pixel_format as u8).name() == "unknown" || t.pixel_format > 1 {
                    return Err(LoadError::CTable {
                        detail: format!("unknown pixel_format {}", t.pixel_format),
                    });
                }
                if t.alpha > 1 {
                    return Err(LoadError::CTable {
                        detail: format!("unknown alpha {}", t.alpha),
                    });
                }
                (t.name, t.version, t.kind, input, t.features, knobs)
            }
        };
        let name = text(name).unwrap_or_default();
        if name.trim().is_empty() {
            return Err(LoadError::EmptyName);
        }
        Ok(RendererInfo {
            name: name.into(),
            version: text(version).unwrap_or_default().into(),
            kind: kind(k)?,
            input,
            features: parse_features(&text(features).unwrap_or_default(), input)?,
            knobs: knobs.into(),
        })
    }

    /// A new renderer instance behind the same boxed interface as a Rust plugin's.
    pub fn new_renderer(&self) -> Result<RendererBox, LoadError> {
        let info = self.info()?;
        match self.0 {
            Table::V1(t) => renderer::v1(t, info),
            Table::V2(t) => renderer::v2(t, info),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn undefined_symbols_are_named() {
        assert_eq!(
            undefined_symbol("/p/libx.so: undefined symbol: rsvg_handle_new_from_data"),
            Some("rsvg_handle_new_from_data".into())
        );
        assert_eq!(undefined_symbol("/p/libx.so: file too short"), None);
    }

    #[test]
    fn every_unknown_feature_is_named_at_once() {
        let err = parse_features("fill stroke gradient:linear", SceneInput::SVG).unwrap_err();
        let text = err.to_string();
        assert!(
            text.contains("unknown features `fill`, `gradient:linear` in `features`"),
            "{text}"
        );
        assert!(text.contains("fill:nonzero"), "{text}");
        assert!(parse_features("fill:nonzero stroke", SceneInput::SVG).is_ok());
    }

    #[test]
    fn display_list_plugins_cannot_declare_patterns_or_filters() {
        let err = parse_features(
            "fill:nonzero pattern filter:feGaussianBlur",
            SceneInput::SCENE,
        )
        .unwrap_err()
        .to_string();
        assert!(err.contains("`pattern`, `filter:feGaussianBlur`"), "{err}");
        assert!(parse_features("pattern", SceneInput::SVG).is_ok());
    }
}
