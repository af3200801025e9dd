//! The SVG generator (the thesis' svg-generator): scenes of N primitives of one kind, at
//! random positions and rotations drawn from a seed, all at one fixed scale. Deterministic for
//! a seed.

use std::f64::consts::TAU;

use crate::analyze::SplitMix64;

/// A kind of primitive.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "snake_case")]
pub enum Primitive {
    /// A filled triangle (3 line segments).
    Triangle,
    /// A filled shape of 3 quadratic curves.
    Quad,
    /// A filled shape of 2 cubic curves.
    Cubic,
    /// A stroked line segment (no fill).
    Line,
    /// A filled hexagon (6 line segments).
    Polygon,
    /// A filled shape of 4 cubic curves.
    Bezigon,
}

impl Primitive {
    /// Every kind, in a stable order.
    pub const ALL: [Primitive; 6] = [
        Primitive::Triangle,
        Primitive::Quad,
        Primitive::Cubic,
        Primitive::Line,
        Primitive::Polygon,
        Primitive::Bezigon,
    ];

    /// The kind's name.
    pub fn name(self) -> &'static str {
        match self {
            Primitive::Triangle => "triangle",
            Primitive::Quad => "quad",
            Primitive::Cubic => "cubic",
            Primitive::Line => "line",
            Primitive::Polygon => "polygon",
            Primitive::Bezigon => "bezigon",
        }
    }
}

/// Where the primitives go.
#[derive(
    Clone,
    Copy,
    Debug,
    Default,
    PartialEq,
    Eq,
    clap::ValueEnum,
    serde::Serialize,
    serde::Deserialize,
)]
#[serde(rename_all = "snake_case")]
pub enum Layout {
    /// Random positions and rotations on the canvas, every primitive the same size.
    #[default]
    Random,
    /// The thesis' svg-generator: in a `viewBox="0 0 100 100"`, a floor(sqrt N) x floor(sqrt N)
    /// grid of one unit shape (corners at +-0.5) scaled to 60% of its cell, so primitives
    /// shrink as N grows, the i-th rotated by i/N pi; a triangle is `M L L Z`, a quadratic
    /// `M Q Z` and a cubic `M C Z` (one segment each). Draws floor(sqrt N)^2 primitives.
    Thesis,
}

impl Layout {
    /// How many primitives a scene of `count` has in this layout.
    pub fn drawn(self, count: usize) -> usize {
        match self {
            Layout::Random => count,
            Layout::Thesis => {
                let g = (count as f64).sqrt().floor() as usize;
                g * g
            }
        }
    }
}

/// What to generate.
#[derive(Clone, Copy, Debug)]
pub struct GenerateOptions {
    /// Kind of primitive.
    pub kind: Primitive,
    /// How many.
    pub count: usize,
    /// Seed of positions, rotations and colours.
    pub seed: u64,
    /// Canvas side in pixels.
    pub size: f64,
    /// Radius of every primitive in pixels (random layout).
    pub scale: f64,
    /// Where the primitives go.
    pub layout: Layout,
}

impl GenerateOptions {
    /// `count` primitives of `kind` on the default 512 px canvas at scale 8.
    pub fn new(kind: Primitive, count: usize, seed: u64) -> Self {
        GenerateOptions {
            kind,
            count,
            seed,
            size: 512.0,
            scale: 8.0,
            layout: Layout::Random,
        }
    }

    /// The same in the thesis' grid layout.
    pub fn thesis(kind: Primitive, count: usize) -> Self {
        GenerateOptions {
            layout: Layout::Thesis,
            ..GenerateOptions::new(kind, count, 0)
        }
    }
}

fn unit(rng: &mut SplitMix64) -> f64 {
    (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
}

/// A point in units of `10^-digits` of the drawing's user space: the SVG text writes it
/// exactly, and the display list holds the value that text parses to.
pub(crate) type Fx = (i64, i64);

/// One segment of a generated outline.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Seg {
    Move(Fx),
    Line(Fx),
    Quad(Fx, Fx),
    Cubic(Fx, Fx, Fx),
    Close,
}

/// One generated primitive: its outline, its colour and, for a line, its stroke width (in the
/// same fixed units as the points); the others are filled.
pub(crate) struct Shape {
    pub(crate) segs: Vec<Seg>,
    pub(crate) rgb: [u8; 3],
    pub(crate) stroke: Option<i64>,
}

/// A generated scene before it is written: the canvas, its user space and the primitives.
pub(crate) struct Drawing {
    /// Canvas side in pixels.
    pub(crate) size: f64,
    /// Side of the `viewBox` (user units).
    pub(crate) view_box: f64,
    /// Decimals of every coordinate.
    pub(crate) digits: u32,
    /// What the file's comment says.
    pub(crate) comment: String,
    pub(crate) shapes: Vec<Shape>,
}

