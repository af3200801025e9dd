//! The `Features` bitset: what a scene uses, and what a renderer supports.
//!
//! Each [`Feature`] is a bit index with a stable name (`"mask"`, `"filter:feGaussianBlur"`).
//! Bits are never reused; new features take new bits in a minor version.

use abi_stable::StableAbi;
use serde::{Deserialize, Serialize};

use crate::scene::{BlendMode, FilterKind};

/// One feature: a bit index into [`Features`].
#[repr(transparent)]
#[derive(StableAbi, Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Feature(pub u8);

/// First bit of the blend modes (`BLEND_BASE + mode`; normal is not a feature).
const BLEND_BASE: u8 = 32;
/// First bit of the filter kinds (`FILTER_BASE + kind`).
const FILTER_BASE: u8 = 64;

#[expect(
    missing_docs,
    reason = "each constant is documented by its name in `name()`"
)]
impl Feature {
    pub const FILL_NONZERO: Feature = Feature(0);
    pub const FILL_EVENODD: Feature = Feature(1);
    pub const STROKE: Feature = Feature(2);
    pub const STROKE_DASH: Feature = Feature(3);
    pub const JOIN_MITER: Feature = Feature(4);
    pub const JOIN_MITER_CLIP: Feature = Feature(5);
    pub const JOIN_ROUND: Feature = Feature(6);
    pub const JOIN_BEVEL: Feature = Feature(7);
    pub const CAP_BUTT: Feature = Feature(8);
    pub const CAP_ROUND: Feature = Feature(9);
    pub const CAP_SQUARE: Feature = Feature(10);
    pub const PAINT_SOLID: Feature = Feature(11);
    pub const PAINT_LINEAR: Feature = Feature(12);
    pub const PAINT_RADIAL: Feature = Feature(13);
    pub const SPREAD_PAD: Feature = Feature(14);
    pub const SPREAD_REFLECT: Feature = Feature(15);
    pub const SPREAD_REPEAT: Feature = Feature(16);
    pub const PATTERN: Feature = Feature(17);
    pub const GROUP_OPACITY: Feature = Feature(18);
    pub const CLIP_PATH: Feature = Feature(19);
    pub const MASK: Feature = Feature(20);
    pub const IMAGE: Feature = Feature(21);
    pub const TEXT: Feature = Feature(22);
    pub const NO_ANTI_ALIAS: Feature = Feature(23);

    /// Bits below this are the plain features named above.
    const PLAIN_COUNT: u8 = 24;

    const PLAIN_NAMES: [&'static str; Feature::PLAIN_COUNT as usize] = [
        "fill:nonzero",
        "fill:evenodd",
        "stroke",
        "stroke:dash",
        "join:miter",
        "join:miter-clip",
        "join:round",
        "join:bevel",
        "cap:butt",
        "cap:round",
        "cap:square",
        "paint:solid",
        "paint:linear-gradient",
        "paint:radial-gradient",
        "spread:pad",
        "spread:reflect",
        "spread:repeat",
        "pattern",
        "group-opacity",
        "clip-path",
        "mask",
        "image",
        "text",
        "no-anti-alias",
    ];

    /// The feature of compositing with `mode` (`None` for normal or unknown modes).
    pub fn blend(mode: BlendMode) -> Option<Feature> {
        (mode != BlendMode::NORMAL && (mode.0 as usize) < BlendMode::NAMES.len())
            .then(|| Feature(BLEND_BASE + mode.0))
    }

    /// The feature of using the filter primitive `kind`.
    pub fn filter(kind: FilterKind) -> Option<Feature> {
        ((kind.0 as usize) < FilterKind::NAMES.len()).then(|| Feature(FILTER_BASE + kind.0))
    }

    /// Every feature this ABI version knows, in bit order.
    pub fn all() -> impl Iterator<Item = Feature> {
        (0..Feature::PLAIN_COUNT)
            .map(Feature)
            .chain((1..BlendMode::NAMES.len() as u8).map(|m| Feature(BLEND_BASE + m)))
            .chain((0..FilterKind::NAMES.len() as u8).map(|k| Feature(FILTER_BASE + k)))
    }

