//! The baselines' configs (paper Sec. 3.1): the one-step MLP, ADM and MoSim.

use serde::{Deserialize, Serialize};

use super::check::{
    MAX_HORIZON, bad, check_dropout, check_state, depth, unknown_preset, width, within,
};
use super::env::{ActionSpace, Env, ObsSpace};
use crate::error::Result;

/// The published sizes, which a file or TOML table that leaves a field out gets.
mod paper {
    pub fn one_step_width() -> usize {
        512
    }
    pub fn one_step_layers() -> usize {
        4
    }
    pub fn adm_hidden() -> usize {
        200
    }
    pub fn adm_gru_layers() -> usize {
        3
    }
    pub fn adm_res_blocks() -> usize {
        4
    }
    pub fn adm_dropout() -> f64 {
        0.1
    }
    pub fn adm_m() -> usize {
        3
    }
    pub fn mosim_substeps() -> usize {
        2
    }
}

/// The one-step autoregressive baseline `f(s, a) → s'` (paper Sec. 3.1, Eq. `eq:1_step_loss`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OneStepConfig {
    pub obs: ObsSpace,
    pub actions: ActionSpace,
    #[serde(default = "paper::one_step_width")]
    pub width: usize,
    /// Number of hidden Linear+SiLU layers before the output Linear.
    #[serde(default = "paper::one_step_layers")]
    pub layers: usize,
}

impl OneStepConfig {
    /// `paper`: 4 layers of 512 (this file's `mod paper`); `cpu-small`: 3 of 256.
    pub fn preset(name: &str, obs: ObsSpace, actions: ActionSpace) -> Result<Self> {
        let (width, layers) = match name {
            "paper" => (paper::one_step_width(), paper::one_step_layers()),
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

    pub fn validate(&self) -> Result<()> {
        check_state(self.obs, "the one-step baseline")?;
        width("width", self.width)?;
        depth("layers", self.layers, 1)
    }
}

/// ADM, the any-step GRU dynamics model (Lin et al., ICLR'25).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AdmConfig {
    pub obs: ObsSpace,
    pub actions: ActionSpace,
    #[serde(default = "paper::adm_hidden")]
    pub hidden: usize,
    #[serde(default = "paper::adm_gru_layers")]
    pub gru_layers: usize,
    #[serde(default = "paper::adm_res_blocks")]
    pub res_blocks: usize,
    #[serde(default = "paper::adm_dropout")]
    pub dropout: f64,
    /// Largest backtracking length `m` of the rollout (published: 3).
    #[serde(default = "paper::adm_m")]
    pub m: usize,
}

impl AdmConfig {
    /// `paper`: a 3-layer GRU of 200, 4 residual blocks; `cpu-small`: 2 layers of 128, 2 blocks.
    /// Both: dropout 0.1, `m = 3`.
    pub fn preset(name: &str, obs: ObsSpace, actions: ActionSpace) -> Result<Self> {
        let (hidden, gru_layers, res_blocks) = match name {
            "paper" => (
                paper::adm_hidden(),
                paper::adm_gru_layers(),
                paper::adm_res_blocks(),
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
            dropout: paper::adm_dropout(),
            m: paper::adm_m(),
        })
    }

    pub fn validate(&self) -> Result<()> {
        check_state(self.obs, "ADM")?;
        width("hidden", self.hidden)?;
        depth("gru_layers", self.gru_layers, 1)?;
        depth("res_blocks", self.res_blocks, 0)?;
        // The paper's long-horizon ADM has m = 100: any horizon a prediction takes is allowed.
        within("m (backtracking length)", self.m, 1, MAX_HORIZON)?;
        check_dropout(self.dropout)
    }
}

/// A residual MLP: Linear to `width`, `blocks` × `LN(x + SiLU(W x))`, Linear out.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ResMlpConfig {
    pub blocks: usize,
    pub width: usize,
}

impl ResMlpConfig {
    fn validate(&self, name: &str) -> Result<()> {
        depth(&format!("{name}.blocks"), self.blocks, 0)?;
        width(&format!("{name}.width"), self.width)
    }
}

