//! The convolutions of `E` and `D` on burn-flex inference: one matrix product per sample each,
//! with im2col in the input's channel-major layout before it (`E`) or a gather of the taps after
//! it (`D`), with none of burn-flex's NHWC copies, strided writes or col2im scatter. Training on
//! burn-flex runs the same products with their own backward (`conv_train.rs`).

use burn::backend::Dispatch;
use burn::tensor::ops::{ConvOptions, ConvTransposeOptions};
use burn::tensor::{Device, Tensor, TensorData};

use super::columns::{im2col, output_row};
use super::conv_train::ConvOps;
use super::kernel::{on_cpu_inference, on_cpu_training, wide};
use super::linear::matmul;

/// `b`, or zeros for a convolution without bias (the training kernels take one).
fn bias_or_zeros(bias: Option<Tensor<1>>, channels: usize, device: &Device) -> Tensor<1> {
    bias.unwrap_or_else(|| Tensor::zeros([channels], device))
}

/// `conv2d(x, weight) + bias` (`[B, C, H, W]` by `[C', C, k, k]`, dilation 1, one group) as
/// im2col and one matrix product per sample: the columns `C·k·k × H'·W'` keep the input's
/// channel-major layout, so the product lands in `[C', H'·W']` as it is, with no transposes
/// (burn-flex's own path goes through NHWC and writes its output strided). Elsewhere burn's
/// `conv2d`, with zero channels appended to an input of fewer than 5 (the RGB frame): burn-flex
/// convolves those with a slower direct loop, and the zeros change no sum (docs/benchmarks.md,
/// "Why the fast paths").
pub fn conv2d(
    x: Tensor<4>,
    weight: Tensor<4>,
    bias: Option<Tensor<1>>,
    stride: usize,
    padding: usize,
) -> Tensor<4> {
    let device = x.device();
    let [b, c, h, w] = x.dims();
    let [c_out, _, k, kw] = weight.dims();
    if on_cpu_training(&device) && k == kw {
        let bias = bias_or_zeros(bias, c_out, &device).into_dispatch();
        let (x, weight) = (x.into_dispatch(), weight.into_dispatch());
        let y = <Dispatch as ConvOps>::unfolded_conv2d(x, weight, bias, stride, padding);
        return Tensor::from_dispatch(y);
    }
    if !on_cpu_inference(&device) {
        const MIN_CHANNELS: usize = 5;
        let (x, weight) = match MIN_CHANNELS.checked_sub(c).filter(|&pad| pad > 0) {
            Some(pad) => (
                Tensor::cat(vec![x, Tensor::zeros([b, pad, h, w], &device)], 1),
                Tensor::cat(vec![weight, Tensor::zeros([c_out, pad, k, k], &device)], 1),
            ),
            None => (x, weight),
        };
        let options = ConvOptions::new([stride; 2], [padding; 2], [1, 1], 1);
        return burn::tensor::module::conv2d(x, weight, bias, options);
    }
    let out = |n: usize| (n + 2 * padding - k) / stride + 1;
    let (oh, ow) = (out(h), out(w));
    let data = x.into_data();
    let v = data.as_slice::<f32>().expect("float tensors are f32");
    let weight = weight.reshape([c_out, c * k * k]);
    // Sample by sample, so the columns stay small: `C·k·k × H'·W'`.
    let mut ys: Vec<Tensor<2>> = v
        .chunks_exact(c * h * w)
        .map(|sample| {
            let mut cols = vec![0f32; c * k * k * oh * ow];
            im2col(sample, [c, h, w], [oh, ow], k, stride, padding, &mut cols);
            let cols = Tensor::from_data(TensorData::new(cols, [c * k * k, oh * ow]), &device);
            matmul(weight.clone(), cols)
        })
        .collect();
    let y: Tensor<3> = match b {
        1 => ys.remove(0).unsqueeze(),
        _ => Tensor::stack(ys, 0),
    };
    let y = match bias {
        Some(bias) => y + bias.reshape([1, c_out, 1]),
        None => y,
    };
    y.reshape([b, c_out, oh, ow])
}

/// `conv_transpose2d(x, weight) + bias` for the blocks of `D`: `[B, C, H, W]` by `[C, C', 4, 4]`,
/// stride 2, padding 1, to `[B, C', 2H, 2W]`. One product per sample gives every tap's
/// contribution, `P = Wᵀ·x` (`C'·16 × H·W`); output pixel `(2y + a, 2x + b)` then gathers the four
/// taps `k_y ≡ a + 1`, `k_x ≡ b + 1 (mod 2)` (as `o = 2i − 1 + k`), each from `P` at the input
/// pixel it came from. (burn-flex scatters all 16 taps back instead.)
/// Training on burn-flex: the same product and gather with their own backward. Other devices
/// and other kernels: burn's `conv_transpose2d`.
pub fn conv_transpose2d(x: Tensor<4>, weight: Tensor<4>, bias: Option<Tensor<1>>) -> Tensor<4> {
    let device = x.device();
    let [b, c, h, w] = x.dims();
    let [_, c_out, kh, kw] = weight.dims();
    if on_cpu_training(&device) && (kh, kw) == (4, 4) {
        let bias = bias_or_zeros(bias, c_out, &device).into_dispatch();
        let (x, weight) = (x.into_dispatch(), weight.into_dispatch());
        let y = <Dispatch as ConvOps>::gathered_conv_transpose2d(x, weight, bias);
        return Tensor::from_dispatch(y);
    }
    if !on_cpu_inference(&device) || (kh, kw) != (4, 4) {
        let options = ConvTransposeOptions::new([2, 2], [1, 1], [0, 0], [1, 1], 1);
        return burn::tensor::module::conv_transpose2d(x, weight, bias, options);
    }
    let plane = h * w;
    let weight = weight.reshape([c, c_out * 16]).transpose();
    let bias: Vec<f32> = match bias {
        Some(bias) => bias
            .into_data()
            .try_into_vec()
            .expect("float tensors are f32"),
        None => vec![0.0; c_out],
    };
    let mut out = vec![0f32; b * c_out * 4 * plane];
    // Sample by sample, so `P` (`C'·16 × H·W`) stays in cache for the gathers.
    for (bi, sample) in out.chunks_exact_mut(c_out * 4 * plane).enumerate() {
        let x = x.clone().slice(bi..bi + 1).reshape([c, plane]);
        let p = matmul(weight.clone(), x).into_data();
        let p = p.as_slice::<f32>().expect("float tensors are f32");
        let mut halves = vec![0f32; 2 * w];
        wide(
            #[inline(always)]
            || {
                for (co, dst) in sample.chunks_exact_mut(4 * plane).enumerate() {
                    // Tap `t` of output channel `co` is row `co·16 + t` of `P`.
                    let planes = &p[co * 16 * plane..][..16 * plane];
                    for (oy, line) in dst.chunks_exact_mut(2 * w).enumerate() {
                        output_row(line, planes, oy, [h, w], bias[co], &mut halves);
                    }
                }
            },
        );
    }
    Tensor::from_data(TensorData::new(out, [b, c_out, 2 * h, 2 * w]), &device)
}
