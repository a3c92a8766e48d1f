//! Configs as plain serde structs. `Default` is the paper's Tab. `tab:hparams`; named presets
//! (`paper`, `cpu-small`) scale it for tests and CPU runs.

use serde::{Deserialize, Serialize};

pub use crate::baselines::mosim::{MoSimConfig, ResMlpConfig};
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

/// Observation and action spaces of the environments of the paper (Tab. `tab:hparams`).
pub fn env_spaces(env: &str) -> Result<(ObsSpace, ActionSpace)> {
    let state = |dim, a| Ok((ObsSpace::State { dim }, ActionSpace::Continuous { dim: a }));
    match env {
        "cheetah-run" => state(18, 6),
        "humanoid-walk" => state(55, 21),
        "hopper-hop" => state(14, 4),
        "walker-run" => state(18, 6),
        "pong" => Ok((
            ObsSpace::Pixels {
                channels: 3,
                height: 160,
                width: 160,
            },
            ActionSpace::Discrete { n: 4 },
        )),
        other => Err(Error::Config(format!(
            "unknown environment '{other}' (known: cheetah-run, humanoid-walk, hopper-hop, walker-run, pong)"
        ))),
    }
}

/// `E` for states: a ReLU MLP of `layers` Linear layers of `width` (paper: 4 layers, width 256).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct StateEncoderConfig {
    pub width: usize,
    pub layers: usize,
}

impl Default for StateEncoderConfig {
    fn default() -> Self {
        Self {
            width: 256,
            layers: 4,
        }
    }
}

/// `E`/`D` for pixels: stride-2 conv blocks (paper: 5 blocks, kernel 4, 32-64-128-256-256).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PixelCodecConfig {
    pub channels: Vec<usize>,
    /// GroupNorm groups; the paper does not say, we use 8 (every width divides by it).
    pub groups: usize,
}

impl Default for PixelCodecConfig {
    fn default() -> Self {
        Self {
            channels: vec![32, 64, 128, 256, 256],
            groups: 8,
        }
    }
}

/// `φ`: the action-sequence Transformer (Tab. `tab:hparams`, "Transformer Action encoder").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ActionEncoderConfig {
    pub d_model: usize,
    pub layers: usize,
    pub heads: usize,
    pub ffn_mult: usize,
    pub dropout: f64,
    /// Local attention window: a token attends to keys at distance `≤ window / 2`.
    pub window: usize,
    pub rope_theta: f32,
    /// Beyond the paper (0 = off, the paper's φ): width of a fixed sinusoidal code of `ln K`
    /// concatenated to the pooled `z_a`, so that `g` is told the horizon (see [`crate::action`]).
    #[serde(skip_serializing_if = "is_zero")]
    pub horizon_code: usize,
    /// Beyond the paper (off: the paper's φ): the last real step's token concatenated to the
    /// mean, so that the end state's recent actions are not diluted by `1 / K` (see
    /// [`crate::action`]).
    #[serde(skip_serializing_if = "is_false")]
    pub last_token: bool,
    /// Beyond the paper (off: the paper's φ): token `i` sees `i − window ..= i` instead of
    /// `|i − j| ≤ window / 2`, so one pass encodes every prefix (see [`crate::action`]).
    #[serde(skip_serializing_if = "is_false")]
    pub causal: bool,
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

fn is_false(b: &bool) -> bool {
    !*b
}

impl ActionEncoderConfig {
    /// The width of `z_a`: the pooled embedding and the options appended to it.
    pub fn z_width(&self) -> usize {
        self.d_model * (1 + self.last_token as usize) + self.horizon_code
    }

    /// The keys a token sees before and after itself.
    pub fn reach(&self) -> (usize, usize) {
        match self.causal {
            false => (self.window / 2, self.window / 2),
            true => (self.window, 0),
        }
    }
}

impl Default for ActionEncoderConfig {
    fn default() -> Self {
        Self {
            d_model: 256,
            layers: 5,
            heads: 4,
            ffn_mult: 4,
            dropout: 0.1,
            window: 20,
            rope_theta: 10_000.0,
            horizon_code: 0,
            last_token: false,
            causal: false,
        }
    }
}

/// `g`: the FiLM residual MLP (Tab. `tab:hparams`, "Dynamics module").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct DynamicsConfig {
    pub hidden: usize,
    pub blocks: usize,
}

impl Default for DynamicsConfig {
    fn default() -> Self {
        Self {
            hidden: 512,
            blocks: 10,
        }
    }
}

