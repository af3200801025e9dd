//! The libtess2 tessellator plugin: fills only (both fill rules), through libtess2's vendored C
//! source. Paths are flattened with lyon at the `tolerance` knob, so both tessellators see the
//! same polygons.
//!
//! # Limitations
//! No strokes: it declares `stroke: false`, strokes of a scene are skipped and counted
//! (`skipped_strokes`).

use std::os::raw::{c_int, c_void};

use tess2_sys::{
    tessAddContour, tessDeleteTess, tessGetElementCount, tessGetElements, tessGetVertexCount,
    tessGetVertices, tessNewTess, tessTesselate, TESStesselator, TessElementType, TessWindingRule,
};
use vgpu_plugin_api as api;
use vgpu_plugin_api::{
    Command, Counter, KnobSetting, Mesh, PluginError, Scene, Tessellation, TessellatorInfo,
    TessellatorPlugin,
};

/// libtess2 behind the tessellator interface.
pub struct Libtess2 {
    tess: *mut TESStesselator,
}

impl Default for Libtess2 {
    fn default() -> Self {
        // SAFETY: a null allocator asks libtess2 for its default (malloc).
        Libtess2 {
            tess: unsafe { tessNewTess(std::ptr::null_mut()) },
        }
    }
}

impl Drop for Libtess2 {
    fn drop(&mut self) {
        if !self.tess.is_null() {
            // SAFETY: created by tessNewTess, deleted once.
            unsafe { tessDeleteTess(self.tess) };
        }
    }
}

impl Libtess2 {
    fn fill(
        &mut self,
        path: &api::Path,
        rule: api::FillRule,
        tolerance: f32,
        command: u32,
    ) -> Result<Mesh, PluginError> {
        if self.tess.is_null() {
            return Err(PluginError::internal(
                "libtess2 could not allocate a tessellator",
            ));
        }
        let lyon_path = vgpu_lyon_common::to_lyon(path)?;
        let polys = vgpu_lyon_common::flatten(&lyon_path, tolerance);
        let mut added = 0;
        for poly in &polys {
            // A closed polyline repeats its first point; libtess2 closes contours itself.
            let pts: &[lyon_point::Point] = if poly.len() > 1 && poly[0] == poly[poly.len() - 1] {
                &poly[..poly.len() - 1]
            } else {
                poly
            };
            if pts.len() < 3 {
                continue;
            }
            let flat: Vec<f32> = pts.iter().flat_map(|p| [p.x, p.y]).collect();
            // SAFETY: `flat` holds pts.len() vertices of 2 f32s, stride 8 bytes; libtess2 copies.
            unsafe {
                tessAddContour(
                    self.tess,
                    2,
                    flat.as_ptr() as *const c_void,
                    8,
                    pts.len() as c_int,
                );
            }
            added += 1;
        }
        if added == 0 {
            return Ok(Mesh {
                command,
                ..Mesh::default()
            });
        }
        let winding = match rule {
            api::FillRule::EVEN_ODD => TessWindingRule::TESS_WINDING_ODD,
            _ => TessWindingRule::TESS_WINDING_NONZERO,
        };
        // SAFETY: the tessellator holds the contours added above; outputs are read before the
        // next call, which invalidates them.
        unsafe {
            let ok = tessTesselate(
                self.tess,
                winding,
                TessElementType::TESS_POLYGONS,
                3,
                2,
                std::ptr::null_mut(),
            );
            if ok != 1 {
                return Err(PluginError::internal(
                    "libtess2 failed (out of memory or invalid input)",
                ));
            }
            let nv = tessGetVertexCount(self.tess).max(0) as usize;
            let ne = tessGetElementCount(self.tess).max(0) as usize;
            let verts = std::slice::from_raw_parts(tessGetVertices(self.tess), nv * 2);
            let elems = std::slice::from_raw_parts(tessGetElements(self.tess), ne * 3);
            let vertices: Vec<api::Point> = verts
                .chunks_exact(2)
                .map(|c| api::Point { x: c[0], y: c[1] })
                .collect();
            let indices: Vec<u32> = elems.iter().map(|&i| i as u32).collect();
            if indices.iter().any(|&i| i as usize >= nv) {
                return Err(PluginError::internal(
                    "libtess2 returned an index out of range",
                ));
            }
            Ok(Mesh {
                command,
                vertices: vertices.into(),
                indices: indices.into(),
            })
        }
    }
}

mod lyon_point {
    pub use vgpu_lyon_common::LyonPoint as Point;
}

impl TessellatorPlugin for Libtess2 {
    fn info(&self) -> TessellatorInfo {
        TessellatorInfo {
            name: "libtess2".into(),
            version: "1.0.2 (tess2-sys 0.0.1)".into(),
            fill: true,
            stroke: false,
            knobs: vec![vgpu_lyon_common::tolerance_knob()].into(),
        }
    }

    fn tessellate(
        &mut self,
        scene: &Scene,
        knobs: &[KnobSetting],
    ) -> Result<Tessellation, PluginError> {
        let tolerance = vgpu_lyon_common::tolerance_of(knobs)?;
        let mut meshes = Vec::new();
        let (mut vertices, mut triangles, mut skipped) = (0usize, 0usize, 0usize);
        for (i, cmd) in scene.commands.iter().enumerate() {
            match cmd {
                Command::Fill(f) => {
                    let path = scene.paths.get(f.path as usize).ok_or_else(|| {
                        PluginError::invalid_input(format!("command {i} names a missing path"))
                    })?;
                    let mesh = self.fill(path, f.rule, tolerance, i as u32)?;
                    vertices += mesh.vertices.len();
                    triangles += mesh.indices.len() / 3;
                    meshes.push(mesh);
                }
                Command::Stroke(_) => skipped += 1,
                _ => {}
            }
        }
        Ok(Tessellation {
            meshes: meshes.into(),
            counters: vec![
                Counter::new("vertices", vertices as f64),
                Counter::new("triangles", triangles as f64),
                Counter::new("fill_triangles", triangles as f64),
                Counter::new("stroke_triangles", 0.0),
                Counter::new("skipped_strokes", skipped as f64),
            ]
            .into(),
        })
    }
}

vgpu_plugin_api::export_plugin! {
    tessellator: Libtess2::default(),
}
