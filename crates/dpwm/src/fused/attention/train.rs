//! `φ`'s local attention for training on burn-flex: [`attend`]'s one pass per head forward,
//! dropout on the probabilities drawn inside it, and its own backward.
//!
//! burn's autodiff runs the plain body (`mod.rs`): with `K_max ≤ 128` a dense `T × T` score
//! matrix per head of which at most `back + 1 + ahead` entries are real, the rest filled with
//! −1e9 (whose `exp` takes libm's slow underflow path), the mask, softmax, dropout and two
//! batched products, each a node with its own passes backward. Here the forward keeps `q`, `k`,
//! `v` (queries and keys as RoPE rotated them), the probabilities `P` of each query's window and
//! the dropout mask `M`, and the backward is one pass per head over the same query blocks: with
//! `P' = P ⊙ M` and `g = dy`, `dv_j = Σ_i P'_ij g_i`, `dP_ij = M_ij (g_i · v_j)`,
//! `dS_ij = P_ij (dP_ij − Σ_l P_il dP_il) / √dh`, `dq_i = Σ_j dS_ij k_j`, `dk_j = Σ_i dS_ij q_i`.

use burn::backend::flex::{Flex, FlexTensor};
use burn::backend::tensor::FloatTensor;
use burn::backend::{Backend, Dispatch, backend_extension};
use burn::tensor::Tensor;

use super::kernel::{Block, Blocks, Rows, attend, weigh};
use super::window::{Heads, Samples, Window};
use crate::fused::kernel::{contiguous, tensor, values, wide};
use crate::fused::mask::{active, keep_mask};

/// The training attention as a backend operation (flex, and autodiff with feature `autodiff`).
#[backend_extension(Flex, Autodiff: cfg(feature = "autodiff"))]
pub trait AttentionOps: Backend {
    /// [`super::local_attention`]: `q, k, v: [R, D]`.
    fn windowed_attention(
        q: FloatTensor<Self>,
        k: FloatTensor<Self>,
        v: FloatTensor<Self>,
        window: Window,
    ) -> FloatTensor<Self>;
}

/// [`super::local_attention`] with its own backward on burn-flex (the caller checks the device),
/// also where a training pass drops probabilities without autodiff.
pub(super) fn local_attention_train(
    q: Tensor<2>,
    k: Tensor<2>,
    v: Tensor<2>,
    window: &Window,
) -> Tensor<2> {
    Tensor::from_dispatch(<Dispatch as AttentionOps>::windowed_attention(
        q.into_dispatch(),
        k.into_dispatch(),
        v.into_dispatch(),
        window.clone(),
    ))
}

impl Window {
    /// The layout of `x: [R, D]`.
    fn layout(&self, x: &FlexTensor) -> Heads {
        self.heads(x.layout().shape().dims::<2>()[1])
    }
}

/// The kernels behind the autodiff op.
pub trait AttentionKernels: AttentionOps {
    /// `y` and what the backward keeps: `[q, k, v, P, M]` (`M` empty without dropout).
    fn attention_forward(
        q: FloatTensor<Self>,
        k: FloatTensor<Self>,
        v: FloatTensor<Self>,
        window: &Window,
    ) -> (FloatTensor<Self>, [FloatTensor<Self>; 5]);

    /// `[dq, dk, dv]` from the kept tensors and the output's gradient.
    fn attention_backward(
        saved: [FloatTensor<Self>; 5],
        grad: FloatTensor<Self>,
        window: &Window,
    ) -> [FloatTensor<Self>; 3];
}

impl AttentionOps for Flex {
    fn windowed_attention(
        q: FlexTensor,
        k: FlexTensor,
        v: FlexTensor,
        window: Window,
    ) -> FlexTensor {
        Flex::attention_forward(q, k, v, &window).0
    }
}

impl AttentionKernels for Flex {
    fn attention_forward(
        q: FlexTensor,
        k: FlexTensor,
        v: FlexTensor,
        window: &Window,
    ) -> (FlexTensor, [FlexTensor; 5]) {
        let shape = q.layout().shape().clone();
        let (heads, samples) = (window.layout(&q), window.samples());
        let (drop, b) = (active(window.dropout), window.lengths.len());
        let (q, k, v) = (contiguous(q), contiguous(k), contiguous(v));
        let n = b * heads.heads * heads.t * heads.slots();
        let mut probs = vec![0.0f32; n];
        let keep = if drop > 0.0 {
            keep_mask(n, drop)
        } else {
            Vec::new()
        };
        let mut y = vec![0.0f32; shape.num_elements()];
        wide(
            #[inline(always)]
            || {
                let mask = (!keep.is_empty()).then_some(&keep[..]);
                let saved = Some((&mut probs[..], mask));
                attend(
                    values(&q),
                    values(&k),
                    values(&v),
                    &mut y,
                    samples,
                    &heads,
                    saved,
                );
            },
        );
        let kept = keep.len();
        let y = tensor(y, shape);
        (y, [q, k, v, tensor(probs, [n]), tensor(keep, [kept])])
    }

