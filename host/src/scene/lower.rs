//! Lowering: a usvg tree to the plugin API's display list (paths, paints, clips, masks,
//! groups, images, text as paths), and the features it uses.

use abi_stable::std_types::RVec;
use vgpu_plugin_api as api;
use vgpu_plugin_api::{Feature, Features};

pub(crate) fn tiny_skia_identity() -> usvg::Transform {
    usvg::Transform::identity()
}

pub(crate) fn transform(t: usvg::Transform) -> api::Transform {
    api::Transform {
        a: t.sx,
        b: t.ky,
        c: t.kx,
        d: t.sy,
        e: t.tx,
        f: t.ty,
    }
}

pub(crate) fn rect(r: usvg::Rect) -> api::Rect {
    api::Rect {
        x: r.x(),
        y: r.y(),
        width: r.width(),
        height: r.height(),
    }
}

pub(crate) fn color(c: usvg::Color, opacity: f32) -> api::Color {
    api::Color {
        r: c.red as f32 / 255.0,
        g: c.green as f32 / 255.0,
        b: c.blue as f32 / 255.0,
        a: opacity,
    }
}

/// Walks a usvg tree and appends to the scene's pools.
#[derive(Default)]
pub(crate) struct Lowerer {
    pub(crate) paths: Vec<api::Path>,
    pub(crate) clips: Vec<api::ClipPath>,
    pub(crate) masks: Vec<api::Mask>,
    pub(crate) patterns: Vec<api::Pattern>,
    pub(crate) filters: Vec<api::Filter>,
    pub(crate) features: Features,
}

impl Lowerer {
    pub(crate) fn group_children(
        &mut self,
        group: &usvg::Group,
        ts: usvg::Transform,
    ) -> Vec<api::Command> {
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

pub(crate) fn blend_mode(m: usvg::BlendMode) -> api::BlendMode {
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
