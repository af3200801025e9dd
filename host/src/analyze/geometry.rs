//! Geometry checks on tessellations, in f64: how far a mesh's outline is from the true path,
//! and areas.

use std::collections::HashMap;

use vgpu_plugin_api as api;

/// A point in f64.
pub type P = [f64; 2];

fn lerp(a: P, b: P, t: f64) -> P {
    [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t]
}

fn dist(a: P, b: P) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Distance from `p` to the segment `a..b`.
pub fn point_segment_distance(p: P, a: P, b: P) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    if len2 == 0.0 {
        return dist(p, a);
    }
    let t = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0);
    dist(p, [a[0] + t * dx, a[1] + t * dy])
}

/// The true outline of a path: each subpath as a polyline whose chords are within `chord` of
/// the curves (uniform steps, sized from a bound on the second derivative), closed subpaths
/// ending at their start.
pub fn sample_outline(path: &api::Path, chord: f64) -> Vec<Vec<P>> {
    let pts: Vec<P> = path
        .points
        .iter()
        .map(|p| [p.x as f64, p.y as f64])
        .collect();
    let mut polys = Vec::new();
    let mut cur: Vec<P> = Vec::new();
    let mut start = [0.0, 0.0];
    let mut i = 0;
    // Uniform subdivision of a curve with |B''| <= m has chord error <= m dt^2 / 8.
    let steps =
        |m: f64| -> usize { ((m / (8.0 * chord)).sqrt().ceil() as usize).clamp(1, 1 << 16) };
    for v in path.verbs.iter() {
        match *v {
            api::Verb::MOVE_TO => {
                if cur.len() > 1 {
                    polys.push(std::mem::take(&mut cur));
                }
                start = pts[i];
                cur = vec![start];
                i += 1;
            }
            api::Verb::LINE_TO => {
                cur.push(pts[i]);
                i += 1;
            }
            api::Verb::QUAD_TO => {
                let (p0, p1, p2) = (*cur.last().unwrap_or(&start), pts[i], pts[i + 1]);
                let m = 2.0
                    * dist(
                        [p0[0] - 2.0 * p1[0] + p2[0], p0[1] - 2.0 * p1[1] + p2[1]],
                        [0.0, 0.0],
                    );
                let n = steps(m);
                for k in 1..=n {
                    let t = k as f64 / n as f64;
                    cur.push(lerp(lerp(p0, p1, t), lerp(p1, p2, t), t));
                }
                i += 2;
            }
            api::Verb::CUBIC_TO => {
                let (p0, p1, p2, p3) = (
                    *cur.last().unwrap_or(&start),
                    pts[i],
                    pts[i + 1],
                    pts[i + 2],
                );
                let d = |a: P, b: P, c: P| {
                    dist(
                        [a[0] - 2.0 * b[0] + c[0], a[1] - 2.0 * b[1] + c[1]],
                        [0.0, 0.0],
                    )
                };
                let m = 6.0 * d(p0, p1, p2).max(d(p1, p2, p3));
                let n = steps(m);
                for k in 1..=n {
                    let t = k as f64 / n as f64;
                    let a = lerp(lerp(p0, p1, t), lerp(p1, p2, t), t);
                    let b = lerp(lerp(p1, p2, t), lerp(p2, p3, t), t);
                    cur.push(lerp(a, b, t));
                }
                i += 3;
            }
            api::Verb::CLOSE => {
                cur.push(start);
                polys.push(std::mem::take(&mut cur));
                cur = vec![start];
            }
            _ => {}
        }
    }
    if cur.len() > 1 {
        polys.push(cur);
    }
    polys
}

/// Edges of a triangle mesh used by exactly one triangle: the outline of a fill. Vertices are
/// matched by position, so duplicated vertices do not create false outline edges.
pub fn boundary_edges(mesh: &api::Mesh) -> Vec<(P, P)> {
    let key = |p: &api::Point| (p.x.to_bits(), p.y.to_bits());
    type Key = (u32, u32);
    let mut count: HashMap<(Key, Key), (usize, P, P)> = HashMap::new();
    for tri in mesh.indices.chunks_exact(3) {
        for (a, b) in [(tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])] {
            let (Some(pa), Some(pb)) =
                (mesh.vertices.get(a as usize), mesh.vertices.get(b as usize))
            else {
                continue;
            };
            let (ka, kb) = (key(pa), key(pb));
            if ka == kb {
                continue;
            }
            let k = if ka < kb { (ka, kb) } else { (kb, ka) };
            let e = count.entry(k).or_insert((
                0,
                [pa.x as f64, pa.y as f64],
                [pb.x as f64, pb.y as f64],
            ));
            e.0 += 1;
        }
    }
    count
        .into_values()
        .filter(|(n, _, _)| *n == 1)
        .map(|(_, a, b)| (a, b))
        .collect()
}

