//! The built-in CPU rasterizer: the same per-vertex shading and perspective-correct interpolation
//! as the GPU pipeline, with the frame split into row bands across cores.

use glam::{Vec3, Vec4Swizzles};
use rayon::prelude::*;

use super::camera::{Camera, NEAR_M};
use super::extract::{FrameScene, MeshLibrary};
use super::frame::Frame;
use super::lighting::shade;

/// Rows per band of parallel work.
const BAND_ROWS: usize = 16;
/// Entries of the linear → sRGB table.
const GAMMA_LUT: usize = 16384;

/// A vertex after shading and the view transform.
#[derive(Clone, Copy)]
struct ViewVertex {
    view: Vec3,
    colour: Vec3,
}

/// A triangle in screen space, ready to rasterize.
#[derive(Clone, Copy)]
struct ScreenTriangle {
    /// (x, y) in pixels, 1/z, colour/z for each corner; wound so that the area is positive.
    x: [f32; 3],
    y: [f32; 3],
    inv_z: [f32; 3],
    c: [Vec3; 3],
    instance: u32,
    y_min: i32,
    y_max: i32,
}

/// The CPU backend. Deterministic: every pixel is written by one thread, in draw order.
pub struct CpuRenderer {
    pool: rayon::ThreadPool,
    threads: usize,
    gamma: Vec<u8>,
    /// Per-pixel scratch reused across frames: linear colour and 1/z.
    colour: Vec<Vec3>,
    inv_z: Vec<f32>,
}

impl CpuRenderer {
    /// A renderer using `threads` worker threads (0: one per core).
    pub fn new(threads: usize) -> CpuRenderer {
        let threads = if threads == 0 { std::thread::available_parallelism().map_or(1, |n| n.get()) } else { threads };
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("a thread pool");
        let gamma = (0..GAMMA_LUT).map(|i| super::lighting::to_byte((i as f32 + 0.5) / GAMMA_LUT as f32)).collect();
        CpuRenderer { pool, threads, gamma, colour: Vec::new(), inv_z: Vec::new() }
    }

    /// Worker threads in use.
    pub fn threads(&self) -> usize {
        self.threads
    }

    /// Draws `scene` from `camera` into `frame`, reusing its buffers when the size matches.
    pub fn render_into(&mut self, scene: &FrameScene, meshes: &MeshLibrary, camera: &Camera, frame: &mut Frame) {
        let (w, h) = (camera.width as usize, camera.height as usize);
        let triangles = self.triangles(scene, meshes, camera);
        if frame.width != camera.width || frame.height != camera.height {
            *frame = Frame::empty(camera.width, camera.height);
        }
        self.colour.resize(w * h, Vec3::ZERO);
        self.inv_z.resize(w * h, 0.0);
        let (colour, inv_z, gamma) = (&mut self.colour, &mut self.inv_z, &self.gamma);
        let band = BAND_ROWS * w;
        self.pool.install(|| {
            colour
                .par_chunks_mut(band)
                .zip(inv_z.par_chunks_mut(band))
                .zip(frame.instance.par_chunks_mut(band))
                .zip(frame.depth_m.par_chunks_mut(band))
                .zip(frame.rgb.par_chunks_mut(band * 3))
                .enumerate()
                .for_each(|(b, ((((col, iz), inst), depth), rgb))| {
                    iz.fill(0.0);
                    inst.fill(super::frame::NO_INSTANCE);
                    let y0 = (b * BAND_ROWS) as i32;
                    let y1 = (y0 + BAND_ROWS as i32).min(h as i32);
                    for t in &triangles {
                        if t.y_max < y0 || t.y_min >= y1 {
                            continue;
                        }
                        raster(t, w as i32, y0, y1, col, iz, inst);
                    }
                    // Resolve: depth from 1/z, colour through the gamma table.
                    for (i, (&c, &z)) in col.iter().zip(iz.iter()).enumerate() {
                        if z > 0.0 {
                            depth[i] = 1.0 / z;
                            for k in 0..3 {
                                let v = c[k].clamp(0.0, 1.0);
                                rgb[i * 3 + k] = gamma[((v * GAMMA_LUT as f32) as usize).min(GAMMA_LUT - 1)];
                            }
                        } else {
                            depth[i] = 0.0;
                            rgb[i * 3..i * 3 + 3].fill(0);
                        }
                    }
                });
        });
    }

