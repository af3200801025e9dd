//! The workers' sandbox: a worker runs third-party code, so before it loads its plugin it
//! confines itself with Landlock (files it may read and write, no TCP, no signals or abstract
//! sockets outside its domain) and, where the kernel lets it, leaves the network in a network
//! namespace of its own.
//!
//! The allowance is what a renderer needs and no more (`README.md`, "The sandbox"):
//! - read: the system's software (`/usr`, `/lib*`, `/opt`, the Nix and Guix stores), the few
//!   `/etc` files the loader, fontconfig and the GPU drivers read, `/sys`, the worker's own
//!   `/proc/<pid>` and `/proc/{cpuinfo,meminfo,stat,loadavg,driver}`, the plugin's folder, the
//!   run's scene, resource and font folders, `LD_LIBRARY_PATH` and the Vulkan/EGL driver files
//!   named in the environment;
//! - read and write: the worker's image folder and temp dir, the GPU shader caches (Mesa's,
//!   NVIDIA's), `/dev/null`, `/dev/zero`, `/dev/full`, `/dev/{u,}random`, `/dev/shm`, and the
//!   GPU device nodes (`/dev/dri`, `/dev/nvidia*`, `/dev/kfd`, `/dev/dxg`);
//! - monitor workers also read all of `/proc`: they watch other processes.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

/// What one worker may touch; sent to it as JSON (`host worker --sandbox`).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Policy {
    /// Read (and execute) beneath these.
    pub read: Vec<PathBuf>,
    /// Read, write, create and remove beneath these (device nodes included).
    pub write: Vec<PathBuf>,
}

/// The run's sandbox setting.
#[derive(Clone, Debug)]
pub enum Setting {
    /// Workers are confined with this base policy (the per-worker folders are added).
    On(Policy),
    /// `--no-sandbox`.
    Off,
    /// A profiler injects itself into the workers (this variable names its library): it talks
    /// to its daemon through files, shared memory and sockets no fixed allowance can name.
    Profiled(&'static str),
    /// The kernel has no Landlock.
    Unavailable,
}

impl Setting {
    /// The setting for a run: on where the kernel has Landlock, unless `disabled` or a
    /// profiler is attached.
    pub fn for_run(
        disabled: bool,
        scenes: &[PathBuf],
        options: &crate::scene::SceneOptions,
    ) -> Setting {
        if disabled {
            return Setting::Off;
        }
        if let Some(var) = profiler() {
            return Setting::Profiled(var);
        }
        if kernel_abi().is_none() {
            return Setting::Unavailable;
        }
        let mut policy = base_policy(options.system_fonts);
        for s in scenes {
            if let Some(dir) = s.parent() {
                policy.read.push(dir.to_path_buf());
            }
        }
        policy.read.extend(options.resource_roots.iter().cloned());
        policy.read.extend(options.font_dirs.iter().cloned());
        policy.read = collapse(policy.read);
        Setting::On(policy)
    }

    /// One line for the terminal and `run.json`.
    pub fn describe(&self) -> String {
        match self {
            Setting::On(_) => format!(
                "on (Landlock ABI {}: files, TCP, signals and abstract sockets; network namespace where the kernel allows)",
                kernel_abi().unwrap_or(0)
            ),
            Setting::Off => "off (--no-sandbox): plugins run with everything the user can reach".into(),
            Setting::Profiled(var) => format!(
                "off (a profiler is attached: {var} is set): plugins run with everything the user can reach"
            ),
            Setting::Unavailable => "unavailable (kernel): Landlock is not enabled, plugins run unconfined".into(),
        }
    }

    /// One word for rows: `off` or `unavailable` (a sandboxed worker says what it enforces).
    pub fn short(&self) -> &'static str {
        match self {
            Setting::On(_) => "on",
            Setting::Off => "off",
            Setting::Profiled(_) => "off (profiler)",
            Setting::Unavailable => "unavailable (kernel)",
        }
    }

    /// The policy, when on.
    pub fn policy(&self) -> Option<&Policy> {
        match self {
            Setting::On(p) => Some(p),
            _ => None,
        }
    }
}

static DISABLED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Turns the sandbox off for this process's workers and probes (`--no-sandbox`).
pub fn disable() {
    DISABLED.store(true, std::sync::atomic::Ordering::SeqCst);
}

/// Whether `--no-sandbox` was given.
pub fn disabled() -> bool {
    DISABLED.load(std::sync::atomic::Ordering::SeqCst)
}

