//! A sample's prediction does not depend on the rest of its batch (variable K by masking).

mod common;
use common::*;
use dpwm::rng::Rng;

fn alone_vs_padded(kind: &str, env: &str, obs_dim: usize, act_dim: usize) {
    let m = model(kind, "cpu-small", env, 3);
    let mut rng = Rng::new(10);
    let obs: Vec<f32> = values(&mut rng, 3 * obs_dim);
    let short = values(&mut rng, 7 * act_dim);
    let mid = values(&mut rng, 30 * act_dim);
    let long = values(&mut rng, 100 * act_dim);
    let alone = m.predict(&obs[obs_dim..2 * obs_dim], &[&short]).unwrap();
    let mixed = m.predict(&obs, &[&mid, &short, &long]).unwrap();
    let diff = max_abs_diff(&alone, &mixed[obs_dim..2 * obs_dim]);
    assert!(diff < 1e-6, "{kind}: alone vs padded differ by {diff}");
    // The batch is not ignored: the other samples get other predictions.
    assert!(max_abs_diff(&mixed[..obs_dim], &mixed[obs_dim..2 * obs_dim]) > 1e-3);
}

#[test]
fn dpwm_padding_invariance() {
    alone_vs_padded("dpwm", "cheetah-run", 18, 6);
}

#[test]
fn one_step_padding_invariance() {
    alone_vs_padded("one_step", "walker-run", 18, 6);
}

#[test]
fn adm_padding_invariance() {
    alone_vs_padded("adm", "hopper-hop", 14, 4);
}

#[test]
fn dpwm_prefixes_are_independent_queries() {
    let m = model("dpwm", "cpu-small", "cheetah-run", 4);
    let mut rng = Rng::new(11);
    let obs = values(&mut rng, 18);
    let a = values(&mut rng, 40 * 6); // crosses the 32-query chunk
    let all = m.predict_prefixes(&obs, &a).unwrap();
    for t in [1, 5, 32, 33, 40] {
        let one = m.predict(&obs, &[&a[..t * 6]]).unwrap();
        let diff = max_abs_diff(&one, &all[(t - 1) * 18..t * 18]);
        assert!(diff < 1e-5, "prefix {t}: {diff}");
    }
}
