//! MCR-Agent's multi-level policy: the master (navigation) policy over five views, seven
//! interaction policies, their shared decoder and layers, the training sequences cut from
//! demonstrations, imitation training, the ablation table's trained rows, and the agent that
//! runs them closed-loop.

mod ablation;
mod actions;
mod agent;
mod attention;
mod config;
mod core;
mod dagger;
mod data;
mod dynamic_filters;
mod features;
mod flat;
mod flat_agent;
mod guard;
mod interaction;
mod language;
mod loop_escape;
mod losses;
mod lstm_cell;
mod master;
mod module;
mod object;
mod obstruction;
mod plan;
mod policies;
mod sequences;
mod train;

pub use ablation::Ablation;
pub use actions::PolicyAction;
pub use agent::{McrAgent, McrAgentConfig, McrFactory, McrModels, panorama};
pub use attention::{TokenAttention, TokenAttentionConfig};
pub use config::{McrEpoch, McrReport, McrTrainConfig, PolicySizes};
pub use core::{CoreStep, PolicyCore, PolicyCoreConfig};
pub use dagger::{
    LearnerMode, VisitedStep, master_label, master_sequences, master_taken, views_first,
};
pub use data::{FEATURES_FILE, PolicyData};
pub use dynamic_filters::{DynamicFilters, DynamicFiltersConfig};
pub use features::{FRONT_VIEW, FeatureStore, channels_last};
pub use flat::{FlatMemory, FlatPolicy, FlatPolicyConfig, FlatState, FlatStep};
pub use flat_agent::{FlatAgent, FlatFactory, ending_verb};
pub use guard::NavigationGuard;
pub use interaction::{InteractionPolicy, InteractionPolicyConfig, InteractionStep};
pub use language::{LanguageMemory, encode_instructions};
pub use loop_escape::{LoopEscape, unchanged};
pub use losses::{SequenceLoss, Shard, allowed, flat_loss, interaction_loss, master_loss};
pub use lstm_cell::{CellState, LstmCell, LstmCellConfig};
pub use master::{MasterPolicy, MasterPolicyConfig, MasterStep};
pub use module::PolicyModule;
pub use object::{embed_object, object_embedding};
pub use obstruction::Obstructions;
pub use plan::{Segment, segments, subtask_text};
pub use policies::{FlatPolicies, LoadedPolicy, McrPolicies};
pub use sequences::{Sequence, class_of_object, episode_sequences, flat_sequences, segment_object};
pub use train::{
    LossFn, Sharding, VOCAB_FILE, batch_gradients, leaf_copy, tokenize, train_policy,
};
