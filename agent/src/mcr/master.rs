//! The master policy (navigation): the subtask's language, the five surround views and the
//! object encoding module's target class into the shared decoder; logits over navigation and
//! `Manipulate`, and the subgoal and progress monitors.

use burn::config::Config;
use burn::module::Module;
use burn::nn::{Embedding, Linear, LinearConfig};
use burn::tensor::activation::sigmoid;
use burn::tensor::{Device, Int, Tensor};

use super::core::{CoreStep, PolicyCore, PolicyCoreConfig};
use super::language::LanguageMemory;
use super::lstm_cell::CellState;
use super::object::{embed_object, object_embedding};

/// Sizes of the master policy: the decoder's (with `views` 5 and `extra_dim` the object
/// embedding's width).
#[derive(Config, Debug)]
pub struct MasterPolicyConfig {
    pub core: PolicyCoreConfig,
}

/// Navigation policy.
#[derive(Module, Debug)]
pub struct MasterPolicy {
    pub core: PolicyCore,
    object_embed: Embedding,
    subgoal_head: Linear,
    progress_head: Linear,
}

/// One step's outputs.
#[derive(Clone, Debug)]
pub struct MasterStep {
    pub logits: Tensor<2>,
    /// Predicted share of the subgoals done: `[batch, 1]`, in 0..1.
    pub subgoal: Tensor<2>,
    /// Predicted share of the segment's steps done: `[batch, 1]`, in 0..1.
    pub progress: Tensor<2>,
    pub state: CellState,
}

impl MasterPolicyConfig {
    /// The default sizes for a vocabulary of `vocab_size` words.
    pub fn for_vocab(vocab_size: usize) -> MasterPolicyConfig {
        MasterPolicyConfig::new(
            PolicyCoreConfig::new(vocab_size)
                .with_views(5)
                .with_extra_dim(64),
        )
    }

    /// A fresh policy on `device` (with `core.extra_dim` 0 it reads no object; its embedding
    /// is then one wide and unused).
    pub fn init(&self, device: &Device) -> MasterPolicy {
        let context = self.core.context_dim();
        MasterPolicy {
            core: self.core.init(device),
            object_embed: object_embedding(self.core.extra_dim, device),
            subgoal_head: LinearConfig::new(context, 1).init(device),
            progress_head: LinearConfig::new(context, 1).init(device),
        }
    }
}

impl MasterPolicy {
    /// One step.
    ///
    /// # Shapes
    ///
    /// - cells: `[batch, 5 * 49, channels]`
    /// - previous: `[batch]`
    /// - object: `[batch]`; `None` for a policy without the object input (the config's
    ///   `extra_dim` 0: the ablation without the OEM), and only then
    pub fn step(
        &self,
        memory: &LanguageMemory,
        state: CellState,
        cells: Tensor<3>,
        previous: Tensor<1, Int>,
        object: Option<Tensor<1, Int>>,
    ) -> MasterStep {
        let object = embed_object(&self.object_embed, object);
        let CoreStep {
            logits,
            context,
            state,
        } = self.core.step(memory, state, cells, previous, object);
        MasterStep {
            logits,
            subgoal: sigmoid(self.subgoal_head.forward(context.clone())),
            progress: sigmoid(self.progress_head.forward(context)),
            state,
        }
    }
}
