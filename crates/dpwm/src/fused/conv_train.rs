//! The convolutions of `E` and `D` for training on burn-flex: forward and backward as matrix
//! products around im2col, where burn-flex runs every gradient as a direct convolution loop.
//!
//! With `cols(x)` the im2col columns of `x` (row `(c, k_y, k_x)`, one column per output pixel)
//! and `W` flattened to `[C', C·k·k]`, a convolution is `y = W·cols(x) + b`, so
//! `dW = Σ_samples dy·cols(x)ᵀ`, `db = Σ dy` and `dx = col2im(Wᵀ·dy)`. The transposed
//! convolution of `D` (k = 4, stride 2, padding 1) is that convolution's adjoint: its forward is
//! [`conv_transpose2d`](super::conv_transpose2d)'s product and tap gather, and with `cols(dy)`
//! the columns of the output's gradient for the same k, stride and padding,
//! `dx = W·cols(dy)` (`W` as `[C, C'·16]`), `dW = Σ_samples x·cols(dy)ᵀ`. Every product is one
//! burn-flex `matmul` (gemm) over the batch; the input's columns are recomputed in the
//! backward rather than kept. Other backends run burn's convolutions.

use burn::backend::flex::{Flex, FlexTensor};
use burn::backend::ops::FloatTensorOps;
use burn::backend::tensor::FloatTensor;
use burn::backend::{Backend, backend_extension};
use burn::tensor::Shape;
use burn::tensor::ops::{ConvOptions, ConvTransposeOptions};

use super::columns::{im2col, output_row};
use super::kernel::{contiguous, lane_sum, tensor, values, wide};

/// The two convolutions as backend operations; autodiff (feature `autodiff`) adds the backward
/// passes; the default bodies are burn's own ops.
#[backend_extension(Flex, Autodiff: cfg(feature = "autodiff"))]
pub trait ConvOps: Backend {
    /// `conv2d(x, W) + b`, square kernel, dilation 1, one group.
    fn unfolded_conv2d(
        x: FloatTensor<Self>,
        weight: FloatTensor<Self>,
        bias: FloatTensor<Self>,
        stride: usize,
        padding: usize,
    ) -> FloatTensor<Self> {
        let options = ConvOptions::new([stride; 2], [padding; 2], [1, 1], 1);
        Self::conv2d(x, weight, Some(bias), options)
    }

    /// `conv_transpose2d(x, W) + b`, `W: [C, C', 4, 4]`, stride 2, padding 1.
    fn gathered_conv_transpose2d(
        x: FloatTensor<Self>,
        weight: FloatTensor<Self>,
        bias: FloatTensor<Self>,
    ) -> FloatTensor<Self> {
        let options = ConvTransposeOptions::new([2, 2], [1, 1], [0, 0], [1, 1], 1);
        Self::conv_transpose2d(x, weight, Some(bias), options)
    }
}

/// The kernels behind the autodiff ops: `[dx, dW, db]`, `dx` only where `input_grad`.
pub trait ConvKernels: ConvOps {
    fn unfolded_conv2d_backward(
        x: FloatTensor<Self>,
        weight: FloatTensor<Self>,
        grad: FloatTensor<Self>,
        stride: usize,
        padding: usize,
        input_grad: bool,
    ) -> (
        Option<FloatTensor<Self>>,
        FloatTensor<Self>,
        FloatTensor<Self>,
    );

    fn gathered_conv_transpose2d_backward(
        x: FloatTensor<Self>,
        weight: FloatTensor<Self>,
        grad: FloatTensor<Self>,
        input_grad: bool,
    ) -> (
        Option<FloatTensor<Self>>,
        FloatTensor<Self>,
        FloatTensor<Self>,
    );
}

