//! Flex tensors as plain `f32` buffers and back, for the fused kernels (LSTM, convolution).

use burn::backend::Flex;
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
