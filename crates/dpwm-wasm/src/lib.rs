//! The JavaScript API of dpwm (`import { WorldModel } from "dpwm"`): load one weights file,
//! predict. This layer only converts JS values ([`js`]) and errors; every model computation and
//! every check of a value lives in the `dpwm` crate, the same code as native.

use dpwm::model::MAX_CALL_VALUES;
use dpwm::objects::Places;
use serde::Serialize;
use wasm_bindgen::prelude::*;

mod encoded;
mod js;
mod planner;
mod types;
mod world_model;

pub use encoded::{EncodedActions, EncodedObservation};
use js::js_err;
pub use planner::{Planner, task_reward};
pub use world_model::WorldModel;

/// Pong's objects in a predicted frame against the true one (`dpwm::objects`): the paddles' `|Δy|`
/// (px) and row IoU, and the ball's distance (`-1`: not drawn); `null` where the true frame lacks
/// the object. Frames as `height × width` RGB or RGBA bytes.
#[wasm_bindgen(js_name = compareObjects, unchecked_return_type = "ObjectScores")]
pub fn compare_objects(
    #[wasm_bindgen(unchecked_param_type = "Uint8Array | Uint8ClampedArray")] pred: JsValue,
    #[wasm_bindgen(unchecked_param_type = "Uint8Array | Uint8ClampedArray")] truth: JsValue,
    height: usize,
    width: usize,
) -> Result<JsValue, JsError> {
    let scores = dpwm::objects::compare_bytes(
        &frame_bytes(&pred, "pred")?,
        &frame_bytes(&truth, "truth")?,
        height,
        width,
    )
    .map_err(js_err)?;
    scores
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(js_err)
}

/// Pong's objects in one frame (`dpwm::objects`, as `compareObjects` finds them): each paddle's
/// centre row and the ball's centre `[row, column]` (px), `null` where the frame shows none — e.g.
/// in a frame the model imagined. A frame as `height × width` RGB or RGBA bytes.
#[wasm_bindgen(js_name = locateObjects, unchecked_return_type = "ObjectPlaces")]
pub fn locate_objects(
    #[wasm_bindgen(unchecked_param_type = "Uint8Array | Uint8ClampedArray")] frame: JsValue,
    height: usize,
    width: usize,
) -> Result<JsValue, JsError> {
    places(&frame, height, width)?
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(js_err)
}

/// The action (ALE Pong's: 0 no-op, 2 up, 3 down) that moves the agent's paddle towards the ball
/// this frame shows, as the datasets' `chase-ball` player does (`dpwm::objects::chase`): a player
/// for the model's imagined frames.
#[wasm_bindgen(js_name = chaseBall)]
pub fn chase_ball(
    #[wasm_bindgen(unchecked_param_type = "Uint8Array | Uint8ClampedArray")] frame: JsValue,
    height: usize,
    width: usize,
) -> Result<u8, JsError> {
    Ok(dpwm::objects::chase(&places(&frame, height, width)?))
}

/// Whether this frame shows the ball in flight, away from the walls (`dpwm::objects::in_flight`):
/// where two such frames give the ball's velocity, the Pong page's play re-anchors early.
#[wasm_bindgen(js_name = ballInFlight)]
pub fn ball_in_flight(
    #[wasm_bindgen(unchecked_param_type = "Uint8Array | Uint8ClampedArray")] frame: JsValue,
    height: usize,
    width: usize,
) -> Result<bool, JsError> {
    Ok(dpwm::objects::in_flight(
        &places(&frame, height, width)?,
        height,
    ))
}

/// Where `dpwm::objects` finds Pong's objects in the frame argument `frame`.
fn places(frame: &JsValue, height: usize, width: usize) -> Result<Places, JsError> {
    let bytes = frame_bytes(frame, "frame")?;
    dpwm::objects::locate_bytes(&bytes, height, width).map_err(js_err)
}

/// The bytes of a frame argument, or an error naming `what` and what it got.
fn frame_bytes(v: &JsValue, what: &str) -> Result<Vec<u8>, JsError> {
    js::bytes(v, what, MAX_CALL_VALUES)?.ok_or_else(|| {
        JsError::new(&format!(
            "{what}: expected a Uint8Array or Uint8ClampedArray frame, got {}",
            js::describe(v)
        ))
    })
}

/// Whether this module is the relaxed-SIMD build (`dpwm_relaxed_bg.wasm`, which `wasmFile()`
/// picks where the engine has relaxed SIMD): fast numerics then multiply-add in one instruction,
/// fused where the CPU has FMA. Exact numerics never use it.
#[wasm_bindgen(js_name = relaxedSimd)]
pub fn relaxed_simd() -> bool {
    cfg!(feature = "relaxed-simd")
}
