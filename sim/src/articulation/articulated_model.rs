//! An articulated piece of furniture read from URDF: a fixed body link and links that move on
//! revolute (doors) or prismatic (drawers) joints.
//!
//! Hearth reads URDF geometry in the object's own frame: metres, y up, +z towards the front
//! (the door side), origin at the centre of the bottom face. Collision boxes are the geometry
//! (they are also drawn). Only boxes, fixed/revolute/prismatic joints and joints hanging from
//! the root link are accepted; anything else is refused with a message naming it.

use std::path::Path;

use glam::{Quat, Vec3};

use crate::error::SimError;

/// Largest URDF file read, bytes.
pub const MAX_URDF_BYTES: u64 = 1024 * 1024;
/// Most links in one model.
pub const MAX_LINKS: usize = 32;
/// Most boxes in one model.
pub const MAX_BOXES: usize = 256;

/// A box of a link, in the link's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkBox {
    pub centre: Vec3,
    pub half_extents: Vec3,
}

/// How a joint moves its link.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Turns about `axis` through `origin` by up to `open` radians (doors about ±y, lids about x).
    Revolute,
    /// Slides along `axis` by up to `open` metres.
    Prismatic,
}

/// A joint from the root link to `child`.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelJoint {
    pub name: String,
    pub child: usize,
    pub kind: JointKind,
    /// Joint frame origin in the root frame.
    pub origin: Vec3,
    /// Unit axis.
    pub axis: Vec3,
    /// The open position: the limit of largest magnitude (radians or metres).
    pub open: f32,
}

impl ModelJoint {
    /// The joint frame at `openness` for a model scaled by `scale`: its origin in the root
    /// frame and its rotation.
    pub fn frame(&self, scale: Vec3, openness: f32) -> (Vec3, Quat) {
        match self.kind {
            JointKind::Revolute => (
                self.origin * scale,
                Quat::from_axis_angle(self.axis, self.open * openness),
            ),
            JointKind::Prismatic => (
                self.origin * scale + self.axis * (self.open * openness) * scale,
                Quat::IDENTITY,
            ),
        }
    }
}

/// A link: its name and boxes (in the frame of the joint that moves it, or the root frame).
#[derive(Clone, Debug, PartialEq)]
pub struct ModelLink {
    pub name: String,
    pub boxes: Vec<LinkBox>,
}

/// One box placed for a given openness, in the entity's frame (origin at the bottom centre).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlacedBox {
    /// Which link it belongs to (0 is the fixed body).
    pub link: usize,
    pub centre: Vec3,
    pub half_extents: Vec3,
    /// Rotation relative to the entity.
    pub rotation: Quat,
}

impl PlacedBox {
    /// The rotation's turn about +y, degrees (all of it for doors and drawers).
    pub fn yaw_deg(&self) -> f32 {
        let f = self.rotation * Vec3::Z;
        f.x.atan2(f.z).to_degrees()
    }
}

/// A loaded model. Link 0 is the root (the fixed body).
#[derive(Clone, Debug, PartialEq)]
pub struct ArticulatedModel {
    pub name: String,
    pub links: Vec<ModelLink>,
    pub joints: Vec<ModelJoint>,
    /// Size of the closed model's bounding box, metres.
    pub size_m: Vec3,
}

impl ArticulatedModel {
    /// Whether `link` hangs from a prismatic joint (a drawer's tray): what rests on it moves
    /// with it.
    pub fn slides(&self, link: usize) -> bool {
        self.joints
            .iter()
            .any(|j| j.child == link && j.kind == JointKind::Prismatic)
    }

    /// Reads and checks a URDF file.
    pub fn load(path: &Path) -> Result<ArticulatedModel, SimError> {
        let meta = std::fs::metadata(path).map_err(|e| SimError::Urdf(e.to_string()))?;
        if meta.len() > MAX_URDF_BYTES {
            return Err(SimError::Urdf(format!(
                "{} bytes; URDF files are limited to {MAX_URDF_BYTES}",
                meta.len()
            )));
        }
        let text = std::fs::read_to_string(path).map_err(|e| SimError::Urdf(e.to_string()))?;
        ArticulatedModel::from_urdf(&text)
    }

