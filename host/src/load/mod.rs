//! Loading: open a candidate, check its ABI, read what it provides.
//!
//! Each file is opened with `lib_header_from_path` and checked with `init_root_module`, never
//! `RootModule::load_from_file`, which caches one module per type and would hand back the first
//! plugin for every later path. Libraries are never unloaded.

pub mod discover;

pub mod cabi;

pub mod error;

use crate::run::protocol::Probe;
use std::path::{Path, PathBuf};

use abi_stable::library::lib_header_from_path;
use abi_stable::std_types::RResult;
use vgpu_plugin_api::{
    MonitorBox, MonitorInfo, PluginModuleRef, RendererBox, RendererInfo, TessellatorBox,
    TessellatorInfo, ABI_VERSION,
};

use std::io::Read;
use std::process::{Command, Stdio};
use std::time::Duration;

use crate::load::discover::{Origin, PluginCandidate};
use crate::load::error::{map_library_error, LoadError};

/// How long loading one plugin in a probe process may take.
pub const PROBE_TIMEOUT: Duration = Duration::from_secs(20);

/// A file that was refused, with the reason.
#[derive(Debug, Clone)]
pub struct Refusal {
    /// The file.
    pub path: PathBuf,
    /// Where it was found.
    pub origin: Origin,
    /// Why.
    pub error: LoadError,
}

/// A plugin that loaded (in a probe process) and the roles it provides. The host process
/// itself never opens plugin files: a plugin that crashes while loading costs one refusal.
#[derive(Clone)]
pub struct LoadedPlugin {
    /// The file.
    pub path: PathBuf,
    /// Where it was found.
    pub origin: Origin,
    /// Renderer description, if it is one.
    pub renderer: Option<RendererInfo>,
    /// Tessellator description, if it is one.
    pub tessellator: Option<TessellatorInfo>,
    /// Monitor description, if it is one.
    pub monitor: Option<MonitorInfo>,
}

impl std::fmt::Debug for LoadedPlugin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LoadedPlugin")
            .field("path", &self.path)
            .field("renderer", &self.renderer.as_ref().map(|r| r.name.as_str()))
            .field(
                "tessellator",
                &self.tessellator.as_ref().map(|t| t.name.as_str()),
            )
            .finish()
    }
}

/// Checks that a file is a complete ELF object before the dynamic loader maps it: a truncated
/// library maps fine and faults (SIGBUS) on first use of a missing page.
pub fn check_elf(path: &Path) -> Result<(), LoadError> {
    let not = |detail: String| LoadError::NotSharedLibrary { detail };
    let mut f = std::fs::File::open(path).map_err(|e| not(e.to_string()))?;
    let len = f.metadata().map_err(|e| not(e.to_string()))?.len();
    let mut head = [0u8; 64];
    if f.read_exact(&mut head).is_err() || &head[..4] != b"\x7fELF" {
        return Err(not("not an ELF file".into()));
    }
    if head[4] != 2 || head[5] != 1 {
        return Err(not("not a 64-bit little-endian ELF file".into()));
    }
    let u16_at = |o: usize| u16::from_le_bytes([head[o], head[o + 1]]) as u64;
    let u64_at = |o: usize| u64::from_le_bytes(head[o..o + 8].try_into().expect("8 bytes"));
    let (phoff, phentsize, phnum) = (u64_at(32), u16_at(54), u16_at(56));
    let (shoff, shentsize, shnum) = (u64_at(40), u16_at(58), u16_at(60));
    let mut needed = (shoff + shentsize * shnum).max(phoff + phentsize * phnum);
    if phoff + phentsize * phnum <= len && phentsize >= 56 {
        let mut ph = vec![0u8; (phentsize * phnum) as usize];
        use std::io::Seek;
        f.seek(std::io::SeekFrom::Start(phoff))
            .map_err(|e| not(e.to_string()))?;
        f.read_exact(&mut ph).map_err(|e| not(e.to_string()))?;
        for entry in ph.chunks_exact(phentsize as usize) {
            let p_type = u32::from_le_bytes(entry[0..4].try_into().expect("4 bytes"));
            if p_type == 1 {
                let off = u64::from_le_bytes(entry[8..16].try_into().expect("8 bytes"));
                let filesz = u64::from_le_bytes(entry[32..40].try_into().expect("8 bytes"));
                needed = needed.max(off + filesz);
            }
        }
    }
    if needed > len {
        return Err(not(format!(
            "truncated ELF file ({len} bytes, needs {needed})"
        )));
    }
    Ok(())
}

