//! PNG files: RGBA8 straight alpha in and out (grey and grey-alpha references expand to RGBA,
//! as resvg's own test harness does).

use std::fs::File;
use std::io::{BufReader, BufWriter};
use std::path::Path;

use crate::analyze::image::Rgba;

/// Writes straight-alpha RGBA8 as a PNG file.
pub fn write(path: &Path, width: u32, height: u32, rgba: &[u8]) -> std::io::Result<()> {
    let file = BufWriter::new(File::create(path)?);
    let mut enc = png::Encoder::new(file, width, height);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    // Fast deflate: frames, diffs and heat maps are written by the hundred, and the default
    // level made the end of a run spend a second compressing them.
    enc.set_compression(png::Compression::Fast);
    let mut w = enc.write_header().map_err(std::io::Error::other)?;
    w.write_image_data(rgba).map_err(std::io::Error::other)?;
    w.finish().map_err(std::io::Error::other)
}

/// A PNG's width and height, from its header alone.
pub fn size(path: &Path) -> std::io::Result<(u32, u32)> {
    let decoder = png::Decoder::new(BufReader::new(File::open(path)?));
    let reader = decoder.read_info().map_err(std::io::Error::other)?;
    let info = reader.info();
    Ok((info.width, info.height))
}

/// Reads a PNG as straight-alpha RGBA8.
pub fn read(path: &Path) -> std::io::Result<Rgba> {
    let mut decoder = png::Decoder::new(BufReader::new(File::open(path)?));
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = decoder.read_info().map_err(std::io::Error::other)?;
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| std::io::Error::other("PNG too large"))?;
    let mut buf = vec![0; size];
    let info = reader.next_frame(&mut buf).map_err(std::io::Error::other)?;
    buf.truncate(info.buffer_size());
    let data = match info.color_type {
        png::ColorType::Rgba => buf,
        png::ColorType::Rgb => buf
            .chunks_exact(3)
            .flat_map(|p| [p[0], p[1], p[2], 255])
            .collect(),
        png::ColorType::Grayscale => buf.iter().flat_map(|&g| [g, g, g, 255]).collect(),
        png::ColorType::GrayscaleAlpha => buf
            .chunks_exact(2)
            .flat_map(|p| [p[0], p[0], p[0], p[1]])
            .collect(),
        png::ColorType::Indexed => {
            return Err(std::io::Error::other("indexed PNG was not expanded"))
        }
    };
    Ok(Rgba {
        width: info.width,
        height: info.height,
        data,
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_written_png_reads_back_and_its_header_gives_its_size() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.png");
        let rgba: Vec<u8> = (0..3 * 2 * 4).map(|i| i as u8).collect();
        super::write(&path, 3, 2, &rgba).unwrap();
        assert_eq!(super::size(&path).unwrap(), (3, 2));
        let back = super::read(&path).unwrap();
        assert_eq!((back.width, back.height, back.data), (3, 2, rgba));
        assert!(super::size(&dir.path().join("missing.png")).is_err());
    }
}
