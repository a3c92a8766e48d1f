//! `φ`'s local attention at inference (Sec. 2.3; the window of `action.rs`) in one pass per
//! head, on the rotated projections as they come out of RoPE.
//!
//! The plain body splits the heads out (`[B, T, D]` → `[B, H, T, dh]`, a copy), cuts each query
//! chunk's keys out of the sequence (more copies), scores them in a batch of small products and
//! copies the heads back. Here each block of 16 queries is scored against the keys of its
//! windows only (the queries as vector lanes), and the block's softmax weighs the values in sums
//! held in registers ([`weigh`]) into the `[R, D]` output.

use burn::tensor::{Tensor, TensorData};

use super::window::{Heads, Samples, Window};
use crate::fused::kernel::{exp, wide};

/// Queries scored together: the vector lanes of [`score`] (one AVX-512 register, 4 simd128 ones).
const BLOCK: usize = 16;
/// Keys scored together in [`score`]: independent sums, so the adds do not wait on each other.
const KEYS: usize = 4;

/// [`super::local_attention`] on burn-flex inference: takes the values out of the tensors; rows
/// no real token sees (padding) come out 0.
pub(super) fn local_attention(
    q: Tensor<2>,
    k: Tensor<2>,
    v: Tensor<2>,
    window: &Window,
) -> Tensor<2> {
    let device = q.device();
    let [rows, d] = q.dims();
    let heads = window.heads(d);
    let host =
        |x: Tensor<2>| -> Vec<f32> { x.into_data().try_into_vec().expect("float tensors are f32") };
    let (q, k, v) = (host(q), host(k), host(v));
    let mut y = vec![0.0f32; rows * d];
    wide(
        #[inline(always)]
        || attend(&q, &k, &v, &mut y, window.samples(), &heads, None),
    );
    Tensor::from_data(TensorData::new(y, [rows, d]), &device)
}

/// Scores every query of one head against the keys of its window, a block of [`BLOCK`] queries
/// at a time: the queries as vector lanes, so no horizontal sums, and every target adds in the
/// same order (dim by dim): the same bits. The forward scores `q·k`, the backward `dy·v`.
pub(super) struct Blocks {
    /// One head's queries, dims major (dim `l` of query `i` at `l · stride + i`).
    xt: Vec<f32>,
    stride: usize,
    /// One block's scores, `[keys, BLOCK]` ([`Block::at`]).
    scores: Vec<f32>,
}

/// The queries `first..first + n` scored together and the keys `lo..lo + keys` their windows
/// cover.
#[derive(Clone, Copy, Debug)]
pub(super) struct Block {
    pub first: usize,
    pub n: usize,
    pub lo: usize,
    pub keys: usize,
}

impl Block {
    /// The blocks of a sequence of `len` steps.
    pub fn each(heads: &Heads, len: usize) -> impl Iterator<Item = Block> + use<> {
        let (back, ahead) = (heads.back, heads.ahead);
        (0..len).step_by(BLOCK).map(move |first| {
            let n = BLOCK.min(len - first);
            let lo = first.saturating_sub(back);
            let keys = (first + n + ahead).min(len) - lo;
            Block { first, n, lo, keys }
        })
    }

    /// Where (key `j`, query `first + c`) lies in a block's `[keys, BLOCK]` scores and weights.
    #[inline(always)]
    pub fn at(&self, j: usize, c: usize) -> usize {
        (j - self.lo) * BLOCK + c
    }
}

impl Blocks {
    pub fn new(heads: &Heads) -> Self {
        let keys = (BLOCK + heads.back + heads.ahead).next_multiple_of(KEYS);
        Self {
            xt: vec![0.0; heads.dh() * heads.t.div_ceil(BLOCK) * BLOCK],
            stride: 0,
            scores: vec![0.0; keys * BLOCK],
        }
    }

    /// A zeroed buffer of a block's size: the weights [`weigh`] reads, at [`Block::at`].
    pub fn weights(&self) -> Vec<f32> {
        vec![0.0; self.scores.len()]
    }

    /// Takes the queries `x` of head `h` of the sample whose `len` steps start at row `start`.
    #[inline(always)]
    pub fn queries(&mut self, x: &[f32], heads: &Heads, (start, h, len): (usize, usize, usize)) {
        self.stride = len.div_ceil(BLOCK) * BLOCK;
        for i in 0..len {
            for (l, &v) in x[heads.at(start, i, h)..][..heads.dh()].iter().enumerate() {
                self.xt[l * self.stride + i] = v;
            }
        }
    }

    /// The scores `s[block.at(j, c)] = x_i · y_j` of the block's queries `i = first + c` (taken
    /// by [`Self::queries`]) and the keys `j` of [`Heads::keys`]`(i, len)`.
    #[inline(always)]
    pub fn score(
        &mut self,
        block: Block,
        y: &[f32],
        heads: &Heads,
        (start, h, len): (usize, usize, usize),
    ) -> &[f32] {
        let (
            Block {
                first, lo, keys, ..
            },
            dh,
        ) = (block, heads.dh());
        // The last group of `KEYS` may run past the sequence and repeats its last key (scores
        // unused).
        let groups = self.scores.chunks_exact_mut(KEYS * BLOCK);
        for (g, lanes) in groups.take(keys.div_ceil(KEYS)).enumerate() {
            let key = |m: usize| &y[heads.at(start, (lo + g * KEYS + m).min(len - 1), h)..][..dh];
            score(
                lanes,
                std::array::from_fn(key),
                &self.xt[first..],
                self.stride,
            );
        }
        &self.scores
    }
}

