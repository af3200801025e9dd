// wgpu-tess composite pass: a layer (premultiplied) times opacity, clip coverage and mask
// coverage, drawn as one full-screen triangle into the parent target.

struct Composite {
    opacity: f32,
    // 0 none, 1 luminance, 2 alpha.
    mask_kind: u32,
    has_clip: u32,
    _pad: u32,
    // Output pixels -> mask rect space (inverse of the mask transform).
    mi: vec4<f32>,
    mt: vec2<f32>,
    _pad2: vec2<f32>,
    // The mask rect: x, y, width, height.
    rect: vec4<f32>,
};

@group(0) @binding(0) var layer_tex: texture_2d<f32>;
@group(0) @binding(1) var clip_tex: texture_2d<f32>;
@group(0) @binding(2) var mask_tex: texture_2d<f32>;
@group(0) @binding(3) var<uniform> comp: Composite;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let x = f32((i << 1u) & 2u) * 2.0 - 1.0;
    let y = f32(i & 2u) * 2.0 - 1.0;
    return vec4<f32>(x, y, 0.0, 1.0);
}

@fragment
fn fs_composite(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let ip = vec2<i32>(pos.xy);
    var c = textureLoad(layer_tex, ip, 0) * comp.opacity;
    if (comp.has_clip == 1u) {
        c = c * textureLoad(clip_tex, ip, 0).a;
    }
    if (comp.mask_kind != 0u) {
        let q = vec2<f32>(comp.mi.x * pos.x + comp.mi.z * pos.y + comp.mt.x, comp.mi.y * pos.x + comp.mi.w * pos.y + comp.mt.y);
        let inside = q.x >= comp.rect.x && q.y >= comp.rect.y && q.x <= comp.rect.x + comp.rect.z && q.y <= comp.rect.y + comp.rect.w;
        let m = textureLoad(mask_tex, ip, 0);
        var cov = m.a;
        if (comp.mask_kind == 1u) {
            let rgb = select(vec3<f32>(0.0), m.rgb / m.a, m.a > 0.0);
            cov = dot(rgb, vec3<f32>(0.2125, 0.7154, 0.0721)) * m.a;
        }
        c = c * select(0.0, cov, inside);
    }
    return c;
}