/// An opened plugin: an abi_stable root module, or a C plugin's function table.
#[derive(Clone, Copy)]
pub enum Module {
    /// A Rust plugin.
    Rust(PluginModuleRef),
    /// A C plugin (`plugin-api/include/vgpu_plugin.h`).
    C(crate::load::cabi::CTable),
}

/// Opens a plugin file and checks its ABI: a C plugin's table if it exports
/// `vgpu_plugin_entry`, else the abi_stable root module. Runs only in probe and worker
/// processes.
pub fn open_module(path: &Path) -> Result<Module, LoadError> {
    let meta = std::fs::metadata(path).map_err(|_| LoadError::Missing)?;
    if meta.is_dir() {
        return Err(LoadError::Directory);
    }
    check_elf(path)?;
    if let Some(table) = crate::load::cabi::open(path)? {
        return Ok(Module::C(table));
    }
    open_rust_module(path).map(Module::Rust)
}

/// Opens an abi_stable plugin (after [`open_module`]'s checks).
fn open_rust_module(path: &Path) -> Result<PluginModuleRef, LoadError> {
    let header = lib_header_from_path(path).map_err(map_library_error)?;
    // abi_stable accepts a newer minor version and then fails deep in the layout check; the
    // rule here is stricter and says so plainly: same minor while at 0.x, same major after.
    let found = header.version_strings();
    let found = found.version.to_string();
    if !abi_compatible(ABI_VERSION, &found) {
        return Err(LoadError::AbiMismatch {
            expected: ABI_VERSION.to_string(),
            found,
        });
    }
    header
        .init_root_module::<PluginModuleRef>()
        .map_err(map_library_error)
}

/// Whether a plugin built against plugin-api `found` can be loaded by a host speaking
/// `expected`: same major, and same minor while the major is 0.
pub fn abi_compatible(expected: &str, found: &str) -> bool {
    let parse = |v: &str| -> Option<(u64, u64)> {
        let mut it = v.split('.');
        Some((it.next()?.parse().ok()?, it.next()?.parse().ok()?))
    };
    match (parse(expected), parse(found)) {
        (Some((0, a)), Some((0, b))) => a == b,
        (Some((a, _)), Some((b, _))) => a == b,
        _ => false,
    }
}

/// Creates a renderer instance from a module.
pub fn new_renderer(module: Module) -> Result<Option<RendererBox>, LoadError> {
    let module = match module {
        Module::Rust(m) => m,
        Module::C(table) => return table.new_renderer().map(Some),
    };
    let Some(factory) = module.new_renderer() else {
        return Ok(None);
    };
    match factory() {
        RResult::ROk(r) => Ok(Some(r)),
        RResult::RErr(e) => Err(LoadError::Factory {
            role: "renderer".into(),
            message: e.message.into(),
        }),
    }
}

/// Creates a tessellator instance from a module (C plugins have none).
pub fn new_tessellator(module: Module) -> Result<Option<TessellatorBox>, LoadError> {
    let Module::Rust(module) = module else {
        return Ok(None);
    };
    let Some(factory) = module.new_tessellator() else {
        return Ok(None);
    };
    match factory() {
        RResult::ROk(t) => Ok(Some(t)),
        RResult::RErr(e) => Err(LoadError::Factory {
            role: "tessellator".into(),
            message: e.message.into(),
        }),
    }
}

