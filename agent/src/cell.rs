//! One LSTM cell step after its products, as a burn backend extension: the gates' activations and
//! the state update in one pass forward and one backward, where burn runs a dozen element-wise
//! operations each way, each with its own allocation. The decoders' recurrence
//! ([`crate::mcr::LstmCell`]) steps through it. The forward pass uses burn-flex's own sigmoid
//! and `tanh` in burn's order of operations, so inference gives burn's bits.
use burn::backend::TensorMetadata;
use burn::backend::autodiff::Autodiff;
use burn::backend::autodiff::checkpoint::base::Checkpointer;
use burn::backend::autodiff::checkpoint::strategy::CheckpointStrategy;
use burn::backend::autodiff::grads::Gradients;
use burn::backend::autodiff::ops::{Backward, Ops, OpsKind};
use burn::backend::tensor::FloatTensor;
use burn::backend::{Backend, Dispatch, Flex, backend_extension};
use burn::tensor::{Shape, Tensor};

use crate::flex_buffers::{floats, register_grads, tensor};

/// The cell's step from its gates' pre-activations.
#[backend_extension(Flex, Autodiff)]
pub trait FusedCellBackend: Backend {
    /// `c = σ(f) c_prev + σ(i) tanh(g)`, `h = σ(o) tanh(c)`, returned side by side.
    ///
    /// # Shapes
    ///
    /// - gates: `[batch, 4 * hidden]` (input, forget, cell, output)
    /// - c_prev: `[batch, hidden]`
    /// - output: `[batch, 2 * hidden]` (`h`, then `c`)
    fn fused_cell(gates: FloatTensor<Self>, c_prev: FloatTensor<Self>) -> FloatTensor<Self>;
}

/// Runs [`FusedCellBackend::fused_cell`] on burn tensors (flex devices only): `(h, c)`.
///
/// # Shapes
///
/// - gates: `[batch, 4 * hidden]`
/// - c_prev, outputs: `[batch, hidden]`
pub fn fused_cell(gates: Tensor<2>, c_prev: Tensor<2>) -> (Tensor<2>, Tensor<2>) {
    let [batch, hidden] = c_prev.dims();
    let out: Tensor<2> = Tensor::from_dispatch(<Dispatch as FusedCellBackend>::fused_cell(
        gates.into_dispatch(),
        c_prev.into_dispatch(),
    ));
    (
        out.clone().slice([0..batch, 0..hidden]),
        out.slice([0..batch, hidden..2 * hidden]),
    )
}

/// burn-flex's sigmoid, operation for operation.
fn sigmoid(x: f32) -> f32 {
    if x >= 0.0 {
        1.0 / (1.0 + (-x).exp())
    } else {
        let e = x.exp();
        e / (1.0 + e)
    }
}

/// What the backward pass reads: activated gates, `tanh(c)` and the previous cell state.
#[derive(Clone, Debug)]
struct Trace {
    batch: usize,
    hidden: usize,
    gates: Vec<f32>,
    cells_tanh: Vec<f32>,
    c_prev: Vec<f32>,
}

/// The forward pass: the trace and `[h | c]` per row.
fn forward(
    mut gates: Vec<f32>,
    c_prev: Vec<f32>,
    batch: usize,
    hidden: usize,
) -> (Trace, Vec<f32>) {
    let h = hidden;
    let mut out = vec![0.0f32; batch * 2 * h];
    let mut cells_tanh = vec![0.0f32; batch * h];
    let rows = gates
        .chunks_exact_mut(4 * h)
        .zip(c_prev.chunks_exact(h))
        .zip(out.chunks_exact_mut(2 * h))
        .zip(cells_tanh.chunks_exact_mut(h));
    for (((g, cp), o), tc) in rows {
        let (ifg, og) = g.split_at_mut(3 * h);
        ifg[..2 * h].iter_mut().for_each(|v| *v = sigmoid(*v));
        ifg[2 * h..].iter_mut().for_each(|v| *v = v.tanh());
        og.iter_mut().for_each(|v| *v = sigmoid(*v));
        let (hs, cs) = o.split_at_mut(h);
        for j in 0..h {
            let (i, f, cand, og) = (g[j], g[h + j], g[2 * h + j], g[3 * h + j]);
            cs[j] = f * cp[j] + i * cand;
            tc[j] = cs[j].tanh();
            hs[j] = og * tc[j];
        }
    }
    let trace = Trace {
        batch,
        hidden,
        gates,
        cells_tanh,
        c_prev,
    };
    (trace, out)
}

