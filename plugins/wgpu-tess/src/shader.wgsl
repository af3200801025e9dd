// wgpu-tess fill pipeline: every fill and stroke of a scene, paint evaluated per fragment.

struct Draw {
    // Path space -> output pixels: columns (a, b), (c, d), (e, f).
    m: vec4<f32>,
    t: vec2<f32>,
    // 0 solid, 1 linear, 2 radial.
    kind: u32,
    // 0 pad, 1 reflect, 2 repeat.
    spread: u32,
    // Solid: straight-alpha colour. Linear: start.xy, end.xy. Radial: center.xy, radius, focal radius.
    p0: vec4<f32>,
    // Radial: focal.xy.
    p1: vec4<f32>,
    // Path space -> gradient space (inverse of the gradient transform).
    g: vec4<f32>,
    gt: vec2<f32>,
    stop_first: u32,
    stop_count: u32,
    opacity: f32,
    _pad0: f32,
    _pad1: f32,
    _pad2: f32,
};

struct Globals {
    size: vec2<f32>,
    _pad: vec2<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;
@group(0) @binding(1) var<storage, read> draws: array<Draw>;
// Two vec4 per stop: (offset, 0, 0, 0), straight-alpha colour.
@group(0) @binding(2) var<storage, read> stops: array<vec4<f32>>;

struct VsOut {
    @builtin(position) pos: vec4<f32>,
    @location(0) grad: vec2<f32>,
    @location(1) @interpolate(flat) draw: u32,
    // Solid paints are resolved per vertex: the fragment shader then reads no storage.
    @location(2) @interpolate(flat) solid: vec4<f32>,
    @location(3) @interpolate(flat) kind: u32,
};

@vertex
fn vs_main(@location(0) p: vec2<f32>, @location(1) draw: u32) -> VsOut {
    let d = draws[draw];
    let px = vec2<f32>(d.m.x * p.x + d.m.z * p.y + d.t.x, d.m.y * p.x + d.m.w * p.y + d.t.y);
    var out: VsOut;
    out.pos = vec4<f32>(px.x / globals.size.x * 2.0 - 1.0, 1.0 - px.y / globals.size.y * 2.0, 0.0, 1.0);
    out.grad = vec2<f32>(d.g.x * p.x + d.g.z * p.y + d.gt.x, d.g.y * p.x + d.g.w * p.y + d.gt.y);
    out.draw = draw;
    out.kind = d.kind;
    let a = d.p0.a * d.opacity;
    out.solid = vec4<f32>(d.p0.rgb * a, a);
    return out;
}

fn spread(t: f32, mode: u32) -> f32 {
    if (mode == 2u) {
        return t - floor(t);
    }
    if (mode == 1u) {
        let r = t - 2.0 * floor(t * 0.5);
        return select(r, 2.0 - r, r > 1.0);
    }
    return clamp(t, 0.0, 1.0);
}

fn gradient_color(d: Draw, t_in: f32) -> vec4<f32> {
    let t = spread(t_in, d.spread);
    let first = d.stop_first;
    let n = d.stop_count;
    var c = stops[2u * first + 1u];
    if (t <= stops[2u * first].x) {
        return c;
    }
    for (var i = 1u; i < n; i = i + 1u) {
        let o1 = stops[2u * (first + i)].x;
        let c1 = stops[2u * (first + i) + 1u];
        if (t <= o1) {
            let o0 = stops[2u * (first + i - 1u)].x;
            let c0 = stops[2u * (first + i - 1u) + 1u];
            let f = select(0.0, (t - o0) / (o1 - o0), o1 > o0);
            return mix(c0, c1, f);
        }
        c = c1;
    }
    return c;
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    if (in.kind == 0u) {
        return in.solid;
    }
    let d = draws[in.draw];
    var color: vec4<f32>;
    if (d.kind == 1u) {
        let a = d.p0.xy;
        let v = d.p0.zw - a;
        let l2 = dot(v, v);
        // A zero-length gradient paints its last stop (SVG).
        let t = select(1.0, dot(in.grad - a, v) / l2, l2 > 0.0);
        color = gradient_color(d, t);
    } else {
        // Two-point conical gradient: the largest t whose circle, centred between the focal
        // point and the centre, passes through the point with a non-negative radius.
        let c = d.p0.xy;
        let r = d.p0.z;
        let fr = d.p0.w;
        let f = d.p1.xy;
        let cd = c - f;
        let pd = in.grad - f;
        let dr = r - fr;
        let a = dot(cd, cd) - dr * dr;
        let b = dot(pd, cd) + fr * dr;
        let c0 = dot(pd, pd) - fr * fr;
        var t = 0.0;
        var ok = true;
        if (abs(a) < 1e-6) {
            t = select(0.0, c0 / (2.0 * b), abs(b) > 1e-12);
            ok = fr + t * dr >= 0.0 && abs(b) > 1e-12;
        } else {
            let disc = b * b - a * c0;
            if (disc < 0.0) {
                ok = false;
            } else {
                let s = sqrt(disc);
                let t1 = (b + s) / a;
                let t2 = (b - s) / a;
                t = max(t1, t2);
                if (fr + t * dr < 0.0) {
                    t = min(t1, t2);
                }
                ok = fr + t * dr >= 0.0;
            }
        }
        color = select(vec4<f32>(0.0), gradient_color(d, t), ok);
    }
    let a = color.a * d.opacity;
    return vec4<f32>(color.rgb * a, a);
}