/// Segments bucketed in a uniform grid, for nearest-segment queries.
struct Grid {
    cell: f64,
    cells: HashMap<(i64, i64), Vec<usize>>,
    segs: Vec<(P, P)>,
}

impl Grid {
    fn new(segs: Vec<(P, P)>, cell: f64) -> Grid {
        let mut cells: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
        for (i, (a, b)) in segs.iter().enumerate() {
            let (x0, x1) = (a[0].min(b[0]), a[0].max(b[0]));
            let (y0, y1) = (a[1].min(b[1]), a[1].max(b[1]));
            for cx in (x0 / cell).floor() as i64..=(x1 / cell).floor() as i64 {
                for cy in (y0 / cell).floor() as i64..=(y1 / cell).floor() as i64 {
                    cells.entry((cx, cy)).or_default().push(i);
                }
            }
        }
        Grid { cell, cells, segs }
    }

    /// Distance from `p` to the nearest segment.
    fn nearest(&self, p: P) -> f64 {
        let (cx, cy) = (
            (p[0] / self.cell).floor() as i64,
            (p[1] / self.cell).floor() as i64,
        );
        let mut best = f64::INFINITY;
        for dx in -1..=1 {
            for dy in -1..=1 {
                if let Some(list) = self.cells.get(&(cx + dx, cy + dy)) {
                    for &i in list {
                        let (a, b) = self.segs[i];
                        best = best.min(point_segment_distance(p, a, b));
                    }
                }
            }
        }
        if best <= self.cell {
            return best;
        }
        // Nothing within one cell: look everywhere (rare: a large error).
        self.segs
            .iter()
            .map(|(a, b)| point_segment_distance(p, *a, *b))
            .fold(f64::INFINITY, f64::min)
    }
}

/// Symmetric Hausdorff distance between a true outline (polylines) and a mesh outline
/// (segments), sampling each segment at `per_segment` points; `None` if either is empty.
pub fn outline_distance(truth: &[Vec<P>], edges: &[(P, P)], per_segment: usize) -> Option<f64> {
    let truth_segs: Vec<(P, P)> = truth
        .iter()
        .flat_map(|l| l.windows(2).map(|w| (w[0], w[1])))
        .collect();
    if truth_segs.is_empty() || edges.is_empty() {
        return None;
    }
    let mean_len = |s: &[(P, P)]| s.iter().map(|(a, b)| dist(*a, *b)).sum::<f64>() / s.len() as f64;
    let cell = (mean_len(edges).max(mean_len(&truth_segs)) * 2.0).max(1e-6);
    let edge_grid = Grid::new(edges.to_vec(), cell);
    let truth_grid = Grid::new(truth_segs.clone(), cell);
    let sample = |segs: &[(P, P)], grid: &Grid| -> f64 {
        let mut worst: f64 = 0.0;
        for (a, b) in segs {
            for k in 0..=per_segment {
                let p = lerp(*a, *b, k as f64 / per_segment as f64);
                worst = worst.max(grid.nearest(p));
            }
        }
        worst
    };
    Some(sample(&truth_segs, &edge_grid).max(sample(edges, &truth_grid)))
}

/// Geometric error of a fill tessellation: the distance between the fill's mesh outline and
/// the path's true outline (sampled with chords within `chord`).
pub fn fill_error(path: &api::Path, mesh: &api::Mesh, chord: f64) -> Option<f64> {
    outline_distance(&sample_outline(path, chord), &boundary_edges(mesh), 4)
}

