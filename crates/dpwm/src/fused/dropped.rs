//! Dropout fused into the op before it, for training on burn-flex: `φ`'s FFN
//! (`dropout(GELU(x))`) and residual branches (`x + dropout(h)`), Sec. 2.3.
//!
//! As separate ops, dropout writes its mask as a tensor, multiplies by it (a pass and a buffer),
//! and its backward multiplies again. Here the mask never exists as a whole: the forward takes the
//! mask's place in this thread's dropout stream ([`reserve`]) and draws its factors a chunk at a
//! time inside the op's own pass, and the backward draws the same factors again from that place.
//! The same stream, the same factors and the same f32 operations in the same order as the
//! separate ops: the same bits (`tests/dropped.rs`).

use burn::backend::flex::{Flex, FlexTensor};
use burn::backend::tensor::FloatTensor;
use burn::backend::{Backend, Dispatch, backend_extension};
use std::ops::Range;

use burn::tensor::Tensor;

use super::gelu::{cdf, gelu, slope_at};
use super::kernel::{contiguous, on_cpu_training, tensor, values, wide};
use super::mask::{active, dropout, factors, reserve};
use crate::rng::Rng;

/// Values whose factors are drawn at once (even: a chunk starts on a draw).
const CHUNK: usize = 2048;

/// The two ops (flex, and autodiff with feature `autodiff`); `mask` is where the mask starts in
/// the dropout stream (`mask::reserve`).
#[backend_extension(Flex, Autodiff: cfg(feature = "autodiff"))]
pub trait DroppedOps: Backend {
    /// `GELU(x) ⊙ m`.
    fn dropped_gelu(x: FloatTensor<Self>, prob: f64, mask: Rng) -> FloatTensor<Self>;
    /// `x + h ⊙ m`.
    fn dropped_add(
        x: FloatTensor<Self>,
        h: FloatTensor<Self>,
        prob: f64,
        mask: Rng,
    ) -> FloatTensor<Self>;
}

/// `dropout(GELU(x))`: one op on burn-flex training (also without dropout: GELU's own backward),
/// the two ops elsewhere.
pub fn gelu_dropout<const D: usize>(x: Tensor<D>, prob: f64) -> Tensor<D> {
    let prob = active(prob);
    if !on_cpu_training(&x.device()) {
        return dropout(gelu(x), prob);
    }
    let mask = match prob > 0.0 {
        true => reserve(x.shape().num_elements()),
        false => Rng::new(0), // never drawn
    };
    Tensor::from_dispatch(<Dispatch as DroppedOps>::dropped_gelu(
        x.into_dispatch(),
        prob,
        mask,
    ))
}

/// `x + dropout(h)`: one op on burn-flex training, the two ops elsewhere.
pub fn add_dropout<const D: usize>(x: Tensor<D>, h: Tensor<D>, prob: f64) -> Tensor<D> {
    let prob = active(prob);
    if prob == 0.0 || !on_cpu_training(&x.device()) {
        return x + dropout(h, prob);
    }
    let mask = reserve(h.shape().num_elements());
    let (x, h) = (x.into_dispatch(), h.into_dispatch());
    Tensor::from_dispatch(<Dispatch as DroppedOps>::dropped_add(x, h, prob, mask))
}

/// `f(range, m)` for the values `0..n` a chunk at a time, `m` the mask's factors of `range` (all 1
/// without dropout, none drawn); the callers' loops over the chunk are zips, so they vectorize.
#[inline(always)]
fn chunks(n: usize, mask: &Rng, prob: f64, mut f: impl FnMut(Range<usize>, &[f32])) {
    let mut m = [1.0f32; CHUNK];
    for from in (0..n).step_by(CHUNK) {
        let range = from..(from + CHUNK).min(n);
        let m = &mut m[..range.len()];
        if prob > 0.0 {
            factors(mask, from, prob, m);
        }
        f(range, m);
    }
}

/// The kernels behind the autodiff ops.
pub trait DroppedKernels: DroppedOps {
    /// `[GELU(x) ⊙ m, Φ(x)]`: the output and what the backward keeps besides `x`.
    fn dropped_gelu_forward(x: FloatTensor<Self>, prob: f64, mask: &Rng) -> [FloatTensor<Self>; 2];

    /// `dy ⊙ m ⊙ GELU'(x)`, `GELU'` from `x` and the kept `Φ(x)`.
    fn dropped_gelu_backward(
        x: FloatTensor<Self>,
        cdf: FloatTensor<Self>,
        grad: FloatTensor<Self>,
        prob: f64,
        mask: &Rng,
    ) -> FloatTensor<Self>;
    /// `dy ⊙ m`.
    fn dropped_backward(grad: FloatTensor<Self>, prob: f64, mask: &Rng) -> FloatTensor<Self>;
}

impl DroppedOps for Flex {
    fn dropped_gelu(x: FlexTensor, prob: f64, mask: Rng) -> FlexTensor {
        let [y, _] = Flex::dropped_gelu_forward(x, prob, &mask);
        y
    }

