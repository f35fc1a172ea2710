//! The fused convolution as a burn backend extension: convolution, bias and ReLU in one
//! operation on flex, forward and backward written out ([`super::kernel`]).

use std::sync::Arc;

use burn::backend::TensorMetadata;
use burn::backend::autodiff::Autodiff;
use burn::backend::autodiff::checkpoint::base::Checkpointer;
use burn::backend::autodiff::checkpoint::strategy::CheckpointStrategy;
use burn::backend::autodiff::grads::Gradients;
use burn::backend::autodiff::ops::{Backward, Ops, OpsKind};
use burn::backend::tensor::FloatTensor;
use burn::backend::{Backend, Dispatch, Flex, backend_extension};
use burn::tensor::{Shape, Tensor};

use super::kernel::{self, ConvDims};
use crate::flex_buffers::{floats, tensor};

/// A 2-D convolution with a square kernel, its bias and an optional ReLU, in one operation.
#[backend_extension(Flex, Autodiff)]
pub trait FusedConvBackend: Backend {
    /// `relu?(conv2d(x, weight, stride, padding) + bias)`.
    ///
    /// # Shapes
    ///
    /// - x: `[batch, c_in, h, w]`
    /// - weight: `[c_out, c_in, k, k]`
    /// - bias: `[c_out]`
    /// - output: `[batch, c_out, (h + 2·padding − k) / stride + 1, (w + 2·padding − k) / stride + 1]`
    fn fused_conv2d(
        x: FloatTensor<Self>,
        weight: FloatTensor<Self>,
        bias: FloatTensor<Self>,
        stride: usize,
        padding: usize,
        relu: bool,
    ) -> FloatTensor<Self>;
}

/// Runs [`FusedConvBackend::fused_conv2d`] on burn tensors (flex devices only; see
/// [`crate::lstm::supports_fused`]).
///
/// # Shapes
///
/// - x: `[batch, c_in, h, w]`
/// - weight: `[c_out, c_in, k, k]`
/// - bias: `[c_out]`
/// - output: `[batch, c_out, oh, ow]`
pub fn fused_conv2d(
    x: Tensor<4>,
    weight: Tensor<4>,
    bias: Tensor<1>,
    stride: usize,
    padding: usize,
    relu: bool,
) -> Tensor<4> {
    Tensor::from_dispatch(<Dispatch as FusedConvBackend>::fused_conv2d(
        x.into_dispatch(),
        weight.into_dispatch(),
        bias.into_dispatch(),
        stride,
        padding,
        relu,
    ))
}

fn dims_of(x: &Shape, weight: &Shape, bias: &Shape, stride: usize, padding: usize) -> ConvDims {
    let [batch, c_in, h, w] = x.dims::<4>();
    let [c_out, w_in, k, k2] = weight.dims::<4>();
    assert!(
        w_in == c_in && k == k2 && bias.dims::<1>() == [c_out] && stride > 0,
        "fused_conv2d: x {x:?}, weight {weight:?} and bias {bias:?} must be [batch, c_in, h, w], [c_out, c_in, k, k] and [c_out], stride > 0"
    );
    assert!(
        h + 2 * padding >= k && w + 2 * padding >= k,
        "fused_conv2d: a {h}x{w} input with padding {padding} is smaller than the {k}x{k} kernel"
    );
    ConvDims {
        batch,
        c_in,
        h,
        w,
        c_out,
        kernel: k,
        stride,
        padding,
    }
}

/// What the backward pass keeps.
#[derive(Debug)]
struct Trace {
    dims: ConvDims,
    relu: bool,
    x: Vec<f32>,
    weight: Vec<f32>,
    y: Vec<f32>,
}

/// The forward pass on flex tensors: the output tensor, and the trace the backward pass needs
/// when `traced` (otherwise the output is not copied for it).
fn run_forward(
    x: FloatTensor<Flex>,
    weight: FloatTensor<Flex>,
    bias: FloatTensor<Flex>,
    stride: usize,
    padding: usize,
    relu: bool,
    traced: bool,
) -> (Option<Trace>, FloatTensor<Flex>) {
    let device = x.device();
    let dims = dims_of(&x.shape(), &weight.shape(), &bias.shape(), stride, padding);
    let (x, weight, bias) = (floats(x), floats(weight), floats(bias));
    let y = kernel::forward(&x, &weight, &bias, &dims, relu);
    let shape = Shape::new([dims.batch, dims.c_out, dims.oh(), dims.ow()]);
    if !traced {
        return (None, tensor(y, shape, &device));
    }
    let out = tensor(y.clone(), shape, &device);
    let trace = Trace {
        dims,
        relu,
        x,
        weight,
        y,
    };
    (Some(trace), out)
}

impl FusedConvBackend for Flex {
    fn fused_conv2d(
        x: FloatTensor<Self>,
        weight: FloatTensor<Self>,
        bias: FloatTensor<Self>,
        stride: usize,
        padding: usize,
        relu: bool,
    ) -> FloatTensor<Self> {
        run_forward(x, weight, bias, stride, padding, relu, false).1
    }
}

impl<C: CheckpointStrategy> FusedConvBackend for Autodiff<Flex, C> {
    fn fused_conv2d(
        x: FloatTensor<Self>,
        weight: FloatTensor<Self>,
        bias: FloatTensor<Self>,
        stride: usize,
        padding: usize,
        relu: bool,
    ) -> FloatTensor<Self> {
        #[derive(Debug)]
        struct FusedConvBackward;

        impl Backward<Flex, 3> for FusedConvBackward {
            type State = Arc<Trace>;

            fn backward(
                self,
                ops: Ops<Self::State, 3>,
                grads: &mut Gradients,
                _: &mut Checkpointer,
            ) {
                let grad = grads.consume::<Flex>(&ops.node);
                let device = grad.device();
                let t = ops.state;
                let d = t.dims;
                let [x_node, w_node, b_node] = ops.parents;
                let g = kernel::backward(
                    &t.x,
                    &t.weight,
                    &t.y,
                    &floats(grad),
                    &d,
                    t.relu,
                    x_node.is_some(),
                );
                if let (Some(node), Some(gx)) = (x_node, g.x) {
                    let shape = Shape::new([d.batch, d.c_in, d.h, d.w]);
                    grads.register::<Flex>(node.id, tensor(gx, shape, &device));
                }
                if let Some(node) = w_node {
                    let shape = Shape::new([d.c_out, d.c_in, d.kernel, d.kernel]);
                    grads.register::<Flex>(node.id, tensor(g.w, shape, &device));
                }
                if let Some(node) = b_node {
                    grads.register::<Flex>(node.id, tensor(g.bias, Shape::new([d.c_out]), &device));
                }
            }
        }

        let prep = FusedConvBackward
            .prepare::<C>([x.node(), weight.node(), bias.node()])
            .compute_bound()
            .stateful();
        let (x, weight, bias) = (
            x.into_primitive(),
            weight.into_primitive(),
            bias.into_primitive(),
        );
        match prep {
            OpsKind::Tracked(prep) => {
                let (trace, out) = run_forward(x, weight, bias, stride, padding, relu, true);
                prep.finish(Arc::new(trace.expect("a traced forward pass")), out)
            }
            OpsKind::UnTracked(prep) => {
                prep.finish(run_forward(x, weight, bias, stride, padding, relu, false).1)
            }
        }
    }
}
