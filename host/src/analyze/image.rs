//! Image comparison on straight-alpha RGBA8: error figures and a diff picture. Pure.

use serde::{Deserialize, Serialize};

/// An RGBA8 image with straight (not premultiplied) alpha.
#[derive(Clone, Debug, PartialEq)]
pub struct Rgba {
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// `width * height * 4` bytes.
    pub data: Vec<u8>,
}

/// Why two images cannot be compared.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CompareError {
    /// Different sizes.
    #[error("images differ in size: {0}x{1} vs {2}x{3}")]
    SizeMismatch(u32, u32, u32, u32),
    /// A buffer does not hold `width * height * 4` bytes.
    #[error("image buffer has {0} bytes, expected {1}")]
    BadBuffer(usize, usize),
}

/// How two images differ. Pixels transparent in both are left out.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ImageDiff {
    /// Pixels compared.
    pub pixels: usize,
    /// Mean absolute error per channel, 0..=255.
    #[serde(rename = "mae_0_255", alias = "mae")]
    pub mae: f64,
    /// Peak signal-to-noise ratio in dB (infinite for identical images; JSON has no infinity,
    /// so it is written as `null` and read back as infinite).
    #[serde(deserialize_with = "null_as_infinity")]
    pub psnr: f64,
    /// Largest difference in any channel (0..=255).
    #[serde(rename = "max_channel_0_255", alias = "max_channel")]
    pub max_channel: u8,
    /// Pixels with some channel differing by more than the threshold.
    pub differing: usize,
    /// `differing / pixels` (0 when nothing is compared).
    pub differing_share: f64,
    /// The threshold used for `differing` (resvg's own rule is 1).
    pub threshold: u8,
    /// Pixels visibly wrong: some channel differs by more than [`LARGE_DIFF`], and no pixel
    /// of the other image within one pixel of it matches it within that (so an anti-aliased
    /// edge that lies a fraction of a pixel elsewhere does not count; a missing, extra or
    /// wrongly coloured shape does).
    #[serde(default)]
    pub large: usize,
}

/// The channel difference above which a pixel is visibly different: a quarter of full scale.
/// Anti-aliasing stays under it: tiny-skia's four sub-scanlines put an edge pixel's coverage
/// up to 1/8 (32 of 255) from exact, and the supersampled reference has its own 1/32.
pub const LARGE_DIFF: u8 = 64;

/// Reads a number, or `null` (how serde_json writes a non-finite one) as +infinity.
fn null_as_infinity<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::INFINITY))
}

impl ImageDiff {
    /// `large / pixels` (0 when nothing is compared).
    pub fn large_share(&self) -> f64 {
        if self.pixels == 0 {
            0.0
        } else {
            self.large as f64 / self.pixels as f64
        }
    }

    /// Mean absolute error as a share of full scale.
    pub fn mae_fraction(&self) -> f64 {
        self.mae / 255.0
    }
}

fn check(img: &Rgba) -> Result<(), CompareError> {
    let want = img.width as usize * img.height as usize * 4;
    if img.data.len() != want {
        return Err(CompareError::BadBuffer(img.data.len(), want));
    }
    Ok(())
}

/// Compares `out` against `reference`; a pixel differs when any channel differs by more than
/// `threshold`.
pub fn compare(reference: &Rgba, out: &Rgba, threshold: u8) -> Result<ImageDiff, CompareError> {
    if (reference.width, reference.height) != (out.width, out.height) {
        return Err(CompareError::SizeMismatch(
            reference.width,
            reference.height,
            out.width,
            out.height,
        ));
    }
    check(reference)?;
    check(out)?;
    let (mut pixels, mut sum, mut sq, mut max, mut differing) = (0usize, 0u64, 0u64, 0u8, 0usize);
    for (a, b) in reference.data.chunks_exact(4).zip(out.data.chunks_exact(4)) {
        if a[3] == 0 && b[3] == 0 {
            continue;
        }
        pixels += 1;
        let mut worst = 0u8;
        for c in 0..4 {
            let d = a[c].abs_diff(b[c]);
            worst = worst.max(d);
            sum += d as u64;
            sq += (d as u64) * (d as u64);
        }
        max = max.max(worst);
        if worst > threshold {
            differing += 1;
        }
    }
    // Two half-resolution averages (floored) differ by no more than the largest difference
    // at full resolution: up to LARGE_DIFF nothing can be visibly off, and most frames are.
    let large = if max < LARGE_DIFF {
        0
    } else {
        visibly_off(reference, out)
    };
    let n = (pixels * 4).max(1) as f64;
    let mse = sq as f64 / n;
    Ok(ImageDiff {
        pixels,
        mae: sum as f64 / n,
        psnr: if mse == 0.0 {
            f64::INFINITY
        } else {
            10.0 * (255.0f64 * 255.0 / mse).log10()
        },
        max_channel: max,
        differing,
        differing_share: if pixels == 0 {
            0.0
        } else {
            differing as f64 / pixels as f64
        },
        threshold,
        large,
    })
}

