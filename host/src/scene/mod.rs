//! Scene loading: read an SVG once, parse it with usvg, lower it to the ABI display list and
//! record which features it uses.
//!
//! Only what is drawn is lowered, so a definition nothing references (an unused `<filter>` or
//! `<mask>` in `<defs>`) is not a feature of the scene.

pub mod generate;

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use abi_stable::std_types::{RString, RVec};
use vgpu_plugin_api as api;
use vgpu_plugin_api::{Feature, Features};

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
    Arc::new(db)
}

/// A loaded and lowered scene.
#[derive(Debug)]
pub struct LoadedScene {
    /// The scene in ABI form.
    pub scene: api::Scene,
    /// Time to parse the SVG with usvg, in nanoseconds.
    pub parse_ns: u64,
    /// Time to lower the usvg tree to the display list, in nanoseconds.
    pub lower_ns: u64,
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
                        eprintln!(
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
    let mut data = std::fs::read(path)?;
    if data.starts_with(&[0x1f, 0x8b]) {
        data = gunzip(&data)?;
    }
    if data.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(SceneError::Empty);
    }
    let base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut roots = vec![base_dir.clone()];
    roots.extend(extra_roots.iter().cloned());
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
        file_name: RString::from(
            path.file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default(),
        ),
        base_dir: RString::from(base_dir.to_string_lossy().into_owned()),
        resource_roots: roots
            .iter()
            .map(|r| RString::from(r.to_string_lossy().into_owned()))
            .collect(),
    };
    Ok(LoadedScene {
        scene,
        parse_ns,
        lower_ns,
    })
}

fn tiny_skia_identity() -> usvg::Transform {
    usvg::Transform::identity()
}

fn transform(t: usvg::Transform) -> api::Transform {
    api::Transform {
        a: t.sx,
        b: t.ky,
        c: t.kx,
        d: t.sy,
        e: t.tx,
        f: t.ty,
    }
}

fn rect(r: usvg::Rect) -> api::Rect {
    api::Rect {
        x: r.x(),
        y: r.y(),
        width: r.width(),
        height: r.height(),
    }
}

fn color(c: usvg::Color, opacity: f32) -> api::Color {
    api::Color {
        r: c.red as f32 / 255.0,
        g: c.green as f32 / 255.0,
        b: c.blue as f32 / 255.0,
        a: opacity,
    }
}

/// Walks a usvg tree and appends to the scene's pools.
#[derive(Default)]
struct Lowerer {
    paths: Vec<api::Path>,
    clips: Vec<api::ClipPath>,
    masks: Vec<api::Mask>,
    patterns: Vec<api::Pattern>,
    filters: Vec<api::Filter>,
    features: Features,
}

impl Lowerer {
    fn group_children(&mut self, group: &usvg::Group, ts: usvg::Transform) -> Vec<api::Command> {
        let mut out = Vec::new();
        for node in group.children() {
            self.node(node, ts, &mut out);
        }
        out
    }

    fn node(&mut self, node: &usvg::Node, ts: usvg::Transform, out: &mut Vec<api::Command>) {
        match node {
            usvg::Node::Group(g) => self.group(g, ts, out),
            usvg::Node::Path(p) => self.path(p, ts, out),
            usvg::Node::Image(img) => self.image(img, ts, out),
            usvg::Node::Text(text) => {
                self.features.insert(Feature::TEXT);
                for child in text.flattened().children() {
                    self.node(child, ts, out);
                }
            }
        }
    }

    fn group(&mut self, g: &usvg::Group, ts: usvg::Transform, out: &mut Vec<api::Command>) {
        let ts = ts.pre_concat(g.transform());
        if !g.should_isolate() {
            for child in g.children() {
                self.node(child, ts, out);
            }
            return;
        }
        let opacity = g.opacity().get();
        if opacity < 1.0 {
            self.features.insert(Feature::GROUP_OPACITY);
        }
        let blend = blend_mode(g.blend_mode());
        if let Some(f) = Feature::blend(blend) {
            self.features.insert(f);
        }
        let clip = g.clip_path().map(|c| self.clip(c, ts));
        let mask = g.mask().map(|m| self.mask(m, ts));
        let filters: Vec<u32> = g.filters().iter().map(|f| self.filter(f, ts)).collect();
        out.push(api::Command::PushLayer(api::Layer {
            opacity,
            blend,
            clip: clip.into(),
            mask: mask.into(),
            filters: filters.into(),
        }));
        for child in g.children() {
            self.node(child, ts, out);
        }
        out.push(api::Command::PopLayer);
    }