/// The policy of a load probe for `plugin` (it reads the plugin and writes nothing), when the
/// sandbox is on.
pub fn probe_policy(plugin: &Path) -> Option<Policy> {
    if disabled() || profiler().is_some() || kernel_abi().is_none() {
        return None;
    }
    static BASE: std::sync::OnceLock<Policy> = std::sync::OnceLock::new();
    Some(BASE.get_or_init(|| base_policy(false)).with(plugin, &[]))
}

/// The variable naming a profiler's injection library (NVTX or CUDA), when one is set.
fn profiler() -> Option<&'static str> {
    [
        "NVTX_INJECTION64_PATH",
        "NVTX_INJECTION32_PATH",
        "CUDA_INJECTION64_PATH",
    ]
    .into_iter()
    .find(|v| std::env::var_os(v).is_some_and(|p| !p.is_empty()))
}

/// The paths with those beneath another one left out (a rule covers what is beneath it).
fn collapse(mut paths: Vec<PathBuf>) -> Vec<PathBuf> {
    paths.sort();
    let mut kept: Vec<PathBuf> = Vec::with_capacity(paths.len());
    for p in paths {
        if !kept.last().is_some_and(|k| p.starts_with(k)) {
            kept.push(p);
        }
    }
    kept
}

/// The kernel's Landlock ABI version, or `None` without Landlock.
pub fn kernel_abi() -> Option<i32> {
    const LANDLOCK_CREATE_RULESET_VERSION: libc::c_uint = 1;
    // SAFETY: the version query takes no ruleset attribute.
    let v = unsafe {
        libc::syscall(
            libc::SYS_landlock_create_ruleset,
            std::ptr::null::<libc::c_void>(),
            0usize,
            LANDLOCK_CREATE_RULESET_VERSION,
        )
    };
    (v > 0).then_some(v as i32)
}

fn home() -> Option<PathBuf> {
    std::env::var_os("HOME")
        .filter(|h| !h.is_empty())
        .map(PathBuf::from)
}

fn cache_home() -> Option<PathBuf> {
    std::env::var_os("XDG_CACHE_HOME")
        .filter(|h| !h.is_empty())
        .map(PathBuf::from)
        .or_else(|| home().map(|h| h.join(".cache")))
}

/// Paths named in colon-separated environment variables.
fn env_paths(names: &[&str]) -> Vec<PathBuf> {
    names
        .iter()
        .filter_map(std::env::var_os)
        .flat_map(|v| std::env::split_paths(&v).collect::<Vec<_>>())
        .filter(|p| p.is_absolute())
        .collect()
}

/// What every worker may touch, whatever the run.
pub fn base_policy(system_fonts: bool) -> Policy {
    let mut read: Vec<PathBuf> = [
        "/usr",
        "/lib",
        "/lib32",
        "/lib64",
        "/libx32",
        "/opt",
        "/nix/store",
        "/gnu/store",
        "/etc/ld.so.cache",
        "/etc/ld.so.conf",
        "/etc/ld.so.conf.d",
        "/etc/alternatives",
        "/etc/fonts",
        "/etc/vulkan",
        "/etc/glvnd",
        "/etc/OpenCL",
        "/etc/drirc",
        "/etc/nvidia",
        "/etc/xdg",
        "/etc/passwd",
        "/etc/group",
        "/etc/nsswitch.conf",
        "/etc/localtime",
        "/etc/machine-id",
        "/var/cache/fontconfig",
        "/sys",
        "/proc/self",
        "/proc/cpuinfo",
        "/proc/meminfo",
        "/proc/stat",
        "/proc/loadavg",
        "/proc/driver",
    ]
    .iter()
    .map(PathBuf::from)
    .collect();
    let mut write: Vec<PathBuf> = [
        "/dev/null",
        "/dev/zero",
        "/dev/full",
        "/dev/random",
        "/dev/urandom",
        "/dev/shm",
        "/dev/dri",
        "/dev/kfd",
        "/dev/dxg",
    ]
    .iter()
    .map(PathBuf::from)
    .collect();
    if let Ok(dev) = std::fs::read_dir("/dev") {
        for e in dev.flatten() {
            if e.file_name().to_string_lossy().starts_with("nvidia") {
                write.push(e.path());
            }
        }
    }
    read.extend(env_paths(&[
        "LD_LIBRARY_PATH",
        "LD_PRELOAD",
        "VK_ICD_FILENAMES",
        "VK_DRIVER_FILES",
        "VK_ADD_DRIVER_FILES",
        "VK_LAYER_PATH",
        "VK_ADD_LAYER_PATH",
        "__EGL_VENDOR_LIBRARY_FILENAMES",
        "__EGL_VENDOR_LIBRARY_DIRS",
        "LIBGL_DRIVERS_PATH",
        "XDG_DATA_DIRS",
    ]));
    if let Ok(exe) = std::env::current_exe() {
        read.push(exe);
    }
    if let Some(h) = home() {
        read.extend([
            h.join(".local/share/vulkan"),
            h.join(".config/vulkan"),
            h.join(".drirc"),
        ]);
        if system_fonts {
            read.extend([
                h.join(".local/share/fonts"),
                h.join(".fonts"),
                h.join(".config/fontconfig"),
            ]);
        }
    }
    // Shader caches: created here when their driver is present, so a sandboxed worker keeps
    // the cache an unconfined one would have (the cold frame depends on it).
    write.extend(env_paths(&["MESA_SHADER_CACHE_DIR", "MESA_GLSL_CACHE_DIR"]));
    if let Some(cache) = cache_home() {
        read.push(cache.join("fontconfig"));
        let mesa = Path::new("/usr/share/vulkan/icd.d").exists()
            || Path::new("/usr/lib/x86_64-linux-gnu/dri").exists()
            || Path::new("/usr/lib64/dri").exists()
            || Path::new("/usr/lib/dri").exists();
        let nvidia = Path::new("/dev/nvidiactl").exists();
        let mut caches = Vec::new();
        if mesa {
            caches.extend(["mesa_shader_cache", "mesa_shader_cache_db"].map(|d| cache.join(d)));
        }
        if nvidia {
            caches.push(cache.join("nvidia"));
            if let Some(h) = home() {
                caches.push(h.join(".nv"));
            }
        }
        for c in caches {
            if std::fs::create_dir_all(&c).is_ok() {
                write.push(c);
            }
        }
    }
    Policy { read, write }
}

