//! The built-in CPU rasterizer: the same per-vertex shading and perspective-correct interpolation
//! as the GPU pipeline, with the frame split into row bands across cores.

use glam::{Vec3, Vec4Swizzles};
use rayon::prelude::*;
use wide::f32x8;

use super::camera::{Camera, NEAR_M};
use super::extract::{FrameScene, MeshLibrary};
use super::lighting::shade;
use hearth_api::{Frame, InstanceId};

/// Rows per band of parallel work.
const BAND_ROWS: usize = 32;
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
    instance: InstanceId,
    y_min: i32,
    y_max: i32,
}

/// The CPU backend. Deterministic: every pixel is written by one thread, in draw order.
pub struct CpuRenderer {
    pool: std::sync::Arc<rayon::ThreadPool>,
    threads: usize,
    gamma: Vec<u8>,
    /// Per-pixel scratch reused across frames: linear colour (one plane per channel, so that
    /// rows are written eight pixels at a time) and 1/z.
    colour: [Vec<f32>; 3],
    inv_z: Vec<f32>,
    /// Whether to shade and resolve colour (off: depth and instance ids only).
    draw_colour: bool,
}

impl CpuRenderer {
    /// A renderer using `threads` worker threads (0: one per core).
    pub fn new(threads: usize) -> CpuRenderer {
        let threads = if threads == 0 {
            std::thread::available_parallelism().map_or(1, |n| n.get())
        } else {
            threads
        };
        let pool = std::sync::Arc::new(
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("a thread pool"),
        );
        let gamma = (0..GAMMA_LUT)
            .map(|i| super::lighting::to_byte(i as f32 / (GAMMA_LUT - 1) as f32))
            .collect();
        CpuRenderer {
            pool,
            threads,
            gamma,
            colour: [Vec::new(), Vec::new(), Vec::new()],
            inv_z: Vec::new(),
            draw_colour: true,
        }
    }

    /// Draws colour (the default) or only depth and instance ids, leaving `Frame::rgb` black:
    /// about half the work, for planners and datasets without frames.
    pub fn with_colour(mut self, colour: bool) -> CpuRenderer {
        self.draw_colour = colour;
        self
    }

    /// Worker threads in use.
    pub fn threads(&self) -> usize {
        self.threads
    }

    /// Draws `scene` from `camera` into `frame`, reusing its buffers when the size matches.
    pub fn render_into(
        &mut self,
        scene: &FrameScene,
        meshes: &MeshLibrary,
        camera: &Camera,
        frame: &mut Frame,
    ) {
        // One trip into the pool per frame: waking its threads costs more than small stages.
        // (Inside the pool, the stages' own `install` calls run inline.)
        // With one thread, stay on the caller's thread: handing the frame to a one-thread pool
        // costs two context switches per frame.
        if self.threads == 1 {
            return self.render_in_pool(scene, meshes, camera, frame);
        }
        let pool = std::sync::Arc::clone(&self.pool);
        pool.install(|| self.render_in_pool(scene, meshes, camera, frame));
    }

