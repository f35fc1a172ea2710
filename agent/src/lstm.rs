//! A fused LSTM layer as a burn backend extension: the input projection of every step and the
//! recurrence of every direction in one operation, forward and backward written out
//! (backpropagation through time). Each direction runs on its own thread; matrix products go
//! through `gemm`, and the cells' element-wise work through loops compiled for AVX-512 where the
//! CPU has it. It serves the flex backend, with and without autodiff; [`crate::encoder`] falls
//! back to burn's per-step operations elsewhere.
use std::sync::Arc;

use burn::backend::TensorMetadata;
use burn::backend::autodiff::Autodiff;
use burn::backend::autodiff::checkpoint::base::Checkpointer;
use burn::backend::autodiff::checkpoint::strategy::CheckpointStrategy;
use burn::backend::autodiff::grads::Gradients;
use burn::backend::autodiff::ops::{Backward, Ops, OpsKind};
use burn::backend::tensor::FloatTensor;
use burn::backend::{Backend, Dispatch, Flex, backend_extension};
use burn::tensor::{Device, Shape, Tensor};

use crate::flex_buffers::{floats, register_grads, tensor};
use crate::matmul::{matmul, matmul_rows, transpose};

/// A bidirectional (or one-way) LSTM layer: the input projection of every step and the whole
/// recurrence `h_t, c_t = cell(x_t · w_in + bias + h_{t-1} · w_rec, c_{t-1})` of every direction.
#[backend_extension(Flex, Autodiff)]
pub trait FusedLstmBackend: Backend {
    /// Hidden states of every step. Direction `d` uses `w_in[d]`, `bias[d]` and `w_rec[d]` (gates
    /// in the order input, forget, cell, output) and owns columns `d * hidden..` of the output;
    /// odd directions read time backwards.
    ///
    /// # Shapes
    ///
    /// - x: `[batch, time, input]`
    /// - w_in: `[directions, input, 4 * hidden]`
    /// - bias: `[directions, 4 * hidden]`
    /// - w_rec: `[directions, hidden, 4 * hidden]`
    /// - output: `[batch, time, directions * hidden]`
    fn fused_lstm(
        x: FloatTensor<Self>,
        w_in: FloatTensor<Self>,
        bias: FloatTensor<Self>,
        w_rec: FloatTensor<Self>,
    ) -> FloatTensor<Self>;
}

/// Runs [`FusedLstmBackend::fused_lstm`] on burn tensors (flex devices only).
///
/// # Shapes
///
/// - x: `[batch, time, input]`
/// - w_in: `[directions, input, 4 * hidden]`
/// - bias: `[directions, 4 * hidden]`
/// - w_rec: `[directions, hidden, 4 * hidden]`
/// - output: `[batch, time, directions * hidden]`
pub fn fused_lstm(x: Tensor<3>, w_in: Tensor<3>, bias: Tensor<2>, w_rec: Tensor<3>) -> Tensor<3> {
    Tensor::from_dispatch(<Dispatch as FusedLstmBackend>::fused_lstm(
        x.into_dispatch(),
        w_in.into_dispatch(),
        bias.into_dispatch(),
        w_rec.into_dispatch(),
    ))
}

/// Whether `device` runs [`fused_lstm`] (flex, with or without autodiff).
pub fn supports_fused(device: &Device) -> bool {
    *device == Device::flex() || *device == Device::flex().autodiff()
}

/// Sizes of one layer.
#[derive(Clone, Copy, Debug)]
struct Dims {
    directions: usize,
    time: usize,
    batch: usize,
    input: usize,
    hidden: usize,
}

impl Dims {
    /// The time index direction `d` reads at its step `s`.
    fn time_of(&self, d: usize, s: usize) -> usize {
        if d % 2 == 1 { self.time - 1 - s } else { s }
    }

