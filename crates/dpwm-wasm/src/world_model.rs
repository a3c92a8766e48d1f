//! `WorldModel`: a weights file loaded, its predictions, with the JS values converted
//! ([`crate::js`]) and every error named.

use burn::module::Module;
use burn::tensor::Device;
use dpwm::model::{MAX_CALL_QUERIES, MAX_CALL_STEPS, MAX_CALL_VALUES};
use dpwm::weights::MAX_FILE_BYTES;
use dpwm::{ActionSpace, MAX_HORIZON, Model, Numerics, ObsSpace, Observation};
use js_sys::{Float32Array, Uint8ClampedArray};
use serde::Serialize;
use wasm_bindgen::prelude::*;

use crate::encoded::{EncodedActions, EncodedObservation};
use crate::js::{self, js_err};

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

/// A trained world model. Every method throws an `Error` naming the problem on bad input (wrong
/// type or length, a value out of range, a call over the limits, a freed object: docs/reliability.md),
/// and the model stays usable.
#[wasm_bindgen]
pub struct WorldModel {
    pub(crate) model: Model,
}

/// What `model.info` returns.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct Info<'a> {
    kind: &'a str,
    env: &'a str,
    obs_space: ObsSpace,
    action_space: ActionSpace,
    /// Observations one input holds: a model with `frames` > 1 takes that many frames back to
    /// back, oldest first, wherever it takes an observation (1 for every other model).
    frames: usize,
    /// The longest horizon it was trained on.
    k_max: usize,
    max_horizon: usize,
    parameters: usize,
    config: &'a dpwm::ModelConfig,
    provenance: &'a dpwm::Provenance,
}

/// An observation buffer as it came: floats, bytes, or `ImageData`-style bytes.
enum Obs {
    F32(Vec<f32>),
    U8(Vec<u8>),
    Rgba(Vec<u8>),
}

fn obs_from_js(v: &JsValue) -> Result<Obs, JsError> {
    let what = "obs";
    if let Some(a) = js::f32s(v, what, MAX_CALL_VALUES)? {
        return Ok(Obs::F32(a));
    }
    if let Some(a) = js::bytes(v, what, MAX_CALL_VALUES * 4 / 3)? {
        return Ok(match v.is_instance_of::<Uint8ClampedArray>() {
            true => Obs::Rgba(a),
            false => Obs::U8(a),
        });
    }
    Err(JsError::new(&format!(
        "obs: expected a Float32Array (states, or frames in [0, 1]) or a Uint8Array / \
         Uint8ClampedArray (frames), got {}",
        js::describe(v)
    )))
}

/// One action sequence: at most `MAX_HORIZON` steps (longer ones are refused by the model with
/// the horizon's message; the bound here only stops a huge copy first).
fn actions_from_js(v: &JsValue, space: ActionSpace, what: &str) -> Result<Vec<f32>, JsError> {
    let max = (MAX_HORIZON + 1) * space.step_len();
    if let Some(a) = js::f32s(v, what, max)? {
        return Ok(a);
    }
    if let ActionSpace::Discrete { .. } = space
        && let Some(a) = js::bytes(v, what, max)?
    {
        return Ok(a.into_iter().map(f32::from).collect());
    }
    let expected = match space {
        ActionSpace::Continuous { .. } => "a Float32Array of K × action_dim values",
        ActionSpace::Discrete { .. } => "a Uint8Array (or Float32Array) of K action indices",
    };
    Err(JsError::new(&format!(
        "{what}: expected {expected} for this model, got {}",
        js::describe(v)
    )))
}

#[wasm_bindgen]
impl WorldModel {
    /// Loads a `.safetensors` weights file written by `dpwm train`, from its bytes (a
    /// `Uint8Array`, e.g. a Node `Buffer`, or an `ArrayBuffer`).
    #[wasm_bindgen(js_name = fromBytes)]
    pub fn from_bytes(
        #[wasm_bindgen(unchecked_param_type = "Uint8Array | ArrayBuffer")] bytes: JsValue,
    ) -> Result<WorldModel, JsError> {
        let what = "fromBytes";
        let data = match js::bytes(&bytes, what, MAX_FILE_BYTES)? {
            Some(data) => data,
            None => js::buffer(&bytes, what, MAX_FILE_BYTES)?.ok_or_else(|| {
                JsError::new(&format!(
                    "fromBytes: expected the weights file's bytes as a Uint8Array or an \
                     ArrayBuffer, got {}",
                    js::describe(&bytes)
                ))
            })?,
        };
        let mut model = Model::from_bytes(&data, &device()).map_err(js_err)?;
        if cfg!(not(feature = "ndarray")) {
            // Exact costs wasm nothing (docs/numerics.md), so the package predicts exactly.
            model.set_numerics(Numerics::Exact).map_err(js_err)?;
        }
        Ok(WorldModel { model })
    }

    /// How predictions multiply: `"exact"` (the default): the same bits as the native crate gives
    /// in exact mode, on every CPU, and as fast as `"fast"` in wasm; or `"fast"`, the kernels a
    /// native build picks by speed (docs/numerics.md).
    #[wasm_bindgen(getter, unchecked_return_type = "Numerics")]
    pub fn numerics(&self) -> String {
        self.model.numerics().name().into()
    }

