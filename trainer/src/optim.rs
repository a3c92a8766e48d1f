//! Adam with PyTorch's semantics, global-norm gradient clipping and the cosine schedule of
//! Tab. `tab:hparams` (Adam, lr 3e-4, cosine to 1e-10, clipping 1.0).
//!
//! burn's own optimizer clips each tensor separately and uses ε = 1e-5; the paper's setting is
//! PyTorch's `clip_grad_norm_(params, 1.0)` (one norm over all parameters) and `Adam(eps=1e-8)`.
//! The moments are kept by parameter path, so checkpoints store and restore them exactly.

use std::collections::BTreeMap;

use burn::module::{Module, Param};
use burn::tensor::{Device, Gradients, Tensor, TensorData};
use dpwm::param_path::{self, ParamMapper, ParamPath, ParamVisitor};

/// `lr_min + ½ (lr − lr_min)(1 + cos(π · step / total))`; with `warmup > 0` (beyond the
/// paper), first `lr · (step + 1) / warmup`, then the cosine over the remaining steps.
pub fn cosine_lr(step: u64, total: u64, warmup: u64, lr: f64, lr_min: f64) -> f64 {
    if step < warmup {
        return lr * (step + 1) as f64 / warmup as f64;
    }
    let progress = ((step - warmup) as f64 / total.saturating_sub(warmup).max(1) as f64).min(1.0);
    lr_min + 0.5 * (lr - lr_min) * (1.0 + (core::f64::consts::PI * progress).cos())
}

pub struct Adam {
    pub beta1: f64,
    pub beta2: f64,
    pub eps: f64,
    /// Updates taken (the bias corrections' `t`).
    pub t: u64,
    /// First and second moments, flattened, by parameter path.
    pub moments: BTreeMap<String, (Tensor<1>, Tensor<1>)>,
    /// Beyond the paper: the parameters of a module of one of these names (a segment of their
    /// path, e.g. `ball` in `Dpwm.ball.out.bias`) learn at the rate times its factor (the
    /// trainer's `train.ball_lr_scale`; set per run, not saved).
    pub lr_scales: Vec<(String, f64)>,
}

impl Default for Adam {
    fn default() -> Self {
        Self {
            beta1: 0.9,
            beta2: 0.999,
            eps: 1e-8,
            t: 0,
            moments: BTreeMap::new(),
            lr_scales: Vec::new(),
        }
    }
}

/// Gradients by parameter path, flattened: one batch's, or the sum of its shards' (each shard
/// differentiates its own fork of the network, so burn's [`Gradients`] of two shards are keyed by
/// different tensors; the path is what they share).
#[derive(Default)]
pub struct Grads(BTreeMap<String, Tensor<1>>);

struct Collect<'a> {
    grads: &'a Gradients,
    out: &'a mut Grads,
}

impl ParamVisitor for Collect<'_> {
    fn param<const D: usize>(&mut self, at: &ParamPath, param: &Param<Tensor<D>>) {
        if let Some(g) = param.val().grad(self.grads) {
            let n: usize = g.dims().iter().product();
            self.out.0.insert(at.dotted(), g.reshape([n]));
        }
    }
}

impl Grads {
    /// The gradients `grads` holds for `module`'s parameters.
    pub fn of<M: Module>(module: &M, grads: &Gradients) -> Self {
        let mut out = Grads::default();
        param_path::visit(
            module,
            &mut Collect {
                grads,
                out: &mut out,
            },
        );
        out
    }

    /// The global L2 norm (PyTorch's `clip_grad_norm_` measure).
    pub fn norm(&self) -> f64 {
        self.0
            .values()
            .map(|g| g.clone().powi_scalar(2).sum())
            .reduce(|a, b| a + b)
            .map_or(0.0, |t| (t.into_scalar::<f32>() as f64).sqrt())
    }
}

/// Parameter by parameter (a step's shards).
impl std::ops::Add for Grads {
    type Output = Grads;

    fn add(mut self, other: Grads) -> Grads {
        for (key, g) in other.0 {
            let sum = match self.0.remove(&key) {
                Some(mine) => mine + g,
                None => g,
            };
            self.0.insert(key, sum);
        }
        self
    }
}

