//! DPWM's options beyond the paper (`residual`, `horizon_code`, `last_token`, the `cpu-recipe`
//! preset): what
//! each computes, that they survive a save, and that the paper's config stays as it was.

mod common;
use burn::module::Param;
use burn::tensor::Tensor;
use common::*;
use dpwm::action::horizon_code;
use dpwm::input::ActionBatch;
use dpwm::rng::Rng;
use dpwm::world_model::per_prefix_loss;
use dpwm::{ActionSpace, Model, ModelConfig, Network, WorldModel};

#[test]
fn the_horizon_code_tells_every_k_apart() {
    let ks: Vec<usize> = (1..=1000).collect();
    let code: Vec<f32> = horizon_code(&ks, 16, &device())
        .into_data()
        .try_to_vec()
        .unwrap();
    // K = 1: ln K = 0, so every sine is 0 and every cosine 1.
    let first: Vec<f32> = (0..16)
        .map(|i| if i % 2 == 0 { 0.0 } else { 1.0 })
        .collect();
    assert_eq!(code[..16], first[..]);
    for (i, row) in code.chunks(16).enumerate().skip(1) {
        let prev = &code[(i - 1) * 16..i * 16];
        assert!(
            max_abs_diff(row, prev) > 1e-4,
            "K = {} and {} share a code",
            i,
            i + 1
        );
    }
}

#[test]
fn the_horizon_code_changes_the_prediction_only_through_k() {
    let m = model("dpwm", "cpu-recipe", "cheetah-run", 3);
    let mut rng = Rng::new(4);
    let obs = values(&mut rng, 18);
    // The same action at every step: tokens far from the ends look alike for any K.
    let step = values(&mut rng, 6);
    let (a40, a41) = (step.repeat(40), step.repeat(41));
    let p = m.predict(&obs.repeat(2), &[&a40, &a41]).unwrap();
    assert!(max_abs_diff(&p[..18], &p[18..]) > 1e-4);
    // Padding a batch never changes a sample's prediction, code included.
    assert_eq!(m.predict(&obs, &[&a40]).unwrap(), p[..18]);
}

/// `z_a = [mean, token of step K − 1, code]` for every row of a ragged batch, and `g` takes it.
#[test]
fn the_last_token_is_the_final_real_steps_token() {
    let mut c = ModelConfig::preset("dpwm", "cpu-recipe", "cheetah-run").unwrap();
    let ModelConfig::Dpwm(d) = &mut c else {
        unreachable!()
    };
    d.action_encoder.last_token = true;
    let m = Model::new(c, "cheetah-run", 11, &device()).unwrap();
    let Network::Dpwm(net) = &m.network else {
        unreachable!()
    };
    let mut rng = Rng::new(12);
    let (a3, a9) = (values(&mut rng, 6 * 3), values(&mut rng, 6 * 9));
    let batch =
        ActionBatch::new(ActionSpace::Continuous { dim: 6 }, &[&a3, &a9], &device()).unwrap();
    let z: Vec<f32> = net
        .action_encoder
        .forward(&batch)
        .into_data()
        .try_to_vec::<f32>()
        .unwrap();
    let tokens: Vec<f32> = net
        .action_encoder
        .tokens(&batch)
        .into_data()
        .try_to_vec::<f32>()
        .unwrap();
    let (dm, width) = (128, 128 * 2 + 16);
    assert_eq!(z.len(), 2 * width);
    for (row, k) in [(0, 3), (1, 9)] {
        let token = &tokens[(row * 9 + k - 1) * dm..(row * 9 + k) * dm];
        assert_eq!(
            &z[row * width + dm..row * width + 2 * dm],
            token,
            "row {row}"
        );
    }
    // Padding a batch changes a sample's prediction only by the GEMMs' summation order (3 rows
    // alone, 18 in the batch).
    let obs = values(&mut rng, 18);
    let p = m.predict(&obs.repeat(2), &[&a3, &a9]).unwrap();
    assert!(max_abs_diff(&m.predict(&obs, &[&a3]).unwrap(), &p[..18]) < 1e-5);
}

