//! The instance-mask model (the Mask R-CNN's role in MOCA and MCR-Agent): a small encoder-decoder
//! that labels every cell of a grid over the frame with one of the 119 mask classes; instances
//! are then the connected regions of one class ([`super::segments`]). Three stride-2 stages and
//! a stride-1 one, then two 2× upsamplings, each joined by the encoder's map of that size.

use burn::config::Config;
use burn::module::Module;
use burn::tensor::{Device, Tensor, TensorData};

use crate::conv::{ConvLayer, ConvLayerConfig};
use hearth_api::MASK_CLASS_NAMES;

/// The mask model's shape. The defaults are the measured choice (see the README's perception
/// section).
#[derive(Config, Debug)]
pub struct MaskModelConfig {
    /// Side of the square input in pixels; frames are area-resized to it. Default: 144.
    #[config(default = 144)]
    pub input_px: usize,
    /// Channels of the three stride-2 stages. Default: [16, 32, 64].
    #[config(default = "vec![16, 32, 64]")]
    pub channels: Vec<usize>,
    /// Channels of the two decoder stages. Default: [48, 32].
    #[config(default = "vec![48, 32]")]
    pub decoder: Vec<usize>,
}

/// See the module documentation.
#[derive(Module, Debug)]
pub struct MaskModel {
    down: Vec<ConvLayer>,
    middle: ConvLayer,
    up: Vec<ConvLayer>,
    head: ConvLayer,
    input_px: usize,
}

impl MaskModelConfig {
    /// Side of the output grid: half the input.
    pub fn output_px(&self) -> usize {
        self.input_px / 2
    }

    /// A fresh model on `device`.
    pub fn init(&self, device: &Device) -> MaskModel {
        assert!(
            self.channels.len() == 3 && self.decoder.len() == 2,
            "three encoder and two decoder stages"
        );
        let [c1, c2, c3] = [self.channels[0], self.channels[1], self.channels[2]];
        let [d1, d2] = [self.decoder[0], self.decoder[1]];
        let conv = |i, o| ConvLayerConfig::new(i, o);
        MaskModel {
            down: vec![
                conv(3, c1).with_stride(2).init(device),
                conv(c1, c2).with_stride(2).init(device),
                conv(c2, c3).with_stride(2).init(device),
            ],
            middle: conv(c3, c3).init(device),
            up: vec![
                conv(c3 + c2, d1).init(device),
                conv(d1 + c1, d2).init(device),
            ],
            head: conv(d2, MASK_CLASS_NAMES.len())
                .with_kernel(1)
                .with_relu(false)
                .init(device),
            input_px: self.input_px,
        }
    }
}

/// Nearest-neighbour 2× upsampling.
///
/// # Shapes
///
/// - x: `[batch, c, h, w]`
/// - output: `[batch, c, 2h, 2w]`
fn upsample2(x: Tensor<4>) -> Tensor<4> {
    let [b, c, h, w] = x.dims();
    x.reshape([b, c, h, 1, w, 1])
        .expand([b, c, h, 2, w, 2])
        .reshape([b, c, 2 * h, 2 * w])
}

/// `cat([upsample2(coarse), fine], 1)`: a decoder stage's input.
///
/// Without autodiff on flex (inference) it is one pass over plain buffers, where burn reads the
/// expanded view through a strided iterator and copies it again to concatenate (a quarter of
/// the 288-pixel model's frame); the values are the same copies either way. Training keeps
/// burn's operations, whose backward pass sums the upsampled gradient.
///
/// # Shapes
///
/// - coarse: `[batch, c1, h, w]`
/// - fine: `[batch, c2, 2h, 2w]`
/// - output: `[batch, c1 + c2, 2h, 2w]`
fn upsample_join(coarse: Tensor<4>, fine: Tensor<4>) -> Tensor<4> {
    let device = coarse.device();
    if device != Device::flex() {
        return Tensor::cat(vec![upsample2(coarse), fine], 1);
    }
    let ([b, c1, h, w], [_, c2, fh, fw]) = (coarse.dims(), fine.dims());
    assert!(
        fh == 2 * h && fw == 2 * w,
        "upsample_join: {fh}x{fw} is not twice {h}x{w}"
    );
    let (coarse, fine) = (values(coarse), values(fine));
    let plane = fh * fw;
    let mut out = Vec::with_capacity(b * (c1 + c2) * plane);
    for n in 0..b {
        for row in coarse[n * c1 * h * w..(n + 1) * c1 * h * w].chunks_exact(w) {
            let wide: Vec<f32> = row.iter().flat_map(|&v| [v, v]).collect();
            out.extend_from_slice(&wide);
            out.extend_from_slice(&wide);
        }
        out.extend_from_slice(&fine[n * c2 * plane..(n + 1) * c2 * plane]);
    }
    Tensor::from_data(TensorData::new(out, [b, c1 + c2, fh, fw]), &device)
}

fn values(t: Tensor<4>) -> Vec<f32> {
    t.into_data()
        .convert::<f32>()
        .try_into_vec::<f32>()
        .expect("f32 feature maps")
}

impl MaskModel {
    /// Class logits of every output cell.
    ///
    /// # Shapes
    ///
    /// - x: `[batch, 3, input_px, input_px]`, normalised ([`super::image::normalise`]);
    ///   `input_px` a multiple of 8
    /// - output: `[batch, 119, input_px / 2, input_px / 2]`
    pub fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        let e1 = self.down[0].forward(x);
        let e2 = self.down[1].forward(e1.clone());
        let e3 = self.middle.forward(self.down[2].forward(e2.clone()));
        let u2 = self.up[0].forward(upsample_join(e3, e2));
        let u1 = self.up[1].forward(upsample_join(u2, e1));
        self.head.forward(u1)
    }

    /// Side of the input in pixels.
    pub fn input_px(&self) -> usize {
        self.input_px
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::tensor::Distribution;

    #[test]
    fn the_inference_join_gives_the_values_of_burns_upsampling_and_concatenation() {
        let device = Device::flex();
        device.seed(5);
        let coarse = Tensor::<4>::random([2, 3, 4, 5], Distribution::Normal(0.0, 1.0), &device);
        let fine = Tensor::<4>::random([2, 2, 8, 10], Distribution::Normal(0.0, 1.0), &device);
        let burn = Tensor::cat(vec![upsample2(coarse.clone()), fine.clone()], 1);
        let joined = upsample_join(coarse, fine);
        assert_eq!(joined.dims(), [2, 5, 8, 10]);
        assert_eq!(values(joined), values(burn));
    }
}
