//! The planner (MPPI over a model, `dpwm::planner`) on models whose best actions are known.

use burn::module::Param;
use burn::tensor::{Device, Tensor, TensorData};
use dpwm::config::OneStepConfig;
use dpwm::{ActionSpace, Error, Model, ModelConfig, Network, ObsSpace, PlanSettings, Planner};

/// A cheetah-run one-step model with analytic dynamics: each step adds
/// `0.5 · silu(2 + a_0 − a_1 + 0.5 a_2)` to the body's forward speed (`qvel[0]`) and nothing
/// else changes. The reward grows with that speed and `silu` grows on `[−0.5, 4.5]`, so the
/// best actions are `a_0 = 1, a_1 = −1, a_2 = 1`, whatever `a_3..a_5`.
fn toy(out_bias: f32) -> Model {
    let device = Device::flex();
    let config = ModelConfig::OneStep(OneStepConfig {
        obs: ObsSpace::State { dim: 18 },
        actions: ActionSpace::Continuous { dim: 6 },
        width: 1,
        layers: 1,
    });
    let mut model = Model::new(config, "cheetah-run", 0, &device).unwrap();
    let Network::OneStep(net) = &mut model.network else {
        unreachable!()
    };
    let param = |v: Vec<f32>, shape: Vec<usize>| Param::from_tensor(tensor::<2>(v, shape, &device));
    let bias = |v: Vec<f32>| Param::from_tensor(tensor::<1>(v.clone(), vec![v.len()], &device));
    let mut w1 = vec![0.0; 24];
    (w1[18], w1[19], w1[20]) = (1.0, -1.0, 0.5);
    net.layers[0].weight = param(w1, vec![24, 1]);
    net.layers[0].bias = Some(bias(vec![2.0]));
    let mut w2 = vec![0.0; 18];
    w2[9] = 0.5;
    net.out.weight = param(w2, vec![1, 18]);
    net.out.bias = Some(bias(vec![out_bias; 18]));
    model
}

fn tensor<const D: usize>(v: Vec<f32>, shape: Vec<usize>, device: &Device) -> Tensor<D> {
    Tensor::from_data(TensorData::new(v, shape), device)
}

fn settings() -> PlanSettings {
    PlanSettings {
        samples: 64,
        iterations: 4,
        horizon: 8,
        elites: 8,
        ..Default::default()
    }
}

#[test]
fn finds_the_known_optimum() {
    let model = toy(0.0);
    let mut planner = Planner::new(&model, settings()).unwrap();
    let obs = vec![0.0f32; 18];
    let mut first = vec![];
    for _ in 0..5 {
        first = planner.decide(&model, &obs).unwrap().actions;
    }
    assert!(
        first[0] > 0.8 && first[1] < -0.8 && first[2] > 0.6,
        "{first:?}"
    );
    // The plan beats the all-zero plan by what the model says it should.
    let zero = model.predict(&obs, &[&[0.0; 48]]).unwrap()[9];
    let best = model.predict(&obs, &[&first.repeat(8)]).unwrap()[9];
    assert!(best > zero + 1.0, "{best} vs {zero}");
}

#[test]
fn the_same_seed_gives_the_same_actions() {
    let model = toy(0.0);
    let run = |seed| {
        let mut planner = Planner::new(&model, PlanSettings { seed, ..settings() }).unwrap();
        let obs: Vec<f32> = (0..18).map(|i| 0.1 * i as f32).collect();
        (0..3)
            .flat_map(|_| planner.decide(&model, &obs).unwrap().actions)
            .collect::<Vec<f32>>()
    };
    assert_eq!(run(7), run(7));
    assert_ne!(run(7), run(8));
    let mut planner = Planner::new(&model, settings()).unwrap();
    let first = planner.decide(&model, &[0.0; 18]).unwrap();
    planner.reset();
    assert_eq!(
        planner.decide(&model, &[0.0; 18]).unwrap(),
        first,
        "reset restarts the episode"
    );
}

#[test]
fn bad_settings_are_refused_by_name() {
    let model = toy(0.0);
    let cases: [(&str, PlanSettings); 7] = [
        (
            "samples",
            PlanSettings {
                samples: 1,
                ..settings()
            },
        ),
        (
            "elites",
            PlanSettings {
                elites: 65,
                ..settings()
            },
        ),
        (
            "horizon",
            PlanSettings {
                horizon: 0,
                ..settings()
            },
        ),
        (
            "replan",
            PlanSettings {
                replan: 9,
                ..settings()
            },
        ),
        (
            "noise",
            PlanSettings {
                noise: f64::NAN,
                ..settings()
            },
        ),
        (
            "min_noise",
            PlanSettings {
                min_noise: 0.9,
                ..settings()
            },
        ),
        (
            "temperature",
            PlanSettings {
                temperature: 0.0,
                ..settings()
            },
        ),
    ];
    for (name, s) in cases {
        let err = Planner::new(&model, s).unwrap_err().to_string();
        assert!(err.contains(&format!("planner: {name} =")), "{name}: {err}");
    }
}

