//! The flat policy of the ablations without the navigation–interaction hierarchy: one network
//! for every low-level action of an episode (navigation, interactions, and `<<stop>>` to end
//! it) over the concatenated step-by-step instructions, the views, and the OEM's class of the
//! segment it is in; an object-class head at interactions, and the subgoal and progress
//! monitors.

use burn::config::Config;
use burn::module::Module;
use burn::nn::{Embedding, EmbeddingConfig, Linear, LinearConfig};
use burn::tensor::activation::{relu, sigmoid};
use burn::tensor::{Device, Int, Tensor};

use super::core::{CoreStep, PolicyCore, PolicyCoreConfig};
use super::language::LanguageMemory;
use super::lstm_cell::CellState;
use crate::perception::MaskClass;

/// Sizes of the flat policy: the decoder's (`views` 5 or 1, `extra_dim` the object
/// embedding's width or 0) and the class head's hidden layer.
#[derive(Config, Debug)]
pub struct FlatPolicyConfig {
    pub core: PolicyCoreConfig,
    /// Hidden units of the object-class head. Default: 256.
    #[config(default = 256)]
    pub class_hidden: usize,
}

/// The flat policy.
#[derive(Module, Debug)]
pub struct FlatPolicy {
    pub core: PolicyCore,
    object_embed: Embedding,
    class_hidden: Linear,
    class_out: Linear,
    subgoal_head: Linear,
    progress_head: Linear,
}

/// One step's outputs.
#[derive(Clone, Debug)]
pub struct FlatStep {
    pub logits: Tensor<2>,
    /// Scores of the mask classes: `[batch, MaskClass::COUNT]`.
    pub class_logits: Tensor<2>,
    /// Predicted share of the subgoals done: `[batch, 1]`.
    pub subgoal: Tensor<2>,
    /// Predicted share of the episode's steps done: `[batch, 1]`.
    pub progress: Tensor<2>,
    pub state: CellState,
}

impl FlatPolicyConfig {
    /// A fresh policy on `device` (with `core.extra_dim` 0 it reads no object).
    pub fn init(&self, device: &Device) -> FlatPolicy {
        let context = self.core.context_dim();
        FlatPolicy {
            core: self.core.init(device),
            object_embed: EmbeddingConfig::new(MaskClass::COUNT, self.core.extra_dim.max(1))
                .init(device),
            class_hidden: LinearConfig::new(context, self.class_hidden).init(device),
            class_out: LinearConfig::new(self.class_hidden, MaskClass::COUNT).init(device),
            subgoal_head: LinearConfig::new(context, 1).init(device),
            progress_head: LinearConfig::new(context, 1).init(device),
        }
    }
}

impl FlatPolicy {
    /// One step.
    ///
    /// # Shapes
    ///
    /// - cells: `[batch, views * 49, channels]`
    /// - previous: `[batch]`
    /// - object: `[batch]`, only for a policy with the object input (`extra_dim` > 0)
    pub fn step(
        &self,
        memory: &LanguageMemory,
        state: CellState,
        cells: Tensor<3>,
        previous: Tensor<1, Int>,
        object: Option<Tensor<1, Int>>,
    ) -> FlatStep {
        let width = self.object_embed.weight.dims()[1];
        let object = object.map(|object| {
            let [batch] = object.dims();
            self.object_embed
                .forward(object.reshape([batch, 1]))
                .reshape([batch, width])
        });
        let CoreStep {
            logits,
            context,
            state,
        } = self.core.step(memory, state, cells, previous, object);
        FlatStep {
            logits,
            class_logits: self
                .class_out
                .forward(relu(self.class_hidden.forward(context.clone()))),
            subgoal: sigmoid(self.subgoal_head.forward(context.clone())),
            progress: sigmoid(self.progress_head.forward(context)),
            state,
        }
    }
}
