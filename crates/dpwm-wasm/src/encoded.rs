//! What the model computes once for many predictions: `EncodedObservation` (`E(o)`,
//! `model.encode`) and `EncodedActions` (φ's codes of every prefix, `model.encodeActions`).

use wasm_bindgen::prelude::*;

/// Observations through the model's encoder (`model.encode`), for `model.predictEncoded`.
#[wasm_bindgen]
pub struct EncodedObservation {
    pub(crate) encoded: dpwm::Encoded,
}

#[wasm_bindgen]
impl EncodedObservation {
    /// The number of observations it holds.
    #[wasm_bindgen(getter)]
    pub fn length(&self) -> usize {
        self.encoded.len()
    }
}

/// φ's codes of every prefix of one action sequence (`model.encodeActions`), for
/// `model.predictCoded`.
#[wasm_bindgen]
pub struct EncodedActions {
    pub(crate) codes: dpwm::EncodedActions,
}

#[wasm_bindgen]
impl EncodedActions {
    /// `T`, the number of actions (the longest prefix) it holds.
    #[wasm_bindgen(getter)]
    pub fn length(&self) -> usize {
        self.codes.len()
    }
}
