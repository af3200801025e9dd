//! The SVG generator (the thesis' svg-generator): scenes of N primitives of one kind, at
//! random positions and rotations drawn from a seed, all at one fixed scale. Deterministic for
//! a seed.

use std::f64::consts::TAU;
use std::fmt::Write;

use crate::analyze::SplitMix64;

/// A point written with `DIGITS` decimals, by integer arithmetic: `{:.3}` on floats goes
/// through exact decimal conversion, which made writing a 100k-primitive scene slower than
/// parsing it.
#[derive(Clone, Copy)]
struct Fixed<const DIGITS: u32>(f64, f64);

impl<const DIGITS: u32> Fixed<DIGITS> {
    fn coord(f: &mut std::fmt::Formatter<'_>, v: f64) -> std::fmt::Result {
        let scale = 10i64.pow(DIGITS);
        let n = (v * scale as f64).round() as i64;
        let sign = if n < 0 { "-" } else { "" };
        let a = n.unsigned_abs();
        let s = scale as u64;
        write!(f, "{sign}{}.{:0w$}", a / s, a % s, w = DIGITS as usize)
    }
}

impl<const DIGITS: u32> std::fmt::Display for Fixed<DIGITS> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        Self::coord(f, self.0)?;
        f.write_str(" ")?;
        Self::coord(f, self.1)
    }
}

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

