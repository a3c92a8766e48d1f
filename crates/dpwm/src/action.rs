//! `φ`, the action-sequence encoder (paper Sec. 2.3, "Action sequence encoder"; Tab.
//! `tab:hparams`): tokens → non-causal local-attention Transformer with RoPE → masked mean pool.
//!
//! Choices the paper leaves open, fixed here:
//! - **Window**: token `i` attends to key `j` iff `|i − j| ≤ window / 2` and `j` is a real
//!   (unpadded) step; with the paper's window 20 that is 10 steps back, itself, 10 ahead (≤ 21 keys).
//!   Beyond the paper, `causal` makes it `i − window ≤ j ≤ i` (as many keys, none ahead), so the
//!   tokens of a prefix do not depend on the steps after it ([`ActionEncoder::prefix_codes`]).
//!   [`fused::local_attention`] scores only the keys near each query: cost linear in `K`
//!   (on burn-flex on the real steps packed without padding, [`fused::Rows`]).
//! - **Pre-norm** layers (`x + Attn(LN(x))`, `x + FFN(LN(x))`) and a final LayerNorm before pooling.
//! - **RoPE** in the "rotate-half" form (GPT-NeoX / Hugging Face LLaMA): dims `[0, d/2)` pair with
//!   `[d/2, d)`, frequencies `θ^(−2i/d)` with `θ = 10000`, on queries and keys of every head.
//! - **Dropout** 0.1 on attention probabilities, the FFN hidden layer and both residual branches
//!   (as PyTorch's `TransformerEncoderLayer`); only active in a training pass (`dropout::training`).
//!
//! Beyond the paper (off by default): the mean pool tells `K` apart only through the window's
//! boundary tokens, so `horizon_code > 0` appends a fixed code of `ln K` to `z_a`
//! ([`horizon_code`]); and the mean weighs each step `1 / K`, so the actions just before the
//! predicted state (the ones a forgetful system's state depends on) fade as `K` grows:
//! `last_token` appends the final real step's token, which sees the last `window / 2 · layers`
//! steps.

use burn::module::Module;
use burn::nn::{Embedding, EmbeddingConfig, LayerNorm, LayerNormConfig, Linear, LinearConfig};
use burn::tensor::{Device, Tensor, TensorData};

use crate::config::{ActionEncoderConfig, ActionSpace};
use crate::dropout::Dropout;
use crate::fused::{self, Rope, Rows, Window, pool};
use crate::input::{ActionBatch, ActionValues};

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

/// What every layer's attention shares in one forward pass: the window of keys and RoPE's
/// rotation, built once for the rows `rows` lays out (every layer has the config's heads,
/// window, `θ` and dropout).
pub struct Span {
    window: Window,
    rope: Rope,
}

impl Span {
    /// For the samples `rows` lays out, attended by `attn` with `reach` keys before and after
    /// each query.
    pub fn new(rows: &Rows, reach: (usize, usize), attn: &LocalAttention, device: &Device) -> Self {
        let dh = attn.q_proj.weight.dims()[1] / attn.heads;
        Self {
            window: Window::new(rows, attn.heads, reach, attn.dropout.prob, device),
            rope: Rope::new(rows, dh, attn.rope_theta, device),
        }
    }
}

impl LocalAttention {
    /// `x: [R, D]` → `[R, D]`: queries and keys rotated by RoPE, softmax attention over each
    /// query's window, the output projection.
    pub fn forward(&self, x: Tensor<2>, span: &Span) -> Tensor<2> {
        let q = fused::rope(fused::linear(&self.q_proj, x.clone()), &span.rope);
        let k = fused::rope(fused::linear(&self.k_proj, x.clone()), &span.rope);
        let v = fused::linear(&self.v_proj, x);
        let y = fused::local_attention(q, k, v, &span.window);
        fused::linear(&self.out_proj, y)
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
        let drop = || Dropout::new(c.dropout);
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

    fn forward(&self, x: Tensor<2>, span: &Span) -> Tensor<2> {
        let h = self
            .attn
            .forward(fused::layer_norm(&self.norm1, x.clone()), span);
        let x = fused::add_dropout(x, h, self.dropout.prob);
        let h = fused::layer_norm(&self.norm2, x.clone());
        let h = fused::gelu_dropout(fused::linear(&self.ffn.fc1, h), self.ffn.dropout.prob);
        fused::add_dropout(x, fused::linear(&self.ffn.fc2, h), self.dropout.prob)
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
    /// Keys each token sees before and after itself ([`ActionEncoderConfig::reach`]).
    pub reach: (usize, usize),
    /// Width of the horizon code appended to `z_a` (0: none, the paper's φ).
    pub horizon_code: usize,
    /// Append the last real step's token to the mean (false: the paper's φ).
    pub last_token: bool,
}

/// The horizon code of each sample, `[B, n]`: `sin(ω_i ln K)` and `cos(ω_i ln K)` for the `n / 2`
/// frequencies `ω_i = 2^i / 4` (the slowest turns 1.7 rad over `K = 1..1000`, so no two horizons
/// of a prediction share a code). `libm`'s `ln`, `sin` and `cos`: the same bits on every target.
pub fn horizon_code(lengths: &[usize], n: usize, device: &Device) -> Tensor<2> {
    let mut v = Vec::with_capacity(lengths.len() * n);
    for &k in lengths {
        let u = libm::logf(k as f32);
        for i in 0..n / 2 {
            let (s, c) = libm::sincosf(u * (1u32 << i) as f32 / 4.0);
            v.extend([s, c]);
        }
    }
    Tensor::from_data(TensorData::new(v, [lengths.len(), n]), device)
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
            reach: c.reach(),
            horizon_code: c.horizon_code,
            last_token: c.last_token,
        }
    }

