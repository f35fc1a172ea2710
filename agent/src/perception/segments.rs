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

/// The low-score instances of the classes that have none in `found`: for each such class, the
/// regions (4-neighbours, at least `min_cells`) of cells where its probability reaches
/// `threshold`, though another class is likelier there, scored by that probability's mean.
/// These are the low-confidence detections a Mask R-CNN reports beside its sure ones (ALFRED's
/// agents keep every detection above a score of 0.05): an object a class-per-cell labelling
/// never names, such as a knife lying on a counter top, is still found when asked for.
pub fn weak_instances(
    probs: &[f32],
    side: usize,
    frame: (usize, usize),
    found: &[Instance],
    threshold: f32,
    min_cells: usize,
) -> Vec<Instance> {
    let cells = side * side;
    let classes = probs.len() / cells.max(1);
    let mut weak = Vec::new();
    for k in 1..classes {
        if found.iter().any(|i| i.class.index() == k) {
            continue;
        }
        let plane = &probs[k * cells..(k + 1) * cells];
        if !plane.iter().any(|&p| p >= threshold) {
            continue;
        }
        let Some(class) = MaskClass::from_index(k) else {
            continue;
        };
        let label: Vec<u8> = plane.iter().map(|&p| u8::from(p >= threshold)).collect();
        let mut region = vec![usize::MAX; cells];
        let mut regions: Vec<(Vec<usize>, f32)> = Vec::new();
        for start in 0..cells {
            if label[start] == 0 || region[start] != usize::MAX {
                continue;
            }
            let members = flood(&label, &mut region, start, side, regions.len());
            let score = members.iter().map(|&c| plane[c]).sum::<f32>() / members.len() as f32;
            regions.push((members, score));
        }
        let mut slot = vec![usize::MAX; regions.len()];
        let mut kept = 0;
        for (r, (members, _)) in regions.iter().enumerate() {
            if members.len() >= min_cells {
                slot[r] = kept;
                kept += 1;
            }
        }
        let masks = draw_all(&region, &slot, kept, side, frame.0, frame.1);
        let scores = regions
            .iter()
            .filter(|(m, _)| m.len() >= min_cells)
            .map(|(_, s)| *s);
        weak.extend(
            scores
                .zip(masks)
                .map(|(score, mask)| Instance { class, score, mask }),
        );
    }
    weak
}

/// Whether `instances_from_probabilities` and then `weak_instances` (at `weak`, when given) of
/// the softmax of `logits` (`[classes, side, side]`) would report an instance of `class`: the
/// same answer bit for bit, without the softmax of every cell. A cell can take `class` as its
/// likeliest only where its logit is within [`TIE_MARGIN`] of the cell's largest, and reach a
/// probability `t` only where it is within `ln t` of it (the largest's exponential is 1, so
/// the softmax's sum is at least 1): only those cells get their softmax, in the same order of
/// operations as the whole grid's.
pub fn class_present(
    logits: &[f32],
    side: usize,
    class: MaskClass,
    min_cells: usize,
    weak: Option<f32>,
) -> bool {
    let cells = side * side;
    let classes = logits.len() / cells.max(1);
    let k = class.index();
    if k == 0 || k >= classes {
        return false;
    }
    let mut max = vec![f32::NEG_INFINITY; cells];
    for plane in logits.chunks_exact(cells).take(classes) {
        for (m, &v) in max.iter_mut().zip(plane) {
            *m = m.max(v);
        }
    }
    let margin = weak.map_or(TIE_MARGIN, |t| {
        if t > 0.0 {
            TIE_MARGIN.max(LN_MARGIN - t.ln())
        } else {
            f32::INFINITY
        }
    });
    let plane = &logits[k * cells..(k + 1) * cells];
    let mut likeliest = vec![0u8; cells];
    let mut reaches = vec![0u8; cells];
    for c in (0..cells).filter(|&c| plane[c] >= max[c] - margin) {
        let probs = cell_softmax(logits, cells, classes, c, max[c]);
        let mut best = (0, f32::MIN);
        for (j, &p) in probs.iter().enumerate() {
            if p > best.1 {
                best = (j, p);
            }
        }
        likeliest[c] = u8::from(best.0 == k);
        reaches[c] = u8::from(weak.is_some_and(|t| probs[k] >= t));
    }
    let large_region = |label: &[u8]| {
        let mut region = vec![usize::MAX; cells];
        (0..cells).any(|start| {
            label[start] == 1
                && region[start] == usize::MAX
                && flood(label, &mut region, start, side, start).len() >= min_cells
        })
    };
    large_region(&likeliest) || (weak.is_some() && large_region(&reaches))
}

/// How far below a cell's largest logit another may lie and still tie it after the softmax:
/// 10⁻³ is a thousand times more than rounding can close.
const TIE_MARGIN: f32 = 1e-3;

/// The same slack on `ln t` for the probability threshold.
const LN_MARGIN: f32 = 0.01;