    /// Direction `d`'s block of a per-direction array laid out `[directions, ..]`.
    fn block<'a>(&self, values: &'a [f32], d: usize) -> &'a [f32] {
        let len = values.len() / self.directions;
        &values[d * len..(d + 1) * len]
    }

    /// Pairs of (step-major row `s * batch + b`, time-major row `b * time + t`) of direction `d`.
    fn rows(&self, d: usize) -> impl Iterator<Item = (usize, usize)> + '_ {
        (0..self.time).flat_map(move |s| {
            let t = self.time_of(d, s);
            (0..self.batch).map(move |b| (s * self.batch + b, b * self.time + t))
        })
    }

    /// Direction `d`'s rows `[step, batch, width]` out of the time-major `[batch, time, stride]`,
    /// whose columns `offset..offset + width` it owns.
    fn gather(
        &self,
        values: &[f32],
        d: usize,
        stride: usize,
        offset: usize,
        width: usize,
    ) -> Vec<f32> {
        let mut out = vec![0.0f32; self.time * self.batch * width];
        for (step_row, time_row) in self.rows(d) {
            let from = time_row * stride + offset;
            out[step_row * width..(step_row + 1) * width]
                .copy_from_slice(&values[from..from + width]);
        }
        out
    }

    /// The inverse of [`Dims::gather`]: writes direction `d`'s step-major rows into `out`.
    fn scatter(
        &self,
        steps: &[f32],
        out: &mut [f32],
        d: usize,
        stride: usize,
        offset: usize,
        width: usize,
    ) {
        for (step_row, time_row) in self.rows(d) {
            let to = time_row * stride + offset;
            out[to..to + width].copy_from_slice(&steps[step_row * width..(step_row + 1) * width]);
        }
    }

    fn of(x: &Shape, w_in: &Shape, bias: &Shape, w_rec: &Shape) -> Dims {
        let [batch, time, input] = x.dims::<3>();
        let [directions, hidden, four_h] = w_rec.dims::<3>();
        assert!(
            four_h == 4 * hidden
                && w_in.dims::<3>() == [directions, input, four_h]
                && bias.dims::<2>() == [directions, four_h],
            "fused_lstm: x {x:?}, w_in {w_in:?}, bias {bias:?} and w_rec {w_rec:?} must be [batch, time, input], [directions, input, 4 * hidden], [directions, 4 * hidden] and [directions, hidden, 4 * hidden]"
        );
        Dims {
            directions,
            time,
            batch,
            input,
            hidden,
        }
    }
}

/// What the backward pass needs from one direction's forward pass, all step-major
/// (`[step, batch, width]`, in the direction's reading order).
#[derive(Debug)]
struct DirectionTrace {
    /// The inputs.
    x: Vec<f32>,
    /// Activated gates `i, f, g, o`.
    gates: Vec<f32>,
    /// Cell states.
    cells: Vec<f32>,
    /// `tanh` of the cell states.
    cells_tanh: Vec<f32>,
    /// Hidden states.
    hiddens: Vec<f32>,
}

/// What the backward pass needs from the forward pass.
#[derive(Debug)]
struct Trace {
    dims: Dims,
    w_in: Vec<f32>,
    w_rec: Vec<f32>,
    directions: Vec<DirectionTrace>,
}

/// Gradients of the four inputs of [`FusedLstmBackend::fused_lstm`], in their layouts.
struct Grads {
    x: Vec<f32>,
    w_in: Vec<f32>,
    bias: Vec<f32>,
    w_rec: Vec<f32>,
}

/// `work(d)` for every direction `d`, each on its own thread, the results in direction order.
fn per_direction<T: Send>(directions: usize, work: impl Fn(usize) -> T + Sync) -> Vec<T> {
    let work = &work;
    std::thread::scope(|s| {
        let handles: Vec<_> = (0..directions).map(|d| s.spawn(move || work(d))).collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("an LSTM direction panicked"))
            .collect()
    })
}

