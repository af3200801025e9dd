//! Scene loading: read an SVG once, parse it with usvg, lower it to the ABI display list and
//! record which features it uses.
//!
//! Only what is drawn is lowered, so a definition nothing references (an unused `<filter>` or
//! `<mask>` in `<defs>`) is not a feature of the scene.

pub mod lower;
pub mod profile;

use crate::scene::lower::{tiny_skia_identity, Lowerer};

pub mod generate;
mod drawn;

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use abi_stable::std_types::RString;
use vgpu_plugin_api as api;

/// Largest SVG file read, in bytes.
pub const MAX_FILE_BYTES: u64 = 64 << 20;

/// Largest decompressed size of an `.svgz`, in bytes.
pub const MAX_DECOMPRESSED_BYTES: u64 = 256 << 20;

/// Largest canvas side accepted, in CSS pixels (the raster size is set by `--size` anyway).
pub const MAX_CANVAS_SIDE: f32 = 1.0e6;

/// Most path segments (verbs) a scene may have.
pub const MAX_SEGMENTS: usize = 4_000_000;

/// Largest side of the raster an `<image>` is lowered to, in pixels.
pub const MAX_IMAGE_SIDE: u32 = 4096;

/// Why a scene could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The file could not be read.
    #[error("cannot read file: {0}")]
    Read(#[from] std::io::Error),
    /// The file is empty.
    #[error("empty file")]
    Empty,
    /// The file is larger than [`MAX_FILE_BYTES`].
    #[error("file is {0} bytes, over the {MAX_FILE_BYTES}-byte limit")]
    TooLarge(u64),
    /// usvg refused the document.
    #[error("cannot parse SVG: {0}")]
    Parse(String),
    /// The canvas size is absurd.
    #[error("canvas size {0} x {1} is outside 0 < side <= {MAX_CANVAS_SIDE}")]
    BadSize(f32, f32),
    /// The gzip stream is broken or decompresses past [`MAX_DECOMPRESSED_BYTES`].
    #[error("cannot decompress .svgz: {0}")]
    Gzip(String),
    /// More path segments than [`MAX_SEGMENTS`].
    #[error("scene has {0} path segments, over the {MAX_SEGMENTS}-segment limit")]
    TooManySegments(usize),
}

/// Options for loading scenes.
#[derive(Clone, Debug, Default)]
pub struct SceneOptions {
    /// Folders of font files used to convert text to paths.
    pub font_dirs: Vec<PathBuf>,
    /// Whether system fonts are loaded too.
    pub system_fonts: bool,
    /// Folders besides each scene's own folder that `<image href>` may read from.
    pub resource_roots: Vec<PathBuf>,
    /// Generic font families: (`serif` | `sans-serif` | `cursive` | `fantasy` | `monospace`,
    /// family name).
    pub generic_families: Vec<(String, String)>,
}

/// Sets generic families on a font database.
pub fn set_generic_families(db: &mut usvg::fontdb::Database, families: &[(String, String)]) {
    for (generic, family) in families {
        match generic.as_str() {
            "serif" => db.set_serif_family(family.as_str()),
            "sans-serif" => db.set_sans_serif_family(family.as_str()),
            "cursive" => db.set_cursive_family(family.as_str()),
            "fantasy" => db.set_fantasy_family(family.as_str()),
            "monospace" => db.set_monospace_family(family.as_str()),
            _ => {}
        }
    }
}

/// A font database shared by every scene of a run.
pub fn font_database(options: &SceneOptions) -> Arc<usvg::fontdb::Database> {
    let mut db = usvg::fontdb::Database::new();
    if options.system_fonts {
        db.load_system_fonts();
    }
    for dir in &options.font_dirs {
        db.load_fonts_dir(dir);
    }
    set_generic_families(&mut db, &options.generic_families);
    fill_missing_generics(&mut db);
    Arc::new(db)
}

/// Maps each CSS generic family whose font is not installed (fontdb's defaults are Arial,
/// Times New Roman, ...: absent on most Linux systems, where text would silently vanish) to
/// an installed one ([`api::generic_family_fallbacks`]).
pub fn fill_missing_generics(db: &mut usvg::fontdb::Database) {
    use usvg::fontdb::Family;
    let family = |g: &str| match g {
        "serif" => Family::Serif,
        "sans-serif" => Family::SansSerif,
        "monospace" => Family::Monospace,
        "cursive" => Family::Cursive,
        _ => Family::Fantasy,
    };
    let remap = api::missing_generic_families(
        |g| db.family_name(&family(g)).to_string(),
        |f| {
            db.faces()
                .any(|face| face.families.iter().any(|(n, _)| n == f))
        },
    );
    let pairs: Vec<(String, String)> = remap
        .into_iter()
        .map(|(g, f)| (g.to_string(), f.to_string()))
        .collect();
    set_generic_families(db, &pairs);
}