    /// The stable name, e.g. `"mask"`, `"blend:multiply"`, `"filter:feGaussianBlur"`.
    pub fn name(self) -> String {
        let i = self.0;
        if i < Feature::PLAIN_COUNT {
            Feature::PLAIN_NAMES[i as usize].to_string()
        } else if (BLEND_BASE..FILTER_BASE).contains(&i)
            && ((i - BLEND_BASE) as usize) < BlendMode::NAMES.len()
        {
            format!("blend:{}", BlendMode::NAMES[(i - BLEND_BASE) as usize])
        } else if i >= FILTER_BASE && ((i - FILTER_BASE) as usize) < FilterKind::NAMES.len() {
            format!("filter:{}", FilterKind::NAMES[(i - FILTER_BASE) as usize])
        } else {
            format!("feature#{i}")
        }
    }

    /// What a scene does to use this feature, in one line (for the authors' guide).
    pub fn description(self) -> String {
        const PLAIN: [&str; Feature::PLAIN_COUNT as usize] = [
            "a fill under the non-zero rule",
            "a fill under the even-odd rule",
            "a stroke (width in path units, the path's transform applies)",
            "a dashed stroke (dash array and offset)",
            "miter joins, bevelled past the miter limit (SVG's `miter`)",
            "miter joins clipped at the miter limit (SVG 2's `miter-clip`)",
            "round joins",
            "bevel joins",
            "butt caps",
            "round caps",
            "square caps",
            "a solid colour",
            "a linear gradient (stops, spread, gradient transform)",
            "a two-point conical (SVG radial) gradient",
            "a gradient's pad spread",
            "a gradient's reflect spread",
            "a gradient's repeat spread",
            "a pattern paint (tile commands, in `Scene::patterns`)",
            "a layer with group opacity below 1",
            "a layer with a clip path (union of shapes, possibly clipped itself)",
            "a layer with a luminance or alpha mask",
            "a raster image (RGBA8, straight alpha, placed by a transform)",
            "text (already converted to paths by the host)",
            "a fill or stroke without anti-aliasing (shape-rendering=\"crispEdges\")",
        ];
        let i = self.0;
        if i < Feature::PLAIN_COUNT {
            PLAIN[i as usize].to_string()
        } else if (BLEND_BASE..FILTER_BASE).contains(&i) {
            format!(
                "a layer composited with the CSS blend mode `{}`",
                BlendMode::NAMES[(i - BLEND_BASE) as usize]
            )
        } else {
            format!(
                "a layer filtered by `{}`",
                FilterKind::NAMES[(i - FILTER_BASE) as usize]
            )
        }
    }

    /// The guide's table of every feature: `| name | what uses it |` rows in bit order.
    pub fn markdown_table() -> String {
        let mut out = String::from("| feature | a scene uses it when it has |\n| --- | --- |\n");
        for f in Feature::all() {
            out.push_str(&format!("| `{}` | {} |\n", f.name(), f.description()));
        }
        out
    }

    /// Looks a feature up by its stable name.
    pub fn from_name(name: &str) -> Option<Feature> {
        Feature::all().find(|f| f.name() == name)
    }
}

/// A set of [`Feature`]s.
#[repr(C)]
#[derive(StableAbi, Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Features {
    bits: [u64; 2],
}

impl Features {
    /// The empty set.
    pub const EMPTY: Features = Features { bits: [0; 2] };

    /// Every feature this ABI version knows.
    pub fn all() -> Features {
        Feature::all().collect()
    }

    /// What most vector renderers draw, the starting point of a renderer's declaration: both
    /// fill rules; strokes with dashes, miter, round and bevel joins and every cap; solid,
    /// linear and radial paints with every spread; group opacity, clip paths, masks; text (as
    /// the host's paths). Add and remove with [`Features::with`] and [`Features::without`].
    pub fn common() -> Features {
        [
            Feature::FILL_NONZERO,
            Feature::FILL_EVENODD,
            Feature::STROKE,
            Feature::STROKE_DASH,
            Feature::JOIN_MITER,
            Feature::JOIN_ROUND,
            Feature::JOIN_BEVEL,
            Feature::CAP_BUTT,
            Feature::CAP_ROUND,
            Feature::CAP_SQUARE,
            Feature::PAINT_SOLID,
            Feature::PAINT_LINEAR,
            Feature::PAINT_RADIAL,
            Feature::SPREAD_PAD,
            Feature::SPREAD_REFLECT,
            Feature::SPREAD_REPEAT,
            Feature::GROUP_OPACITY,
            Feature::CLIP_PATH,
            Feature::MASK,
            Feature::TEXT,
        ]
        .into_iter()
        .collect()
    }

