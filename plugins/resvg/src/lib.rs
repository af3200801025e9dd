//! The resvg renderer plugin: resvg 0.50 on the CPU, reading the SVG source itself.
//!
//! `prepare` parses the SVG with usvg and allocates the pixmap; `render` clears it and draws
//! the tree; `read_pixels` copies it out (premultiplied RGBA8).
//!
//! # Knobs
//! - `anti_alias` (on/off, default on): off forces `shape-rendering="crispEdges"` everywhere.
//!
//! # Limitations
//! Text needs fonts: the ones named in `InitOptions::font_dirs` and, if asked, the system's;
//! init properties `font_family.serif` (`sans-serif`, `cursive`, `fantasy`, `monospace`) set
//! the generic families. Fonts are loaded once per process.

use std::sync::{Arc, Mutex};

use vgpu_plugin_api::{
    knob, Counter, Features, InitOptions, KnobKind, KnobSetting, KnobSpec, KnobValue, Pixels,
    PluginError, Property, RendererInfo, RendererKind, RendererPlugin, Scene, SceneInput,
};

/// The font database for `options`, loaded once per process: parsing font files is not what
/// `init` is there to measure, and conformance runs load the same fonts a thousand times.
fn font_database(options: &InitOptions) -> Arc<usvg::fontdb::Database> {
    type Key = (Vec<String>, bool, Vec<(String, String)>);
    static CACHE: Mutex<Vec<(Key, Arc<usvg::fontdb::Database>)>> = Mutex::new(Vec::new());
    let families: Vec<(String, String)> = options
        .properties
        .iter()
        .filter_map(|p| {
            p.key
                .as_str()
                .strip_prefix("font_family.")
                .map(|g| (g.to_string(), p.value.to_string()))
        })
        .collect();
    let key: Key = (
        options.font_dirs.iter().map(|d| d.to_string()).collect(),
        options.system_fonts,
        families,
    );
    let mut cache = CACHE.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, db)) = cache.iter().find(|(k, _)| *k == key) {
        return db.clone();
    }
    let mut db = usvg::fontdb::Database::new();
    if options.system_fonts {
        db.load_system_fonts();
    }
    for dir in options.font_dirs.iter() {
        db.load_fonts_dir(dir.as_str());
    }
    let set = |db: &mut usvg::fontdb::Database, generic: &str, family: &str| match generic {
        "serif" => db.set_serif_family(family),
        "sans-serif" => db.set_sans_serif_family(family),
        "cursive" => db.set_cursive_family(family),
        "fantasy" => db.set_fantasy_family(family),
        "monospace" => db.set_monospace_family(family),
        _ => {}
    };
    for (generic, family) in &key.2 {
        set(&mut db, generic, family);
    }
    // A generic family whose default font is not installed (Arial on Linux) gets one that
    // is, as the host's own font database does: else its text vanishes.
    let generic = |g: &str| match g {
        "serif" => usvg::fontdb::Family::Serif,
        "sans-serif" => usvg::fontdb::Family::SansSerif,
        "monospace" => usvg::fontdb::Family::Monospace,
        "cursive" => usvg::fontdb::Family::Cursive,
        _ => usvg::fontdb::Family::Fantasy,
    };
    let remap = vgpu_plugin_api::missing_generic_families(
        |g| db.family_name(&generic(g)).to_string(),
        |f| {
            db.faces()
                .any(|face| face.families.iter().any(|(n, _)| n == f))
        },
    );
    for (g, f) in remap {
        set(&mut db, g, f);
    }
    let db = Arc::new(db);
    cache.push((key, db.clone()));
    db
}

/// resvg behind the renderer interface.
#[derive(Default)]
pub struct ResvgRenderer {
    fontdb: Option<Arc<usvg::fontdb::Database>>,
    frame: Option<Frame>,
}

struct Frame {
    tree: usvg::Tree,
    pixmap: resvg::tiny_skia::Pixmap,
    transform: resvg::tiny_skia::Transform,
    frames: u64,
}

