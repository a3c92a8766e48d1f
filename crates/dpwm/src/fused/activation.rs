//! The element-wise activations of `D`, `g` and ADM in one pass (burn's ops off burn-flex), and
//! the sigmoid with its own backward for training on burn-flex (the decoder's last activation:
//! one value per pixel of every predicted frame).

use burn::backend::flex::{Flex, FlexTensor};
use burn::backend::tensor::FloatTensor;
use burn::backend::{Backend, DType, Dispatch, backend_extension};
use burn::tensor::Tensor;
use burn::tensor::activation;

use super::kernel::{contiguous, exp, map, on_cpu_training, tensor, values, wide};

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
    if on_cpu_training(&x.device()) && x.dtype() == DType::F32 {
        return Tensor::from_dispatch(<Dispatch as SigmoidOps>::one_pass_sigmoid(
            x.into_dispatch(),
        ));
    }
    map(x, activation::sigmoid, logistic)
}

#[inline(always)]
fn logistic(x: f32) -> f32 {
    1.0 / (1.0 + exp(-x))
}

/// The sigmoid as a backend operation (flex, and autodiff with feature `autodiff`):
/// `dx = dy · σ(x)(1 − σ(x))` from the saved output.
#[backend_extension(Flex, Autodiff: cfg(feature = "autodiff"))]
pub trait SigmoidOps: Backend {
    fn one_pass_sigmoid(x: FloatTensor<Self>) -> FloatTensor<Self>;
}

/// The backward kernel: `dy · y(1 − y)`.
pub trait SigmoidKernels: SigmoidOps {
    fn one_pass_sigmoid_backward(
        y: FloatTensor<Self>,
        grad: FloatTensor<Self>,
    ) -> FloatTensor<Self>;
}

impl SigmoidOps for Flex {
    fn one_pass_sigmoid(x: FlexTensor) -> FlexTensor {
        let x = contiguous(x);
        let xs = values(&x);
        let mut y = vec![0.0f32; xs.len()];
        wide(
            #[inline(always)]
            || y.iter_mut().zip(xs).for_each(|(y, &x)| *y = logistic(x)),
        );
        tensor(y, x.layout().shape().clone())
    }
}

impl SigmoidKernels for Flex {
    fn one_pass_sigmoid_backward(y: FlexTensor, grad: FlexTensor) -> FlexTensor {
        let (y, mut grad) = (contiguous(y), contiguous(grad));
        let n = y.layout().num_elements();
        let (ys, gs) = (values(&y), &mut grad.storage_mut::<f32>()[..n]);
        wide(
            #[inline(always)]
            || {
                gs.iter_mut()
                    .zip(ys)
                    .for_each(|(g, &y)| *g *= y * (1.0 - y))
            },
        );
        grad
    }
}

#[cfg(feature = "autodiff")]
mod autodiff {
    use burn::backend::Autodiff;
    use burn::backend::autodiff::checkpoint::strategy::CheckpointStrategy;
    use burn::backend::tensor::FloatTensor;

    use super::super::backward::{Grads, record};
    use super::{SigmoidKernels, SigmoidOps};

    impl<B: SigmoidKernels, C: CheckpointStrategy> SigmoidOps for Autodiff<B, C> {
        fn one_pass_sigmoid(x: FloatTensor<Self>) -> FloatTensor<Self> {
            let (x, node) = x.into_parts();
            // Keeps the output.
            let grads: Grads<B, _, _, 1> =
                |(), y, grad, _| [Some(B::one_pass_sigmoid_backward(y, grad))];
            let tracked = |x| {
                let y = B::one_pass_sigmoid(x);
                (y.clone(), y)
            };
            record::<B, C, _, _, _, 1>([node], x, ((), grads), tracked, B::one_pass_sigmoid)
        }
    }
}