    fn attention_backward(
        saved: [FlexTensor; 5],
        grad: FlexTensor,
        window: &Window,
    ) -> [FlexTensor; 3] {
        let [q, k, v, probs, keep] = saved.map(contiguous);
        let grad = contiguous(grad);
        let shape = q.layout().shape().clone();
        let (heads, samples) = (window.layout(&q), window.samples());
        let (q, k, v, p, keep, g) = (
            values(&q),
            values(&k),
            values(&v),
            values(&probs),
            values(&keep),
            values(&grad),
        );
        let zeros = || vec![0.0f32; q.len()];
        let (mut dq, mut dk, mut dv) = (zeros(), zeros(), zeros());
        wide(
            #[inline(always)]
            || {
                let grads = [&mut dq[..], &mut dk[..], &mut dv[..]];
                attend_backward([q, k, v, p, keep], g, grads, samples, &heads);
            },
        );
        [dq, dk, dv].map(|x| tensor(x, shape.clone()))
    }
}

/// `[dq, dk, dv] += ` the gradients of [`attend`] from the kept `[q, k, v, P, M]` and `g = dy`
/// (the equations of the module's head), a block of queries at a time: `dP` as the block's
/// scores of `g` against `v`, then `dv`, `dk` and `dq` as [`weigh`]'s sums.
#[inline(always)]
fn attend_backward(
    [q, k, v, p, keep]: [&[f32]; 5],
    g: &[f32],
    [dq, dk, dv]: [&mut [f32]; 3],
    samples: Samples,
    heads: &Heads,
) {
    let temperature = (heads.dh() as f32).sqrt();
    let mut blocks = Blocks::new(heads);
    let (mut kept, mut ds) = (blocks.weights(), blocks.weights());
    let mut dp = vec![0.0f32; heads.slots()];
    for (batch, start, len) in samples.each() {
        for h in 0..heads.heads {
            let at = |i: usize| heads.at(start, i, h);
            let sample = (start, h, len);
            blocks.queries(g, heads, sample);
            for block in Block::each(heads, len) {
                // `dots[block.at(j, c)]` = `g_i · v_j`.
                let dots = blocks.score(block, v, heads, sample);
                kept.fill(0.0);
                ds.fill(0.0);
                for c in 0..block.n {
                    let i = block.first + c;
                    let keys = heads.keys(i, len);
                    let slots = heads.row(batch, h, i) + keys.start() + heads.back - i;
                    let p = &p[slots..];
                    let mut sum = 0.0f32;
                    for (r, j) in keys.clone().enumerate() {
                        let m = keep.get(slots + r).copied().unwrap_or(1.0);
                        kept[block.at(j, c)] = p[r] * m;
                        dp[r] = dots[block.at(j, c)] * m;
                        sum += p[r] * dp[r];
                    }
                    for (r, j) in keys.enumerate() {
                        ds[block.at(j, c)] = p[r] * (dp[r] - sum) / temperature;
                    }
                }
                let (first, lo) = (at(block.first), at(block.lo));
                weigh(&mut dv[lo..], &g[first..], &kept, Rows::Keys, block, heads);
                weigh(&mut dk[lo..], &q[first..], &ds, Rows::Keys, block, heads);
                weigh(&mut dq[first..], &k[lo..], &ds, Rows::Queries, block, heads);
            }
        }
    }
}

#[cfg(feature = "autodiff")]
mod autodiff {
    use burn::backend::Autodiff;
    use burn::backend::autodiff::checkpoint::strategy::CheckpointStrategy;
    use burn::backend::tensor::FloatTensor;

    use super::{AttentionKernels, AttentionOps, Window};
    use crate::fused::backward::{Grads, record};

    impl<B: AttentionKernels, C: CheckpointStrategy> AttentionOps for Autodiff<B, C> {
        fn windowed_attention(
            q: FloatTensor<Self>,
            k: FloatTensor<Self>,
            v: FloatTensor<Self>,
            window: Window,
        ) -> FloatTensor<Self> {
            let ((q, q_node), (k, k_node), (v, v_node)) =
                (q.into_parts(), k.into_parts(), v.into_parts());
            let (y, saved) = B::attention_forward(q, k, v, &window);
            // Keeps `[q, k, v, P, M]`; gives `q`, `k` and `v` their gradients.
            let grads: Grads<B, _, _, 3> = |window: Window, saved, grad, _| {
                B::attention_backward(saved, grad, &window).map(Some)
            };
            record::<B, C, _, _, _, 3>(
                [q_node, k_node, v_node],
                (y, saved),
                (window, grads),
                |(y, saved)| (y, saved),
                |(y, _)| y,
            )
        }
    }
}
