//! DPWM, the composition of Eq. (`eq:pipeline`): `ô_{t+K} = D(g(E(o_t), φ(a_{t:t+K−1})))`.
//!
//! Beyond the paper (off by default): with `residual`, a state model predicts the change,
//! `x̂_{t+K} = x_t + g(E(x_t), φ(a))`; its encoding then carries `x_t` beside `E(x_t)`. With
//! `residual_gate` too, `g` gives `[Δ, γ]` and `x̂_{t+K} = σ(3 + γ) ⊙ x_t + Δ`. With `skip`, a
//! pixel model's encoding carries the skip path's `u` beside `E(o_t)` and `D` reads it
//! (`crate::skip`). With `ball`, a head on `ŝ_{t+K}` draws Pong's ball where it guesses it
//! (`crate::ball`); with `ball_track` too, the encoding carries the ball's course `b` seen in
//! the input frames and the head reads it (`crate::track`).

use burn::module::Module;
use burn::tensor::{Device, Tensor};

use crate::action::ActionEncoder;
use crate::ball::Ball;
use crate::config::{DpwmConfig, ObsSpace};
use crate::dynamics::Dynamics;
use crate::fused;
use crate::input::{ActionBatch, repeat_rows};
use crate::obs::{Decoder, ObsEncoder};
use crate::skip::Skip;
use crate::track;
use crate::world_model::{Target, WorldModel, every_sample, per_prefix_horizons, per_prefix_loss};

/// Queries per forward pass in [`WorldModel::prefixes`], bounding the `[B, H, T, T]` scores and
/// the decoded frames.
const PREFIX_CHUNK: usize = 32;

#[derive(Module, Debug)]
pub struct Dpwm {
    pub obs_encoder: ObsEncoder,
    pub action_encoder: ActionEncoder,
    pub dynamics: Dynamics,
    /// `D`: present for pixels; for states the dynamics head already outputs the state.
    pub decoder: Option<Decoder>,
    /// The path from `E`'s block `skip_block` to `D` (pixels, `model.skip`).
    pub skip: Option<Skip>,
    skip_block: usize,
    /// The ball head on `ŝ_{t+K}` (pixels, `model.ball`).
    pub ball: Option<Ball>,
    /// The encoding ends in the ball's course `b` and the head reads it (`model.ball_track`).
    ball_track: bool,
    /// How the course's line runs (`model.ball_bounce`, `model.ball_serve`).
    #[module(skip)]
    line: track::Line,
    /// Predictions draw the ball whole where its presence is at least this (0: as trained,
    /// `model.ball_sharp`).
    ball_sharp: f32,
    /// The observation layout (`C, H, W`; a state is `dim, 1, 1`), so `forward` needs no config.
    obs_channels: usize,
    obs_height: usize,
    obs_width: usize,
    /// `x̂_{t+K} = x_t + g(…)` (states only).
    residual: bool,
    /// `x̂_{t+K} = σ(3 + γ) ⊙ x_t + Δ`, `[Δ, γ] = g(…)`.
    residual_gate: bool,
}

/// `[rows, 1]`: 1 where the last input frame of `s`'s rows (one, or one per row) shows no ball,
/// the course's `π_t = 0` at the end of the encoding (`crate::track`).
fn unseen_ball(s: &Tensor<2>, rows: usize) -> Tensor<2> {
    let width = s.dims()[1] - track::OBSERVED;
    let seen = s.clone().narrow(1, width, 1);
    let seen = match seen.dims()[0] {
        1 if rows > 1 => seen.repeat_dim(0, rows),
        _ => seen,
    };
    seen.neg() + 1.0
}

/// How `c`'s course runs its line (`model.ball_bounce`, `model.ball_serve`).
fn line_of(c: &DpwmConfig) -> track::Line {
    track::Line {
        bounce: c.ball_bounce,
        serve: c.ball_serve,
    }
}

