//! φ's codes of every prefix of one action sequence, computed once, for many predictions along
//! it (the Pong page's replay: frame `t` is `D(g(E(o_0), φ(a_{0:t})))`, each an independent
//! query). With a causal φ (`action_encoder.causal`) a token does not see the steps after it,
//! so one pass over the whole sequence gives every prefix's `z_a`
//! ([`crate::action::ActionEncoder::prefix_codes`]), and each prediction then costs `g` and `D`
//! alone, whatever its `K`: in exact numerics the same bits as [`Model::predict_encoded`] on the
//! prefix.

use burn::tensor::Tensor;

use crate::error::{Error, Result};
use crate::fused::with_numerics;
use crate::model::{Encoded, Model};
use crate::network::Network;

/// `z_a` of the prefixes `a_{0:1}, …, a_{0:T}` of one action sequence ([`Model::encode_actions`]).
#[derive(Debug)]
pub struct EncodedActions {
    /// `[T, z_width]`.
    codes: Tensor<2>,
    fingerprint: u64,
    name: String,
}

impl EncodedActions {
    /// `T`, the longest prefix it holds.
    pub fn len(&self) -> usize {
        self.codes.dims()[0]
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

impl Model {
    /// φ's code of every prefix of `actions` (one sequence of `T` steps, `1 ≤ T ≤ MAX_HORIZON`),
    /// for [`Model::predict_coded`]. Only a DPWM with a causal φ has codes of its prefixes.
    pub fn encode_actions(&self, actions: &[f32]) -> Result<EncodedActions> {
        let Network::Dpwm(d) = &self.network else {
            return Err(Error::Config(format!(
                "encodeActions is for a DPWM with a causal φ; this model is {}",
                self.meta.kind
            )));
        };
        if !d.causal() {
            return Err(Error::Config(
                "encodeActions needs a causal φ (action_encoder.causal): this DPWM's tokens see ahead, so a prefix's code is not a part of the whole sequence's".into(),
            ));
        }
        let batch = self.actions(&[actions], false)?;
        let t = batch.lengths[0];
        let horizons: Vec<usize> = (1..=t).collect();
        let codes = with_numerics(self.numerics(), || {
            d.action_encoder.prefix_codes(&batch, &horizons)
        });
        Ok(EncodedActions {
            codes,
            fingerprint: self.fingerprint(),
            name: self.name(),
        })
    }

    /// The predictions after the first `k` actions of `codes` for each `k` of `ks` (each in
    /// `1..=T`), from one encoded observation, back to back.
    pub fn predict_coded(
        &self,
        encoded: &Encoded,
        codes: &EncodedActions,
        ks: &[usize],
    ) -> Result<Vec<f32>> {
        self.computed_by_this(encoded.fingerprint, &encoded.name)?;
        self.computed_by_this(codes.fingerprint, &codes.name)?;
        if encoded.len() != 1 {
            return Err(Error::Shape {
                what: "encoded observations".into(),
                expected: "1 (the start of the sequence)".into(),
                got: encoded.len().to_string(),
            });
        }
        if ks.is_empty() {
            return Err(Error::Shape {
                what: "horizons".into(),
                expected: "at least one".into(),
                got: "none".into(),
            });
        }
        if let Some(&k) = ks.iter().find(|&&k| k == 0 || k > codes.len()) {
            return Err(Error::Horizon {
                k,
                max: codes.len(),
            });
        }
        let Network::Dpwm(d) = &self.network else {
            unreachable!("codes come from a DPWM of the same fingerprint")
        };
        let pred = with_numerics(self.numerics(), || {
            let rows = ks.iter().map(|&k| codes.codes.clone().narrow(0, k - 1, 1));
            let z = Tensor::cat(rows.collect(), 0);
            let s = encoded.latent.clone().repeat_dim(0, ks.len());
            d.predict_from(s, z, ks)
        });
        self.outputs(pred)
    }
}