    fn render_in_pool(
        &mut self,
        scene: &FrameScene,
        meshes: &MeshLibrary,
        camera: &Camera,
        frame: &mut Frame,
    ) {
        let (w, h) = (camera.width as usize, camera.height as usize);
        let triangles = self.triangles(scene, meshes, camera);
        if frame.width != camera.width || frame.height != camera.height {
            *frame = Frame::empty(camera.width, camera.height);
        }
        for plane in &mut self.colour {
            plane.resize(w * h, 0.0);
        }
        self.inv_z.resize(w * h, 0.0);
        let [red, green, blue] = &mut self.colour;
        let (inv_z, gamma, draw_colour) = (&mut self.inv_z, &self.gamma, self.draw_colour);
        let band = BAND_ROWS * w;
        type Band<'a> = (
            usize,
            (
                (
                    (
                        (
                            ((&'a mut [f32], &'a mut [f32]), &'a mut [f32]),
                            &'a mut [f32],
                        ),
                        &'a mut [InstanceId],
                    ),
                    &'a mut [f32],
                ),
                &'a mut [u8],
            ),
        );
        let body = |(b, ((((((r, g), bl), iz), inst), depth), rgb)): Band<'_>| {
            iz.fill(0.0);
            inst.fill(InstanceId::NONE);
            let y0 = (b * BAND_ROWS) as i32;
            let y1 = (y0 + BAND_ROWS as i32).min(h as i32);
            for t in &triangles {
                if t.y_max < y0 || t.y_min >= y1 {
                    continue;
                }
                if draw_colour {
                    raster::<true>(t, w as i32, y0, y1, [&mut *r, &mut *g, &mut *bl], iz, inst);
                } else {
                    raster::<false>(t, w as i32, y0, y1, [&mut *r, &mut *g, &mut *bl], iz, inst);
                }
            }
            // Resolve: depth from 1/z, colour through the gamma table.
            // The table index without a float-to-int conversion: adding 2^23 leaves
            // round(v · (N - 1)) in the low mantissa bits of the sum.
            let lut = |v: f32| {
                gamma[((v.clamp(0.0, 1.0) * (GAMMA_LUT - 1) as f32 + 8_388_608.0).to_bits()
                    as usize)
                    & (GAMMA_LUT - 1)]
            };
            for (i, ((&z, d), px)) in iz
                .iter()
                .zip(depth.iter_mut())
                .zip(rgb.chunks_exact_mut(3))
                .enumerate()
            {
                if z > 0.0 {
                    *d = 1.0 / z;
                    if !draw_colour {
                        continue;
                    }
                    px[0] = lut(r[i]);
                    px[1] = lut(g[i]);
                    px[2] = lut(bl[i]);
                } else {
                    *d = 0.0;
                    if draw_colour {
                        px.fill(0);
                    }
                }
            }
        };
        if self.threads == 1 {
            red.chunks_mut(band)
                .zip(green.chunks_mut(band))
                .zip(blue.chunks_mut(band))
                .zip(inv_z.chunks_mut(band))
                .zip(frame.instance.chunks_mut(band))
                .zip(frame.depth_m.chunks_mut(band))
                .zip(frame.rgb.chunks_mut(band * 3))
                .enumerate()
                .for_each(body);
        } else {
            self.pool.install(|| {
                red.par_chunks_mut(band)
                    .zip(green.par_chunks_mut(band))
                    .zip(blue.par_chunks_mut(band))
                    .zip(inv_z.par_chunks_mut(band))
                    .zip(frame.instance.par_chunks_mut(band))
                    .zip(frame.depth_m.par_chunks_mut(band))
                    .zip(frame.rgb.par_chunks_mut(band * 3))
                    .enumerate()
                    .for_each(body);
            });
        }
    }

    /// Draws `scene` from `camera` into a new frame.
    pub fn render(&mut self, scene: &FrameScene, meshes: &MeshLibrary, camera: &Camera) -> Frame {
        let mut frame = Frame::empty(camera.width, camera.height);
        self.render_into(scene, meshes, camera, &mut frame);
        frame
    }

    fn triangles(
        &self,
        scene: &FrameScene,
        meshes: &MeshLibrary,
        camera: &Camera,
    ) -> Vec<ScreenTriangle> {
        let view = camera.view();
        let s = 1.0 / (camera.fov_deg.to_radians() * 0.5).tan();
        let aspect = camera.width as f32 / camera.height as f32;
        let (w, h) = (camera.width as f32, camera.height as f32);
        // Side planes of the view frustum in view space, as unit normals pointing outwards.
        let planes = [
            Vec3::new(s / aspect, 0.0, -1.0),
            Vec3::new(-s / aspect, 0.0, -1.0),
            Vec3::new(0.0, s, -1.0),
            Vec3::new(0.0, -s, -1.0),
        ]
        .map(|n| n.normalize());
        let project = |v: &ViewVertex| {
            let iz = 1.0 / v.view.z;
            let x = (v.view.x * iz * s / aspect + 1.0) * 0.5 * w;
            let y = (1.0 - v.view.y * iz * s) * 0.5 * h;
            (x, y, iz, v.colour * iz)
        };
        let per_item = |item: &super::extract::DrawItem| -> Vec<ScreenTriangle> {
            let mesh = &meshes.meshes[item.mesh as usize];
            // Skip items whose bounding sphere lies wholly outside the view frustum.
            let (centre, radius) = meshes.bounding_sphere(item.mesh);
            let c = (view * item.model.transform_point3(centre).extend(1.0)).xyz();
            let scale = item
                .model
                .x_axis
                .truncate()
                .length()
                .max(item.model.y_axis.truncate().length())
                .max(item.model.z_axis.truncate().length());
            let r = radius * scale;
            if c.z < NEAR_M - r || planes.iter().any(|p| p.dot(c) > r) {
                return Vec::new();
            }
            let mut verts = Vec::with_capacity(mesh.vertices.len());
            // For meshes of flat faces, whether each vertex's face is turned away from the camera.
            let mut facing_away = Vec::with_capacity(mesh.vertices.len());
            for v in &mesh.vertices {
                let world = item.model.transform_point3(Vec3::from(v.position));
                let n = (item.normal * Vec3::from(v.normal)).normalize_or_zero();
                let away = n.dot(world - camera.position) > 0.0;
                facing_away.push(away);
                // A culled face's vertices are never drawn: skip their shading.
                let colour = if (mesh.cull_back_faces && away) || !self.draw_colour {
                    Vec3::ZERO
                } else {
                    shade(
                        item.albedo * v.shade,
                        world,
                        n,
                        &scene.lights,
                        item.glow * v.glow,
                    )
                };
                verts.push(ViewVertex {
                    view: (view * world.extend(1.0)).xyz(),
                    colour,
                });
            }
            let mut out = Vec::new();
            for tri in mesh.indices.chunks_exact(3) {
                if mesh.cull_back_faces && facing_away[tri[0] as usize] {
                    continue;
                }
                let corners = [
                    verts[tri[0] as usize],
                    verts[tri[1] as usize],
                    verts[tri[2] as usize],
                ];
                let mut poly = [corners[0]; 4];
                let n = clip_near(&corners, &mut poly);
                for k in 1..n.saturating_sub(1) {
                    let p = [project(&poly[0]), project(&poly[k]), project(&poly[k + 1])];
                    if let Some(t) = screen_triangle(p, item.instance, w, h) {
                        out.push(t);
                    }
                }
            }
            out
        };
        // Items in parallel; the concatenation keeps draw order, so the result is the same.
        let lists: Vec<Vec<ScreenTriangle>> = if self.threads == 1 {
            scene.items.iter().map(per_item).collect()
        } else {
            self.pool
                .install(|| scene.items.par_iter().map(per_item).collect())
        };
        lists.concat()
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
            out[n] = ViewVertex {
                view: a.view.lerp(b.view, t),
                colour: a.colour.lerp(b.colour, t),
            };
            n += 1;
        }
    }
    n
}

