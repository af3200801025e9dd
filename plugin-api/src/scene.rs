//! The scene display list: what the host hands a renderer or tessellator.
//!
//! The host parses each SVG once (usvg), resolves every style, unit and reference, and lowers
//! the result into this list. Everything is already resolved: transforms are absolute (path
//! space to scene canvas space, where the canvas spans `0..width x 0..height`), paints are in
//! user space, text is converted to paths. A renderer scales the canvas to its output size.
//!
//! # Stability
//! Every type here is part of the ABI. Field-less enums are `#[repr(transparent)]` integer
//! newtypes with associated constants, so new values can be added in a minor version; a
//! renderer must treat an unknown value as unsupported. Enums with data ([`Command`],
//! [`Paint`]) are exhaustive: adding a variant is a new minor ABI version.

use abi_stable::{
    std_types::{ROption, RString, RVec},
    StableAbi,
};
use serde::{Deserialize, Serialize};

use crate::Features;

/// A point or vector in user space.
#[repr(C)]
#[derive(StableAbi, Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// Horizontal coordinate.
    pub x: f32,
    /// Vertical coordinate, growing downwards (SVG convention).
    pub y: f32,
}

/// An axis-aligned rectangle.
#[repr(C)]
#[derive(StableAbi, Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Rect {
    /// Left edge.
    pub x: f32,
    /// Top edge.
    pub y: f32,
    /// Width (non-negative).
    pub width: f32,
    /// Height (non-negative).
    pub height: f32,
}

/// A 2D affine transform in SVG order: `x' = a*x + c*y + e`, `y' = b*x + d*y + f`.
#[repr(C)]
#[derive(StableAbi, Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Transform {
    /// Row 1, column 1.
    pub a: f32,
    /// Row 2, column 1.
    pub b: f32,
    /// Row 1, column 2.
    pub c: f32,
    /// Row 2, column 2.
    pub d: f32,
    /// Horizontal translation.
    pub e: f32,
    /// Vertical translation.
    pub f: f32,
}

impl Transform {
    /// The identity transform.
    pub const IDENTITY: Transform = Transform {
        a: 1.0,
        b: 0.0,
        c: 0.0,
        d: 1.0,
        e: 0.0,
        f: 0.0,
    };

    /// A pure scale.
    pub fn scale(sx: f32, sy: f32) -> Transform {
        Transform {
            a: sx,
            d: sy,
            ..Transform::IDENTITY
        }
    }

    /// `self` applied after `inner`: `(self * inner)(p) = self(inner(p))`.
    pub fn then_apply_to(&self, inner: &Transform) -> Transform {
        let s = self;
        let t = inner;
        Transform {
            a: s.a * t.a + s.c * t.b,
            b: s.b * t.a + s.d * t.b,
            c: s.a * t.c + s.c * t.d,
            d: s.b * t.c + s.d * t.d,
            e: s.a * t.e + s.c * t.f + s.e,
            f: s.b * t.e + s.d * t.f + s.f,
        }
    }

    /// Maps a point.
    pub fn apply(&self, p: Point) -> Point {
        Point {
            x: self.a * p.x + self.c * p.y + self.e,
            y: self.b * p.x + self.d * p.y + self.f,
        }
    }
}

impl Default for Transform {
    fn default() -> Self {
        Transform::IDENTITY
    }
}

/// One path verb. Each consumes a fixed number of points from [`Path::points`].
#[repr(transparent)]
#[derive(StableAbi, Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Verb(pub u8);

impl Verb {
    /// Starts a new subpath; 1 point.
    pub const MOVE_TO: Verb = Verb(0);
    /// Straight segment; 1 point.
    pub const LINE_TO: Verb = Verb(1);
    /// Quadratic Bézier; 2 points (control, end).
    pub const QUAD_TO: Verb = Verb(2);
    /// Cubic Bézier; 3 points (control 1, control 2, end).
    pub const CUBIC_TO: Verb = Verb(3);
    /// Closes the current subpath back to its start; 0 points.
    pub const CLOSE: Verb = Verb(4);