/// The whole DPWM of Eq. (`eq:pipeline`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DpwmConfig {
    pub obs: ObsSpace,
    pub actions: ActionSpace,
    /// Width of `s_t = E(o_t)` (paper: 256).
    #[serde(default = "default_latent")]
    pub latent: usize,
    #[serde(default)]
    pub state_encoder: StateEncoderConfig,
    #[serde(default)]
    pub pixel_codec: PixelCodecConfig,
    #[serde(default)]
    pub action_encoder: ActionEncoderConfig,
    #[serde(default)]
    pub dynamics: DynamicsConfig,
    /// Beyond the paper (off by default): for states, `g`'s head predicts the change,
    /// `x̂_{t+K} = x_t + head(h)` in normalized space, as the one-step model and ADM do.
    #[serde(default, skip_serializing_if = "is_false")]
    pub residual: bool,
    /// Beyond the paper, with `residual`: `x̂_{t+K} = σ(3 + γ) ⊙ x_t + Δ`, the head giving both
    /// `Δ` and a per-dimension gate `γ` on `x_t`, so that far horizons can let go of `x_t`
    /// (the gate starts near 1: `σ(3) ≈ 0.95`).
    #[serde(default, skip_serializing_if = "is_false")]
    pub residual_gate: bool,
}

fn default_latent() -> usize {
    256
}

impl DpwmConfig {
    /// The paper's model for the given spaces.
    pub fn new(obs: ObsSpace, actions: ActionSpace) -> Self {
        Self {
            obs,
            actions,
            latent: default_latent(),
            state_encoder: Default::default(),
            pixel_codec: Default::default(),
            action_encoder: Default::default(),
            dynamics: Default::default(),
            residual: false,
            residual_gate: false,
        }
    }

    /// A named preset: `paper` (Tab. `tab:hparams`), `cpu-small` (sized for 2 CPU cores), or
    /// `cpu-recipe`: cpu-small with the options that won at CPU scale (docs/results.md): the
    /// gated residual output (states), a 16-wide horizon code and no dropout.
    pub fn preset(name: &str, obs: ObsSpace, actions: ActionSpace) -> Result<Self> {
        let mut c = Self::new(obs, actions);
        match name {
            "paper" => {}
            "cpu-recipe" => {
                c = Self::preset("cpu-small", obs, actions)?;
                c.residual = matches!(obs, ObsSpace::State { .. });
                c.residual_gate = c.residual;
                c.action_encoder.horizon_code = 16;
                c.action_encoder.dropout = 0.0;
            }
            "cpu-small" => {
                c.latent = 128;
                c.state_encoder.width = 128;
                c.pixel_codec.channels = vec![16, 32, 64, 64, 64];
                c.action_encoder = ActionEncoderConfig {
                    d_model: 128,
                    layers: 2,
                    ..Default::default()
                };
                c.dynamics = DynamicsConfig {
                    hidden: 256,
                    blocks: 4,
                };
            }
            other => return Err(unknown_preset(other, "paper, cpu-small, cpu-recipe")),
        }
        Ok(c)
    }
}

/// The one-step autoregressive baseline `f(s, a) → s'` (paper Sec. 3.1, Eq. `eq:1_step_loss`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OneStepConfig {
    pub obs: ObsSpace,
    pub actions: ActionSpace,
    #[serde(default = "default_one_step_width")]
    pub width: usize,
    /// Number of hidden Linear+SiLU layers before the output Linear.
    #[serde(default = "default_one_step_layers")]
    pub layers: usize,
}

fn default_one_step_width() -> usize {
    512
}
fn default_one_step_layers() -> usize {
    4
}

impl OneStepConfig {
    pub fn preset(name: &str, obs: ObsSpace, actions: ActionSpace) -> Result<Self> {
        let (width, layers) = match name {
            "paper" => (default_one_step_width(), default_one_step_layers()),
            "cpu-small" => (256, 3),
            other => return Err(unknown_preset(other, "paper, cpu-small")),
        };
        Ok(Self {
            obs,
            actions,
            width,
            layers,
        })
    }
}

/// ADM, the any-step GRU dynamics model (Lin et al., ICLR'25).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AdmConfig {
    pub obs: ObsSpace,
    pub actions: ActionSpace,
    #[serde(default = "default_adm_hidden")]
    pub hidden: usize,
    #[serde(default = "default_adm_layers")]
    pub gru_layers: usize,
    #[serde(default = "default_adm_blocks")]
    pub res_blocks: usize,
    #[serde(default = "default_dropout")]
    pub dropout: f64,
    /// Largest backtracking length `m` of the rollout (published: 3).
    #[serde(default = "default_adm_m")]
    pub m: usize,
}

fn default_adm_hidden() -> usize {
    200
}
fn default_adm_layers() -> usize {
    3
}
fn default_adm_blocks() -> usize {
    4
}
fn default_dropout() -> f64 {
    0.1
}
fn default_adm_m() -> usize {
    3
}

