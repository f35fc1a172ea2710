//! Which scene an episode is in: a bundled file or a generated floor plan.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::room::RoomType;

/// One scene of a split.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum SceneRef {
    /// A file beside the manifest, e.g. `File("kitchen_1.ron")`.
    File(String),
    /// A generated floor plan and layout: `Generated(room: Kitchen, seed: 12, variant: 0)`.
    Generated {
        room: RoomType,
        seed: u64,
        #[serde(default)]
        variant: u64,
    },
}

impl SceneRef {
    /// The floor plan this layout belongs to (files are their own floor plan).
    pub fn floor_plan(&self) -> SceneRef {
        match self {
            SceneRef::Generated { room, seed, .. } => SceneRef::Generated {
                room: *room,
                seed: *seed,
                variant: 0,
            },
            other => other.clone(),
        }
    }

    /// A short readable name: the file stem or `gen_kitchen_12[_v1]`.
    pub fn name(&self) -> String {
        match self {
            SceneRef::File(f) => Path::new(f)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
            SceneRef::Generated {
                room,
                seed,
                variant: 0,
            } => format!("gen_{}_{seed}", room.slug()),
            SceneRef::Generated {
                room,
                seed,
                variant,
            } => format!("gen_{}_{seed}_v{variant}", room.slug()),
        }
    }
}
