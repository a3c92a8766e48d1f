//! `GELU(x) = x·Φ(x)` on burn-flex in one vectorized pass, forward and backward: the FFN of `φ`
//! (Sec. 2.3), exact (erf) as PyTorch's default.
//!
//! burn-flex takes `erf` from the scalar `libm::erff`, a measurable share of a training step
//! (docs/benchmarks.md). Here both directions are a burn backend extension: the flex kernels run
//! [`erfc`](super::kernel::erfc) and [`exp`](super::kernel::exp), which the
//! compiler vectorizes, and the autodiff wrapper records one node whose backward calls the flex
//! backward kernel on the saved input. Other backends run burn's `gelu`.

use burn::backend::flex::{Flex, FlexTensor};
use burn::backend::ops::ActivationOps;
use burn::backend::tensor::FloatTensor;
use burn::backend::{Backend, DType, Dispatch, backend_extension};
use burn::tensor::{Device, Tensor, TensorData, activation};

use super::kernel::{contiguous, erfc, exp, wide};

/// GELU as a backend operation: flex computes it here, autodiff (feature `autodiff`) adds the
/// backward pass; the default bodies are burn's own ops.
#[backend_extension(Flex, Autodiff: cfg(feature = "autodiff"))]
pub trait GeluOps: Backend {
    /// `GELU(x)`.
    fn exact_gelu(x: FloatTensor<Self>) -> FloatTensor<Self> {
        Self::gelu(x)
    }

    /// `grad · dGELU/dx = grad · (Φ(x) + x·φ(x))`.
    fn exact_gelu_backward(x: FloatTensor<Self>, grad: FloatTensor<Self>) -> FloatTensor<Self> {
        Self::gelu_backward(x, grad)
    }
}

/// `GELU(x)`: the flex kernels (with their backward on an autodiff device), burn's op elsewhere.
pub fn gelu<const D: usize>(x: Tensor<D>) -> Tensor<D> {
    let device = x.device();
    if device != Device::flex() || (device.is_autodiff() && !cfg!(feature = "autodiff")) {
        return activation::gelu(x);
    }
    Tensor::from_dispatch(<Dispatch as GeluOps>::exact_gelu(x.into_dispatch()))
}

/// `Φ(x) = ½·erfc(−x/√2)`.
#[inline(always)]
pub(super) fn cdf(x: f32) -> f32 {
    0.5 * erfc(-x * std::f32::consts::FRAC_1_SQRT_2)
}

/// `dGELU/dx = Φ(x) + x·φ(x)`, `φ(x) = e^{−x²/2} / √(2π)`.
#[inline(always)]
pub(super) fn slope(x: f32) -> f32 {
    const INV_SQRT_2PI: f32 = 0.398_942_3;
    cdf(x) + x * INV_SQRT_2PI * exp(-0.5 * x * x)
}

impl GeluOps for Flex {
    fn exact_gelu(x: FlexTensor) -> FlexTensor {
        if x.dtype() != DType::F32 {
            return Flex::gelu(x);
        }
        let mut x = contiguous(x);
        let n = x.layout().num_elements();
        if let Some(xs) = x.try_storage_mut::<f32>() {
            // Inference: nothing else holds `x`, so in place.
            wide(
                #[inline(always)]
                || xs[..n].iter_mut().for_each(|x| *x *= cdf(*x)),
            );
            return x;
        }
        // Training: the backward node keeps `x`.
        let xs = &x.storage::<f32>()[..n];
        let mut out = Vec::with_capacity(n);
        let ys = &mut out.spare_capacity_mut()[..n];
        wide(
            #[inline(always)]
            || {
                for (y, &x) in ys.iter_mut().zip(xs) {
                    y.write(x * cdf(x));
                }
            },
        );
        // SAFETY: the loop above wrote all `n` values.
        unsafe { out.set_len(n) };
        FlexTensor::from_data(TensorData::new(out, x.layout().shape().clone()))
    }

    fn exact_gelu_backward(x: FlexTensor, grad: FlexTensor) -> FlexTensor {
        let same = x.layout().shape() == grad.layout().shape();
        if x.dtype() != DType::F32 || grad.dtype() != DType::F32 || !same {
            return Flex::gelu_backward(x, grad);
        }
        let (x, mut grad) = (contiguous(x), contiguous(grad));
        let n = x.layout().num_elements();
        let xs = &x.storage::<f32>()[..n];
        let gs = &mut grad.storage_mut::<f32>()[..n];
        wide(
            #[inline(always)]
            || {
                for (g, &x) in gs.iter_mut().zip(xs) {
                    *g *= slope(x);
                }
            },
        );
        grad
    }
}

#[cfg(feature = "autodiff")]
mod autodiff {
    use burn::backend::Autodiff;
    use burn::backend::autodiff::checkpoint::base::Checkpointer;
    use burn::backend::autodiff::checkpoint::strategy::CheckpointStrategy;
    use burn::backend::autodiff::grads::Gradients;
    use burn::backend::autodiff::ops::{Backward, Ops, OpsKind, unary};
    use burn::backend::tensor::FloatTensor;

    use super::GeluOps;

    /// The backward node: keeps GELU's input, multiplies the incoming gradient by the slope.
    #[derive(Debug)]
    struct GeluBackward;

    impl<B: GeluOps> Backward<B, 1> for GeluBackward {
        type State = FloatTensor<B>;

        fn backward(self, ops: Ops<Self::State, 1>, grads: &mut Gradients, _: &mut Checkpointer) {
            let x = ops.state;
            unary::<B, _>(ops.parents, ops.node, grads, |grad| {
                B::exact_gelu_backward(x, grad)
            });
        }
    }

    impl<B: GeluOps, C: CheckpointStrategy> GeluOps for Autodiff<B, C> {
        fn exact_gelu(x: FloatTensor<Self>) -> FloatTensor<Self> {
            let (x, node) = x.into_parts();
            match GeluBackward.prepare::<C>([node]).compute_bound().stateful() {
                OpsKind::Tracked(prep) => prep.finish(x.clone(), B::exact_gelu(x)),
                OpsKind::UnTracked(prep) => prep.finish(B::exact_gelu(x)),
            }
        }
    }
}
