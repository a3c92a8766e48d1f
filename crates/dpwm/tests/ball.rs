//! `model.ball` (pixels, beyond the paper): a head on `ŝ_{t+K}` that draws Pong's ball where it
//! guesses it. The drawn ball is the one `objects` finds, at the guessed place; the labels are
//! where `objects` finds the true ball; a closed head leaves a model's frames as they were; the
//! head travels in the weights file.

mod common;
use burn::tensor::{Tensor, TensorData};
use common::*;
use dpwm::ball::{Ball, Labels};
use dpwm::objects::{BACKGROUND, locate};
use dpwm::rng::Rng;
use dpwm::{DpwmConfig, Model, ModelConfig, Network};

const H: usize = 160;
const W: usize = 160;

/// An empty court, `[1, 3·H·W]` (CHW, `[0, 1]`).
fn court() -> Tensor<2> {
    let v: Vec<f32> = (0..3)
        .flat_map(|c| std::iter::repeat_n(BACKGROUND[c] as f32 / 255.0, H * W))
        .collect();
    Tensor::from_data(TensorData::new(v, [1, 3 * H * W]), &device())
}

/// The logits that put the ball at `(row, column)` with presence `σ(π)`.
fn guess_at(pi: f32, row: f32, col: f32) -> Tensor<2> {
    let logit = |p: f32| (p / (1.0 - p)).ln();
    let v = vec![pi, logit(row / H as f32), logit(col / W as f32)];
    Tensor::from_data(TensorData::new(v, [1, 3]), &device())
}

/// `[1, 3·H·W]` in `[0, 1]` as `H×W×3` bytes.
fn rgb(frame: Tensor<2>) -> Vec<u8> {
    let v: Vec<f32> = frame.into_data().try_into_vec().unwrap();
    (0..H * W)
        .flat_map(|i| (0..3).map(move |c| (c, i)))
        .map(|(c, i)| (v[c * H * W + i] * 255.0).round() as u8)
        .collect()
}

fn pong(ball: bool) -> ModelConfig {
    let mut c = ModelConfig::preset("dpwm", "cpu-recipe", "pong").unwrap();
    let ModelConfig::Dpwm(d) = &mut c else {
        unreachable!()
    };
    d.pixel_codec.channels = vec![8, 8, 8];
    d.frames = 2;
    d.skip = 2;
    d.ball = ball;
    c
}

fn dpwm_config(c: &ModelConfig) -> &DpwmConfig {
    let ModelConfig::Dpwm(d) = c else {
        unreachable!()
    };
    d
}

#[test]
fn the_drawn_ball_is_found_where_the_head_guessed_it_and_labelled_there() {
    let head = Ball::new(8, &device());
    for (row, col) in [(40.5, 77.5), (3.5, 150.5), (120.0, 20.0)] {
        let frame = head.draw(court(), guess_at(12.0, row, col), H, W);
        let found = locate(&rgb(frame.clone()), W)
            .ball
            .expect("a ball is drawn");
        assert!(
            (found.0 - row).abs() <= 0.5 && (found.1 - col).abs() <= 0.5,
            "{found:?}"
        );
        let labels = Labels::of_frames(&frame, H, W, 1.0);
        let at: Vec<f32> = labels.centre.into_data().try_into_vec().unwrap();
        assert_eq!((at[0], at[1]), found);
        // An absent ball (σ(π) small) draws nothing the objects count.
        let faint = head.draw(court(), guess_at(-4.0, row, col), H, W);
        assert_eq!(locate(&rgb(faint.clone()), W).ball, None);
        let none = Labels::of_frames(&faint, H, W, 1.0).present;
        assert_eq!(none.into_data().try_into_vec::<f32>().unwrap(), [0.0]);
    }
}

#[test]
fn the_head_loss_counts_presence_and_the_distance_in_cells() {
    let frame = Ball::new(8, &device()).draw(court(), guess_at(12.0, 60.5, 90.5), H, W);
    let loss = |g: Tensor<2>, w: f64| {
        let l = Labels::of_frames(&frame, H, W, w).loss(g, H, W);
        l.into_scalar::<f32>()
    };
    assert!(loss(guess_at(20.0, 60.5, 90.5), 1.0) < 1e-4);
    // 8 px off in one coordinate is one cell: 1, times λ.
    assert!((loss(guess_at(20.0, 60.5, 98.5), 3.0) - 3.0).abs() < 1e-3);
    // A confident "no ball" where there is one costs the cross-entropy, ≈ |π|.
    assert!((loss(guess_at(-20.0, 60.5, 90.5), 1.0) - 20.0).abs() < 1e-3);
}

#[test]
fn a_closed_head_leaves_the_frames_as_they_were_and_is_saved_with_the_model() {
    let base = Model::new(pong(false), "pong", 3, &device()).unwrap();
    let Network::Dpwm(net) = base.network.clone() else {
        unreachable!()
    };
    let with = pong(true);
    let net = net.with_ball(dpwm_config(&with), 4);
    let mut meta = base.meta.clone();
    meta.config = with.clone();
    let closed = Model::from_parts(Network::Dpwm(net), meta, device());
    let mut rng = Rng::new(5);
    let obs: Vec<f32> = (0..2 * 3 * H * W).map(|_| rng.uniform() as f32).collect();
    for k in [1, 9, 60] {
        let a = discrete(&mut rng, k, 4);
        let (p, q) = (
            closed.predict(&obs, &[&a]).unwrap(),
            base.predict(&obs, &[&a]).unwrap(),
        );
        assert!(
            max_abs_diff(&p, &q) < 1e-4,
            "K = {k}: {}",
            max_abs_diff(&p, &q)
        );
    }
    let names: Vec<String> = closed.tensor_shapes().into_iter().map(|(n, _)| n).collect();
    for name in [
        "ball.hidden.weight",
        "ball.hidden.bias",
        "ball.out.weight",
        "ball.out.bias",
    ] {
        assert!(names.iter().any(|n| n == name), "{name} in {names:?}");
    }
    let bytes = closed.to_bytes().unwrap();
    let loaded = Model::from_bytes(&bytes, &device()).unwrap();
    let a = discrete(&mut rng, 7, 4);
    assert_eq!(
        loaded.predict(&obs, &[&a]).unwrap(),
        closed.predict(&obs, &[&a]).unwrap()
    );
}