/// A causal φ encodes every prefix in one pass: its codes, its summed loss and its prefix
/// predictions are those of one prediction per prefix (up to summation order); the paper's φ sees
/// ahead, so its prefixes differ.
#[test]
fn a_causal_phi_shares_one_pass_between_prefixes() {
    for causal in [true, false] {
        let mut c = ModelConfig::preset("dpwm", "cpu-recipe", "cheetah-run").unwrap();
        let ModelConfig::Dpwm(d) = &mut c else {
            unreachable!()
        };
        (d.action_encoder.last_token, d.action_encoder.causal) = (true, causal);
        let m = Model::new(c, "cheetah-run", 13, &device()).unwrap();
        let Network::Dpwm(net) = &m.network else {
            unreachable!()
        };
        let mut rng = Rng::new(14);
        let (a5, a40) = (values(&mut rng, 6 * 5), values(&mut rng, 6 * 40));
        let space = ActionSpace::Continuous { dim: 6 };
        let batch = ActionBatch::new(space, &[&a5, &a40], &device()).unwrap();
        let horizons = [2, 5, 5, 1, 17, 40];
        let shared = net.action_encoder.prefix_codes(&batch, &horizons);
        let each = net.action_encoder.forward(&batch.prefixes_of(&horizons));
        let (shared, each) = (
            shared.into_data().try_to_vec::<f32>().unwrap(),
            each.into_data().try_to_vec::<f32>().unwrap(),
        );
        assert_eq!(
            causal,
            max_abs_diff(&shared, &each) < 1e-5,
            "causal {causal}"
        );
        if !causal {
            continue;
        }
        let obs = values(&mut rng, 2 * 18);
        let obs = Tensor::<2>::from_data(burn::tensor::TensorData::new(obs, [2, 18]), &device());
        let target = Tensor::<2>::zeros([6, 18], &device());
        let loss = |l: Tensor<1>| l.into_scalar::<f32>();
        let shared = loss(net.horizons_loss(obs.clone(), &batch, &horizons, target.clone().into()));
        let each = loss(per_prefix_loss(
            net,
            obs.clone(),
            &batch,
            &horizons,
            target.into(),
        ));
        assert!((shared - each).abs() < 1e-5 * each, "{shared} vs {each}");
        let x0 = obs.narrow(0, 1, 1);
        let one = ActionBatch::new(space, &[&a40], &device()).unwrap();
        let prefixes: Vec<f32> = net
            .prefixes(x0.clone(), &one)
            .into_data()
            .try_to_vec::<f32>()
            .unwrap();
        for k in [1, 17, 40] {
            let prefix = ActionBatch::new(space, &[&a40[..6 * k]], &device()).unwrap();
            let direct: Vec<f32> = net
                .rollout(x0.clone(), &prefix)
                .into_data()
                .try_to_vec::<f32>()
                .unwrap();
            let row = &prefixes[(k - 1) * 18..k * 18];
            assert!(max_abs_diff(row, &direct) < 1e-5, "prefix {k}");
        }
    }
}

/// With `g`'s head at zero, a residual model predicts "no change" at every horizon.
#[test]
fn a_residual_model_starts_from_no_change() {
    let mut c = ModelConfig::preset("dpwm", "cpu-small", "hopper-hop").unwrap();
    let ModelConfig::Dpwm(d) = &mut c else {
        unreachable!()
    };
    d.residual = true;
    let mut m = Model::new(c, "hopper-hop", 5, &device()).unwrap();
    let Network::Dpwm(d) = &mut m.network else {
        unreachable!()
    };
    let head = &mut d.dynamics.head;
    head.weight = Param::from_tensor(Tensor::zeros(head.weight.dims(), &device()));
    let bias = head.bias.as_mut().unwrap();
    *bias = Param::from_tensor(Tensor::zeros(bias.dims(), &device()));
    let mut rng = Rng::new(6);
    let obs = values(&mut rng, 14);
    for k in [1, 37, 400] {
        let a = values(&mut rng, 4 * k);
        assert_eq!(m.predict(&obs, &[&a]).unwrap(), obs, "K = {k}");
    }
    // An encoding carries the observation: predicting from it is the same computation.
    let a = values(&mut rng, 4 * 9);
    let enc = m.encode(&obs).unwrap();
    assert_eq!(m.predict_encoded(&enc, &[&a]).unwrap(), obs);
}