/// The CSS `hsl(hue, saturation, lightness)` colour as 8-bit sRGB.
fn hsl(hue: f64, s: f64, l: f64) -> [u8; 3] {
    let a = s * l.min(1.0 - l);
    let f = |n: f64| {
        let k = (n + hue / 30.0) % 12.0;
        let v = l - a * (k - 3.0).min(9.0 - k).clamp(-1.0, 1.0);
        (v * 255.0).round().clamp(0.0, 255.0) as u8
    };
    [f(0.0), f(8.0), f(4.0)]
}

/// The SVG text of one generated scene.
pub fn generate(o: &GenerateOptions) -> String {
    super::drawn::svg_text(&drawing(o))
}

/// The primitives of one generated scene (see [`generate`]).
pub(crate) fn drawing(o: &GenerateOptions) -> Drawing {
    if o.layout == Layout::Thesis {
        return drawing_thesis(o);
    }
    let mut rng = SplitMix64::new(o.seed ^ (o.kind as u64).wrapping_mul(0x9E37_79B9));
    let r = o.scale;
    let fx = |p: (f64, f64)| ((p.0 * 1000.0).round() as i64, (p.1 * 1000.0).round() as i64);
    let mut shapes = Vec::with_capacity(o.count);
    for _ in 0..o.count {
        let cx = r + unit(&mut rng) * (o.size - 2.0 * r);
        let cy = r + unit(&mut rng) * (o.size - 2.0 * r);
        let rot = unit(&mut rng) * TAU;
        let hue = (unit(&mut rng) * 360.0).round();
        // Points on the circle of radius `k * r` around the centre, at angle `a` after rotation.
        let at = |a: f64, k: f64| -> Fx {
            let t = a + rot;
            fx((cx + k * r * t.cos(), cy + k * r * t.sin()))
        };
        let mut segs = Vec::with_capacity(8);
        match o.kind {
            Primitive::Triangle => {
                segs.push(Seg::Move(at(0.0, 1.0)));
                for i in 1..3 {
                    segs.push(Seg::Line(at(i as f64 * TAU / 3.0, 1.0)));
                }
            }
            Primitive::Polygon => {
                segs.push(Seg::Move(at(0.0, 1.0)));
                for i in 1..6 {
                    segs.push(Seg::Line(at(i as f64 * TAU / 6.0, 1.0)));
                }
            }
            Primitive::Quad => {
                segs.push(Seg::Move(at(0.0, 1.0)));
                for i in 0..3 {
                    let a = i as f64 * TAU / 3.0;
                    segs.push(Seg::Quad(at(a + TAU / 6.0, 1.6), at(a + TAU / 3.0, 1.0)));
                }
            }
            Primitive::Cubic => {
                let (p0, p1) = (at(0.0, 1.0), at(TAU / 2.0, 1.0));
                segs.push(Seg::Move(p0));
                segs.push(Seg::Cubic(at(TAU * 0.15, 1.4), at(TAU * 0.35, 1.4), p1));
                segs.push(Seg::Cubic(at(TAU * 0.6, 0.5), at(TAU * 0.9, 0.5), p0));
            }
            Primitive::Bezigon => {
                segs.push(Seg::Move(at(0.0, 1.0)));
                for i in 0..4 {
                    let a = i as f64 * TAU / 4.0;
                    let k1 = 0.9 + 0.5 * unit(&mut rng);
                    let k2 = 0.9 + 0.5 * unit(&mut rng);
                    segs.push(Seg::Cubic(
                        at(a + TAU / 12.0, k1),
                        at(a + TAU / 6.0, k2),
                        at(a + TAU / 4.0, 1.0),
                    ));
                }
            }
            Primitive::Line => {
                segs.push(Seg::Move(at(0.0, 1.0)));
                segs.push(Seg::Line(at(TAU / 2.0, 1.0)));
            }
        }
        let stroke = (o.kind == Primitive::Line).then(|| (r / 4.0 * 1000.0).round() as i64);
        if stroke.is_none() {
            segs.push(Seg::Close);
        }
        let rgb = hsl(hue, 0.7, if stroke.is_some() { 0.4 } else { 0.5 });
        shapes.push(Shape { segs, rgb, stroke });
    }
    Drawing {
        size: o.size,
        view_box: o.size,
        digits: 3,
        comment: format!(
            "vgpu-bench generate: {} {} primitives, seed {}, scale {}",
            o.count,
            o.kind.name(),
            o.seed,
            o.scale
        ),
        shapes,
    }
}

/// The unit shape of `kind` (corners at +-0.5) as path segments of points.
fn unit_shape(kind: Primitive) -> (&'static str, Vec<(f64, f64)>) {
    use std::f64::consts::PI;
    match kind {
        Primitive::Triangle => ("MLLZ", vec![(-0.5, 0.5), (0.5, 0.5), (0.0, -0.5)]),
        Primitive::Quad => ("MQZ", vec![(-0.5, 0.5), (0.0, -0.5), (0.5, 0.5)]),
        Primitive::Cubic => (
            "MCZ",
            vec![(-0.5, 0.5), (-0.5, -0.5), (0.5, -0.5), (0.5, 0.5)],
        ),
        Primitive::Line => ("ML", vec![(-0.5, -0.5), (0.5, 0.5)]),
        Primitive::Polygon => (
            "MLLLLLZ",
            (0..6)
                .map(|i| {
                    let a = i as f64 * PI / 3.0;
                    (0.5 * a.cos(), 0.5 * a.sin())
                })
                .collect(),
        ),
        Primitive::Bezigon => {
            let k = 0.5 * 0.5523;
            (
                "MCCCCZ",
                vec![
                    (0.5, 0.0),
                    (0.5, k),
                    (k, 0.5),
                    (0.0, 0.5),
                    (-k, 0.5),
                    (-0.5, k),
                    (-0.5, 0.0),
                    (-0.5, -k),
                    (-k, -0.5),
                    (0.0, -0.5),
                    (k, -0.5),
                    (0.5, -k),
                    (0.5, 0.0),
                ],
            )
        }
    }
}

