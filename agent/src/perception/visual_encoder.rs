//! The visual encoder: a frame → a `C × 7 × 7` feature map, the input MCR-Agent's dynamic
//! filters attend over (ResNet-18's 512 × 7 × 7 in the paper). Stride-2 convolutions, each
//! followed by a stride-1 one at the same width except the last stage; trained once with the
//! simulator's labels ([`EncoderHeads`]) and then frozen.

use burn::config::Config;
use burn::module::Module;
use burn::tensor::Device;
use burn::tensor::Tensor;
use burn::tensor::activation::sigmoid;

use crate::conv::{ConvLayer, ConvLayerConfig};
use hearth_api::MASK_CLASS_NAMES;

/// The encoder's shape. The defaults are the measured choice (see the README's perception
/// section).
#[derive(Config, Debug)]
pub struct VisualEncoderConfig {
    /// Side of the square input in pixels; frames are area-resized to it. Default: 112.
    #[config(default = 112)]
    pub input_px: usize,
    /// Channels of each stride-2 stage; four stages take 112 px to 7 cells. Default:
    /// [16, 32, 64, 64].
    #[config(default = "vec![16, 32, 64, 64]")]
    pub channels: Vec<usize>,
    /// Whether each stage but the last adds a stride-1 convolution. Default: false.
    #[config(default = false)]
    pub deep: bool,
}

/// See the module documentation.
#[derive(Module, Debug)]
pub struct VisualEncoder {
    layers: Vec<ConvLayer>,
    input_px: usize,
}

impl VisualEncoderConfig {
    /// Cells per side of the feature map.
    pub fn cells(&self) -> usize {
        self.input_px >> self.channels.len()
    }

    /// Channels of the feature map.
    pub fn feature_channels(&self) -> usize {
        *self.channels.last().expect("at least one stage")
    }

    /// A fresh encoder on `device`.
    pub fn init(&self, device: &Device) -> VisualEncoder {
        let mut layers = Vec::new();
        let mut c_in = 3;
        for (k, &c) in self.channels.iter().enumerate() {
            layers.push(ConvLayerConfig::new(c_in, c).with_stride(2).init(device));
            if self.deep && k + 1 < self.channels.len() {
                layers.push(ConvLayerConfig::new(c, c).init(device));
            }
            c_in = c;
        }
        VisualEncoder {
            layers,
            input_px: self.input_px,
        }
    }
}

impl VisualEncoder {
    /// # Shapes
    ///
    /// - x: `[batch, 3, input_px, input_px]`, normalised ([`super::image::normalise`])
    /// - output: `[batch, channels, cells, cells]`
    pub fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        self.layers.iter().fold(x, |x, layer| layer.forward(x))
    }

    /// Side of the input in pixels.
    pub fn input_px(&self) -> usize {
        self.input_px
    }
}

/// The training heads over the feature map: each cell's classes present (119 logits) and its
/// mean depth (metres / [`DEPTH_SCALE_M`]).
#[derive(Module, Debug)]
pub struct EncoderHeads {
    classes: ConvLayer,
    depth: ConvLayer,
}

/// Depth targets are divided by this, metres.
pub const DEPTH_SCALE_M: f32 = 5.0;

impl EncoderHeads {
    pub fn init(channels: usize, device: &Device) -> EncoderHeads {
        let head = |out| {
            ConvLayerConfig::new(channels, out)
                .with_kernel(1)
                .with_relu(false)
                .init(device)
        };
        EncoderHeads {
            classes: head(MASK_CLASS_NAMES.len()),
            depth: head(1),
        }
    }

    /// # Shapes
    ///
    /// - features: `[batch, channels, cells, cells]`
    /// - output: class logits `[batch, 119, cells, cells]`, depth `[batch, 1, cells, cells]`
    ///   (in `[0, 1]`, times [`DEPTH_SCALE_M`] metres)
    pub fn forward(&self, features: Tensor<4>) -> (Tensor<4>, Tensor<4>) {
        (
            self.classes.forward(features.clone()),
            sigmoid(self.depth.forward(features)),
        )
    }
}

/// The encoder and its heads, trained together.
#[derive(Module, Debug)]
pub struct EncoderTrainer {
    pub encoder: VisualEncoder,
    pub heads: EncoderHeads,
}

impl EncoderTrainer {
    pub fn init(config: &VisualEncoderConfig, device: &Device) -> EncoderTrainer {
        EncoderTrainer {
            encoder: config.init(device),
            heads: EncoderHeads::init(config.feature_channels(), device),
        }
    }
}
