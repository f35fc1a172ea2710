//! The convolution's arithmetic on plain slices: `im2col`, one matrix product per image, and
//! the transposed products and `col2im` of the backward pass. Images are split between the
//! machine's cores (or fewer, inside [`with_threads`]); each core's matrix products go through
//! `gemm`.

use std::cell::Cell;

use crate::matmul::{matmul, matmul_rows, matmul_rows_strided};

thread_local! {
    /// The most threads this thread's convolutions spread their images over (0: one per core).
    static MAX_THREADS: Cell<usize> = const { Cell::new(0) };
}

/// Restores the thread's previous cap when [`with_threads`] returns or unwinds.
struct RestoreCap(usize);

impl Drop for RestoreCap {
    fn drop(&mut self) {
        MAX_THREADS.with(|c| c.set(self.0));
    }
}

/// Runs `f` with this thread's convolutions spreading their images over at most `threads`
/// threads (0: one per core). A caller that already keeps every core busy (evaluation workers,
/// one per core) passes 1, so its convolutions run on its own thread instead of contending for
/// the cores. Each image's forward arithmetic is the same on any thread, so outputs keep their
/// bits; the backward pass sums the weight gradients of each thread's images first, so their
/// rounding follows the number of threads.
pub fn with_threads<T>(threads: usize, f: impl FnOnce() -> T) -> T {
    let _restore = RestoreCap(MAX_THREADS.with(|c| c.replace(threads)));
    f()
}

/// Sizes of one convolution: NCHW input, OIHW square kernel, equal stride and zero padding on
/// both axes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct ConvDims {
    pub batch: usize,
    pub c_in: usize,
    pub h: usize,
    pub w: usize,
    pub c_out: usize,
    pub kernel: usize,
    pub stride: usize,
    pub padding: usize,
}

impl ConvDims {
    /// Output height.
    pub fn oh(&self) -> usize {
        (self.h + 2 * self.padding - self.kernel) / self.stride + 1
    }

    /// Output width.
    pub fn ow(&self) -> usize {
        (self.w + 2 * self.padding - self.kernel) / self.stride + 1
    }

    /// Rows of the column matrix: `c_in · kernel²`.
    fn patch(&self) -> usize {
        self.c_in * self.kernel * self.kernel
    }

    fn in_len(&self) -> usize {
        self.c_in * self.h * self.w
    }

    fn out_len(&self) -> usize {
        self.c_out * self.oh() * self.ow()
    }

    /// A 1×1 convolution of stride 1 reads its input as the column matrix itself.
    fn is_pointwise(&self) -> bool {
        self.kernel == 1 && self.stride == 1 && self.padding == 0
    }
}

/// Output pixels `ox` (and their input columns `ix = ox·stride + kx − padding`) that fall
/// inside the input, for kernel column `kx`.
fn valid_range(kx: usize, stride: usize, padding: usize, w: usize, ow: usize) -> (usize, usize) {
    // ix >= 0  <=>  ox >= ceil((padding - kx) / stride)
    let lo = if kx >= padding {
        0
    } else {
        (padding - kx).div_ceil(stride)
    };
    // ix <= w - 1  <=>  ox <= (w - 1 + padding - kx) / stride
    let hi = if w + padding > kx {
        ((w - 1 + padding - kx) / stride + 1).min(ow)
    } else {
        0
    };
    (lo, hi.max(lo))
}

/// One image's column matrix `[c_in·k², oh·ow]`: row `(c, ky, kx)` holds the input pixel each
/// output pixel's kernel tap reads (zero in the padding).
fn im2col(x: &[f32], d: &ConvDims, cols: &mut [f32]) {
    im2col_rows(x, d, 0..d.oh(), cols);
}

