//! Batching and encoding: the display list tessellated and packed into one vertex and index
//! buffer with per-draw data, split into passes (layers for opacity, clips and masks), and
//! encoded into a frame.

use crate::affine::{affine, invert, max_scale, mul, Affine};
use crate::gpu::{CompositeData, DrawData, Target, Vertex};
use crate::WgpuTess;
use std::collections::HashMap;
use std::ops::Range;
use vgpu_lyon_common::TessOptions;
use vgpu_plugin_api as api;
use vgpu_plugin_api::{Command, Paint, PluginError, Scene};

pub(crate) enum Item {
    Draws(Range<u32>),
    Composite(usize),
}

pub(crate) struct Pass {
    pub(crate) target: usize,
    pub(crate) clear: bool,
    pub(crate) items: Vec<Item>,
}

pub(crate) struct Prepared {
    pub(crate) width: u32,
    pub(crate) height: u32,
    pub(crate) msaa: u32,
    pub(crate) vertices: wgpu::Buffer,
    pub(crate) indices: wgpu::Buffer,
    pub(crate) fill_bind: wgpu::BindGroup,
    pub(crate) composite_binds: Vec<wgpu::BindGroup>,
    pub(crate) targets: Vec<Target>,
    pub(crate) passes: Vec<Pass>,
    pub(crate) readback: vgpu_wgpu_common::Readback,
    pub(crate) counters: Vec<(&'static str, f64)>,
    pub(crate) frames: u64,
}

/// What `prepare` builds before it touches the GPU: geometry, draws and the pass list.
#[derive(Default)]
pub(crate) struct Builder {
    pub(crate) vertices: Vec<Vertex>,
    pub(crate) indices: Vec<u32>,
    pub(crate) draws: Vec<DrawData>,
    pub(crate) stops: Vec<[f32; 4]>,
    pub(crate) passes: Vec<Pass>,
    pub(crate) composites: Vec<(CompositeData, usize, Option<usize>, Option<usize>)>,
    /// (role, depth) -> target index; index 0 is the output.
    pub(crate) targets: HashMap<(u8, usize), usize>,
    pub(crate) target_count: usize,
    pub(crate) triangles: usize,
}

pub(crate) const ROLE_LAYER: u8 = 0;

pub(crate) const ROLE_CLIP: u8 = 1;

pub(crate) const ROLE_MASK: u8 = 2;

impl Builder {
    /// The offscreen target for a role at a nesting depth, allocated on first use (index 0
    /// is the output).
    pub(crate) fn target(&mut self, role: u8, depth: usize) -> usize {
        if let Some(&i) = self.targets.get(&(role, depth)) {
            return i;
        }
        self.target_count += 1;
        self.targets.insert((role, depth), self.target_count);
        self.target_count
    }

    pub(crate) fn open(&mut self, target: usize, clear: bool) {
        self.passes.push(Pass {
            target,
            clear,
            items: Vec::new(),
        });
    }

    pub(crate) fn push_range(&mut self, range: Range<u32>) {
        let pass = self.passes.last_mut().expect("a pass is open");
        if let Some(Item::Draws(last)) = pass.items.last_mut() {
            if last.end == range.start {
                last.end = range.end;
                return;
            }
        }
        pass.items.push(Item::Draws(range));
    }
}

pub(crate) struct Ctx<'a> {
    pub(crate) scene: &'a Scene,
    /// Canvas -> output pixels.
    pub(crate) view: Affine,
    pub(crate) tolerance: f32,
}

