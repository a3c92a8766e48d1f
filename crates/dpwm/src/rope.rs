//! RoPE, the rotary position code of `φ`'s queries and keys (Sec. 2.3; `action.rs` documents
//! the form): the tables, and their rotation on the tensor path.

use burn::tensor::{Device, Tensor, TensorData};

/// RoPE's rotation (module docs) for positions `offset..offset + T` and head size `d`: the cos
/// and sin tables, `[1, 1, T, d]`, built once per forward pass and shared by every layer.
pub struct Rope {
    cos: Tensor<4>,
    sin: Tensor<4>,
}

/// RoPE's `cos` and `sin` for positions `offset..offset + steps` and head size `d`, `[steps, d]`
/// row-major (dims `i` and `i + d / 2` share a frequency); `libm`'s `pow` and `sin`/`cos`, the
/// same bits on every target.
pub fn rope_tables(steps: usize, d: usize, offset: usize, theta: f32) -> (Vec<f32>, Vec<f32>) {
    let freqs: Vec<f32> = (0..d / 2)
        .map(|i| libm::powf(theta, -2.0 * i as f32 / d as f32))
        .collect();
    let (mut cos, mut sin) = (Vec::with_capacity(steps * d), Vec::with_capacity(steps * d));
    for p in offset..offset + steps {
        let (s, c): (Vec<f32>, Vec<f32>) =
            freqs.iter().map(|f| libm::sincosf(p as f32 * f)).unzip();
        for _ in 0..2 {
            cos.extend_from_slice(&c);
            sin.extend_from_slice(&s);
        }
    }
    (cos, sin)
}

impl Rope {
    pub fn new(steps: usize, d: usize, offset: usize, theta: f32, device: &Device) -> Self {
        let (cos, sin) = rope_tables(steps, d, offset, theta);
        let table = |v| Tensor::<2>::from_data(TensorData::new(v, [steps, d]), device);
        Self {
            cos: table(cos).unsqueeze(),
            sin: table(sin).unsqueeze(),
        }
    }

    /// Rotates `x: [B, H, T, d]`.
    pub fn apply(&self, x: Tensor<4>) -> Tensor<4> {
        let half = x.dims()[3] / 2;
        let x1 = x.clone().narrow(3, 0, half);
        let x2 = x.clone().narrow(3, half, half);
        let rotated = Tensor::cat(vec![x2.neg(), x1], 3);
        x * self.cos.clone() + rotated * self.sin.clone()
    }
}