    fn dropped_add(x: FlexTensor, h: FlexTensor, prob: f64, mask: Rng) -> FlexTensor {
        let (x, h) = (contiguous(x), contiguous(h));
        let (xs, hs) = (values(&x), values(&h));
        let mut y = vec![0.0f32; xs.len()];
        wide(
            #[inline(always)]
            || {
                chunks(xs.len(), &mask, prob, |r, m| {
                    let (y, x, h) = (&mut y[r.clone()], &xs[r.clone()], &hs[r]);
                    for (((y, &x), &h), &m) in y.iter_mut().zip(x).zip(h).zip(m) {
                        *y = x + h * m;
                    }
                })
            },
        );
        tensor(y, x.layout().shape().clone())
    }
}

impl DroppedKernels for Flex {
    fn dropped_gelu_forward(x: FlexTensor, prob: f64, mask: &Rng) -> [FlexTensor; 2] {
        let x = contiguous(x);
        let xs = values(&x);
        let (mut y, mut phi) = (vec![0.0f32; xs.len()], vec![0.0f32; xs.len()]);
        wide(
            #[inline(always)]
            || {
                chunks(xs.len(), mask, prob, |r, m| {
                    let (y, p, x) = (&mut y[r.clone()], &mut phi[r.clone()], &xs[r]);
                    for (((y, p), &x), &m) in y.iter_mut().zip(p).zip(x).zip(m) {
                        *p = cdf(x);
                        *y = x * *p * m;
                    }
                })
            },
        );
        let shape = x.layout().shape().clone();
        [tensor(y, shape.clone()), tensor(phi, shape)]
    }

    fn dropped_gelu_backward(
        x: FlexTensor,
        cdf: FlexTensor,
        grad: FlexTensor,
        prob: f64,
        mask: &Rng,
    ) -> FlexTensor {
        let (x, cdf, grad) = (contiguous(x), contiguous(cdf), contiguous(grad));
        let (xs, phi, gs) = (values(&x), values(&cdf), values(&grad));
        let mut dx = vec![0.0f32; xs.len()];
        wide(
            #[inline(always)]
            || {
                chunks(xs.len(), mask, prob, |r, m| {
                    let (dx, g) = (&mut dx[r.clone()], &gs[r.clone()]);
                    let (x, p) = (&xs[r.clone()], &phi[r]);
                    for ((((dx, &g), &x), &p), &m) in dx.iter_mut().zip(g).zip(x).zip(p).zip(m) {
                        *dx = g * m * slope_at(x, p);
                    }
                })
            },
        );
        tensor(dx, x.layout().shape().clone())
    }

    fn dropped_backward(grad: FlexTensor, prob: f64, mask: &Rng) -> FlexTensor {
        let grad = contiguous(grad);
        let gs = values(&grad);
        let mut dh = vec![0.0f32; gs.len()];
        wide(
            #[inline(always)]
            || {
                chunks(gs.len(), mask, prob, |r, m| {
                    let (dh, g) = (&mut dh[r.clone()], &gs[r]);
                    for ((dh, &g), &m) in dh.iter_mut().zip(g).zip(m) {
                        *dh = g * m;
                    }
                })
            },
        );
        tensor(dh, grad.layout().shape().clone())
    }
}

#[cfg(feature = "autodiff")]
mod autodiff {
    use burn::backend::Autodiff;
    use burn::backend::autodiff::checkpoint::strategy::CheckpointStrategy;
    use burn::backend::tensor::FloatTensor;

    use super::super::backward::{Grads, record};
    use super::{DroppedKernels, DroppedOps};
    use crate::rng::Rng;

    /// The mask of a node: its probability and where it starts in the stream.
    #[derive(Debug)]
    struct Mask(f64, Rng);

    impl<B: DroppedKernels, C: CheckpointStrategy> DroppedOps for Autodiff<B, C> {
        fn dropped_gelu(x: FloatTensor<Self>, prob: f64, mask: Rng) -> FloatTensor<Self> {
            let (x, node) = x.into_parts();
            // Keeps `x` and `Φ(x)`.
            let grads: Grads<B, Mask, [FloatTensor<B>; 2], 1> =
                |Mask(prob, mask), [x, cdf], grad, _| {
                    [Some(B::dropped_gelu_backward(x, cdf, grad, prob, &mask))]
                };
            record::<B, C, _, _, _, 1>(
                [node],
                x,
                (Mask(prob, mask.clone()), grads),
                |x| {
                    let [y, cdf] = B::dropped_gelu_forward(x.clone(), prob, &mask);
                    (y, [x, cdf])
                },
                |x| B::dropped_gelu(x, prob, mask.clone()),
            )
        }

        fn dropped_add(
            x: FloatTensor<Self>,
            h: FloatTensor<Self>,
            prob: f64,
            mask: Rng,
        ) -> FloatTensor<Self> {
            let ((x, x_node), (h, h_node)) = (x.into_parts(), h.into_parts());
            // `x`'s gradient is the output's; `h`'s the output's through the mask.
            let grads: Grads<B, _, _, 2> = |Mask(prob, mask), (), grad, [_, h]| {
                let dh = h.then(|| B::dropped_backward(grad.clone(), prob, &mask));
                [Some(grad), dh]
            };
            let add = |(x, h)| B::dropped_add(x, h, prob, mask.clone());
            record::<B, C, _, _, _, 2>(
                [x_node, h_node],
                (x, h),
                (Mask(prob, mask.clone()), grads),
                |xh| (add(xh), ()),
                add,
            )
        }
    }
}
