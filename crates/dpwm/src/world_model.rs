//! The interface every model shares, and [`Model`]: a network with its metadata, taking and
//! returning raw observations.

use burn::tensor::{Device, Tensor, TensorData};

use crate::baselines::{Adm, MoSim, OneStep};
use crate::config::{ModelConfig, ObsSpace};
use crate::error::{Error, Result, check_finite, check_len};
use crate::init::reinit;
use crate::input::{ActionBatch, Normalizer, repeat_rows};
use crate::model::Dpwm;
use crate::weights::{Metadata, Provenance};

/// Longest action sequence a prediction accepts: 10× the paper's `K_max`. (Attention is banded,
/// so cost grows linearly in `T`; the limit bounds the work one call can ask for.)
pub const MAX_HORIZON: usize = 1000;

/// What a world model computes, on normalized observations (states) or `[0, 1]` frames.
pub trait WorldModel {
    /// One call of the network: the training forward pass. For DPWM and ADM this predicts each
    /// sample's endpoint `ŝ_{t+K}` directly; for the one-step model it is its rollout.
    fn forward(&self, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<2>;
    /// The model's own long-horizon prediction at each sample's `K`: direct for DPWM,
    /// autoregressive for the one-step model, backtracking for ADM.
    fn rollout(&self, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<2>;
    /// For a one-sample batch of `T` actions, `[T, D]`: the prediction after every prefix `1..=T`.
    fn prefixes(&self, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<2>;
    /// What a prediction starts from: `E(o_t)` for DPWM; the observation itself for models
    /// without an encoder. `rollout_encoded(encode(o), a)` equals `rollout(o, a)`.
    fn encode(&self, obs: Tensor<2>) -> Tensor<2> {
        obs
    }
    /// [`WorldModel::rollout`] from `encode(obs)`.
    fn rollout_encoded(&self, s: Tensor<2>, actions: &ActionBatch) -> Tensor<2> {
        self.rollout(s, actions)
    }
    /// The endpoint objective (Eq. `eq:k_step_loss`) of these samples, summed:
    /// `Σ_b ‖forward(o_b, a_b) − o_{b,t+K_b}‖²` in normalized space, `[1]`. The trainer divides
    /// the sum over a batch's parts by the batch's values.
    fn endpoint_loss(&self, obs: Tensor<2>, actions: &ActionBatch, target: Tensor<2>) -> Tensor<1> {
        (self.forward(obs, actions) - target).powi_scalar(2).sum()
    }
    /// The endpoint objective at `P = horizons.len() / B` horizons of each sample, summed: row
    /// `b · P + p` of `target` is sample `b`'s observation `horizons[b · P + p]` steps on. By
    /// default one prediction per prefix ([`ActionBatch::prefixes_of`]); DPWM with a causal φ
    /// shares one pass of φ between a sample's prefixes.
    fn horizons_loss(
        &self,
        obs: Tensor<2>,
        actions: &ActionBatch,
        horizons: &[usize],
        target: Tensor<2>,
    ) -> Tensor<1> {
        per_prefix_loss(self, obs, actions, horizons, target)
    }
}

/// [`WorldModel::horizons_loss`] with one prediction per prefix.
pub fn per_prefix_loss<M: WorldModel + ?Sized>(
    model: &M,
    obs: Tensor<2>,
    actions: &ActionBatch,
    horizons: &[usize],
    target: Tensor<2>,
) -> Tensor<1> {
    let p = horizons.len() / obs.dims()[0];
    model.endpoint_loss(repeat_rows(obs, p), &actions.prefixes_of(horizons), target)
}

/// One of the networks this crate builds.
// One value per model, never in a collection: the size difference does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(burn::module::Module, Debug)]
pub enum Network {
    Dpwm(Dpwm),
    OneStep(OneStep),
    Adm(Adm),
    MoSim(MoSim),
}

impl Network {
    /// Builds the network for `config` with weights drawn from `seed`.
    pub fn new(config: &ModelConfig, seed: u64, device: &Device) -> Result<Self> {
        Ok(reinit(Self::build(config, device)?, seed))
    }

    /// The network for `config` with its parameters still uninitialized (burn's lazy `Param`s):
    /// a loader fills them in without drawing initial values first.
    pub(crate) fn build(config: &ModelConfig, device: &Device) -> Result<Self> {
        config.validate()?;
        Ok(match config {
            ModelConfig::Dpwm(c) => Network::Dpwm(Dpwm::new(c, device)),
            ModelConfig::OneStep(c) => Network::OneStep(OneStep::new(c, device)),
            ModelConfig::Adm(c) => Network::Adm(Adm::new(c, device)),
            ModelConfig::Mosim(c) => Network::MoSim(MoSim::new(c, device)),
        })
    }

    fn inner(&self) -> &dyn WorldModel {
        match self {
            Network::Dpwm(m) => m,
            Network::OneStep(m) => m,
            Network::Adm(m) => m,
            Network::MoSim(m) => m,
        }
    }
}

impl WorldModel for Network {
    fn forward(&self, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<2> {
        self.inner().forward(obs, actions)
    }
    fn rollout(&self, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<2> {
        self.inner().rollout(obs, actions)
    }
    fn prefixes(&self, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<2> {
        self.inner().prefixes(obs, actions)
    }
    fn encode(&self, obs: Tensor<2>) -> Tensor<2> {
        self.inner().encode(obs)
    }
    fn rollout_encoded(&self, s: Tensor<2>, actions: &ActionBatch) -> Tensor<2> {
        self.inner().rollout_encoded(s, actions)
    }
    fn endpoint_loss(&self, obs: Tensor<2>, actions: &ActionBatch, target: Tensor<2>) -> Tensor<1> {
        self.inner().endpoint_loss(obs, actions, target)
    }
    fn horizons_loss(
        &self,
        obs: Tensor<2>,
        actions: &ActionBatch,
        horizons: &[usize],
        target: Tensor<2>,
    ) -> Tensor<1> {
        self.inner().horizons_loss(obs, actions, horizons, target)
    }
}

/// Observations already through the model's encoder ([`Model::encode`]): predictions from them
/// skip `E`. Tied to the model that made them.
#[derive(Clone, Debug)]
pub struct Encoded {
    /// `[N, latent]`.
    latent: Tensor<2>,
    /// The encoding model's metadata, to refuse another model's encodings.
    meta: Metadata,
}

impl Encoded {
    /// Observations encoded.
    pub fn len(&self) -> usize {
        self.latent.dims()[0]
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A network with everything needed to use it on raw data: config, normalization, provenance.
#[derive(Debug)]
pub struct Model {
    pub network: Network,
    pub meta: Metadata,
    pub device: Device,
}

impl Model {
    /// A freshly initialized model (seeded), with identity normalization.
    pub fn new(config: ModelConfig, env: &str, seed: u64, device: &Device) -> Result<Self> {
        let network = Network::new(&config, seed, device)?;
        let normalizer = match config.obs() {
            ObsSpace::State { dim } => Some(Normalizer::identity(dim)),
            ObsSpace::Pixels { .. } => None,
        };
        let provenance = Provenance {
            seed,
            ..Default::default()
        };
        let meta = Metadata::new(config, env, normalizer, provenance);
        Ok(Self {
            network,
            meta,
            device: device.clone(),
        })
    }

    pub fn config(&self) -> &ModelConfig {
        &self.meta.config
    }

    /// Values in one flattened observation.
    pub fn obs_len(&self) -> usize {
        self.config().obs().numel()
    }

    /// Endpoint predictions for a batch: `obs` holds `B` raw observations back to back (states,
    /// or `C×H×W` frames in `[0, 1]`), `actions` one sequence of `K_b × step` values per sample
    /// (discrete actions as whole numbers). Returns `B` raw predicted observations.
    pub fn predict(&self, obs: &[f32], actions: &[&[f32]]) -> Result<Vec<f32>> {
        let (obs, batch) = self.inputs(obs, actions)?;
        let pred = self.network.rollout(obs, &batch);
        Ok(self.outputs(pred))
    }

    /// `E(o)` for `N ≥ 1` raw observations back to back, for [`Model::predict_encoded`]: several
    /// predictions from the same observation (a replay, candidate plans) encode it once.
    pub fn encode(&self, obs: &[f32]) -> Result<Encoded> {
        let d = self.obs_len();
        if obs.is_empty() || !obs.len().is_multiple_of(d) {
            return Err(Error::Shape {
                what: "observations".into(),
                expected: format!("a positive multiple of {d} values"),
                got: obs.len().to_string(),
            });
        }
        let x = self.observations(obs, obs.len() / d)?;
        Ok(Encoded {
            latent: self.network.encode(x),
            meta: self.meta.clone(),
        })
    }

    /// [`Model::predict`] from encoded observations: one per sequence, or one shared by all.
    pub fn predict_encoded(&self, encoded: &Encoded, actions: &[&[f32]]) -> Result<Vec<f32>> {
        if encoded.meta != self.meta {
            return Err(Error::Config(format!(
                "these observations were encoded by another model ({} {}, {} steps), not this one ({} {}, {} steps)",
                encoded.meta.kind,
                encoded.meta.env,
                encoded.meta.provenance.steps,
                self.meta.kind,
                self.meta.env,
                self.meta.provenance.steps
            )));
        }
        let batch = self.actions(actions)?;
        let b = actions.len();
        let s = match encoded.len() {
            1 => encoded.latent.clone().repeat_dim(0, b),
            n if n == b => encoded.latent.clone(),
            n => {
                return Err(Error::Shape {
                    what: "encoded observations".into(),
                    expected: format!("1 or one per action sequence ({b})"),
                    got: n.to_string(),
                });
            }
        };
        Ok(self.outputs(self.network.rollout_encoded(s, &batch)))
    }

    /// For one observation and `T` actions, the `T` predictions after each prefix `1..=T`, back
    /// to back; each is an independent query from `obs` for DPWM.
    pub fn predict_prefixes(&self, obs: &[f32], actions: &[f32]) -> Result<Vec<f32>> {
        let (obs, batch) = self.inputs(obs, &[actions])?;
        let pred = self.network.prefixes(obs, &batch);
        Ok(self.outputs(pred))
    }

    fn inputs(&self, obs: &[f32], actions: &[&[f32]]) -> Result<(Tensor<2>, ActionBatch)> {
        let batch = self.actions(actions)?;
        check_len("observations", obs.len(), actions.len() * self.obs_len())?;
        Ok((self.observations(obs, actions.len())?, batch))
    }

    /// At least one sequence, validated, as a batch (`ActionBatch::new` refuses an empty one).
    fn actions(&self, actions: &[&[f32]]) -> Result<ActionBatch> {
        let space = self.config().actions();
        let batch = ActionBatch::new(space, actions, &self.device)?;
        batch.check(space, MAX_HORIZON)?;
        Ok(batch)
    }

    /// `b` raw observations (`b × obs_len` values), validated and normalized: `[b, D]`.
    fn observations(&self, obs: &[f32], b: usize) -> Result<Tensor<2>> {
        check_finite("observations", obs)?;
        let is_frame = matches!(self.config().obs(), ObsSpace::Pixels { .. });
        if is_frame && let Some(i) = obs.iter().position(|v| !(0.0..=1.0).contains(v)) {
            return Err(Error::Shape {
                what: format!("frame value at index {i}"),
                expected: "a value in [0, 1]".into(),
                got: obs[i].to_string(),
            });
        }
        let x = Tensor::from_data(
            TensorData::new(obs.to_vec(), [b, self.obs_len()]),
            &self.device,
        );
        Ok(match &self.meta.normalizer {
            Some(n) => n.normalize(x),
            None => x,
        })
    }

    fn outputs(&self, pred: Tensor<2>) -> Vec<f32> {
        let pred = match &self.meta.normalizer {
            Some(n) => n.denormalize(pred),
            None => pred,
        };
        pred.into_data()
            .try_into_vec::<f32>()
            .expect("model outputs are f32")
    }
}