/// Pixels visibly wrong (see [`ImageDiff::large`]), counted at full resolution on pixels that
/// are also wrong at half resolution: an edge or a hairline drawn a fraction of a pixel
/// thinner or elsewhere averages out at half resolution; a missing or extra shape does not.
fn visibly_off(reference: &Rgba, out: &Rgba) -> usize {
    let (w, h) = (reference.width as usize, reference.height as usize);
    let half = |img: &Rgba| -> Vec<[u16; 4]> {
        let (hw, hh) = (w.div_ceil(2), h.div_ceil(2));
        let mut v = vec![[0u16; 4]; hw * hh];
        let mut n = vec![0u16; hw * hh];
        for y in 0..h {
            for x in 0..w {
                let i = (y * w + x) * 4;
                let j = (y / 2) * hw + x / 2;
                for (c, sum) in v[j].iter_mut().enumerate() {
                    *sum += img.data[i + c] as u16;
                }
                n[j] += 1;
            }
        }
        for (p, k) in v.iter_mut().zip(n) {
            for c in p.iter_mut() {
                *c /= k.max(1);
            }
        }
        v
    };
    let (ha, hb) = (half(reference), half(out));
    let hw = w.div_ceil(2);
    let far = |a: [u16; 4], b: [u16; 4]| (0..4).any(|c| a[c].abs_diff(b[c]) > LARGE_DIFF as u16);
    let px = |img: &Rgba, x: usize, y: usize| -> [u16; 4] {
        let i = (y * w + x) * 4;
        [0, 1, 2, 3].map(|c| img.data[i + c] as u16)
    };
    // Whether `p` is matched by a pixel of `img` within one pixel of (x, y).
    let matched = |img: &Rgba, p: [u16; 4], x: usize, y: usize| -> bool {
        (y.saturating_sub(1)..=(y + 1).min(h - 1))
            .any(|yy| (x.saturating_sub(1)..=(x + 1).min(w - 1)).any(|xx| !far(px(img, xx, yy), p)))
    };
    let mut large = 0;
    for y in 0..h {
        for x in 0..w {
            let (a, b) = (px(reference, x, y), px(out, x, y));
            let j = (y / 2) * hw + x / 2;
            if (a[3] != 0 || b[3] != 0)
                && far(a, b)
                && far(ha[j], hb[j])
                && (!matched(reference, b, x, y) || !matched(out, a, x, y))
            {
                large += 1;
            }
        }
    }
    large
}

/// The heat map's colour for an error of `t` of its scale (0..=1): white at 0, then yellow,
/// orange and red to dark red at the scale's top (ColorBrewer's YlOrRd).
pub fn heat_colour(t: f64) -> [u8; 4] {
    const STOPS: [(f64, [f64; 3]); 5] = [
        (0.0, [255.0, 255.0, 255.0]),
        (0.25, [255.0, 237.0, 160.0]),
        (0.5, [254.0, 178.0, 76.0]),
        (0.75, [240.0, 59.0, 32.0]),
        (1.0, [128.0, 0.0, 38.0]),
    ];
    let t = t.clamp(0.0, 1.0);
    let k = STOPS
        .iter()
        .rposition(|s| s.0 <= t)
        .unwrap_or(0)
        .min(STOPS.len() - 2);
    let (t0, c0) = STOPS[k];
    let (t1, c1) = STOPS[k + 1];
    let f = (t - t0) / (t1 - t0);
    let c = |i: usize| (c0[i] + (c1[i] - c0[i]) * f).round() as u8;
    [c(0), c(1), c(2), 255]
}

