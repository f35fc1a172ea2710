//! What perception finds in one observation, each part computed at most once: the mask model's
//! grid, whether a class is seen, the instances.

use hearth_api::Observation;

use super::{ClassGrid, Instance, MaskClass, MaskSource, oracle_instances_of};

/// One observation's perception, filled in as it is asked for. Make a new one per observation.
#[derive(Debug, Default)]
pub struct FramePerception {
    /// The mask model's grid (`Some(None)`: the model refused the frame).
    grid: Option<Option<ClassGrid>>,
    instances: Option<Vec<Instance>>,
}

impl FramePerception {
    /// The instances `source` finds in `observation` (as [`MaskSource::instances`]).
    pub fn instances(&mut self, source: &MaskSource, observation: &Observation<'_>) -> &[Instance] {
        if self.instances.is_none() {
            let found = match source {
                MaskSource::Oracle => oracle_instances_of(observation).unwrap_or_default(),
                MaskSource::Model(m) => {
                    // Once the instances are known they answer `sees`: the grid is spent.
                    self.grid(source, observation);
                    let grid = self.grid.replace(None).flatten();
                    grid.map(|g| m.instances_in(g)).unwrap_or_default()
                }
            };
            self.instances = Some(found);
        }
        self.instances.as_deref().unwrap_or_default()
    }

    /// Whether `source` finds an instance [`InstanceSelector::select`](super::InstanceSelector)
    /// would choose for `class` in `observation` (one of `class`, or for a slice of its whole
    /// object's class): the instances' answer, from the mask model's grid alone when the
    /// instances are not computed yet.
    pub fn sees(
        &mut self,
        source: &MaskSource,
        observation: &Observation<'_>,
        class: MaskClass,
    ) -> bool {
        self.sees_class(source, observation, class)
            || class
                .whole()
                .is_some_and(|w| self.sees_class(source, observation, w))
    }

    /// Whether `source` finds an instance of exactly `class`.
    fn sees_class(
        &mut self,
        source: &MaskSource,
        observation: &Observation<'_>,
        class: MaskClass,
    ) -> bool {
        if let (MaskSource::Model(m), None) = (source, &self.instances) {
            return self
                .grid(source, observation)
                .is_some_and(|g| m.sees(g, class));
        }
        self.instances(source, observation)
            .iter()
            .any(|i| i.class == class)
    }

    fn grid(&mut self, source: &MaskSource, observation: &Observation<'_>) -> Option<&ClassGrid> {
        let MaskSource::Model(m) = source else {
            return None;
        };
        self.grid
            .get_or_insert_with(|| m.grid(&observation.rgb).ok())
            .as_ref()
    }
}
