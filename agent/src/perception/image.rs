//! Frames as network inputs: area-averaged resizing of colour frames and label maps, and the
//! normalisation the networks see.

/// Mean and spread the networks' inputs are normalised by (`(v / 255 − MEAN) / STD`).
const MEAN: f32 = 0.5;
const STD: f32 = 0.25;

/// For each output index `o` of `out` samples spanning `n` inputs, the input indices it covers
/// and each one's share of it (area weights summing to 1).
fn area_weights(n: usize, out: usize) -> Vec<Vec<(usize, f32)>> {
    let scale = n as f64 / out as f64;
    (0..out)
        .map(|o| {
            let (lo, hi) = (o as f64 * scale, (o + 1) as f64 * scale);
            let mut w = Vec::new();
            let mut i = lo.floor() as usize;
            while (i as f64) < hi && i < n {
                let cover = (hi.min(i as f64 + 1.0) - lo.max(i as f64)) / scale;
                if cover > 0.0 {
                    w.push((i, cover as f32));
                }
                i += 1;
            }
            w
        })
        .collect()
}

/// Resizes an sRGB frame (`h × w × 3` bytes, row-major) to `side × side` by area averaging:
/// channel-major bytes (`3 × side × side`). Rows first (each input row converted to floats
/// once, an output column's taps for the three channels together), into channel planes; then
/// columns, a whole output row at a time. Each value adds its taps in order from zero, so the
/// bytes are those of the plain per-value sums (1.6-1.7x faster than those, measured back to
/// back on 300-pixel frames; `benches/perception.rs`).
pub fn resize_rgb(rgb: &[u8], w: usize, h: usize, side: usize) -> Vec<u8> {
    let (wx, wy) = (area_weights(w, side), area_weights(h, side));
    let plane = h * side;
    let mut rows = vec![0.0f32; 3 * plane];
    let mut line = vec![0.0f32; w * 3];
    for y in 0..h {
        for (f, &v) in line.iter_mut().zip(&rgb[y * w * 3..(y + 1) * w * 3]) {
            *f = v as f32;
        }
        for (ox, taps) in wx.iter().enumerate() {
            let mut sum = [0.0f32; 3];
            for &(x, a) in taps {
                let px = &line[x * 3..x * 3 + 3];
                sum[0] += a * px[0];
                sum[1] += a * px[1];
                sum[2] += a * px[2];
            }
            for (c, s) in sum.into_iter().enumerate() {
                rows[c * plane + y * side + ox] = s;
            }
        }
    }
    let mut out = vec![0u8; 3 * side * side];
    let mut acc = vec![0.0f32; side];
    for (c, channel) in rows.chunks_exact(plane).enumerate() {
        for (oy, taps) in wy.iter().enumerate() {
            acc.fill(0.0);
            for &(y, a) in taps {
                for (s, &v) in acc.iter_mut().zip(&channel[y * side..(y + 1) * side]) {
                    *s += a * v;
                }
            }
            let dst = &mut out[(c * side + oy) * side..(c * side + oy + 1) * side];
            for (d, &v) in dst.iter_mut().zip(&acc) {
                *d = v.round().clamp(0.0, 255.0) as u8;
            }
        }
    }
    out
}

/// Channel-major bytes as the networks' normalised inputs.
pub fn normalise(bytes: &[u8]) -> Vec<f32> {
    bytes
        .iter()
        .map(|&v| (v as f32 / 255.0 - MEAN) / STD)
        .collect()
}

/// The label at the centre of each cell of a `side × side` grid over an `h × w` label map.
pub fn resize_labels_nearest(labels: &[u8], w: usize, h: usize, side: usize) -> Vec<u8> {
    let mut out = vec![0u8; side * side];
    for oy in 0..side {
        let y = ((oy * 2 + 1) * h / (2 * side)).min(h - 1);
        for ox in 0..side {
            let x = ((ox * 2 + 1) * w / (2 * side)).min(w - 1);
            out[oy * side + ox] = labels[y * w + x];
        }
    }
    out
}

/// How each cell of the mask model's grid is labelled from the frame's class map.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum CellLabels {
    /// The class at the cell's centre: an object thinner than a cell may label no cell at
    /// all (21% of the valid_unseen objects under 100 pixels at 72 × 72 cells).
    Centre,
    /// Among the objects covering at least `min_share` of the cell, the one with the fewest
    /// pixels in the frame; the cell's most common class where none does. A fork lying on a
    /// counter top labels the cells it crosses, not the counter top.
    SmallFirst {
        /// Share of the cell an object must cover, 0..1.
        min_share: f32,
    },
}

impl CellLabels {
    /// The labels of a `side × side` grid over an `h × w` class map.
    pub fn resize(self, labels: &[u8], w: usize, h: usize, side: usize) -> Vec<u8> {
        match self {
            CellLabels::Centre => resize_labels_nearest(labels, w, h, side),
            CellLabels::SmallFirst { min_share } => {
                resize_labels_small_first(labels, w, h, side, min_share)
            }
        }
    }
}

