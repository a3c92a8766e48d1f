//! The task's reward on a state, so that a planner can score predicted states: dm_control's own
//! reward functions of cheetah-run, hopper-hop and walker-run (`suite/{cheetah,hopper,walker}.py`),
//! computed from the raw state `[qpos, qvel]` through the bodies' planar kinematics ([`planar`]).
//! On true states they give dm_control's rewards (docs/planning.md measures it on held-out
//! episodes). humanoid-walk is not planar and has none. The trigonometry is `libm`'s, the same on
//! every target.

mod bodies;
pub mod planar;

use crate::error::{Error, Result};
use planar::{Body, Joint, Pose, centre_of_mass_velocity};

/// The tasks with a reward here.
pub const TASKS: [&str; 3] = ["cheetah-run", "hopper-hop", "walker-run"];

/// A task's reward function `r(s)`, in `[0, 1]` per step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reward {
    /// `tolerance(v, (10, ∞), margin 10, linear)`, `v` the body's centre-of-mass speed.
    CheetahRun,
    /// `tolerance(h, (0.6, 2)) · tolerance(v, (2, ∞), margin 1, 0.5 at margin, linear)`, `h` the
    /// torso's centre of mass over the foot's.
    HopperHop,
    /// `(3 · tolerance(z, (1.2, ∞), margin 0.6) + (1 + cos θ) / 2) / 4 · (5 · tolerance(v, (8, ∞),
    /// margin 4, 0.5 at margin, linear) + 1) / 6`, `z` and `θ` the torso's height and pitch.
    WalkerRun,
}

impl Reward {
    /// The reward of `env` (a name of `crate::config::env`), or an error naming those that have one.
    pub fn for_env(env: &str) -> Result<Self> {
        match env {
            "cheetah-run" => Ok(Self::CheetahRun),
            "hopper-hop" => Ok(Self::HopperHop),
            "walker-run" => Ok(Self::WalkerRun),
            _ => Err(Error::Config(format!(
                "no reward for task '{env}' (tasks with one: {})",
                TASKS.join(", ")
            ))),
        }
    }

    pub fn env(&self) -> &'static str {
        match self {
            Self::CheetahRun => TASKS[0],
            Self::HopperHop => TASKS[1],
            Self::WalkerRun => TASKS[2],
        }
    }

    fn tree(&self) -> (&'static [Body], &'static [Joint]) {
        match self {
            Self::CheetahRun => (&bodies::CHEETAH_BODIES, &bodies::CHEETAH_JOINTS),
            Self::HopperHop => (&bodies::HOPPER_BODIES, &bodies::HOPPER_JOINTS),
            Self::WalkerRun => (&bodies::WALKER_BODIES, &bodies::WALKER_JOINTS),
        }
    }

    /// Values in one state: `qpos` then `qvel`.
    pub fn state_len(&self) -> usize {
        2 * self.tree().1.len()
    }

    /// `r(s)` of one raw state `s = [qpos, qvel]` ([`Reward::state_len`] values).
    pub fn of(&self, state: &[f32]) -> f32 {
        let (bodies, joints) = self.tree();
        let s: Vec<f64> = state.iter().map(|&v| v as f64).collect();
        let (q, v) = s.split_at(joints.len());
        let speed = centre_of_mass_velocity(bodies, joints, q, v)[0];
        let r = match self {
            Self::CheetahRun => linear(speed, 10.0, 10.0, 0.0),
            Self::HopperHop => {
                let pose = Pose::new(bodies, joints, q);
                let height = pose.com[0][1] - pose.com[4][1];
                let standing = f64::from(u8::from((0.6..=2.0).contains(&height)));
                standing * linear(speed, 2.0, 1.0, 0.5)
            }
            Self::WalkerRun => {
                let pose = Pose::new(bodies, joints, q);
                let standing = gaussian(pose.origin[0][1], 1.2, 0.6, 0.1);
                let upright = (1.0 + libm::cos(pose.angle[0])) / 2.0;
                (3.0 * standing + upright) / 4.0 * (5.0 * linear(speed, 8.0, 4.0, 0.5) + 1.0) / 6.0
            }
        };
        r as f32
    }
}

/// dm_control's `tolerance(x, bounds=(lo, ∞), margin, value_at_margin, sigmoid='linear')`.
fn linear(x: f64, lo: f64, margin: f64, at_margin: f64) -> f64 {
    match x >= lo {
        true => 1.0,
        false => (1.0 - (lo - x) / margin * (1.0 - at_margin)).max(0.0),
    }
}

/// dm_control's `tolerance(x, bounds=(lo, ∞), margin, value_at_margin, sigmoid='gaussian')`.
fn gaussian(x: f64, lo: f64, margin: f64, at_margin: f64) -> f64 {
    match x >= lo {
        true => 1.0,
        false => libm::exp(-0.5 * ((lo - x) / margin).powi(2) * -2.0 * libm::log(at_margin)),
    }
}
