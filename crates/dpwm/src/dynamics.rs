//! `g`, the FiLM-conditioned residual MLP (paper Sec. 2.3, "Dynamics module"; App. `app:hyper`).
//!
//! With `c = [s_t, z_a]`: `h_0 = SiLU(W_in c)`, then for each block
//! `h ← h + (1 + γ_l(c)) ⊙ SiLU(W_l LN(h)) + β_l(c)`, and `ŝ_{t+K} = W_out h`.
//! The paper says "feature-wise affine modulation whose scale and shift are computed from c";
//! we write the scale as `1 + γ` so that a block starts near the plain residual MLP.

use crate::fused;
use burn::module::Module;
use burn::nn::{LayerNorm, LayerNormConfig, Linear, LinearConfig};
use burn::tensor::{Device, Tensor};

use crate::config::DynamicsConfig;

/// LayerNorm → Linear → SiLU → FiLM(c) → residual add.
#[derive(Module, Debug)]
pub struct FilmBlock {
    pub norm: LayerNorm,
    pub linear: Linear,
    /// `c → [γ, β]`, `2 × hidden` values.
    pub film: Linear,
}

impl FilmBlock {
    /// `c = [s, z]` ([`Dynamics::forward`]).
    pub fn forward(&self, h: Tensor<2>, (s, z): (Tensor<2>, Tensor<2>)) -> Tensor<2> {
        let [_, width] = h.dims();
        let x = fused::silu(fused::linear(
            &self.linear,
            fused::layer_norm(&self.norm, h.clone()),
        ));
        let gb = fused::linear_cat(&self.film, s, z);
        let gamma = gb.clone().narrow(1, 0, width);
        let beta = gb.narrow(1, width, width);
        h + x * (gamma + 1.0) + beta
    }
}

#[derive(Module, Debug)]
pub struct Dynamics {
    pub input: Linear,
    pub blocks: Vec<FilmBlock>,
    pub head: Linear,
}

impl Dynamics {
    /// `d_cond = dim(s_t) + dim(z_a)`; `d_out` is the state dim, or the latent before `D`.
    pub fn new(c: &DynamicsConfig, d_cond: usize, d_out: usize, device: &Device) -> Self {
        let lin = |i, o| LinearConfig::new(i, o).init(device);
        Self {
            input: lin(d_cond, c.hidden),
            blocks: (0..c.blocks)
                .map(|_| FilmBlock {
                    norm: LayerNormConfig::new(c.hidden).init(device),
                    linear: lin(c.hidden, c.hidden),
                    film: lin(d_cond, 2 * c.hidden),
                })
                .collect(),
            head: lin(c.hidden, d_out),
        }
    }

    /// `(s_t: [B, L], z_a: [B, D_a])` → `[B, d_out]`; `s_t` may be one row for all `B` (a
    /// planner's plans from one state: its part of `c`'s products is then computed once).
    pub fn forward(&self, s: Tensor<2>, z: Tensor<2>) -> Tensor<2> {
        let mut h = fused::silu(fused::linear_cat(&self.input, s.clone(), z.clone()));
        for block in &self.blocks {
            h = block.forward(h, (s.clone(), z.clone()));
        }
        fused::linear(&self.head, h)
    }
}
