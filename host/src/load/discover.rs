//! Discovery: which files might be plugins. Nothing is loaded here.
//!
//! Searched, in order: every folder in `VGPU_PLUGIN_PATH`, the `--plugin-dir` folders, the
//! workspace's `plugins/` drop-in folder, and the workspace's `target/release` and
//! `target/debug` outputs. Paths are canonicalized and each file is listed once.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// File-name prefix of the test fixtures built into `target/`: hidden from discovery there.
pub const FIXTURE_PREFIX: &str = "libvgpu_fixture_";

/// Where a candidate was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Origin {
    /// A folder in `VGPU_PLUGIN_PATH` or `--plugin-dir`.
    SearchPath,
    /// The `plugins/` drop-in folder.
    DropIn,
    /// A workspace build output (`target/release`, `target/debug`).
    Build,
    /// Named on the command line by path.
    Explicit,
}

/// A file that may be a plugin.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PluginCandidate {
    /// Canonical path (the path as given when it cannot be canonicalized, e.g. a dangling link).
    pub path: PathBuf,
    /// Where it was found.
    pub origin: Origin,
}

/// Options for discovery.
#[derive(Clone, Debug, Default)]
pub struct DiscoverOptions {
    /// Extra folders to search (`--plugin-dir`).
    pub dirs: Vec<PathBuf>,
    /// Whether the workspace folders are searched (off in tests that want isolation).
    pub workspace: bool,
    /// Plugin files named explicitly.
    pub files: Vec<PathBuf>,
}

/// A renderer of the workspace built from system packages (`plugins/<dir>/plugin.conf`,
/// compiled by `host/contrib/build-system-plugins.sh` into `plugins/libvgpu_<name>.so`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SystemPlugin {
    /// The plugin's name.
    pub name: String,
    /// The Debian packages it needs (its `apt` line).
    pub apt: String,
    /// Whether its library is in `plugins/`.
    pub built: bool,
}

/// The system-package renderers of the workspace, by name.
pub fn system_plugins() -> Vec<SystemPlugin> {
    let Some(root) = workspace_root() else {
        return vec![];
    };
    let plugins = root.join("plugins");
    let Ok(entries) = std::fs::read_dir(&plugins) else {
        return vec![];
    };
    let mut out: Vec<SystemPlugin> = entries
        .filter_map(|e| std::fs::read_to_string(e.ok()?.path().join("plugin.conf")).ok())
        .filter_map(|text| {
            let get = |key: &str| {
                text.lines().find_map(|l| {
                    let (k, v) = l.split_once('=')?;
                    (k.trim() == key).then(|| v.trim().to_string())
                })
            };
            let name = get("name")?;
            Some(SystemPlugin {
                built: plugins.join(format!("libvgpu_{name}.so")).is_file(),
                apt: get("apt").unwrap_or_default(),
                name,
            })
        })
        .collect();
    out.sort_by(|a, b| a.name.cmp(&b.name));
    out
}

/// The workspace root, when the host runs from a build of it.
pub fn workspace_root() -> Option<PathBuf> {
    // The binary lives in <root>/target/<profile>/host.
    let exe = std::env::current_exe().ok()?;
    let from_exe = exe.parent()?.parent()?.parent()?.to_path_buf();
    if from_exe.join("Cargo.toml").is_file() && from_exe.join("plugins").is_dir() {
        return Some(from_exe);
    }
    let built = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()?
        .to_path_buf();
    built.join("plugins").is_dir().then_some(built)
}

/// Whether a file name looks like a shared library.
fn is_library_name(name: &str) -> bool {
    name.ends_with(".so") || name.ends_with(".dylib") || name.ends_with(".dll")
}

/// Lists the candidates.
pub fn discover(options: &DiscoverOptions) -> Vec<PluginCandidate> {
    let mut dirs: Vec<(PathBuf, Origin)> = Vec::new();
    if let Some(paths) = std::env::var_os("VGPU_PLUGIN_PATH") {
        dirs.extend(std::env::split_paths(&paths).map(|p| (p, Origin::SearchPath)));
    }
    dirs.extend(options.dirs.iter().map(|d| (d.clone(), Origin::SearchPath)));
    if options.workspace {
        if let Some(root) = workspace_root() {
            dirs.push((root.join("plugins"), Origin::DropIn));
            dirs.push((root.join("target/release"), Origin::Build));
            dirs.push((root.join("target/debug"), Origin::Build));
        }
    }
    let mut seen = BTreeSet::new();
    let mut out = Vec::new();
    let mut push = |path: PathBuf, origin: Origin, out: &mut Vec<PluginCandidate>| {
        let path = std::fs::canonicalize(&path).unwrap_or(path);
        if seen.insert(path.clone()) {
            out.push(PluginCandidate { path, origin });
        }
    };
    for file in &options.files {
        push(file.clone(), Origin::Explicit, &mut out);
    }
    for (dir, origin) in dirs {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        let mut names: Vec<PathBuf> = entries
            .filter_map(Result::ok)
            .map(|e| e.path())
            .filter(|p| {
                p.file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(is_library_name)
            })
            .collect();
        names.sort();
        for path in names {
            let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
            if origin == Origin::Build && name.starts_with(FIXTURE_PREFIX) {
                continue;
            }
            push(path, origin, &mut out);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_libraries_once_and_skips_other_files() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("a.so"), b"x").unwrap();
        std::fs::write(dir.path().join("notes.txt"), b"x").unwrap();
        std::fs::create_dir(dir.path().join("d.so")).unwrap();
        let options = DiscoverOptions {
            dirs: vec![dir.path().to_path_buf(), dir.path().to_path_buf()],
            workspace: false,
            files: vec![],
        };
        let found = discover(&options);
        let names: Vec<_> = found
            .iter()
            .map(|c| c.path.file_name().unwrap().to_str().unwrap().to_string())
            .collect();
        assert_eq!(names, vec!["a.so", "d.so"]);
    }
}
