//! Beyond the paper (`model.skip = l`, off by default): a path from `E`'s features to `D`'s at
//! one resolution, so that an object of a few pixels (Pong's ball) need not pass the latent.
//!
//! With `e_l` the output of `E`'s `l`-th block and `d_l` the block of `D` at the same size,
//! `d_l ← d_l + γ(ŝ_{t+K}) ⊙ u`, `u = conv₃ₓ₃(e_l)`, `γ = W ŝ_{t+K} + b` one scale per channel.
//! `u` depends on `o_t` alone, so it is computed once per observation and carried in the
//! encoding beside `s_t`; `γ` reads the predicted latent, so the horizon decides how much of the
//! start frame's detail reaches the prediction. [`Skip::closed`] starts with `γ = 0`: the model
//! then predicts exactly as it did without the path (a warm start).

use burn::module::{Module, Param};
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::nn::{Linear, LinearConfig, PaddingConfig2d};
use burn::tensor::{Device, Tensor};

use crate::config::DpwmConfig;
use crate::fused;

#[derive(Module, Debug)]
pub struct Skip {
    /// `u = conv₃ₓ₃(e_l)`, `C → C` channels.
    pub conv: Conv2d,
    /// `γ = W ŝ + b`, latent → `C`.
    pub film: Linear,
}

impl Skip {
    /// The path of `c.skip` (≥ 1): from `E`'s block `c.skip`, whose channels it keeps.
    pub fn new(c: &DpwmConfig, device: &Device) -> Self {
        let (channels, latent) = (c.pixel_codec.channels[c.skip - 1], c.latent);
        let conv = Conv2dConfig::new([channels, channels], [3, 3])
            .with_padding(PaddingConfig2d::Explicit(1, 1, 1, 1))
            .init(device);
        Self {
            conv,
            film: LinearConfig::new(latent, channels).init(device),
        }
    }

    /// This path with `γ = 0`: adding it to a model leaves its predictions as they were.
    pub fn closed(mut self) -> Self {
        let w = self.film.weight.val();
        self.film.weight = Param::from_tensor(w.zeros_like().detach());
        self.film.bias = self
            .film
            .bias
            .as_ref()
            .map(|b| Param::from_tensor(b.val().zeros_like().detach()));
        self
    }

    /// Channels of `u` (those of `e_l`).
    pub fn channels(&self) -> usize {
        self.conv.weight.dims()[0]
    }

    /// `u = conv₃ₓ₃(e_l)`, `[B, C, h, w]` → `[B, C·h·w]`.
    pub fn features(&self, e: Tensor<4>) -> Tensor<2> {
        let bias = self.conv.bias.as_ref().map(|b| b.val());
        fused::conv2d(e, self.conv.weight.val(), bias, 1, 1).flatten(1, 3)
    }

    /// `d + γ(ŝ) ⊙ u`, with `d: [B, C, h, w]`, `ŝ: [B, latent]`, `u: [B, C·h·w]`.
    pub fn inject(&self, d: Tensor<4>, s_next: Tensor<2>, u: Tensor<2>) -> Tensor<4> {
        let [b, c, h, w] = d.dims();
        let gamma = fused::linear(&self.film, s_next).reshape([b, c, 1, 1]);
        d + gamma * u.reshape([b, c, h, w])
    }
}