/// The forward pass, one thread per direction; `x` is `[batch, time, input]`.
fn forward(x: &[f32], w_in: Vec<f32>, bias: &[f32], w_rec: Vec<f32>, dims: Dims) -> Trace {
    let directions = per_direction(dims.directions, |d| {
        let (w_in, bias, w_rec) = (
            dims.block(&w_in, d),
            dims.block(bias, d),
            dims.block(&w_rec, d),
        );
        forward_direction(x, w_in, bias, w_rec, d, dims)
    });
    Trace {
        dims,
        w_in,
        w_rec,
        directions,
    }
}

/// One direction: the input projection of every step in one product, then the recurrence.
fn forward_direction(
    x: &[f32],
    w_in: &[f32],
    bias: &[f32],
    w_rec: &[f32],
    d: usize,
    dims: Dims,
) -> DirectionTrace {
    let (batch, h, e) = (dims.batch, dims.hidden, dims.input);
    let rows = dims.time * batch;
    let x = dims.gather(x, d, e, 0, e);
    // gates = x · w_in + bias for every step at once: [rows, e] x [e, 4h].
    let mut gates = Vec::with_capacity(rows * 4 * h);
    (0..rows).for_each(|_| gates.extend_from_slice(bias));
    matmul_rows(&mut gates, &x, w_in, rows, 4 * h, e, true);
    let mut cells = vec![0.0f32; rows * h];
    let mut cells_tanh = vec![0.0f32; rows * h];
    let mut hiddens = vec![0.0f32; rows * h];
    let zeros = vec![0.0f32; batch * h];
    let step_gates = batch * 4 * h;
    let step_state = batch * h;
    for t in 0..dims.time {
        let (before, now) = hiddens.split_at_mut(t * step_state);
        let g = &mut gates[t * step_gates..(t + 1) * step_gates];
        if t > 0 {
            // g += h_{t-1} · w_rec: [batch, h] x [h, 4h].
            let h_prev = &before[(t - 1) * step_state..];
            matmul_rows(g, h_prev, w_rec, batch, 4 * h, h, true);
        }
        let (cells_before, cells_now) = cells.split_at_mut(t * step_state);
        let c_prev = if t > 0 {
            &cells_before[(t - 1) * step_state..]
        } else {
            &zeros[..]
        };
        let c_now = &mut cells_now[..step_state];
        let tc_now = &mut cells_tanh[t * step_state..(t + 1) * step_state];
        let h_now = &mut now[..step_state];
        cell_forward(g, c_prev, c_now, tc_now, h_now, h);
    }
    DirectionTrace {
        x,
        gates,
        cells,
        cells_tanh,
        hiddens,
    }
}

/// Gradients of the four inputs from those of the outputs (`[batch, time, directions * hidden]`),
/// one thread per direction.
fn backward(trace: &Trace, grad_out: &[f32]) -> Grads {
    let dims = trace.dims;
    let (e, h, four_h) = (dims.input, dims.hidden, 4 * dims.hidden);
    let per_direction = per_direction(dims.directions, |d| {
        let (w_in, w_rec) = (dims.block(&trace.w_in, d), dims.block(&trace.w_rec, d));
        backward_direction(&trace.directions[d], w_in, w_rec, grad_out, d, dims)
    });
    let mut grads = Grads {
        x: vec![0.0f32; dims.batch * dims.time * e],
        w_in: Vec::with_capacity(dims.directions * e * four_h),
        bias: Vec::with_capacity(dims.directions * four_h),
        w_rec: Vec::with_capacity(dims.directions * h * four_h),
    };
    for g in per_direction {
        grads.x.iter_mut().zip(&g.x).for_each(|(a, b)| *a += b);
        grads.w_in.extend_from_slice(&g.w_in);
        grads.bias.extend_from_slice(&g.bias);
        grads.w_rec.extend_from_slice(&g.w_rec);
    }
    grads
}