impl Dpwm {
    /// Builds the modules with burn's initializers; use [`crate::init::reinit`] (as
    /// [`crate::Model::new`] does) for seeded weights.
    pub fn new(c: &DpwmConfig, device: &Device) -> Self {
        let (d_out, [obs_channels, obs_height, obs_width]) = match c.obs {
            ObsSpace::State { dim } if c.residual_gate => (2 * dim, [dim, 1, 1]),
            ObsSpace::State { dim } => (dim, [dim, 1, 1]),
            ObsSpace::Pixels {
                channels,
                height,
                width,
            } => (c.latent, [channels, height, width]),
        };
        Self {
            obs_encoder: ObsEncoder::new(c, device),
            action_encoder: ActionEncoder::new(&c.action_encoder, c.actions, device),
            dynamics: Dynamics::new(
                &c.dynamics,
                c.latent + c.action_encoder.z_width(),
                d_out,
                device,
            ),
            decoder: Decoder::new(c, device),
            skip: (c.skip > 0).then(|| Skip::new(c, device)),
            skip_block: c.skip,
            ball: c.ball.then(|| Ball::new(c.latent, c.ball_track, device)),
            ball_track: c.ball_track,
            line: line_of(c),
            ball_sharp: c.ball_sharp,
            obs_channels,
            obs_height,
            obs_width,
            residual: c.residual,
            residual_gate: c.residual_gate,
        }
    }

    /// This model with a closed skip path from `E`'s `block`-th block ([`Skip::closed`]): it
    /// predicts as before until trained further (a warm start for `model.skip`).
    pub fn with_skip(mut self, c: &DpwmConfig, seed: u64) -> Self {
        let device = self.obs_encoder.proj.as_ref().map(|p| p.weight.device());
        let device = device.expect("a skip path is for pixel models");
        let path = Skip::new(c, &device);
        self.skip = Some(crate::init::reinit(path, seed).closed());
        self.skip_block = c.skip;
        self
    }

    /// This model with a closed ball head ([`Ball::closed`], drawn from `seed`): it predicts as
    /// before (within 1e-4) until trained further (a warm start for `model.ball`).
    pub fn with_ball(mut self, c: &DpwmConfig, seed: u64) -> Self {
        let device = self.dynamics.devices()[0].clone();
        let head = Ball::new(c.latent, c.ball_track, &device);
        self.ball = Some(crate::init::reinit(head, seed).closed());
        self.ball_track = c.ball_track;
        self.line = line_of(c);
        self
    }

    /// This model with its ball head reading the line run as `line` says (`model.ball_bounce`,
    /// `model.ball_serve`), its weights as they were (a warm start).
    pub fn with_line(mut self, line: track::Line) -> Self {
        self.line = line;
        self
    }

    /// Draws its predictions' ball whole from presence `sharp` on (0: as trained;
    /// `model.ball_sharp`), its weights as they were.
    pub fn set_sharp(&mut self, sharp: f32) {
        self.ball_sharp = sharp;
    }

    fn obs_space(&self) -> ObsSpace {
        match self.decoder {
            Some(_) => ObsSpace::Pixels {
                channels: self.obs_channels,
                height: self.obs_height,
                width: self.obs_width,
            },
            None => ObsSpace::State {
                dim: self.obs_channels,
            },
        }
    }
}

