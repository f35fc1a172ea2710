//! Training the perception networks on a dataset's frames.

mod config;
mod losses;
mod train;

pub use config::{PerceptionEpoch, PerceptionKind, PerceptionReport, PerceptionTrainConfig};
pub use losses::{
    BatchLoss, Crops, class_weights, encoder_loss, input_batch, mask_loss, weighted_mask_loss,
};
pub use train::{PerceptionFiles, train_perception};
