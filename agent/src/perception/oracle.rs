//! Oracle perception for ablations: the ground truth's instances, from privileged observations.

use hearth_api::{Frame, Mask, Metadata, Observation};

use super::{Instance, MaskClass};
use crate::error::AgentError;

/// Fewest pixels an instance must cover to be reported (AI2-THOR's visibility needs some).
pub const ORACLE_MIN_PIXELS: u64 = 10;

/// The frame's true instances: every object in view with at least [`ORACLE_MIN_PIXELS`]
/// pixels, its class from its type, score 1. Results that use it are marked `oracle`.
pub fn oracle_instances(frame: &Frame, metadata: &Metadata) -> Vec<Instance> {
    let counts = frame.entity_pixel_counts(metadata.objects.len());
    counts
        .iter()
        .enumerate()
        .filter(|&(_, &n)| n as u64 >= ORACLE_MIN_PIXELS)
        .filter_map(|(i, _)| {
            let class = MaskClass::from_name(&metadata.objects[i].object_type)?;
            let mask: Mask = frame.entity_mask(i);
            Some(Instance {
                class,
                score: 1.0,
                mask,
            })
        })
        .collect()
}

/// [`oracle_instances`] of an observation's frame; an error when the observation is not
/// privileged (the oracle needs the ground truth).
pub fn oracle_instances_of(observation: &Observation<'_>) -> Result<Vec<Instance>, AgentError> {
    let p = observation.privileged.as_ref().ok_or_else(|| {
        AgentError::Invalid(
            "oracle perception needs privileged observations (the agent must report \
             privileged() = true)"
                .into(),
        )
    })?;
    Ok(oracle_instances(p.frame, p.metadata))
}