    /// `[B, T, D]` final-layer tokens (after the final LayerNorm), before pooling (padded
    /// steps: unspecified).
    pub fn tokens(&self, actions: &ActionBatch) -> Tensor<3> {
        let (x, rows) = self.token_rows(actions);
        let d = x.dims()[1];
        let x = match rows.packed {
            true => x.select(0, rows.padded(&actions.device())),
            false => x,
        };
        x.reshape([rows.lengths.len(), rows.steps, d])
    }

    /// The final tokens, `[R, D]`, as [`Rows`] lays them out.
    fn token_rows(&self, actions: &ActionBatch) -> (Tensor<2>, Rows) {
        let device = actions.device();
        let rows = Rows::new(&actions.lengths, actions.steps(), &device);
        let n = rows.lengths.len() * rows.steps;
        let real = || rows.packed.then(|| rows.padded_real(&device));
        let mut x = match (&actions.values, &self.proj, &self.embed) {
            (ActionValues::Continuous(a), Some(proj), _) => {
                let a = a.clone().reshape([n, a.dims()[2]]);
                let a = real().map_or(a.clone(), |i| a.select(0, i));
                fused::linear(proj, a)
            }
            (ActionValues::Discrete(a), _, Some(embed)) => {
                let a = a.clone().reshape([n]);
                let a = real().map_or(a.clone(), |i| a.select(0, i));
                let r = a.dims()[0];
                embed
                    .forward(a.reshape([1, r]))
                    .reshape([r, self.norm.gamma.dims()[0]])
            }
            _ => panic!("action kind does not match the encoder; ActionBatch::check guards this"),
        };
        if let Some(first) = self.layers.first() {
            let span = Span::new(&rows, self.reach, &first.attn, &device);
            for layer in &self.layers {
                x = layer.forward(x, &span);
            }
        }
        (fused::layer_norm(&self.norm, x), rows)
    }

    /// `[B, D]`: the mean of the tokens of the real steps (then, if on, the last real step's
    /// token and the horizon code: `[B, z_width]`, [`ActionEncoderConfig::z_width`]).
    pub fn forward(&self, actions: &ActionBatch) -> Tensor<2> {
        let (tokens, rows) = self.token_rows(actions);
        let mean = pool(tokens.clone(), &rows, &actions.lengths, mean_weight);
        let last = (self.last_token).then(|| pool(tokens, &rows, &actions.lengths, last_weight));
        self.code(mean, last, &actions.lengths)
    }

    /// `z_a` of `P = horizons.len() / B` prefixes of each sample from one pass over the whole
    /// sequences, `[B · P, z_width]` in [`ActionBatch::prefixes_of`]'s order. Only a `causal` φ
    /// gives what [`Self::forward`] gives on those prefixes (its tokens do not see ahead).
    pub fn prefix_codes(&self, actions: &ActionBatch, horizons: &[usize]) -> Tensor<2> {
        let (tokens, rows) = self.token_rows(actions);
        let mean = pool(tokens.clone(), &rows, horizons, mean_weight);
        let last = (self.last_token).then(|| pool(tokens, &rows, horizons, last_weight));
        self.code(mean, last, horizons)
    }

    /// `[mean, last, code(K)]`, each row's `z_a`.
    fn code(&self, mean: Tensor<2>, last: Option<Tensor<2>>, horizons: &[usize]) -> Tensor<2> {
        let device = mean.device();
        let mut z = vec![mean];
        z.extend(last);
        if self.horizon_code > 0 {
            z.push(horizon_code(horizons, self.horizon_code, &device));
        }
        Tensor::cat(z, 1)
    }
}

/// The mean over the first `k` steps.
fn mean_weight(k: usize, i: usize) -> f32 {
    if i < k { 1.0 / k as f32 } else { 0.0 }
}

/// Step `k − 1` alone.
fn last_weight(k: usize, i: usize) -> f32 {
    (i + 1 == k) as u8 as f32
}