impl RendererPlugin for ResvgRenderer {
    fn info(&self) -> RendererInfo {
        RendererInfo {
            name: "resvg".into(),
            version: "0.50.0".into(),
            kind: RendererKind::CPU,
            input: SceneInput::SVG,
            features: Features::all(),
            knobs: vec![KnobSpec {
                name: "anti_alias".into(),
                doc: "anti-aliased edges (off = crispEdges everywhere)".into(),
                kind: KnobKind::Bool { default: true },
            }]
            .into(),
        }
    }

    fn init(&mut self, options: &InitOptions) -> Result<Vec<Property>, PluginError> {
        let db = font_database(options);
        let faces = db.len();
        self.fontdb = Some(db);
        Ok(vec![
            Property::new("device", "cpu (tiny-skia)"),
            Property::new("fonts", faces.to_string()),
        ])
    }

    fn prepare(
        &mut self,
        scene: &Scene,
        width: u32,
        height: u32,
        knobs: &[KnobSetting],
    ) -> Result<(), PluginError> {
        let fontdb = self
            .fontdb
            .clone()
            .ok_or_else(|| PluginError::internal("prepare called before init"))?;
        let anti_alias = !matches!(knob(knobs, "anti_alias"), Some(KnobValue::Bool(false)));
        let roots: Vec<std::path::PathBuf> = scene
            .resource_roots
            .iter()
            .map(|r| r.as_str().into())
            .collect();
        let default = usvg::ImageHrefResolver::default_string_resolver();
        let options = usvg::Options {
            resources_dir: Some(scene.base_dir.as_str().into()),
            fontdb,
            // Only files inside the scene's resource folders are read.
            image_href_resolver: usvg::ImageHrefResolver {
                resolve_data: usvg::ImageHrefResolver::default_data_resolver(),
                resolve_string: Box::new(move |href: &str, opts: &usvg::Options| {
                    let base = opts.resources_dir.clone().unwrap_or_default();
                    let real = vgpu_plugin_api::resolve_resource(href, &base, &roots)?;
                    default(real.to_str()?, opts)
                }),
            },
            shape_rendering: if anti_alias {
                usvg::ShapeRendering::GeometricPrecision
            } else {
                usvg::ShapeRendering::CrispEdges
            },
            style_sheet: (!anti_alias)
                .then(|| "* { shape-rendering: crispEdges !important }".to_string()),
            ..usvg::Options::default()
        };
        let tree = usvg::Tree::from_data(scene.svg.as_slice(), &options)
            .map_err(|e| PluginError::invalid_input(format!("usvg: {e}")))?;
        let pixmap = resvg::tiny_skia::Pixmap::new(width, height).ok_or_else(|| {
            PluginError::invalid_input(format!("cannot allocate a {width}x{height} pixmap"))
        })?;
        let size = tree.size();
        let transform = resvg::tiny_skia::Transform::from_scale(
            width as f32 / size.width(),
            height as f32 / size.height(),
        );
        self.frame = Some(Frame {
            tree,
            pixmap,
            transform,
            frames: 0,
        });
        Ok(())
    }

    fn render(&mut self) -> Result<(), PluginError> {
        let f = self
            .frame
            .as_mut()
            .ok_or_else(|| PluginError::internal("render called before prepare"))?;
        f.pixmap.fill(resvg::tiny_skia::Color::TRANSPARENT);
        resvg::render(&f.tree, f.transform, &mut f.pixmap.as_mut());
        f.frames += 1;
        Ok(())
    }

    fn read_pixels(&mut self) -> Result<Pixels, PluginError> {
        let f = self
            .frame
            .as_ref()
            .ok_or_else(|| PluginError::internal("read_pixels called before prepare"))?;
        Ok(Pixels {
            width: f.pixmap.width(),
            height: f.pixmap.height(),
            premultiplied: true,
            format: vgpu_plugin_api::PixelFormat::RGBA8,
            data: f.pixmap.data().to_vec().into(),
        })
    }

    fn stats(&self) -> Vec<Counter> {
        match &self.frame {
            Some(f) => vec![
                Counter::new("frames", f.frames as f64),
                Counter::new("pixmap_bytes", f.pixmap.data().len() as f64),
            ],
            None => vec![],
        }
    }
}

vgpu_plugin_api::export_plugin! {
    renderer: ResvgRenderer::default(),
}
