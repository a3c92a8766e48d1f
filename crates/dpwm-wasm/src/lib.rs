//! The JavaScript API of dpwm (`import { WorldModel } from "dpwm"`): load one weights file,
//! predict. This layer only converts JS values and errors; every model computation and every
//! check lives in the `dpwm` crate, the same code as native.

use burn::module::Module;
use burn::tensor::Device;
use dpwm::{ActionSpace, Model, ObsSpace, Observation};
use js_sys::{Float32Array, Uint8Array, Uint8ClampedArray};
use serde::Serialize;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

/// The compute backend: burn-flex (its convolutions are far faster than burn-ndarray's,
/// docs/benchmarks.md).
#[cfg(not(feature = "ndarray"))]
fn device() -> Device {
    Device::flex()
}
#[cfg(feature = "ndarray")]
#[allow(deprecated)]
fn device() -> Device {
    Device::ndarray()
}

fn js_err(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

/// A trained world model.
#[wasm_bindgen]
pub struct WorldModel {
    model: Model,
}

/// Observations through the model's encoder (`model.encode`), for `model.predictEncoded`.
#[wasm_bindgen]
pub struct EncodedObservation {
    encoded: dpwm::Encoded,
}

#[wasm_bindgen]
impl EncodedObservation {
    /// How many observations it holds.
    #[wasm_bindgen(getter)]
    pub fn length(&self) -> usize {
        self.encoded.len()
    }
}

/// What `model.info` returns.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct Info<'a> {
    kind: &'a str,
    env: &'a str,
    obs_space: ObsSpace,
    action_space: ActionSpace,
    /// Values of one observation as `predict` takes it (`H×W×3` for frames).
    k_max: usize,
    max_horizon: usize,
    parameters: usize,
    config: &'a dpwm::ModelConfig,
    provenance: &'a dpwm::Provenance,
}

/// `Float32Array` or `Uint8Array`/`Uint8ClampedArray` → an owned observation buffer.
enum Obs {
    F32(Vec<f32>),
    U8(Vec<u8>),
}

fn obs_from_js(v: &JsValue) -> Result<Obs, JsError> {
    if let Some(a) = v.dyn_ref::<Float32Array>() {
        Ok(Obs::F32(a.to_vec()))
    } else if let Some(a) = v.dyn_ref::<Uint8Array>() {
        Ok(Obs::U8(a.to_vec()))
    } else if let Some(a) = v.dyn_ref::<Uint8ClampedArray>() {
        Ok(Obs::U8(a.to_vec()))
    } else {
        Err(JsError::new(
            "obs must be a Float32Array (state or [0, 1] frame) or a Uint8Array / Uint8ClampedArray frame",
        ))
    }
}

fn actions_from_js(v: &JsValue, space: ActionSpace) -> Result<Vec<f32>, JsError> {
    match space {
        ActionSpace::Continuous { .. } => match v.dyn_ref::<Float32Array>() {
            Some(a) => Ok(a.to_vec()),
            None => Err(JsError::new(
                "actions must be a Float32Array of K × action_dim values for this model",
            )),
        },
        ActionSpace::Discrete { .. } => {
            if let Some(a) = v.dyn_ref::<Uint8Array>() {
                Ok(a.to_vec().into_iter().map(f32::from).collect())
            } else if let Some(a) = v.dyn_ref::<Float32Array>() {
                Ok(a.to_vec())
            } else {
                Err(JsError::new(
                    "actions must be a Uint8Array of K discrete actions for this model",
                ))
            }
        }
    }
}

#[wasm_bindgen]
impl WorldModel {
    /// Loads a `.safetensors` weights file written by `dpwm train`.
    #[wasm_bindgen(js_name = fromBytes)]
    pub fn from_bytes(bytes: &[u8]) -> Result<WorldModel, JsError> {
        Model::from_bytes(bytes, &device())
            .map(|model| WorldModel { model })
            .map_err(js_err)
    }

    /// The model's metadata as a plain object.
    #[wasm_bindgen(getter)]
    pub fn info(&self) -> Result<JsValue, JsError> {
        let m = &self.model.meta;
        let info = Info {
            kind: &m.kind,
            env: &m.env,
            obs_space: m.obs_space,
            action_space: m.action_space,
            k_max: m.provenance.k_max,
            max_horizon: dpwm::MAX_HORIZON,
            parameters: self.model.network.num_params(),
            config: &m.config,
            provenance: &m.provenance,
        };
        info.serialize(&serde_wasm_bindgen::Serializer::json_compatible())
            .map_err(js_err)
    }

