//! A run's TOML config: dataset, model, training and evaluation settings. Unknown keys are
//! errors; every default is the paper's (Tab. `tab:hparams`) except the step budget.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use dpwm::{AdmConfig, ModelConfig};
use serde::{Deserialize, Serialize};

use crate::data::Dataset;
use crate::windows::HorizonDist;

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunConfig {
    /// Run name; the run directory defaults to `runs/<name>`.
    pub name: String,
    /// Dataset directory (docs/data-format.md), relative to the working directory.
    pub data: PathBuf,
    pub model: ModelSpec,
    #[serde(default)]
    pub train: TrainConfig,
    #[serde(default)]
    pub eval: EvalConfig,
}

/// `kind` and `preset` build the model for the dataset's environment; `config` (a full
/// `dpwm::ModelConfig`) replaces the preset when given.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    pub kind: String,
    #[serde(default = "paper")]
    pub preset: String,
    pub config: Option<ModelConfig>,
    /// DPWM options beyond the paper, over the preset (docs/results.md, "CPU recipe"): the
    /// residual state output (and its gate), the horizon code's width, the last-token readout,
    /// the causal window, φ's dropout, the frames a pixel model reads, its skip path, its
    /// ball head and the ball's course that head reads.
    pub residual: Option<bool>,
    pub residual_gate: Option<bool>,
    pub horizon_code: Option<usize>,
    pub last_token: Option<bool>,
    pub causal: Option<bool>,
    pub dropout: Option<f64>,
    pub frames: Option<usize>,
    pub skip: Option<usize>,
    pub ball: Option<bool>,
    pub ball_track: Option<bool>,
    pub ball_bounce: Option<bool>,
    pub ball_serve: Option<bool>,
    pub ball_sharp: Option<f32>,
}

