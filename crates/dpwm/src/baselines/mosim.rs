//! MoSim, the Neural Motion Simulator (Hao et al., CVPR'25): the paper's third baseline (Tab. 1),
//! a neural ODE with a rigid-body prior on the physical state `x = (q, v)` = `(qpos, qvel)`:
//!
//! `q̇ = v`, `v̇ = M(q) · (B(q, v) + A(a)) + C(q, v, a)`,
//!
//! with `M` a network giving a `nv × nv` matrix from `q` (as `I + net(q)`), `B`, `A` and `C`
//! residual MLPs of their arguments. Choices of ours, where the paper is silent:
//! - The networks see normalized inputs (`state_mean`/`state_std`, the dataset normalizer the
//!   trainer fills in), and the bracket is in normalized velocity per control step:
//!   `v̇ = (σ_v / Δt) ⊙ (M (B + A) + C)`, so every output is O(1) whatever the task's units.
//! - One control step `Δt` (cheetah 0.01 s, hopper 0.02 s, walker and humanoid 0.025 s) is
//!   `substeps` fixed RK4 steps (default 2).
//! - With a free root joint (humanoid, `nq = nv + 1`), `qpos[0..3]` follows `qvel[0..3]` and the
//!   unit quaternion `qpos[3..7]` (w, x, y, z) follows `q̇ = ½ q ⊗ (0, ω)` with the body angular
//!   velocity `ω = qvel[3..6]` (MuJoCo's convention); it is renormalized after every RK4 step.
//!
//! Trained on short-horizon prediction (`K_max = 1` or a few steps) on normalized states and
//! rolled out autoregressively. Nothing is clipped: a rollout that blows up stays non-finite, and
//! the evaluation reports it (the paper's N/A).

use burn::module::Module;
use burn::nn::{Linear, LinearConfig};
use burn::tensor::{Device, Tensor, TensorData};

use super::step::{ActionInput, Stepwise};
use crate::blocks::ResBlock;
use crate::config::{MoSimConfig, ResMlpConfig};
use crate::fused;

#[derive(Module, Debug)]
pub struct ResMlp {
    pub input: Linear,
    pub blocks: Vec<ResBlock>,
    pub out: Linear,
}

impl ResMlp {
    fn new(c: &ResMlpConfig, d_in: usize, d_out: usize, device: &Device) -> Self {
        Self {
            input: LinearConfig::new(d_in, c.width).init(device),
            blocks: (0..c.blocks)
                .map(|_| ResBlock::new(c.width, 0.0, device))
                .collect(),
            out: LinearConfig::new(c.width, d_out).init(device),
        }
    }

    fn forward(&self, x: Tensor<2>) -> Tensor<2> {
        let mut h = fused::linear(&self.input, x);
        for block in &self.blocks {
            h = block.forward(h);
        }
        fused::linear(&self.out, h)
    }
}

#[derive(Module, Debug)]
pub struct MoSim {
    pub m_net: ResMlp,
    pub b_net: ResMlp,
    pub a_net: ResMlp,
    pub c_net: ResMlp,
    /// `[1, S]` constants (not trained, not saved: they come from the config).
    mean: Tensor<2>,
    std: Tensor<2>,
    nq: usize,
    nv: usize,
    dt: f64,
    substeps: usize,
    free_joint: bool,
    input: ActionInput,
}

impl MoSim {
    pub fn new(c: &MoSimConfig, device: &Device) -> Self {
        let s = c.nq + c.nv;
        let input = ActionInput::new(c.actions);
        let action_dim = input.width;
        let row = |v: &[f32], fill: f32| {
            let v = if v.is_empty() {
                vec![fill; s]
            } else {
                v.to_vec()
            };
            Tensor::<2>::from_data(TensorData::new(v, [1, s]), device)
        };
        Self {
            m_net: ResMlp::new(&c.m_net, c.nq, c.nv * c.nv, device),
            b_net: ResMlp::new(&c.b_net, s, c.nv, device),
            a_net: ResMlp::new(&c.a_net, action_dim, c.nv, device),
            c_net: ResMlp::new(&c.c_net, s + action_dim, c.nv, device),
            mean: row(&c.state_mean, 0.0),
            std: row(&c.state_std, 1.0),
            nq: c.nq,
            nv: c.nv,
            dt: c.dt,
            substeps: c.substeps,
            free_joint: c.free_joint,
            input,
        }
    }

