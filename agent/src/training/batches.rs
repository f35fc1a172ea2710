//! Length-bucketed batches in a seeded order.

use std::collections::BTreeMap;

use crate::rng::SplitMix;

/// Batches of indices with equal sequence lengths, at most `size` each, in a seeded order.
pub(crate) fn buckets(ids: &[Vec<usize>], size: usize, seed: u64) -> Vec<Vec<usize>> {
    let mut by_len: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for (i, s) in ids.iter().enumerate() {
        by_len.entry(s.len()).or_default().push(i);
    }
    let mut rng = SplitMix(seed);
    let mut batches = Vec::new();
    for (_, mut members) in by_len {
        rng.shuffle(&mut members);
        batches.extend(members.chunks(size.max(1)).map(<[usize]>::to_vec));
    }
    rng.shuffle(&mut batches);
    batches
}