    /// Parses and checks URDF text.
    pub fn from_urdf(text: &str) -> Result<ArticulatedModel, SimError> {
        let robot = urdf_rs::read_from_string(text)
            .map_err(|e| SimError::Urdf(format!("not valid URDF: {e}")))?;
        if robot.links.is_empty() || robot.links.len() > MAX_LINKS {
            return Err(SimError::Urdf(format!(
                "needs 1 to {MAX_LINKS} links, has {}",
                robot.links.len()
            )));
        }
        let child_names: Vec<&str> = robot.joints.iter().map(|j| j.child.link.as_str()).collect();
        let roots: Vec<&urdf_rs::Link> = robot
            .links
            .iter()
            .filter(|l| !child_names.contains(&l.name.as_str()))
            .collect();
        if roots.len() != 1 {
            return Err(SimError::Urdf(format!(
                "needs exactly one root link, found {}",
                roots.len()
            )));
        }
        let mut order: Vec<&urdf_rs::Link> = vec![roots[0]];
        order.extend(robot.links.iter().filter(|l| l.name != roots[0].name));
        let mut links = Vec::new();
        let mut total = 0;
        for l in &order {
            let mut boxes = Vec::new();
            for (k, c) in l.collision.iter().enumerate() {
                let name = c.name.clone().unwrap_or_else(|| format!("collision[{k}]"));
                let urdf_rs::Geometry::Box { size } = &c.geometry else {
                    return Err(SimError::Urdf(format!(
                        "link {:?} {name}: only box geometry is supported",
                        l.name
                    )));
                };
                if c.origin.rpy.0.iter().any(|v| v.abs() > 1e-9) {
                    return Err(SimError::Urdf(format!(
                        "link {:?} {name}: rotated boxes (rpy) are not supported",
                        l.name
                    )));
                }
                let s = Vec3::new(size.0[0] as f32, size.0[1] as f32, size.0[2] as f32);
                let o = Vec3::new(
                    c.origin.xyz.0[0] as f32,
                    c.origin.xyz.0[1] as f32,
                    c.origin.xyz.0[2] as f32,
                );
                if !s.is_finite()
                    || !o.is_finite()
                    || s.min_element() <= 0.0
                    || s.max_element() > 20.0
                    || o.abs().max_element() > 20.0
                {
                    return Err(SimError::Urdf(format!(
                        "link {:?} {name}: box size must be in (0, 20] m and its origin within 20 m",
                        l.name
                    )));
                }
                boxes.push(LinkBox {
                    centre: o,
                    half_extents: s * 0.5,
                });
            }
            total += boxes.len();
            links.push(ModelLink {
                name: l.name.clone(),
                boxes,
            });
        }
        if total == 0 || total > MAX_BOXES {
            return Err(SimError::Urdf(format!(
                "needs 1 to {MAX_BOXES} collision boxes, has {total}"
            )));
        }
        let mut joints = Vec::new();
        for j in &robot.joints {
            if j.parent.link != roots[0].name {
                return Err(SimError::Urdf(format!(
                    "joint {:?}: only joints from the root link {:?} are supported",
                    j.name, roots[0].name
                )));
            }
            let child = order
                .iter()
                .position(|l| l.name == j.child.link)
                .ok_or_else(|| SimError::Urdf(format!("joint {:?}: unknown child link", j.name)))?;
            let origin = Vec3::new(
                j.origin.xyz.0[0] as f32,
                j.origin.xyz.0[1] as f32,
                j.origin.xyz.0[2] as f32,
            );
            let axis = Vec3::new(
                j.axis.xyz.0[0] as f32,
                j.axis.xyz.0[1] as f32,
                j.axis.xyz.0[2] as f32,
            );
            if !origin.is_finite() || !axis.is_finite() || axis.length() < 1e-6 {
                return Err(SimError::Urdf(format!(
                    "joint {:?}: origin and axis must be finite and the axis non-zero",
                    j.name
                )));
            }
            let axis = axis.normalize();
            let (lo, hi) = (j.limit.lower as f32, j.limit.upper as f32);
            let open = if hi.abs() >= lo.abs() { hi } else { lo };
            let kind = match &j.joint_type {
                urdf_rs::JointType::Revolute => JointKind::Revolute,
                urdf_rs::JointType::Prismatic => JointKind::Prismatic,
                urdf_rs::JointType::Fixed => continue,
                other => {
                    return Err(SimError::Urdf(format!(
                        "joint {:?}: type {other:?} is not supported",
                        j.name
                    )));
                }
            };
            if !open.is_finite() || open.abs() > 10.0 {
                return Err(SimError::Urdf(format!(
                    "joint {:?}: limits must be finite and within ±10",
                    j.name
                )));
            }
            joints.push(ModelJoint {
                name: j.name.clone(),
                child,
                kind,
                origin,
                axis,
                open,
            });
        }
        let mut model = ArticulatedModel {
            name: robot.name,
            links,
            joints,
            size_m: Vec3::ONE,
        };
        let (lo, hi) = model.extent(&model.place(Vec3::ONE, 0.0));
        model.size_m = hi - lo;
        Ok(model)
    }

