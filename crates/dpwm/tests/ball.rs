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
use dpwm::track::{self, Line};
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

/// `a` and `b` predict the same frames from `obs` (within 1e-4) at K = 1, 9 and 60.
fn predicts_alike(a: &Model, b: &Model, obs: &[f32], rng: &mut Rng) {
    for k in [1, 9, 60] {
        let actions = discrete(rng, k, 4);
        let (p, q) = (
            a.predict(obs, &[&actions]).unwrap(),
            b.predict(obs, &[&actions]).unwrap(),
        );
        let d = max_abs_diff(&p, &q);
        assert!(d < 1e-4, "K = {k}: {d}");
    }
}

#[test]
fn the_drawn_ball_is_found_where_the_head_guessed_it_and_labelled_there() {
    let head = Ball::new(8, false, &device());
    for (row, col) in [(40.5, 77.5), (3.5, 150.5), (120.0, 20.0)] {
        let frame = head.draw(court(), guess_at(12.0, row, col), H, W, None);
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
        let faint = head.draw(court(), guess_at(-4.0, row, col), H, W, None);
        assert_eq!(locate(&rgb(faint.clone()), W).ball, None);
        let none = Labels::of_frames(&faint, H, W, 1.0).present;
        assert_eq!(none.into_data().try_into_vec::<f32>().unwrap(), [0.0]);
        // Drawn sharp (`model.ball_sharp`), that faint ball (p = σ(−4) ≈ 0.018) is drawn whole
        // from presence 0.01 on, as the sure one is, and not at all from 0.02 on.
        let whole = head.draw(court(), guess_at(-4.0, row, col), H, W, Some(0.01));
        let sure = head.draw(court(), guess_at(40.0, row, col), H, W, None);
        assert_eq!(rgb(whole), rgb(sure));
        let gone = head.draw(court(), guess_at(-4.0, row, col), H, W, Some(0.02));
        assert_eq!(rgb(gone), rgb(court()));
    }
}

