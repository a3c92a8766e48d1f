//! `Model::encode_actions` + `Model::predict_coded` give what `Model::predict_encoded` gives on
//! each prefix (in exact numerics, the same bits), for a causal DPWM of states and the shipped
//! Pong model with every option it has, and refuse what they cannot do.

mod common;
use common::*;
use dpwm::rng::Rng;
use dpwm::{Error, Model, ModelConfig, Numerics};

/// Every prefix `k` of `ks` of a sequence, coded once, against `predict_encoded` on the prefix,
/// and alone against in a batch: in exact numerics (products in order of `k` whatever the
/// batch, a prefix's tokens the same in the whole sequence's pass), the same bits.
fn coded_alike(m: &mut Model, obs: &[f32], actions: &[f32], ks: &[usize]) {
    m.set_numerics(Numerics::Exact).unwrap();
    let encoded = m.encode(obs).unwrap();
    let codes = m.encode_actions(actions).unwrap();
    let step = actions.len() / codes.len();
    let all = m.predict_coded(&encoded, &codes, ks).unwrap();
    let n = m.pred_len();
    assert_eq!(all.len(), ks.len() * n);
    for (i, &k) in ks.iter().enumerate() {
        let one = m
            .predict_encoded(&encoded, &[&actions[..k * step]])
            .unwrap();
        assert_eq!(one, all[i * n..(i + 1) * n], "K = {k}");
        let alone = m.predict_coded(&encoded, &codes, &[k]).unwrap();
        assert_eq!(
            alone,
            all[i * n..(i + 1) * n],
            "K = {k} alone and in a batch"
        );
    }
}

#[test]
fn coded_prefixes_predict_what_the_prefixes_do() {
    let mut m = model("dpwm", "cpu-recipe", "cheetah-run", 3);
    let mut rng = Rng::new(4);
    let (obs, actions) = (values(&mut rng, 18), values(&mut rng, 70 * 6));
    coded_alike(&mut m, &obs, &actions, &[1, 2, 16, 33, 70]);

    let shipped = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../www/assets/pong.safetensors"
    );
    let mut pong = Model::load(std::path::Path::new(shipped), &device()).unwrap();
    let frames: Vec<f32> = values(&mut rng, pong.obs_len())
        .iter()
        .map(|v| v.abs())
        .collect();
    let actions = discrete(&mut rng, 120, 4);
    coded_alike(&mut pong, &frames, &actions, &[1, 4, 64, 120]);
}

#[test]
fn codes_that_do_not_fit_are_refused() {
    let m = model("dpwm", "cpu-recipe", "cheetah-run", 3);
    let mut rng = Rng::new(5);
    let obs = values(&mut rng, 2 * 18);
    let codes = m.encode_actions(&values(&mut rng, 10 * 6)).unwrap();
    assert_eq!(codes.len(), 10);
    let one = m.encode(&obs[..18]).unwrap();
    for k in [0, 11] {
        let err = m.predict_coded(&one, &codes, &[k]).unwrap_err();
        assert_eq!(err, Error::Horizon { k, max: 10 });
    }
    let err = m.predict_coded(&one, &codes, &[]).unwrap_err();
    assert!(
        err.to_string().contains("horizons: expected at least one"),
        "{err}"
    );
    let two = m.encode(&obs).unwrap();
    let err = m.predict_coded(&two, &codes, &[1]).unwrap_err();
    assert!(
        err.to_string().contains("encoded observations: expected 1"),
        "{err}"
    );
    // Another model's codes or observations.
    let other = model("dpwm", "cpu-recipe", "cheetah-run", 4);
    let theirs = other.encode_actions(&values(&mut rng, 6)).unwrap();
    let err = m.predict_coded(&one, &theirs, &[1]).unwrap_err();
    assert!(matches!(err, Error::OtherModel { .. }), "{err}");
    let err = m
        .predict_coded(&other.encode(&obs[..18]).unwrap(), &codes, &[1])
        .unwrap_err();
    assert!(matches!(err, Error::OtherModel { .. }), "{err}");
    // Bad actions are named as `predict` names them.
    let err = m.encode_actions(&[f32::NAN; 6]).unwrap_err();
    assert!(matches!(err, Error::NotFinite { .. }), "{err}");
    // Only a causal φ has codes of its prefixes; the baselines have none.
    let seeing_ahead = model("dpwm", "cpu-small", "cheetah-run", 3);
    let err = seeing_ahead
        .encode_actions(&values(&mut rng, 6))
        .unwrap_err();
    assert!(err.to_string().contains("needs a causal φ"), "{err}");
    let config = ModelConfig::preset("one_step", "cpu-small", "cheetah-run").unwrap();
    let one_step = Model::new(config, "cheetah-run", 3, &device()).unwrap();
    let err = one_step.encode_actions(&values(&mut rng, 6)).unwrap_err();
    assert!(err.to_string().contains("is for a DPWM"), "{err}");
}