    fn push_path(&mut self, data: &usvg::tiny_skia_path::Path) -> u32 {
        use usvg::tiny_skia_path::PathSegment;
        let mut verbs = Vec::with_capacity(data.len());
        let mut points = Vec::with_capacity(data.points().len());
        let pt = |p: usvg::tiny_skia_path::Point| api::Point { x: p.x, y: p.y };
        for seg in data.segments() {
            match seg {
                PathSegment::MoveTo(p) => {
                    verbs.push(api::Verb::MOVE_TO);
                    points.push(pt(p));
                }
                PathSegment::LineTo(p) => {
                    verbs.push(api::Verb::LINE_TO);
                    points.push(pt(p));
                }
                PathSegment::QuadTo(c, p) => {
                    verbs.push(api::Verb::QUAD_TO);
                    points.extend([pt(c), pt(p)]);
                }
                PathSegment::CubicTo(c1, c2, p) => {
                    verbs.push(api::Verb::CUBIC_TO);
                    points.extend([pt(c1), pt(c2), pt(p)]);
                }
                PathSegment::Close => verbs.push(api::Verb::CLOSE),
            }
        }
        self.paths.push(api::Path {
            verbs: verbs.into(),
            points: points.into(),
        });
        (self.paths.len() - 1) as u32
    }

    fn path(&mut self, p: &usvg::Path, ts: usvg::Transform, out: &mut Vec<api::Command>) {
        if !p.is_visible() || (p.fill().is_none() && p.stroke().is_none()) {
            return;
        }
        let index = self.push_path(p.data());
        let anti_alias = p.rendering_mode().use_shape_antialiasing();
        if !anti_alias {
            self.features.insert(Feature::NO_ANTI_ALIAS);
        }
        let fill = p.fill().map(|f| {
            self.features.insert(match f.rule() {
                usvg::FillRule::NonZero => Feature::FILL_NONZERO,
                usvg::FillRule::EvenOdd => Feature::FILL_EVENODD,
            });
            api::Command::Fill(api::Fill {
                path: index,
                transform: transform(ts),
                paint: self.paint(f.paint()),
                opacity: f.opacity().get(),
                rule: match f.rule() {
                    usvg::FillRule::NonZero => api::FillRule::NON_ZERO,
                    usvg::FillRule::EvenOdd => api::FillRule::EVEN_ODD,
                },
                anti_alias,
            })
        });
        let stroke = p.stroke().map(|s| {
            self.features.insert(Feature::STROKE);
            let dashes: Vec<f32> = s.dasharray().map(<[f32]>::to_vec).unwrap_or_default();
            if !dashes.is_empty() {
                self.features.insert(Feature::STROKE_DASH);
            }
            let (cap, cap_feature) = match s.linecap() {
                usvg::LineCap::Butt => (api::LineCap::BUTT, Feature::CAP_BUTT),
                usvg::LineCap::Round => (api::LineCap::ROUND, Feature::CAP_ROUND),
                usvg::LineCap::Square => (api::LineCap::SQUARE, Feature::CAP_SQUARE),
            };
            let (join, join_feature) = match s.linejoin() {
                usvg::LineJoin::Miter => (api::LineJoin::MITER, Feature::JOIN_MITER),
                usvg::LineJoin::MiterClip => (api::LineJoin::MITER_CLIP, Feature::JOIN_MITER_CLIP),
                usvg::LineJoin::Round => (api::LineJoin::ROUND, Feature::JOIN_ROUND),
                usvg::LineJoin::Bevel => (api::LineJoin::BEVEL, Feature::JOIN_BEVEL),
            };
            self.features.insert(cap_feature);
            self.features.insert(join_feature);
            api::Command::Stroke(api::Stroke {
                path: index,
                transform: transform(ts),
                paint: self.paint(s.paint()),
                opacity: s.opacity().get(),
                style: api::StrokeStyle {
                    width: s.width().get(),
                    cap,
                    join,
                    miter_limit: s.miterlimit().get(),
                    dashes: dashes.into(),
                    dash_offset: s.dashoffset(),
                },
                anti_alias,
            })
        });
        let (first, second) = match p.paint_order() {
            usvg::PaintOrder::FillAndStroke => (fill, stroke),
            usvg::PaintOrder::StrokeAndFill => (stroke, fill),
        };
        out.extend(first);
        out.extend(second);
    }