struct Update<'a> {
    adam: &'a mut Adam,
    grads: &'a Grads,
    lr: f64,
    scale: f64,
}

impl ParamMapper for Update<'_> {
    fn param<const D: usize>(
        &mut self,
        at: &ParamPath,
        param: Param<Tensor<D>>,
    ) -> Param<Tensor<D>> {
        let (id, tensor, mapper) = param.consume();
        let key = at.dotted();
        let Some(grad) = self.grads.0.get(&key) else {
            return Param::from_mapped_value(id, tensor, mapper);
        };
        let dims = tensor.dims();
        let a = &mut *self.adam;
        let moments = a.moments.remove(&key);
        let factor = (a.lr_scales.iter()).find(|(name, _)| key.split('.').any(|s| s == name));
        let hyper = Hyper::new(a, self.lr * factor.map_or(1.0, |f| f.1), self.scale);
        let flat = tensor.inner().reshape([dims.iter().product::<usize>()]);
        let [p, m, v] = match flat.device() == Device::flex() {
            true => hyper.update_host(flat, grad.clone(), moments),
            false => hyper.update(flat, grad.clone(), moments),
        };
        a.moments.insert(key, (m, v));
        Param::from_mapped_value(
            id,
            Tensor::from_inner(p.reshape(dims)).require_grad(),
            mapper,
        )
    }
}

/// One update's constants: `β₁`, `β₂`, `ε`, the bias corrections `1 − βᵗ`, the learning rate
/// and the clipping scale of the gradients.
struct Hyper {
    beta1: f64,
    beta2: f64,
    eps: f64,
    c1: f64,
    c2: f64,
    lr: f64,
    scale: f64,
}

impl Hyper {
    fn new(a: &Adam, lr: f64, scale: f64) -> Self {
        let t = a.t as i32;
        let (c1, c2) = (1.0 - a.beta1.powi(t), 1.0 - a.beta2.powi(t));
        let (beta1, beta2, eps) = (a.beta1, a.beta2, a.eps);
        Self {
            beta1,
            beta2,
            eps,
            c1,
            c2,
            lr,
            scale,
        }
    }

    /// `(p', m', v')` of a flattened parameter `p` with gradient `grad` and moments (none on the
    /// first step): `g = s·grad`, `m' = β₁m + (1 − β₁)g`, `v' = β₂v + (1 − β₂)g²`,
    /// `p' = p − lr · (m'/c₁) / (√(v'/c₂) + ε)`.
    fn update(
        &self,
        p: Tensor<1>,
        grad: Tensor<1>,
        moments: Option<(Tensor<1>, Tensor<1>)>,
    ) -> [Tensor<1>; 3] {
        let g = grad * self.scale;
        let (m, v) = match moments {
            Some((m, v)) => (m * self.beta1, v * self.beta2),
            None => (g.zeros_like(), g.zeros_like()),
        };
        let m = m + g.clone() * (1.0 - self.beta1);
        let v = v + g.clone() * g * (1.0 - self.beta2);
        let step = (m.clone() / self.c1) / ((v.clone() / self.c2).sqrt() + self.eps);
        [p - step * self.lr, m, v]
    }

    /// [`Self::update`] in one pass over the values (burn-flex; the same f32 operations in the
    /// same order, so the same bits: `tests/optim.rs`), where the tensor ops take eleven passes,
    /// each with its own buffer.
    fn update_host(
        &self,
        p: Tensor<1>,
        grad: Tensor<1>,
        moments: Option<(Tensor<1>, Tensor<1>)>,
    ) -> [Tensor<1>; 3] {
        let device = p.device();
        let host =
            |x: Tensor<1>| -> Vec<f32> { x.into_data().try_into_vec().expect("f32 parameters") };
        let (mut p, g) = (host(p), host(grad));
        let n = p.len();
        let (mut m, mut v) = match moments {
            Some((m, v)) => (host(m), host(v)),
            None => (vec![0.0; n], vec![0.0; n]),
        };
        let f = |x: f64| x as f32;
        let (s, b1, b2, e) = (f(self.scale), f(self.beta1), f(self.beta2), f(self.eps));
        let (d1, d2, c1, c2, lr) = (
            f(1.0 - self.beta1),
            f(1.0 - self.beta2),
            f(self.c1),
            f(self.c2),
            f(self.lr),
        );
        for (((p, &g), m), v) in p.iter_mut().zip(&g).zip(&mut m).zip(&mut v) {
            let g = g * s;
            *m = *m * b1 + g * d1;
            *v = *v * b2 + g * g * d2;
            *p -= (*m / c1) / ((*v / c2).sqrt() + e) * lr;
        }
        let tensor = |x: Vec<f32>| Tensor::from_data(TensorData::new(x, [n]), &device);
        [tensor(p), tensor(m), tensor(v)]
    }
}