/// [`CellLabels::SmallFirst`]'s labels of a `side × side` grid over an `h × w` class map.
pub fn resize_labels_small_first(
    labels: &[u8],
    w: usize,
    h: usize,
    side: usize,
    min_share: f32,
) -> Vec<u8> {
    let mut frame_area = [0u32; 256];
    for &l in labels {
        frame_area[l as usize] += 1;
    }
    let mut counts = vec![[0u16; 256]; side * side];
    let mut cell_area = vec![0u32; side * side];
    for y in 0..h {
        for x in 0..w {
            let (r, c) = cell_of(x, y, w, h, side);
            let l = labels[y * w + x] as usize;
            counts[r * side + c][l] = counts[r * side + c][l].saturating_add(1);
            cell_area[r * side + c] += 1;
        }
    }
    counts
        .iter()
        .zip(&cell_area)
        .map(|(n, &area)| {
            let needed = min_share * area as f32;
            let small = (1..256)
                .filter(|&k| n[k] > 0 && n[k] as f32 >= needed)
                .min_by_key(|&k| (frame_area[k], k));
            small.unwrap_or_else(|| (0..256).max_by_key(|&k| (n[k], 255 - k)).unwrap_or(0)) as u8
        })
        .collect()
}

/// The `side × side` cell of each pixel of an `h × w` frame: `(row, column)`.
pub fn cell_of(x: usize, y: usize, w: usize, h: usize, side: usize) -> (usize, usize) {
    ((y * side / h).min(side - 1), (x * side / w).min(side - 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn area_resizing_keeps_flat_colour_and_averages_halves() {
        let (w, h) = (10, 6);
        let mut rgb = vec![0u8; w * h * 3];
        for y in 0..h {
            for x in 0..w {
                let v = if x < 5 { 200 } else { 100 };
                rgb[(y * w + x) * 3..][..3].copy_from_slice(&[v, 50, 7]);
            }
        }
        let out = resize_rgb(&rgb, w, h, 2);
        // Red: left column 200, right 100; green and blue flat.
        assert_eq!(&out[0..4], &[200, 100, 200, 100]);
        assert!(out[4..8].iter().all(|&v| v == 50));
        assert!(out[8..12].iter().all(|&v| v == 7));
        let odd = resize_rgb(&rgb, w, h, 3);
        assert_eq!(
            odd[1], 150,
            "the middle column straddles both halves equally"
        );
    }

    /// The per-value sums `resize_rgb` reorganises: every tap of a value, in order.
    fn resize_rgb_per_value(rgb: &[u8], w: usize, h: usize, side: usize) -> Vec<u8> {
        let (wx, wy) = (area_weights(w, side), area_weights(h, side));
        let mut rows = vec![0.0f32; h * side * 3];
        for y in 0..h {
            for (ox, taps) in wx.iter().enumerate() {
                for c in 0..3 {
                    rows[(y * side + ox) * 3 + c] = taps
                        .iter()
                        .map(|&(x, a)| a * rgb[(y * w + x) * 3 + c] as f32)
                        .sum();
                }
            }
        }
        let mut out = vec![0u8; 3 * side * side];
        for (oy, taps) in wy.iter().enumerate() {
            for ox in 0..side {
                for c in 0..3 {
                    let v: f32 = taps
                        .iter()
                        .map(|&(y, a)| a * rows[(y * side + ox) * 3 + c])
                        .sum();
                    out[(c * side + oy) * side + ox] = v.round().clamp(0.0, 255.0) as u8;
                }
            }
        }
        out
    }

    #[test]
    fn area_resizing_gives_the_bytes_of_the_per_value_sums() {
        let mut state = 0x2545_F491_4F6C_DD1Du64;
        for (w, h, side) in [(300, 300, 112), (300, 300, 288), (300, 200, 144), (7, 9, 4)] {
            let rgb: Vec<u8> = (0..w * h * 3)
                .map(|_| {
                    state ^= state << 13;
                    state ^= state >> 7;
                    state ^= state << 17;
                    (state >> 56) as u8
                })
                .collect();
            assert_eq!(
                resize_rgb(&rgb, w, h, side),
                resize_rgb_per_value(&rgb, w, h, side),
                "{w}x{h} to {side}"
            );
        }
    }

    #[test]
    fn small_first_labels_keep_a_thin_object_centre_sampling_misses() {
        // An 8×8 map, 2×2 cells of 4×4: a counter top (3) everywhere, a one-pixel-wide fork
        // (9) down column 0, and a wide cloth (5) over the right half's bottom cell.
        let (w, h) = (8, 8);
        let mut labels = vec![3u8; w * h];
        for y in 0..h {
            labels[y * w] = 9;
        }
        for y in 4..8 {
            for x in 4..8 {
                labels[y * w + x] = 5;
            }
        }
        assert_eq!(resize_labels_nearest(&labels, w, h, 2), vec![3, 3, 3, 5]);
        let small = resize_labels_small_first(&labels, w, h, 2, 0.25);
        assert_eq!(
            small,
            vec![9, 3, 9, 5],
            "the fork covers 25% of the left cells"
        );
        let strict = resize_labels_small_first(&labels, w, h, 2, 0.3);
        assert_eq!(strict, vec![3, 3, 3, 5], "below the share: the majority");
        assert_eq!(
            CellLabels::Centre.resize(&labels, w, h, 2),
            vec![3, 3, 3, 5]
        );
    }

    #[test]
    fn nearest_labels_read_each_cells_centre() {
        let labels: Vec<u8> = (0..16).collect();
        assert_eq!(resize_labels_nearest(&labels, 4, 4, 2), vec![5, 7, 13, 15]);
        assert_eq!(cell_of(3, 0, 4, 4, 2), (0, 1));
    }
}
