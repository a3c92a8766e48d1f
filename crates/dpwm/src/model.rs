//! [`Model`]: a network with its metadata, taking and returning raw observations; the API every
//! target (the trainer, the wasm package) uses.

use burn::tensor::{Device, Tensor, TensorData};

use crate::config::{ModelConfig, ObsSpace};
use crate::error::{Error, Result, check_finite, check_len};
use crate::input::{ActionBatch, Normalizer};
use crate::network::Network;
use crate::observation::{Observation, frames_rgba, to_layout};
use crate::weights::{self, Metadata, Provenance};
use crate::world_model::WorldModel;

/// Longest action sequence a prediction accepts: 10× the paper's `K_max`. (Attention is banded,
/// so cost grows linearly in `T`; the limit bounds the work one call can ask for.)
pub const MAX_HORIZON: usize = 1000;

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

impl Model {
    /// Stored name and shape of every tensor, in file order.
    pub fn tensor_shapes(&self) -> Vec<(String, Vec<usize>)> {
        weights::tensor_shapes(&self.network)
    }

    /// Serializes the model to safetensors bytes (docs/weights-format.md).
    pub fn to_bytes(&self) -> Result<Vec<u8>> {
        weights::to_bytes(&self.network, &self.meta)
    }

    /// Loads a model from safetensors bytes, refusing any file that does not match its metadata.
    pub fn from_bytes(bytes: &[u8], device: &Device) -> Result<Self> {
        let (network, meta) = weights::from_bytes(bytes, device)?;
        Ok(Self {
            network,
            meta,
            device: device.clone(),
        })
    }

    /// Writes the weights to `path` atomically (a temporary file, then a rename).
    pub fn save(&self, path: &std::path::Path) -> Result<()> {
        let bytes = self.to_bytes()?;
        let tmp = path.with_extension("safetensors.tmp");
        let io =
            |e: std::io::Error| Error::Weights(format!("cannot write {}: {e}", path.display()));
        std::fs::write(&tmp, bytes).map_err(io)?;
        std::fs::rename(&tmp, path).map_err(io)
    }

    /// Reads weights written by [`Model::save`].
    pub fn load(path: &std::path::Path, device: &Device) -> Result<Self> {
        let bytes = std::fs::read(path)
            .map_err(|e| Error::Weights(format!("cannot read {}: {e}", path.display())))?;
        Self::from_bytes(&bytes, device)
    }

    /// Converts `obs` to the model's flat layout (states as they are, frames `C×H×W` in `[0, 1]`).
    pub fn observation(&self, obs: Observation) -> Result<Vec<f32>> {
        to_layout(self.config().obs(), obs)
    }

    /// Predicted frames (flat `C×H×W` each, back to back) as `H×W×4` RGBA bytes each.
    pub fn frames_rgba(&self, frames: &[f32]) -> Result<Vec<u8>> {
        frames_rgba(self.config().obs(), frames)
    }
}