    /// `ẋ = f(x, a)` in physical units: `[B, S]`, `[B, A]` → `[B, S]`.
    pub fn field(&self, x: Tensor<2>, a: Tensor<2>) -> Tensor<2> {
        let [b, _] = x.dims();
        let (nq, nv) = (self.nq, self.nv);
        let z = (x.clone() - self.mean.clone()) / self.std.clone();
        let (q, v) = (x.clone().narrow(1, 0, nq), x.narrow(1, nq, nv));
        let q_dot = match self.free_joint {
            false => v.clone(),
            true => Tensor::cat(
                vec![
                    v.clone().narrow(1, 0, 3),
                    quaternion_rate(q.narrow(1, 3, 4), v.clone().narrow(1, 3, 3)),
                    v.clone().narrow(1, 6, nv - 6),
                ],
                1,
            ),
        };
        let zq = z.clone().narrow(1, 0, nq);
        let eye = Tensor::<2>::from_data(
            TensorData::new(
                (0..nv * nv)
                    .map(|i| f32::from(i / nv == i % nv))
                    .collect::<Vec<_>>(),
                [1, nv * nv],
            ),
            &z.device(),
        );
        let m = (self.m_net.forward(zq) + eye).reshape([b, nv, nv]);
        let force = self.b_net.forward(z.clone()) + self.a_net.forward(a.clone());
        let accel = fused::matmul(m, force.unsqueeze_dim::<3>(2)).squeeze_dim::<2>(2)
            + self.c_net.forward(Tensor::cat(vec![z, a], 1));
        let scale = self.std.clone().narrow(1, nq, nv) / self.dt;
        Tensor::cat(vec![q_dot, accel * scale], 1)
    }
}

/// One classical Runge–Kutta step of `ẋ = f(x)` with step `h`.
pub fn rk4(x: Tensor<2>, h: f64, f: impl Fn(Tensor<2>) -> Tensor<2>) -> Tensor<2> {
    let k1 = f(x.clone());
    let k2 = f(x.clone() + k1.clone() * (h / 2.0));
    let k3 = f(x.clone() + k2.clone() * (h / 2.0));
    let k4 = f(x.clone() + k3.clone() * h);
    x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}

/// `q̇ = ½ q ⊗ (0, ω)` for unit quaternions `q: [B, 4]` (w, x, y, z) and body rates `ω: [B, 3]`.
pub fn quaternion_rate(q: Tensor<2>, omega: Tensor<2>) -> Tensor<2> {
    let c = |t: &Tensor<2>, i| t.clone().narrow(1, i, 1);
    let (w, x, y, z) = (c(&q, 0), c(&q, 1), c(&q, 2), c(&q, 3));
    let (p, r, s) = (c(&omega, 0), c(&omega, 1), c(&omega, 2));
    let parts = vec![
        (x.clone() * p.clone() + y.clone() * r.clone() + z.clone() * s.clone()).neg(),
        w.clone() * p.clone() + y.clone() * s.clone() - z.clone() * r.clone(),
        w.clone() * r.clone() - x.clone() * s.clone() + z * p.clone(),
        w * s + x * r - y * p,
    ];
    Tensor::cat(parts, 1) * 0.5
}

/// Rescales `qpos[3..7]` of `[B, S]` states to unit norm (a zero quaternion, which is no
/// orientation, stays zero rather than turning into NaN).
pub fn renormalize_quaternion(x: Tensor<2>) -> Tensor<2> {
    let [_, s] = x.dims();
    let quat = x.clone().narrow(1, 3, 4);
    // The four squares added in order, as plain ops: the same bits on every target.
    let c = |i| quat.clone().narrow(1, i, 1);
    let norm = (c(0) * c(0) + c(1) * c(1) + c(2) * c(2) + c(3) * c(3))
        .sqrt()
        .clamp_min(1e-12);
    Tensor::cat(
        vec![
            x.clone().narrow(1, 0, 3),
            quat / norm,
            x.narrow(1, 7, s - 7),
        ],
        1,
    )
}

/// MoSim steps in physical units: the loop's state is `x = o · σ + μ`.
impl Stepwise for MoSim {
    fn action_input(&self) -> &ActionInput {
        &self.input
    }

    /// One control step `Δt`: `substeps` RK4 steps of [`MoSim::field`], action held (physical units).
    fn step(&self, x: Tensor<2>, a: Tensor<2>) -> Tensor<2> {
        let h = self.dt / self.substeps as f64;
        let mut x = x;
        for _ in 0..self.substeps {
            x = rk4(x, h, |x| self.field(x, a.clone()));
            if self.free_joint {
                x = renormalize_quaternion(x);
            }
        }
        x
    }

    fn lift(&self, obs: Tensor<2>) -> Tensor<2> {
        obs * self.std.clone() + self.mean.clone()
    }

    fn lower(&self, x: Tensor<2>) -> Tensor<2> {
        (x - self.mean.clone()) / self.std.clone()
    }
}
