//! A fully connected layer as a burn backend extension, for the decoders' per-step products:
//! `x · w + bias` forward, `dy · wᵀ`, `xᵀ · dy` and the column sums of `dy` backward, through
//! `gemm` on the tensors' own buffers. burn-flex's matmul allocates every output twice (a byte
//! buffer, then an aligned copy of it) and packs a transposed left operand slowly; the master
//! policy's training step spent a third of its time there. It serves the flex backend, with and
//! without autodiff; [`linear`] falls back to burn's operations elsewhere.
use burn::backend::TensorMetadata;
use burn::backend::autodiff::Autodiff;
use burn::backend::autodiff::checkpoint::base::Checkpointer;
use burn::backend::autodiff::checkpoint::strategy::CheckpointStrategy;
use burn::backend::autodiff::grads::Gradients;
use burn::backend::autodiff::ops::{Backward, Ops, OpsKind};
use burn::backend::tensor::FloatTensor;
use burn::backend::{Backend, Dispatch, Flex, backend_extension};
use burn::nn::Linear;
use burn::tensor::{Shape, Tensor};

use crate::flex_buffers::{register_grads, tensor};
use crate::lstm::supports_fused;
use crate::matmul::{matmul, transpose};

/// `x · w + bias`, one row of output per row of input.
#[backend_extension(Flex, Autodiff)]
pub trait FusedLinearBackend: Backend {
    /// # Shapes
    ///
    /// - x: `[rows, input]`
    /// - w: `[input, output]` (burn's `Linear` layout)
    /// - bias: `[output]`
    /// - output: `[rows, output]`
    fn fused_linear(
        x: FloatTensor<Self>,
        w: FloatTensor<Self>,
        bias: FloatTensor<Self>,
    ) -> FloatTensor<Self>;
}

/// `layer` applied to `x`: the fused product on flex devices, burn's `Linear` elsewhere.
///
/// # Shapes
///
/// - x: `[rows, input]`
/// - output: `[rows, output]`
pub fn linear(layer: &Linear, x: Tensor<2>) -> Tensor<2> {
    if !supports_fused(&x.device()) {
        return layer.forward(x);
    }
    let w = layer.weight.val();
    let bias = match &layer.bias {
        Some(b) => b.val(),
        None => Tensor::zeros([w.dims()[1]], &x.device()),
    };
    Tensor::from_dispatch(<Dispatch as FusedLinearBackend>::fused_linear(
        x.into_dispatch(),
        w.into_dispatch(),
        bias.into_dispatch(),
    ))
}

/// A flex tensor's values in row-major order, borrowed where its buffer already is.
fn values(t: &FloatTensor<Flex>) -> std::borrow::Cow<'_, [f32]> {
    match t.as_slice::<f32>() {
        Some(s) => std::borrow::Cow::Borrowed(s),
        None => std::borrow::Cow::Owned(
            t.to_contiguous()
                .as_slice::<f32>()
                .expect("the fused linear layer reads f32 tensors")
                .to_vec(),
        ),
    }
}

/// Rows, input and output widths of a product.
#[derive(Clone, Copy, Debug)]
struct Dims {
    rows: usize,
    input: usize,
    output: usize,
}

impl Dims {
    fn of(x: &Shape, w: &Shape, bias: &Shape) -> Dims {
        let [rows, input] = x.dims::<2>();
        let [w_input, output] = w.dims::<2>();
        assert!(
            w_input == input && bias.dims::<1>() == [output],
            "fused_linear: x {x:?}, w {w:?} and bias {bias:?} must be [rows, input], [input, output] and [output]"
        );
        Dims {
            rows,
            input,
            output,
        }
    }
}

/// `x · w + bias` on flex tensors: the product, then the bias added to every row, the same
/// operations in the same order as burn's `Linear` (so inference gives the same bits).
fn forward(
    x: &FloatTensor<Flex>,
    w: &FloatTensor<Flex>,
    bias: &FloatTensor<Flex>,
) -> FloatTensor<Flex> {
    let d = Dims::of(&x.shape(), &w.shape(), &bias.shape());
    let mut out = vec![0.0f32; d.rows * d.output];
    let (input, output) = (d.input as isize, d.output as isize);
    matmul(
        &mut out,
        &values(x),
        (input, 1),
        &values(w),
        (output, 1),
        d.rows,
        d.output,
        d.input,
        false,
    );
    let b = values(bias);
    for row in out.chunks_exact_mut(d.output) {
        row.iter_mut().zip(b.iter()).for_each(|(y, b)| *y += b);
    }
    tensor(out, Shape::new([d.rows, d.output]), &x.device())
}

/// The gradients of x, w and bias for the output's gradient `dy`. Each product is laid out the
/// way `gemm` packs fastest (timed at the master policy's cell, 16 × 1119 · 1119 × 1024):
/// `dxᵀ = w · dyᵀ` then one small transpose (3.6× faster than `dy · wᵀ` through `w`'s strides),
/// and `dw = xᵀ · dy` reading `x` column-major as it lies. `dx` is left empty unless `need_x`
/// (an untracked input, such as a zero initial state, needs no gradient).
fn backward(x: &[f32], w: &[f32], dy: &[f32], d: Dims, need_x: bool) -> [Vec<f32>; 3] {
    let grad_x = || {
        let mut dx_t = vec![0.0f32; d.input * d.rows];
        matmul(
            &mut dx_t,
            w,
            (d.output as isize, 1),
            dy,
            (1, d.output as isize),
            d.input,
            d.rows,
            d.output,
            false,
        );
        transpose(&dx_t, d.input, d.rows)
    };
    let grad_w = || {
        let mut dw = vec![0.0f32; d.input * d.output];
        matmul(
            &mut dw,
            x,
            (1, d.input as isize),
            dy,
            (d.output as isize, 1),
            d.input,
            d.output,
            d.rows,
            false,
        );
        dw
    };
    let dx = if need_x { grad_x() } else { Vec::new() };
    let dw = grad_w();
    let mut db = vec![0.0f32; d.output];
    for row in dy.chunks_exact(d.output) {
        for (s, v) in db.iter_mut().zip(row) {
            *s += v;
        }
    }
    [dx, dw, db]
}

