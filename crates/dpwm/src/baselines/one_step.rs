//! The one-step autoregressive baseline: `ŝ_{k+1} = f(ŝ_k, a_k)`, trained on Eq.
//! (`eq:1_step_loss`) (`K_max = 1`) and rolled out recursively (paper Sec. 3.1, "For one-step
//! prediction models we evaluate by autoregressive rollout").
//!
//! `f(s, a) = s + MLP([s, a])`: `layers` Linear+SiLU layers of `width` and a Linear output; the
//! residual form is our choice (the paper does not describe its one-step MLP). Discrete actions
//! enter one-hot.

use burn::module::Module;
use burn::nn::{Linear, LinearConfig};
use burn::tensor::activation::silu;
use burn::tensor::{Device, Tensor};

use super::{action_features, action_space, endpoints};
use crate::config::{ActionSpace, OneStepConfig};
use crate::input::ActionBatch;
use crate::world_model::WorldModel;

#[derive(Module, Debug)]
pub struct OneStep {
    pub layers: Vec<Linear>,
    pub out: Linear,
    action_dim: usize,
    discrete: bool,
}

impl OneStep {
    pub fn new(c: &OneStepConfig, device: &Device) -> Self {
        let s = c.obs.numel();
        let (action_dim, discrete) = action_features(c.actions);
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
            action_dim,
            discrete,
        }
    }

    fn space(&self) -> ActionSpace {
        action_space(self.action_dim, self.discrete)
    }

    /// One step: `[B, S]`, `[B, A]` → `[B, S]`.
    pub fn step(&self, s: Tensor<2>, a: Tensor<2>) -> Tensor<2> {
        let mut h = Tensor::cat(vec![s.clone(), a], 1);
        for layer in &self.layers {
            h = silu(layer.forward(h));
        }
        s + self.out.forward(h)
    }

    /// `[B, T, S]`: the state after each of the `T` padded steps, fed back into `f`.
    pub fn trajectory(&self, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<3> {
        let a = actions.features(self.space());
        let mut s = obs;
        let mut states = Vec::with_capacity(actions.steps());
        for t in 0..actions.steps() {
            s = self.step(s, a.clone().narrow(1, t, 1).squeeze_dim::<2>(1));
            states.push(s.clone());
        }
        Tensor::stack(states, 1)
    }
}

impl WorldModel for OneStep {
    /// The rollout itself; with `K = 1` this is the one-step objective.
    fn forward(&self, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<2> {
        self.rollout(obs, actions)
    }

    fn rollout(&self, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<2> {
        endpoints(self.trajectory(obs, actions), &actions.lengths)
    }

    fn prefixes(&self, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<2> {
        let t = actions.lengths[0];
        self.trajectory(obs, &actions.slice_steps(0..t))
            .squeeze_dim::<2>(0)
    }
}
