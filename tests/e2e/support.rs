//! Helpers for driving `host`: locate (and if needed build) the binary and plugins, run
//! commands, read result folders.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// The `host` binary under test.
pub fn host_bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_host"))
}

/// The folder the host and the plugins are built into.
pub fn target_dir() -> PathBuf {
    host_bin().parent().unwrap().to_path_buf()
}

/// Builds every workspace plugin once (a no-op when the README's build already ran).
pub fn ensure_plugins() {
    static BUILT: OnceLock<()> = OnceLock::new();
    BUILT.get_or_init(|| {
        let needed = [
            "libvgpu_resvg.so",
            "libvgpu_fixture_null.so",
            "libvgpu_fixture_faulty.so",
            "libvgpu_lyon.so",
            "libvgpu_libtess2.so",
            "libvgpu_wgpu_tess.so",
            "libvgpu_vello.so",
            "libvgpu_vello_cpu.so",
            "libvgpu_pathfinder.so",
            "libvgpu_pressure.so",
            "libvgpu_fixture_nvtx_inject.so",
        ];
        if needed.iter().all(|n| target_dir().join(n).is_file()) {
            return;
        }
        let mut cmd = Command::new(env!("CARGO"));
        cmd.args(["build", "--workspace"]).current_dir(root());
        if !cfg!(debug_assertions) {
            cmd.arg("--release");
        }
        let status = cmd.status().expect("run cargo build");
        assert!(status.success(), "cargo build --workspace failed");
    });
}

/// A plugin built into the target folder.
pub fn plugin_file(name: &str) -> PathBuf {
    ensure_plugins();
    let p = target_dir().join(format!("lib{name}.so"));
    assert!(p.is_file(), "{} missing", p.display());
    p
}

/// The result of one `host` invocation.
pub struct Run {
    pub output: Output,
    /// The value of `VGPU_E2E_RUN` in its environment (inherited by every process it starts).
    pub tag: String,
}

/// A tag no other run of this test binary has, for `VGPU_E2E_RUN`.
pub fn new_tag() -> String {
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
    format!("{}-{n}", std::process::id())
}

/// Processes still alive whose environment holds `VGPU_E2E_RUN=<tag>`: what a run left behind
/// (zombies excluded: they hold nothing but a pid, and their parent reaps them).
pub fn leftovers(tag: &str) -> Vec<String> {
    let needle = format!("VGPU_E2E_RUN={tag}");
    let mut found = Vec::new();
    for entry in std::fs::read_dir("/proc").unwrap().flatten() {
        let Ok(env) = std::fs::read(entry.path().join("environ")) else {
            continue;
        };
        let tagged = env.split(|&b| b == 0).any(|v| v == needle.as_bytes());
        let stat = std::fs::read_to_string(entry.path().join("stat")).unwrap_or_default();
        let zombie = stat
            .rsplit_once(')')
            .is_some_and(|(_, r)| r.trim_start().starts_with('Z'));
        if tagged && !zombie {
            let cmd = std::fs::read(entry.path().join("cmdline")).unwrap_or_default();
            found.push(format!(
                "{}: {}",
                entry.file_name().to_string_lossy(),
                String::from_utf8_lossy(&cmd).replace('\0', " ")
            ));
        }
    }
    found
}

impl Run {
    /// Asserts that nothing the run started is still alive.
    pub fn assert_nothing_left(&self) {
        let left = leftovers(&self.tag);
        assert!(left.is_empty(), "processes outlived the run: {left:?}");
    }
}

impl Run {
    pub fn stdout(&self) -> String {
        String::from_utf8_lossy(&self.output.stdout).into_owned()
    }
    pub fn stderr(&self) -> String {
        String::from_utf8_lossy(&self.output.stderr).into_owned()
    }
    pub fn code(&self) -> Option<i32> {
        self.output.status.code()
    }
    /// Asserts exit 0 and returns stdout.
    pub fn ok(&self) -> String {
        assert_eq!(
            self.code(),
            Some(0),
            "host failed\nstdout:\n{}\nstderr:\n{}",
            self.stdout(),
            self.stderr()
        );
        self.stdout()
    }
}