    /// How many points this verb consumes, or `None` for an unknown verb.
    pub fn point_count(self) -> Option<usize> {
        match self {
            Verb::MOVE_TO | Verb::LINE_TO => Some(1),
            Verb::QUAD_TO => Some(2),
            Verb::CUBIC_TO => Some(3),
            Verb::CLOSE => Some(0),
            _ => None,
        }
    }
}

/// A path: verbs plus the points they consume, in path (user) space.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Path {
    /// The verbs, in order. The first is always [`Verb::MOVE_TO`].
    pub verbs: RVec<Verb>,
    /// The points, consumed by the verbs in order.
    pub points: RVec<Point>,
}

/// A colour in sRGB with straight (not premultiplied) alpha, each channel in `0..=1`.
#[repr(C)]
#[derive(StableAbi, Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Color {
    /// Red.
    pub r: f32,
    /// Green.
    pub g: f32,
    /// Blue.
    pub b: f32,
    /// Alpha (opacity).
    pub a: f32,
}

/// What a gradient does outside `0..=1`.
#[repr(transparent)]
#[derive(StableAbi, Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct SpreadMode(pub u8);

impl SpreadMode {
    /// Extend the end colours.
    pub const PAD: SpreadMode = SpreadMode(0);
    /// Mirror the gradient.
    pub const REFLECT: SpreadMode = SpreadMode(1);
    /// Repeat the gradient.
    pub const REPEAT: SpreadMode = SpreadMode(2);
}

/// One gradient stop.
#[repr(C)]
#[derive(StableAbi, Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct GradientStop {
    /// Position along the gradient, `0..=1`, non-decreasing across stops.
    pub offset: f32,
    /// Colour at this stop (opacity folded in).
    pub color: Color,
}

/// A linear gradient in the user space of the shape it paints.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LinearGradient {
    /// Where offset 0 lies (before `transform`).
    pub start: Point,
    /// Where offset 1 lies (before `transform`).
    pub end: Point,
    /// At least one stop.
    pub stops: RVec<GradientStop>,
    /// Behaviour outside the start..end range.
    pub spread: SpreadMode,
    /// Gradient space to the shape's user space.
    pub transform: Transform,
}

/// A two-point conical (SVG radial) gradient in the user space of the shape it paints.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RadialGradient {
    /// Centre of the end circle (offset 1).
    pub center: Point,
    /// Radius of the end circle.
    pub radius: f32,
    /// Centre of the focal circle (offset 0).
    pub focal: Point,
    /// Radius of the focal circle.
    pub focal_radius: f32,
    /// At least one stop.
    pub stops: RVec<GradientStop>,
    /// Behaviour outside the circles.
    pub spread: SpreadMode,
    /// Gradient space to the shape's user space.
    pub transform: Transform,
}

/// How a fill or stroke is coloured.
#[repr(u8)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Paint {
    /// One colour.
    Solid(Color),
    /// A linear gradient.
    LinearGradient(LinearGradient),
    /// A radial gradient.
    RadialGradient(RadialGradient),
    /// A pattern tile: an index into [`Scene::patterns`].
    Pattern(u32),
}

/// Which points are inside a self-overlapping path.
#[repr(transparent)]
#[derive(StableAbi, Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct FillRule(pub u8);

impl FillRule {
    /// Non-zero winding number.
    pub const NON_ZERO: FillRule = FillRule(0);
    /// Odd winding number.
    pub const EVEN_ODD: FillRule = FillRule(1);
}

/// Shape at the open ends of a stroke.
#[repr(transparent)]
#[derive(StableAbi, Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct LineCap(pub u8);

impl LineCap {
    /// Flat, at the end point.
    pub const BUTT: LineCap = LineCap(0);
    /// Half circle.
    pub const ROUND: LineCap = LineCap(1);
    /// Half square past the end point.
    pub const SQUARE: LineCap = LineCap(2);
}

/// Shape where two stroke segments meet.
#[repr(transparent)]
#[derive(StableAbi, Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct LineJoin(pub u8);