/// A loaded and lowered scene.
#[derive(Debug)]
pub struct LoadedScene {
    /// The scene in ABI form.
    pub scene: api::Scene,
    /// Time to parse the SVG with usvg, in nanoseconds (none for a generated scene, built
    /// straight as a display list).
    pub parse_ns: Option<u64>,
    /// Time to lower the usvg tree to the display list, in nanoseconds.
    pub lower_ns: Option<u64>,
}

/// The folder of the scene at `path` (relative references resolve against it) and the folders
/// it may read from: that one first, then `extra_roots`.
pub(crate) fn folders(path: &Path, extra_roots: &[PathBuf]) -> (PathBuf, Vec<PathBuf>) {
    let base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut roots = vec![base_dir.clone()];
    roots.extend(extra_roots.iter().cloned());
    (base_dir, roots)
}

/// The fields of a scene that say where it came from.
pub(crate) struct Source {
    pub(crate) file_name: RString,
    pub(crate) base_dir: RString,
    pub(crate) resource_roots: abi_stable::std_types::RVec<RString>,
}

impl Source {
    /// For the scene at `path`, with [`folders`]' answer.
    pub(crate) fn of(path: &Path, base_dir: &Path, roots: &[PathBuf]) -> Source {
        let text = |p: &Path| RString::from(p.to_string_lossy().into_owned());
        Source {
            file_name: RString::from(
                path.file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default(),
            ),
            base_dir: text(base_dir),
            resource_roots: roots.iter().map(|r| text(r)).collect(),
        }
    }
}

/// A generated scene, built straight as its display list (the scene its SVG text at `path`
/// would load as, without its `svg`): no parse or lowering time.
pub fn generated_scene(
    o: &generate::GenerateOptions,
    path: &Path,
    extra_roots: &[PathBuf],
) -> LoadedScene {
    LoadedScene {
        scene: drawn::scene(&generate::drawing(o), path, extra_roots),
        parse_ns: None,
        lower_ns: None,
    }
}

/// Decompresses gzip data, refusing more than [`MAX_DECOMPRESSED_BYTES`] (a gzip bomb).
pub fn gunzip(data: &[u8]) -> Result<Vec<u8>, SceneError> {
    use std::io::Read;
    let mut out = Vec::new();
    flate2::read::GzDecoder::new(data)
        .take(MAX_DECOMPRESSED_BYTES + 1)
        .read_to_end(&mut out)
        .map_err(|e| SceneError::Gzip(e.to_string()))?;
    if out.len() as u64 > MAX_DECOMPRESSED_BYTES {
        return Err(SceneError::Gzip(format!(
            "decompresses past the {MAX_DECOMPRESSED_BYTES}-byte limit"
        )));
    }
    Ok(out)
}

/// An image resolver that reads only files inside `roots`; anything else is skipped, with a
/// warning on stderr when `warn` (scenes warn once, when they are loaded).
pub fn confined_resolver(roots: Vec<PathBuf>, warn: bool) -> usvg::ImageHrefResolver<'static> {
    let default = usvg::ImageHrefResolver::default_string_resolver();
    usvg::ImageHrefResolver {
        resolve_data: usvg::ImageHrefResolver::default_data_resolver(),
        resolve_string: Box::new(move |href: &str, opts: &usvg::Options| {
            let base = opts.resources_dir.clone().unwrap_or_default();
            match api::resolve_resource(href, &base, &roots) {
                Some(real) => default(real.to_str()?, opts),
                None => {
                    if warn {
                        crate::errln!(
                        "host: image `{href}` is outside the scene's resource folders; not read"
                    );
                    }
                    None
                }
            }
        }),
    }
}

/// Reads, parses and lowers one SVG file.
pub fn load(path: &Path, fontdb: &Arc<usvg::fontdb::Database>) -> Result<LoadedScene, SceneError> {
    load_with(path, fontdb, &[])
}

/// [`load`], with extra folders images may be read from.
pub fn load_with(
    path: &Path,
    fontdb: &Arc<usvg::fontdb::Database>,
    extra_roots: &[PathBuf],
) -> Result<LoadedScene, SceneError> {
    let len = std::fs::metadata(path)?.len();
    if len > MAX_FILE_BYTES {
        return Err(SceneError::TooLarge(len));
    }
    load_data(path, std::fs::read(path)?, fontdb, extra_roots)
}