/// One cell's softmax as the whole grid's computes it: exponentials of the logits less the
/// cell's largest, summed in class order, each divided by the sum.
fn cell_softmax(logits: &[f32], cells: usize, classes: usize, c: usize, max: f32) -> Vec<f32> {
    let mut e: Vec<f32> = (0..classes)
        .map(|j| (logits[j * cells + c] - max).exp())
        .collect();
    let mut sum = 0.0f32;
    for &v in &e {
        sum += v;
    }
    e.iter_mut().for_each(|v| *v /= sum);
    e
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
/// their grid cell (`slot[region]`, `usize::MAX` for regions left out). Rows of the grid that
/// hold no kept region are skipped, and each row walks the grid columns' pixel spans, found
/// once: a weak class's few cells cost a few rows, not the frame.
fn draw_all(
    region: &[usize],
    slot: &[usize],
    kept: usize,
    side: usize,
    w: usize,
    h: usize,
) -> Vec<Mask> {
    if kept == 0 {
        return Vec::new();
    }
    let mut runs: Vec<Vec<[u32; 2]>> = vec![Vec::new(); kept];
    let owner = |r: usize| {
        let id = region[r];
        if id == usize::MAX {
            usize::MAX
        } else {
            slot[id]
        }
    };
    let used: Vec<bool> = (0..side)
        .map(|row| (0..side).any(|col| owner(row * side + col) != usize::MAX))
        .collect();
    let spans = column_spans(side, w);
    for y in 0..h {
        let row = (y * side / h).min(side - 1);
        if !used[row] {
            continue;
        }
        for &(x, end, col) in &spans {
            let j = owner(row * side + col);
            if j != usize::MAX {
                let start = (y * w + x) as u32;
                let len = (end - x) as u32;
                match runs[j].last_mut() {
                    Some(last) if last[0] + last[1] == start => last[1] += len,
                    _ => runs[j].push([start, len]),
                }
            }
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

/// The pixels of each grid column along a frame row of `w` pixels: (first, one past the last,
/// column), left to right.
fn column_spans(side: usize, w: usize) -> Vec<(usize, usize, usize)> {
    let mut spans = Vec::with_capacity(side);
    let mut x = 0;
    while x < w {
        let col = (x * side / w).min(side - 1);
        let end = ((col + 1) * w).div_ceil(side).min(w).max(x + 1);
        spans.push((x, end, col));
        x = end;
    }
    spans
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The walk `draw_all` shortens: every cell of every pixel row.
    fn draw_all_walking_every_cell(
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

    #[test]
    fn masks_skipping_empty_rows_are_those_of_the_walk_over_every_cell() {
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = |n: u64| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % n) as usize
        };
        for (side, w, h) in [(72, 300, 300), (36, 300, 300), (5, 7, 9), (8, 300, 200)] {
            for regions in [0usize, 1, 3, 40] {
                // Mostly unowned cells, a few in random regions, some of those left out.
                let region: Vec<usize> = (0..side * side)
                    .map(|_| {
                        if next(10) < 8 || regions == 0 {
                            usize::MAX
                        } else {
                            next(regions as u64)
                        }
                    })
                    .collect();
                let mut kept = 0;
                let slot: Vec<usize> = (0..regions)
                    .map(|_| {
                        if next(3) == 0 {
                            usize::MAX
                        } else {
                            kept += 1;
                            kept - 1
                        }
                    })
                    .collect();
                let fast = draw_all(&region, &slot, kept, side, w, h);
                let walk = draw_all_walking_every_cell(&region, &slot, kept, side, w, h);
                let runs = |m: &[Mask]| m.iter().map(|m| m.runs.clone()).collect::<Vec<_>>();
                assert_eq!(
                    runs(&fast),
                    runs(&walk),
                    "{side} cells over {w}x{h}, {regions} regions"
                );
            }
        }
    }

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

    /// A class that is never the likeliest in any cell is found where its probability reaches
    /// the threshold, scored by it; a class that has its own region gets no weak one.
    #[test]
    fn a_class_second_everywhere_is_found_where_its_probability_reaches_the_threshold() {
        let side = 3;
        let cells = side * side;
        let mut probs = vec![0.0f32; 3 * cells];
        // Class 1 is likeliest in the top row; class 2 is second in the left column.
        for c in 0..cells {
            let (y, x) = (c / side, c % side);
            probs[cells + c] = if y == 0 { 0.7 } else { 0.0 };
            probs[2 * cells + c] = if x == 0 { 0.3 } else { 0.05 };
            probs[c] = 1.0 - probs[cells + c] - probs[2 * cells + c];
        }
        let found = instances_from_probabilities(&probs, side, 3, 3, 1);
        assert!(found.iter().all(|i| i.class.index() != 2), "{found:?}");
        let weak = weak_instances(&probs, side, (3, 3), &found, 0.2, 2);
        assert_eq!(weak.len(), 1, "{weak:?}");
        assert_eq!(weak[0].class.index(), 2);
        assert_eq!(weak[0].pixels(), 3, "the left column");
        assert!((weak[0].score - 0.3).abs() < 1e-6);
        assert!(weak_instances(&probs, side, (3, 3), &found, 0.35, 2).is_empty());
    }
}