impl WgpuTess {
    pub(crate) fn paint(
        b: &mut Builder,
        paint: &Paint,
        opacity: f32,
    ) -> Result<DrawData, PluginError> {
        let mut d = DrawData {
            opacity,
            g: [1.0, 0.0, 0.0, 1.0],
            ..Default::default()
        };
        let stops = |b: &mut Builder, stops: &[api::GradientStop]| -> (u32, u32) {
            let first = (b.stops.len() / 2) as u32;
            for s in stops {
                b.stops.push([s.offset, 0.0, 0.0, 0.0]);
                b.stops.push([s.color.r, s.color.g, s.color.b, s.color.a]);
            }
            (first, stops.len() as u32)
        };
        let gradient = |d: &mut DrawData, t: &api::Transform| -> bool {
            match invert(affine(t)) {
                Some(g) => {
                    d.g = [g[0], g[1], g[2], g[3]];
                    d.gt = [g[4], g[5]];
                    true
                }
                None => false,
            }
        };
        match paint {
            Paint::Solid(c) => {
                d.kind = 0;
                d.p0 = [c.r, c.g, c.b, c.a];
            }
            Paint::LinearGradient(l) => {
                d.kind = 1;
                d.spread = l.spread.0 as u32;
                d.p0 = [l.start.x, l.start.y, l.end.x, l.end.y];
                (d.stop_first, d.stop_count) = stops(b, &l.stops);
                if !gradient(&mut d, &l.transform) || l.stops.is_empty() {
                    d.opacity = 0.0;
                }
            }
            Paint::RadialGradient(r) => {
                d.kind = 2;
                d.spread = r.spread.0 as u32;
                d.p0 = [r.center.x, r.center.y, r.radius, r.focal_radius];
                d.p1 = [r.focal.x, r.focal.y, 0.0, 0.0];
                (d.stop_first, d.stop_count) = stops(b, &r.stops);
                if !gradient(&mut d, &r.transform) || r.stops.is_empty() {
                    d.opacity = 0.0;
                }
            }
            Paint::Pattern(_) => return Err(PluginError::unsupported("pattern paint")),
        }
        Ok(d)
    }

    /// Tessellates one fill or stroke and appends it as a draw; returns its index range.
    pub(crate) fn draw(
        &mut self,
        b: &mut Builder,
        ctx: &Ctx<'_>,
        command: &Command,
        data: Option<DrawData>,
    ) -> Result<Option<Range<u32>>, PluginError> {
        let (transform, paint, opacity) = match command {
            Command::Fill(f) => (affine(&f.transform), &f.paint, f.opacity),
            Command::Stroke(s) => (affine(&s.transform), &s.paint, s.opacity),
            _ => return Ok(None),
        };
        let m = mul(ctx.view, transform);
        let tolerance = ctx.tolerance / max_scale(m);
        // Hairlines: a stroke thinner than one output pixel is drawn one pixel wide with its
        // opacity scaled by its width (as Skia and resvg do), instead of breaking up under MSAA.
        let mut hairline = 1.0f32;
        let widened;
        let command = match command {
            Command::Stroke(s) => {
                let device_width = s.style.width * (m[0] * m[3] - m[1] * m[2]).abs().sqrt();
                if device_width > 0.0 && device_width < 1.0 {
                    hairline = device_width;
                    let mut wide = s.clone();
                    wide.style.width = s.style.width / device_width;
                    widened = Command::Stroke(wide);
                    &widened
                } else {
                    command
                }
            }
            _ => command,
        };
        let mesh = match self.tess.command_mesh(
            &ctx.scene.paths,
            command,
            0,
            TessOptions {
                tolerance,
                strokes: true,
            },
        ) {
            Some(m) => m?,
            None => return Ok(None),
        };
        let mut d = match data {
            Some(d) => d,
            None => WgpuTess::paint(b, paint, opacity * hairline)?,
        };
        d.m = [m[0], m[1], m[2], m[3]];
        d.t = [m[4], m[5]];
        let draw = b.draws.len() as u32;
        b.draws.push(d);
        let base = b.vertices.len() as u32;
        b.vertices.extend(mesh.vertices.iter().map(|p| Vertex {
            pos: [p.x, p.y],
            draw,
        }));
        let start = b.indices.len() as u32;
        b.indices.extend(mesh.indices.iter().map(|i| i + base));
        b.triangles += mesh.indices.len() / 3;
        Ok(Some(start..b.indices.len() as u32))
    }