impl ConvOps for Flex {
    fn unfolded_conv2d(
        x: FlexTensor,
        weight: FlexTensor,
        bias: FlexTensor,
        stride: usize,
        padding: usize,
    ) -> FlexTensor {
        let [b, c, _, _] = dims(&x);
        let [c_out, _, k, _] = dims(&weight);
        let (cols, [oh, ow]) = columns(x, k, stride, padding);
        let weight = weight.reshape(Shape::new([1, c_out, c * k * k]));
        let mut y = contiguous(Flex::float_matmul(weight, cols));
        add_bias(&mut y, &bias);
        y.reshape(Shape::new([b, c_out, oh, ow]))
    }

    fn gathered_conv_transpose2d(
        x: FlexTensor,
        weight: FlexTensor,
        bias: FlexTensor,
    ) -> FlexTensor {
        let [b, c, h, w] = dims(&x);
        let c_out = dims::<4>(&weight)[1];
        let plane = h * w;
        let weight = weight
            .reshape(Shape::new([1, c, c_out * 16]))
            .transpose(1, 2);
        let p = contiguous(Flex::float_matmul(
            weight,
            x.reshape(Shape::new([b, c, plane])),
        ));
        let p = values(&p);
        let bias = contiguous(bias);
        let bias = values(&bias);
        let mut out = vec![0f32; b * c_out * 4 * plane];
        let mut halves = vec![0f32; 2 * w];
        wide(
            #[inline(always)]
            || {
                let samples = out.chunks_exact_mut(c_out * 4 * plane);
                for (sample, p) in samples.zip(p.chunks_exact(c_out * 16 * plane)) {
                    for (co, dst) in sample.chunks_exact_mut(4 * plane).enumerate() {
                        let planes = &p[co * 16 * plane..][..16 * plane];
                        for (oy, line) in dst.chunks_exact_mut(2 * w).enumerate() {
                            output_row(line, planes, oy, [h, w], bias[co], &mut halves);
                        }
                    }
                }
            },
        );
        tensor(out, [b, c_out, 2 * h, 2 * w])
    }
}

impl ConvKernels for Flex {
    fn unfolded_conv2d_backward(
        x: FlexTensor,
        weight: FlexTensor,
        grad: FlexTensor,
        stride: usize,
        padding: usize,
        input_grad: bool,
    ) -> (Option<FlexTensor>, FlexTensor, FlexTensor) {
        let [b, c, h, w] = dims(&x);
        let [c_out, _, k, _] = dims(&weight);
        let grad = contiguous(grad);
        let bias_grad = channel_sums(&grad);
        let (cols, [oh, ow]) = columns(x, k, stride, padding);
        let grad = grad.reshape(Shape::new([b, c_out, oh * ow]));
        let per_sample = Flex::float_matmul(grad.clone(), cols.transpose(1, 2));
        let weight_grad = batch_sum(per_sample, [c_out, c, k, k]);
        let input_grad = input_grad.then(|| {
            let weight = weight
                .reshape(Shape::new([1, c_out, c * k * k]))
                .transpose(1, 2);
            let cols = contiguous(Flex::float_matmul(weight, grad));
            let dx = col2im(values(&cols), [b, c, h, w], [oh, ow], k, stride, padding);
            tensor(dx, [b, c, h, w])
        });
        (input_grad, weight_grad, bias_grad)
    }

    fn gathered_conv_transpose2d_backward(
        x: FlexTensor,
        weight: FlexTensor,
        grad: FlexTensor,
        input_grad: bool,
    ) -> (Option<FlexTensor>, FlexTensor, FlexTensor) {
        let [b, c, h, w] = dims(&x);
        let c_out = dims::<4>(&weight)[1];
        let grad = contiguous(grad);
        let bias_grad = channel_sums(&grad);
        // The output's gradient through the convolution this one is the adjoint of.
        let (cols, _) = columns(grad, 4, 2, 1);
        let x = contiguous(x).reshape(Shape::new([b, c, h * w]));
        let per_sample = Flex::float_matmul(x, cols.transpose(1, 2));
        let weight_grad = batch_sum(per_sample, [c, c_out, 4, 4]);
        let input_grad = input_grad.then(|| {
            let weight = weight.reshape(Shape::new([1, c, c_out * 16]));
            Flex::float_matmul(weight, cols).reshape(Shape::new([b, c, h, w]))
        });
        (input_grad, weight_grad, bias_grad)
    }
}

