//! The interface every model shares, on normalized observations (states) or `[0, 1]` frames.

use burn::tensor::Tensor;

use crate::ball::Labels;
use crate::input::{ActionBatch, repeat_rows};

/// What a world model computes, on normalized observations (states) or `[0, 1]` frames.
pub trait WorldModel {
    /// One call of the network: the training forward pass. For DPWM and ADM this predicts each
    /// sample's endpoint `ŝ_{t+K}` directly; for the one-step model it is its rollout.
    fn forward(&self, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<2>;
    /// The model's own long-horizon prediction at each sample's `K`: direct for DPWM,
    /// autoregressive for the one-step model, backtracking for ADM.
    fn rollout(&self, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<2>;
    /// For a one-sample batch of `T` actions, `[T, D]`: the prediction after every prefix `1..=T`.
    fn prefixes(&self, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<2>;
    /// What a prediction starts from: `E(o_t)` for DPWM; the observation itself for models
    /// without an encoder. `rollout_encoded(encode(o), a)` equals `rollout(o, a)`.
    fn encode(&self, obs: Tensor<2>) -> Tensor<2> {
        obs
    }
    /// [`WorldModel::rollout`] from `encode(obs)`.
    fn rollout_encoded(&self, s: Tensor<2>, actions: &ActionBatch) -> Tensor<2> {
        self.rollout(s, actions)
    }
    /// Predictions at the same `P = horizons.len()` horizons of every sample (each within its
    /// length), all from the one observation `obs` (`[1, ·]`): row `b · P + p` is sample `b`'s
    /// prediction `horizons[p]` steps on, what a planner scores. By default one rollout per
    /// prefix; the step-wise models read one trajectory, and DPWM with a causal φ encodes every
    /// prefix in one pass.
    fn predict_horizons(
        &self,
        obs: Tensor<2>,
        actions: &ActionBatch,
        horizons: &[usize],
    ) -> Tensor<2> {
        per_prefix_horizons(self, obs, actions, horizons)
    }
    /// The endpoint objective (Eq. `eq:k_step_loss`) of these samples, summed:
    /// `Σ_b ‖forward(o_b, a_b) − o_{b,t+K_b}‖²` in normalized space, `[1]` ([`Target::loss`]).
    /// The trainer divides the sum over a batch's parts by the batch's values (or weights).
    fn endpoint_loss(&self, obs: Tensor<2>, actions: &ActionBatch, target: Target) -> Tensor<1> {
        target.loss(self.forward(obs, actions))
    }
    /// The endpoint objective at `P = horizons.len() / B` horizons of each sample, summed: row
    /// `b · P + p` of `target` is sample `b`'s observation `horizons[b · P + p]` steps on. By
    /// default one prediction per prefix ([`ActionBatch::prefixes_of`]); DPWM with a causal φ
    /// shares one pass of φ between a sample's prefixes.
    fn horizons_loss(
        &self,
        obs: Tensor<2>,
        actions: &ActionBatch,
        horizons: &[usize],
        target: Target,
    ) -> Tensor<1> {
        per_prefix_loss(self, obs, actions, horizons, target)
    }
}

/// What a prediction is scored against: the true observations and, optionally, a weight per
/// value (beyond the paper: the trainer's `change_weight` for frames; none is the plain MSE) and
/// the ball's labels for a model with a ball head (`crate::ball`, `train.ball_weight`).
pub struct Target {
    pub values: Tensor<2>,
    pub weight: Option<Tensor<2>>,
    pub ball: Option<Labels>,
}

impl Target {
    /// `Σ w ⊙ (pred − values)²` (`w = 1` without a weight), `[1]`.
    pub fn loss(self, pred: Tensor<2>) -> Tensor<1> {
        let err = (pred - self.values).powi_scalar(2);
        match self.weight {
            None => err.sum(),
            Some(w) => (err * w).sum(),
        }
    }
}

impl From<Tensor<2>> for Target {
    fn from(values: Tensor<2>) -> Self {
        Self {
            values,
            weight: None,
            ball: None,
        }
    }
}

/// From a trajectory `[B, T, D]` (the state after step `t` at index `t − 1`), the states after
/// `horizons` steps of every sample: `[B · P, D]`, row `b · P + p` after `horizons[p]` steps.
pub fn trajectory_at(trajectory: Tensor<3>, horizons: &[usize]) -> Tensor<2> {
    let [b, _, d] = trajectory.dims();
    let idx: Vec<i64> = horizons.iter().map(|&h| h as i64 - 1).collect();
    let idx = burn::tensor::Tensor::<1, burn::tensor::Int>::from_data(
        burn::tensor::TensorData::new(idx, [horizons.len()]),
        &trajectory.device(),
    );
    trajectory.select(1, idx).reshape([b * horizons.len(), d])
}

/// `horizons` repeated for each of `b` samples: the per-row horizons of [`WorldModel::predict_horizons`].
pub fn every_sample(b: usize, horizons: &[usize]) -> Vec<usize> {
    (0..b).flat_map(|_| horizons.iter().copied()).collect()
}

/// [`WorldModel::predict_horizons`] with one rollout per prefix.
pub fn per_prefix_horizons<M: WorldModel + ?Sized>(
    model: &M,
    obs: Tensor<2>,
    actions: &ActionBatch,
    horizons: &[usize],
) -> Tensor<2> {
    let all = every_sample(actions.batch_size(), horizons);
    let obs = obs.repeat_dim(0, all.len());
    model.rollout(obs, &actions.prefixes_of(&all))
}

/// [`WorldModel::horizons_loss`] with one prediction per prefix.
pub fn per_prefix_loss<M: WorldModel + ?Sized>(
    model: &M,
    obs: Tensor<2>,
    actions: &ActionBatch,
    horizons: &[usize],
    target: Target,
) -> Tensor<1> {
    let p = horizons.len() / obs.dims()[0];
    model.endpoint_loss(repeat_rows(obs, p), &actions.prefixes_of(horizons), target)
}
