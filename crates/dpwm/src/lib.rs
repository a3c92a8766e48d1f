//! Direct Prediction World Models: `ô_{t+K} = D(g(E(o_t), φ(a_{t:t+K−1})))` in one forward
//! pass (paper Eq. `eq:pipeline`), with the one-step and ADM baselines behind the same
//! [`WorldModel`] trait and one self-describing weights file.
//!
//! The file tree follows the paper's Sec. 2.3: [`obs`] (`E`, `D`), [`action`] (`φ`),
//! [`dynamics`] (`g`), [`model`] (the composition), [`baselines`], [`weights`]; [`fused`] holds
//! the CPU kernels those modules call (inference, and GELU and LayerNorm with their own
//! backward for training).

// The README's Rust example is compiled and run as a doc test.
#[doc = include_str!("../../../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

pub mod action;
pub mod baselines;
pub mod config;
pub mod dropout;
pub mod dynamics;
pub mod error;
pub mod fused;
pub mod host;
pub mod init;
pub mod input;
pub mod model;
pub mod obs;
pub mod weights;
pub mod world_model;

pub use config::{
    ActionSpace, AdmConfig, DpwmConfig, ModelConfig, ObsSpace, OneStepConfig, env_spaces,
};
pub use error::{Error, Result};
pub use host::Observation;
pub use input::{ActionBatch, ActionValues, Normalizer};
pub use model::Dpwm;
pub use weights::{Metadata, Provenance};
pub use world_model::{Encoded, MAX_HORIZON, Model, Network, WorldModel};