/// Creates a monitor instance from a module (C plugins have none).
pub fn new_monitor(module: Module) -> Result<Option<MonitorBox>, LoadError> {
    let Module::Rust(module) = module else {
        return Ok(None);
    };
    match module.new_monitor() {
        Some(factory) => factory()
            .into_result()
            .map(Some)
            .map_err(|e| factory_error("monitor", e)),
        None => Ok(None),
    }
}

fn factory_error(role: &'static str, e: vgpu_plugin_api::PluginError) -> LoadError {
    LoadError::Factory {
        role: role.into(),
        message: e.message.into(),
    }
}

/// Opens a plugin and reads the description of every role it provides (in this process:
/// the probe side of [`load`]).
pub fn probe(path: &Path) -> Result<Probe, LoadError> {
    let module = open_module(path)?;
    if let Module::C(table) = module {
        // The table describes the renderer statically; no instance is needed.
        return Ok(Probe {
            renderer: Some(table.info()?),
            tessellator: None,
            monitor: None,
        });
    }
    let renderer = match new_renderer(module)? {
        Some(r) => Some(
            r.info()
                .into_result()
                .map_err(|e| factory_error("renderer", e))?,
        ),
        None => None,
    };
    let tessellator = match new_tessellator(module)? {
        Some(t) => Some(
            t.info()
                .into_result()
                .map_err(|e| factory_error("tessellator", e))?,
        ),
        None => None,
    };
    let monitor = match new_monitor(module)? {
        Some(m) => Some(
            m.info()
                .into_result()
                .map_err(|e| factory_error("monitor", e))?,
        ),
        None => None,
    };
    let names = [
        renderer.as_ref().map(|r| r.name.as_str()),
        tessellator.as_ref().map(|t| t.name.as_str()),
        monitor.as_ref().map(|m| m.name.as_str()),
    ];
    if names.iter().flatten().any(|n| n.trim().is_empty()) {
        return Err(LoadError::EmptyName);
    }
    if renderer.is_none() && tessellator.is_none() && monitor.is_none() {
        return Err(LoadError::Empty);
    }
    Ok(Probe {
        renderer,
        tessellator,
        monitor,
    })
}

/// Loads one candidate in a probe process (`host worker --probe`) and reads what it provides.
pub fn load(candidate: &PluginCandidate) -> Result<LoadedPlugin, LoadError> {
    let meta = std::fs::metadata(&candidate.path).map_err(|_| LoadError::Missing)?;
    if meta.is_dir() {
        return Err(LoadError::Directory);
    }
    let failed = |status: String| LoadError::ProbeFailed { status };
    let exe = std::env::current_exe().map_err(|e| failed(e.to_string()))?;
    let mut cmd = Command::new(exe);
    cmd.args(["worker", "--probe", "--plugin-file"])
        .arg(&candidate.path)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::null());
    if let Some(policy) = crate::run::sandbox::probe_policy(&candidate.path) {
        cmd.arg("--sandbox")
            .arg(serde_json::to_string(&policy).map_err(|e| failed(e.to_string()))?);
    }
    let spawned = crate::run::process::Group::spawn(&mut cmd)
        .map_err(|e| failed(format!("cannot start probe: {e}")))?;
    let mut group = spawned.group;
    let mut stdout = spawned.stdout.expect("piped stdout");
    let reader = std::thread::spawn(move || {
        let mut text = String::new();
        let _ = stdout.read_to_string(&mut text);
        text
    });
    // Wait for the probe itself, then kill its group: a child it forked would hold the pipe.
    let status = match group.wait_exit(PROBE_TIMEOUT) {
        Some(status) => status,
        None => {
            group.kill();
            return Err(failed(format!(
                "timed out after {} s",
                PROBE_TIMEOUT.as_secs()
            )));
        }
    };
    group.kill();
    let text = reader.join().unwrap_or_default();
    let reply: Option<Result<Probe, LoadError>> =
        text.lines().find_map(|l| serde_json::from_str(l).ok());
    match reply {
        Some(Ok(p)) => Ok(LoadedPlugin {
            path: candidate.path.clone(),
            origin: candidate.origin,
            renderer: p.renderer,
            tessellator: p.tessellator,
            monitor: p.monitor,
        }),
        Some(Err(e)) => Err(e),
        None => Err(failed(
            crate::run::process::child::status_from_exit(status).to_string(),
        )),
    }
}