    fn input(&self, obs: &JsValue) -> Result<Vec<f32>, JsError> {
        let obs = obs_from_js(obs)?;
        let obs = match &obs {
            Obs::F32(v) => Observation::F32(v),
            Obs::U8(v) => Observation::U8(v),
        };
        self.model.observation(obs).map_err(js_err)
    }

    fn output(&self, pred: Vec<f32>) -> Result<JsValue, JsError> {
        match self.model.config().obs() {
            ObsSpace::State { .. } => Ok(Float32Array::from(pred.as_slice()).into()),
            ObsSpace::Pixels { .. } => Ok(Uint8ClampedArray::from(
                self.model.frames_rgba(&pred).map_err(js_err)?.as_slice(),
            )
            .into()),
        }
    }

    /// One endpoint prediction `o_{t+K}` from `obs` and `K` actions. States come back as a
    /// `Float32Array`; frames as `H×W×4` RGBA bytes (`Uint8ClampedArray`, for `ImageData`).
    pub fn predict(&self, obs: JsValue, actions: JsValue) -> Result<JsValue, JsError> {
        let obs = self.input(&obs)?;
        let actions = actions_from_js(&actions, self.model.config().actions())?;
        let pred = self.model.predict(&obs, &[&actions]).map_err(js_err)?;
        self.output(pred)
    }

    /// `E(o)` for one observation or several back to back, computed once for many predictions
    /// (`predictEncoded`): a replay or a planner that queries the same start again and again.
    pub fn encode(&self, obs: JsValue) -> Result<EncodedObservation, JsError> {
        let obs = self.input(&obs)?;
        let encoded = self.model.encode(&obs).map_err(js_err)?;
        Ok(EncodedObservation { encoded })
    }

    /// `predict` (one action sequence) or `predictBatch` (an array of them) from `encode`'s
    /// result: one encoded observation shared by every sequence, or one per sequence. The same
    /// values as `predict` / `predictBatch`, without running `E` again.
    #[wasm_bindgen(js_name = predictEncoded)]
    pub fn predict_encoded(
        &self,
        encoded: &EncodedObservation,
        actions: JsValue,
    ) -> Result<JsValue, JsError> {
        let seqs = match actions.dyn_ref::<js_sys::Array>() {
            Some(list) => self.sequences(list)?,
            None => vec![actions_from_js(&actions, self.model.config().actions())?],
        };
        let refs: Vec<&[f32]> = seqs.iter().map(Vec::as_slice).collect();
        let pred = self
            .model
            .predict_encoded(&encoded.encoded, &refs)
            .map_err(js_err)?;
        self.output(pred)
    }

    /// `B` endpoint predictions in one batched pass (e.g. candidate plans): `obs` is one
    /// observation shared by every sequence (encoded once) or `B` of them back to back,
    /// `sequences` an array of `B` action sequences (lengths may differ). Returns the `B`
    /// predictions back to back.
    #[wasm_bindgen(js_name = predictBatch)]
    pub fn predict_batch(
        &self,
        obs: JsValue,
        sequences: js_sys::Array,
    ) -> Result<JsValue, JsError> {
        let encoded = self.encode(obs)?;
        self.predict_encoded(&encoded, sequences.into())
    }

    fn sequences(&self, sequences: &js_sys::Array) -> Result<Vec<Vec<f32>>, JsError> {
        let space = self.model.config().actions();
        sequences
            .iter()
            .map(|v| actions_from_js(&v, space))
            .collect()
    }

    /// Predictions for every prefix `1..=T` of `actions`, each an independent query from `obs`,
    /// back to back (`T` states, or `T` RGBA frames).
    #[wasm_bindgen(js_name = predictPrefixes)]
    pub fn predict_prefixes(&self, obs: JsValue, actions: JsValue) -> Result<JsValue, JsError> {
        let obs = self.input(&obs)?;
        let actions = actions_from_js(&actions, self.model.config().actions())?;
        let pred = self
            .model
            .predict_prefixes(&obs, &actions)
            .map_err(js_err)?;
        self.output(pred)
    }
}