    /// Draws `scene` from `camera` into a new frame.
    pub fn render(&mut self, scene: &FrameScene, meshes: &MeshLibrary, camera: &Camera) -> Frame {
        let mut frame = Frame::empty(camera.width, camera.height);
        self.render_into(scene, meshes, camera, &mut frame);
        frame
    }

    fn triangles(&self, scene: &FrameScene, meshes: &MeshLibrary, camera: &Camera) -> Vec<ScreenTriangle> {
        let view = camera.view();
        let s = 1.0 / (camera.fov_deg.to_radians() * 0.5).tan();
        let aspect = camera.width as f32 / camera.height as f32;
        let (w, h) = (camera.width as f32, camera.height as f32);
        let project = |v: &ViewVertex| {
            let iz = 1.0 / v.view.z;
            let x = (v.view.x * iz * s / aspect + 1.0) * 0.5 * w;
            let y = (1.0 - v.view.y * iz * s) * 0.5 * h;
            (x, y, iz, v.colour * iz)
        };
        let mut out = Vec::new();
        let mut verts: Vec<ViewVertex> = Vec::new();
        for item in &scene.items {
            let mesh = &meshes.meshes[item.mesh as usize];
            verts.clear();
            for v in &mesh.vertices {
                let world = item.model.transform_point3(Vec3::from(v.position));
                let n = (item.normal * Vec3::from(v.normal)).normalize_or_zero();
                let colour = shade(item.albedo * v.shade, world, n, &scene.lights, item.glow * v.glow);
                let view4 = view * world.extend(1.0);
                verts.push(ViewVertex { view: view4.xyz(), colour });
            }
            for tri in mesh.indices.chunks_exact(3) {
                let corners = [verts[tri[0] as usize], verts[tri[1] as usize], verts[tri[2] as usize]];
                let mut poly = [corners[0]; 4];
                let n = clip_near(&corners, &mut poly);
                for k in 1..n.saturating_sub(1) {
                    let p = [project(&poly[0]), project(&poly[k]), project(&poly[k + 1])];
                    if let Some(t) = screen_triangle(p, item.instance, w, h) {
                        out.push(t);
                    }
                }
            }
        }
        out
    }
}

/// Clips a triangle against the near plane; writes the resulting polygon (0, 3 or 4 corners).
fn clip_near(tri: &[ViewVertex; 3], out: &mut [ViewVertex; 4]) -> usize {
    let inside = |v: &ViewVertex| v.view.z >= NEAR_M;
    if tri.iter().all(inside) {
        out[..3].copy_from_slice(tri);
        return 3;
    }
    let mut n = 0;
    for i in 0..3 {
        let (a, b) = (tri[i], tri[(i + 1) % 3]);
        if inside(&a) {
            out[n] = a;
            n += 1;
        }
        if inside(&a) != inside(&b) {
            let t = (NEAR_M - a.view.z) / (b.view.z - a.view.z);
            out[n] = ViewVertex { view: a.view.lerp(b.view, t), colour: a.colour.lerp(b.colour, t) };
            n += 1;
        }
    }
    n
}

fn screen_triangle(p: [(f32, f32, f32, Vec3); 3], instance: u32, w: f32, h: f32) -> Option<ScreenTriangle> {
    let area = (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[1].1 - p[0].1) * (p[2].0 - p[0].0);
    if area.abs() < 1e-12 || !area.is_finite() {
        return None;
    }
    let p = if area < 0.0 { [p[0], p[2], p[1]] } else { p };
    let x = [p[0].0, p[1].0, p[2].0];
    let y = [p[0].1, p[1].1, p[2].1];
    let (x_min, x_max) = (x[0].min(x[1]).min(x[2]), x[0].max(x[1]).max(x[2]));
    let (y_min, y_max) = (y[0].min(y[1]).min(y[2]), y[0].max(y[1]).max(y[2]));
    if x_max < 0.0 || y_max < 0.0 || x_min >= w || y_min >= h {
        return None;
    }
    Some(ScreenTriangle {
        x,
        y,
        inv_z: [p[0].2, p[1].2, p[2].2],
        c: [p[0].3, p[1].3, p[2].3],
        instance,
        y_min: (y_min - 0.5).ceil().max(0.0) as i32,
        y_max: ((y_max - 0.5).floor() as i32).min(h as i32 - 1),
    })
}

