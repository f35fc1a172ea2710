//! Language-guided dynamic filters (MOCA's and MCR-Agent's `DynamicConvLayer`): the attended
//! instruction makes a few unit-length filters, and each view's feature map is read through
//! them, one attention value per cell and filter.

use burn::config::Config;
use burn::module::Module;
use burn::nn::{Linear, LinearConfig};
use burn::tensor::activation::tanh;
use burn::tensor::{Device, Tensor};

use crate::linear::linear;

/// Sizes of the filters.
#[derive(Config, Debug)]
pub struct DynamicFiltersConfig {
    /// Width of the language vector the filters are made from.
    pub lang_dim: usize,
    /// Channels of the feature maps.
    pub channels: usize,
    /// Filters per step. Default: 3 (as MOCA).
    #[config(default = 3)]
    pub filters: usize,
}

/// One linear map per filter, language → channels.
#[derive(Module, Debug)]
pub struct DynamicFilters {
    heads: Vec<Linear>,
    channels: usize,
}

impl DynamicFiltersConfig {
    /// Fresh filters on `device`.
    pub fn init(&self, device: &Device) -> DynamicFilters {
        DynamicFilters {
            heads: (0..self.filters)
                .map(|_| LinearConfig::new(self.lang_dim, self.channels).init(device))
                .collect(),
            channels: self.channels,
        }
    }
}

impl DynamicFilters {
    /// The filters' responses at every cell of every view, flattened.
    ///
    /// # Shapes
    ///
    /// - lang: `[batch, lang_dim]`
    /// - cells: `[batch, views * cells, channels]` (channels last)
    /// - output: `[batch, views * cells * filters]`
    pub fn forward(&self, lang: Tensor<2>, cells: Tensor<3>) -> Tensor<2> {
        let [batch, n, _] = cells.dims();
        let filters: Vec<Tensor<2>> = self
            .heads
            .iter()
            .map(|h| tanh(linear(h, lang.clone())))
            .collect();
        let k = filters.len();
        let f = Tensor::stack::<3>(filters, 1); // [b, k, c]
        let norm = (f.clone() * f.clone()).sum_dim(2).sqrt() + 1e-6;
        let f = f / norm;
        let response = cells.matmul(f.swap_dims(1, 2)) / (self.channels as f32).sqrt();
        response.reshape([batch, n * k])
    }
}
