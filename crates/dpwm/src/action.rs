//! `φ`, the action-sequence encoder (paper Sec. 2.3, "Action sequence encoder"; Tab.
//! `tab:hparams`): tokens → non-causal local-attention Transformer with RoPE → masked mean pool.
//!
//! Choices the paper leaves open, fixed here:
//! - **Window**: token `i` attends to key `j` iff `|i − j| ≤ window / 2` and `j` is a real
//!   (unpadded) step; with the paper's window 20 that is 10 steps back, itself, 10 ahead (≤ 21 keys).
//!   Long sequences score only the keys near each query chunk ([`Band`]): cost linear in `K`.
//! - **Pre-norm** layers (`x + Attn(LN(x))`, `x + FFN(LN(x))`) and a final LayerNorm before pooling.
//! - **RoPE** in the "rotate-half" form (GPT-NeoX / Hugging Face LLaMA): dims `[0, d/2)` pair with
//!   `[d/2, d)`, frequencies `θ^(−2i/d)` with `θ = 10000`, on queries and keys of every head.
//! - **Dropout** 0.1 on attention probabilities, the FFN hidden layer and both residual branches
//!   (as PyTorch's `TransformerEncoderLayer`); only active on an autodiff (training) device.

use burn::module::Module;
use burn::nn::{
    Dropout, DropoutConfig, Embedding, EmbeddingConfig, LayerNorm, LayerNormConfig, Linear,
    LinearConfig,
};
use burn::tensor::activation::{gelu, softmax};
use burn::tensor::{Bool, Device, Int, Tensor, TensorData};

use crate::config::{ActionEncoderConfig, ActionSpace};
use crate::input::{ActionBatch, ActionValues};

/// Applies RoPE to `x: [B, H, T, d]` at positions `offset..offset + T`.
pub fn rope(x: Tensor<4>, offset: usize, theta: f32) -> Tensor<4> {
    let [_, _, t, d] = x.dims();
    let half = d / 2;
    let mut cos = Vec::with_capacity(t * d);
    let mut sin = Vec::with_capacity(t * d);
    for p in offset..offset + t {
        for i in 0..d {
            let freq = theta.powf(-2.0 * (i % half) as f32 / d as f32);
            let angle = p as f32 * freq;
            cos.push(angle.cos());
            sin.push(angle.sin());
        }
    }
    let device = x.device();
    let cos = Tensor::<2>::from_data(TensorData::new(cos, [t, d]), &device).unsqueeze::<4>();
    let sin = Tensor::<2>::from_data(TensorData::new(sin, [t, d]), &device).unsqueeze::<4>();
    let x1 = x.clone().narrow(3, 0, half);
    let x2 = x.clone().narrow(3, half, half);
    let rotated = Tensor::cat(vec![x2.neg(), x1], 3);
    x * cos + rotated * sin
}

/// Query chunk length of the banded attention path (see [`Band`]).
const CHUNK: usize = 32;

/// Which keys each query may attend (see the module docs), laid out so that attention costs
/// `O(T · window)` rather than `O(T²)`: queries go in chunks of `CHUNK`, and chunk `c` scores
/// only the `CHUNK + window` keys around it, gathered from the sequence padded by `window / 2`
/// on each side. Sequences up to `2 · CHUNK` steps take the dense path (one `T × T` score matrix).
#[derive(Clone)]
pub struct Band {
    /// `[B, 1, queries, keys]`: `queries = chunks · CHUNK` and `keys = CHUNK + window` on the
    /// banded path, `T × T` on the dense path.
    allowed: Tensor<4, Bool>,
    /// Banded path: `(chunks, positions)`, the `chunks · keys` key positions in the padded sequence.
    gather: Option<(usize, Tensor<1, Int>)>,
    half: usize,
}

