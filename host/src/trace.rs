//! NVTX annotations: every stage of every worker is a range named `plugin/scene/stage` in the
//! NVTX domain `vgpu-bench`, and sample boundaries are marks, so Nsight shows the suite's own
//! structure on its timeline. Without an NVIDIA tool attached each call is a no-op through
//! NVTX's injection stub; built without the `nvtx` feature they compile to nothing.
//!
//! NVTX v3 is header-only C; `build.rs` compiles `nvtx/shim.c` against NVIDIA's headers in
//! `host/nvtx/include` (Apache-2.0 WITH LLVM-exception, see `host/nvtx/LICENSE`).

/// The tool's NVTX domain.
pub const DOMAIN: &str = "vgpu-bench";

#[cfg(feature = "nvtx")]
mod ffi {
    use std::ffi::{c_char, c_int, c_void, CString};
    use std::sync::OnceLock;

    extern "C" {
        fn vgpu_nvtx_domain_create(name: *const c_char) -> *mut c_void;
        fn vgpu_nvtx_range_push(domain: *mut c_void, message: *const c_char) -> c_int;
        fn vgpu_nvtx_range_pop(domain: *mut c_void) -> c_int;
        fn vgpu_nvtx_mark(domain: *mut c_void, message: *const c_char);
    }

    /// The domain handle (NVTX owns it; it lives as long as the process).
    fn domain() -> *mut c_void {
        static HANDLE: OnceLock<usize> = OnceLock::new();
        *HANDLE.get_or_init(|| {
            let name = CString::new(super::DOMAIN).expect("no NUL in the domain name");
            // SAFETY: a valid NUL-terminated string; NVTX copies what it keeps.
            unsafe { vgpu_nvtx_domain_create(name.as_ptr()) as usize }
        }) as *mut c_void
    }

    fn text(s: &str) -> CString {
        CString::new(s.replace('\0', " ")).expect("NULs replaced")
    }

    pub fn push(message: &str) {
        let m = text(message);
        // SAFETY: the handle came from NVTX; the message is NUL-terminated and outlives the call.
        unsafe { vgpu_nvtx_range_push(domain(), m.as_ptr()) };
    }

    pub fn pop() {
        // SAFETY: the handle came from NVTX.
        unsafe { vgpu_nvtx_range_pop(domain()) };
    }

    pub fn mark(message: &str) {
        let m = text(message);
        // SAFETY: as in `push`.
        unsafe { vgpu_nvtx_mark(domain(), m.as_ptr()) };
    }
}

/// Ends its range when dropped.
pub struct Range(());

/// Opens a range `name` in the tool's domain.
pub fn range(name: &str) -> Range {
    #[cfg(feature = "nvtx")]
    ffi::push(name);
    #[cfg(not(feature = "nvtx"))]
    let _ = name;
    Range(())
}

impl Drop for Range {
    fn drop(&mut self) {
        #[cfg(feature = "nvtx")]
        ffi::pop();
    }
}

/// A mark `name` in the tool's domain.
pub fn mark(name: &str) {
    #[cfg(feature = "nvtx")]
    ffi::mark(name);
    #[cfg(not(feature = "nvtx"))]
    let _ = name;
}
