//! The three buffers a render produces, and what they say about visibility.

use serde::Serialize;

/// Instance id of pixels that show nothing (outside every room).
pub const NO_INSTANCE: u32 = 0;
/// Instance ids at and above this mark walls, floors and ceilings.
pub const STRUCTURE_INSTANCE: u32 = 0x8000_0000;

/// The instance id drawn for `scene.entities[i]`.
pub fn entity_instance(i: usize) -> u32 {
    i as u32 + 1
}

/// The entity index behind an instance id, if it is one.
pub fn instance_entity(id: u32) -> Option<usize> {
    (id != NO_INSTANCE && id < STRUCTURE_INSTANCE).then(|| id as usize - 1)
}

/// One rendered view: sRGB colour, depth along the viewing direction in metres (0 where nothing
/// was drawn) and instance ids, row-major from the top-left pixel.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Frame {
    pub width: u32,
    pub height: u32,
    /// 3 bytes per pixel.
    #[serde(skip)]
    pub rgb: Vec<u8>,
    #[serde(skip)]
    pub depth_m: Vec<f32>,
    #[serde(skip)]
    pub instance: Vec<u32>,
}

impl Frame {
    /// A frame of the given size showing nothing.
    pub fn empty(width: u32, height: u32) -> Frame {
        let n = (width * height) as usize;
        Frame {
            width,
            height,
            rgb: vec![0; n * 3],
            depth_m: vec![0.0; n],
            instance: vec![NO_INSTANCE; n],
        }
    }

    /// Pixel count per entity index (`counts[i]` for `scene.entities[i]`).
    pub fn entity_pixel_counts(&self, entities: usize) -> Vec<u32> {
        let mut counts = vec![0u32; entities];
        for &id in &self.instance {
            if let Some(i) = instance_entity(id)
                && i < entities
            {
                counts[i] += 1;
            }
        }
        counts
    }
}