impl Band {
    pub fn new(lengths: &[usize], steps: usize, window: usize, device: &Device) -> Self {
        let half = window / 2;
        let b = lengths.len();
        if steps <= 2 * CHUNK {
            let mut m = Vec::with_capacity(b * steps * steps);
            for &len in lengths {
                for i in 0..steps {
                    m.extend((0..steps).map(|j| j < len && i.abs_diff(j) <= half));
                }
            }
            let allowed = Tensor::from_data(TensorData::new(m, [b, 1, steps, steps]), device);
            return Self {
                allowed,
                gather: None,
                half,
            };
        }
        let chunks = steps.div_ceil(CHUNK);
        let keys = CHUNK + 2 * half;
        let mut m = Vec::with_capacity(b * chunks * CHUNK * keys);
        for &len in lengths {
            for i in 0..chunks * CHUNK {
                let first = (i / CHUNK) * CHUNK; // key slot s is position first + s − half
                m.extend((0..keys).map(|s| {
                    let j = (first + s).checked_sub(half);
                    j.is_some_and(|j| j < len && i.abs_diff(j) <= half)
                }));
            }
        }
        let allowed = Tensor::from_data(TensorData::new(m, [b, 1, chunks * CHUNK, keys]), device);
        let positions: Vec<i64> = (0..chunks)
            .flat_map(|c| (0..keys).map(move |s| (c * CHUNK + s) as i64))
            .collect();
        let positions = Tensor::from_data(TensorData::new(positions, [chunks * keys]), device);
        Self {
            allowed,
            gather: Some((chunks, positions)),
            half,
        }
    }
}

/// Multi-head self-attention restricted to the local window (see the module docs).
#[derive(Module, Debug)]
pub struct LocalAttention {
    pub q_proj: Linear,
    pub k_proj: Linear,
    pub v_proj: Linear,
    pub out_proj: Linear,
    pub dropout: Dropout,
    pub heads: usize,
    pub rope_theta: f32,
}

impl LocalAttention {
    /// `x: [B, T, D]` → `[B, T, D]`.
    pub fn forward(&self, x: Tensor<3>, band: &Band) -> Tensor<3> {
        let [b, t, d] = x.dims();
        let (h, dh) = (self.heads, d / self.heads);
        let split = |y: Tensor<3>| y.reshape([b, t, h, dh]).swap_dims(1, 2); // (B, H, T, dh)
        let q = rope(split(self.q_proj.forward(x.clone())), 0, self.rope_theta);
        let k = rope(split(self.k_proj.forward(x.clone())), 0, self.rope_theta);
        let v = split(self.v_proj.forward(x));
        let y = match &band.gather {
            None => self.attend(q, k, v, &band.allowed),
            Some((chunks, positions)) => {
                let (n, keys) = (chunks * CHUNK, CHUNK + 2 * band.half);
                let device = q.device();
                let pad = |x: Tensor<4>, before: usize, after: usize| {
                    let zeros = |len| Tensor::zeros([b, h, len, dh], &device);
                    Tensor::cat(vec![zeros(before), x, zeros(after)], 2)
                };
                let windows = |x: Tensor<4>| {
                    pad(x, band.half, n - t + band.half)
                        .select(2, positions.clone())
                        .reshape([b, h * chunks, keys, dh])
                };
                let q = pad(q, 0, n - t).reshape([b, h * chunks, CHUNK, dh]);
                let y = self.attend(q, windows(k), windows(v), &band.allowed);
                y.reshape([b, h, n, dh]).narrow(2, 0, t)
            }
        };
        self.out_proj.forward(y.swap_dims(1, 2).reshape([b, t, d]))
    }

    /// Softmax attention of `q: [B, G, Q, dh]` over `k, v: [B, G, S, dh]`; `allowed` is
    /// `[B, 1, G·Q / H, S]` (the heads `H` are the outer part of `G`).
    fn attend(
        &self,
        q: Tensor<4>,
        k: Tensor<4>,
        v: Tensor<4>,
        allowed: &Tensor<4, Bool>,
    ) -> Tensor<4> {
        let [b, g, nq, dh] = q.dims();
        let s = k.dims()[2];
        let scores = q.matmul(k.swap_dims(2, 3)) / (dh as f64).sqrt();
        let rows = allowed.dims()[2];
        let scores = scores.reshape([b, g * nq / rows, rows, s]).mask_fill(
            allowed
                .clone()
                .bool_not()
                .expand([b, g * nq / rows, rows, s]),
            -1.0e9,
        );
        let probs = self
            .dropout
            .forward(softmax(scores, 3))
            .reshape([b, g, nq, s]);
        probs.matmul(v)
    }
}

