//! Baselines of paper Sec. 3.1, behind the same [`crate::WorldModel`] trait as DPWM.

pub mod adm;
pub mod mosim;
pub mod one_step;

pub use adm::{Adm, Backtrack};
pub use mosim::{MoSim, MoSimConfig, ResMlpConfig};
pub use one_step::OneStep;

use burn::tensor::{Int, Tensor, TensorData};

use crate::config::ActionSpace;

/// From a trajectory `[B, T, D]` (state after step `t` at index `t`), each sample's state after
/// its own `lengths[b]` steps: `[B, D]`.
pub(crate) fn endpoints(trajectory: Tensor<3>, lengths: &[usize]) -> Tensor<2> {
    let [b, _, d] = trajectory.dims();
    let idx: Vec<i64> = lengths
        .iter()
        .flat_map(|&l| std::iter::repeat_n(l as i64 - 1, d))
        .collect();
    let idx = Tensor::<3, Int>::from_data(TensorData::new(idx, [b, 1, d]), &trajectory.device());
    trajectory.gather(1, idx).squeeze_dim::<2>(1)
}

/// `(width, discrete)` of a baseline's action input (discrete actions enter one-hot).
pub(crate) fn action_features(space: ActionSpace) -> (usize, bool) {
    match space {
        ActionSpace::Continuous { dim } => (dim, false),
        ActionSpace::Discrete { n } => (n, true),
    }
}

/// The action space back from a module's `(width, discrete)` fields.
pub(crate) fn action_space(width: usize, discrete: bool) -> ActionSpace {
    match discrete {
        true => ActionSpace::Discrete { n: width },
        false => ActionSpace::Continuous { dim: width },
    }
}