fn paper() -> String {
    "paper".into()
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrainConfig {
    /// Optimizer steps (the paper's 3600 epochs × 2000 updates do not fit 2 CPU cores).
    pub steps: u64,
    pub batch: usize,
    pub lr: f64,
    /// End of the cosine schedule.
    pub lr_min: f64,
    /// Steps of linear warm-up from 0 to `lr` before the cosine (0: none, the paper's).
    pub warmup: u64,
    /// Largest training horizon: 100 for DPWM, 1 for the one-step model, `m` for ADM.
    pub k_max: usize,
    pub horizon: HorizonDist,
    /// Horizons each window supervises (1: its own `K`, the paper's objective): `K` and
    /// `prefix_targets − 1` prefixes drawn uniformly from `1..=K` (beyond the paper; a causal
    /// DPWM encodes them in one pass of φ, docs/results.md).
    pub prefix_targets: usize,
    /// Global gradient-norm clipping.
    pub clip: f64,
    pub seed: u64,
    pub checkpoint_every: u64,
    /// Parts of similar K a batch is cut into (padding saving only; the loss is unchanged).
    pub buckets: usize,
    /// Shards a batch is split into, each differentiated on its own thread where there is one
    /// (see `train::train_step`). The numbers depend on `shards`, not on the thread count.
    pub shards: usize,
    /// Weights file to start from instead of a fresh init (fine-tuning; fresh Adam moments). Its
    /// model config and normalization must be this run's.
    pub init: Option<PathBuf>,
    /// With `init`: keep its state normalization instead of fitting this dataset's (a warm start
    /// on a grown dataset, as the model-based RL rounds do; beyond the paper).
    pub init_normalizer: bool,
    /// Frames only (beyond the paper; 0, the plain MSE, by default): values that changed since
    /// the start frame weigh `1 + change_weight` in the loss (`train::change_weight`), so that
    /// the few pixels of the objects that moved are not drowned by the static background.
    pub change_weight: f64,
    /// With `model.ball` (beyond the paper; 0 by default): the weight `λ` of the ball head's loss
    /// against the ball located in each true frame (`dpwm::ball::Labels`).
    pub ball_weight: f64,
    /// With `ball_weight` and `model.ball_serve` (beyond the paper; off by default): where the
    /// last input frame shows no ball, the head's distance is to the nearest mirror image of the
    /// true ball about the serve's place (`dpwm::ball::Labels`), so that it picks a serve's way.
    pub ball_mirror: bool,
    /// With `model.ball` (beyond the paper; 1 by default): the ball head's learning rate as a
    /// multiple of `lr` (a head grown onto a trained model starts far from where it goes).
    pub ball_lr_scale: f64,
}

impl Default for TrainConfig {
    fn default() -> Self {
        Self {
            steps: 2000,
            batch: 256,
            lr: 3e-4,
            lr_min: 1e-10,
            warmup: 0,
            k_max: 100,
            horizon: HorizonDist::Uniform,
            prefix_targets: 1,
            clip: 1.0,
            seed: 0,
            checkpoint_every: 200,
            buckets: 4,
            shards: 2,
            init: None,
            init_normalizer: false,
            change_weight: 0.0,
            ball_weight: 0.0,
            ball_mirror: false,
            ball_lr_scale: 1.0,
        }
    }
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EvalConfig {
    /// Horizons of the table (paper Tab. 1).
    pub horizons: Vec<usize>,
    /// Horizons of the MSE-vs-K curve.
    pub curve: Vec<usize>,
    /// Windows per horizon, from the evaluation split.
    pub windows: usize,
    pub seed: u64,
    pub batch: usize,
}

impl Default for EvalConfig {
    fn default() -> Self {
        let curve = [1, 2, 4, 8, 16, 25, 35, 50, 70, 100, 125, 150, 175, 200].to_vec();
        Self {
            horizons: vec![1, 16, 100, 200],
            curve,
            windows: 256,
            seed: 0,
            batch: 64,
        }
    }
}

impl EvalConfig {
    /// The table's horizons and the curve's, sorted, each once.
    pub fn all_horizons(&self) -> Vec<usize> {
        let mut h: Vec<usize> = self.horizons.iter().chain(&self.curve).copied().collect();
        h.sort_unstable();
        h.dedup();
        h
    }
}

/// `value` in `lo..=hi`, else an error naming the setting.
fn within(name: &str, value: u64, lo: u64, hi: u64) -> Result<()> {
    match (lo..=hi).contains(&value) {
        true => Ok(()),
        false => bail!("{name} = {value} is outside {lo}..={hi}"),
    }
}

impl RunConfig {
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read config {}", path.display()))?;
        Self::parse(&text).with_context(|| format!("config {}", path.display()))
    }

    /// Parses and checks a config's TOML text.
    pub fn parse(text: &str) -> Result<Self> {
        let c: Self = toml::from_str(text)?;
        c.check()?;
        Ok(c)
    }

    /// Every numeric setting within its bounds (docs/reliability.md), named when it is not.
    fn check(&self) -> Result<()> {
        let (t, e) = (&self.train, &self.eval);
        let k = dpwm::MAX_HORIZON as u64;
        within("train.prefix_targets", t.prefix_targets as u64, 1, 256)?;
        within("train.k_max", t.k_max as u64, 1, k)?;
        within("train.batch", t.batch as u64, 1, 65_536)?;
        within("train.steps", t.steps, 1, 1_000_000_000)?;
        within("train.warmup", t.warmup, 0, t.steps)?;
        within("train.checkpoint_every", t.checkpoint_every, 1, u64::MAX)?;
        within("train.buckets", t.buckets as u64, 1, 64)?;
        within("train.shards", t.shards as u64, 1, 64)?;
        if !(0.0..=1000.0).contains(&t.change_weight) {
            bail!(
                "train.change_weight = {} is outside 0..=1000",
                t.change_weight
            );
        }
        if !(0.0..=1000.0).contains(&t.ball_weight) {
            bail!("train.ball_weight = {} is outside 0..=1000", t.ball_weight);
        }
        if !(t.ball_lr_scale > 0.0 && t.ball_lr_scale <= 1000.0) {
            bail!(
                "train.ball_lr_scale = {} is outside (0, 1000]",
                t.ball_lr_scale
            );
        }
        if !(t.lr > 0.0 && t.lr <= 1.0 && t.lr_min >= 0.0 && t.lr_min <= t.lr) {
            bail!(
                "train.lr must be in (0, 1] and train.lr_min in [0, lr] (got {} and {})",
                t.lr,
                t.lr_min
            );
        }
        if !(t.clip.is_finite() && t.clip > 0.0) {
            bail!("train.clip must be positive and finite (got {})", t.clip);
        }
        if e.horizons.is_empty() {
            bail!("eval.horizons must name at least one horizon");
        }
        for h in e.horizons.iter().chain(&e.curve) {
            within("eval horizon", *h as u64, 1, k)?;
        }
        within("eval.windows", e.windows as u64, 1, 1_000_000)?;
        within("eval.batch", e.batch as u64, 1, 65_536)?;
        if self.model.kind == "one_step" && t.k_max != 1 {
            bail!(
                "train.k_max must be 1 for the one-step model (got {}): it is trained on Eq. 1_step_loss",
                t.k_max
            );
        }
        Ok(())
    }

    /// The model config for `data`: the preset for its environment (or the given config), with
    /// ADM's backtracking length `m` set to `train.k_max` and MoSim's input normalizer to the
    /// dataset's, checked against the dataset's spaces.
    pub fn model_config(&self, data: &Dataset) -> Result<ModelConfig> {
        let mut c = match &self.model.config {
            Some(c) => c.clone(),
            None => ModelConfig::preset(&self.model.kind, &self.model.preset, &data.meta.env)?,
        };
        let m = &self.model;
        match &mut c {
            ModelConfig::Dpwm(d) => {
                d.residual = m.residual.unwrap_or(d.residual);
                d.residual_gate = m.residual_gate.unwrap_or(d.residual_gate);
                d.frames = m.frames.unwrap_or(d.frames);
                d.skip = m.skip.unwrap_or(d.skip);
                d.ball = m.ball.unwrap_or(d.ball);
                d.ball_track = m.ball_track.unwrap_or(d.ball_track);
                d.ball_bounce = m.ball_bounce.unwrap_or(d.ball_bounce);
                d.ball_serve = m.ball_serve.unwrap_or(d.ball_serve);
                d.ball_sharp = m.ball_sharp.unwrap_or(d.ball_sharp);
                let a = &mut d.action_encoder;
                a.horizon_code = m.horizon_code.unwrap_or(a.horizon_code);
                a.last_token = m.last_token.unwrap_or(a.last_token);
                a.causal = m.causal.unwrap_or(a.causal);
                a.dropout = m.dropout.unwrap_or(a.dropout);
            }
            _ if m.residual.is_some()
                || m.residual_gate.is_some()
                || m.horizon_code.is_some()
                || m.last_token.is_some()
                || m.causal.is_some()
                || m.dropout.is_some()
                || m.frames.is_some()
                || m.skip.is_some()
                || m.ball.is_some()
                || m.ball_track.is_some()
                || m.ball_bounce.is_some()
                || m.ball_serve.is_some()
                || m.ball_sharp.is_some() =>
            {
                bail!(
                    "model.residual, model.residual_gate, model.horizon_code, model.last_token, model.causal, model.dropout, model.frames, model.skip, model.ball, model.ball_track, model.ball_bounce, model.ball_serve and model.ball_sharp are DPWM options"
                )
            }
            _ => {}
        }
        match &mut c {
            ModelConfig::Adm(AdmConfig { m, .. }) => *m = self.train.k_max,
            ModelConfig::Mosim(m) => {
                if let Some(n) = data.normalizer()? {
                    (m.state_mean, m.state_std) = (n.mean, n.std);
                }
            }
            _ => {}
        }
        c.validate()?;
        if c.kind() != self.model.kind {
            bail!(
                "model.kind is {} but model.config is a {}",
                self.model.kind,
                c.kind()
            );
        }
        data.check_fits(&c, "model.config")?;
        Ok(c)
    }
}