    fn stops(&self, stops: &[usvg::Stop]) -> RVec<api::GradientStop> {
        stops
            .iter()
            .map(|s| api::GradientStop {
                offset: s.offset().get(),
                color: color(s.color(), s.opacity().get()),
            })
            .collect()
    }

    fn spread(&mut self, s: usvg::SpreadMethod) -> api::SpreadMode {
        let (mode, feature) = match s {
            usvg::SpreadMethod::Pad => (api::SpreadMode::PAD, Feature::SPREAD_PAD),
            usvg::SpreadMethod::Reflect => (api::SpreadMode::REFLECT, Feature::SPREAD_REFLECT),
            usvg::SpreadMethod::Repeat => (api::SpreadMode::REPEAT, Feature::SPREAD_REPEAT),
        };
        self.features.insert(feature);
        mode
    }

    fn paint(&mut self, paint: &usvg::Paint) -> api::Paint {
        match paint {
            usvg::Paint::Color(c) => {
                self.features.insert(Feature::PAINT_SOLID);
                api::Paint::Solid(color(*c, 1.0))
            }
            usvg::Paint::LinearGradient(lg) => {
                self.features.insert(Feature::PAINT_LINEAR);
                api::Paint::LinearGradient(api::LinearGradient {
                    start: api::Point {
                        x: lg.x1(),
                        y: lg.y1(),
                    },
                    end: api::Point {
                        x: lg.x2(),
                        y: lg.y2(),
                    },
                    stops: self.stops(lg.stops()),
                    spread: self.spread(lg.spread_method()),
                    transform: transform(lg.transform()),
                })
            }
            usvg::Paint::RadialGradient(rg) => {
                self.features.insert(Feature::PAINT_RADIAL);
                api::Paint::RadialGradient(api::RadialGradient {
                    center: api::Point {
                        x: rg.cx(),
                        y: rg.cy(),
                    },
                    radius: rg.r().get(),
                    focal: api::Point {
                        x: rg.fx(),
                        y: rg.fy(),
                    },
                    focal_radius: rg.fr().get(),
                    stops: self.stops(rg.stops()),
                    spread: self.spread(rg.spread_method()),
                    transform: transform(rg.transform()),
                })
            }
            usvg::Paint::Pattern(pat) => {
                self.features.insert(Feature::PATTERN);
                let commands = self.group_children(pat.root(), usvg::Transform::identity());
                self.patterns.push(api::Pattern {
                    rect: rect(pat.rect().to_rect()),
                    transform: transform(pat.transform()),
                    commands: commands.into(),
                });
                api::Paint::Pattern((self.patterns.len() - 1) as u32)
            }
        }
    }

    /// Lowers one use of a clip path; shapes get absolute transforms.
    fn clip(&mut self, clip: &usvg::ClipPath, ts: usvg::Transform) -> u32 {
        self.features.insert(Feature::CLIP_PATH);
        let mut shapes = Vec::new();
        self.clip_shapes(clip.root(), ts.pre_concat(clip.transform()), &mut shapes);
        let nested = clip.clip_path().map(|c| self.clip(c, ts));
        self.clips.push(api::ClipPath {
            shapes: shapes.into(),
            clip: nested.into(),
        });
        (self.clips.len() - 1) as u32
    }

    fn clip_shapes(
        &mut self,
        group: &usvg::Group,
        ts: usvg::Transform,
        out: &mut Vec<api::ClipShape>,
    ) {
        for node in group.children() {
            match node {
                usvg::Node::Path(p) if p.is_visible() => {
                    let rule = match p.fill().map(|f| f.rule()) {
                        Some(usvg::FillRule::EvenOdd) => api::FillRule::EVEN_ODD,
                        _ => api::FillRule::NON_ZERO,
                    };
                    let path = self.push_path(p.data());
                    out.push(api::ClipShape {
                        path,
                        transform: transform(ts),
                        rule,
                    });
                }
                usvg::Node::Text(t) => {
                    self.features.insert(Feature::TEXT);
                    self.clip_shapes(t.flattened(), ts, out);
                }
                usvg::Node::Group(g) => {
                    // A clip-path on a child of a clipPath is rare; its shapes still count.
                    if let Some(c) = g.clip_path() {
                        self.clip(c, ts.pre_concat(g.transform()));
                    }
                    self.clip_shapes(g, ts.pre_concat(g.transform()), out);
                }
                _ => {}
            }
        }
    }