/// Gradients of the pre-activation gates and of the previous cell state from that of `[h | c]`.
fn backward(t: &Trace, grad: &[f32]) -> (Vec<f32>, Vec<f32>) {
    let h = t.hidden;
    let mut d_gates = vec![0.0f32; t.batch * 4 * h];
    let mut d_c_prev = vec![0.0f32; t.batch * h];
    let rows = t
        .gates
        .chunks_exact(4 * h)
        .zip(t.cells_tanh.chunks_exact(h))
        .zip(t.c_prev.chunks_exact(h))
        .zip(grad.chunks_exact(2 * h))
        .zip(d_gates.chunks_exact_mut(4 * h))
        .zip(d_c_prev.chunks_exact_mut(h));
    for (((((g, tc), cp), gr), dg), dcp) in rows {
        for j in 0..h {
            let (i, f, cand, o) = (g[j], g[h + j], g[2 * h + j], g[3 * h + j]);
            let (dh, dc_out) = (gr[j], gr[h + j]);
            let dc = dh * o * (1.0 - tc[j] * tc[j]) + dc_out;
            dg[j] = dc * cand * i * (1.0 - i);
            dg[h + j] = dc * cp[j] * f * (1.0 - f);
            dg[2 * h + j] = dc * i * (1.0 - cand * cand);
            dg[3 * h + j] = dh * tc[j] * o * (1.0 - o);
            dcp[j] = dc * f;
        }
    }
    (d_gates, d_c_prev)
}

/// Batch and hidden sizes of a step, checked.
fn dims(gates: &Shape, c_prev: &Shape) -> (usize, usize) {
    let [batch, four_h] = gates.dims::<2>();
    let [c_batch, hidden] = c_prev.dims::<2>();
    assert!(
        c_batch == batch && four_h == 4 * hidden,
        "fused_cell: gates {gates:?} and c_prev {c_prev:?} must be [batch, 4 * hidden] and [batch, hidden]"
    );
    (batch, hidden)
}

fn run(gates: FloatTensor<Flex>, c_prev: FloatTensor<Flex>) -> (Trace, FloatTensor<Flex>) {
    let device = gates.device();
    let (batch, hidden) = dims(&gates.shape(), &c_prev.shape());
    let (trace, out) = forward(floats(gates), floats(c_prev), batch, hidden);
    (trace, tensor(out, Shape::new([batch, 2 * hidden]), &device))
}

impl FusedCellBackend for Flex {
    fn fused_cell(gates: FloatTensor<Self>, c_prev: FloatTensor<Self>) -> FloatTensor<Self> {
        run(gates, c_prev).1
    }
}

impl<C: CheckpointStrategy> FusedCellBackend for Autodiff<Flex, C> {
    fn fused_cell(gates: FloatTensor<Self>, c_prev: FloatTensor<Self>) -> FloatTensor<Self> {
        #[derive(Debug)]
        struct FusedCellBackward;

        impl Backward<Flex, 2> for FusedCellBackward {
            type State = Trace;

            fn backward(
                self,
                ops: Ops<Self::State, 2>,
                grads: &mut Gradients,
                _: &mut Checkpointer,
            ) {
                let grad = grads.consume::<Flex>(&ops.node);
                let device = grad.device();
                let trace = ops.state;
                let (d_gates, d_c_prev) = backward(&trace, &floats(grad));
                let (b, h) = (trace.batch, trace.hidden);
                let results = [
                    (d_gates, Shape::new([b, 4 * h])),
                    (d_c_prev, Shape::new([b, h])),
                ];
                register_grads(
                    grads,
                    ops.parents.map(|p| p.map(|n| n.id)),
                    results,
                    &device,
                );
            }
        }

        let prep = FusedCellBackward
            .prepare::<C>([gates.node(), c_prev.node()])
            .compute_bound()
            .stateful();
        let (trace, out) = run(gates.into_primitive(), c_prev.into_primitive());
        match prep {
            OpsKind::Tracked(prep) => prep.finish(trace, out),
            OpsKind::UnTracked(prep) => prep.finish(out),
        }
    }
}