impl LineJoin {
    /// Sharp corner, bevelled past the miter limit.
    pub const MITER: LineJoin = LineJoin(0);
    /// Sharp corner, clipped at the miter limit.
    pub const MITER_CLIP: LineJoin = LineJoin(1);
    /// Circular arc.
    pub const ROUND: LineJoin = LineJoin(2);
    /// Straight cut.
    pub const BEVEL: LineJoin = LineJoin(3);
}

/// How a path's outline is stroked.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StrokeStyle {
    /// Line width in user units (> 0).
    pub width: f32,
    /// End caps.
    pub cap: LineCap,
    /// Joins.
    pub join: LineJoin,
    /// Miter limit (>= 1).
    pub miter_limit: f32,
    /// Dash lengths, alternating on/off, even count; empty for a solid line.
    pub dashes: RVec<f32>,
    /// Offset into the dash pattern at the path start.
    pub dash_offset: f32,
}

/// Fill a path.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Fill {
    /// Index into [`Scene::paths`].
    pub path: u32,
    /// Path space to canvas space.
    pub transform: Transform,
    /// The paint, in path space.
    pub paint: Paint,
    /// Extra opacity multiplied into the paint, `0..=1`.
    pub opacity: f32,
    /// Fill rule.
    pub rule: FillRule,
    /// Whether anti-aliasing is wanted (SVG `shape-rendering`).
    pub anti_alias: bool,
}

/// Stroke a path.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Stroke {
    /// Index into [`Scene::paths`].
    pub path: u32,
    /// Path space to canvas space.
    pub transform: Transform,
    /// The paint, in path space.
    pub paint: Paint,
    /// Extra opacity multiplied into the paint, `0..=1`.
    pub opacity: f32,
    /// Width, caps, joins, dashes.
    pub style: StrokeStyle,
    /// Whether anti-aliasing is wanted (SVG `shape-rendering`).
    pub anti_alias: bool,
}

/// How a layer is composited onto what lies below it.
#[repr(transparent)]
#[derive(StableAbi, Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct BlendMode(pub u8);

#[expect(missing_docs, reason = "the names are the CSS blend modes")]
impl BlendMode {
    pub const NORMAL: BlendMode = BlendMode(0);
    pub const MULTIPLY: BlendMode = BlendMode(1);
    pub const SCREEN: BlendMode = BlendMode(2);
    pub const OVERLAY: BlendMode = BlendMode(3);
    pub const DARKEN: BlendMode = BlendMode(4);
    pub const LIGHTEN: BlendMode = BlendMode(5);
    pub const COLOR_DODGE: BlendMode = BlendMode(6);
    pub const COLOR_BURN: BlendMode = BlendMode(7);
    pub const HARD_LIGHT: BlendMode = BlendMode(8);
    pub const SOFT_LIGHT: BlendMode = BlendMode(9);
    pub const DIFFERENCE: BlendMode = BlendMode(10);
    pub const EXCLUSION: BlendMode = BlendMode(11);
    pub const HUE: BlendMode = BlendMode(12);
    pub const SATURATION: BlendMode = BlendMode(13);
    pub const COLOR: BlendMode = BlendMode(14);
    pub const LUMINOSITY: BlendMode = BlendMode(15);
    pub const PLUS_LIGHTER: BlendMode = BlendMode(16);

    /// The CSS name of each mode, indexed by its value.
    pub const NAMES: [&'static str; 17] = [
        "normal",
        "multiply",
        "screen",
        "overlay",
        "darken",
        "lighten",
        "color-dodge",
        "color-burn",
        "hard-light",
        "soft-light",
        "difference",
        "exclusion",
        "hue",
        "saturation",
        "color",
        "luminosity",
        "plus-lighter",
    ];
}

/// An offscreen layer: everything until the matching [`Command::PopLayer`] is drawn into it,
/// then it is filtered, clipped, masked, and composited with `opacity` and `blend`.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Layer {
    /// Group opacity, `0..=1`.
    pub opacity: f32,
    /// Blend mode for compositing.
    pub blend: BlendMode,
    /// Index into [`Scene::clips`].
    pub clip: ROption<u32>,
    /// Index into [`Scene::masks`].
    pub mask: ROption<u32>,
    /// Indices into [`Scene::filters`], applied in order.
    pub filters: RVec<u32>,
}

