//! A fused LSTM recurrence as a burn backend extension: every step of every direction in one
//! operation, forward and backward written out (backpropagation through time), with vectorisable
//! gate activations and the directions on their own threads. It serves the flex backend, with and
//! without autodiff; [`crate::encoder`] falls back to burn's per-step operations elsewhere.

use std::sync::Arc;

use burn::backend::TensorMetadata;
use burn::backend::autodiff::Autodiff;
use burn::backend::autodiff::checkpoint::base::Checkpointer;
use burn::backend::autodiff::checkpoint::strategy::CheckpointStrategy;
use burn::backend::autodiff::grads::Gradients;
use burn::backend::autodiff::ops::{Backward, Ops, OpsKind};
use burn::backend::ops::FloatTensorOps;
use burn::backend::tensor::{Device as BackendDevice, FloatTensor};
use burn::backend::{Backend, Dispatch, Flex, backend_extension};
use burn::tensor::{Device, Shape, Tensor, TensorData};

/// The recurrence `h_t, c_t = cell(gates_in_t + h_{t-1} · w_rec, c_{t-1})` over every direction.
#[backend_extension(Flex, Autodiff)]
pub trait FusedLstmBackend: Backend {
    /// Hidden states of every step. Direction `d` owns columns `d * 4 * hidden..` of `gates_in`
    /// (gates in the order input, forget, cell, output) and `d * hidden..` of the output; odd
    /// directions read time backwards.
    ///
    /// # Shapes
    ///
    /// - gates_in: `[batch, time, directions * 4 * hidden]`
    /// - w_rec: `[directions, hidden, 4 * hidden]`
    /// - output: `[batch, time, directions * hidden]`
    fn fused_lstm(gates_in: FloatTensor<Self>, w_rec: FloatTensor<Self>) -> FloatTensor<Self>;
}

/// Runs [`FusedLstmBackend::fused_lstm`] on burn tensors (flex devices only).
///
/// # Shapes
///
/// - gates_in: `[batch, time, directions * 4 * hidden]`
/// - w_rec: `[directions, hidden, 4 * hidden]`
/// - output: `[batch, time, directions * hidden]`
pub fn fused_lstm(gates_in: Tensor<3>, w_rec: Tensor<3>) -> Tensor<3> {
    Tensor::from_dispatch(<Dispatch as FusedLstmBackend>::fused_lstm(
        gates_in.into_dispatch(),
        w_rec.into_dispatch(),
    ))
}

/// Whether `device` runs [`fused_lstm`] (flex, with or without autodiff).
pub fn supports_fused(device: &Device) -> bool {
    *device == Device::flex() || *device == Device::flex().autodiff()
}

/// Sizes of one recurrence.
#[derive(Clone, Copy, Debug)]
struct Dims {
    directions: usize,
    time: usize,
    batch: usize,
    hidden: usize,
}

impl Dims {
    /// The time index direction `d` reads at its step `s`.
    fn time_of(&self, d: usize, s: usize) -> usize {
        if d % 2 == 1 { self.time - 1 - s } else { s }
    }

    /// Reorders `[batch, time, directions * width]` into `[directions, step, batch, width]`.
    fn step_major(&self, values: &[f32], width: usize) -> Vec<f32> {
        self.reorder(values, width, true)
    }

    /// The inverse of [`Dims::step_major`].
    fn time_major(&self, values: &[f32], width: usize) -> Vec<f32> {
        self.reorder(values, width, false)
    }

    /// Moves rows of `width` values between the time-major layout
    /// `[batch, time, directions * width]` and the step-major `[directions, step, batch, width]`.
    fn reorder(&self, values: &[f32], width: usize, to_steps: bool) -> Vec<f32> {
        let (d_n, t_n, b_n) = (self.directions, self.time, self.batch);
        let mut out = vec![0.0f32; values.len()];
        for d in 0..d_n {
            for s in 0..t_n {
                let t = self.time_of(d, s);
                for b in 0..b_n {
                    let time_major = (b * t_n + t) * d_n * width + d * width;
                    let step_major = ((d * t_n + s) * b_n + b) * width;
                    let (from, to) = if to_steps {
                        (time_major, step_major)
                    } else {
                        (step_major, time_major)
                    };
                    out[to..to + width].copy_from_slice(&values[from..from + width]);
                }
            }
        }
        out
    }

    fn of(gates_in: &Shape, w_rec: &Shape) -> Dims {
        let [batch, time, columns] = gates_in.dims::<3>();
        let [directions, hidden, four_h] = w_rec.dims::<3>();
        assert!(
            four_h == 4 * hidden && columns == directions * four_h,
            "fused_lstm: gates_in {gates_in:?} and w_rec {w_rec:?} must be [batch, time, directions * 4 * hidden] and [directions, hidden, 4 * hidden]"
        );
        Dims {
            directions,
            time,
            batch,
            hidden,
        }
    }
}