#[test]
fn the_head_loss_counts_presence_and_the_distance_in_cells() {
    let frame =
        Ball::new(8, false, &device()).draw(court(), guess_at(12.0, 60.5, 90.5), H, W, None);
    let loss = |g: Tensor<2>, w: f64| {
        let l = Labels::of_frames(&frame, H, W, w).loss(g, H, W, None);
        l.into_scalar::<f32>()
    };
    assert!(loss(guess_at(20.0, 60.5, 90.5), 1.0) < 1e-4);
    // 8 px off in one coordinate is one cell: 1, times λ.
    assert!((loss(guess_at(20.0, 60.5, 98.5), 3.0) - 3.0).abs() < 1e-3);
    // A confident "no ball" where there is one costs the cross-entropy, ≈ |π|.
    assert!((loss(guess_at(-20.0, 60.5, 90.5), 1.0) - 20.0).abs() < 1e-3);
    // Mirrored (a serve: the input showed no ball), a guess at the true ball's image about the
    // serve's place costs nothing, along either axis; unmirrored rows and labels cost as before.
    let image = |v: f32, c: f32| 2.0 * c - v;
    let (ry, rx) = (image(60.5, track::SERVE[0]), image(90.5, track::SERVE[1]));
    let mirrored = |g: Tensor<2>, unseen: f32| {
        let labels = Labels {
            mirror: true,
            ..Labels::of_frames(&frame, H, W, 1.0)
        };
        let unseen = Tensor::from_data(TensorData::new(vec![unseen], [1, 1]), &device());
        labels.loss(g, H, W, Some(unseen)).into_scalar::<f32>()
    };
    for g in [(ry, rx), (60.5, rx), (ry, 90.5), (60.5, 90.5)] {
        assert!(mirrored(guess_at(20.0, g.0, g.1), 1.0) < 1e-3, "{g:?}");
    }
    let far = loss(guess_at(20.0, ry, rx), 1.0);
    assert!(far > 1.0 && (mirrored(guess_at(20.0, ry, rx), 0.0) - far).abs() < 1e-4);
    // 8 px from the image is one cell, as from the ball.
    assert!((mirrored(guess_at(20.0, ry, rx + 8.0), 1.0) - 1.0).abs() < 1e-3);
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
    predicts_alike(&closed, &base, &obs, &mut rng);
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

/// Two frames back to back, `[1, 2·3·H·W]`, with the ball drawn at `before` and `now` (`None`:
/// not drawn).
fn two_frames(before: Option<(f32, f32)>, now: Option<(f32, f32)>) -> Tensor<2> {
    let head = Ball::new(8, false, &device());
    let frame = |at: Option<(f32, f32)>| match at {
        Some((r, c)) => head.draw(court(), guess_at(12.0, r, c), H, W, None),
        None => court(),
    };
    Tensor::cat(vec![frame(before), frame(now)], 1)
}

fn row(t: Tensor<2>) -> Vec<f32> {
    t.into_data().try_into_vec().unwrap()
}

#[test]
fn the_course_is_where_the_two_frames_show_the_ball_and_its_straight_line() {
    let frames = two_frames(Some((40.5, 60.5)), Some((44.5, 66.5)));
    let v = row(frames.clone());
    let (before, now) = v.split_at(3 * H * W);
    let ((y0, x0), (y, x)) = (
        track::ball_in(before, H, W).unwrap(),
        track::ball_in(now, H, W).unwrap(),
    );
    assert!((y - 44.5).abs() <= 0.5 && (x - 66.5).abs() <= 0.5 && (y0 - 40.5).abs() <= 0.5);
    let b = track::observed(&frames, H, W);
    let (vy, vx) = (y - y0, x - x0);
    let want = [1.0, 1.0, y / 160.0, x / 160.0, vy / 8.0, vx / 8.0];
    assert_eq!(row(b.clone()), want);
    // At K = 10 the straight line is 10 steps of the velocity on; at K = 100 its row is
    // reflected at the bottom row and again at the top, its column clamped at 2W.
    let course = track::course(
        b.clone().repeat_dim(0, 2),
        &[10, 100],
        H,
        W,
        Line::default(),
    );
    let c = row(course.features.clone());
    let (k10, k100) = c.split_at(track::FEATURES);
    let line = [
        (y + 10.0 * vy) / 160.0,
        (x + 10.0 * vx) / 160.0,
        libm::logf(10.0) / 8.0,
    ];
    assert!(max_abs_diff(&k10[6..], &line) < 1e-6, "{k10:?}");
    // About 444 rows down: 318 − 444 off the bottom row, then its negative off the top.
    let bounced = -(318.0 - (y + 100.0 * vy));
    assert!((0.0..159.0).contains(&bounced), "{bounced}");
    let line = [bounced / 160.0, 2.0, libm::logf(100.0) / 8.0];
    assert!(max_abs_diff(&k100[6..], &line) < 1e-5, "{k100:?}");
    // Reflected at the paddles' faces (columns 20.5 and 139.5) too, the column at K = 100 turns
    // off the right face, the left one, the right one again and ends between them; at K = 10
    // the line meets no paddle and the rows are the same.
    let bounce = Line {
        bounce: true,
        serve: false,
    };
    let bounced_course = track::course(b.repeat_dim(0, 2), &[10, 100], H, W, bounce);
    let f = row(bounced_course.features);
    assert_eq!(f[..track::FEATURES], *k10);
    let (x100, span) = (x + 100.0 * vx - 20.5, 119.0);
    let u = x100.rem_euclid(2.0 * span);
    let column = 20.5 + if u > span { 2.0 * span - u } else { u };
    assert!(
        x100 > 2.0 * span && (20.5..139.5).contains(&column),
        "{x100} {column}"
    );
    let want = [bounced / 160.0, column / 160.0, libm::logf(100.0) / 8.0];
    assert!(
        max_abs_diff(&f[track::FEATURES + 6..], &want) < 1e-5,
        "{f:?}"
    );
    // A closed head guesses the straight line (clamped into the frame), the ball absent.
    let head = Ball::new(8, true, &device()).closed();
    let guess = head.guess(Tensor::zeros([2, 8], &device()), Some(course));
    let g = row(dpwm::fused::sigmoid(guess));
    let want = [y + 10.0 * vy, x + 10.0 * vx, bounced, 159.5];
    let got = [g[1] * 160.0, g[2] * 160.0, g[4] * 160.0, g[5] * 160.0];
    assert!(max_abs_diff(&got, &want) < 1e-3, "{got:?}");
    assert!(g[0] < 1e-4 && g[3] < 1e-4);
    // A ball that only the last frame shows has no velocity; none at all, no course.
    let b = row(track::observed(&two_frames(None, Some((44.5, 66.5))), H, W));
    assert_eq!(b, [1.0, 0.0, y / 160.0, x / 160.0, 0.0, 0.0]);
    let none = track::observed(&two_frames(None, None), H, W);
    assert_eq!(row(none.clone()), [0.0; 6]);
    // Serving, a frame without the ball starts the line at the serve's place at every K (and
    // the bounce keeps it, between the faces); a frame with the ball runs it as before.
    let serve = Line {
        bounce: true,
        serve: true,
    };
    let both = Tensor::cat(vec![none.clone(), none, track::observed(&frames, H, W)], 0);
    let f = row(track::course(both.clone(), &[1, 100, 100], H, W, serve).features);
    let at = [track::SERVE[0] / 160.0, track::SERVE[1] / 160.0];
    assert!(max_abs_diff(&f[6..8], &at) < 1e-6, "{f:?}");
    let k100 = &f[track::FEATURES..2 * track::FEATURES];
    assert!(max_abs_diff(&k100[6..8], &at) < 1e-6, "{f:?}");
    let seen = track::course(both.narrow(0, 2, 1), &[100], H, W, bounce);
    assert_eq!(f[2 * track::FEATURES..], *row(seen.features));
}

#[test]
fn a_head_grown_to_read_the_course_starts_closed_and_is_saved_with_it() {
    let (from, mut to) = (pong(true), pong(true));
    let ModelConfig::Dpwm(d) = &mut to else {
        unreachable!()
    };
    d.ball_track = true;
    let base = Model::new(from.clone(), "pong", 3, &device()).unwrap();
    let grown = base.network.clone().grown_to(&from, &to, 3).unwrap();
    let mut meta = base.meta.clone();
    meta.config = to.clone();
    let tracked = Model::from_parts(grown, meta, device());
    let shapes = tracked.tensor_shapes();
    let hidden = shapes
        .iter()
        .find(|(n, _)| n == "ball.hidden.weight")
        .unwrap();
    let latent = dpwm_config(&to).latent;
    assert_eq!(hidden.1, [latent, latent + track::FEATURES]);
    // Its base without the (seeded, open) head: what the closed head must leave as it was.
    let Network::Dpwm(mut plain) = base.network.clone() else {
        unreachable!()
    };
    plain.ball = None;
    let mut meta = base.meta.clone();
    meta.config = pong(false);
    let plain = Model::from_parts(Network::Dpwm(plain), meta, device());
    let obs: Vec<f32> = row(two_frames(Some((40.5, 60.5)), Some((44.5, 66.5))));
    let mut rng = Rng::new(6);
    predicts_alike(&tracked, &plain, &obs, &mut rng);
    let loaded = Model::from_bytes(&tracked.to_bytes().unwrap(), &device()).unwrap();
    let a = discrete(&mut rng, 7, 4);
    assert_eq!(
        loaded.predict(&obs, &[&a]).unwrap(),
        tracked.predict(&obs, &[&a]).unwrap()
    );
    // The course needs the ball head and the frames that show its velocity.
    let ModelConfig::Dpwm(d) = &mut to else {
        unreachable!()
    };
    d.frames = 1;
    let err = Model::new(to, "pong", 3, &device())
        .unwrap_err()
        .to_string();
    assert!(err.contains("ball_track needs"), "{err}");
    // The bouncing line keeps the head's weights (a warm start) and needs the course.
    let mut bouncing = pong(true);
    let ModelConfig::Dpwm(d) = &mut bouncing else {
        unreachable!()
    };
    d.ball_bounce = true;
    let err = Model::new(bouncing.clone(), "pong", 3, &device())
        .unwrap_err()
        .to_string();
    assert!(err.contains("ball_bounce needs ball_track"), "{err}");
    let ModelConfig::Dpwm(d) = &mut bouncing else {
        unreachable!()
    };
    d.ball_track = true;
    let tracked_config = tracked.meta.config.clone();
    let grown = tracked
        .network
        .clone()
        .grown_to(&tracked_config, &bouncing, 3)
        .unwrap();
    let mut meta = tracked.meta.clone();
    meta.config = bouncing;
    let bounces = Model::from_parts(grown, meta, device());
    assert_eq!(bounces.tensor_shapes(), tracked.tensor_shapes());
    let saved = Model::from_bytes(&bounces.to_bytes().unwrap(), &device()).unwrap();
    assert_eq!(saved.meta.config, bounces.meta.config);
    // So does the serving line; it needs the course, and a line's options never turn off.
    let mut serving = bounces.meta.config.clone();
    let ModelConfig::Dpwm(d) = &mut serving else {
        unreachable!()
    };
    d.ball_serve = true;
    let grown = bounces
        .network
        .clone()
        .grown_to(&bounces.meta.config, &serving, 3);
    assert!(grown.is_some());
    let back = grown.unwrap().grown_to(&serving, &bounces.meta.config, 3);
    assert!(back.is_none());
    let ModelConfig::Dpwm(d) = &mut serving else {
        unreachable!()
    };
    d.ball_track = false;
    d.ball_bounce = false;
    let err = Model::new(serving, "pong", 3, &device()).unwrap_err();
    assert!(
        err.to_string().contains("ball_serve needs ball_track"),
        "{err}"
    );
    // Drawing the ball sharp is a model's own way of drawing: any head takes it, and only a
    // presence in (0, 1).
    let mut sharp = bounces.meta.config.clone();
    let ModelConfig::Dpwm(d) = &mut sharp else {
        unreachable!()
    };
    d.ball_sharp = 0.3;
    let grown = bounces
        .network
        .clone()
        .grown_to(&bounces.meta.config, &sharp, 3);
    assert!(grown.is_some());
    for bad in [1.0, -0.1, f32::NAN] {
        let ModelConfig::Dpwm(d) = &mut sharp else {
            unreachable!()
        };
        d.ball_sharp = bad;
        let err = Model::new(sharp.clone(), "pong", 3, &device()).unwrap_err();
        assert!(err.to_string().contains("ball_sharp"), "{err}");
    }
}

#[test]
fn a_model_set_to_draw_its_ball_sharp_predicts_as_the_file_that_says_so_and_refuses_by_name() {
    let mut rng = Rng::new(6);
    let obs: Vec<f32> = (0..2 * 3 * H * W).map(|_| rng.uniform() as f32).collect();
    let a = discrete(&mut rng, 9, 4);
    let soft = Model::new(pong(true), "pong", 3, &device()).unwrap();
    let mut sharp = Model::from_bytes(&soft.to_bytes().unwrap(), &device()).unwrap();
    sharp.set_ball_sharp(0.3).unwrap();
    assert_eq!(dpwm_config(sharp.config()).ball_sharp, 0.3);
    assert_ne!(sharp.fingerprint(), soft.fingerprint());
    // As a file written with the option: the same frames, and not the soft ones.
    let saved = Model::from_bytes(&sharp.to_bytes().unwrap(), &device()).unwrap();
    let p = sharp.predict(&obs, &[&a]).unwrap();
    assert_eq!(p, saved.predict(&obs, &[&a]).unwrap());
    assert_ne!(p, soft.predict(&obs, &[&a]).unwrap());
    // Back to 0: as trained.
    sharp.set_ball_sharp(0.0).unwrap();
    assert_eq!(
        sharp.predict(&obs, &[&a]).unwrap(),
        soft.predict(&obs, &[&a]).unwrap()
    );
    for bad in [1.0, -0.2, f32::NAN] {
        let err = sharp.set_ball_sharp(bad).unwrap_err().to_string();
        assert!(err.contains("ball_sharp"), "{err}");
    }
    assert_eq!(dpwm_config(sharp.config()).ball_sharp, 0.0);
    let mut headless = Model::new(pong(false), "pong", 3, &device()).unwrap();
    let err = headless.set_ball_sharp(0.3).unwrap_err().to_string();
    assert!(
        err.contains("ball_sharp") && err.contains("ball = true"),
        "{err}"
    );
}