fn screen_triangle(
    p: [(f32, f32, f32, Vec3); 3],
    instance: InstanceId,
    w: f32,
    h: f32,
) -> Option<ScreenTriangle> {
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
    let (row_min, row_max) = (
        (y_min - 0.5).ceil().max(0.0) as i32,
        ((y_max - 0.5).floor() as i32).min(h as i32 - 1),
    );
    let (col_min, col_max) = (
        (x_min - 0.5).ceil().max(0.0) as i32,
        ((x_max - 0.5).floor() as i32).min(w as i32 - 1),
    );
    if row_min > row_max || col_min > col_max {
        // Covers no pixel centre.
        return None;
    }
    Some(ScreenTriangle {
        x,
        y,
        inv_z: [p[0].2, p[1].2, p[2].2],
        c: [p[0].3, p[1].3, p[2].3],
        instance,
        y_min: row_min,
        y_max: row_max,
    })
}

/// Rasterizes rows `y0..y1` of one triangle into a band's buffers (which start at row `y0`).
///
/// Edge k (opposite corner k) is E_k(x, y) = a_k·x + b_k·y + c_k, positive inside. Each row's
/// span comes from the edges' x-intercepts, which move linearly down the rows, widened by a pixel
/// against rounding; the exact sign test then decides each pixel, with the top-left rule
/// breaking ties on shared edges.
fn raster<const COLOUR: bool>(
    t: &ScreenTriangle,
    w: i32,
    y0: i32,
    y1: i32,
    col: [&mut [f32]; 3],
    iz: &mut [f32],
    inst: &mut [InstanceId],
) {
    let [col_r, col_g, col_b] = col;
    let zero = f32x8::ZERO;
    let lanes = f32x8::from([0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]);
    let channel = |k: usize| [t.c[0][k], t.c[1][k], t.c[2][k]];
    let (cr, cg, cb) = (channel(0), channel(1), channel(2));
    let (x, y) = (t.x, t.y);
    let mut a = [0.0f32; 3];
    let mut b = [0.0f32; 3];
    let mut c = [0.0f32; 3];
    for k in 0..3 {
        let (p, q) = ((k + 1) % 3, (k + 2) % 3);
        let (dx, dy) = (x[q] - x[p], y[q] - y[p]);
        a[k] = -dy;
        b[k] = dx;
        let top_left = (dy == 0.0 && dx < 0.0) || dy > 0.0;
        c[k] = dy * x[p] - dx * y[p] + if top_left { 0.0 } else { -f32::EPSILON };
    }
    let area = a[0] * x[0] + b[0] * y[0] + c[0];
    if area <= 0.0 {
        return;
    }
    let inv_area = 1.0 / area;
    let x_lo = ((x[0].min(x[1]).min(x[2]) - 0.5).ceil().max(0.0)) as i32;
    let x_hi = ((x[0].max(x[1]).max(x[2]) - 0.5).floor() as i32).min(w - 1);
    if x_lo > x_hi {
        return;
    }
    // Reciprocals once per triangle rather than a division per edge and row.
    let inv_a = a.map(|v| if v != 0.0 { 1.0 / v } else { 0.0 });
    // 1/z and colour/z are affine in screen space.
    let dz_dx = (a[0] * t.inv_z[0] + a[1] * t.inv_z[1] + a[2] * t.inv_z[2]) * inv_area;
    for py in t.y_min.max(y0)..=t.y_max.min(y1 - 1) {
        let cy = py as f32 + 0.5;
        let mut lo = x_lo as f32;
        let mut hi = x_hi as f32;
        for k in 0..3 {
            let row_c = b[k] * cy + c[k];
            // The first pixel inside is ceil(bound - 0.5), the last floor(bound - 0.5).
            // Truncation (floor/ceil are not inlined on baseline x86-64) widens each end by at
            // most one pixel, which also absorbs rounding; the exact test decides. Negative
            // bounds truncate upwards but are clamped to x_lo = 0 below.
            if a[k] > 0.0 {
                lo = lo.max((-row_c * inv_a[k] - 0.5).max(-1.0e9) as i32 as f32);
            } else if a[k] < 0.0 {
                hi = hi.min((-row_c * inv_a[k] - 0.5).min(1.0e9) as i32 as f32 + 1.0);
            } else if row_c < 0.0 {
                hi = lo - 1.0;
            }
        }
        let (lo, hi) = (lo.max(x_lo as f32), hi.min(x_hi as f32));
        if lo > hi {
            continue;
        }
        let (start, end) = (lo as i32, hi as i32);
        let cx = start as f32 + 0.5;
        let e = [
            a[0] * cx + b[0] * cy + c[0],
            a[1] * cx + b[1] * cy + c[1],
            a[2] * cx + b[2] * cy + c[2],
        ];
        let z = (e[0] * t.inv_z[0] + e[1] * t.inv_z[1] + e[2] * t.inv_z[2]) * inv_area;
        let row = ((py - y0) * w) as usize;
        let (s0, s1) = (row + start as usize, row + end as usize);
        // Eight pixels at a time: edge values and 1/z from each pixel's offset, then the nearer
        // inside pixels written with selects; the last few pixels one by one.
        let n = s1 - s0 + 1;
        let mut k = 0;
        while k + 8 <= n {
            let f = f32x8::splat(k as f32) + lanes;
            let ea = f32x8::splat(e[0]) + f32x8::splat(a[0]) * f;
            let eb = f32x8::splat(e[1]) + f32x8::splat(a[1]) * f;
            let ec = f32x8::splat(e[2]) + f32x8::splat(a[2]) * f;
            let zk = f32x8::splat(z) + f32x8::splat(dz_dx) * f;
            let at = s0 + k;
            let current = f32x8::from(<[f32; 8]>::try_from(&iz[at..at + 8]).expect("eight"));
            let write =
                ea.simd_ge(zero) & eb.simd_ge(zero) & ec.simd_ge(zero) & zk.simd_gt(current);
            let bits = write.to_bitmask();
            if bits != 0 {
                let scale = f32x8::splat(inv_area) / zk;
                let plane = |c: [f32; 3]| {
                    (f32x8::splat(c[0]) * ea + f32x8::splat(c[1]) * eb + f32x8::splat(c[2]) * ec)
                        * scale
                };
                let store = |dst: &mut [f32], v: f32x8| {
                    let old = f32x8::from(<[f32; 8]>::try_from(&dst[at..at + 8]).expect("eight"));
                    dst[at..at + 8].copy_from_slice(&write.select(v, old).to_array());
                };
                store(iz, zk);
                if COLOUR {
                    store(col_r, plane(cr));
                    store(col_g, plane(cg));
                    store(col_b, plane(cb));
                }
                for lane in 0..8 {
                    if bits & (1 << lane) != 0 {
                        inst[at + lane] = t.instance;
                    }
                }
            }
            k += 8;
        }
        for k in k..n {
            let f = k as f32;
            let (ea, eb, ec) = (e[0] + a[0] * f, e[1] + a[1] * f, e[2] + a[2] * f);
            let zk = z + dz_dx * f;
            let i = s0 + k;
            if ea >= 0.0 && eb >= 0.0 && ec >= 0.0 && zk > iz[i] {
                iz[i] = zk;
                inst[i] = t.instance;
                if !COLOUR {
                    continue;
                }
                let s = inv_area / zk;
                col_r[i] = (cr[0] * ea + cr[1] * eb + cr[2] * ec) * s;
                col_g[i] = (cg[0] * ea + cg[1] * eb + cg[2] * ec) * s;
                col_b[i] = (cb[0] * ea + cb[1] * eb + cb[2] * ec) * s;
            }
        }
    }
}