/// What the backward pass needs from the forward pass.
#[derive(Debug)]
struct Trace {
    dims: Dims,
    w_rec: Vec<f32>,
    /// Activated gates `i, f, g, o` of every step: `[directions, step, batch, 4 * hidden]`.
    gates: Vec<f32>,
    /// Cell states: `[directions, step, batch, hidden]`.
    cells: Vec<f32>,
    /// Hidden states: `[directions, step, batch, hidden]`.
    hiddens: Vec<f32>,
}

fn floats(t: FloatTensor<Flex>) -> Vec<f32> {
    t.into_data()
        .try_into_vec::<f32>()
        .expect("fused_lstm reads f32 tensors")
}

fn tensor(values: Vec<f32>, shape: Shape, device: &BackendDevice<Flex>) -> FloatTensor<Flex> {
    Flex::float_from_data(TensorData::new(values, shape), device)
}

/// The forward pass over every direction (one thread each); `gates_in` is
/// `[batch, time, directions * 4 * hidden]`.
fn forward(gates_in: Vec<f32>, w_rec: Vec<f32>, dims: Dims) -> Trace {
    let Dims {
        directions,
        time,
        batch,
        hidden,
    } = dims;
    let gate_len = time * batch * 4 * hidden;
    let state_len = time * batch * hidden;
    let mut gates = dims.step_major(&gates_in, 4 * hidden);
    drop(gates_in);
    let mut cells = vec![0.0f32; directions * state_len];
    let mut hiddens = vec![0.0f32; directions * state_len];
    std::thread::scope(|s| {
        let work = gates
            .chunks_mut(gate_len)
            .zip(cells.chunks_mut(state_len))
            .zip(hiddens.chunks_mut(state_len))
            .zip(w_rec.chunks(hidden * 4 * hidden));
        for (((g, c), h), w) in work {
            s.spawn(move || forward_direction(g, w, c, h, dims));
        }
    });
    Trace {
        dims,
        w_rec,
        gates,
        cells,
        hiddens,
    }
}

/// One direction: `gates` holds the input projections on entry and the activated gates on exit.
fn forward_direction(
    gates: &mut [f32],
    w: &[f32],
    cells: &mut [f32],
    hiddens: &mut [f32],
    dims: Dims,
) {
    let (batch, h) = (dims.batch, dims.hidden);
    let step_gates = batch * 4 * h;
    let step_state = batch * h;
    for t in 0..dims.time {
        let (before, now) = hiddens.split_at_mut(t * step_state);
        let g = &mut gates[t * step_gates..(t + 1) * step_gates];
        if t > 0 {
            let h_prev = &before[(t - 1) * step_state..];
            // g += h_prev · w: [batch, h] x [h, 4h].
            matmul(
                g,
                h_prev,
                (h as isize, 1),
                w,
                (4 * h as isize, 1),
                batch,
                4 * h,
                h,
                true,
            );
        }
        let (cells_before, cells_now) = cells.split_at_mut(t * step_state);
        let c_prev = (t > 0).then(|| &cells_before[(t - 1) * step_state..]);
        let c_now = &mut cells_now[..step_state];
        let h_now = &mut now[..step_state];
        for r in 0..batch {
            let row = &mut g[r * 4 * h..(r + 1) * 4 * h];
            let (i_f, rest) = row.split_at_mut(2 * h);
            let (cand, o) = rest.split_at_mut(h);
            i_f.iter_mut().for_each(|v| *v = sigmoid(*v));
            cand.iter_mut().for_each(|v| *v = tanh(*v));
            o.iter_mut().for_each(|v| *v = sigmoid(*v));
            let (i, f) = i_f.split_at(h);
            let c = &mut c_now[r * h..(r + 1) * h];
            let hr = &mut h_now[r * h..(r + 1) * h];
            match c_prev {
                Some(cp) => {
                    let cp = &cp[r * h..(r + 1) * h];
                    for j in 0..h {
                        c[j] = f[j] * cp[j] + i[j] * cand[j];
                    }
                }
                None => {
                    for j in 0..h {
                        c[j] = i[j] * cand[j];
                    }
                }
            }
            for j in 0..h {
                hr[j] = o[j] * tanh(c[j]);
            }
        }
    }
}

