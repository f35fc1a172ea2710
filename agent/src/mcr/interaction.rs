//! An interaction policy (one per interaction subgoal type): the subgoal's instruction and the
//! egocentric view into the shared decoder; an action head ending with `<<stop>>` and an
//! object-class head whose class the mask model turns into a mask.

use burn::config::Config;
use burn::module::Module;
use burn::nn::{Linear, LinearConfig};
use burn::tensor::activation::relu;
use burn::tensor::{Device, Int, Tensor};

use super::core::{CoreStep, PolicyCore, PolicyCoreConfig};
use super::language::LanguageMemory;
use super::lstm_cell::CellState;
use crate::perception::MaskClass;

/// Sizes of an interaction policy: the decoder's (with `views` 1) and the class head's hidden
/// layer.
#[derive(Config, Debug)]
pub struct InteractionPolicyConfig {
    pub core: PolicyCoreConfig,
    /// Hidden units of the object-class head. Default: 256.
    #[config(default = 256)]
    pub class_hidden: usize,
}

/// One interaction policy.
#[derive(Module, Debug)]
pub struct InteractionPolicy {
    pub core: PolicyCore,
    class_hidden: Linear,
    class_out: Linear,
}

/// One step's outputs.
#[derive(Clone, Debug)]
pub struct InteractionStep {
    pub logits: Tensor<2>,
    /// Scores of the 119 mask classes: `[batch, 119]`.
    pub class_logits: Tensor<2>,
    pub state: CellState,
}

impl InteractionPolicyConfig {
    /// The default sizes for a vocabulary of `vocab_size` words.
    pub fn for_vocab(vocab_size: usize) -> InteractionPolicyConfig {
        InteractionPolicyConfig::new(PolicyCoreConfig::new(vocab_size).with_views(1))
    }

    /// A fresh policy on `device`.
    pub fn init(&self, device: &Device) -> InteractionPolicy {
        InteractionPolicy {
            core: self.core.init(device),
            class_hidden: LinearConfig::new(self.core.context_dim(), self.class_hidden)
                .init(device),
            class_out: LinearConfig::new(self.class_hidden, MaskClass::COUNT).init(device),
        }
    }
}

impl InteractionPolicy {
    /// One step.
    ///
    /// # Shapes
    ///
    /// - cells: `[batch, 49, channels]` (the front view)
    /// - previous: `[batch]`
    pub fn step(
        &self,
        memory: &LanguageMemory,
        state: CellState,
        cells: Tensor<3>,
        previous: Tensor<1, Int>,
    ) -> InteractionStep {
        let CoreStep {
            logits,
            context,
            state,
        } = self.core.step(memory, state, cells, previous, None);
        InteractionStep {
            logits,
            class_logits: self.class_out.forward(relu(self.class_hidden.forward(context))),
            state,
        }
    }
}
