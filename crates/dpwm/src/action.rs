//! `φ`, the action-sequence encoder (paper Sec. 2.3, "Action sequence encoder"; Tab.
//! `tab:hparams`): tokens → non-causal local-attention Transformer with RoPE → masked mean pool.
//!
//! Choices the paper leaves open, fixed here:
//! - **Window**: token `i` attends to key `j` iff `|i − j| ≤ window / 2` and `j` is a real
//!   (unpadded) step; with the paper's window 20 that is 10 steps back, itself, 10 ahead (≤ 21 keys).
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
use burn::tensor::{Bool, Device, Tensor, TensorData};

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
    /// `x: [B, T, D]`, `allowed: [B, 1, T, T]` (query, key) → `[B, T, D]`.
    pub fn forward(&self, x: Tensor<3>, allowed: Tensor<4, Bool>) -> Tensor<3> {
        let [b, t, d] = x.dims();
        let dh = d / self.heads;
        let split = |y: Tensor<3>| y.reshape([b, t, self.heads, dh]).swap_dims(1, 2); // (B, H, T, dh)
        let q = rope(split(self.q_proj.forward(x.clone())), 0, self.rope_theta);
        let k = rope(split(self.k_proj.forward(x.clone())), 0, self.rope_theta);
        let v = split(self.v_proj.forward(x));
        let scores = q.matmul(k.swap_dims(2, 3)) / (dh as f64).sqrt(); // (B, H, T, T)
        let scores = scores.mask_fill(allowed.bool_not().expand([b, self.heads, t, t]), -1.0e9);
        let probs = self.dropout.forward(softmax(scores, 3));
        let y = probs.matmul(v).swap_dims(1, 2).reshape([b, t, d]);
        self.out_proj.forward(y)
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

    fn forward(&self, x: Tensor<3>, allowed: Tensor<4, Bool>) -> Tensor<3> {
        let x = x.clone()
            + self
                .dropout
                .forward(self.attn.forward(self.norm1.forward(x), allowed));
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
        let allowed = self.allowed(actions);
        for layer in &self.layers {
            x = layer.forward(x, allowed.clone());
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

    /// `[B, 1, T, T]`: query `i` may attend key `j` (see the module docs).
    fn allowed(&self, actions: &ActionBatch) -> Tensor<4, Bool> {
        let t = actions.steps();
        let half = self.window / 2;
        let mut m = Vec::with_capacity(actions.batch_size() * t * t);
        for &len in &actions.lengths {
            for i in 0..t {
                m.extend((0..t).map(|j| j < len && i.abs_diff(j) <= half));
            }
        }
        Tensor::from_data(
            TensorData::new(m, [actions.batch_size(), 1, t, t]),
            &actions.device(),
        )
    }
}
