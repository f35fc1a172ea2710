//! Turning frames into pictures: RGB as is, depth through a colour map, instances in distinct colours.

use crate::render::{Frame, InstanceId};

/// An 8-bit RGB image.
#[derive(Clone, Debug, PartialEq)]
pub struct RgbImage {
    pub width: u32,
    pub height: u32,
    /// 3 bytes per pixel, row-major from the top-left.
    pub pixels: Vec<u8>,
}

impl RgbImage {
    /// A blank image of one colour.
    pub fn filled(width: u32, height: u32, colour: [u8; 3]) -> RgbImage {
        RgbImage {
            width,
            height,
            pixels: colour.repeat((width * height) as usize),
        }
    }

    /// Sets a pixel; coordinates outside are ignored.
    pub fn put(&mut self, x: i32, y: i32, c: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as u32) < self.width && (y as u32) < self.height {
            let i = ((y as u32 * self.width + x as u32) * 3) as usize;
            self.pixels[i..i + 3].copy_from_slice(&c);
        }
    }
}

/// The frame's colour buffer.
pub fn rgb_image(frame: &Frame) -> RgbImage {
    RgbImage {
        width: frame.width,
        height: frame.height,
        pixels: frame.rgb.clone(),
    }
}

/// A perceptual colour map (near: yellow, far: dark blue), black where nothing was drawn.
pub fn depth_image(frame: &Frame, max_m: f32) -> RgbImage {
    let stops: [[f32; 3]; 5] = [
        [253.0, 231.0, 37.0],
        [94.0, 201.0, 98.0],
        [33.0, 145.0, 140.0],
        [59.0, 82.0, 139.0],
        [68.0, 1.0, 84.0],
    ];
    let mut pixels = Vec::with_capacity(frame.depth_m.len() * 3);
    for &d in &frame.depth_m {
        if d <= 0.0 {
            pixels.extend_from_slice(&[0, 0, 0]);
            continue;
        }
        let t = (d / max_m).clamp(0.0, 1.0) * (stops.len() - 1) as f32;
        let i = (t as usize).min(stops.len() - 2);
        let f = t - i as f32;
        for k in 0..3 {
            pixels.push((stops[i][k] * (1.0 - f) + stops[i + 1][k] * f) as u8);
        }
    }
    RgbImage {
        width: frame.width,
        height: frame.height,
        pixels,
    }
}

/// A stable, distinct colour for an instance id.
pub fn instance_colour(id: InstanceId) -> [u8; 3] {
    if id == InstanceId::NONE {
        return [0, 0, 0];
    }
    if id.is_structure() {
        let g = 60 + ((id.raw() - InstanceId::STRUCTURE.raw()) * 23 % 60) as u8;
        return [g, g, g];
    }
    let mut h = id.raw().wrapping_mul(0x9E37_79B1);
    h ^= h >> 15;
    h = h.wrapping_mul(0x85EB_CA77);
    h ^= h >> 13;
    [
        (h & 0xff) as u8 | 0x30,
        ((h >> 8) & 0xff) as u8 | 0x30,
        ((h >> 16) & 0xff) as u8 | 0x30,
    ]
}

/// The instance buffer, each instance in its own colour.
pub fn instance_image(frame: &Frame) -> RgbImage {
    let pixels = frame
        .instance
        .iter()
        .flat_map(|&id| instance_colour(id))
        .collect();
    RgbImage {
        width: frame.width,
        height: frame.height,
        pixels,
    }
}