/// Signed area of a closed polygon (shoelace; counter-clockwise positive in y-up axes).
pub fn polygon_area(points: &[P]) -> f64 {
    let n = points.len();
    (0..n)
        .map(|i| {
            let (a, b) = (points[i], points[(i + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum::<f64>()
        / 2.0
}

/// Total unsigned area of a mesh's triangles.
pub fn mesh_area(mesh: &api::Mesh) -> f64 {
    mesh.indices
        .chunks_exact(3)
        .filter_map(|t| {
            let p = |i: u32| {
                mesh.vertices
                    .get(i as usize)
                    .map(|v| [v.x as f64, v.y as f64])
            };
            Some(polygon_area(&[p(t[0])?, p(t[1])?, p(t[2])?]).abs())
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square_mesh() -> api::Mesh {
        let v = |x: f32, y: f32| api::Point { x, y };
        api::Mesh {
            command: 0,
            vertices: vec![v(0.0, 0.0), v(1.0, 0.0), v(1.0, 1.0), v(0.0, 1.0)].into(),
            indices: vec![0, 1, 2, 0, 2, 3].into(),
        }
    }

    #[test]
    fn square_outline_and_area() {
        let m = square_mesh();
        assert_eq!(boundary_edges(&m).len(), 4, "the diagonal is interior");
        assert!((mesh_area(&m) - 1.0).abs() < 1e-12);
        let p = |x: f32, y: f32| api::Point { x, y };
        let path = api::Path {
            verbs: vec![
                api::Verb::MOVE_TO,
                api::Verb::LINE_TO,
                api::Verb::LINE_TO,
                api::Verb::LINE_TO,
                api::Verb::CLOSE,
            ]
            .into(),
            points: vec![p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0), p(0.0, 1.0)].into(),
        };
        assert!(fill_error(&path, &m, 1e-6).unwrap() < 1e-9);
    }

    #[test]
    fn outline_distance_sees_a_displaced_edge() {
        let truth = vec![vec![[0.0, 0.0], [10.0, 0.0]]];
        let edges = vec![([0.0, 0.5], [10.0, 0.5])];
        let d = outline_distance(&truth, &edges, 4).unwrap();
        assert!((d - 0.5).abs() < 1e-12, "{d}");
    }

    #[test]
    fn sampled_quadratic_is_within_chord() {
        let p = |x: f32, y: f32| api::Point { x, y };
        let path = api::Path {
            verbs: vec![api::Verb::MOVE_TO, api::Verb::QUAD_TO].into(),
            points: vec![p(0.0, 0.0), p(50.0, 100.0), p(100.0, 0.0)].into(),
        };
        let poly = &sample_outline(&path, 1e-3)[0];
        // The curve's apex is at (50, 50).
        let near = poly
            .iter()
            .map(|q| dist(*q, [50.0, 50.0]))
            .fold(f64::INFINITY, f64::min);
        assert!(near < 1e-3);
        assert!(poly.len() > 100);
    }
}

/// Which points a fill covers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rule {
    /// Non-zero winding.
    NonZero,
    /// Odd winding.
    EvenOdd,
}

/// The area a set of polygons covers under a fill rule, in f64. Each polygon is closed
/// implicitly. Exact for polygons (see [`fill_area_within`]).
pub fn fill_area(polygons: &[Vec<P>], rule: Rule) -> f64 {
    match fill_area_within(polygons, rule, None) {
        Ok(a) => a,
        Err(_) => unreachable!("no deadline"),
    }
}

/// An analysis that ran past its budget.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OverBudget {
    /// The edges it was working on.
    pub edges: usize,
}

/// [`fill_area`] with a deadline. A sweep from top to bottom over an active-edge list: the
/// plane is cut into horizontal slabs at every vertex and at every crossing of two edges
/// adjacent in the list (two edges that cross inside a slab are adjacent just before the
/// first crossing), so inside each slab the order is fixed and the covered length is linear
/// in y. O((n + k) a log a) for n edges, k crossings and a edges active at once.
pub fn fill_area_within(
    polygons: &[Vec<P>],
    rule: Rule,
    deadline: Option<std::time::Instant>,
) -> Result<f64, OverBudget> {
    let mut edges: Vec<(P, P, i32)> = Vec::new();
    for poly in polygons {
        let n = poly.len();
        for i in 0..n {
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            if a[1] != b[1] && a.iter().chain(b.iter()).all(|v| v.is_finite()) {
                let dir = if b[1] > a[1] { 1 } else { -1 };
                let (lo, hi) = if a[1] < b[1] { (a, b) } else { (b, a) };
                edges.push((lo, hi, dir));
            }
        }
    }
    if edges.is_empty() {
        return Ok(0.0);
    }
    let over = OverBudget { edges: edges.len() };
    edges.sort_by(|a, b| a.0[1].total_cmp(&b.0[1]));
    let mut stops: Vec<f64> = edges.iter().flat_map(|(a, b, _)| [a[1], b[1]]).collect();
    stops.sort_by(f64::total_cmp);
    stops.dedup();
    let x_at =
        |e: &(P, P, i32), y: f64| e.0[0] + (e.1[0] - e.0[0]) * (y - e.0[1]) / (e.1[1] - e.0[1]);
    let mut area = 0.0;
    let mut active: Vec<usize> = Vec::new();
    let mut next_edge = 0;
    let mut stop = 0;
    let mut y = stops[0];
    let mut steps = 0u64;
    loop {
        while stop < stops.len() && stops[stop] <= y {
            stop += 1;
        }
        let Some(&next_stop) = stops.get(stop) else {
            break;
        };
        steps += 1;
        if steps.is_multiple_of(256) && deadline.is_some_and(|d| std::time::Instant::now() > d) {
            return Err(over);
        }
        // Edges spanning [y, next_stop).
        while next_edge < edges.len() && edges[next_edge].0[1] <= y {
            active.push(next_edge);
            next_edge += 1;
        }
        active.retain(|&i| edges[i].1[1] > y);
        // Find the slab [y, end): no two active edges cross strictly inside it. In the order at
        // the slab's middle, that holds when x is also in order (within a hair) at both ends
        // (two segments cross at most once); otherwise an adjacent pair out of order at an end
        // crosses inside, and the slab is cut there and tried again.
        let scale = active
            .iter()
            .map(|&i| edges[i].0[0].abs().max(edges[i].1[0].abs()))
            .fold(y.abs().max(1.0), f64::max);
        let hair = 1e-12 * scale;
        let mut end = next_stop;
        loop {
            let mid = 0.5 * (y + end);
            active.sort_by(|&i, &j| x_at(&edges[i], mid).total_cmp(&x_at(&edges[j], mid)));
            let mut cut = end;
            for w in active.windows(2) {
                let (e, f) = (&edges[w[0]], &edges[w[1]]);
                let out_of_order =
                    x_at(e, y) > x_at(f, y) + hair || x_at(e, end) > x_at(f, end) + hair;
                if out_of_order {
                    if let Some(c) = crossing_y(e, f) {
                        if c > y + hair && c < cut - hair {
                            cut = c;
                        }
                    }
                }
            }
            if cut >= end {
                break;
            }
            end = cut;
        }
        let mid = 0.5 * (y + end);
        let mut winding = 0;
        let mut len = 0.0;
        for k in 0..active.len() {
            winding += edges[active[k]].2;
            let inside = match rule {
                Rule::NonZero => winding != 0,
                Rule::EvenOdd => winding % 2 != 0,
            };
            if inside && k + 1 < active.len() {
                len += x_at(&edges[active[k + 1]], mid) - x_at(&edges[active[k]], mid);
            }
        }
        area += len * (end - y);
        y = end;
    }
    Ok(area)
}

/// The y where two edges cross strictly inside both, if they do.
fn crossing_y(e: &(P, P, i32), f: &(P, P, i32)) -> Option<f64> {
    let (p, r) = (e.0, [e.1[0] - e.0[0], e.1[1] - e.0[1]]);
    let (q, s) = (f.0, [f.1[0] - f.0[0], f.1[1] - f.0[1]]);
    let den = r[0] * s[1] - r[1] * s[0];
    if den == 0.0 {
        return None;
    }
    let qp = [q[0] - p[0], q[1] - p[1]];
    let t = (qp[0] * s[1] - qp[1] * s[0]) / den;
    let u = (qp[0] * r[1] - qp[1] * r[0]) / den;
    (t > 0.0 && t < 1.0 && u > 0.0 && u < 1.0).then(|| p[1] + t * r[1])
}

/// The perimeter of a set of closed polygons.
pub fn perimeter(polygons: &[Vec<P>]) -> f64 {
    polygons
        .iter()
        .map(|p| {
            (0..p.len())
                .map(|i| dist(p[i], p[(i + 1) % p.len()]))
                .sum::<f64>()
        })
        .sum()
}

#[cfg(test)]
mod area_tests {
    use super::*;

    #[test]
    fn exact_on_polygons() {
        let square = vec![vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]];
        assert_eq!(fill_area(&square, Rule::NonZero), 1.0);
        assert_eq!(fill_area(&square, Rule::EvenOdd), 1.0);
        // Bow-tie (10,10)-(90,90)-(90,10)-(10,90): two triangles of 1600 each.
        let bowtie = vec![vec![[10.0, 10.0], [90.0, 90.0], [90.0, 10.0], [10.0, 90.0]]];
        assert!((fill_area(&bowtie, Rule::NonZero) - 3200.0).abs() < 1e-9);
        assert!((fill_area(&bowtie, Rule::EvenOdd) - 3200.0).abs() < 1e-9);
        // Nested same-direction squares: nonzero fills all, even-odd leaves the hole.
        let nested = vec![
            vec![[5.0, 5.0], [95.0, 5.0], [95.0, 95.0], [5.0, 95.0]],
            vec![[20.0, 20.0], [80.0, 20.0], [80.0, 80.0], [20.0, 80.0]],
        ];
        assert!((fill_area(&nested, Rule::NonZero) - 8100.0).abs() < 1e-9);
        assert!((fill_area(&nested, Rule::EvenOdd) - 4500.0).abs() < 1e-9);
        // Pentagram: even-odd leaves the centre pentagon out.
        let star: Vec<P> = (0..5)
            .map(|k| {
                let a = -std::f64::consts::FRAC_PI_2 + k as f64 * 4.0 * std::f64::consts::PI / 5.0;
                [a.cos(), a.sin()]
            })
            .collect();
        let (nz, eo) = (
            fill_area(std::slice::from_ref(&star), Rule::NonZero),
            fill_area(&[star], Rule::EvenOdd),
        );
        assert!(nz > eo && eo > 0.0, "{nz} {eo}");
        // The pentagram's pieces: five points around a pentagon (R = 1, r = R cos72/cos36).
        let pentagon = |r: f64| 2.5 * r * r * (72f64.to_radians()).sin();
        let inner = 72f64.to_radians().cos() / 36f64.to_radians().cos();
        assert!((nz - (eo + pentagon(inner))).abs() < 1e-12, "{nz} {eo}");
    }

    /// The old slab method, every edge in every slab at every pairwise crossing: the
    /// reference for the sweep on small inputs.
    fn brute(polygons: &[Vec<P>], rule: Rule) -> f64 {
        let mut edges = Vec::new();
        for poly in polygons {
            for i in 0..poly.len() {
                let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
                if a[1] != b[1] {
                    let (lo, hi) = if a[1] < b[1] { (a, b) } else { (b, a) };
                    edges.push((lo, hi, if b[1] > a[1] { 1 } else { -1 }));
                }
            }
        }
        let mut ys: Vec<f64> = edges.iter().flat_map(|(a, b, _)| [a[1], b[1]]).collect();
        for i in 0..edges.len() {
            for j in i + 1..edges.len() {
                ys.extend(crossing_y(&edges[i], &edges[j]));
            }
        }
        ys.sort_by(f64::total_cmp);
        ys.dedup();
        let mut area = 0.0;
        for w in ys.windows(2) {
            let mid = 0.5 * (w[0] + w[1]);
            let mut xs: Vec<(f64, i32)> = edges
                .iter()
                .filter(|e| e.0[1] <= mid && mid < e.1[1])
                .map(|e| {
                    (
                        e.0[0] + (e.1[0] - e.0[0]) * (mid - e.0[1]) / (e.1[1] - e.0[1]),
                        e.2,
                    )
                })
                .collect();
            xs.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut winding = 0;
            for k in 0..xs.len() {
                winding += xs[k].1;
                let inside = match rule {
                    Rule::NonZero => winding != 0,
                    Rule::EvenOdd => winding % 2 != 0,
                };
                if inside && k + 1 < xs.len() {
                    area += (xs[k + 1].0 - xs[k].0) * (w[1] - w[0]);
                }
            }
        }
        area
    }

    #[test]
    fn the_sweep_matches_the_brute_force_on_tangled_outlines() {
        // Deterministic pseudo-random self-crossing polygons.
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for n in [3, 5, 8, 13, 40] {
            let polys: Vec<Vec<P>> = (0..3)
                .map(|_| (0..n).map(|_| [rnd() * 100.0, rnd() * 100.0]).collect())
                .collect();
            for rule in [Rule::NonZero, Rule::EvenOdd] {
                let (a, b) = (fill_area(&polys, rule), brute(&polys, rule));
                assert!(
                    (a - b).abs() <= 1e-9 * b.max(1.0),
                    "n {n} {rule:?}: {a} vs {b}"
                );
            }
        }
    }

    #[test]
    fn a_deadline_stops_the_sweep() {
        let star: Vec<P> = (0..20_000)
            .map(|k| {
                let a = k as f64 * 0.5 * std::f64::consts::PI * 1.0001;
                [a.cos() * 100.0, a.sin() * 100.0]
            })
            .collect();
        let past = std::time::Instant::now();
        assert_eq!(
            fill_area_within(&[star], Rule::NonZero, Some(past)),
            Err(OverBudget { edges: 20_000 })
        );
    }
}
