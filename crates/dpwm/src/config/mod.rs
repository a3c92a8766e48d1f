//! Configs as plain serde structs. The paper's values (Tab. `tab:hparams`) are each written
//! once: as `Default` for the parts that do not depend on the environment, and for a whole
//! model's config (which names its spaces, so has no `Default`) as the per-field functions that
//! fill a field a file leaves out and that `preset("paper", …)` uses. Every model config is built
//! by `preset(name, …)`; options beyond the paper default to off. Each config validates itself
//! ([`ModelConfig::validate`] runs the one of its kind). The environments are one table, [`ENVS`].

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use check::{width, within};

mod baselines;
mod check;
mod dpwm;
mod env;

pub use baselines::{AdmConfig, MoSimConfig, OneStepConfig, ResMlpConfig};
pub use check::{MAX_DEPTH, MAX_HORIZON, MAX_WIDTH};
pub use dpwm::{
    ActionEncoderConfig, DpwmConfig, DynamicsConfig, PixelCodecConfig, StateEncoderConfig,
};
pub use env::{ActionSpace, ENVS, Env, ObsSpace, Physics, env_spaces};

/// Any of the models this crate builds, tagged by `kind` in TOML/JSON.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ModelConfig {
    Dpwm(DpwmConfig),
    OneStep(OneStepConfig),
    Adm(AdmConfig),
    Mosim(MoSimConfig),
}

impl ModelConfig {
    /// Builds `kind` (`dpwm`, `one_step`, `adm`, `mosim`) with preset `preset` for `env`.
    pub fn preset(kind: &str, preset: &str, env: &str) -> Result<Self> {
        let env = Env::named(env)?;
        let (obs, actions) = (env.obs, env.actions);
        Ok(match kind {
            "dpwm" => ModelConfig::Dpwm(DpwmConfig::preset(preset, obs, actions)?),
            "one_step" => ModelConfig::OneStep(OneStepConfig::preset(preset, obs, actions)?),
            "adm" => ModelConfig::Adm(AdmConfig::preset(preset, obs, actions)?),
            "mosim" => ModelConfig::Mosim(MoSimConfig::preset(preset, env)?),
            other => {
                return Err(Error::Config(format!(
                    "unknown model kind '{other}' (known: dpwm, one_step, adm, mosim)"
                )));
            }
        })
    }

    pub fn kind(&self) -> &'static str {
        match self {
            ModelConfig::Dpwm(_) => "dpwm",
            ModelConfig::OneStep(_) => "one_step",
            ModelConfig::Adm(_) => "adm",
            ModelConfig::Mosim(_) => "mosim",
        }
    }

    pub fn obs(&self) -> ObsSpace {
        match self {
            ModelConfig::Dpwm(c) => c.obs,
            ModelConfig::OneStep(c) => c.obs,
            ModelConfig::Adm(c) => c.obs,
            ModelConfig::Mosim(c) => c.obs,
        }
    }

    /// Observations one input holds: [`DpwmConfig::frames`] for DPWM, 1 for every other model.
    pub fn frames(&self) -> usize {
        match self {
            ModelConfig::Dpwm(c) => c.frames,
            _ => 1,
        }
    }

    pub fn actions(&self) -> ActionSpace {
        match self {
            ModelConfig::Dpwm(c) => c.actions,
            ModelConfig::OneStep(c) => c.actions,
            ModelConfig::Adm(c) => c.actions,
            ModelConfig::Mosim(c) => c.actions,
        }
    }

    /// Parses a config from TOML text.
    pub fn from_toml(text: &str) -> Result<Self> {
        toml::from_str(text).map_err(|e| Error::Config(e.to_string()))
    }

    /// Parses a config from JSON text.
    pub fn from_json(text: &str) -> Result<Self> {
        serde_json::from_str(text).map_err(|e| Error::Config(e.to_string()))
    }

    /// Rejects sizes the modules cannot be built with, and any value outside its documented
    /// bounds (docs/reliability.md), before any tensor is allocated.
    pub fn validate(&self) -> Result<()> {
        check_spaces(self.obs(), self.actions())?;
        match self {
            ModelConfig::Dpwm(c) => c.validate(),
            ModelConfig::OneStep(c) => c.validate(),
            ModelConfig::Adm(c) => c.validate(),
            ModelConfig::Mosim(c) => c.validate(),
        }
    }
}

/// The spaces within their bounds (docs/reliability.md): a state of at most `MAX_WIDTH` values,
/// frames of at most 4 × 512 × 512, at most 256 action dimensions or discrete actions.
pub fn check_spaces(obs: ObsSpace, actions: ActionSpace) -> Result<()> {
    match obs {
        ObsSpace::State { dim } => width("obs_space.dim", dim)?,
        ObsSpace::Pixels {
            channels,
            height,
            width,
        } => {
            within("obs_space.channels", channels, 1, 4)?;
            within("obs_space.height", height, 1, 512)?;
            within("obs_space.width", width, 1, 512)?;
        }
    }
    match actions {
        ActionSpace::Continuous { dim } => within("action_space.dim", dim, 1, 256)?,
        ActionSpace::Discrete { n } => within("action_space.n", n, 1, 256)?,
    }
    Ok(())
}
