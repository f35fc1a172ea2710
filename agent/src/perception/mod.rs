//! Perception: the 119 mask classes, instances, MOCA's instance selection and oracle perception.

mod instance;
mod oracle;
mod selection;

pub use hearth_api::{MASK_CLASS_NAMES, MaskClass};
pub use instance::Instance;
pub use oracle::{ORACLE_MIN_PIXELS, oracle_instances, oracle_instances_of};
pub use selection::InstanceSelector;