/// The columns of output rows `rows` only: `[c_in·k², rows.len()·ow]`, every entry written.
fn im2col_rows(x: &[f32], d: &ConvDims, rows: std::ops::Range<usize>, cols: &mut [f32]) {
    let (ow, k, s, p) = (d.ow(), d.kernel, d.stride, d.padding);
    let n = rows.len() * ow;
    for c in 0..d.c_in {
        let plane = &x[c * d.h * d.w..(c + 1) * d.h * d.w];
        for ky in 0..k {
            for kx in 0..k {
                let row = &mut cols[((c * k + ky) * k + kx) * n..][..n];
                let (lo, hi) = valid_range(kx, s, p, d.w, ow);
                for (j, oy) in rows.clone().enumerate() {
                    let out = &mut row[j * ow..(j + 1) * ow];
                    let iy = (oy * s + ky) as isize - p as isize;
                    if iy < 0 || iy >= d.h as isize {
                        out.fill(0.0);
                        continue;
                    }
                    let src = &plane[iy as usize * d.w..(iy as usize + 1) * d.w];
                    out[..lo].fill(0.0);
                    out[hi..].fill(0.0);
                    if s == 1 {
                        let ix0 = lo + kx - p;
                        out[lo..hi].copy_from_slice(&src[ix0..ix0 + (hi - lo)]);
                    } else {
                        for (ox, v) in out.iter_mut().enumerate().take(hi).skip(lo) {
                            *v = src[ox * s + kx - p];
                        }
                    }
                }
            }
        }
    }
}

/// The adjoint of [`im2col`]: adds each column entry back onto the input pixel it came from.
fn col2im(cols: &[f32], d: &ConvDims, x: &mut [f32]) {
    let (oh, ow, k, s, p) = (d.oh(), d.ow(), d.kernel, d.stride, d.padding);
    for c in 0..d.c_in {
        let plane = &mut x[c * d.h * d.w..(c + 1) * d.h * d.w];
        for ky in 0..k {
            for kx in 0..k {
                let row = &cols[((c * k + ky) * k + kx) * oh * ow..][..oh * ow];
                let (lo, hi) = valid_range(kx, s, p, d.w, ow);
                for oy in 0..oh {
                    let iy = (oy * s + ky) as isize - p as isize;
                    if iy < 0 || iy >= d.h as isize {
                        continue;
                    }
                    let dst = &mut plane[iy as usize * d.w..(iy as usize + 1) * d.w];
                    let src = &row[oy * ow..(oy + 1) * ow];
                    if s == 1 {
                        let ix0 = lo + kx - p;
                        let dst = &mut dst[ix0..ix0 + (hi - lo)];
                        dst.iter_mut().zip(&src[lo..hi]).for_each(|(a, b)| *a += b);
                    } else {
                        for ox in lo..hi {
                            dst[ox * s + kx - p] += src[ox];
                        }
                    }
                }
            }
        }
    }
}

/// How many threads share `batch` images: one per core (or the [`with_threads`] cap), at most
/// one per image.
fn threads_for(batch: usize) -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let cap = match MAX_THREADS.with(Cell::get) {
        0 => cores,
        n => n.min(cores),
    };
    cap.min(batch).max(1)
}

/// Runs `work(first_image, images)` on consecutive runs of images, one run per thread; the
/// results in image order.
fn per_chunk<T: Send>(batch: usize, work: impl Fn(usize, usize) -> T + Sync) -> Vec<T> {
    let threads = threads_for(batch);
    if threads == 1 {
        return vec![work(0, batch)];
    }
    let per = batch.div_ceil(threads);
    let work = &work;
    std::thread::scope(|s| {
        let handles: Vec<_> = (0..batch)
            .step_by(per.max(1))
            .map(|first| s.spawn(move || work(first, per.min(batch - first))))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a convolution thread panicked"))
            .collect()
    })
}

/// Floats of column matrix one block of output rows fills, at most: about 256 KiB, so that a
/// block's columns are still in the core's cache when the product reads them (a 144 × 144
/// output of 64 input channels would otherwise write and read back a 48 MB matrix).
const BLOCK_FLOATS: usize = 64 * 1024;

/// Output rows per block of [`forward`]: as many as fit [`BLOCK_FLOATS`], at least one.
fn block_rows(d: &ConvDims) -> usize {
    (BLOCK_FLOATS / (d.patch() * d.ow()).max(1)).clamp(1, d.oh().max(1))
}

