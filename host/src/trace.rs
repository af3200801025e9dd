//! NVTX annotations: every stage of every worker is a range named
//! `vgpu-bench: plugin/scene/stage`, and sample boundaries are marks, so Nsight shows the
//! suite's own structure on its timeline. Without an NVIDIA tool attached each call is a no-op
//! through NVTX's injection stub; built without the `nvtx` feature they compile to nothing.
//!
//! Through the `nvtx` crate 1.3 (it builds NVIDIA's header-only NVTX v3 with a C compiler).
//! It has no domains, so the tool's name is the prefix of every message instead.

/// The prefix of every range and mark: the tool's name, as a domain would carry it.
pub const PREFIX: &str = "vgpu-bench: ";

/// Ends its range when dropped.
pub struct Range(());

/// Opens a range `name`.
pub fn range(name: &str) -> Range {
    #[cfg(feature = "nvtx")]
    nvtx::range_push!("{PREFIX}{}", name.replace('\0', " "));
    #[cfg(not(feature = "nvtx"))]
    let _ = name;
    Range(())
}

impl Drop for Range {
    fn drop(&mut self) {
        #[cfg(feature = "nvtx")]
        nvtx::range_pop!();
    }
}

/// A mark `name`.
pub fn mark(name: &str) {
    #[cfg(feature = "nvtx")]
    nvtx::mark!("{PREFIX}{}", name.replace('\0', " "));
    #[cfg(not(feature = "nvtx"))]
    let _ = name;
}
