//! The spaces a model reads and writes, and the table of environments.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// What the model observes (paper Sec. 2.3, "Observation encoder/decoder").
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum ObsSpace {
    /// A physics state vector `(qpos, qvel)`.
    State { dim: usize },
    /// An RGB frame in `[0, 1]`, channel-first (`C×H×W`) when flattened.
    Pixels {
        channels: usize,
        height: usize,
        width: usize,
    },
}

impl ObsSpace {
    /// Number of values in one flattened observation.
    pub fn numel(&self) -> usize {
        match *self {
            ObsSpace::State { dim } => dim,
            ObsSpace::Pixels {
                channels,
                height,
                width,
            } => channels * height * width,
        }
    }
}

/// The action space (paper Sec. 2.3, "Action sequence encoder").
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum ActionSpace {
    /// Real vectors of `dim` values (DeepMind Control: in `[-1, 1]`).
    Continuous { dim: usize },
    /// One of `n` discrete actions per step (Pong).
    Discrete { n: usize },
}

impl ActionSpace {
    /// Values per step in a flattened action sequence.
    pub fn step_len(&self) -> usize {
        match *self {
            ActionSpace::Continuous { dim } => dim,
            ActionSpace::Discrete { .. } => 1,
        }
    }
}

/// The rigid-body facts MoSim's prior needs: sizes of `qpos` and `qvel`, the control step `Δt` in
/// seconds, and whether the first joint is free (position and unit quaternion).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Physics {
    pub nq: usize,
    pub nv: usize,
    pub dt: f64,
    pub free_joint: bool,
}

/// An environment of the paper (Tab. `tab:hparams`): its spaces, and its physics for a DeepMind
/// Control task.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Env {
    pub name: &'static str,
    pub obs: ObsSpace,
    pub actions: ActionSpace,
    pub physics: Option<Physics>,
}

const fn dmc(name: &'static str, (nq, nv): (usize, usize), a: usize, dt: f64, free: bool) -> Env {
    Env {
        name,
        obs: ObsSpace::State { dim: nq + nv },
        actions: ActionSpace::Continuous { dim: a },
        physics: Some(Physics {
            nq,
            nv,
            dt,
            free_joint: free,
        }),
    }
}

/// Every environment this crate knows.
pub const ENVS: [Env; 5] = [
    dmc("cheetah-run", (9, 9), 6, 0.01, false),
    dmc("humanoid-walk", (28, 27), 21, 0.025, true),
    dmc("hopper-hop", (7, 7), 4, 0.02, false),
    dmc("walker-run", (9, 9), 6, 0.025, false),
    Env {
        name: "pong",
        obs: ObsSpace::Pixels {
            channels: 3,
            height: 160,
            width: 160,
        },
        actions: ActionSpace::Discrete { n: 4 },
        physics: None,
    },
];

impl Env {
    pub fn named(name: &str) -> Result<&'static Env> {
        ENVS.iter().find(|e| e.name == name).ok_or_else(|| {
            let known: Vec<&str> = ENVS.iter().map(|e| e.name).collect();
            Error::Config(format!(
                "unknown environment '{name}' (known: {})",
                known.join(", ")
            ))
        })
    }
}

/// Observation and action spaces of an environment of [`ENVS`].
pub fn env_spaces(env: &str) -> Result<(ObsSpace, ActionSpace)> {
    Env::named(env).map(|e| (e.obs, e.actions))
}
