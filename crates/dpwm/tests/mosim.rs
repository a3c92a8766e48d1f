//! MoSim: its integrator, its quaternion handling, its shapes and its weights file.

mod common;
use burn::tensor::{Tensor, TensorData};
use common::*;
use dpwm::baselines::mosim::{quaternion_rate, renormalize_quaternion, rk4};
use dpwm::rng::Rng;
use dpwm::{Model, ModelConfig, Network, Normalizer};

fn row(v: &[f32]) -> Tensor<2> {
    Tensor::from_data(TensorData::new(v.to_vec(), [1, v.len()]), &device())
}

fn vec(t: Tensor<2>) -> Vec<f32> {
    t.into_data().try_to_vec::<f32>().unwrap()
}

/// RK4 on the harmonic oscillator `ẍ = −ω² x` matches `x = cos ωt`, `ẋ = −ω sin ωt` to its
/// fourth order: halving the step cuts the error about 16×.
#[test]
fn rk4_matches_the_closed_form_of_a_linear_ode() {
    let w = 3.0f64;
    let error = |steps: usize| {
        let h = 1.0 / steps as f64;
        let mut x = row(&[1.0, 0.0]);
        for _ in 0..steps {
            x = rk4(x, h, |x| {
                let p = x.clone().narrow(1, 0, 1);
                let v = x.narrow(1, 1, 1);
                Tensor::cat(vec![v, p * (-w * w)], 1)
            });
        }
        let got = vec(x);
        let want = [w.cos(), -w * w.sin()];
        (got[0] as f64 - want[0])
            .abs()
            .max((got[1] as f64 - want[1]).abs())
    };
    let (coarse, fine) = (error(20), error(40));
    assert!(coarse < 1e-3, "RK4 error with h = 1/20: {coarse}");
    assert!(
        coarse / fine > 10.0,
        "not fourth order: {coarse} → {fine} when halving h"
    );
}

/// A constant body rate turns the quaternion as the closed form `q₀ ⊗ (cos ½|ω|t, sin ½|ω|t · ω̂)`,
/// and it stays unit-norm.
#[test]
fn quaternion_follows_a_constant_rotation_and_stays_unit() {
    let q0 = [0.5f32, 0.5, -0.5, 0.5];
    let omega = [0.3f32, -1.2, 0.7];
    let (t, steps) = (2.0f64, 200);
    let h = t / steps as f64;
    let mut q = row(&q0);
    for _ in 0..steps {
        let state = rk4(
            Tensor::cat(vec![row(&[0.0; 3]), q.clone(), row(&[0.0])], 1),
            h,
            |x| {
                let rate = quaternion_rate(x.clone().narrow(1, 3, 4), row(&omega));
                Tensor::cat(vec![row(&[0.0; 3]), rate, row(&[0.0])], 1)
            },
        );
        q = renormalize_quaternion(state).narrow(1, 3, 4);
    }
    let got = vec(q);
    let n = omega.iter().map(|w| (w * w) as f64).sum::<f64>().sqrt();
    let (c, s) = ((n * t / 2.0).cos(), (n * t / 2.0).sin() / n);
    let r = [
        c,
        s * omega[0] as f64,
        s * omega[1] as f64,
        s * omega[2] as f64,
    ];
    let [w, x, y, z] = q0.map(f64::from);
    let want = [
        w * r[0] - x * r[1] - y * r[2] - z * r[3],
        w * r[1] + x * r[0] + y * r[3] - z * r[2],
        w * r[2] - x * r[3] + y * r[0] + z * r[1],
        w * r[3] + x * r[2] - y * r[1] + z * r[0],
    ];
    for i in 0..4 {
        assert!(
            (got[i] as f64 - want[i]).abs() < 1e-4,
            "q[{i}]: {got:?} vs {want:?}"
        );
    }
    let norm: f32 = got.iter().map(|v| v * v).sum::<f32>().sqrt();
    assert!((norm - 1.0).abs() < 1e-6, "norm {norm}");
}

