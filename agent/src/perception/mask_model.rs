//! The instance-mask model (the Mask R-CNN's role in MOCA and MCR-Agent): a small encoder-decoder
//! that labels every cell of a grid over the frame with one of the 119 mask classes; instances
//! are then the connected regions of one class ([`super::segments`]). Three stride-2 stages and
//! a stride-1 one, then two 2× upsamplings, each joined by the encoder's map of that size.

use burn::config::Config;
use burn::module::Module;
use burn::tensor::{Device, Tensor};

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
        let u2 = self.up[0].forward(Tensor::cat(vec![upsample2(e3), e2], 1));
        let u1 = self.up[1].forward(Tensor::cat(vec![upsample2(u2), e1], 1));
        self.head.forward(u1)
    }

    /// Side of the input in pixels.
    pub fn input_px(&self) -> usize {
        self.input_px
    }
}
