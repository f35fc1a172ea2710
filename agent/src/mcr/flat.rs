//! The flat policy of the ablations without the navigation–interaction hierarchy: one network
//! for every low-level action of an episode (navigation, interactions, and `<<stop>>` to end
//! it) over the concatenated step-by-step instructions, the views, and the OEM's class of the
//! segment it is in; an object-class head at interactions, and the subgoal and progress
//! monitors. The same network, egocentric and without the OEM, is the Seq2Seq baseline; with a
//! second decoder of its own for the class head (MOCA's factorised perception stream, which
//! attends to the instruction on its own), the MOCA baseline.

use burn::config::Config;
use burn::module::Module;
use burn::nn::{Embedding, Linear, LinearConfig};
use burn::tensor::activation::{relu, sigmoid};
use burn::tensor::{Device, Int, Tensor};

use super::core::{CoreStep, PolicyCore, PolicyCoreConfig};
use super::language::LanguageMemory;
use super::lstm_cell::CellState;
use super::object::{embed_object, object_embedding};
use crate::perception::MaskClass;

/// Sizes of the flat policy: the decoder's (`views` 5 or 1, `extra_dim` the object
/// embedding's width or 0) and the class head's hidden layer.
#[derive(Config, Debug)]
pub struct FlatPolicyConfig {
    pub core: PolicyCoreConfig,
    /// Hidden units of the object-class head. Default: 256.
    #[config(default = 256)]
    pub class_hidden: usize,
    /// A second decoder, of the same sizes, feeds the class head (MOCA's factorised action and
    /// perception streams); otherwise the action decoder does. Default: false.
    #[config(default = false)]
    pub factorized: bool,
}

/// The flat policy.
#[derive(Module, Debug)]
pub struct FlatPolicy {
    pub core: PolicyCore,
    /// The perception stream (factorised policies only).
    perception: Option<PolicyCore>,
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
    pub state: FlatState,
}

/// The instruction as each stream read it.
#[derive(Clone, Debug)]
pub struct FlatMemory {
    action: LanguageMemory,
    perception: Option<LanguageMemory>,
}

/// Each stream's recurrent state.
#[derive(Clone, Debug)]
pub struct FlatState {
    action: CellState,
    perception: Option<CellState>,
}

impl FlatPolicyConfig {
    /// A fresh policy on `device` (with `core.extra_dim` 0 it reads no object).
    pub fn init(&self, device: &Device) -> FlatPolicy {
        let context = self.core.context_dim();
        FlatPolicy {
            core: self.core.init(device),
            perception: self.factorized.then(|| self.core.init(device)),
            object_embed: object_embedding(self.core.extra_dim, device),
            class_hidden: LinearConfig::new(context, self.class_hidden).init(device),
            class_out: LinearConfig::new(self.class_hidden, MaskClass::COUNT).init(device),
            subgoal_head: LinearConfig::new(context, 1).init(device),
            progress_head: LinearConfig::new(context, 1).init(device),
        }
    }
}

impl FlatPolicy {
    /// Encodes a batch of instructions for each stream.
    pub fn read(&self, tokens: &[Vec<usize>], device: &Device) -> FlatMemory {
        FlatMemory {
            action: self.core.read(tokens, device),
            perception: self.perception.as_ref().map(|p| p.read(tokens, device)),
        }
    }

    /// A zero state for `batch` sequences.
    pub fn start(&self, batch: usize, device: &Device) -> FlatState {
        FlatState {
            action: self.core.start(batch, device),
            perception: self.perception.as_ref().map(|p| p.start(batch, device)),
        }
    }

    /// One step.
    ///
    /// # Shapes
    ///
    /// - cells: `[batch, views * 49, channels]`
    /// - previous: `[batch]`
    /// - object: `[batch]`, only for a policy with the object input (`extra_dim` > 0)
    pub fn step(
        &self,
        memory: &FlatMemory,
        state: FlatState,
        cells: Tensor<3>,
        previous: Tensor<1, Int>,
        object: Option<Tensor<1, Int>>,
    ) -> FlatStep {
        let object = embed_object(&self.object_embed, object);
        let perceived = match (&self.perception, &memory.perception, state.perception) {
            (Some(p), Some(m), Some(s)) => {
                let out = p.step(m, s, cells.clone(), previous.clone(), object.clone());
                Some((out.context, out.state))
            }
            _ => None,
        };
        let CoreStep {
            logits,
            context,
            state,
        } = self
            .core
            .step(&memory.action, state.action, cells, previous, object);
        let (class_context, perception) = match perceived {
            Some((c, s)) => (c, Some(s)),
            None => (context.clone(), None),
        };
        FlatStep {
            logits,
            class_logits: self
                .class_out
                .forward(relu(self.class_hidden.forward(class_context))),
            subgoal: sigmoid(self.subgoal_head.forward(context.clone())),
            progress: sigmoid(self.progress_head.forward(context)),
            state: FlatState {
                action: state,
                perception,
            },
        }
    }
}