/// `cols(x)` for every sample, `[B, C·k·k, H'·W']`, and `[H', W']`.
fn columns(x: FlexTensor, k: usize, stride: usize, padding: usize) -> (FlexTensor, [usize; 2]) {
    let [b, c, h, w] = dims(&x);
    let out = |n: usize| (n + 2 * padding - k) / stride + 1;
    let (oh, ow) = (out(h), out(w));
    let x = contiguous(x);
    let rows = c * k * k;
    let mut cols = vec![0f32; b * rows * oh * ow];
    let samples = values(&x).chunks_exact(c * h * w);
    wide(
        #[inline(always)]
        || {
            for (sample, dst) in samples.zip(cols.chunks_exact_mut(rows * oh * ow)) {
                im2col(sample, [c, h, w], [oh, ow], k, stride, padding, dst);
            }
        },
    );
    (tensor(cols, [b, rows, oh * ow]), [oh, ow])
}

/// The adjoint of [`columns`]: each column value added back to the input pixel it was read from.
fn col2im(
    cols: &[f32],
    [b, c, h, w]: [usize; 4],
    [oh, ow]: [usize; 2],
    k: usize,
    stride: usize,
    padding: usize,
) -> Vec<f32> {
    let mut dx = vec![0f32; b * c * h * w];
    wide(
        #[inline(always)]
        || {
            let samples = dx.chunks_exact_mut(c * h * w);
            for (dx, cols) in samples.zip(cols.chunks_exact(c * k * k * oh * ow)) {
                for (row, src) in cols.chunks_exact(oh * ow).enumerate() {
                    let (ci, ki, kj) = (row / (k * k), row / k % k, row % k);
                    let dst = &mut dx[ci * h * w..][..h * w];
                    let x_lo = padding.saturating_sub(kj).div_ceil(stride);
                    let x_hi = ow.min((w + padding).saturating_sub(kj).div_ceil(stride));
                    for (y, src) in src.chunks_exact(ow).enumerate() {
                        let Some(iy) = (stride * y + ki).checked_sub(padding).filter(|&iy| iy < h)
                        else {
                            continue;
                        };
                        if x_lo < x_hi {
                            let line = &mut dst[iy * w..][..w][stride * x_lo + kj - padding..];
                            let line = line.iter_mut().step_by(stride);
                            line.zip(&src[x_lo..x_hi]).for_each(|(d, s)| *d += s);
                        }
                    }
                }
            }
        },
    );
    dx
}

/// `y[b, c, ..] += bias[c]` in place (`y` contiguous, `[B, C, …]`).
fn add_bias(y: &mut FlexTensor, bias: &FlexTensor) {
    let bias = contiguous(bias.clone());
    let bias = values(&bias);
    let n = y.layout().num_elements();
    let plane = n / (y.layout().shape()[0] * bias.len());
    let ys = &mut y.storage_mut::<f32>()[..n];
    for (i, plane) in ys.chunks_exact_mut(plane).enumerate() {
        let b = bias[i % bias.len()];
        plane.iter_mut().for_each(|v| *v += b);
    }
}

/// `Σ` over the batch and the pixels per channel of a contiguous `[B, C, …]` gradient, in f64.
fn channel_sums(grad: &FlexTensor) -> FlexTensor {
    let [b, c] = [grad.layout().shape()[0], grad.layout().shape()[1]];
    let vs = values(grad);
    let mut sums = vec![0f64; c];
    for (i, plane) in vs.chunks_exact(vs.len() / (b * c)).enumerate() {
        sums[i % c] += lane_sum(plane, |v| v);
    }
    tensor(sums.into_iter().map(|s| s as f32).collect(), [c])
}