/// The thesis layout (see [`Layout::Thesis`]); coordinates are written out, not transformed.
fn drawing_thesis(o: &GenerateOptions) -> Drawing {
    let g = (o.count as f64).sqrt().floor() as usize;
    let n = g * g;
    let (verbs, pts) = unit_shape(o.kind);
    let cell = if g > 0 { 100.0 / g as f64 } else { 0.0 };
    let scale = 0.6 * cell;
    let mut shapes = Vec::with_capacity(n);
    for i in 0..n {
        let (cx, cy) = (
            (i % g) as f64 * cell + cell / 2.0,
            (i / g) as f64 * cell + cell / 2.0,
        );
        let rot = i as f64 / o.count.max(1) as f64 * std::f64::consts::PI;
        let (c, sn) = (rot.cos(), rot.sin());
        let at = |p: (f64, f64)| -> Fx {
            let (x, y) = (p.0 * scale, p.1 * scale);
            let (x, y) = (cx + x * c - y * sn, cy + x * sn + y * c);
            ((x * 1e4).round() as i64, (y * 1e4).round() as i64)
        };
        let mut segs = Vec::with_capacity(verbs.len());
        let mut k = 0;
        for v in verbs.chars() {
            segs.push(match v {
                'M' => Seg::Move(at(pts[k])),
                'L' => Seg::Line(at(pts[k])),
                'Q' => Seg::Quad(at(pts[k]), at(pts[k + 1])),
                'C' => Seg::Cubic(at(pts[k]), at(pts[k + 1]), at(pts[k + 2])),
                _ => Seg::Close,
            });
            k += match v {
                'M' | 'L' => 1,
                'Q' => 2,
                'C' => 3,
                _ => 0,
            };
        }
        let hue = (i * 360 / n.max(1)) as f64;
        let stroke = (o.kind == Primitive::Line).then(|| (scale / 8.0 * 1e4).round() as i64);
        let rgb = hsl(hue, 0.7, if stroke.is_some() { 0.4 } else { 0.5 });
        shapes.push(Shape { segs, rgb, stroke });
    }
    Drawing {
        size: o.size,
        view_box: 100.0,
        digits: 4,
        comment: format!(
            "vgpu-bench generate: {n} {} primitives, thesis layout ({g} x {g} grid for {})",
            o.kind.name(),
            o.count
        ),
        shapes,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deterministic_for_a_seed_and_counts_primitives() {
        for kind in Primitive::ALL {
            let a = generate(&GenerateOptions::new(kind, 37, 7));
            assert_eq!(a, generate(&GenerateOptions::new(kind, 37, 7)), "{kind:?}");
            assert_ne!(a, generate(&GenerateOptions::new(kind, 37, 8)), "{kind:?}");
            assert_eq!(a.matches("<path ").count(), 37, "{kind:?}");
        }
    }

    #[test]
    fn the_thesis_layout_is_a_shrinking_grid_of_single_segment_shapes() {
        let svg = generate(&GenerateOptions::thesis(Primitive::Quad, 10));
        // floor(sqrt 10) = 3: a 3 x 3 grid.
        assert_eq!(svg.matches("<path ").count(), 9);
        assert_eq!(Layout::Thesis.drawn(10), 9);
        assert!(svg.contains(r#"viewBox="0 0 100 100""#));
        let first = svg.lines().find(|l| l.starts_with("<path")).unwrap();
        assert_eq!(first.matches('Q').count(), 1, "{first}");
        assert!(first.contains('Z'));
        // Primitives shrink as N grows: 60% of a cell.
        let big = generate(&GenerateOptions::thesis(Primitive::Triangle, 4));
        let small = generate(&GenerateOptions::thesis(Primitive::Triangle, 400));
        let width = |svg: &str| -> f64 {
            let line = svg.lines().find(|l| l.starts_with("<path")).unwrap();
            let d = line.split('"').nth(1).unwrap();
            let nums: Vec<f64> = d
                .split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-'))
                .filter_map(|t| t.parse().ok())
                .collect();
            let xs: Vec<f64> = nums.iter().step_by(2).copied().collect();
            xs.iter().cloned().fold(f64::MIN, f64::max)
                - xs.iter().cloned().fold(f64::MAX, f64::min)
        };
        assert!(width(&big) > 5.0 * width(&small));
    }
}
