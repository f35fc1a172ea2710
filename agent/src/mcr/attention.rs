//! Scaled dot-product attention over an instruction's tokens, queried by the decoder's
//! previous hidden state (MCR-Agent's `ScaledDotAttn`).

use burn::config::Config;
use burn::module::Module;
use burn::nn::{Linear, LinearConfig};
use burn::tensor::activation::softmax;
use burn::tensor::{Device, Tensor};

use super::language::LanguageMemory;
use crate::linear::linear;

/// Sizes of the attention.
#[derive(Config, Debug)]
pub struct TokenAttentionConfig {
    /// Width of a token state.
    pub value_dim: usize,
    /// Width of the query (the decoder's hidden state).
    pub query_dim: usize,
    /// Width keys and queries are projected to. Default: 128.
    #[config(default = 128)]
    pub key_dim: usize,
}

/// Keys from the tokens, a query from the hidden state, softmax over the tokens.
#[derive(Module, Debug)]
pub struct TokenAttention {
    key: Linear,
    query: Linear,
    key_dim: usize,
}

impl TokenAttentionConfig {
    /// A fresh attention on `device`.
    pub fn init(&self, device: &Device) -> TokenAttention {
        TokenAttention {
            key: LinearConfig::new(self.value_dim, self.key_dim).init(device),
            query: LinearConfig::new(self.query_dim, self.key_dim).init(device),
            key_dim: self.key_dim,
        }
    }
}

impl TokenAttention {
    /// The keys of token states, computed once per instruction ([`LanguageMemory::keys`]).
    ///
    /// # Shapes
    ///
    /// - states: `[batch, tokens, value_dim]`
    /// - output: `[batch, tokens, key_dim]`
    pub fn keys(&self, states: Tensor<3>) -> Tensor<3> {
        self.key.forward(states)
    }

    /// The tokens' states weighted by their relevance to `query`.
    ///
    /// # Shapes
    ///
    /// - memory: states `[batch, tokens, value_dim]`, keys `[batch, tokens, key_dim]`, padding
    ///   `[batch, tokens]`
    /// - query: `[batch, query_dim]`
    /// - output: `[batch, value_dim]`
    pub fn forward(&self, memory: &LanguageMemory, query: Tensor<2>) -> Tensor<2> {
        let [batch, tokens, dim] = memory.states.dims();
        let q = linear(&self.query, query).reshape([batch, self.key_dim, 1]);
        let scores = memory.keys.clone().matmul(q).reshape([batch, tokens])
            / (self.key_dim as f32).sqrt()
            + memory.padding.clone();
        let weights = softmax(scores, 1).reshape([batch, tokens, 1]);
        (memory.states.clone() * weights)
            .sum_dim(1)
            .reshape([batch, dim])
    }
}