/// A raster image placed in the scene.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Image {
    /// Pixel columns.
    pub width: u32,
    /// Pixel rows.
    pub height: u32,
    /// `width * height * 4` bytes, RGBA8, straight alpha, rows top to bottom.
    pub rgba8: RVec<u8>,
    /// Pixel space (`0..width x 0..height`) to canvas space.
    pub transform: Transform,
    /// Whether smooth (bilinear or better) sampling is wanted.
    pub smooth: bool,
}

/// One drawing command, in paint order.
#[repr(u8)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Command {
    /// Fill a path.
    Fill(Fill),
    /// Stroke a path.
    Stroke(Stroke),
    /// Start an offscreen layer.
    PushLayer(Layer),
    /// End the innermost layer and composite it.
    PopLayer,
    /// Draw a raster image.
    Image(Image),
}

/// One shape of a clip path.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClipShape {
    /// Index into [`Scene::paths`].
    pub path: u32,
    /// Path space to canvas space.
    pub transform: Transform,
    /// Clip rule.
    pub rule: FillRule,
}

/// A clip path: the union of its shapes, intersected with its own clip path if any.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClipPath {
    /// The shapes whose union is the clip.
    pub shapes: RVec<ClipShape>,
    /// A further clip applied to this one: index into [`Scene::clips`].
    pub clip: ROption<u32>,
}

/// How a mask's content becomes coverage.
#[repr(transparent)]
#[derive(StableAbi, Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct MaskKind(pub u8);

impl MaskKind {
    /// Coverage = luminance (linear coefficients of SVG) times alpha.
    pub const LUMINANCE: MaskKind = MaskKind(0);
    /// Coverage = alpha.
    pub const ALPHA: MaskKind = MaskKind(1);
}

/// A mask: its content is rendered, converted to coverage and multiplied into the layer.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mask {
    /// Luminance or alpha.
    pub kind: MaskKind,
    /// Outside this rectangle (in canvas space after `transform`) coverage is 0.
    pub rect: Rect,
    /// Maps `rect` to canvas space.
    pub transform: Transform,
    /// The mask content, with absolute transforms like the main list.
    pub commands: RVec<Command>,
    /// A mask applied to this mask: index into [`Scene::masks`].
    pub mask: ROption<u32>,
}

/// A pattern tile, repeated over the painted shape.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pattern {
    /// The tile, in pattern space.
    pub rect: Rect,
    /// Pattern space to the painted shape's user space.
    pub transform: Transform,
    /// The tile's content, in pattern space.
    pub commands: RVec<Command>,
}

/// The kind of one filter primitive.
#[repr(transparent)]
#[derive(StableAbi, Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct FilterKind(pub u8);

#[expect(missing_docs, reason = "the names are the SVG filter primitives")]
impl FilterKind {
    pub const BLEND: FilterKind = FilterKind(0);
    pub const COLOR_MATRIX: FilterKind = FilterKind(1);
    pub const COMPONENT_TRANSFER: FilterKind = FilterKind(2);
    pub const COMPOSITE: FilterKind = FilterKind(3);
    pub const CONVOLVE_MATRIX: FilterKind = FilterKind(4);
    pub const DIFFUSE_LIGHTING: FilterKind = FilterKind(5);
    pub const DISPLACEMENT_MAP: FilterKind = FilterKind(6);
    pub const DROP_SHADOW: FilterKind = FilterKind(7);
    pub const FLOOD: FilterKind = FilterKind(8);
    pub const GAUSSIAN_BLUR: FilterKind = FilterKind(9);
    pub const IMAGE: FilterKind = FilterKind(10);
    pub const MERGE: FilterKind = FilterKind(11);
    pub const MORPHOLOGY: FilterKind = FilterKind(12);
    pub const OFFSET: FilterKind = FilterKind(13);
    pub const SPECULAR_LIGHTING: FilterKind = FilterKind(14);
    pub const TILE: FilterKind = FilterKind(15);
    pub const TURBULENCE: FilterKind = FilterKind(16);