#[test]
fn models_it_cannot_plan_with_are_named() {
    let device = Device::flex();
    let humanoid = ModelConfig::preset("one_step", "cpu-small", "humanoid-walk").unwrap();
    let model = Model::new(humanoid, "humanoid-walk", 0, &device).unwrap();
    let err = Planner::new(&model, settings()).unwrap_err().to_string();
    assert!(err.contains("no reward for task 'humanoid-walk'"), "{err}");
    let pong = ModelConfig::preset("dpwm", "cpu-small", "pong").unwrap();
    let model = Model::new(pong, "pong", 0, &device).unwrap();
    let err = Planner::new(&model, settings()).unwrap_err().to_string();
    assert!(err.contains("'pong'"), "{err}");
}

#[test]
fn a_non_finite_prediction_is_an_error_not_an_action() {
    let model = toy(f32::MAX);
    let mut planner = Planner::new(&model, settings()).unwrap();
    match planner.decide(&model, &[0.0; 18]) {
        Err(Error::Diverged { .. }) => {}
        other => panic!("expected a Diverged error, got {other:?}"),
    }
}

#[test]
fn every_model_kind_plans() {
    let device = Device::flex();
    for kind in ["dpwm", "one_step", "adm", "mosim"] {
        let env = "cheetah-run";
        let mut config = ModelConfig::preset(kind, "cpu-small", env).unwrap();
        if let ModelConfig::Dpwm(c) = &mut config {
            c.action_encoder.causal = true;
        }
        let model = Model::new(config, env, 0, &device).unwrap();
        let s = PlanSettings {
            samples: 8,
            iterations: 1,
            horizon: 6,
            elites: 2,
            stride: 4,
            ..Default::default()
        };
        let d = Planner::new(&model, s)
            .unwrap()
            .decide(&model, &[0.0; 18])
            .unwrap();
        assert_eq!(d.actions.len(), 6, "{kind}");
        assert!(
            d.actions.iter().all(|a| a.abs() <= 1.0),
            "{kind}: {:?}",
            d.actions
        );
        assert_eq!(d.evaluations, 8);
    }
}

#[test]
fn horizons_agree_with_endpoint_predictions() {
    // predict_horizons (one pass for a causal DPWM, one rollout for the step-wise models) gives
    // what predict gives on each prefix.
    let device = Device::flex();
    for (kind, causal) in [
        ("dpwm", true),
        ("dpwm", false),
        ("one_step", false),
        ("adm", false),
    ] {
        let mut config = ModelConfig::preset(kind, "cpu-small", "cheetah-run").unwrap();
        if let ModelConfig::Dpwm(c) = &mut config {
            c.action_encoder.causal = causal;
        }
        let model = Model::new(config, "cheetah-run", 3, &device).unwrap();
        let obs: Vec<f32> = (0..18).map(|i| (i as f32 * 0.37).sin()).collect();
        let seqs: Vec<Vec<f32>> = (0..3)
            .map(|b| {
                (0..7 * 6)
                    .map(|i| ((b * 100 + i) as f32 * 0.11).cos())
                    .collect()
            })
            .collect();
        let refs: Vec<&[f32]> = seqs.iter().map(|s| s.as_slice()).collect();
        let horizons = [2, 5, 7];
        let got = model.predict_horizons(&obs, &refs, &horizons).unwrap();
        for (b, seq) in seqs.iter().enumerate() {
            for (p, &h) in horizons.iter().enumerate() {
                let want = model.predict(&obs, &[&seq[..h * 6]]).unwrap();
                let row = &got[(b * 3 + p) * 18..(b * 3 + p + 1) * 18];
                for (g, w) in row.iter().zip(&want) {
                    assert!(
                        (g - w).abs() < 1e-4 * (1.0 + w.abs()),
                        "{kind} {causal} b{b} h{h}: {g} vs {w}"
                    );
                }
            }
        }
    }
}

/// The toy's dynamics written out, as the true simulator would be (`Planner::for_task`): the
/// forward speed after `h` steps is `Σ 0.5 · silu(2 + a_0 − a_1 + 0.5 a_2)` over them.
struct Analytic;

impl dpwm::Dynamics for Analytic {
    fn predict_horizons(
        &self,
        obs: &[f32],
        seqs: &[&[f32]],
        horizons: &[usize],
    ) -> dpwm::Result<Vec<f32>> {
        let silu = |x: f32| x / (1.0 + (-x).exp());
        let mut out = vec![];
        for seq in seqs {
            for &h in horizons {
                let mut s = obs.to_vec();
                s[9] += (seq.chunks(6).take(h))
                    .map(|a| 0.5 * silu(2.0 + a[0] - a[1] + 0.5 * a[2]))
                    .sum::<f32>();
                out.extend(s);
            }
        }
        Ok(out)
    }
}

#[test]
fn a_planner_for_a_task_plans_over_any_dynamics() {
    let mut planner = Planner::for_task("cheetah-run", settings()).unwrap();
    let mut a = vec![];
    for _ in 0..5 {
        a = planner.decide(&Analytic, &[0.0; 18]).unwrap().actions;
    }
    assert!(a[0] > 0.8 && a[1] < -0.8 && a[2] > 0.6, "{a:?}");
    assert!(
        Planner::for_task("pong", PlanSettings::default())
            .unwrap_err()
            .to_string()
            .contains("pong")
    );
}
