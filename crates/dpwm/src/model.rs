//! [`Model`]: a network with its metadata, taking and returning raw observations; the API every
//! target (the trainer, the wasm package) uses.

use std::sync::OnceLock;

use burn::tensor::{Device, Tensor, TensorData};

use crate::config::MAX_HORIZON;
use crate::config::{ModelConfig, ObsSpace};
use crate::error::{Error, Result, check_finite, check_len, check_values};
use crate::fused::{Numerics, with_numerics};
use crate::input::{ActionBatch, Normalizer};
use crate::network::Network;
use crate::observation::{Observation, frames_rgba, to_layout};
use crate::weights::{self, Metadata, Provenance};
use crate::world_model::WorldModel;

/// Most action steps one call may ask for: sequences × their padded length (`B × max K`), or for
/// [`Model::predict_prefixes`] the prefixes' lengths summed (`T (T + 1) / 2`, so `T ≤ 180`).
/// Bounds a call's time (docs/reliability.md measures the largest calls).
pub const MAX_CALL_STEPS: usize = 1 << 14;

/// Most predictions one call may ask for (`B`, or `T` prefixes). Bounds a call's memory.
pub const MAX_CALL_QUERIES: usize = 1 << 12;

/// Most observation values one call may take or return (2^24: 64 MiB of f32, 218 Pong frames).
/// Bounds a call's memory.
pub const MAX_CALL_VALUES: usize = 1 << 24;

/// Observations already through the model's encoder ([`Model::encode`]): predictions from them
/// skip `E`. Tied to the exact weights that made them.
#[derive(Clone, Debug)]
pub struct Encoded {
    /// `[N, latent]`.
    pub(crate) latent: Tensor<2>,
    /// The encoding model's [`Model::fingerprint`], to refuse another model's encodings.
    pub(crate) fingerprint: u64,
    /// The encoding model's name, for the message that refuses them.
    pub(crate) name: String,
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
    /// [`Model::fingerprint`], computed once.
    fingerprint: OnceLock<u64>,
    /// How its predictions multiply ([`Model::set_numerics`]).
    numerics: Numerics,
}

impl Model {
    /// A model from its parts.
    pub fn from_parts(network: Network, meta: Metadata, device: Device) -> Self {
        Self {
            network,
            meta,
            device,
            fingerprint: OnceLock::new(),
            numerics: Numerics::Fast,
        }
    }

    /// How this model's predictions multiply: [`Numerics::Fast`] (the default) or
    /// [`Numerics::Exact`], the same bits on every CPU and in wasm (docs/numerics.md). Exact
    /// needs the CPU device (burn-flex): another backend's kernels are its own.
    pub fn set_numerics(&mut self, numerics: Numerics) -> Result<()> {
        if numerics == Numerics::Exact && self.device != Device::flex() {
            return Err(Error::ExactDevice {
                device: format!("{:?}", self.device),
            });
        }
        self.numerics = numerics;
        Ok(())
    }

    pub fn numerics(&self) -> Numerics {
        self.numerics
    }

    /// Draws a Pong model's predicted ball whole where its head's presence reaches `sharp`, not at
    /// all below (`model.ball_sharp`; 0: as trained, the frames' squared error's faint hedge).
    /// Needs no weights; refused by name for a model without a ball head or a presence outside
    /// `(0, 1)`. Its [`Model::fingerprint`] is then that of the file it would save.
    pub fn set_ball_sharp(&mut self, sharp: f32) -> Result<()> {
        let ModelConfig::Dpwm(c) = &self.meta.config else {
            return Err(Error::Config(format!(
                "ball_sharp is a DPWM option; this is a {} model",
                self.meta.kind
            )));
        };
        let mut c = c.clone();
        c.ball_sharp = sharp;
        c.validate()?;
        if let Network::Dpwm(d) = &mut self.network {
            d.set_sharp(sharp);
        }
        self.meta.config = ModelConfig::Dpwm(c);
        self.fingerprint = OnceLock::new();
        Ok(())
    }

    /// A hash of the weights file this model is ([`Model::to_bytes`]): the same for a copy of
    /// the same file, different for other weights. Computed on first use, from the weights as
    /// they are then.
    pub fn fingerprint(&self) -> u64 {
        *self.fingerprint.get_or_init(|| {
            weights::fingerprint(&self.to_bytes().expect("a built model serializes"))
        })
    }