    fn extent(&self, parts: &[PlacedBox]) -> (Vec3, Vec3) {
        parts.iter().fold(
            (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
            |(lo, hi), p| {
                (
                    lo.min(p.centre - p.half_extents),
                    hi.max(p.centre + p.half_extents),
                )
            },
        )
    }

    /// Every box of the model scaled by `scale` with each joint at `openness` (0 closed, 1 open),
    /// in the entity's frame.
    pub fn place(&self, scale: Vec3, openness: f32) -> Vec<PlacedBox> {
        let mut out = Vec::new();
        for (li, link) in self.links.iter().enumerate() {
            let joint = self.joints.iter().find(|j| j.child == li);
            for b in &link.boxes {
                let (centre, rotation) = match joint {
                    None => (b.centre * scale, Quat::IDENTITY),
                    Some(j) => {
                        let (offset, rotation) = j.frame(scale, openness);
                        (offset + rotation * (b.centre * scale), rotation)
                    }
                };
                out.push(PlacedBox {
                    link: li,
                    centre,
                    half_extents: b.half_extents * scale,
                    rotation,
                });
            }
        }
        out
    }

    /// Scale that maps the model onto a piece of `size_m`.
    pub fn scale_for(&self, size_m: Vec3) -> Vec3 {
        size_m / self.size_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fridge() -> ArticulatedModel {
        ArticulatedModel::load(
            &Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/urdf/fridge.urdf"),
        )
        .unwrap()
    }

    #[test]
    fn the_bundled_fridge_loads_with_a_door_on_a_hinge() {
        let m = fridge();
        assert_eq!(m.links.len(), 2);
        assert_eq!(m.joints.len(), 1);
        assert!(
            (m.size_m - Vec3::new(0.75, 1.8, 0.7)).length() < 1e-4,
            "{:?}",
            m.size_m
        );
        let closed = m.place(Vec3::ONE, 0.0);
        let open = m.place(Vec3::ONE, 1.0);
        let door = |parts: &[PlacedBox]| *parts.iter().find(|p| p.link == 1).unwrap();
        assert_eq!(door(&closed).yaw_deg(), 0.0);
        // Open, the door swings out in front of the fridge (+z).
        assert!(door(&open).centre.z > 0.5, "{:?}", door(&open));
        assert!(
            (door(&open).yaw_deg() + 100.27).abs() < 0.1,
            "{}",
            door(&open).yaw_deg()
        );
    }

    #[test]
    fn unsupported_urdf_is_refused_with_the_item_named() {
        let sphere = r#"<robot name="r"><link name="base"><collision name="ball"><geometry><sphere radius="1"/></geometry></collision></link></robot>"#;
        assert!(
            ArticulatedModel::from_urdf(sphere)
                .unwrap_err()
                .to_string()
                .contains("ball")
        );
        assert!(ArticulatedModel::from_urdf("<robot").is_err());
        assert!(ArticulatedModel::from_urdf("").is_err());
        let chained = r#"<robot name="r"><link name="a"><collision><geometry><box size="1 1 1"/></geometry></collision></link>
            <link name="b"><collision><geometry><box size="1 1 1"/></geometry></collision></link>
            <link name="c"><collision><geometry><box size="1 1 1"/></geometry></collision></link>
            <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="1 0 0"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint>
            <joint name="k" type="revolute"><parent link="b"/><child link="c"/><axis xyz="1 0 0"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint></robot>"#;
        assert!(
            ArticulatedModel::from_urdf(chained)
                .unwrap_err()
                .to_string()
                .contains("joint \"k\"")
        );
    }
}