    /// The SVG element name of each kind, indexed by its value.
    pub const NAMES: [&'static str; 17] = [
        "feBlend",
        "feColorMatrix",
        "feComponentTransfer",
        "feComposite",
        "feConvolveMatrix",
        "feDiffuseLighting",
        "feDisplacementMap",
        "feDropShadow",
        "feFlood",
        "feGaussianBlur",
        "feImage",
        "feMerge",
        "feMorphology",
        "feOffset",
        "feSpecularLighting",
        "feTile",
        "feTurbulence",
    ];

    /// The SVG element name, or `"unknown"`.
    pub fn name(self) -> &'static str {
        FilterKind::NAMES
            .get(self.0 as usize)
            .copied()
            .unwrap_or("unknown")
    }
}

/// One filter primitive, carried by kind with its main parameters.
///
/// Parameter layouts (all in the filter's user space):
/// - `GAUSSIAN_BLUR`: `[std_dev_x, std_dev_y]`
/// - `OFFSET`: `[dx, dy]`
/// - `FLOOD`: `[r, g, b, a]` (straight alpha)
/// - `DROP_SHADOW`: `[dx, dy, std_dev_x, std_dev_y, r, g, b, a]`
/// - `MORPHOLOGY`: `[operator (0 erode, 1 dilate), radius_x, radius_y]`
/// - `COLOR_MATRIX`: the 20 values of the 4x5 matrix, row-major
/// - other kinds: empty; a renderer that implements them parses `Scene::svg` itself.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FilterPrimitive {
    /// Which primitive.
    pub kind: FilterKind,
    /// Its parameters, laid out as documented above.
    pub params: RVec<f32>,
}

/// A filter: a chain of primitives applied to a layer within a region.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Filter {
    /// The filter region in canvas space.
    pub region: Rect,
    /// The primitives in document order.
    pub primitives: RVec<FilterPrimitive>,
}

/// A complete scene: the display list plus the source it came from.
#[repr(C)]
#[derive(StableAbi, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Scene {
    /// Canvas width in CSS pixels (the SVG's intrinsic size).
    pub width: f32,
    /// Canvas height in CSS pixels.
    pub height: f32,
    /// Every path, referenced by index from commands and clip shapes.
    pub paths: RVec<Path>,
    /// The display list, in paint order.
    pub commands: RVec<Command>,
    /// Clip paths referenced by layers.
    pub clips: RVec<ClipPath>,
    /// Masks referenced by layers.
    pub masks: RVec<Mask>,
    /// Pattern tiles referenced by paints.
    pub patterns: RVec<Pattern>,
    /// Filters referenced by layers.
    pub filters: RVec<Filter>,
    /// Everything this scene uses.
    pub features: Features,
    /// The SVG source (decompressed when the file was `.svgz`), for renderers that parse SVG
    /// themselves. A tessellator works from the display list: the host may give it `svg` empty.
    #[serde(with = "svg_bytes")]
    pub svg: RVec<u8>,
    /// The SVG's file name (for messages).
    pub file_name: RString,
    /// The folder relative references in the SVG resolve against.
    pub base_dir: RString,
    /// The only folders external references (`<image href>`) may be read from; a renderer that
    /// parses `svg` itself must not read files outside them. Always includes `base_dir`.
    pub resource_roots: RVec<RString>,
}

/// Resolves a file reference of a scene (`<image href>`) against `base_dir`, and returns the
/// real path only if it lies inside one of `roots`. Renderers that read the SVG themselves use
/// this so that a scene cannot make them read arbitrary files.
pub fn resolve_resource<R: AsRef<std::path::Path>>(
    href: &str,
    base_dir: &std::path::Path,
    roots: &[R],
) -> Option<std::path::PathBuf> {
    let real = std::fs::canonicalize(base_dir.join(href)).ok()?;
    roots
        .iter()
        .filter_map(|r| std::fs::canonicalize(r).ok())
        .any(|r| real.starts_with(&r))
        .then_some(real)
}

