//! Images: a rendered view's three buffers ([`Frame`]) and the colour-only view an
//! unprivileged agent is given ([`RgbView`]).

use serde::Serialize;

use crate::action::Mask;
use crate::ids::InstanceId;

/// One rendered view: sRGB colour, depth along the viewing direction in metres (0 where nothing
/// was drawn) and instance ids, row-major from the top-left pixel. Depth and instances are
/// ground truth: agents see them only through [`Privileged`](crate::Privileged).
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
    pub instance: Vec<InstanceId>,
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
            instance: vec![InstanceId::NONE; n],
        }
    }

    /// The colour buffer alone.
    pub fn rgb_view(&self) -> RgbView<'_> {
        RgbView {
            width: self.width,
            height: self.height,
            data: &self.rgb,
        }
    }

    /// Pixel count per entity index (`counts[i]` for the episode's entity `i`).
    pub fn entity_pixel_counts(&self, entities: usize) -> Vec<u32> {
        let mut counts = vec![0u32; entities];
        for &id in &self.instance {
            if let Some(i) = id.entity_index()
                && i < entities
            {
                counts[i] += 1;
            }
        }
        counts
    }

    /// The pixels showing entity `i` as a mask (empty when it is not in view): what ALFRED's
    /// agents send with an interaction.
    pub fn entity_mask(&self, i: usize) -> Mask {
        let want = InstanceId::entity(i);
        let bits: Vec<u8> = self.instance.iter().map(|&v| u8::from(v == want)).collect();
        Mask::from_bitmap(&bits, self.width, self.height)
    }
}

/// An sRGB image borrowed from a frame: `width × height × 3` bytes, row-major. Empty (`data`
/// of length 0) when the agent did not ask for a frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RgbView<'a> {
    pub width: u32,
    pub height: u32,
    pub data: &'a [u8],
}

impl RgbView<'_> {
    /// Whether the view holds no pixels.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }
}
