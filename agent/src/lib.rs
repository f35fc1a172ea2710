//! MCR-Agent's modules on burn. This first part holds the language side: ALFRED data readers,
//! the tokenizer, the shared language encoder (embeddings → bidirectional LSTM → self-attention
//! pooling), the policy composition controller (PCC) and the object encoding module (OEM); and
//! the perception side's classes, instance selection and oracle.

pub mod alfred_data;
pub mod backend;
pub mod cell;
pub mod classifier;
pub mod conv;
pub mod dropout;
pub mod encoder;
pub mod error;
pub mod examples;
mod flex_buffers;
pub mod linear;
pub mod lstm;
mod matmul;
pub mod mcr;
pub mod optimizer;
pub mod perception;
mod rng;
pub mod tokenizer;
pub mod training;

pub use backend::Backend;
pub use classifier::{Classifier, ClassifierConfig};
pub use encoder::{LanguageEncoder, LanguageEncoderConfig};
pub use error::AgentError;
pub use examples::{Example, Module as LangModule, oem_examples, pcc_examples, subgoal_classes};
pub use optimizer::{FusedAdam, FusedAdamConfig};
pub use tokenizer::Tokenizer;
pub use training::train::keep_freed_memory;
pub use training::{EvalReport, LanguageModel, TrainConfig, TrainReport, compact, evaluate, train};
