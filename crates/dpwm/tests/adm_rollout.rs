//! ADM's backtracking rollout, as documented in `baselines/adm.rs`.

mod common;
use burn::tensor::{Tensor, TensorData};
use common::*;
use dpwm::baselines::Backtrack;
use dpwm::rng::Rng;
use dpwm::{ActionBatch, ActionSpace, Network, WorldModel};

const S: usize = 14;
const A: usize = 4;
const SPACE: ActionSpace = ActionSpace::Continuous { dim: A };

fn setup() -> (dpwm::Model, Vec<f32>, Vec<f32>) {
    let m = model("adm", "cpu-small", "hopper-hop", 5);
    let mut rng = Rng::new(12);
    (m, values(&mut rng, S), values(&mut rng, 12 * A))
}

fn state(v: &[f32]) -> Tensor<2> {
    Tensor::from_data(TensorData::new(v.to_vec(), [1, S]), &device())
}

fn vec(t: Tensor<2>) -> Vec<f32> {
    t.into_data().try_to_vec::<f32>().unwrap()
}

#[test]
fn rollout_up_to_m_is_one_direct_call() {
    let (m, obs, a) = setup();
    let Network::Adm(adm) = &m.network else {
        panic!("not ADM")
    };
    for k in 1..=adm.m {
        let batch = ActionBatch::new(SPACE, &[&a[..k * A]], &device()).unwrap();
        let direct = vec(adm.forward(state(&obs), &batch));
        let rolled = vec(adm.rollout(state(&obs), &batch));
        assert_eq!(direct, rolled, "K = {k}");
    }
}

#[test]
fn rollout_beyond_m_backtracks_from_k_steps_ago() {
    let (m, obs, a) = setup();
    let Network::Adm(adm) = &m.network else {
        panic!("not ADM")
    };
    let k_total = 9;
    // By hand: ŝ_{t+1} = f(ŝ_{t+1−k}, a_{t+1−k..=t}) with k = min(t + 1, m).
    let mut history = vec![obs.clone()];
    for t in 0..k_total {
        let k = (t + 1).min(adm.m);
        let base = &history[t + 1 - k];
        let window =
            ActionBatch::new(SPACE, &[&a[(t + 1 - k) * A..(t + 1) * A]], &device()).unwrap();
        history.push(vec(adm.forward(state(base), &window)));
    }
    let batch = ActionBatch::new(SPACE, &[&a[..k_total * A]], &device()).unwrap();
    let rolled = vec(adm.rollout(state(&obs), &batch));
    assert!(max_abs_diff(&rolled, &history[k_total]) < 1e-6);
    // …and it is not one direct call over all 9 actions.
    assert!(max_abs_diff(&rolled, &vec(adm.forward(state(&obs), &batch))) > 1e-4);
}

#[test]
fn random_backtracking_is_seeded() {
    let (m, obs, a) = setup();
    let Network::Adm(adm) = &m.network else {
        panic!("not ADM")
    };
    let batch = ActionBatch::new(SPACE, &[&a], &device()).unwrap();
    let run = |seed| {
        vec(adm
            .trajectory(state(&obs), &batch, Backtrack::Random { seed })
            .squeeze_dim::<2>(0))
    };
    assert_eq!(run(1), run(1));
    assert!(max_abs_diff(&run(1), &run(2)) > 0.0);
}
