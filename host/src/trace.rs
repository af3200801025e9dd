//! NVTX annotations: every stage of every worker is a range named `plugin/scene/stage`, and
//! sample boundaries are marks, so Nsight shows the suite's own structure on its timeline.
//! Without an NVIDIA tool attached each call is a no-op through NVTX's injection stub; built
//! without the `nvtx` feature they compile to nothing.

/// Ends its range when dropped.
pub struct Range(());

/// Opens a range `vgpu-bench:<name>` (the prefix stands in for a domain: nvtx 1.3 has only
/// the default one).
pub fn range(name: &str) -> Range {
    #[cfg(feature = "nvtx")]
    nvtx::range_push!("vgpu-bench:{}", name);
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

/// A mark `vgpu-bench:<name>`.
pub fn mark(name: &str) {
    #[cfg(feature = "nvtx")]
    nvtx::mark!("vgpu-bench:{}", name);
    #[cfg(not(feature = "nvtx"))]
    let _ = name;
}
