//! The shading formula both backends evaluate per vertex (the WGSL shader mirrors it exactly).

use glam::Vec3;

use super::extract::PointLight;

/// Ambient light, linear.
pub const AMBIENT: f32 = 0.42;
/// Direction the key light travels (from above, slightly from the south-west).
pub const KEY_DIRECTION: Vec3 = Vec3::new(0.28, -0.92, 0.27);
/// Key light strength.
pub const KEY_INTENSITY: f32 = 0.5;
/// Distance scale of point-light falloff, metres: strength / (1 + (d / scale)²).
pub const FALLOFF_M: f32 = 2.0;
/// Most point lights shaded (the GPU uniform holds this many).
pub const MAX_LIGHTS: usize = 8;
/// Extra brightness of glowing parts of switched-on objects.
pub const GLOW: f32 = 1.5;

/// Lit colour at a surface point (position `p`, unit normal `n`), linear RGB before tone mapping.
pub fn shade(albedo: Vec3, p: Vec3, n: Vec3, lights: &[PointLight], glow: f32) -> Vec3 {
    let key = (-KEY_DIRECTION.normalize()).dot(n).max(0.0) * KEY_INTENSITY;
    let mut light = Vec3::splat(AMBIENT + key);
    for l in lights.iter().take(MAX_LIGHTS) {
        let d = l.position - p;
        let dist2 = d.length_squared();
        let lambert = (d / dist2.sqrt().max(1e-4)).dot(n).max(0.0);
        light += l.colour * (lambert / (1.0 + dist2 / (FALLOFF_M * FALLOFF_M)));
    }
    albedo * light + albedo * (glow * GLOW)
}

/// Linear → sRGB-ish byte (gamma 2.2, clamped).
pub fn to_byte(v: f32) -> u8 {
    (v.clamp(0.0, 1.0).powf(1.0 / 2.2) * 255.0 + 0.5) as u8
}
