//! What a step returns: success, an error message, and the world's metadata (AI2-THOR's).

use glam::Vec3;
use serde::{Deserialize, Serialize};

use crate::action::Action;
use crate::ids::ObjectId;
use crate::state::ObjectState;

/// The agent's part of the metadata.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AgentMetadata {
    /// Body position (x, y, z), metres; y is the body centre as ALFRED reports it.
    pub position: Vec3,
    /// Heading, degrees clockwise from +z.
    pub rotation_deg: f32,
    /// Camera pitch, degrees, positive down.
    pub horizon_deg: f32,
    /// Camera position, metres.
    pub camera_position: Vec3,
}

/// One object's part of the metadata.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObjectMetadata {
    /// Stable id, e.g. `Mug_3`.
    pub id: ObjectId,
    /// Catalogue type name.
    #[serde(rename = "type")]
    pub object_type: String,
    /// Centre of the bounding box's bottom face, metres.
    pub position: Vec3,
    /// Yaw, degrees.
    pub rotation_deg: f32,
    /// Bounding-box size, metres.
    pub size_m: Vec3,
    /// Distance from the camera to the nearest point of the object's box, metres.
    pub distance_m: f32,
    /// Visible as AI2-THOR defines it: at least `min_visible_pixels` pixels in the instance mask
    /// and within the visibility distance. `None` when rendering is off.
    pub visible: Option<bool>,
    pub pickupable: bool,
    pub receptacle: bool,
    pub openable: bool,
    pub toggleable: bool,
    pub sliceable: bool,
    /// Current states.
    pub state: ObjectState,
    /// Receptacles the object rests in or on, nearest first.
    pub parent_receptacles: Vec<ObjectId>,
    /// For receptacles, the objects resting directly in or on it.
    pub receptacle_object_ids: Vec<ObjectId>,
}

/// The world as one step leaves it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Metadata {
    /// Scene name.
    pub scene: String,
    /// Steps taken since reset.
    pub step: u64,
    pub agent: AgentMetadata,
    /// The object in the agent's hand.
    pub held_object: Option<ObjectId>,
    /// Every object and piece of furniture, in scene order.
    pub objects: Vec<ObjectMetadata>,
}

/// The result of one step of the environment (`sim::Env::step`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepResult {
    /// The action taken.
    pub action: Action,
    /// Whether it succeeded.
    pub success: bool,
    /// Why it failed, as a sentence (AI2-THOR's `errorMessage`).
    pub error: Option<String>,
    pub metadata: Metadata,
}
