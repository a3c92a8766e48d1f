//! `φ`'s local attention (Sec. 2.3; `action.rs` documents the window) as one op on queries and
//! keys already rotated by RoPE: [`local_attention`]`(q, k, v, &window)`, as burn's functional
//! `scaled_dot_product_attention`. Its plain body is the tensor path (every device but
//! burn-flex): padded rows, only the keys near each query chunk scored ([`Band`]). On burn-flex
//! one kernel does it on the packed rows ([`kernel`]), and in training an op with its own
//! backward ([`train`]); `tests/attention.rs` holds the two to the plain body.

mod band;
mod kernel;
mod train;
mod window;

use burn::tensor::activation::softmax;
use burn::tensor::{Bool, Tensor};

pub use band::Band;
use band::CHUNK;
pub use train::{AttentionKernels, AttentionOps};
pub use window::Window;

use super::kernel::on_cpu_training;
use super::mask::{active, dropout};

/// Softmax attention of each query row of `q: [R, D]` over the keys of its window in `k`, `v`,
/// scores divided by `√dh`, dropout on the probabilities: `[R, D]` (padding rows: unspecified).
pub fn local_attention(q: Tensor<2>, k: Tensor<2>, v: Tensor<2>, window: &Window) -> Tensor<2> {
    let dropped = active(window.dropout) > 0.0;
    match (&window.plain, on_cpu_training(&q.device()) || dropped) {
        (Some((steps, band)), _) => {
            let [rows, d] = q.dims();
            let padded = |x: Tensor<2>| x.reshape([rows / steps, *steps, d]);
            let y = local_attention_plain(padded(q), padded(k), padded(v), band, window);
            y.reshape([rows, d])
        }
        (None, true) => train::local_attention_train(q, k, v, window),
        (None, false) => kernel::local_attention(q, k, v, window),
    }
}

/// The plain body, on padded rows `q, k, v: [B, T, D]`.
pub fn local_attention_plain(
    q: Tensor<3>,
    k: Tensor<3>,
    v: Tensor<3>,
    band: &Band,
    window: &Window,
) -> Tensor<3> {
    let [b, t, d] = q.dims();
    let (h, dh) = (window.heads, d / window.heads);
    let split = |y: Tensor<3>| y.reshape([b, t, h, dh]).swap_dims(1, 2); // (B, H, T, dh)
    let (q, k, v) = (split(q), split(k), split(v));
    let attend = |q, k, v| attend(q, k, v, &band.allowed, window.dropout);
    let y = match band.chunks {
        None => attend(q, k, v),
        Some(chunks) => {
            let n = chunks * CHUNK;
            let q = match n - t {
                0 => q,
                pad => {
                    let zeros = Tensor::zeros([b, h, pad, dh], &q.device());
                    Tensor::cat(vec![q, zeros], 2)
                }
            };
            let q = q.reshape([b, h * chunks, CHUNK, dh]);
            let (k, v) = (band.windows(k, chunks), band.windows(v, chunks));
            attend(q, k, v).reshape([b, h, n, dh]).narrow(2, 0, t)
        }
    };
    y.swap_dims(1, 2).reshape([b, t, d])
}

/// Softmax attention of `q: [B, G, Q, dh]` over `k, v: [B, G, S, dh]`; `allowed` is
/// `[B, 1, G·Q / H, S]` (the heads `H` are the outer part of `G`).
fn attend(
    q: Tensor<4>,
    k: Tensor<4>,
    v: Tensor<4>,
    allowed: &Tensor<4, Bool>,
    prob: f64,
) -> Tensor<4> {
    let [b, g, nq, dh] = q.dims();
    let s = k.dims()[2];
    let scores = q.matmul(k.swap_dims(2, 3));
    let rows = allowed.dims()[2];
    let scores = scores.reshape([b, g * nq / rows, rows, s]);
    let forbidden = allowed.clone().bool_not().expand(scores.dims());
    let scores = (scores / (dh as f32).sqrt()).mask_fill(forbidden, -1.0e9);
    let probs = softmax(scores, 3);
    let probs = dropout(probs, prob).reshape([b, g, nq, s]);
    probs.matmul(v)
}