/// Backpropagation through time for one direction, then the input projection's gradients: the
/// direction's share of [`Grads`] (`x` time-major, the weights and bias its own blocks).
fn backward_direction(
    dt: &DirectionTrace,
    w_in: &[f32],
    w_rec: &[f32],
    grad_out: &[f32],
    d: usize,
    dims: Dims,
) -> Grads {
    let (batch, h, e) = (dims.batch, dims.hidden, dims.input);
    let rows = dims.time * batch;
    let step_gates = batch * 4 * h;
    let step_state = batch * h;
    let grad_h = dims.gather(grad_out, d, dims.directions * h, d * h, h);
    // w_recᵀ, row-major [4h, h], once: every step's product then reads it contiguously.
    let w_t = transpose(w_rec, h, 4 * h);
    let mut grad_gates = vec![0.0f32; rows * 4 * h];
    let mut dh_next = vec![0.0f32; step_state];
    let mut dc_next = vec![0.0f32; step_state];
    let zeros = vec![0.0f32; step_state];
    for t in (0..dims.time).rev() {
        let a = &dt.gates[t * step_gates..(t + 1) * step_gates];
        let tc = &dt.cells_tanh[t * step_state..(t + 1) * step_state];
        let c_prev = if t > 0 {
            &dt.cells[(t - 1) * step_state..t * step_state]
        } else {
            &zeros[..]
        };
        let gh = &grad_h[t * step_state..(t + 1) * step_state];
        let dg = &mut grad_gates[t * step_gates..(t + 1) * step_gates];
        cell_backward(a, tc, c_prev, gh, dg, &dh_next, &mut dc_next, h);
        if t > 0 {
            // dh_{t-1} = dG_t · w_recᵀ: [batch, 4h] x [4h, h].
            matmul_rows(&mut dh_next, dg, &w_t, batch, h, 4 * h, false);
        }
    }
    // dw_rec = Σ_t h_{t-1}ᵀ · dG_t, one product over steps 1.. (h_{-1} is zero).
    let mut grad_w_rec = vec![0.0f32; h * 4 * h];
    if dims.time > 1 {
        let prev = (dims.time - 1) * batch;
        matmul(
            &mut grad_w_rec,
            &dt.hiddens[..prev * h],
            (1, h as isize),
            &grad_gates[step_gates..],
            (4 * h as isize, 1),
            h,
            4 * h,
            prev,
            false,
        );
    }
    // dw_in = xᵀ · dG over every step; dbias = Σ dG; dx = dG · w_inᵀ.
    let mut grad_w_in = vec![0.0f32; e * 4 * h];
    matmul(
        &mut grad_w_in,
        &dt.x,
        (1, e as isize),
        &grad_gates,
        (4 * h as isize, 1),
        e,
        4 * h,
        rows,
        false,
    );
    let mut grad_bias = vec![0.0f32; 4 * h];
    for row in grad_gates.chunks(4 * h) {
        grad_bias.iter_mut().zip(row).for_each(|(a, b)| *a += b);
    }
    let mut grad_x_steps = vec![0.0f32; rows * e];
    matmul(
        &mut grad_x_steps,
        &grad_gates,
        (4 * h as isize, 1),
        w_in,
        (1, 4 * h as isize),
        rows,
        e,
        4 * h,
        false,
    );
    let mut grad_x = vec![0.0f32; rows * e];
    dims.scatter(&grad_x_steps, &mut grad_x, d, e, 0, e);
    Grads {
        x: grad_x,
        w_in: grad_w_in,
        bias: grad_bias,
        w_rec: grad_w_rec,
    }
}