#[test]
fn options_survive_a_save_and_the_paper_config_does_not_name_them() {
    let m = model("dpwm", "cpu-recipe", "walker-run", 7);
    let ModelConfig::Dpwm(c) = m.config() else {
        unreachable!()
    };
    assert!(c.residual && c.residual_gate);
    assert!(c.action_encoder.horizon_code == 16 && c.action_encoder.dropout == 0.0);
    let again = Model::from_bytes(&m.to_bytes().unwrap(), &device()).unwrap();
    assert_eq!(again.config(), m.config());
    let mut rng = Rng::new(8);
    let (obs, a) = (values(&mut rng, 18), values(&mut rng, 6 * 30));
    assert_eq!(
        again.predict(&obs, &[&a]).unwrap(),
        m.predict(&obs, &[&a]).unwrap()
    );

    // The paper's metadata is unchanged by the options' existence (files stay byte-identical).
    let paper = ModelConfig::preset("dpwm", "cpu-small", "walker-run").unwrap();
    let json = serde_json::to_string(&paper).unwrap();
    assert!(
        !json.contains("residual")
            && !json.contains("horizon_code")
            && !json.contains("last_token"),
        "{json}"
    );
}

#[test]
fn the_residual_output_is_refused_for_pixels() {
    let pong = |edit: fn(&mut dpwm::DpwmConfig)| {
        let mut c = ModelConfig::preset("dpwm", "cpu-recipe", "pong").unwrap();
        let ModelConfig::Dpwm(d) = &mut c else {
            unreachable!()
        };
        assert!(!d.residual, "cpu-recipe keeps pixels direct");
        edit(d);
        c.validate().map_err(|e| e.to_string())
    };
    assert!(pong(|_| {}).is_ok());
    let e = pong(|d| d.residual = true).unwrap_err();
    assert!(e.contains("residual"), "{e}");
    let e = pong(|d| d.action_encoder.horizon_code = 7).unwrap_err();
    assert!(e.contains("horizon_code 7"), "{e}");
    let e = pong(|d| d.residual_gate = true).unwrap_err();
    assert!(e.contains("residual_gate"), "{e}");
}

/// The gated form starts near "no change" too: the gate is σ(3) ≈ 0.95 with a zero head.
#[test]
fn a_gated_residual_model_starts_near_no_change() {
    let mut m = model("dpwm", "cpu-recipe", "hopper-hop", 9);
    let Network::Dpwm(d) = &mut m.network else {
        unreachable!()
    };
    let head = &mut d.dynamics.head;
    assert_eq!(head.weight.dims()[1], 28, "Δ and γ for each of 14 values");
    head.weight = Param::from_tensor(Tensor::zeros(head.weight.dims(), &device()));
    let bias = head.bias.as_mut().unwrap();
    *bias = Param::from_tensor(Tensor::zeros(bias.dims(), &device()));
    let mut rng = Rng::new(10);
    let obs = values(&mut rng, 14);
    let a = values(&mut rng, 4 * 20);
    let gate = 1.0 / (1.0 + (-3.0f32).exp());
    let want: Vec<f32> = obs.iter().map(|x| x * gate).collect();
    assert!(max_abs_diff(&m.predict(&obs, &[&a]).unwrap(), &want) < 1e-6);
}