/// Gradients of the input projections (`[batch, time, directions * 4 * hidden]`) and the
/// recurrent weights from those of the outputs (`[batch, time, directions * hidden]`).
fn backward(trace: &Trace, grad_out: Vec<f32>) -> (Vec<f32>, Vec<f32>) {
    let grad_hiddens = trace.dims.step_major(&grad_out, trace.dims.hidden);
    drop(grad_out);
    let Dims {
        directions,
        time,
        batch,
        hidden,
    } = trace.dims;
    let gate_len = time * batch * 4 * hidden;
    let state_len = time * batch * hidden;
    let w_len = hidden * 4 * hidden;
    let mut grad_gates = vec![0.0f32; directions * gate_len];
    let mut grad_w = vec![0.0f32; directions * w_len];
    std::thread::scope(|s| {
        for (d, (gg, gw)) in grad_gates
            .chunks_mut(gate_len)
            .zip(grad_w.chunks_mut(w_len))
            .enumerate()
        {
            let dims = trace.dims;
            let inputs = (
                &trace.gates[d * gate_len..(d + 1) * gate_len],
                &trace.cells[d * state_len..(d + 1) * state_len],
                &trace.hiddens[d * state_len..(d + 1) * state_len],
                &trace.w_rec[d * w_len..(d + 1) * w_len],
                &grad_hiddens[d * state_len..(d + 1) * state_len],
            );
            s.spawn(move || backward_direction(inputs, gg, gw, dims));
        }
    });
    (trace.dims.time_major(&grad_gates, 4 * hidden), grad_w)
}

type DirectionTrace<'a> = (&'a [f32], &'a [f32], &'a [f32], &'a [f32], &'a [f32]);

/// Backpropagation through time for one direction.
fn backward_direction(
    (gates, cells, hiddens, w, grad_h): DirectionTrace<'_>,
    grad_gates: &mut [f32],
    grad_w: &mut [f32],
    dims: Dims,
) {
    let (batch, h) = (dims.batch, dims.hidden);
    let step_gates = batch * 4 * h;
    let step_state = batch * h;
    // wᵀ, row-major [4h, h], once: every step's product then reads it contiguously.
    let mut w_t = vec![0.0f32; 4 * h * h];
    for (j, row) in w.chunks(4 * h).enumerate() {
        for (k, &v) in row.iter().enumerate() {
            w_t[k * h + j] = v;
        }
    }
    let mut dh_next = vec![0.0f32; step_state];
    let mut dc_next = vec![0.0f32; step_state];
    for t in (0..dims.time).rev() {
        let a = &gates[t * step_gates..(t + 1) * step_gates];
        let c = &cells[t * step_state..(t + 1) * step_state];
        let gh = &grad_h[t * step_state..(t + 1) * step_state];
        let dg = &mut grad_gates[t * step_gates..(t + 1) * step_gates];
        for r in 0..batch {
            let ar = &a[r * 4 * h..(r + 1) * 4 * h];
            let (i, rest) = ar.split_at(h);
            let (f, rest) = rest.split_at(h);
            let (cand, o) = rest.split_at(h);
            let dgr = &mut dg[r * 4 * h..(r + 1) * 4 * h];
            let (di, rest) = dgr.split_at_mut(h);
            let (df, rest) = rest.split_at_mut(h);
            let (dcand, d_o) = rest.split_at_mut(h);
            let rs = r * h..(r + 1) * h;
            let (cr, ghr) = (&c[rs.clone()], &gh[rs.clone()]);
            let (dhn, dcn) = (&dh_next[rs.clone()], &mut dc_next[rs.clone()]);
            let c_prev = (t > 0)
                .then(|| &cells[(t - 1) * step_state + r * h..(t - 1) * step_state + (r + 1) * h]);
            for j in 0..h {
                let dh = ghr[j] + dhn[j];
                let tc = tanh(cr[j]);
                let dc = dh * o[j] * (1.0 - tc * tc) + dcn[j];
                d_o[j] = dh * tc * o[j] * (1.0 - o[j]);
                di[j] = dc * cand[j] * i[j] * (1.0 - i[j]);
                dcand[j] = dc * i[j] * (1.0 - cand[j] * cand[j]);
                dcn[j] = dc * f[j];
                df[j] = 0.0;
                if let Some(cp) = c_prev {
                    df[j] = dc * cp[j] * f[j] * (1.0 - f[j]);
                }
            }
        }
        if t > 0 {
            // dh_{t-1} = dG_t · wᵀ: [batch, 4h] x [4h, h].
            matmul(
                &mut dh_next,
                dg,
                (4 * h as isize, 1),
                &w_t,
                (h as isize, 1),
                batch,
                h,
                4 * h,
                false,
            );
        }
    }
    // dW = Σ_t h_{t-1}ᵀ · dG_t, one product over steps 1.. (h_{-1} is zero).
    if dims.time > 1 {
        let rows = (dims.time - 1) * batch;
        matmul(
            grad_w,
            &hiddens[..rows * h],
            (1, h as isize),
            &grad_gates[step_gates..],
            (4 * h as isize, 1),
            h,
            4 * h,
            rows,
            false,
        );
    }
}

