//! Output shapes through the public API, for every model kind and the paper's horizons.

mod common;
use common::*;
use dpwm::rng::Rng;

#[test]
fn state_dpwm_continuous_actions() {
    let m = model("dpwm", "paper", "cheetah-run", 0);
    let mut rng = Rng::new(1);
    for k in [1, 20, 100, 400] {
        let obs = values(&mut rng, 2 * 18);
        let (a, b) = (values(&mut rng, k * 6), values(&mut rng, k * 6));
        let pred = m.predict(&obs, &[&a, &b]).unwrap();
        assert_eq!(pred.len(), 2 * 18, "K = {k}");
        assert!(pred.iter().all(|v| v.is_finite()));
    }
}

#[test]
fn pixel_dpwm_discrete_actions() {
    let m = model("dpwm", "paper", "pong", 0);
    let mut rng = Rng::new(2);
    let frame: Vec<f32> = (0..3 * 160 * 160).map(|_| rng.uniform() as f32).collect();
    for k in [1, 20, 100, 400] {
        let a = discrete(&mut rng, k, 4);
        let pred = m.predict(&frame, &[&a]).unwrap();
        assert_eq!(pred.len(), 3 * 160 * 160, "K = {k}");
        assert!(
            pred.iter().all(|v| (0.0..=1.0).contains(v)),
            "sigmoid output in [0, 1]"
        );
    }
}

#[test]
fn baselines_predict_states() {
    let mut rng = Rng::new(3);
    for kind in ["one_step", "adm"] {
        let m = model(kind, "cpu-small", "humanoid-walk", 0);
        for k in [1, 20, 100] {
            let obs = values(&mut rng, 55);
            let a = values(&mut rng, k * 21);
            assert_eq!(m.predict(&obs, &[&a]).unwrap().len(), 55, "{kind} K = {k}");
        }
    }
}

#[test]
fn prefixes_have_one_prediction_per_step() {
    let mut rng = Rng::new(4);
    for kind in ["dpwm", "one_step", "adm"] {
        let m = model(kind, "cpu-small", "hopper-hop", 0);
        let obs = values(&mut rng, 14);
        let a = values(&mut rng, 40 * 4);
        assert_eq!(
            m.predict_prefixes(&obs, &a).unwrap().len(),
            40 * 14,
            "{kind}"
        );
    }
}
