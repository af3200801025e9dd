//! Option groups every suite shares: which plugins (and how they are found and confined),
//! which scenes and how they load, a worker's memory limit, `--knob` and `--jobs`.

use std::path::PathBuf;

use anyhow::{bail, Result};
use clap::Args;
use serde::{Deserialize, Serialize};
use vgpu_plugin_api::{InitOptions, Property};

use crate::load::discover::{self, DiscoverOptions};
use crate::load::Registry;
use crate::scene::SceneOptions;

/// A command line that names something that does not exist or cannot be used (an unknown
/// plugin or knob, a missing assets path): exit code 2, as clap's own usage errors.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);

/// Whether `e` is a usage error: ours, a plugin selection that names no plugin, or a knob no
/// plugin has or cannot take.
pub fn is_usage_error(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.is::<UsageError>()
            || c.is::<crate::load::SelectError>()
            || c.is::<crate::run::plan::PlanError>()
    })
}

/// An output size in pixels: 8 to 16384 (the longest side).
pub fn parse_size(s: &str) -> Result<u32, String> {
    let v: u32 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a whole number of pixels"))?;
    if !(8..=16384).contains(&v) {
        return Err(format!("{v} is outside 8..=16384 pixels"));
    }
    Ok(v)
}

/// A count that must be at least 1 (frames, samples, rounds, shapes).
pub fn parse_count(s: &str) -> Result<usize, String> {
    let v: usize = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a whole number"))?;
    if v == 0 {
        return Err("must be at least 1".into());
    }
    Ok(v)
}

/// A time limit in whole seconds: 1 to 86400.
pub fn parse_seconds(s: &str) -> Result<u64, String> {
    let v: u64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a whole number of seconds"))?;
    if !(1..=86_400).contains(&v) {
        return Err(format!("{v} is outside 1..=86400 seconds"));
    }
    Ok(v)
}

/// A finite number greater than 0 (milliseconds, seconds, tolerances, scales).
pub fn parse_positive(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number"))?;
    if !(v.is_finite() && v > 0.0) {
        return Err(format!("{s} must be a finite number greater than 0"));
    }
    Ok(v)
}

/// A share strictly between 0 and 1 (`0.02`; `2%` too).
pub fn parse_share(s: &str) -> Result<f64, String> {
    let v = match s.trim().strip_suffix('%') {
        Some(p) => p.trim().parse::<f64>().map(|v| v / 100.0),
        None => s.trim().parse::<f64>(),
    }
    .map_err(|_| format!("`{s}` is not a share (0.02 or 2%)"))?;
    if !(v > 0.0 && v < 1.0) {
        return Err(format!("{s} is outside 0 < share < 1"));
    }
    Ok(v)
}

/// Where plugins are looked for.
#[derive(Debug, Args)]
pub struct PluginArgs {
    /// Extra folder to search for plugin files (repeatable; `VGPU_PLUGIN_PATH` adds more).
    #[arg(long = "plugin-dir", global = true, value_name = "DIR")]
    pub plugin_dirs: Vec<PathBuf>,
    /// Do not search the workspace's plugins/ and target/ folders.
    #[arg(long, global = true)]
    pub no_workspace_plugins: bool,
    /// Run plugins unconfined: no Landlock sandbox, no network namespace (the run and
    /// `run.json` say so).
    #[arg(long, global = true)]
    pub no_sandbox: bool,
    /// Keep address-space layout randomization in measuring workers (off by default: it
    /// makes timings differ from one worker process to the next).
    #[arg(long, global = true)]
    pub randomize_layout: bool,
}

/// Scene selection shared by commands.
#[derive(Debug, Args, Clone, Serialize, Deserialize)]
pub struct SceneArgs {
    /// SVG file or folder of SVGs (searched recursively; repeatable). Default: the built-in
    /// assets/.
    #[arg(long, value_name = "PATH")]
    pub assets: Vec<PathBuf>,
    /// Folder of fonts for text in scenes (repeatable).
    #[arg(long = "font-dir", value_name = "DIR")]
    pub font_dirs: Vec<PathBuf>,
    /// Do not load the system's fonts.
    #[arg(long)]
    pub no_system_fonts: bool,
    /// GPU backend for GPU renderers (`vulkan`, `gl`, ...; `WGPU_BACKEND` overrides it).
    #[arg(long)]
    #[serde(default)]
    pub backend: Option<String>,
    /// Folder (besides each scene's own) that `<image href>` may read from (repeatable).
    #[arg(long = "resources", value_name = "DIR")]
    pub resource_roots: Vec<PathBuf>,
}

