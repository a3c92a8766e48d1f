//! The action encoder's documented attention pattern: local window and RoPE.

mod common;
use burn::tensor::{Tensor, TensorData};
use common::*;
use dpwm::action::{ActionEncoder, rope};
use dpwm::config::ActionEncoderConfig;
use dpwm::init::{Rng, reinit};
use dpwm::{ActionBatch, ActionSpace};

#[test]
fn one_layer_token_sees_exactly_its_window() {
    let config = ActionEncoderConfig {
        layers: 1,
        ..Default::default()
    };
    let space = ActionSpace::Continuous { dim: 3 };
    let encoder = reinit(ActionEncoder::new(&config, space, &device()), 7);
    let mut rng = Rng::new(8);
    let (t, j) = (60, 30);
    let base = values(&mut rng, t * 3);
    let mut changed = base.clone();
    changed[j * 3] += 1.0;
    let tokens = |a: &[f32]| {
        let batch = ActionBatch::new(space, &[a], &device()).unwrap();
        encoder
            .tokens(&batch)
            .into_data()
            .try_to_vec::<f32>()
            .unwrap()
    };
    let (before, after) = (tokens(&base), tokens(&changed));
    let d = config.d_model;
    for i in 0..t {
        let diff = max_abs_diff(&before[i * d..(i + 1) * d], &after[i * d..(i + 1) * d]);
        let inside = i.abs_diff(j) <= config.window / 2;
        assert_eq!(
            diff > 0.0,
            inside,
            "token {i}, changed action {j}: diff {diff}"
        );
    }
}

fn scores(q: &Tensor<4>, k: &Tensor<4>, offset: usize) -> Vec<f32> {
    let q = rope(q.clone(), offset, 10_000.0);
    let k = rope(k.clone(), offset, 10_000.0);
    q.matmul(k.swap_dims(2, 3))
        .into_data()
        .try_to_vec::<f32>()
        .unwrap()
}

#[test]
fn rope_scores_depend_only_on_relative_position() {
    let mut rng = Rng::new(9);
    let (t, d) = (12, 64);
    let tensor = |v: Vec<f32>| Tensor::<4>::from_data(TensorData::new(v, [1, 1, t, d]), &device());
    let q = tensor(values(&mut rng, t * d));
    let k = tensor(values(&mut rng, t * d));
    let s0 = scores(&q, &k, 0);
    for shift in [1, 7, 300] {
        assert!(
            max_abs_diff(&s0, &scores(&q, &k, shift)) < 1e-3,
            "shift {shift}"
        );
    }
    // RoPE does act: the scores differ from the unrotated dot products.
    let plain = q
        .matmul(k.swap_dims(2, 3))
        .into_data()
        .try_to_vec::<f32>()
        .unwrap();
    assert!(max_abs_diff(&s0, &plain) > 1e-2);
}