/// Defines `$name`, which runs `$body` compiled for AVX-512 where the CPU has it and for the
/// build's baseline (SSE2) elsewhere, so the element-wise loops run 16 lanes wide; `$baseline` is
/// the same body without the dispatch (for tests).
macro_rules! widest_simd {
    ($(#[$doc:meta])* fn $name:ident / $baseline:ident($($arg:ident: $ty:ty),* $(,)?) $body:block) => {
        #[inline(always)]
        #[allow(clippy::too_many_arguments)]
        fn $baseline($($arg: $ty),*) $body

        $(#[$doc])*
        #[allow(clippy::too_many_arguments)]
        fn $name($($arg: $ty),*) {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx512f")]
                #[allow(clippy::too_many_arguments)]
                fn avx512($($arg: $ty),*) {
                    $baseline($($arg),*)
                }
                if std::arch::is_x86_feature_detected!("avx512f") {
                    // SAFETY: the CPU has AVX-512F, checked just above.
                    return unsafe { avx512($($arg),*) };
                }
            }
            $baseline($($arg),*)
        }
    };
}

widest_simd! {
    /// One step's cells for every batch row: activates `gates` (`[batch, 4h]`, pre-activations on
    /// entry) in place and writes the cell states, their `tanh` and the hidden states
    /// (`[batch, h]` each) from the previous cell states.
    fn cell_forward / cell_forward_rows(
        gates: &mut [f32],
        c_prev: &[f32],
        cells: &mut [f32],
        cells_tanh: &mut [f32],
        hiddens: &mut [f32],
        h: usize,
    ) {
        let rows = gates
            .chunks_exact_mut(4 * h)
            .zip(c_prev.chunks_exact(h))
            .zip(cells.chunks_exact_mut(h))
            .zip(cells_tanh.chunks_exact_mut(h))
            .zip(hiddens.chunks_exact_mut(h));
        for ((((row, cp), c), tc), hr) in rows {
            let (i_f, rest) = row.split_at_mut(2 * h);
            let (cand, o) = rest.split_at_mut(h);
            i_f.iter_mut().for_each(|v| *v = sigmoid(*v));
            cand.iter_mut().for_each(|v| *v = tanh(*v));
            o.iter_mut().for_each(|v| *v = sigmoid(*v));
            let (i, f) = (&i_f[..h], &i_f[h..2 * h]);
            let (cand, o, cp) = (&cand[..h], &o[..h], &cp[..h]);
            let (c, tc, hr) = (&mut c[..h], &mut tc[..h], &mut hr[..h]);
            for j in 0..h {
                c[j] = f[j] * cp[j] + i[j] * cand[j];
                tc[j] = tanh(c[j]);
                hr[j] = o[j] * tc[j];
            }
        }
    }
}

widest_simd! {
    /// One step of backpropagation through the cells of every batch row: from the activated
    /// `gates` (`[batch, 4h]`), the cells' `tanh`, the previous cell states, the gradient reaching
    /// the hidden states from the output (`grad_h`) and from the next step (`dh_next`), and the
    /// cell gradient from the next step (`dc_next`, replaced by this step's), writes the
    /// pre-activation gate gradients `grad_gates`.
    fn cell_backward / cell_backward_rows(
        gates: &[f32],
        cells_tanh: &[f32],
        c_prev: &[f32],
        grad_h: &[f32],
        grad_gates: &mut [f32],
        dh_next: &[f32],
        dc_next: &mut [f32],
        h: usize,
    ) {
        let rows = gates
            .chunks_exact(4 * h)
            .zip(grad_gates.chunks_exact_mut(4 * h))
            .zip(cells_tanh.chunks_exact(h))
            .zip(c_prev.chunks_exact(h))
            .zip(grad_h.chunks_exact(h))
            .zip(dh_next.chunks_exact(h))
            .zip(dc_next.chunks_exact_mut(h));
        for ((((((ar, dgr), tc), cp), gh), dhn), dcn) in rows {
            let (i, f, cand, o) = (&ar[..h], &ar[h..2 * h], &ar[2 * h..3 * h], &ar[3 * h..]);
            let (di, rest) = dgr.split_at_mut(h);
            let (df, rest) = rest.split_at_mut(h);
            let (dcand, d_o) = rest.split_at_mut(h);
            let (df, dcand, d_o) = (&mut df[..h], &mut dcand[..h], &mut d_o[..h]);
            let (tc, cp, gh, dhn, dcn) = (&tc[..h], &cp[..h], &gh[..h], &dhn[..h], &mut dcn[..h]);
            for j in 0..h {
                let dh = gh[j] + dhn[j];
                let dc = dh * o[j] * (1.0 - tc[j] * tc[j]) + dcn[j];
                d_o[j] = dh * tc[j] * o[j] * (1.0 - o[j]);
                di[j] = dc * cand[j] * i[j] * (1.0 - i[j]);
                dcand[j] = dc * i[j] * (1.0 - cand[j] * cand[j]);
                df[j] = dc * cp[j] * f[j] * (1.0 - f[j]);
                dcn[j] = dc * f[j];
            }
        }
    }
}

/// `e^x` for `x` in f32 range, branch-free so loops over it vectorise: `x = n ln 2 + r`, a degree-6
/// polynomial for `e^r` on `|r| ≤ ln 2 / 2` (relative error below 2e-7), `2^n` from the exponent
/// bits.
#[inline(always)]
fn exp(x: f32) -> f32 {
    let x = x.clamp(-87.0, 88.0);
    // Round x / ln 2 to the nearest integer with the 1.5 · 2^23 trick (adds vectorise; floor may not).
    let shifter = 12_582_912.0f32;
    let y = x * std::f32::consts::LOG2_E + shifter;
    let n = y - shifter;
    let r = x - n * 0.693_145_75 - n * 1.428_606_8e-6;
    let p = 1.0
        + r * (1.0
            + r * (0.5
                + r * (0.166_666_67
                    + r * (0.041_666_668 + r * (0.008_333_334 + r * 0.001_388_889)))));
    // `y`'s low mantissa bits hold n: 2^(n + 127) without a float → int conversion (which is
    // saturating in Rust and so stays scalar).
    let scale = f32::from_bits(
        y.to_bits()
            .wrapping_sub(shifter.to_bits())
            .wrapping_add(127)
            << 23,
    );
    p * scale
}

#[inline(always)]
fn sigmoid(x: f32) -> f32 {
    1.0 / (1.0 + exp(-x))
}

#[inline(always)]
fn tanh(x: f32) -> f32 {
    2.0 / (1.0 + exp(-2.0 * x)) - 1.0
}

/// The forward pass on flex tensors: its trace and the output tensor
/// (`[batch, time, directions * hidden]`).
fn run_forward(
    x: FloatTensor<Flex>,
    w_in: FloatTensor<Flex>,
    bias: FloatTensor<Flex>,
    w_rec: FloatTensor<Flex>,
) -> (Trace, FloatTensor<Flex>) {
    let device = x.device();
    let dims = Dims::of(&x.shape(), &w_in.shape(), &bias.shape(), &w_rec.shape());
    let trace = forward(&floats(x), floats(w_in), &floats(bias), floats(w_rec), dims);
    let width = dims.directions * dims.hidden;
    let mut out = vec![0.0f32; dims.batch * dims.time * width];
    for (d, dt) in trace.directions.iter().enumerate() {
        dims.scatter(
            &dt.hiddens,
            &mut out,
            d,
            width,
            d * dims.hidden,
            dims.hidden,
        );
    }
    let shape = Shape::new([dims.batch, dims.time, width]);
    (trace, tensor(out, shape, &device))
}

impl FusedLstmBackend for Flex {
    fn fused_lstm(
        x: FloatTensor<Self>,
        w_in: FloatTensor<Self>,
        bias: FloatTensor<Self>,
        w_rec: FloatTensor<Self>,
    ) -> FloatTensor<Self> {
        run_forward(x, w_in, bias, w_rec).1
    }
}

impl<C: CheckpointStrategy> FusedLstmBackend for Autodiff<Flex, C> {
    fn fused_lstm(
        x: FloatTensor<Self>,
        w_in: FloatTensor<Self>,
        bias: FloatTensor<Self>,
        w_rec: FloatTensor<Self>,
    ) -> FloatTensor<Self> {
        #[derive(Debug)]
        struct FusedLstmBackward;

        impl Backward<Flex, 4> for FusedLstmBackward {
            type State = Arc<Trace>;

            fn backward(
                self,
                ops: Ops<Self::State, 4>,
                grads: &mut Gradients,
                _: &mut Checkpointer,
            ) {
                let grad = grads.consume::<Flex>(&ops.node);
                let device = grad.device();
                let trace = ops.state;
                let g = backward(&trace, &floats(grad));
                let Dims {
                    directions,
                    time,
                    batch,
                    input,
                    hidden,
                } = trace.dims;
                let results = [
                    (g.x, Shape::new([batch, time, input])),
                    (g.w_in, Shape::new([directions, input, 4 * hidden])),
                    (g.bias, Shape::new([directions, 4 * hidden])),
                    (g.w_rec, Shape::new([directions, hidden, 4 * hidden])),
                ];
                register_grads(
                    grads,
                    ops.parents.map(|p| p.map(|n| n.id)),
                    results,
                    &device,
                );
            }
        }

        let prep = FusedLstmBackward
            .prepare::<C>([x.node(), w_in.node(), bias.node(), w_rec.node()])
            .compute_bound()
            .stateful();
        let (trace, out) = run_forward(
            x.into_primitive(),
            w_in.into_primitive(),
            bias.into_primitive(),
            w_rec.into_primitive(),
        );
        match prep {
            OpsKind::Tracked(prep) => prep.finish(Arc::new(trace), out),
            OpsKind::UnTracked(prep) => prep.finish(out),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cell loops give the same bits compiled for AVX-512 (where this CPU has it) and for the
    /// baseline: the same IEEE operations, lane by lane.
    #[test]
    fn the_avx512_cell_loops_match_the_baseline_bit_for_bit() {
        let (batch, h) = (3, 37);
        let wave = |n: usize, k: usize| -> Vec<f32> {
            (0..n)
                .map(|i| ((i * k % 97) as f32 / 97.0 - 0.5) * 6.0)
                .collect()
        };
        let (gates, c_prev, grad_h, dh_next) = (
            wave(batch * 4 * h, 13),
            wave(batch * h, 7),
            wave(batch * h, 5),
            wave(batch * h, 3),
        );
        let forward = |dispatch: bool| {
            let mut g = gates.clone();
            let [mut c, mut tc, mut hs] = [0, 1, 2].map(|_| vec![0.0f32; batch * h]);
            if dispatch {
                cell_forward(&mut g, &c_prev, &mut c, &mut tc, &mut hs, h);
            } else {
                cell_forward_rows(&mut g, &c_prev, &mut c, &mut tc, &mut hs, h);
            }
            let mut dg = vec![0.0f32; batch * 4 * h];
            let mut dc = wave(batch * h, 11);
            if dispatch {
                cell_backward(&g, &tc, &c_prev, &grad_h, &mut dg, &dh_next, &mut dc, h);
            } else {
                cell_backward_rows(&g, &tc, &c_prev, &grad_h, &mut dg, &dh_next, &mut dc, h);
            }
            [g, c, tc, hs, dg, dc].map(|v| v.iter().map(|x| x.to_bits()).collect::<Vec<u32>>())
        };
        assert_eq!(forward(true), forward(false));
    }

    #[test]
    fn the_fast_activations_match_libm() {
        for k in -2000..=2000 {
            let x = k as f32 * 0.01;
            let e = exp(x);
            assert!(
                (e - x.exp()).abs() <= 1e-6 * x.exp(),
                "exp({x}) = {e}, libm {}",
                x.exp()
            );
            assert!((tanh(x) - x.tanh()).abs() < 5e-7, "tanh({x})");
            let s = 1.0 / (1.0 + (-x).exp());
            assert!((sigmoid(x) - s).abs() < 5e-7, "sigmoid({x})");
        }
        assert!(sigmoid(-200.0) >= 0.0 && sigmoid(200.0) <= 1.0);
        assert!(tanh(-200.0) >= -1.0 && tanh(200.0) <= 1.0);
    }
}
