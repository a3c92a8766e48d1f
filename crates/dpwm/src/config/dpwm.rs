//! DPWM's configs (Tab. `tab:hparams`): `E`/`D`, `φ`, `g` and their composition.

use serde::{Deserialize, Serialize};

use super::check::{
    MAX_HORIZON, bad, check_dropout, depth, is_false, is_one, is_zero, is_zero_f32, unknown_preset,
    width, within,
};
use super::env::{ActionSpace, ObsSpace};
use crate::error::Result;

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
    #[serde(default = "paper_latent")]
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
    /// Beyond the paper (1: the paper's `E(o_t)`): a pixel model reads the last `frames` frames,
    /// `E(o_{t−frames+1}, …, o_t)` stacked as channels, so that its input holds motion (where
    /// Pong's ball is going). `D` still draws one frame.
    #[serde(default = "one_frame", skip_serializing_if = "is_one")]
    pub frames: usize,
    /// Beyond the paper (0: off): a pixel model's `D` also reads `E`'s features after its
    /// `skip`-th block, through a 3×3 convolution scaled per channel by `ŝ_{t+K}`
    /// (`crate::skip`), so small objects need not pass the latent.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub skip: usize,
    /// Beyond the paper (off by default): a pixel model's head on `ŝ_{t+K}` guesses where Pong's
    /// ball is and draws it there (`crate::ball`).
    #[serde(default, skip_serializing_if = "is_false")]
    pub ball: bool,
    /// Beyond the paper (off by default), with `ball` and two or more frames: the ball head also
    /// reads the ball's course as the last two input frames show it (`crate::track`).
    #[serde(default, skip_serializing_if = "is_false")]
    pub ball_track: bool,
    /// Beyond the paper (off by default), with `ball_track`: the straight line's column is also
    /// reflected at the paddles' faces (`crate::track::FACES`), as if every paddle returned the
    /// ball; the head learns the misses.
    #[serde(default, skip_serializing_if = "is_false")]
    pub ball_bounce: bool,
    /// Beyond the paper (off by default), with `ball_track`: where the last input frame shows no
    /// ball, the straight line starts at the court's centre (`crate::track::SERVE`), where Pong
    /// serves it; the head learns when and where to.
    #[serde(default, skip_serializing_if = "is_false")]
    pub ball_serve: bool,
    /// Beyond the paper (0: off), with `ball`: in predictions (not in training, whose loss
    /// reads the soft ball) the ball is drawn whole where the head's presence `p ≥ ball_sharp`
    /// and not at all below — the frame's likeliest ball rather than its expected one, which
    /// the squared error prefers faint where the ball's place is unsure.
    #[serde(default, skip_serializing_if = "is_zero_f32")]
    pub ball_sharp: f32,
}

fn paper_latent() -> usize {
    256
}

fn one_frame() -> usize {
    1
}

impl DpwmConfig {
    /// The paper's model for the given spaces.
    pub fn new(obs: ObsSpace, actions: ActionSpace) -> Self {
        Self {
            obs,
            actions,
            latent: paper_latent(),
            state_encoder: Default::default(),
            pixel_codec: Default::default(),
            action_encoder: Default::default(),
            dynamics: Default::default(),
            residual: false,
            residual_gate: false,
            frames: one_frame(),
            skip: 0,
            ball: false,
            ball_track: false,
            ball_bounce: false,
            ball_serve: false,
            ball_sharp: 0.0,
        }
    }

    /// A named preset: `paper` (Tab. `tab:hparams`), `cpu-small` (sized for 2 CPU cores), or
    /// `cpu-recipe`: cpu-small with the options that won at CPU scale (docs/results.md): the
    /// gated residual output (states), a 16-wide horizon code, no dropout, the last-token
    /// readout and the causal window (the recipe trains it with `prefix_targets = 8`).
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
                c.action_encoder.last_token = true;
                c.action_encoder.causal = true;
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

    /// Rejects sizes the modules cannot be built with and values outside their bounds.
    pub fn validate(&self) -> Result<()> {
        let (c, a) = (self, &self.action_encoder);
        width("latent", c.latent)?;
        width("state_encoder.width", c.state_encoder.width)?;
        depth("state_encoder.layers", c.state_encoder.layers, 1)?;
        width("action_encoder.d_model", a.d_model)?;
        depth("action_encoder.layers", a.layers, 1)?;
        depth("action_encoder.heads", a.heads, 1)?;
        within("action_encoder.ffn_mult", a.ffn_mult, 1, 16)?;
        within("action_encoder.window", a.window, 0, 2 * MAX_HORIZON)?;
        within("action_encoder.rope_theta", a.rope_theta, 1.0, 1e9)?;
        width("dynamics.hidden", c.dynamics.hidden)?;
        depth("dynamics.blocks", c.dynamics.blocks, 1)?;
        if a.d_model % a.heads != 0 || (a.d_model / a.heads) % 2 != 0 {
            return bad(format!(
                "d_model {} must split into {} heads of even size",
                a.d_model, a.heads
            ));
        }
        check_dropout(a.dropout)?;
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
        within("frames", c.frames, 1, 4)?;
        if c.frames > 1 && !matches!(c.obs, ObsSpace::Pixels { .. }) {
            return bad("frames > 1 is for pixel observations".into());
        }
        if c.skip > 0 && !matches!(c.obs, ObsSpace::Pixels { .. }) {
            return bad("skip is for pixel observations".into());
        }
        if c.ball && !matches!(c.obs, ObsSpace::Pixels { channels: 3, .. }) {
            return bad("ball is for RGB pixel observations (Pong's ball)".into());
        }
        if c.ball_track && !(c.ball && c.frames >= 2) {
            return bad(
                "ball_track needs ball = true and frames >= 2 (the ball's velocity)".into(),
            );
        }
        if c.ball_sharp != 0.0 && !(c.ball && c.ball_sharp > 0.0 && c.ball_sharp < 1.0) {
            return bad(format!(
                "ball_sharp = {} needs ball = true and a presence in (0, 1) (0: off)",
                c.ball_sharp
            ));
        }
        if c.ball_bounce && !c.ball_track {
            return bad("ball_bounce needs ball_track = true (the line it reflects)".into());
        }
        if c.ball_serve && !c.ball_track {
            return bad("ball_serve needs ball_track = true (the line it starts)".into());
        }
        if let ObsSpace::Pixels { height, width, .. } = c.obs {
            let p = &c.pixel_codec;
            let n = p.channels.len();
            within("pixel_codec.channels (blocks)", n, 1, 8)?;
            within("skip (an inner block of E)", c.skip, 0, n - 1)?;
            let f = 1usize << n;
            if height % f != 0 || width % f != 0 {
                return bad(format!("a {height}×{width} frame does not halve {n} times"));
            }
            for (i, &ch) in p.channels.iter().enumerate() {
                within(&format!("pixel_codec.channels[{i}]"), ch, 1, 1024)?;
            }
            depth("pixel_codec.groups", p.groups, 1)?;
            if p.channels.iter().any(|ch| ch % p.groups != 0) {
                return bad(format!(
                    "channels {:?} must divide into {} groups",
                    c.pixel_codec.channels, c.pixel_codec.groups
                ));
            }
        }
        Ok(())
    }
}