impl Policy {
    /// This policy for a monitor worker: it also reads all of `/proc`.
    pub fn for_monitor(&self) -> Policy {
        let mut p = self.clone();
        p.read.push("/proc".into());
        p
    }

    /// This policy plus the plugin's folder, and folders it may write.
    pub fn with(&self, plugin: &Path, write: &[&Path]) -> Policy {
        let mut p = self.clone();
        if let Some(dir) = plugin.parent() {
            p.read.push(dir.to_path_buf());
        }
        p.read.push(plugin.to_path_buf());
        p.write.extend(write.iter().map(|w| w.to_path_buf()));
        p
    }

    /// Whether `path` lies beneath a folder this policy lets the worker read (or write).
    pub fn readable(&self, path: &Path) -> bool {
        self.read
            .iter()
            .chain(&self.write)
            .any(|r| path.starts_with(r))
    }

    /// Whether `path` lies beneath a folder this policy lets the worker write.
    pub fn writable(&self, path: &Path) -> bool {
        self.write.iter().any(|r| path.starts_with(r))
    }
}

/// Confines the calling process (call it first thing, before any thread starts): a network
/// namespace where possible, then Landlock. Returns what was enforced, for the rows'
/// `sandbox` property.
pub fn enter(policy: &Policy) -> Result<String, String> {
    use landlock::{
        Access, AccessFs, AccessNet, CompatLevel, Compatible, Ruleset, RulesetAttr,
        RulesetCreatedAttr, RulesetStatus, Scope, ABI,
    };
    let netns = leave_network();
    let abi = ABI::V6;
    let fail = |e: landlock::RulesetError| format!("cannot set up Landlock: {e}");
    let status = Ruleset::default()
        .set_compatibility(CompatLevel::BestEffort)
        .handle_access(AccessFs::from_all(abi))
        .map_err(fail)?
        .handle_access(AccessNet::from_all(abi))
        .map_err(fail)?
        .scope(Scope::from_all(abi))
        .map_err(fail)?
        .create()
        .map_err(fail)?
        .add_rules(landlock::path_beneath_rules(
            &policy.read,
            AccessFs::from_read(abi),
        ))
        .map_err(fail)?
        .add_rules(landlock::path_beneath_rules(
            &policy.write,
            AccessFs::from_all(abi),
        ))
        .map_err(fail)?
        .restrict_self()
        .map_err(fail)?;
    let abi_now = kernel_abi().unwrap_or(0);
    let landlock = match status.ruleset {
        RulesetStatus::FullyEnforced => format!("landlock ABI {abi_now}"),
        RulesetStatus::PartiallyEnforced => format!("landlock ABI {abi_now} (partial)"),
        RulesetStatus::NotEnforced => return Err("unavailable (kernel)".into()),
    };
    Ok(match netns {
        Some(how) => format!("{landlock}, network namespace ({how})"),
        None => format!("{landlock}, TCP denied"),
    })
}

