//! Why a plugin file was refused: [`LoadError`], and the one line a long loader error is cut to.

use abi_stable::library::LibraryError;
use serde::{Deserialize, Serialize};

/// Why a file was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error, Serialize, Deserialize)]
pub enum LoadError {
    /// Nothing readable at the path (e.g. a dangling symbolic link).
    #[error("no such file (dangling link?)")]
    Missing,
    /// The path is a folder.
    #[error("is a directory, not a shared library")]
    Directory,
    /// The dynamic loader refused it.
    #[error("not a shared library: {detail}")]
    NotSharedLibrary {
        /// The loader's message.
        detail: String,
    },
    /// A shared library without the vgpu root module.
    #[error("not a vgpu plugin: exports neither an abi_stable root module nor vgpu_plugin_entry")]
    NotAPlugin,
    /// Built against another plugin-api version.
    #[error(
        "ABI version mismatch: host speaks plugin-api {expected}, plugin was built against {found}"
    )]
    AbiMismatch {
        /// The host's plugin-api version.
        expected: String,
        /// The plugin's plugin-api version.
        found: String,
    },
    /// A C plugin whose table has a version this host does not read.
    #[error("C ABI version mismatch: host reads vgpu_plugin_v1 and vgpu_plugin_v2 tables (versions 1 and 2), plugin's table is version {found}")]
    CAbiMismatch {
        /// The plugin's table version.
        found: u32,
    },
    /// The library needs a symbol that nothing loaded provides.
    #[error("unresolved symbol `{symbol}`: the library was linked without one of its libraries (e.g. -lcairo)")]
    UnresolvedSymbol {
        /// The symbol the dynamic loader could not bind.
        symbol: String,
    },
    /// A C plugin whose table is malformed.
    #[error("bad C plugin table: {detail}")]
    CTable {
        /// What is wrong.
        detail: String,
    },
    /// Same version number but the types differ.
    #[error("ABI layout mismatch: {detail}")]
    AbiLayout {
        /// The last `Error:` line of abi_stable's report.
        detail: String,
    },
    /// The plugin's factory or `info()` failed.
    #[error("{role} factory failed: {message}")]
    Factory {
        /// `renderer`, `tessellator` or `monitor`.
        role: String,
        /// The plugin's message.
        message: String,
    },
    /// `info()` gave an empty name.
    #[error("plugin reports an empty name")]
    EmptyName,
    /// The root module exports no factory at all.
    #[error("plugin provides no renderer, tessellator or monitor")]
    Empty,
    /// The probe process that loaded it died or hung.
    #[error("crashed while loading: {status}")]
    ProbeFailed {
        /// How it ended (`SIGSEGV`, `timed out after 20 s`, ...).
        status: String,
    },
}

/// The last line of a long abi_stable report that starts with `Error:`, or its last line.
pub(crate) fn essential_line(report: &str) -> String {
    let lines: Vec<&str> = report
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    lines
        .iter()
        .rev()
        .find(|l| l.starts_with("Error:"))
        .or(lines.last())
        .map(|l| l.to_string())
        .unwrap_or_default()
}

pub(crate) fn map_library_error(err: LibraryError) -> LoadError {
    match err {
        LibraryError::OpenError { err, .. } => {
            // dlerror repeats the path; keep what follows it.
            let text = err.to_string();
            let detail = text.rsplit(": ").next().unwrap_or(&text).to_string();
            LoadError::NotSharedLibrary { detail }
        }
        LibraryError::GetSymbolError { .. } => LoadError::NotAPlugin,
        LibraryError::IncompatibleVersionNumber {
            expected_version,
            actual_version,
            ..
        } => LoadError::AbiMismatch {
            expected: expected_version.to_string(),
            found: actual_version.to_string(),
        },
        other => LoadError::AbiLayout {
            detail: essential_line(&other.to_string()),
        },
    }
}
