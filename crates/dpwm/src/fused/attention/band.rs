//! Which keys each of `φ`'s queries may attend on the tensor path (training, and devices other
//! than flex inference), laid out so that long sequences cost `O(T · window)`: see [`Band`].

use burn::tensor::{Bool, Device, Tensor, TensorData};

/// Query chunk length of the banded attention path (see [`Band`]).
pub(crate) const CHUNK: usize = 32;
/// Longest sequence scored densely: up to here one `T × T` matrix costs less than the slicing in
/// training and batched prediction (docs/benchmarks.md), and training with `K_max = 100` never
/// slices.
const DENSE_MAX: usize = 128;

/// Which keys each query may attend (`action.rs` documents the window), laid out so that
/// attention costs `O(T · window)` rather than `O(T²)`: queries go in chunks of `CHUNK`, and
/// chunk `c` scores only the `back + CHUNK + ahead` keys around it — its own block of `CHUNK`
/// steps, the last `back` of the block before and the first `ahead` of the block after, cut out
/// with slices (no gather). Sequences up to `DENSE_MAX` steps, and reaches beyond `CHUNK`, take
/// the dense path (one `T × T` score matrix).
#[derive(Clone, Debug)]
pub struct Band {
    /// `[B, 1, queries, keys]`: `queries = chunks · CHUNK` and `keys = back + CHUNK + ahead` on
    /// the banded path (key slot `s` of chunk `c` is step `c · CHUNK + s − back`), `T × T` on the
    /// dense path.
    pub(crate) allowed: Tensor<4, Bool>,
    /// Banded path: the number of chunks.
    pub(crate) chunks: Option<usize>,
    /// Keys before and after each query ([`crate::config::ActionEncoderConfig::reach`]).
    back: usize,
    ahead: usize,
}

impl Band {
    /// For `lengths` real steps padded to `steps`, each query seeing `back` keys before it and
    /// `ahead` after it.
    pub fn new(
        lengths: &[usize],
        steps: usize,
        (back, ahead): (usize, usize),
        device: &Device,
    ) -> Self {
        let b = lengths.len();
        let sees = |i: usize, j: usize, len: usize| j < len && j + back >= i && j <= i + ahead;
        if steps <= DENSE_MAX || back.max(ahead) > CHUNK {
            let mut m = Vec::with_capacity(b * steps * steps);
            for &len in lengths {
                for i in 0..steps {
                    m.extend((0..steps).map(|j| sees(i, j, len)));
                }
            }
            let allowed = Tensor::from_data(TensorData::new(m, [b, 1, steps, steps]), device);
            return Self {
                allowed,
                chunks: None,
                back,
                ahead,
            };
        }
        let chunks = steps.div_ceil(CHUNK);
        let keys = CHUNK + back + ahead;
        let mut m = Vec::with_capacity(b * chunks * CHUNK * keys);
        for &len in lengths {
            for i in 0..chunks * CHUNK {
                let first = (i / CHUNK) * CHUNK;
                m.extend((0..keys).map(|s| {
                    let j = (first + s).checked_sub(back);
                    j.is_some_and(|j| sees(i, j, len))
                }));
            }
        }
        let allowed = Tensor::from_data(TensorData::new(m, [b, 1, chunks * CHUNK, keys]), device);
        Self {
            allowed,
            chunks: Some(chunks),
            back,
            ahead,
        }
    }

    /// `x: [B, H, T, dh]` → `[B, H · chunks, back + CHUNK + ahead, dh]`, the keys (or values) of
    /// each query chunk: the last `back` steps of the block before, the block, the first `ahead`
    /// of the block after (zeros beyond the sequence).
    pub(crate) fn windows(&self, x: Tensor<4>, chunks: usize) -> Tensor<4> {
        let [b, h, t, dh] = x.dims();
        let device = x.device();
        let zeros = |len| Tensor::zeros([b, h, len, dh], &device);
        // Blocks 0 and chunks + 1 are padding, so every chunk has a block on each side.
        let blocks = Tensor::cat(vec![zeros(CHUNK), x, zeros((chunks + 1) * CHUNK - t)], 2)
            .reshape([b, h, chunks + 2, CHUNK, dh]);
        let (back, ahead) = (self.back, self.ahead);
        let mut parts = Vec::with_capacity(3);
        if back > 0 {
            parts.push(
                blocks
                    .clone()
                    .narrow(2, 0, chunks)
                    .narrow(3, CHUNK - back, back),
            );
        }
        parts.push(blocks.clone().narrow(2, 1, chunks));
        if ahead > 0 {
            parts.push(blocks.narrow(2, 2, chunks).narrow(3, 0, ahead));
        }
        Tensor::cat(parts, 3).reshape([b, h * chunks, back + CHUNK + ahead, dh])
    }
}
