//! `host list`: what is found, and what is refused with which reason.

use crate::support::{host, old_abi_plugin, plugin_file, root};

#[test]
fn list_shows_bundled_renderer_and_hides_fixtures() {
    let out = host(&["list"], None).ok();
    assert!(out.contains("resvg"), "{out}");
    assert!(out.contains("libvgpu_resvg.so"), "{out}");
    assert!(!out.contains("fixture"), "fixtures must stay hidden: {out}");
}

#[test]
fn list_verbose_shows_features_and_knobs() {
    let out = host(&["list", "-v"], None).ok();
    assert!(out.contains("resvg features: fill:nonzero"), "{out}");
    assert!(out.contains("knob anti_alias = on (on/off)"), "{out}");
    // The renderers the thesis compared, and their successors, with what they draw.
    assert!(out.contains("knob aa = area (area/msaa8/msaa16)"), "{out}");
    assert!(out.contains("knob threads = 0 (0/1/2/4/8)"), "{out}");
    assert!(out.contains("knob pipeline = u8 (u8/f32)"), "{out}");
    let features = |name: &str| {
        out.lines()
            .find(|l| l.starts_with(&format!("{name} features: ")))
            .unwrap_or_else(|| panic!("no features line for {name}: {out}"))
            .to_string()
    };
    assert!(features("vello").contains("mask"));
    assert!(!features("vello").contains("no-anti-alias"));
    assert!(features("vello-cpu").contains("no-anti-alias"));
    let pathfinder = features("pathfinder");
    assert!(pathfinder.contains("paint:linear-gradient") && pathfinder.contains("clip-path"));
    assert!(!pathfinder.contains("paint:radial-gradient") && !pathfinder.contains("mask"));
}

fn system_library() -> std::path::PathBuf {
    let candidates = [
        "/lib/x86_64-linux-gnu/libz.so.1",
        "/usr/lib/x86_64-linux-gnu/libz.so.1",
        "/lib/aarch64-linux-gnu/libz.so.1",
        "/usr/lib/aarch64-linux-gnu/libz.so.1",
        "/lib/x86_64-linux-gnu/libm.so.6",
        "/usr/lib/x86_64-linux-gnu/libm.so.6",
        "/lib/aarch64-linux-gnu/libm.so.6",
        "/usr/lib/aarch64-linux-gnu/libm.so.6",
    ];
    candidates
        .iter()
        .map(std::path::PathBuf::from)
        .find(|p| p.is_file())
        .expect("a system shared library to copy")
}

#[test]
fn list_refuses_bad_files_each_with_one_line() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("x.so"), "this is a text file\n").unwrap();
    std::fs::copy(system_library(), dir.path().join("libsystem.so")).unwrap();
    std::fs::copy(old_abi_plugin(), dir.path().join("libold_abi.so")).unwrap();
    let run = host(&["list"], Some(dir.path()));
    let out = run.ok();
    let line = |name: &str| {
        out.lines()
            .find(|l| l.starts_with("refused: ") && l.contains(name))
            .unwrap_or_else(|| panic!("no refusal line for {name}:\n{out}"))
            .to_string()
    };
    assert!(line("x.so").contains("not a shared library"), "{out}");
    assert!(
        line("libsystem.so").ends_with(
            "not a vgpu plugin: exports neither an abi_stable root module nor vgpu_plugin_entry"
        ),
        "{out}"
    );
    let abi = line("libold_abi.so");
    assert!(
        abi.ends_with(
            "ABI version mismatch: host speaks plugin-api 0.2.0, plugin was built against 0.99.0"
        ),
        "{abi}"
    );
    for l in out.lines().filter(|l| l.starts_with("refused: ")) {
        assert!(l.len() < 300, "refusal should be one short line: {l}");
    }
    // The healthy plugin is still listed.
    assert!(out.contains("libvgpu_resvg.so"), "{out}");
}

#[test]
fn each_file_loads_as_its_own_plugin() {
    // Regression guard for RootModule::load_from_file, which caches one module per type and
    // would report the first plugin for every later file.
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        plugin_file("vgpu_fixture_null"),
        dir.path().join("libnull.so"),
    )
    .unwrap();
    let out = host(&["list"], Some(dir.path())).ok();
    let names: Vec<&str> = out
        .lines()
        .filter(|l| l.contains(".so"))
        // Piped, tables are ASCII: `| name | role | ... |`.
        .filter_map(|l| l.split('|').nth(1))
        .map(str::trim)
        .collect();
    assert!(names.contains(&"null"), "{out}");
    assert!(names.contains(&"resvg"), "{out}");
}

#[test]
fn help_text_matches_snapshot() {
    let out = host(&["--help"], None).ok();
    let snapshot = root().join("tests/snapshots/help.txt");
    if std::env::var_os("VGPU_UPDATE_SNAPSHOTS").is_some() {
        std::fs::create_dir_all(snapshot.parent().unwrap()).unwrap();
        std::fs::write(&snapshot, &out).unwrap();
    }
    let expected = std::fs::read_to_string(&snapshot)
        .expect("tests/snapshots/help.txt missing: run with VGPU_UPDATE_SNAPSHOTS=1");
    assert_eq!(
        out, expected,
        "help changed: rerun with VGPU_UPDATE_SNAPSHOTS=1 if intended"
    );
}

#[test]
fn the_authors_guide_lists_every_feature_as_the_code_names_it() {
    let path = root().join("plugin-api/README.md");
    let text = std::fs::read_to_string(&path).unwrap();
    let (begin, end) = ("<!-- features:begin -->\n", "<!-- features:end -->");
    let start = text.find(begin).expect("features:begin marker") + begin.len();
    let stop = text.find(end).expect("features:end marker");
    let table = vgpu_plugin_api::Feature::markdown_table();
    if std::env::var_os("VGPU_UPDATE_SNAPSHOTS").is_some() {
        let updated = format!("{}{table}{}", &text[..start], &text[stop..]);
        std::fs::write(&path, updated).unwrap();
        return;
    }
    assert_eq!(
        &text[start..stop],
        table,
        "plugin-api/README.md's feature table is stale: rerun with VGPU_UPDATE_SNAPSHOTS=1"
    );
}

#[test]
fn exit_codes_say_how_a_command_ended() {
    // Usage errors are clap's: 2, with the flag named.
    let r = host(&["run", "--no-such-flag"], None);
    assert_eq!(r.code(), Some(2), "{}", r.stderr());
    assert!(r.stderr().contains("--no-such-flag"), "{}", r.stderr());
    // So are names of things that do not exist: 2, one line after `host:`.
    let r = host(&["scenes", "--assets", "/no/such/folder"], None);
    assert_eq!(r.code(), Some(2), "{}", r.stderr());
    assert!(r.stderr().starts_with("host: "), "{}", r.stderr());
    // An error that stops a command: 1, one line after `host:`.
    let empty = tempfile::tempdir().unwrap();
    let dir = empty.path().to_str().unwrap();
    let r = host(&["compare", dir, dir], None);
    assert_eq!(r.code(), Some(1), "{}", r.stderr());
    assert!(r.stderr().starts_with("host: "), "{}", r.stderr());
}