    fn mask(&mut self, mask: &usvg::Mask, ts: usvg::Transform) -> u32 {
        self.features.insert(Feature::MASK);
        let commands = self.group_children(mask.root(), ts);
        let nested = mask.mask().map(|m| self.mask(m, ts));
        self.masks.push(api::Mask {
            kind: match mask.kind() {
                usvg::MaskType::Luminance => api::MaskKind::LUMINANCE,
                usvg::MaskType::Alpha => api::MaskKind::ALPHA,
            },
            rect: rect(mask.rect().to_rect()),
            transform: transform(ts),
            commands: commands.into(),
            mask: nested.into(),
        });
        (self.masks.len() - 1) as u32
    }

    fn filter(&mut self, filter: &usvg::filter::Filter, ts: usvg::Transform) -> u32 {
        use usvg::filter::Kind;
        let primitives: Vec<api::FilterPrimitive> = filter
            .primitives()
            .iter()
            .map(|p| {
                let (kind, params): (api::FilterKind, Vec<f32>) = match p.kind() {
                    Kind::Blend(_) => (api::FilterKind::BLEND, vec![]),
                    Kind::ColorMatrix(_) => (api::FilterKind::COLOR_MATRIX, vec![]),
                    Kind::ComponentTransfer(_) => (api::FilterKind::COMPONENT_TRANSFER, vec![]),
                    Kind::Composite(_) => (api::FilterKind::COMPOSITE, vec![]),
                    Kind::ConvolveMatrix(_) => (api::FilterKind::CONVOLVE_MATRIX, vec![]),
                    Kind::DiffuseLighting(_) => (api::FilterKind::DIFFUSE_LIGHTING, vec![]),
                    Kind::DisplacementMap(_) => (api::FilterKind::DISPLACEMENT_MAP, vec![]),
                    Kind::DropShadow(d) => {
                        let c = color(d.color(), d.opacity().get());
                        (
                            api::FilterKind::DROP_SHADOW,
                            vec![
                                d.dx(),
                                d.dy(),
                                d.std_dev_x().get(),
                                d.std_dev_y().get(),
                                c.r,
                                c.g,
                                c.b,
                                c.a,
                            ],
                        )
                    }
                    Kind::Flood(f) => {
                        let c = color(f.color(), f.opacity().get());
                        (api::FilterKind::FLOOD, vec![c.r, c.g, c.b, c.a])
                    }
                    Kind::GaussianBlur(b) => (
                        api::FilterKind::GAUSSIAN_BLUR,
                        vec![b.std_dev_x().get(), b.std_dev_y().get()],
                    ),
                    Kind::Image(_) => (api::FilterKind::IMAGE, vec![]),
                    Kind::Merge(_) => (api::FilterKind::MERGE, vec![]),
                    Kind::Morphology(m) => (
                        api::FilterKind::MORPHOLOGY,
                        vec![
                            match m.operator() {
                                usvg::filter::MorphologyOperator::Erode => 0.0,
                                usvg::filter::MorphologyOperator::Dilate => 1.0,
                            },
                            m.radius_x().get(),
                            m.radius_y().get(),
                        ],
                    ),
                    Kind::Offset(o) => (api::FilterKind::OFFSET, vec![o.dx(), o.dy()]),
                    Kind::SpecularLighting(_) => (api::FilterKind::SPECULAR_LIGHTING, vec![]),
                    Kind::Tile(_) => (api::FilterKind::TILE, vec![]),
                    Kind::Turbulence(_) => (api::FilterKind::TURBULENCE, vec![]),
                };
                if let Some(f) = Feature::filter(kind) {
                    self.features.insert(f);
                }
                api::FilterPrimitive {
                    kind,
                    params: params.into(),
                }
            })
            .collect();
        let region = filter
            .rect()
            .to_rect()
            .transform(ts)
            .map(rect)
            .unwrap_or_default();
        self.filters.push(api::Filter {
            region,
            primitives: primitives.into(),
        });
        (self.filters.len() - 1) as u32
    }

