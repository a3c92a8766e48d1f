//! What the baselines share: their action input, and the step-wise loop of the one-step MLP and
//! MoSim with its rollout and prefixes.

use burn::module::Module;
use burn::tensor::{Int, Tensor, TensorData};

use crate::config::ActionSpace;
use crate::input::ActionBatch;
use crate::world_model::{WorldModel, trajectory_at};

/// From a trajectory `[B, T, D]` (state after step `t` at index `t`), each sample's state after
/// its own `lengths[b]` steps: `[B, D]`.
pub fn endpoints(trajectory: Tensor<3>, lengths: &[usize]) -> Tensor<2> {
    let [b, _, d] = trajectory.dims();
    let idx: Vec<i64> = lengths
        .iter()
        .flat_map(|&l| std::iter::repeat_n(l as i64 - 1, d))
        .collect();
    let idx = Tensor::<3, Int>::from_data(TensorData::new(idx, [b, 1, d]), &trajectory.device());
    trajectory.gather(1, idx).squeeze_dim::<2>(1)
}

/// A baseline's action input, as its first layer was built: `width` features per step (discrete
/// actions enter one-hot).
#[derive(Module, Debug)]
pub struct ActionInput {
    pub width: usize,
    pub discrete: bool,
}

impl ActionInput {
    pub fn new(space: ActionSpace) -> Self {
        match space {
            ActionSpace::Continuous { dim } => Self {
                width: dim,
                discrete: false,
            },
            ActionSpace::Discrete { n } => Self {
                width: n,
                discrete: true,
            },
        }
    }

    pub fn space(&self) -> ActionSpace {
        match self.discrete {
            true => ActionSpace::Discrete { n: self.width },
            false => ActionSpace::Continuous { dim: self.width },
        }
    }

    /// `[B, T, width]` features of a batch.
    pub fn features(&self, actions: &ActionBatch) -> Tensor<3> {
        actions.features(self.space())
    }
}

/// A baseline that predicts by stepping, `x_{t+1} = step(x_t, a_t)`: the one-step MLP and MoSim.
/// [`trajectory`] is its one loop; its [`WorldModel`] rollout and prefixes read that loop.
pub trait Stepwise {
    fn action_input(&self) -> &ActionInput;
    /// One step, `[B, S]`, `[B, A]` → `[B, S]`, in the loop's own units.
    fn step(&self, x: Tensor<2>, a: Tensor<2>) -> Tensor<2>;
    /// The loop's state from a normalized observation (the identity unless the model steps in
    /// other units).
    fn lift(&self, obs: Tensor<2>) -> Tensor<2> {
        obs
    }
    /// A normalized observation from the loop's state.
    fn lower(&self, x: Tensor<2>) -> Tensor<2> {
        x
    }
}

/// `[B, T, S]`: the normalized state after each of the `T` padded steps, each fed back into
/// [`Stepwise::step`].
pub fn trajectory<M: Stepwise>(model: &M, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<3> {
    let a = model.action_input().features(actions);
    let mut x = model.lift(obs);
    let mut states = Vec::with_capacity(actions.steps());
    for t in 0..actions.steps() {
        x = model.step(x, a.clone().narrow(1, t, 1).squeeze_dim::<2>(1));
        states.push(model.lower(x.clone()));
    }
    Tensor::stack(states, 1)
}

/// The steps of a one-sample batch's prefixes (its real steps), for `prefixes`.
pub fn prefix_steps(actions: &ActionBatch) -> ActionBatch {
    actions.slice_steps(0..actions.lengths[0])
}

impl<M: Stepwise> WorldModel for M {
    /// The rollout itself; with `K = 1` this is the one-step objective.
    fn forward(&self, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<2> {
        self.rollout(obs, actions)
    }

    fn rollout(&self, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<2> {
        endpoints(trajectory(self, obs, actions), &actions.lengths)
    }

    fn prefixes(&self, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<2> {
        trajectory(self, obs, &prefix_steps(actions)).squeeze_dim::<2>(0)
    }

    /// One rollout, read at `horizons`.
    fn predict_horizons(
        &self,
        obs: Tensor<2>,
        actions: &ActionBatch,
        horizons: &[usize],
    ) -> Tensor<2> {
        let obs = obs.repeat_dim(0, actions.batch_size());
        trajectory_at(trajectory(self, obs, actions), horizons)
    }
}
