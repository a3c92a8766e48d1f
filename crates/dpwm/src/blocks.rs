//! Blocks shared by the baselines (ADM's and MoSim's residual MLPs).

use burn::module::Module;
use burn::nn::{LayerNorm, LayerNormConfig, Linear, LinearConfig};
use burn::tensor::{Device, Tensor};

use crate::dropout::Dropout;
use crate::fused;

/// `x ← LN(x + dropout(SiLU(W x)))`.
#[derive(Module, Debug)]
pub struct ResBlock {
    pub linear: Linear,
    pub dropout: Dropout,
    pub norm: LayerNorm,
}

impl ResBlock {
    pub fn new(width: usize, dropout: f64, device: &Device) -> Self {
        Self {
            linear: LinearConfig::new(width, width).init(device),
            dropout: Dropout::new(dropout),
            norm: LayerNormConfig::new(width).init(device),
        }
    }

    pub fn forward(&self, x: Tensor<2>) -> Tensor<2> {
        let y = self
            .dropout
            .forward(fused::silu(fused::linear(&self.linear, x.clone())));
        fused::layer_norm(&self.norm, x + y)
    }
}
