//! Beyond the paper (`model.ball = true`, off by default): a head that reads where Pong's ball is
//! at `t + K` from the predicted latent `ŝ_{t+K}` and draws it there, so that the ball is carried
//! through the latent as a position rather than as 8 of a frame's 25 600 pixels, and drawn
//! wherever it went rather than only within the skip path's reach.
//!
//! `[π, υ, ξ] = W₂ SiLU(W₁ ŝ + b₁) + b₂` (with `model.ball_track`, `W₁ [ŝ, c] + b₁` plus the
//! straight line's logits, `c` the ball's course: `crate::track`); presence `p = σ(π)`, centre `y = H σ(υ)`, `x = W σ(ξ)`
//! (pixel indices). The drawn frame: `ô ← ô + m ⊙ (c − ô)` with `c` the ball's colour and
//! `m(r, q) = p · b₂(r − y) · b₁(q − x)`, `b_h(d) = σ(κ (h + d)) σ(κ (h − d))`: a soft 4 × 2-pixel
//! box (the ball's size), `κ = 4`. Trained by the frame's squared error and, with
//! `train.ball_weight = λ`, by `λ [BCE(π, present) + present · (|y − y*| + |x − x*|) / 8]` against
//! the ball the true frame shows ([`Labels`], located by `crate::objects`). [`Ball::closed`] starts with `p = σ(−10)`:
//! added to a model, it changes its frames by less than 1e-4 (a warm start).

use burn::module::{Module, Param};
use burn::nn::{Linear, LinearConfig};
use burn::tensor::{Device, Tensor, TensorData};

use crate::fused;
use crate::objects::BALL;
use crate::track::{Course, FEATURES, SERVE, ball_in};

// `draw` takes the ball's colour as one value for R, G and B.
const _: () = assert!(BALL[0] == BALL[1] && BALL[1] == BALL[2]);

/// The soft box's sharpness `κ` and half-sizes (rows, columns) of the 4 × 2-pixel ball.
const KAPPA: f32 = 4.0;
const HALF: (f32, f32) = (2.0, 1.0);
/// The position error's unit in the auxiliary loss (pixels): one cell of the skip path.
const CELL: f32 = 8.0;

#[derive(Module, Debug)]
pub struct Ball {
    /// `W₁ ŝ + b₁`, latent → latent.
    pub hidden: Linear,
    /// `[π, υ, ξ] = W₂ h + b₂`, latent → 3.
    pub out: Linear,
}

impl Ball {
    /// The head on `ŝ_{t+K}`, and with `track` on the ball's course beside it (`crate::track`).
    pub fn new(latent: usize, track: bool, device: &Device) -> Self {
        let input = latent + if track { FEATURES } else { 0 };
        Self {
            hidden: LinearConfig::new(input, latent).init(device),
            out: LinearConfig::new(latent, 3).init(device),
        }
    }

    /// This head drawing (almost) nothing: `W₂ = 0`, `b₂ = [−10, 0, 0]`.
    pub fn closed(mut self) -> Self {
        let w = self.out.weight.val();
        let device = w.device();
        self.out.weight = Param::from_tensor(w.zeros_like().detach());
        let b = Tensor::from_data(TensorData::new(vec![-10f32, 0.0, 0.0], [3]), &device);
        self.out.bias = Some(Param::from_tensor(b.detach()));
        self
    }

    /// `[N, latent]` (and the course) → `[N, 3]`: the logits `[π, υ, ξ]`, with the course the
    /// straight line's logits plus the head's.
    pub fn guess(&self, s_next: Tensor<2>, course: Option<Course>) -> Tensor<2> {
        let (input, line) = match course {
            Some(c) => (Tensor::cat(vec![s_next, c.features], 1), Some(c.line)),
            None => (s_next, None),
        };
        let h = fused::silu(fused::linear(&self.hidden, input));
        let guess = fused::linear(&self.out, h);
        match line {
            Some(line) => guess + line,
            None => guess,
        }
    }