    /// Images of any kind (PNG, JPEG, GIF, WebP, nested SVG) are rasterised by resvg at canvas
    /// resolution, so renderers get plain RGBA8.
    fn image(&mut self, img: &usvg::Image, ts: usvg::Transform, out: &mut Vec<api::Command>) {
        if !img.is_visible() {
            return;
        }
        self.features.insert(Feature::IMAGE);
        // The image's own placement is in its abs_transform; `ts` is its parent's.
        let _ = ts;
        let Some(bbox) = img.abs_bounding_box().round_out() else {
            return;
        };
        let node = usvg::Node::Image(Box::new(img.clone()));
        let Some(mut pixmap) = resvg::tiny_skia::Pixmap::new(bbox.width(), bbox.height()) else {
            return;
        };
        // The pixmap's pixel (0, 0) is the bbox's corner: draw with translate(-bbox) * abs.
        // render_node applies `transform * translate(-layer bbox)` to the image's own space,
        // so hand it that product times translate(layer bbox).
        let layer = node
            .abs_layer_bounding_box()
            .map(|b| (b.x(), b.y()))
            .unwrap_or((0.0, 0.0));
        let transform = usvg::Transform::from_translate(-(bbox.x() as f32), -(bbox.y() as f32))
            .pre_concat(img.abs_transform())
            .pre_translate(layer.0, layer.1);
        if resvg::render_node(&node, transform, &mut pixmap.as_mut()).is_none() {
            return;
        }
        let mut rgba8 = pixmap.take();
        crate::analyze::unpremultiply(&mut rgba8);
        out.push(api::Command::Image(api::Image {
            width: bbox.width(),
            height: bbox.height(),
            rgba8: rgba8.into(),
            transform: api::Transform {
                e: bbox.x() as f32,
                f: bbox.y() as f32,
                ..api::Transform::IDENTITY
            },
            smooth: !matches!(img.rendering_mode(), usvg::ImageRendering::OptimizeSpeed),
        }));
    }
}

fn blend_mode(m: usvg::BlendMode) -> api::BlendMode {
    use usvg::BlendMode as B;
    match m {
        B::Normal => api::BlendMode::NORMAL,
        B::Multiply => api::BlendMode::MULTIPLY,
        B::Screen => api::BlendMode::SCREEN,
        B::Overlay => api::BlendMode::OVERLAY,
        B::Darken => api::BlendMode::DARKEN,
        B::Lighten => api::BlendMode::LIGHTEN,
        B::ColorDodge => api::BlendMode::COLOR_DODGE,
        B::ColorBurn => api::BlendMode::COLOR_BURN,
        B::HardLight => api::BlendMode::HARD_LIGHT,
        B::SoftLight => api::BlendMode::SOFT_LIGHT,
        B::Difference => api::BlendMode::DIFFERENCE,
        B::Exclusion => api::BlendMode::EXCLUSION,
        B::Hue => api::BlendMode::HUE,
        B::Saturation => api::BlendMode::SATURATION,
        B::Color => api::BlendMode::COLOR,
        B::Luminosity => api::BlendMode::LUMINOSITY,
        B::PlusLighter => api::BlendMode::PLUS_LIGHTER,
    }
}

/// Output size for a scene: the longest side becomes `max_side` pixels, aspect kept.
pub fn output_size(scene: &api::Scene, max_side: u32) -> (u32, u32) {
    let (w, h) = (scene.width as f64, scene.height as f64);
    let s = max_side as f64 / w.max(h);
    let px = |v: f64| ((v * s).round() as u32).max(1);
    (px(w), px(h))
}

/// What a scene is made of (the thesis' path-command profile).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Profile {
    /// Paths (fills, strokes and clip shapes share them).
    pub paths: usize,
    /// Fill and stroke commands.
    pub draws: usize,
    /// Move-to verbs.
    pub move_to: usize,
    /// Line-to verbs.
    pub line_to: usize,
    /// Quadratic-curve verbs.
    pub quad_to: usize,
    /// Cubic-curve verbs.
    pub cubic_to: usize,
    /// Close verbs.
    pub close: usize,
    /// Points.
    pub points: usize,
}

/// Counts a scene's paths, verbs by type and points.
pub fn profile(scene: &api::Scene) -> Profile {
    let mut p = Profile {
        paths: scene.paths.len(),
        draws: scene
            .commands
            .iter()
            .filter(|c| matches!(c, api::Command::Fill(_) | api::Command::Stroke(_)))
            .count(),
        ..Profile::default()
    };
    for path in scene.paths.iter() {
        p.points += path.points.len();
        for v in path.verbs.iter() {
            match *v {
                api::Verb::MOVE_TO => p.move_to += 1,
                api::Verb::LINE_TO => p.line_to += 1,
                api::Verb::QUAD_TO => p.quad_to += 1,
                api::Verb::CUBIC_TO => p.cubic_to += 1,
                api::Verb::CLOSE => p.close += 1,
                _ => {}
            }
        }
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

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
