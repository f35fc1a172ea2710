//! Convolution layers with a fused kernel for flex: `im2col`, one `gemm` product per image,
//! bias and ReLU in one operation, forward and backward written out.

mod extension;
mod kernel;
mod layer;

pub use extension::{FusedConvBackend, fused_conv2d};
pub use kernel::with_threads;
pub use layer::{ConvLayer, ConvLayerConfig};