    /// `frame: [N, 3·H·W]` (CHW, `[0, 1]`) with the guessed ball drawn in (every product between
    /// tensors of one shape, the box as the outer product of its rows and columns); with
    /// `sharp = Some(θ)` drawn whole (`p = 1`) where `p ≥ θ` and not at all below
    /// (`model.ball_sharp`).
    pub fn draw(
        &self,
        frame: Tensor<2>,
        guess: Tensor<2>,
        height: usize,
        width: usize,
        sharp: Option<f32>,
    ) -> Tensor<2> {
        let n = frame.dims()[0];
        let device = frame.device();
        let g = fused::sigmoid(guess);
        let p = g.clone().narrow(1, 0, 1);
        let p = match sharp {
            Some(at) => p.greater_equal_elem(at).float(),
            None => p,
        };
        let y = g.clone().narrow(1, 1, 1) * height as f32;
        let x = g.narrow(1, 2, 1) * width as f32;
        let soft_box = |at: Tensor<2>, len: usize, half: f32| {
            let v: Vec<f32> = (0..len).map(|i| i as f32).collect();
            let index = Tensor::<2>::from_data(TensorData::new(v, [1, len]), &device);
            let d = index.repeat_dim(0, n) - at.repeat_dim(1, len);
            fused::sigmoid((d.clone() + half) * KAPPA) * fused::sigmoid((d.neg() + half) * KAPPA)
        };
        let rows = soft_box(y, height, HALF.0) * p.repeat_dim(1, height);
        let cols = soft_box(x, width, HALF.1);
        let m = rows
            .reshape([n, height, 1])
            .matmul(cols.reshape([n, 1, width]));
        let m = m.reshape([n, 1, height, width]).repeat_dim(1, 3);
        let o = frame.reshape([n, 3, height, width]);
        // The ball's colour is the same in R, G and B.
        let c = BALL[0] as f32 / 255.0;
        (o.clone() + m * (o.neg() + c)).flatten(1, 3)
    }
}

/// Where the ball is in true frames, the auxiliary loss's labels: per row, present (1 / 0) and
/// its centre in pixels, with the loss's weight `λ`; with `mirror`, a serve's distance is to the
/// nearest mirror image (`train.ball_mirror`).
#[derive(Clone, Debug)]
pub struct Labels {
    pub present: Tensor<2>,
    pub centre: Tensor<2>,
    pub weight: f64,
    pub mirror: bool,
}

impl Labels {
    /// The ball of each row of `frames: [N, 3·H·W]` (CHW, `[0, 1]`), located as
    /// `crate::objects` locates it.
    pub fn of_frames(frames: &Tensor<2>, height: usize, width: usize, weight: f64) -> Self {
        let [n, d] = frames.dims();
        let plane = height * width;
        assert_eq!(
            d,
            3 * plane,
            "labels need 3-channel {height}×{width} frames"
        );
        let values: Vec<f32> = frames
            .clone()
            .into_data()
            .try_into_vec()
            .expect("f32 frames");
        let (mut present, mut centre) = (Vec::with_capacity(n), Vec::with_capacity(2 * n));
        for row in values.chunks_exact(d) {
            let ball = ball_in(row, height, width);
            present.push(ball.is_some() as u8 as f32);
            let (r, c) = ball.unwrap_or((0.0, 0.0));
            centre.extend([r, c]);
        }
        let device = frames.device();
        Self {
            present: Tensor::from_data(TensorData::new(present, [n, 1]), &device),
            centre: Tensor::from_data(TensorData::new(centre, [n, 2]), &device),
            weight,
            mirror: false,
        }
    }

    /// `λ Σ_rows [BCE(π, present) + present · (|y − y*| + |x − x*|) / 8]` for `guess: [N, 3]`
    /// of frames `height × width`, `[1]`; with `mirror` and `unseen: [N, 1]` (1 where the last
    /// input frame shows no ball), those rows' distances along each axis are to the nearer of
    /// `y*` and `2 c_y − y*` (and `x*`, `2 c_x − x*`), `c` the serve's place.
    pub fn loss(
        self,
        guess: Tensor<2>,
        height: usize,
        width: usize,
        unseen: Option<Tensor<2>>,
    ) -> Tensor<1> {
        let logit = guess.clone().narrow(1, 0, 1);
        // BCE with logits, stable: max(π, 0) − π·t + log(1 + e^{−|π|}).
        let bce = logit.clone().clamp_min(0.0) - logit.clone() * self.present.clone()
            + logit.abs().neg().exp().log1p();
        let guess_device = guess.device();
        let scale = Tensor::<2>::from_data(
            TensorData::new(vec![height as f32, width as f32], [1, 2]),
            &guess_device,
        );
        let at = fused::sigmoid(guess.narrow(1, 1, 2)) * scale.clone();
        let off = (at.clone() - self.centre.clone()).abs();
        let off = match unseen.filter(|_| self.mirror) {
            Some(unseen) => {
                let serve = SERVE.map(|v| v / 160.0).to_vec();
                let c = scale * Tensor::from_data(TensorData::new(serve, [1, 2]), &guess_device);
                let image = (self.centre.neg() + c * 2.0 - at).abs();
                let nearer = off.clone().min_pair(image);
                off.clone() + (nearer - off) * unseen.repeat_dim(1, 2)
            }
            None => off,
        };
        let off = off.sum_dim(1) * self.present / CELL;
        (bce + off).sum() * self.weight
    }
}
