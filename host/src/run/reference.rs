//! Reference images: resvg (linked into the host, not the plugin) renders each scene 4x
//! supersampled per axis and box-filters it down to the job's size. Cached per (scene, size)
//! in memory and as `references/<scene>-<w>x<h>.png` in the results folder.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::analyze::image::Rgba;
use crate::scene::SceneOptions;

/// The file a scene's reference at `width` x `height` is kept in, under `references/`.
pub fn file_name(scene_name: &str, width: u32, height: u32) -> String {
    format!(
        "{}-{width}x{height}.png",
        crate::scene::file_stem(scene_name)
    )
}

/// Samples per axis of a reference.
pub const SUPERSAMPLE: u32 = 4;

/// Renders and caches references.
pub struct References {
    dir: Option<PathBuf>,
    fontdb: Arc<usvg::fontdb::Database>,
    roots: Vec<PathBuf>,
    cache: HashMap<(PathBuf, u32, u32), Option<Arc<Rgba>>>,
}

/// Averages `s x s` blocks of premultiplied RGBA8, then un-premultiplies.
pub fn box_filter(src: &[u8], width: u32, height: u32, s: u32) -> Rgba {
    let (w, h) = (width / s, height / s);
    let mut data = vec![0u8; (w * h * 4) as usize];
    let n = s * s;
    for y in 0..h {
        for x in 0..w {
            let mut acc = [0u32; 4];
            for dy in 0..s {
                let row = ((y * s + dy) * width + x * s) as usize * 4;
                for dx in 0..s as usize {
                    for c in 0..4 {
                        acc[c] += src[row + dx * 4 + c] as u32;
                    }
                }
            }
            let i = ((y * w + x) * 4) as usize;
            for c in 0..4 {
                data[i + c] = ((acc[c] + n / 2) / n) as u8;
            }
        }
    }
    crate::analyze::unpremultiply(&mut data);
    Rgba {
        width: w,
        height: h,
        data,
    }
}

impl References {
    /// References for scenes loaded with `options`, written under `dir` when given.
    pub fn new(options: &SceneOptions, dir: Option<PathBuf>) -> References {
        References {
            dir,
            fontdb: crate::scene::font_database(options),
            roots: options.resource_roots.clone(),
            cache: HashMap::new(),
        }
    }

    /// The reference of `svg_path` at `width x height`, or `None` if resvg cannot render it.
    pub fn get(
        &mut self,
        svg_path: &Path,
        name: &str,
        width: u32,
        height: u32,
    ) -> Option<Arc<Rgba>> {
        let key = (svg_path.to_path_buf(), width, height);
        if let Some(hit) = self.cache.get(&key) {
            return hit.clone();
        }
        // resvg can panic on hostile geometry (a finding for the plugin, not a reason for the
        // host to die): a panic here means "no reference".
        let made = crate::run::process::catch_panic(|| self.render(svg_path, width, height))
            .unwrap_or_else(|| {
                crate::errln!(
                    "host: resvg panicked rendering the reference of {name}; no reference for it"
                );
                None
            })
            .map(Arc::new);
        if let (Some(img), Some(dir)) = (&made, &self.dir) {
            let _ = std::fs::create_dir_all(dir);
            let _ = crate::imagefile::write(
                &dir.join(file_name(name, width, height)),
                img.width,
                img.height,
                &img.data,
            );
        }
        self.cache.insert(key, made.clone());
        made
    }

    fn render(&self, svg_path: &Path, width: u32, height: u32) -> Option<Rgba> {
        let mut data = std::fs::read(svg_path).ok()?;
        if data.starts_with(&[0x1f, 0x8b]) {
            data = crate::scene::gunzip(&data).ok()?;
        }
        let base = svg_path.parent().map(Path::to_path_buf).unwrap_or_default();
        let mut roots = vec![base.clone()];
        roots.extend(self.roots.iter().cloned());
        let options = usvg::Options {
            resources_dir: Some(base),
            fontdb: self.fontdb.clone(),
            image_href_resolver: crate::scene::confined_resolver(roots, false),
            ..usvg::Options::default()
        };
        let tree = usvg::Tree::from_data(&data, &options).ok()?;
        let (sw, sh) = (width * SUPERSAMPLE, height * SUPERSAMPLE);
        let mut pixmap = resvg::tiny_skia::Pixmap::new(sw, sh)?;
        let size = tree.size();
        let ts = resvg::tiny_skia::Transform::from_scale(
            sw as f32 / size.width(),
            sh as f32 / size.height(),
        );
        resvg::render(&tree, ts, &mut pixmap.as_mut());
        Some(box_filter(pixmap.data(), sw, sh, SUPERSAMPLE))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_filter_averages_premultiplied_blocks() {
        // A 2x2 block: two opaque red pixels and two transparent ones -> half-transparent red.
        let src = [255, 0, 0, 255, 0, 0, 0, 0, 255, 0, 0, 255, 0, 0, 0, 0];
        let img = box_filter(&src, 2, 2, 2);
        assert_eq!((img.width, img.height), (1, 1));
        assert_eq!(img.data, vec![255, 0, 0, 128]);
    }
}
