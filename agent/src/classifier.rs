//! A text classifier on the shared encoder: the PCC (eight subgoal types) and the OEM (object
//! classes) are both this, with their own classes.

use burn::config::Config;
use burn::module::Module;
use burn::nn::{Linear, LinearConfig};
use burn::tensor::{Device, Int, Tensor};

use crate::encoder::{LanguageEncoder, LanguageEncoderConfig};

/// The encoder's sizes and the number of classes.
#[derive(Config, Debug)]
pub struct ClassifierConfig {
    pub encoder: LanguageEncoderConfig,
    /// Output classes.
    pub classes: usize,
}

/// Encoder → linear layer → class scores.
#[derive(Module, Debug)]
pub struct Classifier {
    encoder: LanguageEncoder,
    head: Linear,
}

impl ClassifierConfig {
    /// A fresh classifier on `device`.
    pub fn init(&self, device: &Device) -> Classifier {
        Classifier {
            encoder: self.encoder.init(device),
            head: LinearConfig::new(2 * self.encoder.hidden, self.classes).init(device),
        }
    }
}

impl Classifier {
    /// Class scores (logits) of token sequences of one length.
    ///
    /// # Shapes
    ///
    /// - tokens: `[batch, time]`
    /// - output: `[batch, classes]`
    pub fn forward(&self, tokens: Tensor<2, Int>) -> Tensor<2> {
        self.head.forward(self.encoder.forward(tokens))
    }
}
