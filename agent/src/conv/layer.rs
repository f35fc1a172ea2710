//! A convolution layer (square kernel, "same" padding, optional ReLU) that runs as one fused
//! operation on flex and as burn's `conv2d` and `relu` on other backends.

use burn::config::Config;
use burn::module::{Module, Param};
use burn::tensor::activation::relu;
use burn::tensor::module::conv2d;
use burn::tensor::ops::ConvOptions;
use burn::tensor::{Device, Distribution, Tensor};

use super::extension::fused_conv2d;
use crate::lstm::supports_fused;

/// One convolution layer's sizes.
#[derive(Config, Debug)]
pub struct ConvLayerConfig {
    /// Input channels.
    pub in_channels: usize,
    /// Output channels.
    pub out_channels: usize,
    /// Kernel side in pixels; the padding is `kernel / 2`. Default: 3.
    #[config(default = 3)]
    pub kernel: usize,
    /// Stride in pixels. Default: 1.
    #[config(default = 1)]
    pub stride: usize,
    /// Whether a ReLU follows. Default: true.
    #[config(default = true)]
    pub relu: bool,
}

/// A convolution, its bias and an optional ReLU.
#[derive(Module, Debug)]
pub struct ConvLayer {
    weight: Param<Tensor<4>>,
    bias: Param<Tensor<1>>,
    stride: usize,
    padding: usize,
    relu: bool,
}

impl ConvLayerConfig {
    /// A fresh layer on `device`: He-normal weights (for the ReLU that follows), zero bias.
    pub fn init(&self, device: &Device) -> ConvLayer {
        let fan_in = self.in_channels * self.kernel * self.kernel;
        let std = (2.0 / fan_in as f64).sqrt();
        let shape = [
            self.out_channels,
            self.in_channels,
            self.kernel,
            self.kernel,
        ];
        ConvLayer {
            weight: Param::from_tensor(Tensor::random(
                shape,
                Distribution::Normal(0.0, std),
                device,
            )),
            bias: Param::from_tensor(Tensor::zeros([self.out_channels], device)),
            stride: self.stride,
            padding: self.kernel / 2,
            relu: self.relu,
        }
    }
}

impl ConvLayer {
    /// # Shapes
    ///
    /// - x: `[batch, in_channels, h, w]`
    /// - output: `[batch, out_channels, (h + 2·(k / 2) − k) / stride + 1, (same for w)]`
    pub fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        if supports_fused(&x.device()) {
            return fused_conv2d(
                x,
                self.weight.val(),
                self.bias.val(),
                self.stride,
                self.padding,
                self.relu,
            );
        }
        let options = ConvOptions::new([self.stride; 2], [self.padding; 2], [1, 1], 1);
        let y = conv2d(x, self.weight.val(), Some(self.bias.val()), options);
        if self.relu { relu(y) } else { y }
    }

    /// Output channels.
    pub fn out_channels(&self) -> usize {
        self.weight.dims()[0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::tensor::TensorData;

    /// On flex, the fused layer gives burn's own `conv2d` + `relu`, forward and backward.
    #[test]
    fn the_fused_layer_matches_burns_convolution_forward_and_backward() {
        let device = Device::flex().autodiff();
        device.seed(3);
        for (stride, kernel) in [(1, 3), (2, 3), (1, 1), (2, 5)] {
            let layer = ConvLayerConfig::new(3, 4)
                .with_stride(stride)
                .with_kernel(kernel)
                .init(&device);
            let x = Tensor::<4>::random([2, 3, 9, 8], Distribution::Normal(0.0, 1.0), &device)
                .require_grad();
            let fused = layer.forward(x.clone());
            let options = ConvOptions::new([stride; 2], [kernel / 2; 2], [1, 1], 1);
            let reference = relu(conv2d(
                x.clone(),
                layer.weight.val(),
                Some(layer.bias.val()),
                options,
            ));
            fused
                .to_data()
                .assert_approx_eq::<f32>(&reference.to_data(), Default::default());
            let g_fused = (fused * 1.5).sum().backward();
            let g_ref = (reference * 1.5).sum().backward();
            let grads = |g: &burn::tensor::Gradients| -> Vec<TensorData> {
                vec![
                    x.grad(g).unwrap().to_data(),
                    layer.weight.grad(g).unwrap().to_data(),
                    layer.bias.grad(g).unwrap().to_data(),
                ]
            };
            for (a, b) in grads(&g_fused).iter().zip(grads(&g_ref).iter()) {
                a.assert_approx_eq::<f32>(b, Default::default());
            }
        }
    }
}