/// `y = relu?(conv(x, w) + bias)` for every image: `x` `[batch, c_in, h, w]`, `w`
/// `[c_out, c_in, k, k]`, `bias` `[c_out]`; returns `[batch, c_out, oh, ow]`.
///
/// Each image goes a block of output rows at a time: the block's columns, one product into
/// the output's rows (their stride the whole image's), then the ReLU while they are in cache.
pub(crate) fn forward(x: &[f32], w: &[f32], bias: &[f32], d: &ConvDims, relu: bool) -> Vec<f32> {
    let mut chunks = per_chunk(d.batch, |first, n| {
        let mut out = Vec::with_capacity(n * d.out_len());
        for i in 0..n {
            for &b in bias {
                out.extend(std::iter::repeat_n(b, d.oh() * d.ow()));
            }
            let y = &mut out[i * d.out_len()..];
            let image = &x[(first + i) * d.in_len()..][..d.in_len()];
            forward_image(image, w, d, relu, block_rows(d), y);
        }
        out
    });
    if chunks.len() == 1 {
        return chunks.pop().unwrap_or_default();
    }
    chunks.concat()
}

/// One image's output added onto `y` (`[c_out, oh·ow]`, holding the bias), then the ReLU, `per`
/// output rows at a time.
fn forward_image(image: &[f32], w: &[f32], d: &ConvDims, relu: bool, per: usize, y: &mut [f32]) {
    let (ohw, patch) = (d.oh() * d.ow(), d.patch());
    if d.is_pointwise() {
        matmul_rows(&mut y[..d.c_out * ohw], w, image, d.c_out, ohw, patch, true);
        if relu {
            y[..d.c_out * ohw].iter_mut().for_each(|v| *v = v.max(0.0));
        }
        return;
    }
    let ow = d.ow();
    let mut cols = vec![0.0f32; patch * per * ow];
    for r0 in (0..d.oh()).step_by(per) {
        let rows = r0..(r0 + per).min(d.oh());
        let n = rows.len() * ow;
        im2col_rows(image, d, rows.clone(), &mut cols[..patch * n]);
        let dst = &mut y[r0 * ow..];
        matmul_rows_strided(dst, ohw, w, &cols[..patch * n], d.c_out, n, patch, true);
        if relu {
            for o in 0..d.c_out {
                let row = &mut y[o * ohw + r0 * ow..][..n];
                row.iter_mut().for_each(|v| *v = v.max(0.0));
            }
        }
    }
}

/// Gradients of a convolution's input (when asked), weight and bias.
pub(crate) struct ConvGrads {
    pub x: Option<Vec<f32>>,
    pub w: Vec<f32>,
    pub bias: Vec<f32>,
}

