//! Dropout with PyTorch's semantics: during training each element is zeroed with probability
//! `p` and the rest are scaled by `1 / (1 − p)`; at inference it is the identity.
//!
//! Same contract as `burn::nn::Dropout` (active only on an autodiff device), but the mask comes
//! from SplitMix64 in one pass instead of one ChaCha float draw per element, a measurable share of
//! a training step (docs/benchmarks.md). The stream is per thread and scoped by [`with_seed`], so
//! a run is repeatable and two runs (or tests, or a batch's shards) on two threads never share
//! draws — burn's device RNG is one global stream.

use std::cell::RefCell;

use burn::module::Module;
use burn::tensor::{Tensor, TensorData};

use crate::rng::Rng;

thread_local! {
    static STREAM: RefCell<Rng> = RefCell::new(Rng::new(0));
}

/// Runs `f` with this thread's dropout stream started from `seed`, then gives back the stream
/// it replaced, exactly where it was. The trainer runs each shard of a step in one; nesting is
/// safe, so a rayon worker that picks up another shard while it waits inside a parallel kernel
/// (work stealing) resumes its own stream unchanged.
pub fn with_seed<R>(seed: u64, f: impl FnOnce() -> R) -> R {
    let outer = STREAM.with(|s| s.replace(Rng::new(seed)));
    let out = f();
    STREAM.with(|s| *s.borrow_mut() = outer);
    out
}

#[derive(Module, Debug)]
pub struct Dropout {
    pub prob: f64,
}

impl Dropout {
    /// `prob` in `[0, 1)`; validated with the rest of the model config.
    pub fn new(prob: f64) -> Self {
        Self { prob }
    }

    pub fn forward<const D: usize>(&self, x: Tensor<D>) -> Tensor<D> {
        let device = x.device();
        if self.prob == 0.0 || !device.is_autodiff() {
            return x;
        }
        let shape = x.shape();
        let n = shape.num_elements();
        let threshold = (self.prob * 4_294_967_296.0) as u64; // drop when a u32 draw is below
        let keep = (1.0 / (1.0 - self.prob)) as f32;
        let mut mask = Vec::with_capacity(n + 1);
        STREAM.with(|s| {
            let mut rng = s.borrow_mut();
            while mask.len() < n {
                let r = rng.next_u64();
                for half in [r & 0xFFFF_FFFF, r >> 32] {
                    mask.push(if half < threshold { 0.0 } else { keep });
                }
            }
        });
        mask.truncate(n);
        x * Tensor::from_data(TensorData::new(mask, shape), &device)
    }
}
