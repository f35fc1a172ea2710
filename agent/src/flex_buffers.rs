//! Flex tensors as plain `f32` buffers and back, for the fused kernels (LSTM, convolution).

use burn::backend::Flex;
use burn::backend::autodiff::NodeId;
use burn::backend::autodiff::grads::Gradients;
use burn::backend::ops::FloatTensorOps;
use burn::backend::tensor::{Device as BackendDevice, FloatTensor};
use burn::tensor::{Shape, TensorData};

/// The tensor's values (the kernels read f32 tensors only).
pub(crate) fn floats(t: FloatTensor<Flex>) -> Vec<f32> {
    t.into_data()
        .try_into_vec::<f32>()
        .expect("the fused kernels read f32 tensors")
}

/// A flex tensor of `shape` holding `values`.
pub(crate) fn tensor(
    values: Vec<f32>,
    shape: Shape,
    device: &BackendDevice<Flex>,
) -> FloatTensor<Flex> {
    Flex::float_from_data(TensorData::new(values, shape), device)
}

/// Registers a fused operation's gradients: `results[k]` (values and shape) for parent `k`, for
/// the parents that are tracked (`Some` id).
pub(crate) fn register_grads<const N: usize>(
    grads: &mut Gradients,
    parents: [Option<NodeId>; N],
    results: [(Vec<f32>, Shape); N],
    device: &BackendDevice<Flex>,
) {
    for (id, (values, shape)) in parents.into_iter().zip(results) {
        if let Some(id) = id {
            grads.register::<Flex>(id, tensor(values, shape, device));
        }
    }
}
