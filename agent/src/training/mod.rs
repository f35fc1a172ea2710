//! Training, evaluating, loading and compacting the language modules.

mod batches;
pub mod checkpoint;
pub(crate) mod compact;
mod config;
mod evaluate;
mod model;
pub(crate) mod model_dir;
pub(crate) mod train;

pub use compact::compact;
pub use config::{EpochStats, MAX_TOKENS, TrainConfig, TrainReport};
pub use evaluate::{ClassStats, EvalReport, evaluate};
pub use model::LanguageModel;
pub use train::train;