/// Every loaded plugin and every refusal of one discovery pass.
#[derive(Debug, Default)]
pub struct Registry {
    /// Plugins that loaded.
    pub plugins: Vec<LoadedPlugin>,
    /// Files that were refused.
    pub refused: Vec<Refusal>,
}

/// Why `--plugin NAME` did not resolve.
#[derive(Debug, thiserror::Error)]
pub enum SelectError {
    /// No plugin of that name.
    #[error("plugin `{name}` not found (known {role}s: {known})")]
    NotFound {
        /// The name asked for.
        name: String,
        /// `renderer` or `tessellator`.
        role: &'static str,
        /// The names that exist.
        known: String,
    },
    /// Several plugins share the name.
    #[error("plugin name `{name}` is ambiguous: {paths} (pass a path instead)")]
    Ambiguous {
        /// The name asked for.
        name: String,
        /// The files that provide it.
        paths: String,
    },
}

/// Plugin roles a selection looks at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// Renderers.
    Renderer,
    /// Tessellators.
    Tessellator,
}

impl Registry {
    /// Plugins named on the command line, by name (of any role) or path; every renderer and
    /// tessellator when `names` is empty. A plugin is listed once.
    pub fn select_any(&self, names: &[String]) -> Result<Vec<LoadedPlugin>, SelectError> {
        let usable = |p: &&LoadedPlugin| p.renderer.is_some() || p.tessellator.is_some();
        if names.is_empty() {
            return Ok(self.plugins.iter().filter(usable).cloned().collect());
        }
        let mut out: Vec<LoadedPlugin> = Vec::new();
        for name in names {
            let as_path = std::fs::canonicalize(name).ok();
            let hits: Vec<&LoadedPlugin> = self
                .plugins
                .iter()
                .filter(usable)
                .filter(|p| {
                    Registry::name_of(p, Role::Renderer) == Some(name.as_str())
                        || Registry::name_of(p, Role::Tessellator) == Some(name.as_str())
                        || as_path.as_deref() == Some(p.path.as_path())
                })
                .collect();
            match hits.len() {
                0 => {
                    let mut known: Vec<&str> = self
                        .plugins
                        .iter()
                        .flat_map(|p| {
                            [
                                Registry::name_of(p, Role::Renderer),
                                Registry::name_of(p, Role::Tessellator),
                            ]
                        })
                        .flatten()
                        .collect();
                    known.sort();
                    known.dedup();
                    return Err(SelectError::NotFound {
                        name: name.clone(),
                        role: "plugin",
                        known: if known.is_empty() {
                            "none".into()
                        } else {
                            known.join(", ")
                        },
                    });
                }
                1 => {
                    if !out.iter().any(|p| p.path == hits[0].path) {
                        out.push(hits[0].clone());
                    }
                }
                _ => {
                    let paths: Vec<String> =
                        hits.iter().map(|p| p.path.display().to_string()).collect();
                    return Err(SelectError::Ambiguous {
                        name: name.clone(),
                        paths: paths.join(", "),
                    });
                }
            }
        }
        Ok(out)
    }

    /// Loads every candidate, each in its own probe process, in parallel.
    pub fn load_all(candidates: &[PluginCandidate]) -> Registry {
        let mut reg = Registry::default();
        let results: Vec<Result<LoadedPlugin, LoadError>> = std::thread::scope(|s| {
            let handles: Vec<_> = candidates
                .iter()
                .map(|c| s.spawn(move || load(c)))
                .collect();
            handles
                .into_iter()
                .map(|h| {
                    h.join().unwrap_or_else(|_| {
                        Err(LoadError::ProbeFailed {
                            status: "probe thread panicked".into(),
                        })
                    })
                })
                .collect()
        });
        for (c, result) in candidates.iter().zip(results) {
            match result {
                Ok(p) => reg.plugins.push(p),
                Err(error) => reg.refused.push(Refusal {
                    path: c.path.clone(),
                    origin: c.origin,
                    error,
                }),
            }
        }
        reg
    }