/// Reference | mask (red where a pixel differs by more than `threshold`, grey where it
/// differs less, white where equal) | heat map of each pixel's largest channel difference,
/// scaled so that the image's largest difference is the map's top ([`heat_colour`]; the
/// scale is [`ImageDiff::max_channel`]) | output, side by side. The mask says where pixels
/// differ at all; the heat map says by how much, so anti-aliased edges a level or two off
/// show as the faint outline they are.
pub fn diff_image(reference: &Rgba, out: &Rgba, threshold: u8) -> Result<Rgba, CompareError> {
    let d = compare(reference, out, threshold)?;
    let scale = f64::from(d.max_channel.max(1));
    let (w, h) = (reference.width as usize, reference.height as usize);
    const PANELS: usize = 4;
    let mut data = vec![0u8; w * PANELS * h * 4];
    for y in 0..h {
        for x in 0..w {
            let i = (y * w + x) * 4;
            let a = &reference.data[i..i + 4];
            let b = &out.data[i..i + 4];
            let worst = (0..4).map(|c| a[c].abs_diff(b[c])).max().unwrap_or(0);
            let mask = if worst > threshold {
                [255, 0, 0, 255]
            } else if worst > 0 {
                [200, 200, 200, 255]
            } else {
                [255, 255, 255, 255]
            };
            let heat = heat_colour(f64::from(worst) / scale);
            let row = y * w * PANELS;
            for (panel, px) in [a, &mask[..], &heat[..], b].into_iter().enumerate() {
                let at = (row + panel * w + x) * 4;
                data[at..at + 4].copy_from_slice(px);
            }
        }
    }
    Ok(Rgba {
        width: reference.width * PANELS as u32,
        height: reference.height,
        data,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn img(w: u32, h: u32, px: [u8; 4]) -> Rgba {
        Rgba {
            width: w,
            height: h,
            data: px
                .iter()
                .copied()
                .cycle()
                .take((w * h * 4) as usize)
                .collect(),
        }
    }

    #[test]
    fn nothing_is_visibly_off_where_no_channel_differs_by_more_than_large_diff() {
        // The shortcut in compare: half-resolution averages never differ by more than the
        // largest full-resolution difference, so skipping the pass changes no count.
        let mut seed = 7u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 33) as u8
        };
        for (w, h) in [(7, 5), (16, 16), (33, 2)] {
            let a = img(w, h, [0, 0, 0, 0]);
            let a = Rgba {
                data: a.data.iter().map(|_| next()).collect(),
                ..a
            };
            let b_data: Vec<u8> = a
                .data
                .iter()
                .map(|&v| {
                    v.saturating_add(next() % LARGE_DIFF)
                        .saturating_sub(next() % 2)
                })
                .collect();
            let b = Rgba {
                data: b_data,
                width: w,
                height: h,
            };
            assert_eq!(visibly_off(&a, &b), 0);
        }
    }

    #[test]
    fn identical_images() {
        let a = img(4, 3, [10, 20, 30, 255]);
        let d = compare(&a, &a, 1).unwrap();
        assert_eq!(
            (d.pixels, d.mae, d.max_channel, d.differing),
            (12, 0.0, 0, 0)
        );
        assert!(d.psnr.is_infinite());
        // Through JSON and back (a row of measurements.jsonl).
        let back: ImageDiff = serde_json::from_str(&serde_json::to_string(&d).unwrap()).unwrap();
        assert!(back.psnr.is_infinite() && back.mae == d.mae);
    }

    #[test]
    fn one_pixel_off_by_two() {
        let a = img(4, 4, [100, 100, 100, 255]);
        let mut b = a.clone();
        b.data[0] = 102;
        let d = compare(&a, &b, 1).unwrap();
        assert_eq!((d.differing, d.max_channel), (1, 2));
        assert!((d.mae - 2.0 / 64.0).abs() < 1e-12);
        assert!((d.differing_share - 1.0 / 16.0).abs() < 1e-12);
        assert_eq!(
            compare(&a, &b, 2).unwrap().differing,
            0,
            "not more than the threshold"
        );
        let picture = diff_image(&a, &b, 1).unwrap();
        assert_eq!((picture.width, picture.height), (16, 4), "four panels");
        assert_eq!(
            &picture.data[16..20],
            &[255, 0, 0, 255],
            "the differing pixel is red in the mask"
        );
        assert_eq!(
            &picture.data[32..36],
            &heat_colour(1.0),
            "and the top of the heat map: it is the largest difference"
        );
        assert_eq!(
            &picture.data[36..40],
            &[255, 255, 255, 255],
            "equal is white"
        );
        assert_eq!(heat_colour(0.0), [255, 255, 255, 255]);
        assert_eq!(heat_colour(0.5), [254, 178, 76, 255]);
    }

    #[test]
    fn transparent_in_both_is_ignored() {
        let mut a = img(2, 1, [0, 0, 0, 0]);
        let mut b = a.clone();
        a.data[4..8].copy_from_slice(&[50, 50, 50, 255]);
        b.data[4..8].copy_from_slice(&[50, 50, 60, 255]);
        b.data[0..4].copy_from_slice(&[9, 9, 9, 0]);
        let d = compare(&a, &b, 1).unwrap();
        assert_eq!(d.pixels, 1);
        assert_eq!(d.max_channel, 10);
    }

    #[test]
    fn different_sizes_are_refused() {
        let e = compare(&img(2, 2, [0; 4]), &img(3, 2, [0; 4]), 1).unwrap_err();
        assert_eq!(e.to_string(), "images differ in size: 2x2 vs 3x2");
    }
}
