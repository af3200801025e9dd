//! 2D affine transforms as `[a, b, c, d, e, f]`: from the display list's, composed, inverted,
//! and their largest scale (which sets the tessellation tolerance in path units).

use vgpu_plugin_api as api;

/// An affine map as (a, b, c, d, e, f).
pub(crate) type Affine = [f32; 6];

pub(crate) fn affine(t: &api::Transform) -> Affine {
    [t.a, t.b, t.c, t.d, t.e, t.f]
}

pub(crate) fn mul(s: Affine, t: Affine) -> Affine {
    [
        s[0] * t[0] + s[2] * t[1],
        s[1] * t[0] + s[3] * t[1],
        s[0] * t[2] + s[2] * t[3],
        s[1] * t[2] + s[3] * t[3],
        s[0] * t[4] + s[2] * t[5] + s[4],
        s[1] * t[4] + s[3] * t[5] + s[5],
    ]
}

pub(crate) fn invert(t: Affine) -> Option<Affine> {
    let det = t[0] * t[3] - t[1] * t[2];
    if det.abs() < 1e-12 || !det.is_finite() {
        return None;
    }
    let (a, b, c, d) = (t[3] / det, -t[1] / det, -t[2] / det, t[0] / det);
    Some([a, b, c, d, -(a * t[4] + c * t[5]), -(b * t[4] + d * t[5])])
}

/// The largest stretch of a linear map (its largest singular value bound).
pub(crate) fn max_scale(t: Affine) -> f32 {
    (t[0].hypot(t[1])).max(t[2].hypot(t[3])).max(1e-6)
}