/// Runs `host` with `args`, plugin search limited to the workspace plus `plugin_path`.
pub fn host(args: &[&str], plugin_path: Option<&Path>) -> Run {
    ensure_plugins();
    host_with(args, plugin_path, &[])
}

/// [`host`] with extra environment variables.
pub fn host_with(args: &[&str], plugin_path: Option<&Path>, env: &[(&str, &str)]) -> Run {
    ensure_plugins();
    let tag = new_tag();
    let mut cmd = Command::new(host_bin());
    cmd.args(args).current_dir(root()).env("VGPU_E2E_RUN", &tag);
    // A few seconds per run; `sampling::the_host_cost_is_measured_beside_the_results` checks it.
    cmd.env("VGPU_NO_HOST_COST", "1");
    cmd.envs(env.iter().copied());
    match plugin_path {
        Some(p) => cmd.env("VGPU_PLUGIN_PATH", p),
        None => cmd.env_remove("VGPU_PLUGIN_PATH"),
    };
    Run {
        output: cmd.output().expect("run host"),
        tag,
    }
}

/// The single run folder created under `out` (not the `latest` link to it).
pub fn only_run_dir(out: &Path) -> PathBuf {
    let dirs = run_dirs(out);
    assert_eq!(
        dirs.len(),
        1,
        "expected one run folder in {}: {dirs:?}",
        out.display()
    );
    dirs[0].clone()
}

/// The run folders under `out`, oldest first (folders only: not the `latest` link).
pub fn run_dirs(out: &Path) -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(out)
        .map(|d| {
            d.map(|e| e.unwrap())
                .filter(|e| e.file_type().unwrap().is_dir())
                .map(|e| e.path())
                .collect()
        })
        .unwrap_or_default();
    dirs.sort();
    dirs
}

/// Every line of `measurements.jsonl`, parsed.
pub fn rows(run_dir: &Path) -> Vec<serde_json::Value> {
    let text = std::fs::read_to_string(run_dir.join("measurements.jsonl")).unwrap();
    text.lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("bad row {l}: {e}")))
        .collect()
}

/// A scratch folder of scenes: copies of built-in assets plus hand-written files.
pub fn scene_dir(assets: &[&str], extra: &[(&str, &[u8])]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for a in assets {
        std::fs::copy(root().join("assets").join(a), dir.path().join(a)).unwrap();
    }
    for (name, data) in extra {
        std::fs::write(dir.path().join(name), data).unwrap();
    }
    dir
}

/// Builds, once, a copy of the null fixture against plugin-api with its version changed to
/// 0.99.0: a plugin "built against a different plugin-api version". Cached in target/.
pub fn old_abi_plugin() -> PathBuf {
    static BUILT: OnceLock<PathBuf> = OnceLock::new();
    BUILT
        .get_or_init(|| {
            let base = root().join("target/abi-fixture");
            let project = base.join("project");
            let api = project.join("plugin-api");
            let plugin = project.join("plugin");
            std::fs::create_dir_all(api.join("src")).unwrap();
            std::fs::create_dir_all(plugin.join("src")).unwrap();
            for entry in std::fs::read_dir(root().join("plugin-api/src")).unwrap() {
                let p = entry.unwrap().path();
                std::fs::copy(&p, api.join("src").join(p.file_name().unwrap())).unwrap();
            }
            let manifest = std::fs::read_to_string(root().join("plugin-api/Cargo.toml")).unwrap();
            let manifest = manifest
                .replace(
                    &format!("version = \"{}\"", vgpu_plugin_api::ABI_VERSION),
                    "version = \"0.99.0\"",
                )
                .replace("edition.workspace = true", "edition = \"2021\"")
                .replace("license.workspace = true", "")
                .replace("[lints]\nworkspace = true", "");
            std::fs::write(api.join("Cargo.toml"), manifest).unwrap();
            std::fs::copy(
                root().join("tests/fixtures/null/src/lib.rs"),
                plugin.join("src/lib.rs"),
            )
            .unwrap();
            std::fs::write(
                plugin.join("Cargo.toml"),
                "[package]\nname = \"vgpu-fixture-old-abi\"\nversion = \"0.1.0\"\nedition = \"2021\"\n\
                 [lib]\ncrate-type = [\"cdylib\"]\n[dependencies]\n\
                 vgpu-plugin-api = { path = \"../plugin-api\" }\nabi_stable = \"0.11.3\"\n",
            )
            .unwrap();
            std::fs::write(
                project.join("Cargo.toml"),
                "[workspace]\nresolver = \"2\"\nmembers = [\"plugin-api\", \"plugin\"]\n",
            )
            .unwrap();
            // Same dependency versions as the workspace, resolved without the network.
            std::fs::copy(root().join("Cargo.lock"), project.join("Cargo.lock")).unwrap();
            let status = Command::new(env!("CARGO"))
                .args(["build", "--release", "--offline"])
                .current_dir(&project)
                .env("CARGO_TARGET_DIR", base.join("target"))
                .env_remove("RUSTFLAGS")
                .status()
                .expect("run cargo");
            assert!(status.success(), "building the old-ABI fixture failed");
            base.join("target/release/libvgpu_fixture_old_abi.so")
        })
        .clone()
}