/// `y += softmax(q·kᵀ/√dh) v` over each query's window. With
/// `saved`, also the probabilities into `[B, H, T, slots]` ([`Heads::row`]) and, where a keep
/// mask of that shape is given (dropout: 0 or `1 / (1 − p)`), `y` weighs each value by
/// probability × mask.
#[inline(always)]
pub(super) fn attend(
    q: &[f32],
    k: &[f32],
    v: &[f32],
    y: &mut [f32],
    samples: Samples,
    heads: &Heads,
    mut saved: Option<(&mut [f32], Option<&[f32]>)>,
) {
    let (dh, back) = (heads.dh(), heads.back);
    let temperature = (dh as f32).sqrt();
    let mut blocks = Blocks::new(heads);
    let mut weights = blocks.weights();
    let mut row = vec![0.0f32; heads.slots()];
    for (batch, start, len) in samples.each() {
        for h in 0..heads.heads {
            let at = |i: usize| heads.at(start, i, h);
            let sample = (start, h, len);
            blocks.queries(q, heads, sample);
            for block in Block::each(heads, len) {
                let scores = blocks.score(block, k, heads, sample);
                weights.fill(0.0);
                for c in 0..block.n {
                    let i = block.first + c;
                    let keys = heads.keys(i, len);
                    let row = &mut row[..keys.clone().count()];
                    for (s, j) in row.iter_mut().zip(keys.clone()) {
                        *s = scores[block.at(j, c)] / temperature;
                    }
                    let max = row.iter().fold(f32::NEG_INFINITY, |m, &s| m.max(s));
                    row.iter_mut().for_each(|s| *s = exp(*s - max));
                    let sum: f32 = row.iter().sum();
                    // Slot of key `j`: `j + back − i`.
                    let slots = heads.row(batch, h, i) + keys.start() + back - i;
                    for (r, (&s, j)) in row.iter().zip(keys).enumerate() {
                        let mut p = s / sum;
                        if let Some((probs, keep)) = saved.as_mut() {
                            probs[slots + r] = p;
                            p *= keep.map_or(1.0, |m| m[slots + r]);
                        }
                        weights[block.at(j, c)] = p;
                    }
                }
                let (queries, keys) = (&mut y[at(block.first)..], &v[at(block.lo)..]);
                weigh(queries, keys, &weights, Rows::Queries, block, heads);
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

/// Which rows of a block [`weigh`] writes.
#[derive(Clone, Copy, Debug)]
pub(super) enum Rows {
    Queries,
    Keys,
}

/// [`Rows::Queries`]: `out_c += Σ_j w[block.at(j, c)] x_j` (`out` from the block's first query,
/// `x` from its first key); [`Rows::Keys`]: `out_j += Σ_c w[block.at(j, c)] x_c` (the other way
/// round). One head, rows `d` apart; `w` is 0 outside the windows, whose band the sums skip; each
/// sum in order, 16 dims at a time (the vector lanes), then pairs.
#[inline(always)]
pub(super) fn weigh(
    out: &mut [f32],
    x: &[f32],
    w: &[f32],
    rows: Rows,
    block: Block,
    heads: &Heads,
) {
    let (d, dh) = (heads.d, heads.dh());
    // Query `c` sees the keys `lo + c + off − back ..= lo + c + off + ahead`.
    let off = (block.first - block.lo) as isize;
    let (back, ahead) = (heads.back as isize, heads.ahead as isize);
    let sums = match rows {
        Rows::Queries => Sums {
            strides: (1, BLOCK),
            rows: (block.n, block.keys),
            band: (off - back, off + ahead),
        },
        Rows::Keys => Sums {
            strides: (BLOCK, 1),
            rows: (block.keys, block.n),
            band: (-off - ahead, back - off),
        },
    };
    let wide = dh - dh % 16;
    for l0 in (0..wide).step_by(16) {
        weigh_dims::<16>(out, x, w, &sums, (d, l0));
    }
    for l0 in (wide..dh).step_by(2) {
        weigh_dims::<2>(out, x, w, &sums, (d, l0));
    }
}

/// `out_a += Σ_b w[a·sa + b·sb] x_b` for `a < na`, `b < nb`; `w` is 0 unless `a + lo ≤ b ≤ a + hi`.
struct Sums {
    strides: (usize, usize),
    rows: (usize, usize),
    band: (isize, isize),
}

/// [`Sums`] on dims `l0..l0 + L`, [`KEYS`] rows `a` at a time (`w` holds `a` up to `na` rounded
/// up), each row's sum starting from its `out`.
#[inline(always)]
fn weigh_dims<const L: usize>(
    out: &mut [f32],
    x: &[f32],
    w: &[f32],
    sums: &Sums,
    (d, l0): (usize, usize),
) {
    let ((sa, sb), (na, nb), (lo, hi)) = (sums.strides, sums.rows, sums.band);
    for a in (0..na).step_by(KEYS) {
        let rows = KEYS.min(na - a);
        let first = (a as isize + lo).max(0) as usize;
        let last = ((a + KEYS) as isize + hi).clamp(0, nb as isize) as usize;
        let mut acc = [[0.0f32; L]; KEYS];
        for (r, acc) in acc.iter_mut().enumerate().take(rows) {
            acc.copy_from_slice(&out[(a + r) * d + l0..][..L]);
        }
        for b in first..last {
            let xb: &[f32; L] = x[b * d + l0..][..L].try_into().expect("L dims");
            let wb: [f32; KEYS] = std::array::from_fn(|r| w[(a + r) * sa + b * sb]);
            for (acc, w) in acc.iter_mut().zip(wb) {
                for (acc, x) in acc.iter_mut().zip(xb) {
                    *acc += w * x;
                }
            }
        }
        for (r, acc) in acc.iter().enumerate().take(rows) {
            out[(a + r) * d + l0..][..L].copy_from_slice(acc);
        }
    }
}
