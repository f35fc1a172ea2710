//! Instructions as the policies read them: token states padded into one batch, with the
//! additive mask that keeps attention off the padding.

use burn::tensor::{Device, Int, Tensor, TensorData};

use super::attention::TokenAttention;
use crate::encoder::LanguageEncoder;

/// A batch of encoded instructions.
#[derive(Clone, Debug)]
pub struct LanguageMemory {
    /// Token states, zero past each instruction's end: `[batch, max_tokens, dim]`.
    pub states: Tensor<3>,
    /// 0 at tokens, a large negative number at padding: `[batch, max_tokens]`.
    pub padding: Tensor<2>,
    /// The attention's keys of the token states, made once per instruction rather than at
    /// every decoder step: `[batch, max_tokens, key_dim]`.
    pub keys: Tensor<3>,
}

/// Encodes token sequences of any lengths (an empty one reads as a single unknown token):
/// sequences of one length go through the encoder together, so no padding enters its LSTM;
/// `attention` makes the keys.
pub fn encode_instructions(
    encoder: &LanguageEncoder,
    attention: &TokenAttention,
    tokens: &[Vec<usize>],
    device: &Device,
) -> LanguageMemory {
    let seqs: Vec<Vec<usize>> = tokens
        .iter()
        .map(|t| if t.is_empty() { vec![0] } else { t.clone() })
        .collect();
    let longest = seqs.iter().map(Vec::len).max().unwrap_or(1);
    let dim = encoder.output_dim();
    let mut rows: Vec<Option<Tensor<3>>> = vec![None; seqs.len()];
    let mut lengths: Vec<usize> = seqs.iter().map(Vec::len).collect();
    lengths.sort_unstable();
    lengths.dedup();
    for len in lengths {
        let members: Vec<usize> = (0..seqs.len()).filter(|&i| seqs[i].len() == len).collect();
        let flat: Vec<i64> = members
            .iter()
            .flat_map(|&i| seqs[i].iter().map(|&t| t as i64))
            .collect();
        let input =
            Tensor::<2, Int>::from_data(TensorData::new(flat, [members.len(), len]), device);
        let (states, _) = encoder.encode(input);
        for (j, &i) in members.iter().enumerate() {
            let row = states.clone().slice([j..j + 1, 0..len, 0..dim]);
            rows[i] = Some(if len < longest {
                Tensor::cat(vec![row, Tensor::zeros([1, longest - len, dim], device)], 1)
            } else {
                row
            });
        }
    }
    let padding: Vec<f32> = seqs
        .iter()
        .flat_map(|s| (0..longest).map(move |k| if k < s.len() { 0.0 } else { -1e9 }))
        .collect();
    let states = Tensor::cat(rows.into_iter().map(|r| r.expect("every row")).collect(), 0);
    LanguageMemory {
        keys: attention.keys(states.clone()),
        states,
        padding: Tensor::from_data(TensorData::new(padding, [seqs.len(), longest]), device),
    }
}
