//! Which receptacle each object rests on, derived from where the physics put it.

use glam::Vec2;

use crate::geometry::OrientedBox;

/// How far an object's bottom may sit from a receptacle's top and still rest on it, metres.
pub const REST_TOLERANCE_M: f32 = 0.03;

/// Surfaces whose tops differ by less than this, metres, count as level.
const LEVEL_M: f32 = 0.01;

/// For every object box, the owner of the surface it rests on: of the `surfaces` (owner, box)
/// whose top lies within [`REST_TOLERANCE_M`] of the object's bottom and whose footprint holds
/// the object's centre, the highest, and of level ones the smallest; never the object itself.
pub fn resting_on(
    objects: &[OrientedBox],
    surfaces: &[(usize, OrientedBox)],
) -> Vec<Option<usize>> {
    objects
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let centre = Vec2::new(b.center.x, b.center.z);
            let bottom = b.bottom();
            let under: Vec<&(usize, OrientedBox)> = surfaces
                .iter()
                .filter(|(owner, s)| {
                    *owner != i
                        && (s.top() - bottom).abs() <= REST_TOLERANCE_M
                        && s.footprint_contains(centre)
                })
                .collect();
            // The highest surface; among surfaces level with it (a sink basin set into a
            // counter), the smallest, which is the more specific receptacle.
            let top = under
                .iter()
                .map(|(_, s)| s.top())
                .fold(f32::NEG_INFINITY, f32::max);
            let area = |s: &OrientedBox| s.half_extents.x * s.half_extents.z;
            under
                .into_iter()
                .filter(|(_, s)| s.top() >= top - LEVEL_M)
                .min_by(|a, b| area(&a.1).total_cmp(&area(&b.1)).then(a.0.cmp(&b.0)))
                .map(|(owner, _)| *owner)
        })
        .collect()
}

/// Which receptacle each entity rests on, and which receptacles pass containment on to what
/// they rest on: a movable one (an apple in a bowl on a counter is in both), not furniture
/// (an apple in a microwave on a counter is in the microwave only, as in AI2-THOR).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Containment {
    /// The receptacle each entity rests directly in or on.
    pub parents: Vec<Option<usize>>,
    /// Whether entity `i`, as a receptacle, is itself contained in what it rests on.
    pub passes_on: Vec<bool>,
}

impl Containment {
    /// The chain of receptacles holding `i`, nearest first (a knife in a mug on a counter: mug,
    /// counter); it ends at the first receptacle that does not pass containment on.
    pub fn chain(&self, i: usize) -> Vec<usize> {
        let mut chain = Vec::new();
        let mut cur = self.parents[i];
        while let Some(p) = cur {
            if chain.contains(&p) || p == i {
                break;
            }
            chain.push(p);
            if !self.passes_on[p] {
                break;
            }
            cur = self.parents[p];
        }
        chain
    }

    /// Everything in or on receptacle `r`, directly or through receptacles that pass
    /// containment on.
    pub fn contents(&self, r: usize) -> Vec<usize> {
        (0..self.parents.len())
            .filter(|&j| self.chain(j).contains(&r))
            .collect()
    }

    /// What rests directly in or on receptacle `r`.
    pub fn direct(&self, r: usize) -> Vec<usize> {
        (0..self.parents.len())
            .filter(|&j| self.parents[j] == Some(r))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn bx(x: f32, bottom: f32, size: Vec3) -> OrientedBox {
        OrientedBox {
            center: Vec3::new(x, bottom + size.y * 0.5, 0.0),
            half_extents: size * 0.5,
            yaw_deg: 0.0,
        }
    }

    #[test]
    fn stacked_objects_rest_on_the_highest_surface_below() {
        let counter = bx(0.0, 0.0, Vec3::new(2.0, 0.9, 0.6));
        let plate = bx(0.1, 0.9, Vec3::new(0.24, 0.02, 0.24));
        let apple = bx(0.12, 0.92, Vec3::new(0.08, 0.08, 0.08));
        let far = bx(3.0, 0.9, Vec3::new(0.1, 0.1, 0.1));
        let surfaces = [(0, counter), (1, plate)];
        let parents = resting_on(&[counter, plate, apple, far], &surfaces);
        assert_eq!(parents, vec![None, Some(0), Some(1), None]);
        let c = Containment {
            parents,
            passes_on: vec![false, true, false, false],
        };
        assert_eq!(c.chain(2), vec![1, 0]);
        assert_eq!(c.contents(0), vec![1, 2]);
    }

    #[test]
    fn regression_an_object_in_a_microwave_on_a_counter_listed_both_as_parents() {
        let counter = bx(0.0, 0.0, Vec3::new(2.0, 0.9, 0.6));
        let microwave = bx(0.1, 0.9, Vec3::new(0.5, 0.3, 0.4));
        let inner = bx(0.1, 0.92, Vec3::new(0.4, 0.01, 0.3));
        let mug = bx(0.1, 0.93, Vec3::new(0.08, 0.1, 0.08));
        let surfaces = [(0, counter), (1, inner)];
        let c = Containment {
            parents: resting_on(&[counter, microwave, mug], &surfaces),
            passes_on: vec![false, false, false],
        };
        assert_eq!(c.parents, vec![None, Some(0), Some(1)]);
        assert_eq!(c.chain(2), vec![1]);
        assert_eq!(c.contents(0), vec![1]);
    }
}