    /// Names the model in messages: kind, environment, seed, steps and fingerprint.
    pub fn name(&self) -> String {
        let (m, p) = (&self.meta, &self.meta.provenance);
        format!(
            "{} {}, seed {}, {} steps, weights {:016x}",
            m.kind,
            m.env,
            p.seed,
            p.steps,
            self.fingerprint()
        )
    }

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
        Ok(Self::from_parts(network, meta, device.clone()))
    }

    pub fn config(&self) -> &ModelConfig {
        &self.meta.config
    }

    /// Values in one input observation: one flattened observation, or for a model that reads
    /// several frames ([`crate::DpwmConfig::frames`]) that many frames back to back, oldest first.
    pub fn obs_len(&self) -> usize {
        self.config().frames() * self.pred_len()
    }

    /// Values in one predicted observation (one state, or one frame).
    pub fn pred_len(&self) -> usize {
        self.config().obs().numel()
    }

    /// Endpoint predictions for a batch: `obs` holds `B` raw observations back to back (states,
    /// or `C×H×W` frames in `[0, 1]`), `actions` one sequence of `K_b × step` values per sample
    /// (discrete actions as whole numbers). Returns `B` raw predicted observations.
    pub fn predict(&self, obs: &[f32], actions: &[&[f32]]) -> Result<Vec<f32>> {
        let (obs, batch) = self.inputs(obs, actions)?;
        let pred = with_numerics(self.numerics, || self.network.rollout(obs, &batch));
        self.outputs(pred)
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
            latent: with_numerics(self.numerics, || self.network.encode(x)),
            fingerprint: self.fingerprint(),
            name: self.name(),
        })
    }

    /// [`Model::predict`] from encoded observations: one per sequence, or one shared by all.
    pub fn predict_encoded(&self, encoded: &Encoded, actions: &[&[f32]]) -> Result<Vec<f32>> {
        self.computed_by_this(encoded.fingerprint, &encoded.name)?;
        let batch = self.actions(actions, false)?;
        let b = actions.len();
        let s = match encoded.len() {
            1 => encoded.latent.clone().repeat_dim(0, b),
            n if n == b => encoded.latent.clone(),
            n => {
                return Err(Error::Shape {
                    what: "observations".into(),
                    expected: format!("1 (shared) or one per action sequence ({b})"),
                    got: n.to_string(),
                });
            }
        };
        let pred = with_numerics(self.numerics, || self.network.rollout_encoded(s, &batch));
        self.outputs(pred)
    }

    /// For one observation and `T` actions, the `T` predictions after each prefix `1..=T`, back
    /// to back; each is an independent query from `obs` for DPWM.
    pub fn predict_prefixes(&self, obs: &[f32], actions: &[f32]) -> Result<Vec<f32>> {
        let batch = self.actions(&[actions], true)?;
        check_len("observations", obs.len(), self.obs_len())?;
        let obs = self.observations(obs, 1)?;
        let pred = with_numerics(self.numerics, || self.network.prefixes(obs, &batch));
        self.outputs(pred)
    }

    /// For one observation and `B` action sequences of equal length `T`, the predictions after
    /// `horizons` steps of each (every one in `1..=T`), `B × P` back to back, sequence by
    /// sequence: the candidates' predicted trajectories a planner scores
    /// ([`crate::planner::Planner`]).
    pub fn predict_horizons(
        &self,
        obs: &[f32],
        actions: &[&[f32]],
        horizons: &[usize],
    ) -> Result<Vec<f32>> {
        let batch = self.actions(actions, false)?;
        let t = batch.steps();
        if let Some(b) = batch.lengths.iter().position(|&k| k != t) {
            return Err(Error::Shape {
                what: format!("action sequence {b}"),
                expected: format!("{t} steps, as long as the others"),
                got: batch.lengths[b].to_string(),
            });
        }
        match horizons.iter().find(|&&h| h == 0 || h > t) {
            Some(&k) => return Err(Error::Horizon { k, max: t }),
            None if horizons.is_empty() => return Err(Error::Horizon { k: 0, max: t }),
            None => {}
        }
        let queries = actions.len() * horizons.len();
        check_work(
            "predictions (sequences × horizons)",
            queries,
            MAX_CALL_QUERIES,
        )?;
        check_len("observations", obs.len(), self.obs_len())?;
        let obs = self.observations(obs, 1)?;
        let pred = with_numerics(self.numerics, || {
            self.network.predict_horizons(obs, &batch, horizons)
        });
        self.outputs(pred)
    }

    fn inputs(&self, obs: &[f32], actions: &[&[f32]]) -> Result<(Tensor<2>, ActionBatch)> {
        let batch = self.actions(actions, false)?;
        check_len("observations", obs.len(), actions.len() * self.obs_len())?;
        Ok((self.observations(obs, actions.len())?, batch))
    }

    /// Refuses what another model (`fingerprint`, `name`) encoded.
    pub(crate) fn computed_by_this(&self, fingerprint: u64, name: &str) -> Result<()> {
        match fingerprint == self.fingerprint() {
            true => Ok(()),
            false => Err(Error::OtherModel {
                encoded_by: name.to_string(),
                this: self.name(),
            }),
        }
    }

    /// At least one sequence, validated, as a batch (`ActionBatch::new` refuses an empty one),
    /// for endpoint queries or (`prefixes`) every prefix of one sequence; the work limits are
    /// checked before anything is allocated.
    pub(crate) fn actions(&self, actions: &[&[f32]], prefixes: bool) -> Result<ActionBatch> {
        let space = self.config().actions();
        let longest = actions.iter().map(|a| a.len()).max().unwrap_or(0) / space.step_len();
        if longest > MAX_HORIZON {
            return Err(Error::Horizon {
                k: longest,
                max: MAX_HORIZON,
            });
        }
        let (queries, steps) = match prefixes {
            true => (longest, longest * (longest + 1) / 2),
            false => (actions.len(), actions.len() * longest),
        };
        check_work("predictions", queries, MAX_CALL_QUERIES)?;
        check_work(
            "action steps (sequences × longest K)",
            steps,
            MAX_CALL_STEPS,
        )?;
        check_work(
            "predicted observation values",
            queries * self.pred_len(),
            MAX_CALL_VALUES,
        )?;
        let batch = ActionBatch::new(space, actions, &self.device)?;
        batch.check(space, MAX_HORIZON)?;
        Ok(batch)
    }

    /// `b` raw observations (`b × obs_len` values), validated and normalized: `[b, D]`.
    fn observations(&self, obs: &[f32], b: usize) -> Result<Tensor<2>> {
        check_work("observation values", obs.len(), MAX_CALL_VALUES)?;
        let is_frame = matches!(self.config().obs(), ObsSpace::Pixels { .. });
        match is_frame {
            true => check_finite("observations", obs)?,
            false => check_values("observations", obs)?,
        }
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

    /// Raw predictions, refused if any is not finite (never a silent NaN).
    pub(crate) fn outputs(&self, pred: Tensor<2>) -> Result<Vec<f32>> {
        let pred = match &self.meta.normalizer {
            Some(n) => n.denormalize(pred),
            None => pred,
        };
        let values = pred
            .into_data()
            .try_into_vec::<f32>()
            .expect("model outputs are f32");
        match values.iter().position(|v| !v.is_finite()) {
            Some(index) => Err(Error::Diverged {
                index,
                value: values[index],
            }),
            None => Ok(values),
        }
    }
}

/// `got ≤ max`, else an error naming the limit.
fn check_work(what: &str, got: usize, max: usize) -> Result<()> {
    match got <= max {
        true => Ok(()),
        false => Err(Error::TooMuchWork {
            what: what.into(),
            got,
            max,
        }),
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
        let model = Self::from_parts(network, meta, device.clone());
        let _ = model.fingerprint.set(weights::fingerprint(bytes));
        Ok(model)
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
        let io = |e: std::io::Error| Error::Weights(format!("cannot read {}: {e}", path.display()));
        let size = std::fs::metadata(path).map_err(io)?.len();
        if size > weights::MAX_FILE_BYTES as u64 {
            return Err(Error::Weights(format!(
                "{}: {size} bytes, larger than any model this build reads ({} bytes)",
                path.display(),
                weights::MAX_FILE_BYTES
            )));
        }
        let bytes = std::fs::read(path).map_err(io)?;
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
