//! Writing files atomically: a temporary file beside the target, then a rename, so a reader
//! never sees half a file.

use std::path::Path;

use super::image::RgbImage;
use crate::error::SimError;

fn io_err(path: &Path, e: impl std::fmt::Display) -> SimError {
    SimError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// Writes a file atomically (the interface crate's, shared with the agent's checkpoints).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), SimError> {
    Ok(hearth_api::write_atomic(path, bytes)?)
}

/// Encodes an image as PNG.
pub fn encode_png(image: &RgbImage) -> Result<Vec<u8>, SimError> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, image.width, image.height);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut w = enc
            .write_header()
            .map_err(|e| SimError::Encode(e.to_string()))?;
        w.write_image_data(&image.pixels)
            .map_err(|e| SimError::Encode(e.to_string()))?;
    }
    Ok(out)
}

/// Writes an image as a PNG file, atomically.
pub fn write_png(path: &Path, image: &RgbImage) -> Result<(), SimError> {
    write_atomic(path, &encode_png(image)?)
}

/// Reads a PNG into RGB (grey and RGBA inputs are converted).
pub fn read_png(path: &Path) -> Result<RgbImage, SimError> {
    let file = std::fs::File::open(path).map_err(|e| io_err(path, e))?;
    let mut decoder = png::Decoder::new(std::io::BufReader::new(file));
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = decoder.read_info().map_err(|e| io_err(path, e))?;
    let (w, h) = (reader.info().width, reader.info().height);
    if (w as u64) * (h as u64) > 64 * 1024 * 1024 {
        return Err(io_err(path, "image too large"));
    }
    let mut buf = vec![
        0;
        reader
            .output_buffer_size()
            .ok_or_else(|| io_err(path, "image too large"))?
    ];
    let info = reader.next_frame(&mut buf).map_err(|e| io_err(path, e))?;
    let data = &buf[..info.buffer_size()];
    let channels = info.color_type.samples();
    let pixels = data
        .chunks_exact(channels)
        .flat_map(|p| match channels {
            1 | 2 => [p[0], p[0], p[0]],
            _ => [p[0], p[1], p[2]],
        })
        .collect();
    Ok(RgbImage {
        width: w,
        height: h,
        pixels,
    })
}

/// Encodes frames as an animated GIF, `delay_cs` hundredths of a second each, looping.
pub fn encode_gif(frames: &[RgbImage], delay_cs: u16) -> Result<Vec<u8>, SimError> {
    let first = frames
        .first()
        .ok_or_else(|| SimError::Encode("a GIF needs at least one frame".into()))?;
    let mut out = Vec::new();
    {
        let (w, h) = (first.width as u16, first.height as u16);
        let mut enc =
            gif::Encoder::new(&mut out, w, h, &[]).map_err(|e| SimError::Encode(e.to_string()))?;
        enc.set_repeat(gif::Repeat::Infinite)
            .map_err(|e| SimError::Encode(e.to_string()))?;
        for f in frames {
            let mut frame = gif::Frame::from_rgb_speed(w, h, &f.pixels, 10);
            frame.delay = delay_cs;
            enc.write_frame(&frame)
                .map_err(|e| SimError::Encode(e.to_string()))?;
        }
    }
    Ok(out)
}
