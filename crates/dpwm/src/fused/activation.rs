//! The element-wise activations of `E`, `D` and `g` in one pass (burn's ops off inference).

use burn::nn::GroupNorm;
use burn::tensor::Tensor;
use burn::tensor::activation;

use super::kernel::{exp, lane_sum, map, on_cpu_inference, wide};

/// `SiLU(GroupNorm(x))` on `[B, C, H, W]`: every block of `E` and `D` (App. `app:hyper`).
pub fn group_norm_silu(norm: &GroupNorm, x: Tensor<4>) -> Tensor<4> {
    let device = x.device();
    if !on_cpu_inference(&device) || !norm.affine {
        return activation::silu(norm.forward(x));
    }
    let [_, c, h, w] = x.dims();
    let param = |p: &Option<burn::module::Param<Tensor<1>>>| -> Vec<f32> {
        let data = p.as_ref().map(|p| p.val().into_data());
        data.and_then(|d| d.try_into_vec().ok()).unwrap_or_default()
    };
    let (gamma, beta) = (param(&norm.gamma), param(&norm.beta));
    let (groups, plane) = (norm.num_groups, h * w);
    let mut data = x.into_data();
    let v = data.as_mut_slice::<f32>().expect("float tensors are f32");
    let per_group = c / groups * plane;
    wide(
        #[inline(always)]
        || {
            for (i, group) in v.chunks_exact_mut(per_group).enumerate() {
                let n = group.len() as f64;
                let mean = lane_sum(group, |x| x) / n;
                let var = lane_sum(group, |x| (x - mean) * (x - mean)) / n;
                let inv = (1.0 / (var + norm.epsilon).sqrt()) as f32;
                let mean = mean as f32;
                let first = (i % groups) * (c / groups);
                for (j, channel) in group.chunks_exact_mut(plane).enumerate() {
                    let scale = gamma[first + j] * inv;
                    let shift = beta[first + j];
                    for x in channel.iter_mut() {
                        let y = (*x - mean) * scale + shift;
                        *x = y / (1.0 + exp(-y));
                    }
                }
            }
        },
    );
    Tensor::from_data(data, &device)
}

/// `SiLU(x) = x / (1 + e^{−x})`, `g`'s activation (Sec. 2.3): one pass instead of burn-flex's
/// scalar `expf` (docs/benchmarks.md measures it).
pub fn silu<const D: usize>(x: Tensor<D>) -> Tensor<D> {
    map(x, activation::silu, |x| x / (1.0 + exp(-x)))
}

/// `tanh(x)`, the GRU's candidate state (ADM): `libm`'s, the same bits on every target.
pub fn tanh<const D: usize>(x: Tensor<D>) -> Tensor<D> {
    map(x, Tensor::tanh, libm::tanhf)
}

/// `σ(x) = 1 / (1 + e^{−x})`: the decoder's last activation, ADM's gates, the residual gate.
pub fn sigmoid<const D: usize>(x: Tensor<D>) -> Tensor<D> {
    map(x, activation::sigmoid, |x| 1.0 / (1.0 + exp(-x)))
}
