//! The element-wise activations of `D`, `g` and ADM in one pass (burn's ops off inference).

use burn::tensor::Tensor;
use burn::tensor::activation;

use super::kernel::{exp, map};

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