impl Scene {
    /// [`resolve_resource`] with this scene's `base_dir` and `resource_roots`.
    pub fn resolve_resource(&self, href: &str) -> Option<std::path::PathBuf> {
        let roots: Vec<&str> = self.resource_roots.iter().map(|r| r.as_str()).collect();
        resolve_resource(href, std::path::Path::new(self.base_dir.as_str()), &roots)
    }
}

/// Installed font families to use for a CSS generic family (`serif`, `sans-serif`,
/// `monospace`, `cursive`, `fantasy`) when the one a font library maps it to by default
/// (fontdb: Times New Roman, Arial, Courier New, Comic Sans MS, Impact) is not installed, as on
/// most Linux systems: the first of these that is installed. Without it, text in
/// `font-family="sans-serif"` silently disappears.
pub fn generic_family_fallbacks(generic: &str) -> &'static [&'static str] {
    const SANS: &[&str] = &[
        "DejaVu Sans",
        "Liberation Sans",
        "Noto Sans",
        "FreeSans",
        "Cantarell",
    ];
    match generic {
        "serif" => &[
            "DejaVu Serif",
            "Liberation Serif",
            "Noto Serif",
            "FreeSerif",
        ],
        "monospace" => &[
            "DejaVu Sans Mono",
            "Liberation Mono",
            "Noto Sans Mono",
            "Noto Mono",
            "FreeMono",
        ],
        "sans-serif" | "cursive" | "fantasy" => SANS,
        _ => &[],
    }
}

/// The generic families to remap: for each CSS generic family whose current font
/// (`current(generic)`) is not installed (`installed(family)`), the first installed
/// [`generic_family_fallbacks`] entry, as `(generic, family)` pairs.
pub fn missing_generic_families(
    current: impl Fn(&str) -> String,
    installed: impl Fn(&str) -> bool,
) -> Vec<(&'static str, &'static str)> {
    ["serif", "sans-serif", "monospace", "cursive", "fantasy"]
        .into_iter()
        .filter(|g| !installed(&current(g)))
        .filter_map(|g| {
            generic_family_fallbacks(g)
                .iter()
                .find(|f| installed(f))
                .map(|f| (g, *f))
        })
        .collect()
}

#[cfg(test)]
mod generic_family_tests {
    #[test]
    fn missing_defaults_fall_back_to_installed_families() {
        let installed =
            |f: &str| matches!(f, "DejaVu Sans" | "Liberation Mono" | "Times New Roman");
        let current = |g: &str| match g {
            "serif" => "Times New Roman".to_string(),
            "sans-serif" => "Arial".into(),
            "monospace" => "Courier New".into(),
            _ => "Impact".into(),
        };
        let m = super::missing_generic_families(current, installed);
        assert_eq!(
            m,
            [
                ("sans-serif", "DejaVu Sans"),
                ("monospace", "Liberation Mono"),
                ("cursive", "DejaVu Sans"),
                ("fantasy", "DejaVu Sans")
            ],
            "serif is installed and kept"
        );
    }
}

/// [`Scene::svg`] as one byte string rather than a sequence of numbers: megabytes of SVG
/// (de)serialize in one copy, not one call per byte. (bincode writes both alike, so the files
/// are the same.)
mod svg_bytes {
    use abi_stable::std_types::RVec;
    use serde::{de, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &RVec<u8>, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_bytes(v.as_slice())
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<RVec<u8>, D::Error> {
        struct Bytes;
        impl<'de> de::Visitor<'de> for Bytes {
            type Value = RVec<u8>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("the SVG's bytes")
            }
            fn visit_bytes<E: de::Error>(self, v: &[u8]) -> Result<RVec<u8>, E> {
                Ok(v.to_vec().into())
            }
            fn visit_byte_buf<E: de::Error>(self, v: Vec<u8>) -> Result<RVec<u8>, E> {
                Ok(v.into())
            }
            fn visit_seq<A: de::SeqAccess<'de>>(self, mut seq: A) -> Result<RVec<u8>, A::Error> {
                let mut out = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(1 << 24));
                while let Some(b) = seq.next_element()? {
                    out.push(b);
                }
                Ok(out.into())
            }
        }
        d.deserialize_byte_buf(Bytes)
    }
}