/// Reads a PNG written by the host (straight-alpha RGBA8).
pub fn read_png(path: &Path) -> vgpu_host::analyze::image::Rgba {
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())),
    ));
    let mut reader = decoder.read_info().unwrap();
    let mut data = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut data).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgba);
    data.truncate(info.buffer_size());
    vgpu_host::analyze::image::Rgba {
        width: info.width,
        height: info.height,
        data,
    }
}

/// Compiles a C fixture (`source`, relative to the repository) into a shared library named
/// `file_name`, with the C compiler (`CC`, else `cc`), against `plugin-api/include` and with
/// extra `-D` definitions; cached per (source, definitions) under target/c-fixtures/.
pub fn c_library(source: &str, file_name: &str, defines: &[&str]) -> PathBuf {
    static BUILT: std::sync::Mutex<Vec<(String, PathBuf)>> = std::sync::Mutex::new(Vec::new());
    let key = format!("{source} {}", defines.join(" "));
    let mut built = BUILT.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, p)) = built.iter().find(|(k, _)| *k == key) {
        return p.clone();
    }
    let dir = root()
        .join("target/c-fixtures")
        .join(format!("v{}", built.len()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join(file_name);
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let mut cmd = Command::new(&cc);
    cmd.args(["-shared", "-fPIC", "-O2", "-Wall", "-Werror", "-I"])
        .arg(root().join("plugin-api/include"))
        .arg(root().join(source))
        .arg("-o")
        .arg(&out);
    for d in defines {
        cmd.arg(format!("-D{d}"));
    }
    let status = cmd
        .status()
        .unwrap_or_else(|e| panic!("run the C compiler `{cc}`: {e}"));
    assert!(status.success(), "compiling {source} failed");
    built.push((key, out.clone()));
    out
}

/// The C renderer fixture (`tests/fixtures/c-renderer/renderer.c`), built with `defines`.
pub fn c_plugin(defines: &[&str]) -> PathBuf {
    c_library(
        "tests/fixtures/c-renderer/renderer.c",
        "libvgpu_fixture_c_rects.so",
        defines,
    )
}

/// A 20 x 20 scene with one teal square (the fault fixtures choose their fault by file name).
pub const SQUARE: &str = r#"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="20"><rect width="10" height="10" fill="teal"/></svg>"#;

/// What [`conformance`] ran: stdout, the records of `conformance.csv`, the run folder (kept
/// while this lives).
pub struct Conformance {
    pub stdout: String,
    pub recs: Vec<csv::StringRecord>,
    pub dir: PathBuf,
    _out: tempfile::TempDir,
}

/// `host conformance --plugin PLUGIN --corpus <shared resvg suite> EXTRA...`.
pub fn conformance(plugin: &str, extra: &[&str]) -> Conformance {
    let corpus = root().join("../shared/corpus/resvg");
    let out = tempfile::tempdir().unwrap();
    let mut args = vec![
        "conformance",
        "--plugin",
        plugin,
        "--corpus",
        corpus.to_str().unwrap(),
        "--out",
        out.path().to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let stdout = host(&args, None).ok();
    let dir = only_run_dir(out.path());
    let mut r = csv::Reader::from_path(dir.join("conformance.csv")).unwrap();
    Conformance {
        stdout,
        recs: r.records().map(Result::unwrap).collect(),
        dir,
        _out: out,
    }
}
