//! Perception: the 119 mask classes, the visual encoder and the instance-mask model with their
//! training data, instances, MOCA's instance selection, oracle perception, and the expert acting
//! through perception's masks.

pub mod frames;
mod frame_perception;
pub mod image;
mod instance;
mod mask_model;
mod oracle;
mod perceived_expert;
mod predictor;
mod probe;
mod segments;
mod selection;
pub mod training;
mod visual_encoder;

pub use hearth_api::{MASK_CLASS_NAMES, MaskClass};
pub use frame_perception::FramePerception;
pub use instance::Instance;
pub use mask_model::{MaskModel, MaskModelConfig};
pub use oracle::{ORACLE_MIN_PIXELS, oracle_instances, oracle_instances_of};
pub use perceived_expert::{
    Candidate, FailedInteraction, InView, InteractionTally, MaskSource, PerceivedExpert,
    PerceivedExpertFactory,
};
pub use predictor::{
    ClassGrid, FeatureEncoder, MIN_INSTANCE_CELLS, MIN_INSTANCE_CELLS_FINE, MaskPredictor,
    WEAK_THRESHOLD, compact_perception,
};
pub use probe::{ProbeScore, linear_probe, random_encoder};
pub use segments::{class_present, instances_from_probabilities, weak_instances};
pub use selection::InstanceSelector;
pub use visual_encoder::{
    DEPTH_SCALE_M, EncoderHeads, EncoderTrainer, VisualEncoder, VisualEncoderConfig,
};
