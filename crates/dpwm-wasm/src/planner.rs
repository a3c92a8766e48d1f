//! The planner in JavaScript (`new Planner(model, settings)`, `planner.decide(model, state)`):
//! `dpwm::Planner`, MPPI over a state model with the task's reward, the same code as `dpwm plan`;
//! or over the true simulator (`Planner.forTask`, `planner.decideWith(state, rollout)`), whose
//! rollouts a JS function computes.

use std::cell::RefCell;

use js_sys::{Array, Float32Array, Function, Object, Reflect, Uint32Array};
use wasm_bindgen::prelude::*;

use crate::js::{self, js_err};
use crate::world_model::WorldModel;

/// MPC over one world model for one episode at a time.
#[wasm_bindgen]
pub struct Planner {
    planner: dpwm::Planner,
}

#[wasm_bindgen]
impl Planner {
    /// A planner for `model` (a state model of cheetah-run, hopper-hop or walker-run).
    /// `settings` names some of `samples`, `iterations`, `horizon`, `elites`, `noise`,
    /// `minNoise`, `temperature`, `replan`, `stride`, `seed`; the others keep their defaults
    /// (docs/planning.md). An unknown name or a value out of range throws, naming it.
    #[wasm_bindgen(constructor)]
    pub fn new(
        model: &WorldModel,
        #[wasm_bindgen(unchecked_param_type = "PlanSettings | undefined")] settings: JsValue,
    ) -> Result<Planner, JsError> {
        let planner = dpwm::Planner::new(&model.model, parse(&settings)?).map_err(js_err)?;
        Ok(Planner { planner })
    }

    /// A planner for `task` (cheetah-run, hopper-hop, walker-run) over dynamics a JS function
    /// computes (`decideWith`), e.g. the true simulator's rollouts.
    #[wasm_bindgen(js_name = forTask)]
    pub fn for_task(
        task: &str,
        #[wasm_bindgen(unchecked_param_type = "PlanSettings | undefined")] settings: JsValue,
    ) -> Result<Planner, JsError> {
        let planner = dpwm::Planner::for_task(task, parse(&settings)?).map_err(js_err)?;
        Ok(Planner { planner })
    }

    /// The next `replan` actions from the raw state `[qpos, qvel]` (a `Float32Array`):
    /// `{ actions, plan, predictedReturn, evaluations }`, `actions` and `plan` `Float32Array`s.
    #[wasm_bindgen(unchecked_return_type = "Decision")]
    pub fn decide(
        &mut self,
        model: &WorldModel,
        #[wasm_bindgen(unchecked_param_type = "Float32Array")] state: JsValue,
    ) -> Result<JsValue, JsError> {
        let state = self.state(&state)?;
        let d = self.planner.decide(&model.model, &state).map_err(js_err)?;
        decision(d)
    }

    /// `decide` with the plans scored on `rollout(state, plans, horizons)`: `plans` an Array of
    /// `Float32Array`s of `horizon × actionDim` actions, `horizons` the steps to report; it
    /// returns a `Float32Array` of every plan's raw states at those steps, plan by plan.
    #[wasm_bindgen(js_name = decideWith, unchecked_return_type = "Decision")]
    pub fn decide_with(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "Float32Array")] state: JsValue,
        #[wasm_bindgen(
            unchecked_param_type = "(state: Float32Array, plans: Float32Array[], horizons: Uint32Array) => Float32Array"
        )]
        rollout: Function,
    ) -> Result<JsValue, JsError> {
        let state = self.state(&state)?;
        let rollout = JsRollout {
            f: rollout,
            state_len: state.len(),
            failure: RefCell::new(None),
        };
        let d = self.planner.decide(&rollout, &state);
        match (d, rollout.failure.into_inner()) {
            (_, Some(e)) => Err(e),
            (d, None) => decision(d.map_err(js_err)?),
        }
    }

    /// The next iteration's candidate plans (ask), `samples` `Float32Array`s of `horizon ×
    /// actionDim` actions: predict their states at `horizons` (e.g. over Web Workers, each with
    /// its own model: `model.predictHorizons`) and hand them to `tell`; after `iterations` tells,
    /// `finish` gives the decision. `decide` is the three in one call.
    #[wasm_bindgen(unchecked_return_type = "Float32Array[]")]
    pub fn propose(&mut self) -> Array {
        (self.planner.propose().iter())
            .map(|p| Float32Array::from(p.as_slice()))
            .collect()
    }

    /// The proposed plans' raw states at `horizons`, plan by plan (tell): refits the plan
    /// distribution to the best of them.
    pub fn tell(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "Float32Array")] states: JsValue,
    ) -> Result<(), JsError> {
        let s = self.planner.settings();
        let n = s.samples * s.horizons().len() * self.planner.reward().state_len();
        let states = js::f32s(&states, "states", n)?.ok_or_else(|| {
            JsError::new(&format!(
                "states: expected a Float32Array of {n} values, got {}",
                js::describe(&states)
            ))
        })?;
        self.planner.tell(&states).map_err(js_err)
    }

    /// The decision after the tells (`Decision`); the plan shifts for the next one.
    #[wasm_bindgen(unchecked_return_type = "Decision")]
    pub fn finish(&mut self) -> Result<JsValue, JsError> {
        decision(self.planner.finish())
    }

    /// The steps ahead at which the planner reads a plan's states (`stride`-th, and the end).
    #[wasm_bindgen(getter)]
    pub fn horizons(&self) -> Vec<u32> {
        (self.planner.settings().horizons().iter())
            .map(|&h| h as u32)
            .collect()
    }

    /// The raw state `[qpos, qvel]` the reward reads.
    fn state(&self, state: &JsValue) -> Result<Vec<f32>, JsError> {
        let len = self.planner.reward().state_len();
        js::f32s(state, "state", len)?.ok_or_else(|| {
            JsError::new(&format!(
                "state: expected a Float32Array of {len} values, got {}",
                js::describe(state)
            ))
        })
    }

    /// A new episode: the plan back to zeros, the random stream back to its seed.
    pub fn reset(&mut self) {
        self.planner.reset();
    }

    /// The settings in force, every one named.
    #[wasm_bindgen(getter, unchecked_return_type = "PlanSettings")]
    pub fn settings(&self) -> Result<JsValue, JsError> {
        let s = serde::Serialize::serialize(
            self.planner.settings(),
            &serde_wasm_bindgen::Serializer::json_compatible(),
        );
        s.map_err(js_err)
    }
}

