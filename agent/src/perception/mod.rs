//! Perception: the 119 mask classes, instances, MOCA's instance selection, oracle perception,
//! and the expert acting through perception's masks.

mod instance;
mod oracle;
mod perceived_expert;
mod selection;

pub use hearth_api::{MASK_CLASS_NAMES, MaskClass};
pub use instance::Instance;
pub use oracle::{ORACLE_MIN_PIXELS, oracle_instances, oracle_instances_of};
pub use perceived_expert::{MaskSource, PerceivedExpert, PerceivedExpertFactory};
pub use selection::InstanceSelector;
