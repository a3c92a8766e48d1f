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
        let mask = keep_mask(shape.num_elements(), self.prob);
        x * Tensor::from_data(TensorData::new(mask, shape), &device)
    }
}

/// `n` draws of this thread's stream as dropout's factors: 0 with probability `prob`, else
/// `1 / (1 − prob)`; two per 64-bit draw (low half first). `φ`'s training attention drops its
/// probabilities with it too. The draws are independent of each other ([`Rng::draws`]), so the
/// loop vectorizes (AVX-512 where the CPU has it: 6× the scalar loop here).
pub(crate) fn keep_mask(n: usize, prob: f64) -> Vec<f32> {
    let threshold = (prob * 4_294_967_296.0) as u64; // drop when a u32 draw is below
    let keep = (1.0 / (1.0 - prob)) as f32;
    let factor = move |half: u64| if half < threshold { 0.0 } else { keep };
    let mut mask = vec![0.0f32; n];
    let draws = STREAM.with(|s| s.borrow_mut().draws(n.div_ceil(2)));
    crate::fused::wide(
        #[inline(always)]
        || {
            let mut pairs = mask.chunks_exact_mut(2);
            let mut draws = draws;
            for (pair, r) in (&mut pairs).zip(&mut draws) {
                pair[0] = factor(r & 0xFFFF_FFFF);
                pair[1] = factor(r >> 32);
            }
            if let ([last], Some(r)) = (pairs.into_remainder(), draws.next()) {
                *last = factor(r & 0xFFFF_FFFF);
            }
        },
    );
    mask
}
