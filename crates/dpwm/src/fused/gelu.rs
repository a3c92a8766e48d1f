//! `GELU(x) = x·Φ(x)` on burn-flex in one vectorized pass: the FFN of `φ` (Sec. 2.3), exact
//! (erf) as PyTorch's default.
//!
//! burn-flex takes `erf` from the scalar `libm::erff`, a measurable share of a step
//! (docs/benchmarks.md). Here [`cdf`] runs [`erfc`](super::kernel::erfc) and
//! [`exp`](super::kernel::exp), which the compiler vectorizes: at inference through this backend
//! extension, in training inside `dropped.rs`'s op (GELU and the FFN's dropout in one pass, with
//! its own backward from [`slope_at`]). Other backends run burn's `gelu`.

use burn::backend::flex::{Flex, FlexTensor};
use burn::backend::ops::ActivationOps;
use burn::backend::tensor::FloatTensor;
use burn::backend::{Backend, DType, Dispatch, backend_extension};
use burn::tensor::{Tensor, TensorData, activation};

use super::kernel::{contiguous, erfc, exp, on_cpu_inference, wide};

/// GELU as a backend operation on flex; the default body is burn's own op.
#[backend_extension(Flex)]
pub trait GeluOps: Backend {
    /// `GELU(x)`.
    fn exact_gelu(x: FloatTensor<Self>) -> FloatTensor<Self> {
        Self::gelu(x)
    }
}

/// `GELU(x)`: the flex kernel at inference, burn's op elsewhere (training on flex runs
/// [`super::gelu_dropout`]).
pub fn gelu<const D: usize>(x: Tensor<D>) -> Tensor<D> {
    if !on_cpu_inference(&x.device()) {
        return activation::gelu(x);
    }
    Tensor::from_dispatch(<Dispatch as GeluOps>::exact_gelu(x.into_dispatch()))
}

/// `Φ(x) = ½·erfc(−x/√2)`.
#[inline(always)]
pub(super) fn cdf(x: f32) -> f32 {
    0.5 * erfc(-x * std::f32::consts::FRAC_1_SQRT_2)
}

/// `dGELU/dx = Φ(x) + x·φ(x)`, `φ(x) = e^{−x²/2} / √(2π)`, from `Φ(x)` already computed (the
/// forward's, kept).
#[inline(always)]
pub(super) fn slope_at(x: f32, cdf: f32) -> f32 {
    const INV_SQRT_2PI: f32 = 0.398_942_3;
    cdf + x * INV_SQRT_2PI * exp(-0.5 * x * x)
}

impl GeluOps for Flex {
    fn exact_gelu(x: FlexTensor) -> FlexTensor {
        if x.dtype() != DType::F32 {
            return Flex::gelu(x);
        }
        let mut x = contiguous(x);
        let n = x.layout().num_elements();
        if let Some(xs) = x.try_storage_mut::<f32>() {
            // Nothing else holds `x`: in place.
            wide(
                #[inline(always)]
                || xs[..n].iter_mut().for_each(|x| *x *= cdf(*x)),
            );
            return x;
        }
        let xs = &x.storage::<f32>()[..n];
        let y: Vec<f32> = wide(
            #[inline(always)]
            || xs.iter().map(|&x| x * cdf(x)).collect(),
        );
        FlexTensor::from_data(TensorData::new(y, x.layout().shape().clone()))
    }
}
