//! One object instance in a frame: its class, a confidence and its pixels.

use hearth_api::Mask;

use super::MaskClass;

/// An instance a perception model found in a frame (or the ground truth's, for the oracle).
#[derive(Clone, Debug, PartialEq)]
pub struct Instance {
    pub class: MaskClass,
    /// Confidence in [0, 1]; 1 for the oracle's instances.
    pub score: f32,
    /// Its pixels over the frame, as ALFRED's agents send them with an interaction.
    pub mask: Mask,
}

impl Instance {
    /// Pixels set.
    pub fn pixels(&self) -> u64 {
        self.mask.runs.iter().map(|r| r[1] as u64).sum()
    }

    /// Mean (x, y) of its pixels, in pixels from the top-left; `None` for an empty mask.
    pub fn centroid(&self) -> Option<(f32, f32)> {
        let w = self.mask.width.max(1) as u64;
        let (mut n, mut sx, mut sy) = (0u64, 0f64, 0f64);
        for &[start, len] in &self.mask.runs {
            for p in start as u64..start as u64 + len as u64 {
                n += 1;
                sx += (p % w) as f64;
                sy += (p / w) as f64;
            }
        }
        (n > 0).then(|| ((sx / n as f64) as f32, (sy / n as f64) as f32))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_centroid_is_the_mean_pixel() {
        // A 2×2 square at (4..6, 1..3) in a 10-wide frame.
        let mut bits = vec![0u8; 10 * 5];
        for (x, y) in [(4, 1), (5, 1), (4, 2), (5, 2)] {
            bits[y * 10 + x] = 1;
        }
        let i = Instance {
            class: MaskClass::from_name("Mug").unwrap(),
            score: 0.9,
            mask: Mask::from_bitmap(&bits, 10, 5),
        };
        assert_eq!(i.pixels(), 4);
        assert_eq!(i.centroid(), Some((4.5, 1.5)));
        let empty = Instance {
            mask: Mask::from_bitmap(&[0; 50], 10, 5),
            ..i
        };
        assert_eq!(empty.centroid(), None);
    }
}
