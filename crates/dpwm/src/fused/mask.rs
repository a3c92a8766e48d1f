//! The dropout stream: masks with PyTorch's semantics (each value zeroed with probability `p`, the
//! rest scaled by `1 / (1 − p)`), drawn from SplitMix64 in one pass instead of one ChaCha float
//! draw per element, a measurable share of a training step (docs/benchmarks.md). Dropout is on only
//! in a training pass, which the caller says explicitly ([`training`]); the pass's stream is per
//! thread, so a run is repeatable and two runs (or tests, or a batch's shards) on two threads never
//! share draws — burn's device RNG is one global stream.

use std::cell::RefCell;

use burn::tensor::{Tensor, TensorData};

use super::kernel::wide;
use crate::rng::Rng;

thread_local! {
    /// The dropout stream of the training pass this thread runs (`None`: not in one).
    static STREAM: RefCell<Option<Rng>> = const { RefCell::new(None) };
}

/// Runs `f` as a training pass: dropout on, its masks drawn from a stream started at `seed`; then
/// gives back what it replaced, exactly where it was. The trainer runs each shard of a step in
/// one; nesting is safe, so a rayon worker that picks up another shard while it waits inside a
/// parallel kernel (work stealing) resumes its own stream unchanged. Outside one, dropout is the
/// identity on every device.
pub fn training<R>(seed: u64, f: impl FnOnce() -> R) -> R {
    let outer = STREAM.with(|s| s.replace(Some(Rng::new(seed))));
    let out = f();
    STREAM.with(|s| *s.borrow_mut() = outer);
    out
}

/// `prob` in a training pass, 0 outside one: the dropout an op applies.
pub(super) fn active(prob: f64) -> f64 {
    match STREAM.with(|s| s.borrow().is_some()) {
        true => prob,
        false => 0.0,
    }
}

/// `x ⊙ m` in a training pass, `m` a mask of its stream; `x` itself outside one or with
/// `prob = 0` (the plain body of the dropout ops).
pub fn dropout<const D: usize>(x: Tensor<D>, prob: f64) -> Tensor<D> {
    let (device, prob) = (x.device(), active(prob));
    if prob == 0.0 {
        return x;
    }
    let shape = x.shape();
    let mask = keep_mask(shape.num_elements(), prob);
    x * Tensor::from_data(TensorData::new(mask, shape), &device)
}

/// A mask's draws for `n` values, taken from this thread's stream (two values per 64-bit draw,
/// low half first): the stream where the mask starts, for [`factors`].
pub(super) fn reserve(n: usize) -> Rng {
    STREAM.with(|s| {
        let mut stream = s.borrow_mut();
        let stream = stream.as_mut().expect("masks are drawn in a training pass");
        let start = stream.clone();
        stream.skip(n.div_ceil(2));
        start
    })
}

/// Dropout's factors of values `from..from + out.len()` of the mask that starts at `mask`
/// ([`reserve`]; `from` even): 0 with probability `prob`, else `1 / (1 − prob)`. The draws are
/// independent of each other ([`Rng::draws`]), so the loop vectorizes (AVX-512 where the caller
/// runs in [`wide`]: 6× the scalar loop here).
#[inline(always)]
pub(super) fn factors(mask: &Rng, from: usize, prob: f64, out: &mut [f32]) {
    debug_assert!(from.is_multiple_of(2), "a mask's chunks start on a draw");
    let threshold = (prob * 4_294_967_296.0) as u64; // drop when a u32 draw is below
    let keep = (1.0 / (1.0 - prob)) as f32;
    let factor = move |half: u64| if half < threshold { 0.0 } else { keep };
    let mut stream = mask.clone();
    stream.skip(from / 2);
    let mut draws = stream.draws(out.len().div_ceil(2));
    let mut pairs = out.chunks_exact_mut(2);
    for (pair, r) in (&mut pairs).zip(&mut draws) {
        pair[0] = factor(r & 0xFFFF_FFFF);
        pair[1] = factor(r >> 32);
    }
    if let ([last], Some(r)) = (pairs.into_remainder(), draws.next()) {
        *last = factor(r & 0xFFFF_FFFF);
    }
}

/// A mask of `n` factors ([`factors`]) from this thread's stream.
pub(super) fn keep_mask(n: usize, prob: f64) -> Vec<f32> {
    let mask = reserve(n);
    let mut out = vec![0.0f32; n];
    wide(
        #[inline(always)]
        || factors(&mask, 0, prob, &mut out),
    );
    out
}
