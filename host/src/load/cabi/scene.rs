//! The display list as the C structs of `vgpu_plugin.h` version 2, built once per scene. Paths,
//! stops, dashes and image pixels are not copied: the C structs point into the Rust scene,
//! which the worker keeps alive for the whole job (every prepare and render of it).

use std::ffi::{c_char, CString};

use vgpu_plugin_api as api;
use vgpu_plugin_api::{Command, PluginError, Scene};

use super::ffi;

/// A scene in C form, and everything its pointers point to that the Rust scene does not hold.
pub struct CScene {
    /// The address of the Rust scene this was built from (to reuse it for the same scene).
    pub source: *const Scene,
    paths: Vec<ffi::Path>,
    commands: Vec<ffi::Command>,
    #[expect(dead_code, reason = "owned: the masks point into these lists")]
    mask_commands: Vec<Vec<ffi::Command>>,
    #[expect(dead_code, reason = "owned: the clips point into these lists")]
    clip_shapes: Vec<Vec<ffi::ClipShape>>,
    clips: Vec<ffi::Clip>,
    masks: Vec<ffi::Mask>,
    #[expect(
        dead_code,
        reason = "owned: the scene's string pointers point into these"
    )]
    strings: Vec<CString>,
    roots: Vec<*const c_char>,
    /// The `vgpu_scene` handed to `prepare`.
    pub scene: ffi::Scene,
}

fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "")).expect("NULs removed")
}

const NO_PAINT: ffi::Paint = ffi::Paint {
    kind: 0,
    spread: 0,
    color: api::Color {
        r: 0.0,
        g: 0.0,
        b: 0.0,
        a: 0.0,
    },
    start: api::Point { x: 0.0, y: 0.0 },
    end: api::Point { x: 0.0, y: 0.0 },
    focal: api::Point { x: 0.0, y: 0.0 },
    center: api::Point { x: 0.0, y: 0.0 },
    focal_radius: 0.0,
    radius: 0.0,
    stops: std::ptr::null(),
    stop_count: 0,
    transform: api::Transform::IDENTITY,
};

const NO_STROKE: ffi::StrokeStyle = ffi::StrokeStyle {
    width: 0.0,
    cap: 0,
    join: 0,
    miter_limit: 4.0,
    dashes: std::ptr::null(),
    dash_count: 0,
    dash_offset: 0.0,
};

const EMPTY: ffi::Command = ffi::Command {
    kind: 0,
    path: 0,
    transform: api::Transform::IDENTITY,
    paint: NO_PAINT,
    opacity: 1.0,
    fill_rule: 0,
    anti_alias: 1,
    stroke: NO_STROKE,
    blend: 0,
    clip: -1,
    mask: -1,
    image_width: 0,
    image_height: 0,
    rgba8: std::ptr::null(),
    smooth: 1,
};

fn paint(p: &api::Paint) -> Result<ffi::Paint, PluginError> {
    Ok(match p {
        api::Paint::Solid(c) => ffi::Paint {
            color: *c,
            ..NO_PAINT
        },
        api::Paint::LinearGradient(g) => ffi::Paint {
            kind: 1,
            spread: g.spread.0 as u32,
            start: g.start,
            end: g.end,
            stops: g.stops.as_ptr(),
            stop_count: g.stops.len(),
            transform: g.transform,
            ..NO_PAINT
        },
        api::Paint::RadialGradient(g) => ffi::Paint {
            kind: 2,
            spread: g.spread.0 as u32,
            focal: g.focal,
            center: g.center,
            focal_radius: g.focal_radius,
            radius: g.radius,
            stops: g.stops.as_ptr(),
            stop_count: g.stops.len(),
            transform: g.transform,
            ..NO_PAINT
        },
        // Display-list C plugins cannot declare `pattern`, so no such scene reaches them.
        api::Paint::Pattern(_) => return Err(PluginError::unsupported("pattern")),
    })
}

fn index(i: abi_stable::std_types::ROption<u32>) -> i32 {
    i.into_option().map_or(-1, |v| v as i32)
}