/// MoSim, the neural ODE baseline (`baselines::mosim`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MoSimConfig {
    pub obs: ObsSpace,
    pub actions: ActionSpace,
    /// Sizes of `qpos` and `qvel`; the state is `[qpos, qvel]`.
    pub nq: usize,
    pub nv: usize,
    /// Control timestep `Δt` in seconds: one prediction step.
    pub dt: f64,
    /// RK4 steps per control step.
    #[serde(default = "paper::mosim_substeps")]
    pub substeps: usize,
    /// The first joint is a free joint (`qpos[0..7]`: position, quaternion; `qvel[0..6]`).
    #[serde(default)]
    pub free_joint: bool,
    pub m_net: ResMlpConfig,
    pub b_net: ResMlpConfig,
    pub a_net: ResMlpConfig,
    pub c_net: ResMlpConfig,
    /// The normalizer of the networks' inputs (the trainer sets the dataset's); empty: identity.
    #[serde(default)]
    pub state_mean: Vec<f32>,
    #[serde(default)]
    pub state_std: Vec<f32>,
}

impl MoSimConfig {
    /// The same small residual MLPs for every preset (`paper`, `cpu-small`): 3×64 for `M` and
    /// `B`, 3×32 for `A`, 5×64 for `C`; 2 RK4 substeps; the physics of `env`.
    pub fn preset(name: &str, env: &Env) -> Result<Self> {
        if !matches!(name, "paper" | "cpu-small") {
            return Err(unknown_preset(name, "paper, cpu-small"));
        }
        let Some(p) = env.physics else {
            let tasks = "cheetah-run, hopper-hop, walker-run, humanoid-walk";
            return Err(crate::error::Error::Config(format!(
                "MoSim needs a physics task ({tasks}), not '{}'",
                env.name
            )));
        };
        let mlp = |blocks, width| ResMlpConfig { blocks, width };
        Ok(Self {
            obs: env.obs,
            actions: env.actions,
            nq: p.nq,
            nv: p.nv,
            dt: p.dt,
            substeps: paper::mosim_substeps(),
            free_joint: p.free_joint,
            m_net: mlp(3, 64),
            b_net: mlp(3, 64),
            a_net: mlp(3, 32),
            c_net: mlp(5, 64),
            state_mean: vec![],
            state_std: vec![],
        })
    }

    pub fn validate(&self) -> Result<()> {
        check_state(self.obs, "MoSim")?;
        let dim = self.obs.numel();
        if self.nq + self.nv != dim {
            return bad(format!("nq {} + nv {} ≠ state dim {dim}", self.nq, self.nv));
        }
        if self.free_joint && (self.nq != self.nv + 1 || self.nq < 7) {
            return bad("a free joint needs nq = nv + 1 ≥ 7".into());
        }
        if !self.free_joint && self.nq != self.nv {
            return bad(format!(
                "without a free joint nq must equal nv (got nq {}, nv {})",
                self.nq, self.nv
            ));
        }
        // A control step of at most a second, in at most 64 RK4 steps: bounded work per step
        // and a step the physical prior can integrate.
        within("dt", self.dt, 1e-6, 1.0)?;
        within("substeps", self.substeps, 1, 64)?;
        let nets = [&self.m_net, &self.b_net, &self.a_net, &self.c_net];
        for (net, name) in nets.into_iter().zip(["m_net", "b_net", "a_net", "c_net"]) {
            net.validate(name)?;
        }
        let stats = [&self.state_mean, &self.state_std];
        if stats.iter().any(|s| !s.is_empty() && s.len() != dim) {
            return bad(format!(
                "state_mean/state_std must have {dim} values or none"
            ));
        }
        if self.state_std.iter().any(|&s| !(1e-6..=1e6).contains(&s)) {
            return bad("state_std must be in 1e-6..=1e6".into());
        }
        if self.state_mean.iter().any(|&m| !(-1e6..=1e6).contains(&m)) {
            return bad("state_mean must be in -1e6..=1e6".into());
        }
        Ok(())
    }
}
