//! The action encoder's documented attention pattern, local window and RoPE, on flex inference
//! (the fused kernel). The tensor path that training runs, dense and banded, is held to the same
//! numbers in trainer/tests/fused.rs.

mod common;
use burn::tensor::{Tensor, TensorData};
use common::*;
use dpwm::action::ActionEncoder;
use dpwm::config::ActionEncoderConfig;
use dpwm::fused::{self, Rope, Rows};
use dpwm::init::reinit;
use dpwm::rng::Rng;
use dpwm::{ActionBatch, ActionSpace};

/// Dense (T ≤ 128) and banded (longer) lengths, changes at and around chunk edges, for the
/// paper's window (`|i − j| ≤ 10`) and the causal one (`i − 20 ≤ j ≤ i`). On flex these run the
/// fused kernel; trainer/tests/fused.rs holds the tensor path to it.
#[test]
fn one_layer_token_sees_exactly_its_window() {
    for causal in [false, true] {
        for (t, j) in [
            (60, 30),
            (150, 95),
            (150, 96),
            (150, 3),
            (150, 149),
            (160, 159),
        ] {
            token_sees_its_window(causal, t, j);
        }
    }
}

fn token_sees_its_window(causal: bool, t: usize, j: usize) {
    let config = ActionEncoderConfig {
        layers: 1,
        causal,
        ..Default::default()
    };
    let space = ActionSpace::Continuous { dim: 3 };
    let encoder = reinit(ActionEncoder::new(&config, space, &device()), 7);
    let mut rng = Rng::new(8);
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
        let inside = match causal {
            false => i.abs_diff(j) <= config.window / 2,
            true => j <= i && i - j <= config.window,
        };
        assert_eq!(
            diff > 0.0,
            inside,
            "causal {causal}, token {i}, changed action {j}: diff {diff}"
        );
    }
}

/// The dot products of queries and keys `[t, d]` (one head) put at positions `offset..offset + t`
/// and rotated by `fused::rope`.
fn scores(q: &Tensor<2>, k: &Tensor<2>, offset: usize) -> Vec<f32> {
    let ([t, d], device) = (q.dims(), q.device());
    let rows = Rows::new(&[offset + t], offset + t, &device);
    let rope = Rope::new(&rows, d, 10_000.0, &device);
    let rotated = |x: &Tensor<2>| {
        let x = Tensor::cat(vec![Tensor::zeros([offset, d], &device), x.clone()], 0);
        fused::rope(x, &rope).narrow(0, offset, t)
    };
    rotated(q)
        .matmul(rotated(k).transpose())
        .into_data()
        .try_to_vec::<f32>()
        .unwrap()
}

#[test]
fn rope_scores_depend_only_on_relative_position() {
    let mut rng = Rng::new(9);
    let (t, d) = (12, 64);
    let tensor = |v: Vec<f32>| Tensor::<2>::from_data(TensorData::new(v, [t, d]), &device());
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
        .matmul(k.transpose())
        .into_data()
        .try_to_vec::<f32>()
        .unwrap();
    assert!(max_abs_diff(&s0, &plain) > 1e-2);
}