    /// Sets `numerics`: `"fast"` or `"exact"`.
    #[wasm_bindgen(js_name = setNumerics)]
    pub fn set_numerics(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "Numerics")] mode: JsValue,
    ) -> Result<(), JsError> {
        let numerics = match mode.as_string() {
            Some(name) => name.parse::<dpwm::Numerics>(),
            None => Err(format!(
                "numerics: expected \"fast\" or \"exact\", got {}",
                js::describe(&mode)
            )),
        };
        let numerics = numerics.map_err(|e| JsError::new(&format!("setNumerics: {e}")))?;
        self.model.set_numerics(numerics).map_err(js_err)
    }

    /// Draws a Pong model's predicted ball whole where its head's presence reaches `sharp`, not
    /// at all below (0: as trained, the squared error's faint hedge; `model.ball_sharp`):
    /// for play, where a visitor wants a ball rather than the error's best guess. Refused by
    /// name for a model without a ball head or `sharp` outside `[0, 1)`. An encoding made
    /// before is refused after (this model's fingerprint changes with it).
    #[wasm_bindgen(js_name = setBallSharp)]
    pub fn set_ball_sharp(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "number")] sharp: JsValue,
    ) -> Result<(), JsError> {
        let value = sharp.as_f64().filter(|v| v.is_finite()).ok_or_else(|| {
            JsError::new(&format!(
                "setBallSharp: expected a number in [0, 1), got {}",
                js::describe(&sharp)
            ))
        })?;
        self.model
            .set_ball_sharp(value as f32)
            .map_err(|e| JsError::new(&format!("setBallSharp: {e}")))
    }

    /// The model's metadata as a plain object.
    #[wasm_bindgen(getter, unchecked_return_type = "ModelInfo")]
    pub fn info(&self) -> Result<JsValue, JsError> {
        let m = &self.model.meta;
        let info = Info {
            kind: &m.kind,
            env: &m.env,
            obs_space: m.obs_space,
            action_space: m.action_space,
            frames: m.config.frames(),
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
            Obs::Rgba(v) => Observation::U8Rgba(v),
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
    #[wasm_bindgen(unchecked_return_type = "Prediction")]
    pub fn predict(
        &self,
        #[wasm_bindgen(unchecked_param_type = "Observation")] obs: JsValue,
        #[wasm_bindgen(unchecked_param_type = "Actions")] actions: JsValue,
    ) -> Result<JsValue, JsError> {
        let obs = self.input(&obs)?;
        let actions = actions_from_js(&actions, self.model.config().actions(), "actions")?;
        let pred = self.model.predict(&obs, &[&actions]).map_err(js_err)?;
        self.output(pred)
    }

    /// `E(o)` for one observation or several back to back, computed once for repeated predictions
    /// (`predictEncoded`): a replay or a planner that queries the same start again and again.
    pub fn encode(
        &self,
        #[wasm_bindgen(unchecked_param_type = "Observation")] obs: JsValue,
    ) -> Result<EncodedObservation, JsError> {
        let obs = self.input(&obs)?;
        let encoded = self.model.encode(&obs).map_err(js_err)?;
        Ok(EncodedObservation { encoded })
    }

    /// `predict` (one action sequence) or `predictBatch` (an array of them) from `encode`'s
    /// result: one encoded observation shared by every sequence, or one per sequence. The same
    /// values as `predict` / `predictBatch`, without running `E` again.
    #[wasm_bindgen(js_name = predictEncoded, unchecked_return_type = "Prediction")]
    pub fn predict_encoded(
        &self,
        encoded: &EncodedObservation,
        #[wasm_bindgen(unchecked_param_type = "Actions | Array<Actions>")] actions: JsValue,
    ) -> Result<JsValue, JsError> {
        let seqs = match self.sequences(&actions)? {
            Some(seqs) => seqs,
            None => vec![actions_from_js(
                &actions,
                self.model.config().actions(),
                "actions",
            )?],
        };
        let refs: Vec<&[f32]> = seqs.iter().map(Vec::as_slice).collect();
        let pred = self
            .model
            .predict_encoded(&encoded.encoded, &refs)
            .map_err(js_err)?;
        self.output(pred)
    }

    /// φ's codes of every prefix of one action sequence, computed in one pass, for
    /// `predictCoded`: many predictions along one sequence (a replay) then cost `g` and `D`
    /// alone, whatever their `K`. A DPWM with a causal φ only (the CPU recipe's).
    #[wasm_bindgen(js_name = encodeActions)]
    pub fn encode_actions(
        &self,
        #[wasm_bindgen(unchecked_param_type = "Actions")] actions: JsValue,
    ) -> Result<EncodedActions, JsError> {
        let actions = actions_from_js(&actions, self.model.config().actions(), "actions")?;
        let codes = self.model.encode_actions(&actions).map_err(js_err)?;
        Ok(EncodedActions { codes })
    }

    /// The prediction after the first `k` actions of `codes` from one encoded observation:
    /// `predictEncoded(encoded, actions.subarray(0, k · step))`'s values (in exact numerics its
    /// bits).
    #[wasm_bindgen(js_name = predictCoded, unchecked_return_type = "Prediction")]
    pub fn predict_coded(
        &self,
        encoded: &EncodedObservation,
        codes: &EncodedActions,
        k: f64,
    ) -> Result<JsValue, JsError> {
        let t = codes.codes.len();
        if k.fract() != 0.0 || !(1.0..=t as f64).contains(&k) {
            return Err(js_err(dpwm::Error::Shape {
                what: "k".into(),
                expected: format!("a whole number of actions in 1..={t}"),
                got: k.to_string(),
            }));
        }
        let pred = self
            .model
            .predict_coded(&encoded.encoded, &codes.codes, &[k as usize])
            .map_err(js_err)?;
        self.output(pred)
    }

    /// `B` endpoint predictions in one batched pass (e.g. candidate plans): `obs` is one
    /// observation shared by every sequence (encoded once) or `B` of them back to back,
    /// `sequences` an array of `B` action sequences (lengths may differ). Returns the `B`
    /// predictions back to back.
    #[wasm_bindgen(js_name = predictBatch, unchecked_return_type = "Prediction")]
    pub fn predict_batch(
        &self,
        #[wasm_bindgen(unchecked_param_type = "Observation")] obs: JsValue,
        #[wasm_bindgen(unchecked_param_type = "Array<Actions>")] sequences: JsValue,
    ) -> Result<JsValue, JsError> {
        let seqs = self.sequence_list(&sequences)?;
        let obs = self.input(&obs)?;
        let encoded = self.model.encode(&obs).map_err(js_err)?;
        let refs: Vec<&[f32]> = seqs.iter().map(Vec::as_slice).collect();
        let pred = self
            .model
            .predict_encoded(&encoded, &refs)
            .map_err(js_err)?;
        self.output(pred)
    }

    /// For one observation and `B` action sequences of one length `T`, the predictions after
    /// each of `horizons` steps (`1..=T`), `B × horizons.length` back to back, sequence by
    /// sequence: a plan's states as the planner scores them (`planner.propose` / `tell`).
    #[wasm_bindgen(js_name = predictHorizons, unchecked_return_type = "Prediction")]
    pub fn predict_horizons(
        &self,
        #[wasm_bindgen(unchecked_param_type = "Observation")] obs: JsValue,
        #[wasm_bindgen(unchecked_param_type = "Array<Actions>")] sequences: JsValue,
        horizons: Vec<u32>,
    ) -> Result<JsValue, JsError> {
        let seqs = self.sequence_list(&sequences)?;
        let obs = self.input(&obs)?;
        let refs: Vec<&[f32]> = seqs.iter().map(Vec::as_slice).collect();
        let horizons: Vec<usize> = horizons.iter().map(|&h| h as usize).collect();
        let pred = self
            .model
            .predict_horizons(&obs, &refs, &horizons)
            .map_err(js_err)?;
        self.output(pred)
    }

    /// [`Self::sequences`], refusing anything but an Array by name.
    fn sequence_list(&self, list: &JsValue) -> Result<Vec<Vec<f32>>, JsError> {
        self.sequences(list)?.ok_or_else(|| {
            JsError::new(&format!(
                "sequences: expected an Array of action sequences, got {}",
                js::describe(list)
            ))
        })
    }

    /// An Array of action sequences (`None` for anything else), each read as it comes, their
    /// values together within what one call may ask for.
    fn sequences(&self, list: &JsValue) -> Result<Option<Vec<Vec<f32>>>, JsError> {
        let space = self.model.config().actions();
        let Some(items) = js::items(list, "sequences", MAX_CALL_QUERIES)? else {
            return Ok(None);
        };
        let mut total = 0;
        let mut seqs = Vec::with_capacity(items.len());
        for (i, v) in items.iter().enumerate() {
            let seq = actions_from_js(v, space, &format!("action sequence {i}"))?;
            total += seq.len() / space.step_len();
            if total > MAX_CALL_STEPS {
                return Err(js_err(dpwm::Error::TooMuchWork {
                    what: "action steps (sequences × K)".into(),
                    got: total,
                    max: MAX_CALL_STEPS,
                }));
            }
            seqs.push(seq);
        }
        Ok(Some(seqs))
    }

    /// Predictions for every prefix `1..=T` of `actions`, each an independent query from `obs`,
    /// back to back (`T` states, or `T` RGBA frames).
    #[wasm_bindgen(js_name = predictPrefixes, unchecked_return_type = "Prediction")]
    pub fn predict_prefixes(
        &self,
        #[wasm_bindgen(unchecked_param_type = "Observation")] obs: JsValue,
        #[wasm_bindgen(unchecked_param_type = "Actions")] actions: JsValue,
    ) -> Result<JsValue, JsError> {
        let obs = self.input(&obs)?;
        let actions = actions_from_js(&actions, self.model.config().actions(), "actions")?;
        let pred = self
            .model
            .predict_prefixes(&obs, &actions)
            .map_err(js_err)?;
        self.output(pred)
    }
}