/// [`load_with`] on `data`, the contents of the file at `path` (already in memory: a
/// generated scene is parsed as it is written, not read back).
pub fn load_data(
    path: &Path,
    mut data: Vec<u8>,
    fontdb: &Arc<usvg::fontdb::Database>,
    extra_roots: &[PathBuf],
) -> Result<LoadedScene, SceneError> {
    if data.len() as u64 > MAX_FILE_BYTES {
        return Err(SceneError::TooLarge(data.len() as u64));
    }
    if data.starts_with(&[0x1f, 0x8b]) {
        data = gunzip(&data)?;
    }
    if data.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(SceneError::Empty);
    }
    let (base_dir, roots) = folders(path, extra_roots);
    let options = usvg::Options {
        resources_dir: Some(base_dir.clone()),
        fontdb: fontdb.clone(),
        image_href_resolver: confined_resolver(roots.clone(), true),
        ..usvg::Options::default()
    };
    let t0 = Instant::now();
    let tree =
        usvg::Tree::from_data(&data, &options).map_err(|e| SceneError::Parse(e.to_string()))?;
    let parse_ns = t0.elapsed().as_nanos() as u64;
    let size = tree.size();
    let (w, h) = (size.width(), size.height());
    if !(w > 0.0 && h > 0.0 && w <= MAX_CANVAS_SIDE && h <= MAX_CANVAS_SIDE) {
        return Err(SceneError::BadSize(w, h));
    }
    let t1 = Instant::now();
    let mut lower = Lowerer::default();
    let commands = lower.group_children(tree.root(), tiny_skia_identity());
    let lower_ns = t1.elapsed().as_nanos() as u64;
    let segments: usize = lower.paths.iter().map(|p| p.verbs.len()).sum();
    if segments > MAX_SEGMENTS {
        return Err(SceneError::TooManySegments(segments));
    }
    let source = Source::of(path, &base_dir, &roots);
    let scene = api::Scene {
        width: w,
        height: h,
        paths: lower.paths.into(),
        commands: commands.into(),
        clips: lower.clips.into(),
        masks: lower.masks.into(),
        patterns: lower.patterns.into(),
        filters: lower.filters.into(),
        features: lower.features,
        svg: data.into(),
        file_name: source.file_name,
        base_dir: source.base_dir,
        resource_roots: source.resource_roots,
    };
    Ok(LoadedScene {
        scene,
        parse_ns: Some(parse_ns),
        lower_ns: Some(lower_ns),
    })
}

/// The file stem a scene's outputs are named by (its image, its reference): the scene's name
/// relative to its assets folder, folders joined with `__`, without `.svg`/`.svgz`.
pub fn file_stem(scene_name: &str) -> String {
    let flat = scene_name.replace(['/', '\\'], "__");
    flat.trim_end_matches(".svgz")
        .trim_end_matches(".svg")
        .to_string()
}

#[cfg(test)]
mod tests {
    #[test]
    fn outputs_are_named_by_one_stem_rule() {
        assert_eq!(file_stem("tiger.svg"), "tiger");
        assert_eq!(file_stem("hard/deep/a.svgz"), "hard__deep__a");
        assert_eq!(
            crate::run::reference::file_name("maps/w.svg", 512, 256),
            "maps__w-512x256.png"
        );
    }

    use super::*;
    use vgpu_plugin_api::Feature;

    fn lower(svg: &str) -> Result<LoadedScene, SceneError> {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("t.svg");
        std::fs::write(&p, svg).unwrap();
        load(&p, &font_database(&SceneOptions::default()))
    }

    #[test]
    fn lowers_fill_and_stroke_with_features() {
        let s = lower(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="10" height="20">
            <rect width="5" height="5" fill="red" stroke="blue" stroke-dasharray="1 1"/></svg>"#,
        )
        .unwrap()
        .scene;
        assert_eq!((s.width, s.height), (10.0, 20.0));
        assert_eq!(s.commands.len(), 2);
        let names = s.features.names();
        for f in [
            "fill:nonzero",
            "stroke",
            "stroke:dash",
            "paint:solid",
            "join:miter",
            "cap:butt",
        ] {
            assert!(names.contains(&f.to_string()), "{names:?} lacks {f}");
        }
    }

    #[test]
    fn unused_definitions_are_not_features() {
        let s = lower(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10">
            <defs><filter id="f"><feGaussianBlur stdDeviation="2"/></filter>
            <mask id="m"><rect width="5" height="5" fill="white"/></mask></defs>
            <rect width="5" height="5"/></svg>"#,
        )
        .unwrap()
        .scene;
        assert!(!s.features.contains(Feature::MASK));
        assert!(s.filters.is_empty());
        assert_eq!(s.features.names(), vec!["fill:nonzero", "paint:solid"]);
    }

    #[test]
    fn layers_for_opacity_mask_and_blur() {
        let s = lower(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10">
            <defs><filter id="f"><feGaussianBlur stdDeviation="2"/></filter>
            <mask id="m"><rect width="5" height="5" fill="white"/></mask></defs>
            <g opacity="0.5" mask="url(#m)" filter="url(#f)"><rect width="5" height="5"/></g></svg>"#,
        )
        .unwrap()
        .scene;
        let names = s.features.names();
        for f in ["group-opacity", "mask", "filter:feGaussianBlur"] {
            assert!(names.contains(&f.to_string()), "{names:?} lacks {f}");
        }
        assert!(matches!(s.commands[0], api::Command::PushLayer(_)));
        assert!(matches!(s.commands.last(), Some(api::Command::PopLayer)));
    }

    #[test]
    fn bad_inputs_give_clear_errors() {
        assert!(matches!(lower(""), Err(SceneError::Empty)));
        assert!(matches!(lower("<svg"), Err(SceneError::Parse(_))));
        let zero = lower(r#"<svg xmlns="http://www.w3.org/2000/svg" width="0" height="0"/>"#);
        assert!(zero.is_err(), "{zero:?}");
    }
}
