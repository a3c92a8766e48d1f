//! `model.skip` (pixels, beyond the paper): the path from `E`'s features to `D`'s. Closed it
//! leaves a model's predictions as they were; open, every entry point (one pass, encodings,
//! prefixes, several horizons per pass) carries `u` along and agrees with the others.

mod common;
use burn::tensor::{Tensor, TensorData};
use common::*;
use dpwm::input::ActionBatch;
use dpwm::rng::Rng;
use dpwm::world_model::per_prefix_loss;
use dpwm::{ActionSpace, DpwmConfig, Model, ModelConfig, Network, WorldModel};

const PIXELS: usize = 3 * 160 * 160;

/// A small cpu-recipe Pong DPWM (three conv blocks of 8) with `skip`.
fn pong(skip: usize) -> ModelConfig {
    let mut c = ModelConfig::preset("dpwm", "cpu-recipe", "pong").unwrap();
    let ModelConfig::Dpwm(d) = &mut c else {
        unreachable!()
    };
    d.pixel_codec.channels = vec![8, 8, 8];
    d.skip = skip;
    c
}

fn dpwm_config(c: &ModelConfig) -> &DpwmConfig {
    let ModelConfig::Dpwm(d) = c else {
        unreachable!()
    };
    d
}

fn frame(rng: &mut Rng) -> Vec<f32> {
    (0..PIXELS).map(|_| rng.uniform() as f32).collect()
}

#[test]
fn a_closed_path_predicts_as_the_model_without_it() {
    let base = Model::new(pong(0), "pong", 3, &device()).unwrap();
    let with = pong(2);
    let Network::Dpwm(net) = base.network.clone() else {
        unreachable!()
    };
    let net = net.with_skip(dpwm_config(&with), 4);
    let closed = Model::from_parts(Network::Dpwm(net), base.meta.clone(), device());
    let mut rng = Rng::new(5);
    let obs = frame(&mut rng);
    for k in [1, 9, 60] {
        let a = discrete(&mut rng, k, 4);
        assert_eq!(
            closed.predict(&obs, &[&a]).unwrap(),
            base.predict(&obs, &[&a]).unwrap(),
            "K = {k}"
        );
    }
    let names: Vec<String> = closed.tensor_shapes().into_iter().map(|(n, _)| n).collect();
    for name in ["skip.conv.weight", "skip.film.weight", "skip.film.bias"] {
        assert!(names.iter().any(|n| n == name), "{name} in {names:?}");
    }
}

#[test]
fn an_open_path_is_carried_by_every_entry_point() {
    let m = Model::new(pong(2), "pong", 6, &device()).unwrap();
    let Network::Dpwm(net) = &m.network else {
        unreachable!()
    };
    let shapes = m.tensor_shapes();
    let conv = shapes.iter().find(|(n, _)| n == "skip.conv.weight");
    assert_eq!(conv.unwrap().1, [8, 8, 3, 3]);
    let mut rng = Rng::new(7);
    let (o1, o2) = (frame(&mut rng), frame(&mut rng));
    let (a5, a30) = (discrete(&mut rng, 5, 4), discrete(&mut rng, 30, 4));

    // The path is used: zeroing γ changes the prediction.
    let closed = Model::from_parts(
        Network::Dpwm(net.clone().with_skip(dpwm_config(m.config()), 1)),
        m.meta.clone(),
        device(),
    );
    let open = m.predict(&o1, &[&a5]).unwrap();
    assert!(max_abs_diff(&open, &closed.predict(&o1, &[&a5]).unwrap()) > 1e-4);

    // An encoding carries u: predicting from it is the one-pass prediction.
    let enc = m.encode(&[o1.clone(), o2.clone()].concat()).unwrap();
    let both = m.predict(&[o1.clone(), o2.clone()].concat(), &[&a5, &a30]);
    assert_eq!(
        m.predict_encoded(&enc, &[&a5, &a30]).unwrap(),
        both.unwrap()
    );

    // Every prefix from one observation, as one prediction each.
    let prefixes = m.predict_prefixes(&o2, &a30).unwrap();
    for k in [1, 17, 30] {
        let direct = m.predict(&o2, &[&a30[..k]]).unwrap();
        let row = &prefixes[(k - 1) * PIXELS..k * PIXELS];
        assert!(max_abs_diff(row, &direct) < 1e-5, "prefix {k}");
    }

    // Several horizons per pass (the causal φ's shortcut) against one pass per horizon.
    let space = ActionSpace::Discrete { n: 4 };
    let batch = ActionBatch::new(space, &[&a5, &a30], &device()).unwrap();
    let obs = Tensor::<2>::from_data(TensorData::new([o1, o2].concat(), [2, PIXELS]), &device());
    let horizons = [2, 5, 1, 30];
    let target = Tensor::<2>::zeros([4, PIXELS], &device());
    let loss = |l: Tensor<1>| l.into_scalar::<f32>();
    let shared = loss(net.horizons_loss(obs.clone(), &batch, &horizons, target.clone().into()));
    let each = loss(per_prefix_loss(net, obs, &batch, &horizons, target.into()));
    assert!((shared - each).abs() < 1e-5 * each, "{shared} vs {each}");
}

#[test]
fn the_path_is_for_an_inner_block_of_a_pixel_model_and_named_only_when_on() {
    let check = |c: ModelConfig| c.validate().map_err(|e| e.to_string());
    assert!(check(pong(1)).is_ok() && check(pong(2)).is_ok());
    let e = check(pong(3)).unwrap_err();
    assert!(e.contains("skip"), "{e}");
    let mut state = ModelConfig::preset("dpwm", "cpu-recipe", "hopper-hop").unwrap();
    if let ModelConfig::Dpwm(d) = &mut state {
        d.skip = 1;
    }
    let e = check(state).unwrap_err();
    assert!(e.contains("skip is for pixel"), "{e}");

    let m = Model::new(pong(2), "pong", 8, &device()).unwrap();
    let again = Model::from_bytes(&m.to_bytes().unwrap(), &device()).unwrap();
    assert_eq!(again.config(), m.config());
    let json = |c: &ModelConfig| serde_json::to_string(c).unwrap();
    assert!(json(m.config()).contains("\"skip\":2"));
    assert!(!json(&pong(0)).contains("skip"));
}
