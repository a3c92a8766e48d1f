//! The one-step autoregressive baseline: `ŝ_{k+1} = f(ŝ_k, a_k)`, trained on Eq.
//! (`eq:1_step_loss`) (`K_max = 1`) and rolled out recursively (paper Sec. 3.1, "For one-step
//! prediction models we evaluate by autoregressive rollout").
//!
//! `f(s, a) = s + MLP([s, a])`: `layers` Linear+SiLU layers of `width` and a Linear output; the
//! residual form is our choice (the paper does not describe its one-step MLP). Discrete actions
//! enter one-hot.

use burn::module::Module;
use burn::nn::{Linear, LinearConfig};
use burn::tensor::{Device, Tensor};

use super::step::{ActionInput, Stepwise};
use crate::config::OneStepConfig;
use crate::fused;

#[derive(Module, Debug)]
pub struct OneStep {
    pub layers: Vec<Linear>,
    pub out: Linear,
    input: ActionInput,
}

impl OneStep {
    pub fn new(c: &OneStepConfig, device: &Device) -> Self {
        let s = c.obs.numel();
        let input = ActionInput::new(c.actions);
        let action_dim = input.width;
        let layers = (0..c.layers)
            .map(|i| {
                LinearConfig::new(if i == 0 { s + action_dim } else { c.width }, c.width)
                    .init(device)
            })
            .collect();
        let d_last = if c.layers == 0 {
            s + action_dim
        } else {
            c.width
        };
        Self {
            layers,
            out: LinearConfig::new(d_last, s).init(device),
            input,
        }
    }
}

impl Stepwise for OneStep {
    fn action_input(&self) -> &ActionInput {
        &self.input
    }

    /// `f(s, a) = s + MLP([s, a])`.
    fn step(&self, s: Tensor<2>, a: Tensor<2>) -> Tensor<2> {
        let mut h = Tensor::cat(vec![s.clone(), a], 1);
        for layer in &self.layers {
            h = fused::silu(fused::linear(layer, h));
        }
        s + fused::linear(&self.out, h)
    }
}