impl FusedLinearBackend for Flex {
    fn fused_linear(
        x: FloatTensor<Self>,
        w: FloatTensor<Self>,
        bias: FloatTensor<Self>,
    ) -> FloatTensor<Self> {
        forward(&x, &w, &bias)
    }
}

impl<C: CheckpointStrategy> FusedLinearBackend for Autodiff<Flex, C> {
    fn fused_linear(
        x: FloatTensor<Self>,
        w: FloatTensor<Self>,
        bias: FloatTensor<Self>,
    ) -> FloatTensor<Self> {
        #[derive(Debug)]
        struct FusedLinearBackward;

        impl Backward<Flex, 3> for FusedLinearBackward {
            type State = (FloatTensor<Flex>, FloatTensor<Flex>);

            fn backward(
                self,
                ops: Ops<Self::State, 3>,
                grads: &mut Gradients,
                _: &mut Checkpointer,
            ) {
                let grad = grads.consume::<Flex>(&ops.node);
                let device = grad.device();
                let (x, w) = ops.state;
                let (xs, ws) = (x.shape(), w.shape());
                let d = Dims::of(&xs, &ws, &Shape::new([ws.dims::<2>()[1]]));
                let parents = ops.parents.map(|p| p.map(|n| n.id));
                let [dx, dw, db] = backward(
                    &values(&x),
                    &values(&w),
                    &values(&grad),
                    d,
                    parents[0].is_some(),
                );
                let results = [(dx, xs), (dw, ws), (db, Shape::new([d.output]))];
                register_grads(grads, parents, results, &device);
            }
        }

        let prep = FusedLinearBackward
            .prepare::<C>([x.node(), w.node(), bias.node()])
            .compute_bound()
            .stateful();
        let (x, w, bias) = (
            x.into_primitive(),
            w.into_primitive(),
            bias.into_primitive(),
        );
        let out = forward(&x, &w, &bias);
        match prep {
            OpsKind::Tracked(prep) => prep.finish((x, w), out),
            OpsKind::UnTracked(prep) => prep.finish(out),
        }
    }
}

#[cfg(test)]
mod tests {
    use burn::nn::LinearConfig;
    use burn::tensor::{Device, Distribution};

    use super::*;

    fn close(a: Tensor<2>, b: Tensor<2>) -> f32 {
        (a - b).abs().max().into_scalar::<f32>()
    }

    #[test]
    fn the_fused_layer_gives_burns_bits_at_inference() {
        let device = Device::flex();
        device.seed(5);
        // The master policy's cell: 16 rows, 1119 inputs, 1024 gates.
        let layer = LinearConfig::new(1119, 1024).init(&device);
        let x = Tensor::<2>::random([16, 1119], Distribution::Normal(0.0, 1.0), &device);
        let a = layer
            .forward(x.clone())
            .into_data()
            .try_to_vec::<f32>()
            .unwrap();
        let b = linear(&layer, x).into_data().try_to_vec::<f32>().unwrap();
        assert!(a.iter().zip(&b).all(|(a, b)| a.to_bits() == b.to_bits()));
    }

    #[test]
    fn the_fused_layer_matches_burns_linear_forward_and_backward() {
        let device = Device::flex().autodiff();
        device.seed(3);
        for bias in [true, false] {
            let layer = LinearConfig::new(37, 21).with_bias(bias).init(&device);
            let x = Tensor::<2>::random([5, 37], Distribution::Normal(0.0, 1.0), &device)
                .require_grad();
            let target = Tensor::<2>::random([5, 21], Distribution::Normal(0.0, 1.0), &device);
            let burn_out = layer.forward(x.clone());
            let fused_out = linear(&layer, x.clone());
            assert!(close(burn_out.clone(), fused_out.clone()) < 1e-5);
            let burn_grads = (burn_out * target.clone()).sum().backward();
            let fused_grads = (fused_out * target).sum().backward();
            let pair = |t: Tensor<2>| (t.grad(&burn_grads).unwrap(), t.grad(&fused_grads).unwrap());
            let (a, b) = pair(x.clone());
            assert!(close(a, b) < 1e-5);
            let (a, b) = pair(layer.weight.val());
            assert!(close(a, b) < 1e-5);
            if let Some(bias) = &layer.bias {
                let (a, b) = (
                    bias.val().grad(&burn_grads).unwrap(),
                    bias.val().grad(&fused_grads).unwrap(),
                );
                assert!((a - b).abs().max().into_scalar::<f32>() < 1e-5);
            }
        }
        let layer = LinearConfig::new(4, 3).init(&Device::flex());
        let x = Tensor::<2>::random([2, 4], Distribution::Default, &Device::flex());
        assert!(close(layer.forward(x.clone()), linear(&layer, x)) < 1e-6);
    }
}
