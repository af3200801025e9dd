//! The lyon tessellator plugin: lyon 1.0's fill tessellator (both fill rules) and stroke
//! tessellator (width, caps, joins, miter limit; dashes cut before stroking).
//!
//! # Knobs
//! - `tolerance` (1e-4 ..= 10, default 0.1, path units): the largest distance between a curve
//!   and its flattening.
//! - `strokes` (on/off, default on): off tessellates fills only, to compare with fill-only
//!   tessellators.

use vgpu_lyon_common::{SceneTessellator, TessOptions};
use vgpu_plugin_api::{
    knob, Counter, KnobKind, KnobSetting, KnobSpec, KnobValue, PluginError, Scene, Tessellation,
    TessellatorInfo, TessellatorPlugin,
};

/// lyon behind the tessellator interface.
#[derive(Default)]
pub struct LyonTessellator {
    inner: SceneTessellator,
}

/// The knobs of a lyon-based tessellator.
pub fn knobs() -> Vec<KnobSpec> {
    vec![
        vgpu_lyon_common::tolerance_knob(),
        KnobSpec {
            name: "strokes".into(),
            doc: "tessellate strokes too (off: fills only)".into(),
            kind: KnobKind::Bool { default: true },
        },
    ]
}

impl TessellatorPlugin for LyonTessellator {
    fn info(&self) -> TessellatorInfo {
        TessellatorInfo {
            name: "lyon".into(),
            version: "1.0".into(),
            fill: true,
            stroke: true,
            knobs: knobs().into(),
        }
    }

    fn tessellate(
        &mut self,
        scene: &Scene,
        knobs: &[KnobSetting],
    ) -> Result<Tessellation, PluginError> {
        let tolerance = vgpu_lyon_common::tolerance_of(knobs)?;
        let strokes = !matches!(knob(knobs, "strokes"), Some(KnobValue::Bool(false)));
        let (meshes, t) = self
            .inner
            .scene(scene, TessOptions { tolerance, strokes })?;
        Ok(Tessellation {
            meshes: meshes.into(),
            counters: vec![
                Counter::new("vertices", t.vertices as f64),
                Counter::new("triangles", t.triangles as f64),
                Counter::new("fill_triangles", t.fill_triangles as f64),
                Counter::new("stroke_triangles", t.stroke_triangles as f64),
                Counter::new("skipped_strokes", t.skipped_strokes as f64),
            ]
            .into(),
        })
    }
}

vgpu_plugin_api::export_plugin! {
    tessellator: LyonTessellator::default(),
}
