//! `φ`'s local attention at inference (Sec. 2.3; the window, RoPE and masking of `action.rs`) in
//! one pass per head, on the projections as they come out of `Linear`.
//!
//! The tensor path splits the heads out (`[B, T, D]` → `[B, H, T, dh]`, a copy), rotates queries
//! and keys in six element-wise passes, cuts each query chunk's keys out of the sequence (more
//! copies), scores them in a batch of small products and copies the heads back. Here RoPE rotates
//! `q` and `k` in their buffers, each block of 16 queries is scored against the keys of its
//! windows only (the queries as vector lanes), and each query's softmax weights the values straight
//! into the `[B, T, D]` output.

use burn::tensor::{Tensor, TensorData};

use super::kernel::{exp, wide};
use crate::rope::rope_tables;

/// Queries scored together: the vector lanes of [`score`] (one AVX-512 register, 4 simd128 ones).
const BLOCK: usize = 16;
/// Keys scored together in [`score`]: independent sums, so the adds do not wait on each other.
const KEYS: usize = 4;

/// Softmax attention of query `i` over the keys `j` with `i − back ≤ j ≤ i + ahead` and
/// `j < lengths[b]`, queries and keys rotated by RoPE with base `theta` (the tables of
/// [`rope_tables`]), scores divided by `√dh`. `q, k, v: [B, T, D]` with the `heads` side by side in `D` → `[B, T, D]`.
/// Padded queries (`i ≥ lengths[b]`), which no real token sees and the pooling drops, come out 0.
/// Takes the values out of the tensors: for burn-flex inference (the caller checks).
pub fn local_attention(
    q: Tensor<3>,
    k: Tensor<3>,
    v: Tensor<3>,
    lengths: &[usize],
    heads: usize,
    (back, ahead): (usize, usize),
    theta: f32,
) -> Tensor<3> {
    let device = q.device();
    let [b, t, d] = q.dims();
    let dh = d / heads;
    let (cos, sin) = rope_tables(t, dh, 0, theta);
    let (cos, sin) = (&cos[..], &sin[..]);
    let host =
        |x: Tensor<3>| -> Vec<f32> { x.into_data().try_into_vec().expect("float tensors are f32") };
    let (mut q, mut k, v) = (host(q), host(k), host(v));
    let mut y = vec![0.0f32; b * t * d];
    let temperature = (dh as f32).sqrt();
    wide(
        #[inline(always)]
        || {
            rotate(&mut q, d, dh, t, cos, sin);
            rotate(&mut k, d, dh, t, cos, sin);
            // One head's queries, dims major; one block's scores, `[keys, BLOCK]`; one query's row.
            let mut qt = vec![0.0f32; dh * t.div_ceil(BLOCK) * BLOCK];
            let mut scores = vec![0.0f32; (BLOCK + back + ahead).next_multiple_of(KEYS) * BLOCK];
            let mut row = vec![0.0f32; back + ahead + 1];
            for (batch, &len) in lengths.iter().enumerate() {
                let len = len.min(t);
                let at = |i: usize, h: usize| (batch * t + i) * d + h * dh;
                let stride = len.div_ceil(BLOCK) * BLOCK;
                for h in 0..heads {
                    for i in 0..len {
                        for (l, &x) in q[at(i, h)..][..dh].iter().enumerate() {
                            qt[l * stride + i] = x;
                        }
                    }
                    for first in (0..len).step_by(BLOCK) {
                        // The block's queries see keys `lo..lo + keys`; the last group of `KEYS`
                        // may run past the sequence and repeats its last key (scores unused).
                        let n = BLOCK.min(len - first);
                        let lo = first.saturating_sub(back);
                        let keys = (first + n + ahead).min(len) - lo;
                        let groups = keys.div_ceil(KEYS);
                        for (g, lanes) in scores
                            .chunks_exact_mut(KEYS * BLOCK)
                            .take(groups)
                            .enumerate()
                        {
                            let key =
                                |m: usize| &k[at((lo + g * KEYS + m).min(len - 1), h)..][..dh];
                            score(lanes, std::array::from_fn(key), &qt[first..], stride);
                        }
                        for c in 0..n {
                            let i = first + c;
                            let (from, to) = (i.saturating_sub(back), (i + ahead).min(len - 1));
                            let row = &mut row[..=to - from];
                            for (s, j) in row.iter_mut().zip(from..) {
                                *s = scores[(j - lo) * BLOCK + c] / temperature;
                            }
                            let max = row.iter().fold(f32::NEG_INFINITY, |m, &s| m.max(s));
                            row.iter_mut().for_each(|s| *s = exp(*s - max));
                            let sum: f32 = row.iter().sum();
                            let out = &mut y[at(i, h)..][..dh];
                            for (&s, j) in row.iter().zip(from..) {
                                let p = s / sum;
                                for (o, &x) in out.iter_mut().zip(&v[at(j, h)..][..dh]) {
                                    *o += p * x;
                                }
                            }
                        }
                    }
                }
            }
        },
    );
    Tensor::from_data(TensorData::new(y, [b, t, d]), &device)
}

/// RoPE in place on every head of `x: [B, T, D]` (rotate-half: dim `i < dh / 2` pairs with
/// `i + dh / 2`), as `Rope::apply` does on `[B, H, T, dh]`.
#[inline(always)]
fn rotate(x: &mut [f32], d: usize, dh: usize, t: usize, cos: &[f32], sin: &[f32]) {
    let half = dh / 2;
    for (n, tokens) in x.chunks_exact_mut(d).enumerate() {
        let (c, s) = (&cos[(n % t) * dh..][..dh], &sin[(n % t) * dh..][..dh]);
        for head in tokens.chunks_exact_mut(dh) {
            let (x1, x2) = head.split_at_mut(half);
            for i in 0..half {
                let (a, b) = (x1[i], x2[i]);
                x1[i] = a * c[i] - b * s[i];
                x2[i] = b * c[half + i] + a * s[half + i];
            }
        }
    }
}

/// `lanes[BLOCK · m + c] = keys[m] · query c`, for the `BLOCK` queries whose dims lie `stride`
/// apart in `qt` (dim `l` of query `c` at `l · stride + c`). The queries are the vector lanes, so
/// there is no horizontal sum, and every target adds in the same order (dim by dim): the same bits.
#[inline(always)]
fn score(lanes: &mut [f32], keys: [&[f32]; KEYS], qt: &[f32], stride: usize) {
    let dims = keys[0].len();
    let keys = keys.map(|key| &key[..dims]); // every key as long as the first: no checks below
    let mut acc = [[0.0f32; BLOCK]; KEYS];
    for l in 0..dims {
        let qs: &[f32; BLOCK] = qt[l * stride..][..BLOCK]
            .try_into()
            .expect("a block of queries");
        for m in 0..KEYS {
            let kv = keys[m][l];
            for c in 0..BLOCK {
                acc[m][c] += kv * qs[c];
            }
        }
    }
    lanes.copy_from_slice(acc.as_flattened());
}