/// The SVG text of one generated scene.
pub fn generate(o: &GenerateOptions) -> String {
    if o.layout == Layout::Thesis {
        return generate_thesis(o);
    }
    let mut rng = SplitMix64::new(o.seed ^ (o.kind as u64).wrapping_mul(0x9E37_79B9));
    let mut s = String::with_capacity(o.count * 96 + 256);
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{0}" height="{0}" viewBox="0 0 {0} {0}">"#,
        o.size
    );
    let _ = writeln!(
        s,
        "<!-- vgpu-bench generate: {} {} primitives, seed {}, scale {} -->",
        o.count,
        o.kind.name(),
        o.seed,
        o.scale
    );
    let r = o.scale;
    for _ in 0..o.count {
        let cx = r + unit(&mut rng) * (o.size - 2.0 * r);
        let cy = r + unit(&mut rng) * (o.size - 2.0 * r);
        let rot = unit(&mut rng) * TAU;
        let hue = (unit(&mut rng) * 360.0).round();
        // Points on the circle of radius `k * r` around the centre, at angle `a` after rotation.
        let at = |a: f64, k: f64| -> (f64, f64) {
            let t = a + rot;
            (cx + k * r * t.cos(), cy + k * r * t.sin())
        };
        let f = |p: (f64, f64)| Fixed::<3>(p.0, p.1);
        let d = match o.kind {
            Primitive::Triangle => {
                let p: Vec<_> = (0..3).map(|i| at(i as f64 * TAU / 3.0, 1.0)).collect();
                format!("M{}L{}L{}Z", f(p[0]), f(p[1]), f(p[2]))
            }
            Primitive::Polygon => {
                let mut d = String::with_capacity(96);
                for i in 0..6 {
                    let _ = write!(
                        d,
                        "{}{}",
                        if i == 0 { 'M' } else { 'L' },
                        f(at(i as f64 * TAU / 6.0, 1.0))
                    );
                }
                d + "Z"
            }
            Primitive::Quad => {
                let mut d = format!("M{}", f(at(0.0, 1.0)));
                for i in 0..3 {
                    let a = i as f64 * TAU / 3.0;
                    let _ = write!(
                        d,
                        "Q{} {}",
                        f(at(a + TAU / 6.0, 1.6)),
                        f(at(a + TAU / 3.0, 1.0))
                    );
                }
                d + "Z"
            }
            Primitive::Cubic => {
                let (p0, p1) = (at(0.0, 1.0), at(TAU / 2.0, 1.0));
                format!(
                    "M{}C{} {} {}C{} {} {}Z",
                    f(p0),
                    f(at(TAU * 0.15, 1.4)),
                    f(at(TAU * 0.35, 1.4)),
                    f(p1),
                    f(at(TAU * 0.6, 0.5)),
                    f(at(TAU * 0.9, 0.5)),
                    f(p0)
                )
            }
            Primitive::Bezigon => {
                let mut d = format!("M{}", f(at(0.0, 1.0)));
                for i in 0..4 {
                    let a = i as f64 * TAU / 4.0;
                    let k1 = 0.9 + 0.5 * unit(&mut rng);
                    let k2 = 0.9 + 0.5 * unit(&mut rng);
                    let _ = write!(
                        d,
                        "C{} {} {}",
                        f(at(a + TAU / 12.0, k1)),
                        f(at(a + TAU / 6.0, k2)),
                        f(at(a + TAU / 4.0, 1.0))
                    );
                }
                d + "Z"
            }
            Primitive::Line => {
                let _ = writeln!(
                    s,
                    r#"<path d="M{}L{}" fill="none" stroke="hsl({hue},70%,40%)" stroke-width="{:.3}"/>"#,
                    f(at(0.0, 1.0)),
                    f(at(TAU / 2.0, 1.0)),
                    r / 4.0
                );
                continue;
            }
        };
        let _ = writeln!(s, r#"<path d="{d}" fill="hsl({hue},70%,50%)"/>"#);
    }
    s.push_str("</svg>\n");
    s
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
fn generate_thesis(o: &GenerateOptions) -> String {
    let g = (o.count as f64).sqrt().floor() as usize;
    let n = g * g;
    let mut s = String::with_capacity(n * 96 + 256);
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{0}" height="{0}" viewBox="0 0 100 100">"#,
        o.size
    );
    let _ = writeln!(
        s,
        "<!-- vgpu-bench generate: {n} {} primitives, thesis layout ({g} x {g} grid for {}) -->",
        o.kind.name(),
        o.count
    );
    let (verbs, pts) = unit_shape(o.kind);
    let cell = if g > 0 { 100.0 / g as f64 } else { 0.0 };
    let scale = 0.6 * cell;
    for i in 0..n {
        let (cx, cy) = (
            (i % g) as f64 * cell + cell / 2.0,
            (i / g) as f64 * cell + cell / 2.0,
        );
        let rot = i as f64 / o.count.max(1) as f64 * std::f64::consts::PI;
        let (c, sn) = (rot.cos(), rot.sin());
        let at = |p: (f64, f64)| {
            let (x, y) = (p.0 * scale, p.1 * scale);
            Fixed::<4>(cx + x * c - y * sn, cy + x * sn + y * c)
        };
        let mut d = String::with_capacity(96);
        let mut k = 0;
        for v in verbs.chars() {
            let take = match v {
                'M' | 'L' => 1,
                'Q' => 2,
                'C' => 3,
                _ => 0,
            };
            d.push(v);
            for (j, &p) in pts[k..k + take].iter().enumerate() {
                let _ = write!(d, "{}{}", if j == 0 { "" } else { " " }, at(p));
            }
            k += take;
        }
        let hue = (i * 360 / n.max(1)) as u32;
        if o.kind == Primitive::Line {
            let _ = writeln!(
                s,
                r#"<path d="{d}" fill="none" stroke="hsl({hue},70%,40%)" stroke-width="{:.4}"/>"#,
                scale / 8.0
            );
        } else {
            let _ = writeln!(s, r#"<path d="{d}" fill="hsl({hue},70%,50%)"/>"#);
        }
    }
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_points_round_as_float_formatting_does() {
        let mut rng = SplitMix64::new(3);
        for _ in 0..10_000 {
            let v = (unit(&mut rng) - 0.5) * 2000.0;
            let text = Fixed::<3>(v, -v / 7.0).to_string();
            let (a, b) = text.split_once(' ').expect("two numbers");
            for (t, want) in [(a, v), (b, -v / 7.0)] {
                assert_eq!(t.split_once('.').map(|(_, d)| d.len()), Some(3), "{t}");
                assert!(
                    (t.parse::<f64>().unwrap() - want).abs() <= 0.0005 + 1e-9,
                    "{t} {want}"
                );
            }
        }
        assert_eq!(Fixed::<4>(-0.00004, 12.5).to_string(), "0.0000 12.5000");
        assert_eq!(Fixed::<3>(-1.25, 0.0625).to_string(), "-1.250 0.063");
    }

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