impl Adam {
    /// One update of `module` from `grads`, after scaling the gradients so that their global
    /// norm is at most `clip`. Returns the module and the norm before clipping.
    pub fn step<M: Module>(&mut self, module: M, grads: &Grads, lr: f64, clip: f64) -> (M, f64) {
        let norm = grads.norm();
        // PyTorch's clip_grad_norm_: scale by clip / (norm + 1e-6) when that is below 1.
        let scale = (clip / (norm + 1e-6)).min(1.0);
        self.t += 1;
        let module = param_path::map(
            module,
            &mut Update {
                adam: self,
                grads,
                lr,
                scale,
            },
        );
        (module, norm)
    }
}

#[cfg(test)]
mod tests {
    use burn::module::Module;
    use burn::nn::{Linear, LinearConfig};
    use burn::tensor::{Device, Distribution, Tensor};

    use super::{Adam, Grads, Hyper};

    #[derive(Module, Debug)]
    struct Two {
        ball: Linear,
        rest: Linear,
    }

    /// `lr_scales` scales the step of the parameters under a module of that name, and only theirs:
    /// Adam's first step moves every value by `lr` (times the factor).
    #[test]
    fn a_named_module_learns_at_its_own_rate() {
        let device = Device::flex();
        let net = Two {
            ball: LinearConfig::new(3, 2).init(&device),
            rest: LinearConfig::new(3, 2).init(&device),
        };
        let values = |t: Tensor<2>| t.into_data().try_into_vec::<f32>().unwrap();
        let before = (values(net.ball.weight.val()), values(net.rest.weight.val()));
        let mut grads = Grads::default();
        for key in ["ball.weight", "rest.weight"] {
            grads.0.insert(key.into(), Tensor::ones([6], &device));
        }
        let mut adam = Adam {
            lr_scales: vec![("ball".into(), 10.0)],
            ..Adam::default()
        };
        let (net, _) = adam.step(net, &grads, 1e-3, 1e9);
        let moved = |a: Vec<f32>, b: &[f32]| a.iter().zip(b).map(|(x, y)| x - y).sum::<f32>() / 6.0;
        let ball = moved(values(net.ball.weight.val()), &before.0);
        let rest = moved(values(net.rest.weight.val()), &before.1);
        assert!(
            (ball + 1e-2).abs() < 1e-5 && (rest + 1e-3).abs() < 1e-6,
            "{ball} {rest}"
        );
    }

    /// The one-pass update gives the tensor ops' bits: the first step (no moments) and a later
    /// one, with and without clipping.
    #[test]
    fn host_update_matches_the_tensor_ops() {
        let device = Device::flex();
        device.seed(3);
        let draw = |sd| Tensor::<1>::random([1000], Distribution::Normal(0.0, sd), &device);
        let (p, g) = (draw(1.0), draw(0.1));
        let moments = || (draw(0.01), draw(1e-4).abs());
        let bits = |[p, m, v]: [Tensor<1>; 3]| {
            [p, m, v].map(|x| x.into_data().try_into_vec::<f32>().unwrap())
        };
        for (t, scale, with_moments) in [(1, 1.0, false), (7, 0.3, true)] {
            let adam = Adam {
                t,
                ..Adam::default()
            };
            let hyper = Hyper::new(&adam, 3e-4, scale);
            let m = with_moments.then(moments);
            let want = bits(hyper.update(p.clone(), g.clone(), m.clone()));
            let got = bits(hyper.update_host(p.clone(), g.clone(), m));
            assert_eq!(got, want, "step {t}");
            assert_ne!(
                want[0],
                bits([p.clone(), p.clone(), p.clone()])[0],
                "no update"
            );
        }
    }
}