/// `dst (+)= lhs · rhs` for row-major `dst` `[m, n]`; `lhs` `[m, k]` and `rhs` `[k, n]` given with
/// their (row, column) strides. `accumulate` adds to `dst`, otherwise overwrites it.
#[allow(clippy::too_many_arguments)]
fn matmul(
    dst: &mut [f32],
    lhs: &[f32],
    (lhs_rs, lhs_cs): (isize, isize),
    rhs: &[f32],
    (rhs_rs, rhs_cs): (isize, isize),
    m: usize,
    n: usize,
    k: usize,
    accumulate: bool,
) {
    let reach = |rs: isize, cs: isize, rows: usize, cols: usize| {
        (rows.max(1) - 1) * rs as usize + (cols.max(1) - 1) * cs as usize + 1
    };
    assert!(dst.len() >= m * n, "matmul: dst too short");
    assert!(
        lhs.len() >= reach(lhs_rs, lhs_cs, m, k),
        "matmul: lhs too short"
    );
    assert!(
        rhs.len() >= reach(rhs_rs, rhs_cs, k, n),
        "matmul: rhs too short"
    );
    // SAFETY: the assertions above keep every index gemm reads or writes inside the slices, and
    // `dst` does not alias `lhs` or `rhs` (it is borrowed mutably).
    unsafe {
        gemm::gemm(
            m,
            n,
            k,
            dst.as_mut_ptr(),
            1,
            n as isize,
            accumulate,
            lhs.as_ptr(),
            lhs_cs,
            lhs_rs,
            rhs.as_ptr(),
            rhs_cs,
            rhs_rs,
            1.0,
            1.0,
            false,
            false,
            false,
            gemm::Parallelism::None,
        );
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
    let n = (x * std::f32::consts::LOG2_E + shifter) - shifter;
    let r = x - n * 0.693_145_75 - n * 1.428_606_8e-6;
    let p = 1.0
        + r * (1.0
            + r * (0.5
                + r * (0.166_666_67
                    + r * (0.041_666_668 + r * (0.008_333_334 + r * 0.001_388_889)))));
    let scale = f32::from_bits(((n as i32 + 127) as u32) << 23);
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
    gates_in: FloatTensor<Flex>,
    w_rec: FloatTensor<Flex>,
) -> (Trace, FloatTensor<Flex>) {
    let device = gates_in.device();
    let dims = Dims::of(&gates_in.shape(), &w_rec.shape());
    let trace = forward(floats(gates_in), floats(w_rec), dims);
    let shape = Shape::new([dims.batch, dims.time, dims.directions * dims.hidden]);
    let out = tensor(dims.time_major(&trace.hiddens, dims.hidden), shape, &device);
    (trace, out)
}

impl FusedLstmBackend for Flex {
    fn fused_lstm(gates_in: FloatTensor<Self>, w_rec: FloatTensor<Self>) -> FloatTensor<Self> {
        run_forward(gates_in, w_rec).1
    }
}

impl<C: CheckpointStrategy> FusedLstmBackend for Autodiff<Flex, C> {
    fn fused_lstm(gates_in: FloatTensor<Self>, w_rec: FloatTensor<Self>) -> FloatTensor<Self> {
        #[derive(Debug)]
        struct FusedLstmBackward;

        impl Backward<Flex, 2> for FusedLstmBackward {
            type State = Arc<Trace>;

            fn backward(
                self,
                ops: Ops<Self::State, 2>,
                grads: &mut Gradients,
                _: &mut Checkpointer,
            ) {
                let [node_gates, node_w] = ops.parents;
                let grad = grads.consume::<Flex>(&ops.node);
                let device = grad.device();
                let trace = ops.state;
                let (grad_gates, grad_w) = backward(&trace, floats(grad));
                let Dims {
                    directions,
                    time,
                    batch,
                    hidden,
                } = trace.dims;
                if let Some(node) = node_gates {
                    let shape = Shape::new([batch, time, directions * 4 * hidden]);
                    grads.register::<Flex>(node.id, tensor(grad_gates, shape, &device));
                }
                if let Some(node) = node_w {
                    let shape = Shape::new([directions, hidden, 4 * hidden]);
                    grads.register::<Flex>(node.id, tensor(grad_w, shape, &device));
                }
            }
        }

        let prep = FusedLstmBackward
            .prepare::<C>([gates_in.node(), w_rec.node()])
            .compute_bound()
            .stateful();
        let (trace, out) = run_forward(gates_in.into_primitive(), w_rec.into_primitive());
        match prep {
            OpsKind::Tracked(prep) => prep.finish(Arc::new(trace), out),
            OpsKind::UnTracked(prep) => prep.finish(out),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