    fn name_of(p: &LoadedPlugin, role: Role) -> Option<&str> {
        match role {
            Role::Renderer => p.renderer.as_ref().map(|r| r.name.as_str()),
            Role::Tessellator => p.tessellator.as_ref().map(|t| t.name.as_str()),
        }
    }

    /// Plugins of a role, by name or path; all of them (drop-in and built) when `names` is
    /// empty.
    pub fn select(&self, names: &[String], role: Role) -> Result<Vec<LoadedPlugin>, SelectError> {
        let of_role: Vec<&LoadedPlugin> = self
            .plugins
            .iter()
            .filter(|p| Registry::name_of(p, role).is_some())
            .collect();
        if names.is_empty() {
            return Ok(of_role.into_iter().cloned().collect());
        }
        let mut out = Vec::new();
        for name in names {
            let as_path = std::fs::canonicalize(name).ok();
            let hits: Vec<&&LoadedPlugin> = of_role
                .iter()
                .filter(|p| {
                    Registry::name_of(p, role) == Some(name.as_str())
                        || as_path.as_deref() == Some(p.path.as_path())
                })
                .collect();
            match hits.len() {
                0 => {
                    let mut known: Vec<&str> = of_role
                        .iter()
                        .filter_map(|p| Registry::name_of(p, role))
                        .collect();
                    known.sort();
                    known.dedup();
                    return Err(SelectError::NotFound {
                        name: name.clone(),
                        role: match role {
                            Role::Renderer => "renderer",
                            Role::Tessellator => "tessellator",
                        },
                        known: if known.is_empty() {
                            "none".into()
                        } else {
                            known.join(", ")
                        },
                    });
                }
                1 => out.push((*hits[0]).clone()),
                _ => {
                    let paths: Vec<String> =
                        hits.iter().map(|p| p.path.display().to_string()).collect();
                    return Err(SelectError::Ambiguous {
                        name: name.clone(),
                        paths: paths.join(", "),
                    });
                }
            }
        }
        Ok(out)
    }
}

/// The plugin-api version this host speaks.
pub fn host_abi_version() -> &'static str {
    ABI_VERSION
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::load::error::essential_line;

    #[test]
    fn keeps_the_last_error_line_of_a_long_report() {
        let report = "noise\n  Error: first\nmore noise\n  Error: the real one\ntrailer";
        assert_eq!(essential_line(report), "Error: the real one");
        assert_eq!(essential_line("only\nlines"), "lines");
    }

    #[test]
    fn abi_compatibility_rule() {
        assert!(abi_compatible("0.1.0", "0.1.7"));
        assert!(!abi_compatible("0.1.0", "0.2.0"));
        assert!(!abi_compatible("0.2.0", "0.1.0"));
        assert!(abi_compatible("1.2.0", "1.0.0"));
        assert!(!abi_compatible("1.0.0", "2.0.0"));
        assert!(!abi_compatible("0.1.0", "garbage"));
    }

    #[test]
    fn refuses_text_files_and_folders() {
        let dir = tempfile::tempdir().unwrap();
        let text = dir.path().join("x.so");
        std::fs::write(&text, "not a library").unwrap();
        assert!(matches!(
            open_module(&text),
            Err(LoadError::NotSharedLibrary { .. })
        ));
        let folder = dir.path().join("d.so");
        std::fs::create_dir(&folder).unwrap();
        assert_eq!(open_module(&folder).err(), Some(LoadError::Directory));
        assert_eq!(
            open_module(&dir.path().join("none.so")).err(),
            Some(LoadError::Missing)
        );
    }
}