fn commands(list: &[Command]) -> Result<Vec<ffi::Command>, PluginError> {
    list.iter()
        .map(|c| {
            Ok(match c {
                Command::Fill(f) => ffi::Command {
                    kind: 0,
                    path: f.path,
                    transform: f.transform,
                    paint: paint(&f.paint)?,
                    opacity: f.opacity,
                    fill_rule: f.rule.0 as u32,
                    anti_alias: f.anti_alias as u32,
                    ..EMPTY
                },
                Command::Stroke(s) => ffi::Command {
                    kind: 1,
                    path: s.path,
                    transform: s.transform,
                    paint: paint(&s.paint)?,
                    opacity: s.opacity,
                    anti_alias: s.anti_alias as u32,
                    stroke: ffi::StrokeStyle {
                        width: s.style.width,
                        cap: s.style.cap.0 as u32,
                        join: s.style.join.0 as u32,
                        miter_limit: s.style.miter_limit,
                        dashes: s.style.dashes.as_ptr(),
                        dash_count: s.style.dashes.len(),
                        dash_offset: s.style.dash_offset,
                    },
                    ..EMPTY
                },
                Command::PushLayer(l) => {
                    if !l.filters.is_empty() {
                        return Err(PluginError::unsupported("filters"));
                    }
                    ffi::Command {
                        kind: 2,
                        opacity: l.opacity,
                        blend: l.blend.0 as u32,
                        clip: index(l.clip),
                        mask: index(l.mask),
                        ..EMPTY
                    }
                }
                Command::PopLayer => ffi::Command { kind: 3, ..EMPTY },
                Command::Image(img) => ffi::Command {
                    kind: 4,
                    transform: img.transform,
                    image_width: img.width,
                    image_height: img.height,
                    rgba8: img.rgba8.as_ptr(),
                    smooth: img.smooth as u32,
                    ..EMPTY
                },
            })
        })
        .collect()
}