/// Settings as JS gives them: `undefined` for the defaults, or an object read through JSON, so
/// that a misspelt name is refused (serde-wasm-bindgen reads only the names it knows).
fn parse(settings: &JsValue) -> Result<dpwm::PlanSettings, JsError> {
    if settings.is_undefined() {
        return Ok(Default::default());
    }
    js_sys::JSON::stringify(settings)
        .ok()
        .and_then(|s| s.as_string())
        .ok_or_else(|| "not a plain object".to_string())
        .and_then(|s| serde_json::from_str(&s).map_err(|e| named(settings, e)))
        .map_err(|e| JsError::new(&format!("planner settings: {e}")))
}

/// `e` with the name of the first setting that fails alone (a value of the wrong type: `NaN` and
/// `undefined` reach JSON as `null`), or as it is.
fn named(settings: &JsValue, e: serde_json::Error) -> String {
    let alone = |entry: JsValue| {
        let (key, value) = (
            Reflect::get_u32(&entry, 0).ok()?,
            Reflect::get_u32(&entry, 1).ok()?,
        );
        let one = Object::new();
        Reflect::set(&one, &key, &value).ok()?;
        let json = js_sys::JSON::stringify(&one).ok()?.as_string()?;
        let err = serde_json::from_str::<dpwm::PlanSettings>(&json)
            .err()?
            .to_string();
        // Its position is in a JSON text the caller never wrote.
        let err = err.split(" at line ").next().unwrap_or_default();
        Some(format!("{}: {err}", key.as_string()?))
    };
    let entries = settings.dyn_ref::<Object>().map(Object::entries);
    let entries = entries.map(|e| e.to_vec()).unwrap_or_default();
    (entries.into_iter().find_map(alone)).unwrap_or_else(|| e.to_string())
}

/// A decision as the JS object `Decision`.
fn decision(d: dpwm::Decision) -> Result<JsValue, JsError> {
    let out = Object::new();
    let set = |k: &str, v: JsValue| Reflect::set(&out, &k.into(), &v).map(|_| ());
    set("actions", Float32Array::from(d.actions.as_slice()).into())
        .and(set("plan", Float32Array::from(d.plan.as_slice()).into()))
        .and(set("predictedReturn", d.predicted_return.into()))
        .and(set("evaluations", d.evaluations.into()))
        .map_err(|_| JsError::new("decide: cannot build the result object"))?;
    Ok(out.into())
}

/// A JS rollout function as the planner's [`dpwm::Dynamics`]. What it throws or returns wrong is
/// kept in `failure` and becomes `decideWith`'s error.
struct JsRollout {
    f: Function,
    state_len: usize,
    failure: RefCell<Option<JsError>>,
}

impl dpwm::Dynamics for JsRollout {
    fn predict_horizons(
        &self,
        obs: &[f32],
        seqs: &[&[f32]],
        horizons: &[usize],
    ) -> dpwm::Result<Vec<f32>> {
        let plans: Array = seqs.iter().map(|s| Float32Array::from(*s)).collect();
        let steps: Vec<u32> = horizons.iter().map(|&h| h as u32).collect();
        let n = seqs.len() * horizons.len() * self.state_len;
        let out = self
            .f
            .call3(
                &JsValue::NULL,
                &Float32Array::from(obs),
                &plans,
                &Uint32Array::from(steps.as_slice()),
            )
            .map_err(|e| JsError::new(&format!("rollout threw {}", js::message(&e))))
            .and_then(|v| {
                let got = js::f32s(&v, "rollout's result", n)?;
                got.filter(|s| s.len() == n).ok_or_else(|| {
                    JsError::new(&format!(
                        "rollout's result: expected a Float32Array of {n} values, got {}",
                        js::describe(&v)
                    ))
                })
            });
        out.map_err(|e| {
            self.failure.replace(Some(e));
            dpwm::Error::Config("the rollout failed".into())
        })
    }
}

/// dm_control's reward of one raw state `[qpos, qvel]` of `task` (cheetah-run, hopper-hop,
/// walker-run): what the planner scores predicted states by.
#[wasm_bindgen(js_name = taskReward)]
pub fn task_reward(
    task: &str,
    #[wasm_bindgen(unchecked_param_type = "Float32Array")] state: JsValue,
) -> Result<f32, JsError> {
    let reward = dpwm::Reward::for_env(task).map_err(js_err)?;
    let len = reward.state_len();
    match js::f32s(&state, "state", len)? {
        Some(s) if s.len() == len => Ok(reward.of(&s)),
        _ => Err(JsError::new(&format!(
            "state: expected a Float32Array of {len} values for {task}, got {}",
            js::describe(&state)
        ))),
    }
}
