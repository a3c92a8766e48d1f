//! Dropout with PyTorch's semantics: during training each element is zeroed with probability
//! `p` and the rest are scaled by `1 / (1 − p)`; at inference it is the identity.
//!
//! Active only in a training pass, which the caller names explicitly ([`training`], not read from
//! the device as `burn::nn::Dropout` does); the mask comes from that pass's dropout stream
//! (SplitMix64, per thread: `fused::mask`).

use burn::module::Module;
use burn::tensor::Tensor;

pub use crate::fused::training;

#[derive(Module, Debug)]
pub struct Dropout {
    pub prob: f64,
}

impl Dropout {
    /// `prob` in `[0, 1)`; validated with the rest of the model config.
    pub fn new(prob: f64) -> Self {
        Self { prob }
    }

    pub fn forward<const D: usize>(&self, x: Tensor<D>) -> Tensor<D> {
        crate::fused::dropout(x, self.prob)
    }
}