    /// The set with `fs` added.
    pub fn with(mut self, fs: &[Feature]) -> Features {
        for &f in fs {
            self.insert(f);
        }
        self
    }

    /// The set without `fs`.
    pub fn without(self, fs: &[Feature]) -> Features {
        self.difference(&fs.iter().copied().collect())
    }

    /// Adds `f`.
    pub fn insert(&mut self, f: Feature) {
        self.bits[(f.0 / 64) as usize] |= 1u64 << (f.0 % 64);
    }

    /// Whether `f` is in the set.
    pub fn contains(&self, f: Feature) -> bool {
        self.bits[(f.0 / 64) as usize] & (1u64 << (f.0 % 64)) != 0
    }

    /// The union of both sets.
    pub fn union(&self, other: &Features) -> Features {
        Features {
            bits: [self.bits[0] | other.bits[0], self.bits[1] | other.bits[1]],
        }
    }

    /// What `self` has that `other` lacks.
    pub fn difference(&self, other: &Features) -> Features {
        Features {
            bits: [self.bits[0] & !other.bits[0], self.bits[1] & !other.bits[1]],
        }
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.bits == [0; 2]
    }

    /// The members in bit order.
    pub fn iter(&self) -> impl Iterator<Item = Feature> + '_ {
        (0..128u8).map(Feature).filter(move |f| self.contains(*f))
    }

    /// The members' names in bit order.
    pub fn names(&self) -> Vec<String> {
        self.iter().map(Feature::name).collect()
    }
}

impl FromIterator<Feature> for Features {
    fn from_iter<I: IntoIterator<Item = Feature>>(iter: I) -> Self {
        let mut set = Features::EMPTY;
        for f in iter {
            set.insert(f);
        }
        set
    }
}

impl std::fmt::Display for Features {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.names().join(", "))
    }
}

// Serialized as the list of names, so JSON output stays readable and survives bit changes.
impl Serialize for Features {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.names())
    }
}

impl<'de> Deserialize<'de> for Features {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let names = Vec::<String>::deserialize(d)?;
        names
            .iter()
            .map(|n| {
                Feature::from_name(n)
                    .ok_or_else(|| serde::de::Error::custom(format!("unknown feature `{n}`")))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_declaration_starts_from_the_common_set() {
        let common = Features::common();
        assert!(common.contains(Feature::MASK) && common.contains(Feature::TEXT));
        assert!(!common.contains(Feature::IMAGE) && !common.contains(Feature::JOIN_MITER_CLIP));
        let f = common
            .with(&[Feature::IMAGE])
            .without(&[Feature::MASK, Feature::PATTERN]);
        assert!(f.contains(Feature::IMAGE) && !f.contains(Feature::MASK));
        assert_eq!(f.iter().count(), common.iter().count());
    }

    #[test]
    fn names_round_trip_for_every_feature() {
        for f in Feature::all() {
            assert_eq!(Feature::from_name(&f.name()), Some(f), "{}", f.name());
        }
        assert_eq!(Feature::all().count(), 24 + 16 + 17);
    }

    #[test]
    fn set_operations() {
        let a: Features = [Feature::MASK, Feature::STROKE].into_iter().collect();
        let b: Features = [Feature::STROKE].into_iter().collect();
        assert_eq!(a.difference(&b).names(), vec!["mask"]);
        assert!(a.union(&b).contains(Feature::STROKE));
        let blur = Feature::filter(FilterKind::GAUSSIAN_BLUR).unwrap();
        assert_eq!(blur.name(), "filter:feGaussianBlur");
        assert_eq!(
            Feature::blend(BlendMode::MULTIPLY).unwrap().name(),
            "blend:multiply"
        );
        assert!(Feature::blend(BlendMode::NORMAL).is_none());
    }
}
