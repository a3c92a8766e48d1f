//! Dropout with PyTorch's semantics: during training each element is zeroed with probability
//! `p` and the rest are scaled by `1 / (1 − p)`; at inference it is the identity.
//!
//! Same contract as `burn::nn::Dropout` (active only on an autodiff device), but the mask comes
//! from the dropout stream of `fused::mask` (SplitMix64, per thread, scoped by [`with_seed`]).

use burn::module::Module;
use burn::tensor::Tensor;

pub use crate::fused::with_seed;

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
