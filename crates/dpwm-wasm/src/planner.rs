//! The planner in JavaScript (`new Planner(model, settings)`, `planner.decide(model, state)`):
//! `dpwm::Planner`, MPPI over a state model with the task's reward, the same code as `dpwm plan`.

use js_sys::{Float32Array, Object, Reflect};
use wasm_bindgen::prelude::*;

use crate::{WorldModel, js, js_err};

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
        let settings: dpwm::PlanSettings = match settings.is_undefined() {
            true => Default::default(),
            // Through JSON, so that a misspelt name is refused (serde-wasm-bindgen reads only
            // the names it knows).
            false => js_sys::JSON::stringify(&settings)
                .ok()
                .and_then(|s| s.as_string())
                .ok_or_else(|| "not a plain object".to_string())
                .and_then(|s| serde_json::from_str(&s).map_err(|e| e.to_string()))
                .map_err(|e| JsError::new(&format!("planner settings: {e}")))?,
        };
        let planner = dpwm::Planner::new(&model.model, settings).map_err(js_err)?;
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
        let len = self.planner.reward().state_len();
        let state = js::f32s(&state, "state", len)?.ok_or_else(|| {
            JsError::new(&format!(
                "state: expected a Float32Array of {len} values, got {}",
                js::describe(&state)
            ))
        })?;
        let d = self.planner.decide(&model.model, &state).map_err(js_err)?;
        let out = Object::new();
        let set = |k: &str, v: JsValue| Reflect::set(&out, &k.into(), &v).map(|_| ());
        set("actions", Float32Array::from(d.actions.as_slice()).into())
            .and(set("plan", Float32Array::from(d.plan.as_slice()).into()))
            .and(set("predictedReturn", d.predicted_return.into()))
            .and(set("evaluations", d.evaluations.into()))
            .map_err(|_| JsError::new("decide: cannot build the result object"))?;
        Ok(out.into())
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