impl CScene {
    /// The C form of `scene`: the display list too when `display_list` (a plugin that reads
    /// SVG source gets only the source, its folder and its resource folders, so that what the
    /// display list cannot carry, patterns and filters, is no reason to refuse it).
    pub fn new(scene: &Scene, display_list: bool) -> Result<CScene, PluginError> {
        // Without the display list, the lists below are built from nothing.
        let none = Scene {
            width: scene.width,
            height: scene.height,
            paths: Default::default(),
            commands: Default::default(),
            clips: Default::default(),
            masks: Default::default(),
            patterns: Default::default(),
            filters: Default::default(),
            features: scene.features,
            svg: Default::default(),
            file_name: Default::default(),
            base_dir: Default::default(),
            resource_roots: Default::default(),
        };
        let lists = if display_list { scene } else { &none };
        let paths: Vec<ffi::Path> = lists
            .paths
            .iter()
            .map(|p| ffi::Path {
                verbs: p.verbs.as_ptr() as *const u8,
                verb_count: p.verbs.len(),
                points: p.points.as_ptr(),
                point_count: p.points.len(),
            })
            .collect();
        let main = commands(&lists.commands)?;
        let mask_commands: Vec<Vec<ffi::Command>> = lists
            .masks
            .iter()
            .map(|m| commands(&m.commands))
            .collect::<Result<_, _>>()?;
        let clip_shapes: Vec<Vec<ffi::ClipShape>> = lists
            .clips
            .iter()
            .map(|c| {
                c.shapes
                    .iter()
                    .map(|s| ffi::ClipShape {
                        path: s.path,
                        transform: s.transform,
                        rule: s.rule.0 as u32,
                    })
                    .collect()
            })
            .collect();
        let clips = lists
            .clips
            .iter()
            .zip(&clip_shapes)
            .map(|(c, shapes)| ffi::Clip {
                shapes: shapes.as_ptr(),
                shape_count: shapes.len(),
                clip: index(c.clip),
            })
            .collect();
        let masks = lists
            .masks
            .iter()
            .zip(&mask_commands)
            .map(|(m, cmds)| ffi::Mask {
                kind: m.kind.0 as u32,
                x: m.rect.x,
                y: m.rect.y,
                width: m.rect.width,
                height: m.rect.height,
                transform: m.transform,
                commands: cmds.as_ptr(),
                command_count: cmds.len(),
                mask: index(m.mask),
            })
            .collect();
        let mut strings = vec![c_string(&scene.file_name), c_string(&scene.base_dir)];
        strings.extend(scene.resource_roots.iter().map(|r| c_string(r)));
        let roots: Vec<*const c_char> = strings[2..].iter().map(|s| s.as_ptr()).collect();
        let mut out = CScene {
            source: scene,
            paths,
            commands: main,
            mask_commands,
            clip_shapes,
            clips,
            masks,
            scene: ffi::Scene {
                width: scene.width,
                height: scene.height,
                paths: std::ptr::null(),
                path_count: 0,
                commands: std::ptr::null(),
                command_count: 0,
                clips: std::ptr::null(),
                clip_count: 0,
                masks: std::ptr::null(),
                mask_count: 0,
                svg: scene.svg.as_ptr(),
                svg_len: scene.svg.len(),
                file_name: strings[0].as_ptr(),
                base_dir: strings[1].as_ptr(),
                resource_roots: std::ptr::null(),
                resource_root_count: 0,
            },
            strings,
            roots,
        };
        // The vectors no longer move: point at them.
        out.scene.paths = out.paths.as_ptr();
        out.scene.path_count = out.paths.len();
        out.scene.commands = out.commands.as_ptr();
        out.scene.command_count = out.commands.len();
        out.scene.clips = out.clips.as_ptr();
        out.scene.clip_count = out.clips.len();
        out.scene.masks = out.masks.as_ptr();
        out.scene.mask_count = out.masks.len();
        out.scene.resource_roots = out.roots.as_ptr();
        out.scene.resource_root_count = out.roots.len();
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn c_scene_points_into_the_rust_scene_without_copying_paths() {
        let mut scene = Scene {
            width: 10.0,
            height: 20.0,
            paths: vec![api::Path {
                verbs: vec![api::Verb::MOVE_TO, api::Verb::LINE_TO, api::Verb::CLOSE].into(),
                points: vec![api::Point { x: 1.0, y: 2.0 }, api::Point { x: 3.0, y: 4.0 }].into(),
            }]
            .into(),
            commands: vec![
                Command::PushLayer(api::Layer {
                    opacity: 0.5,
                    blend: api::BlendMode::MULTIPLY,
                    clip: Some(0).into(),
                    mask: None.into(),
                    filters: Default::default(),
                }),
                Command::Fill(api::Fill {
                    path: 0,
                    transform: api::Transform::IDENTITY,
                    paint: api::Paint::Solid(api::Color {
                        r: 1.0,
                        g: 0.0,
                        b: 0.0,
                        a: 1.0,
                    }),
                    opacity: 1.0,
                    rule: api::FillRule::EVEN_ODD,
                    anti_alias: true,
                }),
                Command::PopLayer,
            ]
            .into(),
            clips: vec![api::ClipPath {
                shapes: vec![api::ClipShape {
                    path: 0,
                    transform: api::Transform::IDENTITY,
                    rule: api::FillRule::NON_ZERO,
                }]
                .into(),
                clip: None.into(),
            }]
            .into(),
            masks: Default::default(),
            patterns: Default::default(),
            filters: Default::default(),
            features: Default::default(),
            svg: b"<svg/>".to_vec().into(),
            file_name: "a.svg".into(),
            base_dir: "/tmp".into(),
            resource_roots: vec!["/tmp".into()].into(),
        };
        scene.width = 10.0;
        let c = CScene::new(&scene, true).unwrap();
        let svg_only = CScene::new(&scene, false).unwrap();
        assert_eq!(
            (svg_only.scene.path_count, svg_only.scene.command_count),
            (0, 0)
        );
        assert_eq!(svg_only.scene.svg_len, 6);
        assert_eq!(c.scene.path_count, 1);
        // SAFETY: the C scene points into `scene` and into itself, both alive here.
        unsafe {
            let path = &*c.scene.paths;
            assert_eq!(path.verbs, scene.paths[0].verbs.as_ptr() as *const u8);
            assert_eq!(*path.verbs.add(2), 4);
            assert_eq!((*path.points.add(1)).y, 4.0);
            let layer = &*c.scene.commands;
            assert_eq!(
                (layer.kind, layer.blend, layer.clip, layer.mask),
                (2, 1, 0, -1)
            );
            assert_eq!(layer.opacity, 0.5);
            let fill = &*c.scene.commands.add(1);
            assert_eq!((fill.kind, fill.fill_rule, fill.paint.color.r), (0, 1, 1.0));
            assert_eq!((*c.scene.clips).shape_count, 1);
            assert_eq!(
                std::ffi::CStr::from_ptr(*c.scene.resource_roots).to_str(),
                Ok("/tmp")
            );
        }
    }
}