/// Position-wise FFN: Linear → GELU (exact, erf) → dropout → Linear.
#[derive(Module, Debug)]
pub struct FeedForward {
    pub fc1: Linear,
    pub fc2: Linear,
    pub dropout: Dropout,
}

/// One pre-norm Transformer encoder layer.
#[derive(Module, Debug)]
pub struct EncoderLayer {
    pub norm1: LayerNorm,
    pub attn: LocalAttention,
    pub norm2: LayerNorm,
    pub ffn: FeedForward,
    pub dropout: Dropout,
}

impl EncoderLayer {
    fn new(c: &ActionEncoderConfig, device: &Device) -> Self {
        let d = c.d_model;
        let lin = |i, o| LinearConfig::new(i, o).init(device);
        let drop = || DropoutConfig::new(c.dropout).init();
        Self {
            norm1: LayerNormConfig::new(d).init(device),
            attn: LocalAttention {
                q_proj: lin(d, d),
                k_proj: lin(d, d),
                v_proj: lin(d, d),
                out_proj: lin(d, d),
                dropout: drop(),
                heads: c.heads,
                rope_theta: c.rope_theta,
            },
            norm2: LayerNormConfig::new(d).init(device),
            ffn: FeedForward {
                fc1: lin(d, d * c.ffn_mult),
                fc2: lin(d * c.ffn_mult, d),
                dropout: drop(),
            },
            dropout: drop(),
        }
    }

    fn forward(&self, x: Tensor<3>, band: &Band) -> Tensor<3> {
        let x = x.clone()
            + self
                .dropout
                .forward(self.attn.forward(self.norm1.forward(x), band));
        let h = self.norm2.forward(x.clone());
        let h = self
            .ffn
            .fc2
            .forward(self.ffn.dropout.forward(gelu(self.ffn.fc1.forward(h))));
        x + self.dropout.forward(h)
    }
}

/// `z_a = φ(a_{t:t+K−1})`.
#[derive(Module, Debug)]
pub struct ActionEncoder {
    /// Continuous actions: Linear projection to tokens.
    pub proj: Option<Linear>,
    /// Discrete actions: embedding lookup.
    pub embed: Option<Embedding>,
    pub layers: Vec<EncoderLayer>,
    pub norm: LayerNorm,
    pub window: usize,
}

impl ActionEncoder {
    pub fn new(c: &ActionEncoderConfig, space: ActionSpace, device: &Device) -> Self {
        let (proj, embed) = match space {
            ActionSpace::Continuous { dim } => {
                (Some(LinearConfig::new(dim, c.d_model).init(device)), None)
            }
            ActionSpace::Discrete { n } => {
                (None, Some(EmbeddingConfig::new(n, c.d_model).init(device)))
            }
        };
        Self {
            proj,
            embed,
            layers: (0..c.layers)
                .map(|_| EncoderLayer::new(c, device))
                .collect(),
            norm: LayerNormConfig::new(c.d_model).init(device),
            window: c.window,
        }
    }

    /// `[B, T, D]` final-layer tokens (after the final LayerNorm), before pooling.
    pub fn tokens(&self, actions: &ActionBatch) -> Tensor<3> {
        let mut x = match (&actions.values, &self.proj, &self.embed) {
            (ActionValues::Continuous(a), Some(proj), _) => proj.forward(a.clone()),
            (ActionValues::Discrete(a), _, Some(embed)) => embed.forward(a.clone()),
            _ => panic!("action kind does not match the encoder; ActionBatch::check guards this"),
        };
        let band = Band::new(
            &actions.lengths,
            actions.steps(),
            self.window,
            &actions.device(),
        );
        for layer in &self.layers {
            x = layer.forward(x, &band);
        }
        self.norm.forward(x)
    }

    /// `[B, D]`: the mean of the tokens of the real steps.
    pub fn forward(&self, actions: &ActionBatch) -> Tensor<2> {
        let tokens = self.tokens(actions);
        let mask = actions.mask().float().unsqueeze_dim::<3>(2); // (B, T, 1)
        let lengths = mask.clone().sum_dim(1); // (B, 1, 1)
        (tokens * mask).sum_dim(1).div(lengths).squeeze_dim::<2>(1)
    }
}
