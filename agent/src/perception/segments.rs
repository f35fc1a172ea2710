//! Instances from a class grid: each connected region (4-neighbours) of cells of one class is an
//! instance, scored by its cells' mean probability and drawn back over the frame.

use hearth_api::Mask;

use super::{Instance, MaskClass};

/// The instances in a grid of class probabilities `probs` (`[classes, side, side]`, each cell's
/// summing to 1) over a `frame_w × frame_h` frame: every region of at least `min_cells` cells
/// whose most likely class is not the background, largest first.
pub fn instances_from_probabilities(
    probs: &[f32],
    side: usize,
    frame_w: usize,
    frame_h: usize,
    min_cells: usize,
) -> Vec<Instance> {
    let cells = side * side;
    let classes = probs.len() / cells.max(1);
    let (label, best) = argmax_cells(probs, classes, cells);
    let mut region = vec![usize::MAX; cells];
    let mut found: Vec<(u8, Vec<usize>, f32)> = Vec::new();
    for start in 0..cells {
        if label[start] == 0 || region[start] != usize::MAX {
            continue;
        }
        let members = flood(&label, &mut region, start, side, found.len());
        let score = members.iter().map(|&c| best[c]).sum::<f32>() / members.len() as f32;
        found.push((label[start], members, score));
    }
    let kept: Vec<usize> = (0..found.len())
        .filter(|&k| found[k].1.len() >= min_cells)
        .collect();
    let mut slot = vec![usize::MAX; found.len()];
    for (j, &k) in kept.iter().enumerate() {
        slot[k] = j;
    }
    let masks = draw_all(&region, &slot, kept.len(), side, frame_w, frame_h);
    let mut instances: Vec<Instance> = kept
        .iter()
        .zip(masks)
        .filter_map(|(&k, mask)| {
            let (class, _, score) = &found[k];
            let class = MaskClass::from_index(*class as usize)?;
            Some(Instance {
                class,
                score: *score,
                mask,
            })
        })
        .collect();
    instances.sort_by(|a, b| b.pixels().cmp(&a.pixels()));
    instances
}

/// Each cell's most likely class and its probability.
fn argmax_cells(probs: &[f32], classes: usize, cells: usize) -> (Vec<u8>, Vec<f32>) {
    let mut label = vec![0u8; cells];
    let mut best = vec![f32::MIN; cells];
    for k in 0..classes {
        let plane = &probs[k * cells..(k + 1) * cells];
        for c in 0..cells {
            if plane[c] > best[c] {
                best[c] = plane[c];
                label[c] = k as u8;
            }
        }
    }
    (label, best)
}

/// Marks the region of `start`'s class around it as `id` in `region`; its cells.
fn flood(label: &[u8], region: &mut [usize], start: usize, side: usize, id: usize) -> Vec<usize> {
    let class = label[start];
    let mut members = vec![start];
    region[start] = id;
    let mut next = 0;
    while next < members.len() {
        let c = members[next];
        next += 1;
        let (y, x) = (c / side, c % side);
        let neighbours = [
            (y > 0).then(|| c - side),
            (y + 1 < side).then(|| c + side),
            (x > 0).then(|| c - 1),
            (x + 1 < side).then(|| c + 1),
        ];
        for n in neighbours.into_iter().flatten() {
            if label[n] == class && region[n] == usize::MAX {
                region[n] = id;
                members.push(n);
            }
        }
    }
    members
}

/// The masks of the kept regions over the frame, in one pass: pixel runs go to the region of
/// their grid cell (`slot[region]`, `usize::MAX` for regions left out).
fn draw_all(
    region: &[usize],
    slot: &[usize],
    kept: usize,
    side: usize,
    w: usize,
    h: usize,
) -> Vec<Mask> {
    let mut runs: Vec<Vec<[u32; 2]>> = vec![Vec::new(); kept];
    let owner = |r: usize| {
        let id = region[r];
        if id == usize::MAX {
            usize::MAX
        } else {
            slot[id]
        }
    };
    for y in 0..h {
        let row = (y * side / h).min(side - 1);
        let mut x = 0;
        while x < w {
            let col = (x * side / w).min(side - 1);
            // The pixels of this grid cell along the row: x .. the next cell's first pixel.
            let end = ((col + 1) * w).div_ceil(side).min(w).max(x + 1);
            let j = owner(row * side + col);
            if j != usize::MAX {
                let start = (y * w + x) as u32;
                let len = (end - x) as u32;
                match runs[j].last_mut() {
                    Some(last) if last[0] + last[1] == start => last[1] += len,
                    _ => runs[j].push([start, len]),
                }
            }
            x = end;
        }
    }
    runs.into_iter()
        .map(|runs| Mask {
            width: w as u32,
            height: h as u32,
            runs,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two regions of one class apart, one of another class, and a lone cell too small.
    #[test]
    fn regions_of_one_class_are_separate_instances_with_their_mean_score() {
        let side = 4;
        let classes = 3;
        let labels = [
            1, 1, 0, 2, //
            1, 0, 0, 2, //
            0, 0, 0, 0, //
            1, 0, 0, 0,
        ];
        let mut probs = vec![0.0f32; classes * side * side];
        for (c, &l) in labels.iter().enumerate() {
            probs[l * side * side + c] = if c == 0 { 0.6 } else { 0.9 };
            probs[((l + 1) % classes) * side * side + c] = 1.0 - probs[l * side * side + c];
        }
        let found = instances_from_probabilities(&probs, side, 8, 8, 2);
        assert_eq!(found.len(), 2, "the lone cell is dropped: {found:?}");
        assert_eq!(found[0].class.index(), 1);
        assert_eq!(found[0].pixels(), 3 * 4, "three cells of 2×2 pixels");
        assert!((found[0].score - (0.6 + 0.9 + 0.9) / 3.0).abs() < 1e-6);
        assert_eq!(found[1].class.index(), 2);
        assert_eq!(found[1].centroid(), Some((6.5, 1.5)));
    }
}