/// The backward pass of [`forward`] from the output gradient `grad_y`; `y` is the forward
/// output (its zeros mark where the ReLU cut the gradient, when `relu`).
#[allow(clippy::too_many_arguments)]
pub(crate) fn backward(
    x: &[f32],
    w: &[f32],
    y: &[f32],
    grad_y: &[f32],
    d: &ConvDims,
    relu: bool,
    want_x: bool,
) -> ConvGrads {
    let (ohw, patch) = (d.oh() * d.ow(), d.patch());
    let chunks = per_chunk(d.batch, |first, n| {
        let mut gw = vec![0.0f32; d.c_out * patch];
        let mut gb = vec![0.0f32; d.c_out];
        let mut gx = vec![0.0f32; if want_x { n * d.in_len() } else { 0 }];
        let mut cols = vec![0.0f32; if d.is_pointwise() { 0 } else { patch * ohw }];
        let mut gcols = vec![
            0.0f32;
            if want_x && !d.is_pointwise() {
                patch * ohw
            } else {
                0
            }
        ];
        let mut gy = vec![0.0f32; d.out_len()];
        for i in 0..n {
            let image = first + i;
            let input = &x[image * d.in_len()..][..d.in_len()];
            let out = &y[image * d.out_len()..][..d.out_len()];
            gy.copy_from_slice(&grad_y[image * d.out_len()..][..d.out_len()]);
            if relu {
                gy.iter_mut()
                    .zip(out)
                    .for_each(|(g, &v)| *g = if v > 0.0 { *g } else { 0.0 });
            }
            for (b, row) in gb.iter_mut().zip(gy.chunks_exact(ohw)) {
                *b += row.iter().sum::<f32>();
            }
            let cols: &[f32] = if d.is_pointwise() {
                input
            } else {
                im2col(input, d, &mut cols);
                &cols
            };
            // dW += dY · colsᵀ: [c_out, ohw] x [ohw, patch].
            matmul(
                &mut gw,
                &gy,
                (ohw as isize, 1),
                cols,
                (1, ohw as isize),
                d.c_out,
                patch,
                ohw,
                true,
            );
            if want_x {
                let dx = &mut gx[i * d.in_len()..(i + 1) * d.in_len()];
                // dcols = Wᵀ · dY: [patch, c_out] x [c_out, ohw].
                let target: &mut [f32] = if d.is_pointwise() { dx } else { &mut gcols };
                matmul(
                    target,
                    w,
                    (1, patch as isize),
                    &gy,
                    (ohw as isize, 1),
                    patch,
                    ohw,
                    d.c_out,
                    false,
                );
                if !d.is_pointwise() {
                    col2im(&gcols, d, dx);
                }
            }
        }
        (gx, gw, gb)
    });
    let mut grads = ConvGrads {
        x: want_x.then(|| Vec::with_capacity(d.batch * d.in_len())),
        w: vec![0.0f32; d.c_out * patch],
        bias: vec![0.0f32; d.c_out],
    };
    for (gx, gw, gb) in chunks {
        if let Some(x) = grads.x.as_mut() {
            x.extend_from_slice(&gx);
        }
        grads.w.iter_mut().zip(&gw).for_each(|(a, b)| *a += b);
        grads.bias.iter_mut().zip(&gb).for_each(|(a, b)| *a += b);
    }
    grads
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The convolution by its definition, one multiply-add at a time.
    fn direct(x: &[f32], w: &[f32], bias: &[f32], d: &ConvDims) -> Vec<f32> {
        let (oh, ow, k) = (d.oh(), d.ow(), d.kernel);
        let mut y = vec![0.0f32; d.batch * d.out_len()];
        for n in 0..d.batch {
            for o in 0..d.c_out {
                for oy in 0..oh {
                    for ox in 0..ow {
                        let mut acc = bias[o];
                        for c in 0..d.c_in {
                            for ky in 0..k {
                                for kx in 0..k {
                                    let iy = (oy * d.stride + ky) as isize - d.padding as isize;
                                    let ix = (ox * d.stride + kx) as isize - d.padding as isize;
                                    if iy < 0 || ix < 0 || iy >= d.h as isize || ix >= d.w as isize
                                    {
                                        continue;
                                    }
                                    let xi =
                                        ((n * d.c_in + c) * d.h + iy as usize) * d.w + ix as usize;
                                    acc += x[xi] * w[((o * d.c_in + c) * k + ky) * k + kx];
                                }
                            }
                        }
                        y[((n * d.c_out + o) * oh + oy) * ow + ox] = acc;
                    }
                }
            }
        }
        y
    }

    fn values(n: usize, seed: u32) -> Vec<f32> {
        (0..n)
            .map(|i| ((i as u32).wrapping_mul(2_654_435_761).wrapping_add(seed) >> 8) as f32)
            .map(|v| v / (1u32 << 24) as f32 - 0.5)
            .collect()
    }

    fn shapes() -> Vec<ConvDims> {
        let d = |c_in, h, w, c_out, kernel, stride, padding| ConvDims {
            batch: 3,
            c_in,
            h,
            w,
            c_out,
            kernel,
            stride,
            padding,
        };
        vec![
            d(3, 9, 7, 4, 3, 2, 1),
            d(2, 8, 8, 5, 3, 1, 1),
            d(4, 6, 5, 3, 1, 1, 0),
            d(2, 7, 9, 2, 5, 2, 2),
            d(3, 5, 5, 2, 3, 3, 0),
        ]
    }

    #[test]
    fn the_forward_pass_gives_the_same_bits_on_one_thread_as_on_every_core() {
        for d in shapes() {
            let (x, w, b) = (
                values(d.batch * d.in_len(), 8),
                values(d.c_out * d.patch(), 9),
                values(d.c_out, 10),
            );
            let cores = forward(&x, &w, &b, &d, true);
            let one = with_threads(1, || forward(&x, &w, &b, &d, true));
            assert_eq!(MAX_THREADS.with(Cell::get), 0, "the cap is lifted after");
            let bits = |v: &[f32]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&one), bits(&cores), "{d:?}");
        }
    }

    /// Blocks of output rows give the bits of one product over the whole image, so the blocks'
    /// size is free to follow the cache.
    #[test]
    fn blocks_of_output_rows_give_the_bits_of_the_whole_image() {
        let mut shapes = shapes();
        // The mask model's widest layer, narrowed: 64 channels in, 144-pixel rows.
        shapes.push(ConvDims {
            batch: 1,
            c_in: 64,
            h: 12,
            w: 144,
            c_out: 32,
            kernel: 3,
            stride: 1,
            padding: 1,
        });
        for d in shapes {
            let (x, w, b) = (
                values(d.in_len(), 11),
                values(d.c_out * d.patch(), 12),
                values(d.c_out, 13),
            );
            let run = |per: usize| {
                let mut y: Vec<f32> = b
                    .iter()
                    .flat_map(|&v| std::iter::repeat_n(v, d.oh() * d.ow()))
                    .collect();
                forward_image(&x, &w, &d, true, per, &mut y);
                y.iter().map(|f| f.to_bits()).collect::<Vec<_>>()
            };
            let whole = run(d.oh());
            for per in [1, 2, 3] {
                assert_eq!(run(per), whole, "{d:?}, {per} rows a block");
            }
        }
    }

    #[test]
    fn the_column_product_matches_the_definition() {
        for d in shapes() {
            let (x, w, b) = (
                values(d.batch * d.in_len(), 1),
                values(d.c_out * d.patch(), 2),
                values(d.c_out, 3),
            );
            let fast = forward(&x, &w, &b, &d, false);
            let slow = direct(&x, &w, &b, &d);
            for (a, e) in fast.iter().zip(&slow) {
                assert!((a - e).abs() < 1e-4, "{d:?}: {a} vs {e}");
            }
        }
    }

    /// The backward pass is the adjoint of the forward one: for a loss `Σ g·y`, each gradient
    /// matches a finite difference of the definition (without the ReLU, whose kinks finite
    /// differences straddle; the layer's test checks it against burn's).
    #[test]
    fn gradients_match_finite_differences() {
        for d in shapes() {
            let (x, w, b, g) = (
                values(d.batch * d.in_len(), 4),
                values(d.c_out * d.patch(), 5),
                values(d.c_out, 6),
                values(d.batch * d.out_len(), 7),
            );
            let loss = |x: &[f32], w: &[f32], b: &[f32]| -> f64 {
                let y = direct(x, w, b, &d);
                y.iter().zip(&g).map(|(&y, &g)| (y * g) as f64).sum()
            };
            let y = forward(&x, &w, &b, &d, false);
            let grads = backward(&x, &w, &y, &g, &d, false, true);
            let eps = 1e-3f32;
            let check = |which: &str, at: usize, analytic: f32, bumped: &dyn Fn(f32) -> f64| {
                let numeric = (bumped(eps) - bumped(-eps)) / (2.0 * eps as f64);
                assert!(
                    (numeric - analytic as f64).abs() < 1e-2,
                    "{d:?} d{which}[{at}]: analytic {analytic}, numeric {numeric}"
                );
            };
            for at in (0..x.len()).step_by(7) {
                check("x", at, grads.x.as_ref().unwrap()[at], &|e| {
                    let mut x2 = x.clone();
                    x2[at] += e;
                    loss(&x2, &w, &b)
                });
            }
            for at in (0..w.len()).step_by(3) {
                check("w", at, grads.w[at], &|e| {
                    let mut w2 = w.clone();
                    w2[at] += e;
                    loss(&x, &w2, &b)
                });
            }
            for at in 0..b.len() {
                check("bias", at, grads.bias[at], &|e| {
                    let mut b2 = b.clone();
                    b2[at] += e;
                    loss(&x, &w, &b2)
                });
            }
        }
    }
}