    /// Appends the passes that draw `commands` into `target`.
    pub(crate) fn encode(
        &mut self,
        b: &mut Builder,
        ctx: &Ctx<'_>,
        commands: &[Command],
        target: usize,
        clear: bool,
        depth: usize,
    ) -> Result<(), PluginError> {
        b.open(target, clear);
        let mut i = 0;
        while i < commands.len() {
            match &commands[i] {
                Command::Fill(_) | Command::Stroke(_) => {
                    if let Some(r) = self.draw(b, ctx, &commands[i], None)? {
                        b.push_range(r);
                    }
                }
                Command::PushLayer(layer) => {
                    let end = matching_pop(commands, i)?;
                    if layer.blend != api::BlendMode::NORMAL {
                        return Err(PluginError::unsupported(format!(
                            "blend mode {}",
                            layer.blend.0
                        )));
                    }
                    if !layer.filters.is_empty() {
                        return Err(PluginError::unsupported("filters"));
                    }
                    let layer_target = b.target(ROLE_LAYER, depth);
                    self.encode(b, ctx, &commands[i + 1..end], layer_target, true, depth + 1)?;
                    let clip = match layer.clip {
                        abi_stable::std_types::ROption::RSome(ci) => {
                            let clip = ctx.scene.clips.get(ci as usize).ok_or_else(|| {
                                PluginError::invalid_input("layer names a missing clip")
                            })?;
                            if clip.clip.is_some() {
                                return Err(PluginError::unsupported("nested clip-path"));
                            }
                            let t = b.target(ROLE_CLIP, depth);
                            b.open(t, true);
                            let white = DrawData {
                                opacity: 1.0,
                                p0: [1.0; 4],
                                g: [1.0, 0.0, 0.0, 1.0],
                                ..Default::default()
                            };
                            for shape in clip.shapes.iter() {
                                let fill = Command::Fill(api::Fill {
                                    path: shape.path,
                                    transform: shape.transform,
                                    paint: Paint::Solid(api::Color {
                                        r: 1.0,
                                        g: 1.0,
                                        b: 1.0,
                                        a: 1.0,
                                    }),
                                    opacity: 1.0,
                                    rule: shape.rule,
                                    anti_alias: true,
                                });
                                if let Some(r) = self.draw(b, ctx, &fill, Some(white))? {
                                    b.push_range(r);
                                }
                            }
                            Some(t)
                        }
                        abi_stable::std_types::ROption::RNone => None,
                    };
                    let mut comp = CompositeData {
                        opacity: layer.opacity,
                        mask_kind: 0,
                        has_clip: clip.is_some() as u32,
                        _pad: 0,
                        mi: [1.0, 0.0, 0.0, 1.0],
                        mt: [0.0, 0.0],
                        _pad2: [0.0, 0.0],
                        rect: [0.0; 4],
                    };
                    let mask = match layer.mask {
                        abi_stable::std_types::ROption::RSome(mi) => {
                            let mask = ctx.scene.masks.get(mi as usize).ok_or_else(|| {
                                PluginError::invalid_input("layer names a missing mask")
                            })?;
                            if mask.mask.is_some() {
                                return Err(PluginError::unsupported("mask on a mask"));
                            }
                            let t = b.target(ROLE_MASK, depth);
                            let commands: Vec<Command> = mask.commands.iter().cloned().collect();
                            self.encode(b, ctx, &commands, t, true, depth + 1)?;
                            comp.mask_kind = if mask.kind == api::MaskKind::ALPHA {
                                2
                            } else {
                                1
                            };
                            let inv =
                                invert(mul(ctx.view, affine(&mask.transform))).unwrap_or([0.0; 6]);
                            comp.mi = [inv[0], inv[1], inv[2], inv[3]];
                            comp.mt = [inv[4], inv[5]];
                            comp.rect =
                                [mask.rect.x, mask.rect.y, mask.rect.width, mask.rect.height];
                            Some(t)
                        }
                        abi_stable::std_types::ROption::RNone => None,
                    };
                    b.composites.push((comp, layer_target, clip, mask));
                    b.open(target, false);
                    b.passes
                        .last_mut()
                        .expect("just opened")
                        .items
                        .push(Item::Composite(b.composites.len() - 1));
                    i = end;
                }
                Command::PopLayer => return Err(PluginError::invalid_input("unbalanced PopLayer")),
                Command::Image(_) => return Err(PluginError::unsupported("image")),
            }
            i += 1;
        }
        Ok(())
    }
}

/// The index of the `PopLayer` closing the `PushLayer` at `start`.
pub(crate) fn matching_pop(commands: &[Command], start: usize) -> Result<usize, PluginError> {
    let mut depth = 0;
    for (i, c) in commands.iter().enumerate().skip(start) {
        match c {
            Command::PushLayer(_) => depth += 1,
            Command::PopLayer => {
                depth -= 1;
                if depth == 0 {
                    return Ok(i);
                }
            }
            _ => {}
        }
    }
    Err(PluginError::invalid_input("PushLayer without PopLayer"))
}
