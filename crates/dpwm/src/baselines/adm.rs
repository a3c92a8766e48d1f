//! ADM, the Any-step Dynamics Model (Lin et al., ICLR'25), as the paper's closest baseline.
//!
//! Direct call: tokens `[s_t, a_i]` for `i = t..t+k−1` → a `gru_layers`-layer GRU of width
//! `hidden` → the output at the last real step → `res_blocks` residual blocks
//! `x ← LN(x + dropout(SiLU(W x)))` → Linear to `Δ`, and `ŝ_{t+k} = s_t + Δ`.
//! Trained with `k ~ U{1..m}` (published `m = 3`; the paper's long-horizon retrain `m = 100`).
//!
//! Long horizons use ADM's backtracking rollout. To predict `ŝ_{t+1}` (with `ŝ_0 = s_0`) choose
//! `k ≤ min(t + 1, m)` and call the model on `ŝ_{t+1−k}` with the `k` actions `a_{t+1−k..=t}`.
//! [`Backtrack::Longest`] takes `k = min(t + 1, m)` (deterministic; used for evaluation), so
//! for `K ≤ m` the rollout equals one direct call; [`Backtrack::Random`] draws `k` uniformly from
//! `1..=min(t + 1, m)` with a seeded generator, the same `k` for the whole batch at each step.

use burn::module::Module;
use burn::nn::{Linear, LinearConfig};
use burn::tensor::{Device, Tensor};

use super::step::{ActionInput, endpoints, prefix_steps};
use crate::blocks::ResBlock;
use crate::config::AdmConfig;
use crate::fused;
use crate::input::ActionBatch;
use crate::rng::Rng;
use crate::world_model::{WorldModel, trajectory_at};

/// How the rollout picks its backtracking length (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Backtrack {
    Longest,
    Random { seed: u64 },
}

/// One GRU layer with PyTorch's gate layout: `ih`/`hh` hold `[r, z, n]` stacked, so
/// `ih.weight` is PyTorch's `weight_ih_l{n}` (`[3H, in]`) and `hh.bias` its `bias_hh_l{n}`.
#[derive(Module, Debug)]
pub struct GruLayer {
    pub ih: Linear,
    pub hh: Linear,
}

impl GruLayer {
    /// `[B, T, in]` → `[B, T, H]`, from a zero state:
    /// `r, z = σ(..)`, `n = tanh(W_in x + b_in + r ⊙ (W_hn h + b_hn))`, `h ← (1 − z) ⊙ n + z ⊙ h`.
    pub fn forward(&self, x: Tensor<3>) -> Tensor<3> {
        let [b, t, _] = x.dims();
        let hidden = self.hh.weight.dims()[0];
        let gi = fused::linear(&self.ih, x); // (B, T, 3H), all steps at once
        let mut h = Tensor::<2>::zeros([b, hidden], &gi.device());
        let mut out = Vec::with_capacity(t);
        for step in 0..t {
            let gi = gi.clone().narrow(1, step, 1).squeeze_dim::<2>(1);
            let gh = fused::linear(&self.hh, h.clone());
            let gate = |g: &Tensor<2>, i: usize| g.clone().narrow(1, i * hidden, hidden);
            let r = fused::sigmoid(gate(&gi, 0) + gate(&gh, 0));
            let z = fused::sigmoid(gate(&gi, 1) + gate(&gh, 1));
            let n = fused::tanh(gate(&gi, 2) + r * gate(&gh, 2));
            h = (z.clone().neg() + 1.0) * n + z * h;
            out.push(h.clone());
        }
        Tensor::stack(out, 1)
    }
}

#[derive(Module, Debug)]
pub struct Adm {
    pub gru: Vec<GruLayer>,
    pub blocks: Vec<ResBlock>,
    pub head: Linear,
    input: ActionInput,
    /// Largest backtracking length of the rollout.
    pub m: usize,
}

impl Adm {
    pub fn new(c: &AdmConfig, device: &Device) -> Self {
        let s = c.obs.numel();
        let input = ActionInput::new(c.actions);
        let action_dim = input.width;
        let lin = |i, o| LinearConfig::new(i, o).init(device);
        let h = c.hidden;
        Self {
            gru: (0..c.gru_layers)
                .map(|i| GruLayer {
                    ih: lin(if i == 0 { s + action_dim } else { h }, 3 * h),
                    hh: lin(h, 3 * h),
                })
                .collect(),
            blocks: (0..c.res_blocks)
                .map(|_| ResBlock::new(h, c.dropout, device))
                .collect(),
            head: lin(h, s),
            input,
            m: c.m,
        }
    }

    /// `[B, T, S]`: the backtracking rollout's state after each padded step.
    pub fn trajectory(
        &self,
        obs: Tensor<2>,
        actions: &ActionBatch,
        choice: Backtrack,
    ) -> Tensor<3> {
        let mut rng = match choice {
            Backtrack::Random { seed } => Some(Rng::new(seed)),
            Backtrack::Longest => None,
        };
        let b = actions.batch_size();
        let mut history = vec![obs];
        for t in 0..actions.steps() {
            let longest = (t + 1).min(self.m);
            let k = rng.as_mut().map_or(longest, |r| r.range(1, longest));
            let window = actions.slice_steps(t + 1 - k..t + 1);
            let window = ActionBatch::from_tensors(window.values, vec![k; b]);
            history.push(self.forward(history[t + 1 - k].clone(), &window));
        }
        Tensor::stack(history.split_off(1), 1)
    }
}

impl WorldModel for Adm {
    /// One direct call: `ŝ_{t+k} = s_t + Δ` for each sample's `k = lengths[b]`.
    fn forward(&self, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<2> {
        let a = self.input.features(actions);
        let [b, t, _] = a.dims();
        let [_, s_dim] = obs.dims();
        let mut x = Tensor::cat(
            vec![obs.clone().unsqueeze_dim::<3>(1).expand([b, t, s_dim]), a],
            2,
        );
        for layer in &self.gru {
            x = layer.forward(x);
        }
        let mut h = endpoints(x, &actions.lengths);
        for block in &self.blocks {
            h = block.forward(h);
        }
        obs + fused::linear(&self.head, h)
    }

    fn rollout(&self, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<2> {
        endpoints(
            self.trajectory(obs, actions, Backtrack::Longest),
            &actions.lengths,
        )
    }

    fn prefixes(&self, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<2> {
        self.trajectory(obs, &prefix_steps(actions), Backtrack::Longest)
            .squeeze_dim::<2>(0)
    }

    /// One backtracking rollout, read at `horizons`.
    fn predict_horizons(
        &self,
        obs: Tensor<2>,
        actions: &ActionBatch,
        horizons: &[usize],
    ) -> Tensor<2> {
        let obs = obs.repeat_dim(0, actions.batch_size());
        trajectory_at(self.trajectory(obs, actions, Backtrack::Longest), horizons)
    }
}
