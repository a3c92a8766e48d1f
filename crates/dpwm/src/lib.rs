//! Direct Prediction World Models: `ô_{t+K} = D(g(E(o_t), φ(a_{t:t+K−1})))` in one forward
//! pass (paper Eq. `eq:pipeline`), with the one-step and ADM baselines behind the same
//! [`WorldModel`] trait and one self-describing weights file.
//!
//! The file tree follows the paper's Sec. 2.3: [`obs`] (`E`, `D`), [`action`] (`φ`),
//! [`dynamics`] (`g`), [`dpwm`] (the composition), [`baselines`]; [`fused`] is the ops layer
//! those modules call (each op's plain tensor body beside its CPU kernel and backward). Above them, in dependency order: [`world_model`] (the trait), [`network`] (the
//! enum of networks), [`weights`] (the file format), [`model`] (the API on raw data).

// The README's Rust example is compiled and run as a doc test.
#[doc = include_str!("../../../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

pub mod action;
pub mod ball;
pub mod baselines;
pub mod blocks;
pub mod codes;
pub mod config;
pub mod dpwm;
pub mod dropout;
pub mod dynamics;
pub mod error;
pub mod fused;
pub mod init;
pub mod input;
pub mod model;
pub mod network;
pub mod objects;
pub mod obs;
pub mod observation;
pub mod param_path;
pub mod planner;
pub mod reward;
pub mod rng;
pub mod skip;
pub mod track;
pub mod weights;
pub mod world_model;

pub use codes::EncodedActions;
pub use config::MAX_HORIZON;
pub use config::{
    ActionSpace, AdmConfig, DpwmConfig, ModelConfig, ObsSpace, OneStepConfig, env_spaces,
};
pub use dpwm::Dpwm;
pub use error::{Error, Result};
pub use fused::Numerics;
pub use input::{ActionBatch, ActionValues, Normalizer};
pub use model::{Encoded, Model};
pub use network::Network;
pub use observation::Observation;
pub use planner::{Decision, Dynamics, PlanSettings, Planner};
pub use reward::Reward;
pub use weights::{Metadata, Provenance};
pub use world_model::{Target, WorldModel};