/// Rasterizes rows `y0..y1` of one triangle into a band's buffers (which start at row `y0`).
fn raster(t: &ScreenTriangle, w: i32, y0: i32, y1: i32, col: &mut [Vec3], iz: &mut [f32], inst: &mut [u32]) {
    let (x, y) = (t.x, t.y);
    // Edge i is opposite corner i: it runs from corner i+1 to corner i+2.
    let edge = |i: usize, px: f32, py: f32| {
        let (a, b) = ((i + 1) % 3, (i + 2) % 3);
        (x[b] - x[a]) * (py - y[a]) - (y[b] - y[a]) * (px - x[a])
    };
    // Top-left rule: pixels exactly on an edge belong to it only if it is a top or left edge.
    let bias = |i: usize| {
        let (a, b) = ((i + 1) % 3, (i + 2) % 3);
        let (dx, dy) = (x[b] - x[a], y[b] - y[a]);
        let top_left = (dy == 0.0 && dx < 0.0) || dy > 0.0;
        if top_left { 0.0 } else { -f32::EPSILON }
    };
    let area = edge(0, x[0], y[0]);
    let inv_area = 1.0 / area;
    let (b0, b1, b2) = (bias(0), bias(1), bias(2));
    let x_lo = (x[0].min(x[1]).min(x[2]) - 0.5).ceil().max(0.0) as i32;
    let x_hi = ((x[0].max(x[1]).max(x[2]) - 0.5).floor() as i32).min(w - 1);
    if x_lo > x_hi {
        return;
    }
    // Edge values step by constant amounts along a row.
    let dx = [-(y[2] - y[1]), -(y[0] - y[2]), -(y[1] - y[0])];
    let dz = (dx[0] * t.inv_z[0] + dx[1] * t.inv_z[1] + dx[2] * t.inv_z[2]) * inv_area;
    for py in t.y_min.max(y0)..=t.y_max.min(y1 - 1) {
        let cy = py as f32 + 0.5;
        // The span of this row inside all three edges, widened by a pixel against rounding;
        // the exact test below decides each pixel.
        let mut start = x_lo;
        let mut end = x_hi;
        let base = x_lo as f32 + 0.5;
        for (k, &d) in dx.iter().enumerate() {
            let e0 = edge(k, base, cy);
            // In f32 and clamped before converting: huge triangles must not overflow i32.
            if d > 0.0 {
                let from = x_lo as f32 + (-e0 / d).floor() - 1.0;
                start = start.max(from.clamp(x_lo as f32, x_hi as f32 + 1.0) as i32);
            } else if d < 0.0 {
                let to = x_lo as f32 + (e0 / -d).ceil() + 1.0;
                end = end.min(to.clamp(x_lo as f32 - 1.0, x_hi as f32) as i32);
            } else if e0 < 0.0 {
                end = start - 1;
            }
        }
        if start > end {
            continue;
        }
        let cx = start as f32 + 0.5;
        // Edge values carry the top-left bias, so the inside test is a plain sign test.
        let mut e = [edge(0, cx, cy) + b0, edge(1, cx, cy) + b1, edge(2, cx, cy) + b2];
        // 1/z is affine in screen space: step it along the row.
        let mut z = (e[0] * t.inv_z[0] + e[1] * t.inv_z[1] + e[2] * t.inv_z[2]) * inv_area;
        let row = ((py - y0) * w) as usize;
        let (start, end) = (start as usize, end as usize);
        for (k, (slot, id)) in iz[row + start..=row + end].iter_mut().zip(&mut inst[row + start..=row + end]).enumerate() {
            if e[0] >= 0.0 && e[1] >= 0.0 && e[2] >= 0.0 && z > *slot {
                *slot = z;
                *id = t.instance;
                let (l0, l1, l2) = (e[0] * inv_area, e[1] * inv_area, e[2] * inv_area);
                col[row + start + k] = (t.c[0] * l0 + t.c[1] * l1 + t.c[2] * l2) / z;
            }
            e[0] += dx[0];
            e[1] += dx[1];
            e[2] += dx[2];
            z += dz;
        }
    }
}