/// A humanoid state: unit root quaternion, small joint angles and velocities.
fn humanoid_state(rng: &mut Rng) -> Vec<f32> {
    let mut s: Vec<f32> = (0..55).map(|_| 0.1 * rng.normal() as f32).collect();
    let q: Vec<f32> = (0..4).map(|_| rng.normal() as f32).collect();
    let n = q.iter().map(|v| v * v).sum::<f32>().sqrt();
    for i in 0..4 {
        s[3 + i] = q[i] / n;
    }
    s
}

#[test]
fn humanoid_rollout_has_the_right_shapes_and_unit_quaternions() {
    let config = ModelConfig::preset("mosim", "cpu-small", "humanoid-walk").unwrap();
    let model = Model::new(config, "humanoid-walk", 3, &device()).unwrap();
    let mut rng = Rng::new(4);
    let obs = humanoid_state(&mut rng);
    let actions = values(&mut rng, 30 * 21);
    let actions: Vec<f32> = actions.iter().map(|a| 0.1 * a).collect();
    let path = model.predict_prefixes(&obs, &actions).unwrap();
    assert_eq!(path.len(), 30 * 55);
    let end = model.predict(&obs, &[&actions]).unwrap();
    assert_eq!(end, path[29 * 55..].to_vec());
    for (t, s) in path.chunks(55).enumerate() {
        if s.iter().all(|v| v.is_finite()) {
            let norm = s[3..7].iter().map(|v| v * v).sum::<f32>().sqrt();
            assert!((norm - 1.0).abs() < 1e-5, "step {t}: |quaternion| = {norm}");
        }
    }
    // The vector field's position rows are the rigid-body kinematics: q̇ = v around the root's
    // quaternion, whose rate is ½ q ⊗ (0, ω).
    let Network::MoSim(mosim) = &model.network else {
        panic!("not a MoSim network")
    };
    let x = row(&obs);
    let f = vec(mosim.field(x.clone(), row(&actions[..21])));
    let rate = vec(quaternion_rate(x.narrow(1, 3, 4), row(&obs[31..34])));
    assert_eq!(&f[0..3], &obs[28..31], "root position rate");
    assert_eq!(&f[3..7], &rate[..], "root quaternion rate");
    assert_eq!(&f[7..28], &obs[34..55], "joint angle rates");
}

#[test]
fn weights_round_trip_keeps_predictions_and_normalizer() {
    let mut config = ModelConfig::preset("mosim", "cpu-small", "cheetah-run").unwrap();
    let mut rng = Rng::new(5);
    let normalizer = Normalizer {
        mean: (0..18).map(|_| rng.normal() as f32).collect(),
        std: (0..18).map(|_| 0.5 + rng.uniform() as f32).collect(),
    };
    if let ModelConfig::Mosim(c) = &mut config {
        c.state_mean = normalizer.mean.clone();
        c.state_std = normalizer.std.clone();
    }
    let mut model = Model::new(config, "cheetah-run", 6, &device()).unwrap();
    model.meta.normalizer = Some(normalizer);
    assert!(matches!(model.network, Network::MoSim(_)));
    let obs = values(&mut rng, 18);
    let actions = values(&mut rng, 10 * 6);
    let before = model.predict(&obs, &[&actions]).unwrap();
    let path = std::env::temp_dir().join("dpwm-mosim-roundtrip.safetensors");
    model.save(&path).unwrap();
    let loaded = Model::load(&path, &device()).unwrap();
    assert_eq!(loaded.config(), model.config());
    assert_eq!(loaded.predict(&obs, &[&actions]).unwrap(), before);
    std::fs::remove_file(path).ok();
}

#[test]
fn bad_mosim_configs_are_refused() {
    assert!(ModelConfig::preset("mosim", "paper", "pong").is_err());
    let mut config = ModelConfig::preset("mosim", "paper", "cheetah-run").unwrap();
    if let ModelConfig::Mosim(c) = &mut config {
        c.nq = 8;
    }
    let err = config.validate().unwrap_err().to_string();
    assert!(err.contains("nq 8 + nv 9"), "{err}");
}
