//! Adam with PyTorch's semantics, global-norm gradient clipping and the cosine schedule of
//! Tab. `tab:hparams` (Adam, lr 3e-4, cosine to 1e-10, clipping 1.0).
//!
//! burn's own optimizer clips each tensor separately and uses ε = 1e-5; the paper's setting is
//! PyTorch's `clip_grad_norm_(params, 1.0)` (one norm over all parameters) and `Adam(eps=1e-8)`.
//! The moments are kept by parameter path, so checkpoints store and restore them exactly.

use std::collections::BTreeMap;

use burn::module::{Module, ModuleMapper, ModuleVisitor, Param};
use burn::tensor::{Gradients, Tensor};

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
}

impl Default for Adam {
    fn default() -> Self {
        Self {
            beta1: 0.9,
            beta2: 0.999,
            eps: 1e-8,
            t: 0,
            moments: BTreeMap::new(),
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
    path: Vec<String>,
}

impl ModuleVisitor for Collect<'_> {
    fn enter_module(&mut self, name: &str, _: &str) {
        self.path.push(name.to_string());
    }
    fn exit_module(&mut self, _: &str, _: &str) {
        self.path.pop();
    }
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        if let Some(g) = param.val().grad(self.grads) {
            let n: usize = g.dims().iter().product();
            self.out.0.insert(self.path.join("."), g.reshape([n]));
        }
    }
}

impl Grads {
    /// The gradients `grads` holds for `module`'s parameters.
    pub fn of<M: Module>(module: &M, grads: &Gradients) -> Self {
        let mut out = Grads::default();
        module.visit(&mut Collect {
            grads,
            out: &mut out,
            path: vec![],
        });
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
    path: Vec<String>,
}

impl ModuleMapper for Update<'_> {
    fn enter_module(&mut self, name: &str, _: &str) {
        self.path.push(name.to_string());
    }
    fn exit_module(&mut self, _: &str, _: &str) {
        self.path.pop();
    }
    fn map_float<const D: usize>(&mut self, param: Param<Tensor<D>>) -> Param<Tensor<D>> {
        let (id, tensor, mapper) = param.consume();
        let key = self.path.join(".");
        let Some(grad) = self.grads.0.get(&key) else {
            return Param::from_mapped_value(id, tensor, mapper);
        };
        let dims = tensor.dims();
        let g = grad.clone() * self.scale;
        let a = &mut *self.adam;
        let (m, v) = match a.moments.remove(&key) {
            Some((m, v)) => (
                m * a.beta1 + g.clone() * (1.0 - a.beta1),
                v * a.beta2 + g.powi_scalar(2) * (1.0 - a.beta2),
            ),
            None => (
                g.clone() * (1.0 - a.beta1),
                g.powi_scalar(2) * (1.0 - a.beta2),
            ),
        };
        let t = a.t as i32;
        let m_hat = m.clone() / (1.0 - a.beta1.powi(t));
        let v_hat = v.clone() / (1.0 - a.beta2.powi(t));
        let step = m_hat / (v_hat.sqrt() + a.eps);
        a.moments.insert(key, (m, v));
        let updated = tensor.inner() - step.reshape(dims) * self.lr;
        Param::from_mapped_value(id, Tensor::from_inner(updated).require_grad(), mapper)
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
        let module = module.map(&mut Update {
            adam: self,
            grads,
            lr,
            scale,
            path: vec![],
        });
        (module, norm)
    }
}