/// Moves the process into a network namespace of its own (only a down loopback): directly
/// with `CAP_SYS_ADMIN`, else inside a user namespace that maps the user to itself. Returns
/// how, or `None` where the kernel refuses both (Landlock still denies TCP).
fn leave_network() -> Option<&'static str> {
    // SAFETY: unshare and getuid/getgid have no memory preconditions.
    unsafe {
        if libc::unshare(libc::CLONE_NEWNET) == 0 {
            return Some("privileged");
        }
        let (uid, gid) = (libc::getuid(), libc::getgid());
        if libc::unshare(libc::CLONE_NEWUSER | libc::CLONE_NEWNET) != 0 {
            return None;
        }
        let _ = std::fs::write("/proc/self/setgroups", "deny");
        let _ = std::fs::write("/proc/self/uid_map", format!("{uid} {uid} 1"));
        let _ = std::fs::write("/proc/self/gid_map", format!("{gid} {gid} 1"));
    }
    Some("user namespace")
}

/// When a failed job's message says the plugin was refused a file or the network, what the
/// sandbox denied it: `denied reading /etc/shadow`. A refusal the host itself would also get
/// (the file is unreadable to the user too) is not the sandbox's doing and is not named.
pub fn explain(message: &str, policy: &Policy) -> Option<String> {
    let lower = message.to_ascii_lowercase();
    if lower.contains("network is unreachable")
        || lower.contains("network unreachable")
        || (lower.contains("connect") && lower.contains("permission denied"))
    {
        return Some("denied the network".into());
    }
    if !lower.contains("permission denied")
        && !lower.contains("eacces")
        && !lower.contains("os error 13")
    {
        return None;
    }
    let path = message
        .split(|c: char| c.is_whitespace() || matches!(c, '\'' | '"' | '`' | ',' | '(' | ')'))
        .map(|t| t.trim_end_matches([':', '.', ';']))
        .filter(|t| t.starts_with('/'))
        .map(PathBuf::from)
        .find(|p| p.exists() || p.parent().is_some_and(Path::exists))?;
    let writing = policy.readable(&path)
        || ["creat", "writ", "open for writing", "o_wronly", "o_rdwr"]
            .iter()
            .any(|w| lower.contains(w));
    if writing {
        if policy.writable(&path) || !host_can_write(&path) {
            return None;
        }
        return Some(format!("denied writing {}", path.display()));
    }
    if policy.readable(&path) || std::fs::File::open(&path).is_err() {
        return None;
    }
    Some(format!("denied reading {}", path.display()))
}

/// Whether the host (unconfined) may write at `path`.
fn host_can_write(path: &Path) -> bool {
    let target = if path.exists() {
        path
    } else {
        match path.parent() {
            Some(p) => p,
            None => return false,
        }
    };
    let Ok(c) = std::ffi::CString::new(target.as_os_str().as_encoded_bytes()) else {
        return false;
    };
    // SAFETY: a valid C string.
    unsafe { libc::access(c.as_ptr(), libc::W_OK) == 0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nested_folders_collapse_into_their_parent() {
        let c = collapse(
            ["/a/b", "/a", "/b/c", "/a/b/c", "/ab"]
                .map(PathBuf::from)
                .to_vec(),
        );
        assert_eq!(c, ["/a", "/ab", "/b/c"].map(PathBuf::from).to_vec());
    }

    #[test]
    fn denials_name_the_path_and_the_direction() {
        let policy = Policy {
            read: vec!["/usr".into()],
            write: vec!["/tmp/out".into()],
        };
        let e = explain(
            "cannot open /etc/hostname: Permission denied (os error 13)",
            &policy,
        );
        assert_eq!(e.as_deref(), Some("denied reading /etc/hostname"));
        let e = explain(
            "cannot create /usr/vgpu-x: Permission denied (os error 13)",
            &policy,
        );
        // The host itself (root in CI) may or may not write /usr; a refusal both would get is
        // not the sandbox's.
        if host_can_write(Path::new("/usr")) {
            assert_eq!(e.as_deref(), Some("denied writing /usr/vgpu-x"));
        }
        assert_eq!(
            explain(
                "connect 127.0.0.1:9: Network is unreachable (os error 101)",
                &policy
            )
            .as_deref(),
            Some("denied the network")
        );
        assert_eq!(explain("deliberate error in render", &policy), None);
        assert_eq!(
            explain("cannot create /tmp/out/x: Permission denied", &policy),
            None,
            "allowed paths are not the sandbox's refusals"
        );
    }
}