/// A worker memory limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum MemoryLimit {
    /// No limit.
    Off,
    /// Bytes.
    Bytes(u64),
    /// A fraction of the machine's memory.
    Fraction(f64),
}

impl MemoryLimit {
    /// The limit in bytes on this machine.
    pub fn bytes(self, machine_memory: u64) -> Option<u64> {
        match self {
            MemoryLimit::Off => None,
            MemoryLimit::Bytes(b) => Some(b),
            MemoryLimit::Fraction(f) => Some((machine_memory as f64 * f) as u64),
        }
    }
}

pub(crate) fn parse_memory(s: &str) -> Result<MemoryLimit, String> {
    let t = s.trim();
    if t.eq_ignore_ascii_case("off") || t.eq_ignore_ascii_case("none") {
        return Ok(MemoryLimit::Off);
    }
    let bad = || format!("`{s}` is not a size (examples: 512M, 4G, 50%, off)");
    if let Some(p) = t.strip_suffix('%') {
        let v: f64 = p.parse().map_err(|_| bad())?;
        return if v > 0.0 && v <= 100.0 {
            Ok(MemoryLimit::Fraction(v / 100.0))
        } else {
            Err(bad())
        };
    }
    let (num, mult) = match t.char_indices().last().map(|(_, c)| c.to_ascii_uppercase()) {
        Some('K') => (&t[..t.len() - 1], 1u64 << 10),
        Some('M') => (&t[..t.len() - 1], 1 << 20),
        Some('G') => (&t[..t.len() - 1], 1 << 30),
        _ => (t, 1),
    };
    let v: f64 = num.parse().map_err(|_| bad())?;
    if v <= 0.0 || !v.is_finite() {
        return Err(bad());
    }
    Ok(MemoryLimit::Bytes((v * mult as f64) as u64))
}

pub(crate) fn parse_knob(s: &str) -> Result<(String, String), String> {
    let (k, v) = s
        .split_once('=')
        .ok_or_else(|| format!("`{s}` is not NAME=VALUE"))?;
    if k.is_empty() {
        return Err(format!("`{s}` has an empty knob name"));
    }
    Ok((k.to_string(), v.to_string()))
}

pub(crate) fn default_jobs() -> std::num::NonZeroUsize {
    std::thread::available_parallelism().unwrap_or(std::num::NonZeroUsize::MIN)
}

impl PluginArgs {
    fn discover_options(&self, files: Vec<PathBuf>) -> DiscoverOptions {
        DiscoverOptions {
            dirs: self.plugin_dirs.clone(),
            workspace: !self.no_workspace_plugins,
            files,
        }
    }

    /// Discovers and loads; plugin arguments that are paths are loaded explicitly.
    pub fn registry(&self, named: &[String]) -> Registry {
        let files: Vec<PathBuf> = named
            .iter()
            .map(PathBuf::from)
            .filter(|p| p.extension().is_some() && p.exists())
            .collect();
        let candidates = discover::discover(&self.discover_options(files));
        Registry::load_all(&candidates)
    }
}

impl SceneArgs {
    /// The scene roots: as given, or the built-in assets.
    pub fn roots(&self) -> Result<Vec<PathBuf>> {
        if !self.assets.is_empty() {
            for a in &self.assets {
                if !a.exists() {
                    return Err(
                        UsageError(format!("assets path {} does not exist", a.display())).into(),
                    );
                }
            }
            return Ok(self.assets.clone());
        }
        let local = PathBuf::from("assets");
        if local.is_dir() {
            return Ok(vec![local]);
        }
        match discover::workspace_root() {
            Some(root) if root.join("assets").is_dir() => Ok(vec![root.join("assets")]),
            _ => bail!("no assets/ folder here or in the workspace; pass --assets PATH"),
        }
    }

    /// Scene loading options.
    pub fn options(&self) -> SceneOptions {
        SceneOptions {
            font_dirs: self.font_dirs.clone(),
            system_fonts: !self.no_system_fonts,
            resource_roots: self.resource_roots.clone(),
            ..SceneOptions::default()
        }
    }

    /// Options passed to renderers' `init` so they load the same fonts.
    pub fn init_options(&self) -> InitOptions {
        InitOptions {
            font_dirs: self
                .font_dirs
                .iter()
                .map(|d| d.to_string_lossy().into_owned().into())
                .collect(),
            system_fonts: !self.no_system_fonts,
            properties: self
                .backend
                .iter()
                .map(|b| Property::new("backend", b.as_str()))
                .collect::<Vec<Property>>()
                .into(),
        }
    }
}
