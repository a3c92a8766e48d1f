//! Beyond the paper (`model.ball_track`, with `ball` and two or more frames): the ball's course
//! as the input frames show it, read by the ball head (`crate::ball`) beside `ŝ_{t+K}`, so that
//! it need not learn to find a 4 × 2-pixel object through `E` before it can follow one.
//!
//! Observed in the last two input frames `o_{t−1}, o_t` (located as `crate::objects` locates it):
//! `b = [π_t, π_{t−1}, y_t / H, x_t / W, v_y / 8, v_x / 8]`, presence 1 / 0, the centre `p_t` and
//! the velocity `v = p_t − p_{t−1}` in pixels (zero where either frame lacks the ball). At horizon
//! `K` the head reads `[b, ℓ_y / H, ℓ_x / W, ln K / 8]`, with `ℓ = p_t + K v` the straight line,
//! its row reflected into the frame at the top and bottom rows (`0, H − 1`: the walls) and its
//! column clamped to `[−W, 2W]`: where the ball would be without paddles. The head learns the
//! rest (bounces off paddles, serves) from `ŝ_{t+K}`, which carries the paddles: its position
//! logits are offsets from the straight line's (`Course::line`). With `model.ball_bounce` the
//! line's column is reflected at the paddles' faces ([`FACES`]) instead, as if each paddle
//! returned the ball: the head then learns the misses. With `model.ball_serve` the line of a
//! frame without the ball starts at the court's centre ([`SERVE`]), where Pong serves it, rather
//! than at the corner `p_t = 0`: the head then learns when the serve comes and where it goes.

use burn::tensor::{Device, Tensor, TensorData};

use crate::input::chw_to_rgba;
use crate::objects::locate_ball;

/// The width of `b`, what [`observed`] appends to the encoding.
pub const OBSERVED: usize = 6;
/// The width of what the head reads beside `ŝ_{t+K}`: `b` and the three values at `K`.
pub const FEATURES: usize = OBSERVED + 3;
/// The velocity's unit (pixels per step).
const SPEED: f32 = 8.0;
/// Where the ball's centre turns at the paddles' faces in a 160-wide Pong frame (columns; the
/// opponent's paddle on the left, the agent's on the right), scaled to the frame's width.
pub const FACES: [f32; 2] = [20.5, 139.5];
/// Where Pong serves the ball in a 160 × 160 frame (row, column): the median of its centre at the
/// serves of `data/pong` (178; rows 77.5–85.5, columns 75.5–83.5: `scripts/pong-serves.py`).
pub const SERVE: [f32; 2] = [80.0, 78.5];

/// How the straight line runs beyond the walls: reflected at the paddles' faces too
/// (`model.ball_bounce`), and from the serve's place where the last frame shows no ball
/// (`model.ball_serve`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Line {
    pub bounce: bool,
    pub serve: bool,
}

/// The ball's centre in one `3·H·W` frame (CHW, `[0, 1]`), as [`locate_ball`] finds it in the
/// frame's RGB bytes.
pub fn ball_in(chw: &[f32], height: usize, width: usize) -> Option<(f32, f32)> {
    let rgba = chw_to_rgba(chw, 3, height, width).expect("one whole frame");
    let rgb: Vec<u8> = rgba
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    locate_ball(&rgb, width)
}

/// `b` of each row of `obs: [N, frames·3·H·W]` (frames `C×H×W` in `[0, 1]`, oldest first).
pub fn observed(obs: &Tensor<2>, height: usize, width: usize) -> Tensor<2> {
    let [n, d] = obs.dims();
    let frame = 3 * height * width;
    assert!(d >= 2 * frame, "the ball's course needs two frames");
    let values: Vec<f32> = obs.clone().into_data().try_into_vec().expect("f32 frames");
    let mut b = Vec::with_capacity(n * OBSERVED);
    for row in values.chunks_exact(d) {
        let now = ball_in(&row[d - frame..], height, width);
        let before = ball_in(&row[d - 2 * frame..d - frame], height, width);
        let (y, x) = now.unwrap_or((0.0, 0.0));
        let (vy, vx) = match (now, before) {
            (Some(p), Some(q)) => (p.0 - q.0, p.1 - q.1),
            _ => (0.0, 0.0),
        };
        let flag = |p: Option<(f32, f32)>| p.is_some() as u8 as f32;
        b.extend([
            flag(now),
            flag(before),
            y / height as f32,
            x / width as f32,
            vy / SPEED,
            vx / SPEED,
        ]);
    }
    Tensor::from_data(TensorData::new(b, [n, OBSERVED]), &obs.device())
}

/// What the head reads of the course at horizon `K` and where the straight line puts the ball.
pub struct Course {
    /// `[b, ℓ_y / H, ℓ_x / W, ln K / 8]`, `[N, FEATURES]`: beside `ŝ_{t+K}` in the head's input.
    pub features: Tensor<2>,
    /// `[0, logit(ℓ_y / H), logit(ℓ_x / W)]`, `[N, 3]` (each clamped to `[½/H, 1 − ½/H]`, and `W`):
    /// added to the head's logits, so that it guesses the ball's offset from the straight line.
    pub line: Tensor<2>,
}

/// The [`Course`] of `b: [N, OBSERVED]` with row `i` at horizon `ks[i]`, its straight line run
/// as `line` says ([`Line`]).
pub fn course(b: Tensor<2>, ks: &[usize], height: usize, width: usize, line: Line) -> Course {
    let n = b.dims()[0];
    assert_eq!(ks.len(), n, "one horizon per row");
    let device: Device = b.device();
    let values: Vec<f32> = b.into_data().try_into_vec().expect("f32 course");
    let (h, w) = (height as f32, width as f32);
    let logit = |l: f32, size: f32| {
        let l = l.clamp(0.5 / size, 1.0 - 0.5 / size);
        libm::logf(l / (1.0 - l))
    };
    let (mut features, mut logits) = (Vec::with_capacity(n * FEATURES), Vec::with_capacity(n * 3));
    for (b, &k) in values.chunks_exact(OBSERVED).zip(ks) {
        let k = k as f32;
        let (y, x) = match line.serve && b[0] == 0.0 {
            true => (SERVE[0] * h / 160.0, SERVE[1] * w / 160.0),
            false => (b[2] * h + k * (b[4] * SPEED), b[3] * w + k * (b[5] * SPEED)),
        };
        let x = match line.bounce {
            true => {
                let [left, right] = FACES.map(|f| f * w / 160.0);
                left + fold(x - left, right - left)
            }
            false => x.clamp(-w, 2.0 * w),
        };
        let (ly, lx) = (fold(y, h - 1.0) / h, x / w);
        features.extend_from_slice(b);
        features.extend([ly, lx, libm::logf(k) / 8.0]);
        logits.extend([0.0, logit(ly, h), logit(lx, w)]);
    }
    Course {
        features: Tensor::from_data(TensorData::new(features, [n, FEATURES]), &device),
        line: Tensor::from_data(TensorData::new(logits, [n, 3]), &device),
    }
}

/// `y` reflected into `[0, top]` at both ends, as often as it takes.
fn fold(y: f32, top: f32) -> f32 {
    let u = y.rem_euclid(2.0 * top);
    if u > top { 2.0 * top - u } else { u }
}