impl WorldModel for Dpwm {
    /// One forward pass for every sample at its own `K` (the endpoint objective, Eq. `eq:k_step_loss`).
    fn forward(&self, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<2> {
        self.rollout_encoded(self.encode(obs), actions)
    }

    /// DPWM is not recursive: the long-horizon prediction is the direct one.
    fn rollout(&self, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<2> {
        self.forward(obs, actions)
    }

    /// `s_t = E(o_t)`; with `residual`, `[E(x_t), x_t]`; with `skip`, `[E(o_t), u]`; with
    /// `ball_track`, `b` after them.
    fn encode(&self, obs: Tensor<2>) -> Tensor<2> {
        let space = self.obs_space();
        let (s, kept) = self
            .obs_encoder
            .forward_keeping(obs.clone(), &space, self.skip_block);
        let s = match (&self.skip, kept) {
            (Some(path), Some(e)) => Tensor::cat(vec![s, path.features(e)], 1),
            _ if self.residual => Tensor::cat(vec![s, obs.clone()], 1),
            _ => s,
        };
        match self.ball_track {
            true => Tensor::cat(
                vec![s, track::observed(&obs, self.obs_height, self.obs_width)],
                1,
            ),
            false => s,
        }
    }

    /// `D(g(s_t, φ(a_{t:t+K−1})))`; with `residual`, `x_t + g(s_t, φ(a_{t:t+K−1}))` (or its gated
    /// form, module docs).
    fn rollout_encoded(&self, s: Tensor<2>, actions: &ActionBatch) -> Tensor<2> {
        self.predict_from(s, self.action_encoder.forward(actions), &actions.lengths)
    }

    /// Every prefix `a_{0:t}` is an independent query from the same `o_0` (the paper's Pong
    /// figure); `E(o_0)` is computed once, and with a causal φ so are the tokens.
    fn prefixes(&self, obs: Tensor<2>, actions: &ActionBatch) -> Tensor<2> {
        let t = actions.lengths[0];
        let s = self.encode(obs);
        let z = self.causal().then(|| {
            let actions = actions.slice_steps(0..t);
            self.action_encoder
                .prefix_codes(&actions, &(1..=t).collect::<Vec<_>>())
        });
        let mut out = Vec::new();
        for start in (1..=t).step_by(PREFIX_CHUNK) {
            let end = (start + PREFIX_CHUNK - 1).min(t);
            let n = end - start + 1;
            let s = s.clone().repeat_dim(0, n);
            out.push(match &z {
                Some(z) => {
                    let ks: Vec<usize> = (start..=end).collect();
                    self.predict_from(s, z.clone().narrow(0, start - 1, n), &ks)
                }
                None => {
                    let chunk = actions.slice_steps(0..end).repeat((start..=end).collect());
                    self.rollout_encoded(s, &chunk)
                }
            });
        }
        Tensor::cat(out, 0)
    }

    /// With a causal φ, one pass of `E` and of φ per sample for all its horizons.
    fn predict_horizons(
        &self,
        obs: Tensor<2>,
        actions: &ActionBatch,
        horizons: &[usize],
    ) -> Tensor<2> {
        if !self.causal() {
            return per_prefix_horizons(self, obs, actions, horizons);
        }
        let all = every_sample(actions.batch_size(), horizons);
        self.predict_from(
            self.encode(obs),
            self.action_encoder.prefix_codes(actions, &all),
            &all,
        )
    }

    /// With a causal φ, one pass of `E` and of φ per sample for all its horizons.
    fn horizons_loss(
        &self,
        obs: Tensor<2>,
        actions: &ActionBatch,
        horizons: &[usize],
        target: Target,
    ) -> Tensor<1> {
        if !self.causal() {
            return per_prefix_loss(self, obs, actions, horizons, target);
        }
        let p = horizons.len() / obs.dims()[0];
        let s = repeat_rows(self.encode(obs), p);
        let z = self.action_encoder.prefix_codes(actions, horizons);
        self.scored(s, z, horizons, target)
    }

    fn endpoint_loss(&self, obs: Tensor<2>, actions: &ActionBatch, target: Target) -> Tensor<1> {
        let z = self.action_encoder.forward(actions);
        self.scored(self.encode(obs), z, &actions.lengths, target)
    }
}

impl Dpwm {
    pub(crate) fn causal(&self) -> bool {
        self.action_encoder.reach.1 == 0
    }

    /// The prediction from `s = encode(o_t)` and `z_a` (row `i` at horizon `ks[i]`): `D(g(s,
    /// z_a))`, or the residual forms; with the skip path `s` is `[E(o_t), u]` and `D` reads `u`.
    pub(crate) fn predict_from(&self, s: Tensor<2>, z: Tensor<2>, ks: &[usize]) -> Tensor<2> {
        self.predict_guessing(s, z, ks, true).0
    }

    /// The loss of the prediction from `s` and `z` against `target`: the squared error, plus the
    /// ball head's against the true ball where the target carries its labels.
    fn scored(&self, s: Tensor<2>, z: Tensor<2>, ks: &[usize], mut target: Target) -> Tensor<1> {
        let labels = target.ball.take();
        let unseen = (self.line.serve).then(|| unseen_ball(&s, z.dims()[0]));
        let (pred, guess) = self.predict_guessing(s, z, ks, false);
        let loss = target.loss(pred);
        match (labels, guess) {
            (Some(labels), Some(guess)) => {
                loss + labels.loss(guess, self.obs_height, self.obs_width, unseen)
            }
            _ => loss,
        }
    }

    /// [`Dpwm::predict_from`] and, with a ball head, its guess `[π, υ, ξ]` (`crate::ball`). `s`
    /// has a row for each of `z`'s, or one row for all of them (`g` takes it as it is). A
    /// `prediction` (not a loss) draws the ball whole with `ball_sharp`.
    fn predict_guessing(
        &self,
        s: Tensor<2>,
        z: Tensor<2>,
        ks: &[usize],
        prediction: bool,
    ) -> (Tensor<2>, Option<Tensor<2>>) {
        if self.residual {
            let (width, dim) = (s.dims()[1], self.obs_channels);
            let x = s.clone().narrow(1, width - dim, dim);
            let out = self.dynamics.forward(s.narrow(1, 0, width - dim), z);
            let pred = match self.residual_gate {
                false => x + out,
                true => {
                    let gate = fused::sigmoid(out.clone().narrow(1, dim, dim) + 3.0);
                    x * gate + out.narrow(1, 0, dim)
                }
            };
            return (pred, None);
        }
        let Some(decoder) = &self.decoder else {
            return (self.dynamics.forward(s, z), None);
        };
        let s = match (s.dims()[0], z.dims()[0]) {
            (1, rows) if rows > 1 => s.repeat_dim(0, rows),
            _ => s,
        };
        let (s, course) = match self.ball_track {
            true => {
                let width = s.dims()[1] - track::OBSERVED;
                let b = s.clone().narrow(1, width, track::OBSERVED);
                let (h, w) = (self.obs_height, self.obs_width);
                let c = track::course(b, ks, h, w, self.line);
                (s.narrow(1, 0, width), Some(c))
            }
            false => (s, None),
        };
        let space = self.obs_space();
        let (s_next, frame) = match &self.skip {
            Some(path) => {
                let l = self.skip_block;
                let u_width = path.channels() * (self.obs_height >> l) * (self.obs_width >> l);
                let latent = s.dims()[1] - u_width;
                let u = s.clone().narrow(1, latent, u_width);
                let s_next = self.dynamics.forward(s.narrow(1, 0, latent), z);
                let frame = decoder.forward(s_next.clone(), &space, Some((path, l, u)));
                (s_next, frame)
            }
            None => {
                let s_next = self.dynamics.forward(s, z);
                (s_next.clone(), decoder.forward(s_next, &space, None))
            }
        };
        match &self.ball {
            Some(ball) => {
                let guess = ball.guess(s_next, course);
                let sharp = (prediction && self.ball_sharp > 0.0).then_some(self.ball_sharp);
                let (h, w) = (self.obs_height, self.obs_width);
                let frame = ball.draw(frame, guess.clone(), h, w, sharp);
                (frame, Some(guess))
            }
            None => (frame, None),
        }
    }
}