/// `Σ_b t[b]` of a `[B, M, N]` product, shaped `shape`.
fn batch_sum<const D: usize>(t: FlexTensor, shape: [usize; D]) -> FlexTensor {
    let t = contiguous(t);
    let vs = values(&t);
    let n = shape.iter().product::<usize>();
    let mut sum = vs[..n].to_vec();
    for sample in vs.chunks_exact(n).skip(1) {
        sum.iter_mut().zip(sample).for_each(|(s, v)| *s += v);
    }
    tensor(sum, shape)
}

fn dims<const D: usize>(t: &FlexTensor) -> [usize; D] {
    t.layout().shape().dims::<D>()
}

#[cfg(feature = "autodiff")]
mod autodiff {
    use burn::backend::Autodiff;
    use burn::backend::autodiff::checkpoint::strategy::CheckpointStrategy;
    use burn::backend::tensor::FloatTensor;

    use super::super::backward::{Grads, record};
    use super::{ConvKernels, ConvOps};

    /// Which convolution a backward node differentiates.
    #[derive(Debug, Clone, Copy)]
    enum Conv {
        Unfolded { stride: usize, padding: usize },
        Transposed,
    }

    /// The forward of `conv` on the inner backend, recorded with its backward: it keeps `x` and
    /// `W`, and gives `x` (where it needs one), `W` and `b` their gradients.
    fn conv<B: ConvKernels, C: CheckpointStrategy>(
        conv: Conv,
        x: FloatTensor<Autodiff<B, C>>,
        weight: FloatTensor<Autodiff<B, C>>,
        bias: FloatTensor<Autodiff<B, C>>,
    ) -> FloatTensor<Autodiff<B, C>> {
        let ((x, x_node), (weight, weight_node)) = (x.into_parts(), weight.into_parts());
        let (bias, bias_node) = bias.into_parts();
        let forward = move |x, weight| match conv {
            Conv::Unfolded { stride, padding } => {
                B::unfolded_conv2d(x, weight, bias, stride, padding)
            }
            Conv::Transposed => B::gathered_conv_transpose2d(x, weight, bias),
        };
        let grads: Grads<B, Conv, [FloatTensor<B>; 2], 3> =
            |conv, [x, weight], grad, [input, ..]| {
                let (dx, dw, db) = match conv {
                    Conv::Unfolded { stride, padding } => {
                        B::unfolded_conv2d_backward(x, weight, grad, stride, padding, input)
                    }
                    Conv::Transposed => {
                        B::gathered_conv_transpose2d_backward(x, weight, grad, input)
                    }
                };
                [dx, Some(dw), Some(db)]
            };
        record::<B, C, _, _, _, 3>(
            [x_node, weight_node, bias_node],
            (x, weight, forward),
            (conv, grads),
            |(x, weight, forward)| (forward(x.clone(), weight.clone()), [x, weight]),
            |(x, weight, forward)| forward(x, weight),
        )
    }

    impl<B: ConvKernels, C: CheckpointStrategy> ConvOps for Autodiff<B, C> {
        fn unfolded_conv2d(
            x: FloatTensor<Self>,
            weight: FloatTensor<Self>,
            bias: FloatTensor<Self>,
            stride: usize,
            padding: usize,
        ) -> FloatTensor<Self> {
            conv::<B, C>(Conv::Unfolded { stride, padding }, x, weight, bias)
        }

        fn gathered_conv_transpose2d(
            x: FloatTensor<Self>,
            weight: FloatTensor<Self>,
            bias: FloatTensor<Self>,
        ) -> FloatTensor<Self> {
            conv::<B, C>(Conv::Transposed, x, weight, bias)
        }
    }
}