impl AdmConfig {
    pub fn preset(name: &str, obs: ObsSpace, actions: ActionSpace) -> Result<Self> {
        let (hidden, gru_layers, res_blocks) = match name {
            "paper" => (
                default_adm_hidden(),
                default_adm_layers(),
                default_adm_blocks(),
            ),
            "cpu-small" => (128, 2, 2),
            other => return Err(unknown_preset(other, "paper, cpu-small")),
        };
        Ok(Self {
            obs,
            actions,
            hidden,
            gru_layers,
            res_blocks,
            dropout: default_dropout(),
            m: default_adm_m(),
        })
    }
}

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
    /// Builds `kind` (`dpwm`, `one_step`, `adm`) with preset `preset` for environment `env`.
    pub fn preset(kind: &str, preset: &str, env: &str) -> Result<Self> {
        let (obs, actions) = env_spaces(env)?;
        Ok(match kind {
            "dpwm" => ModelConfig::Dpwm(DpwmConfig::preset(preset, obs, actions)?),
            "one_step" => ModelConfig::OneStep(OneStepConfig::preset(preset, obs, actions)?),
            "adm" => ModelConfig::Adm(AdmConfig::preset(preset, obs, actions)?),
            "mosim" => {
                unknown_preset_check(preset)?;
                ModelConfig::Mosim(MoSimConfig::new(env, obs, actions)?)
            }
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

    /// Rejects sizes the modules cannot be built with, before any tensor is allocated.
    pub fn validate(&self) -> Result<()> {
        let bad = |m: String| Err(Error::Config(m));
        if self.obs().numel() == 0 {
            return bad("observation has no values".into());
        }
        match self.actions() {
            ActionSpace::Continuous { dim: 0 } | ActionSpace::Discrete { n: 0 } => {
                return bad("action space is empty".into());
            }
            _ => {}
        }
        match self {
            ModelConfig::Dpwm(c) => {
                let a = &c.action_encoder;
                if a.heads == 0 || a.d_model % a.heads != 0 || (a.d_model / a.heads) % 2 != 0 {
                    return bad(format!(
                        "d_model {} must split into {} heads of even size",
                        a.d_model, a.heads
                    ));
                }
                if !(0.0..1.0).contains(&a.dropout) {
                    return bad(format!("dropout {} must be in [0, 1)", a.dropout));
                }
                if a.horizon_code % 2 != 0 || a.horizon_code > 256 {
                    return bad(format!(
                        "horizon_code {} must be an even width of at most 256",
                        a.horizon_code
                    ));
                }
                if c.residual && !matches!(c.obs, ObsSpace::State { .. }) {
                    return bad("the residual output is for state observations".into());
                }
                if c.residual_gate && !c.residual {
                    return bad("residual_gate needs residual = true".into());
                }
                if let ObsSpace::Pixels { height, width, .. } = c.obs {
                    let n = c.pixel_codec.channels.len() as u32;
                    let f = 1usize << n;
                    if n == 0 || height % f != 0 || width % f != 0 {
                        return bad(format!("a {height}×{width} frame does not halve {n} times"));
                    }
                    if c.pixel_codec
                        .channels
                        .iter()
                        .any(|ch| ch % c.pixel_codec.groups != 0)
                    {
                        return bad(format!(
                            "channels {:?} must divide into {} groups",
                            c.pixel_codec.channels, c.pixel_codec.groups
                        ));
                    }
                }
                Ok(())
            }
            ModelConfig::OneStep(c) if !matches!(c.obs, ObsSpace::State { .. }) => {
                bad("the one-step baseline takes state observations".into())
            }
            ModelConfig::Adm(c) if !matches!(c.obs, ObsSpace::State { .. }) => {
                bad("ADM takes state observations".into())
            }
            ModelConfig::Adm(c) if c.m == 0 => bad("ADM needs m ≥ 1".into()),
            ModelConfig::Adm(c) if !(0.0..1.0).contains(&c.dropout) => {
                bad(format!("dropout {} must be in [0, 1)", c.dropout))
            }
            ModelConfig::Mosim(c) => c.validate().map_err(Error::Config),
            _ => Ok(()),
        }
    }
}

/// MoSim has one size for every preset; the name must still be a known one.
fn unknown_preset_check(name: &str) -> Result<()> {
    match name {
        "paper" | "cpu-small" => Ok(()),
        other => Err(unknown_preset(other, "paper, cpu-small")),
    }
}

fn unknown_preset(name: &str, known: &str) -> Error {
    Error::Config(format!("unknown preset '{name}' (known: {known})"))
}
