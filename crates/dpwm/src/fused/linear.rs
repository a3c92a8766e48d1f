//! `x·W + b` on burn-flex inference: natively `g`'s products for one prediction (one row), in wasm
//! every product.
//!
//! With a few rows a product is a pass over the weights. Here `W` (`[in, out]`, row-major) is read
//! in order, eight of its rows per pass over the output rows, each output adding its products in
//! order of `k`; in wasm (`rows_simd`) tiles of four rows hold their outputs in registers over all
//! of `k`. Natively gemm's AVX-512 kernels win beyond a few rows, hence the threshold; in wasm the
//! tiles beat gemm at every size (measured in docs/benchmarks.md, "Why the fast paths"). In exact
//! mode ([`Numerics::Exact`](super::Numerics)) every product of the models takes this kernel,
//! whatever its size: one order of the sums on every target.

use burn::backend::flex::{Flex, FlexTensor};
use burn::backend::tensor::FloatTensor;
use burn::backend::{Backend, DType, Dispatch, TensorMetadata, backend_extension};
use burn::nn::Linear;
use burn::tensor::{Tensor, TensorData};

#[cfg(not(target_arch = "wasm32"))]
use super::kernel::wide;
use super::kernel::{contiguous, exact, on_cpu_inference};

/// At most this many rows take the kernel natively; gemm's blocked products (AVX-512 with FMA)
/// win on more. In wasm every product takes it.
const MAX_ROWS: usize = 4;

/// Rows of `W` per pass over the outputs (docs/benchmarks.md: 16 gained nothing over 8).
const ROWS_OF_W: usize = 8;

/// `x·W` as a backend operation: flex computes it here; the default body is burn's.
#[backend_extension(Flex)]
pub trait LinearOps: Backend {
    /// `x: [M, in]` by `weight: [in, out]` → `[M, out]`.
    fn rows_matmul(x: FloatTensor<Self>, weight: FloatTensor<Self>) -> FloatTensor<Self> {
        Self::float_matmul(x, weight)
    }

    /// `[s, x_m]·W` for every row `x_m` of `x: [M, in − L]` after the one row `s: [1, L]` →
    /// `[M, out]`.
    fn rows_matmul_shared(
        s: FloatTensor<Self>,
        x: FloatTensor<Self>,
        weight: FloatTensor<Self>,
    ) -> FloatTensor<Self> {
        let [rows, _] = x.shape().dims::<2>();
        Self::float_matmul(
            Self::float_cat(vec![Self::float_repeat_dim(s, 0, rows), x], 1),
            weight,
        )
    }
}

/// `linear.forward([s, x])`, `s` with a row for each of `x`'s or one row for all of them (a
/// planner's plans from one state). With one row, where the kernel runs `s`'s part of each output
/// is summed once and every row goes on from it: the same sums in the same order as the
/// concatenation's, so the same bits.
pub fn linear_cat(linear: &Linear, s: Tensor<2>, x: Tensor<2>) -> Tensor<2> {
    let ([s_rows, _], [rows, _]) = (s.dims(), x.dims());
    if s_rows == rows || !kernel_takes(linear, &x, rows) {
        let s = if s_rows == rows {
            s
        } else {
            s.repeat_dim(0, rows)
        };
        return self::linear(linear, Tensor::cat(vec![s, x], 1));
    }
    let weight = linear.weight.val().into_dispatch();
    let y =
        <Dispatch as LinearOps>::rows_matmul_shared(s.into_dispatch(), x.into_dispatch(), weight);
    with_bias(linear, Tensor::<2>::from_dispatch(y))
}

/// Whether `linear`'s product of `rows` rows of `x` takes the kernel: on burn-flex inference,
/// natively for a few rows or any number in exact mode, in wasm always; f32 only.
fn kernel_takes<const D: usize>(linear: &Linear, x: &Tensor<D>, rows: usize) -> bool {
    let f32s = x.dtype() == DType::F32 && linear.weight.val().dtype() == DType::F32;
    on_cpu_inference(&x.device())
        && (rows <= MAX_ROWS || exact() || cfg!(target_arch = "wasm32"))
        && f32s
}

fn with_bias(linear: &Linear, y: Tensor<2>) -> Tensor<2> {
    match &linear.bias {
        Some(b) => y + b.val().unsqueeze(),
        None => y,
    }
}

/// `linear.forward(x)`: the kernel on burn-flex inference (natively for a few rows, or any number
/// in exact mode), burn's `Linear` otherwise.
pub fn linear<const D: usize>(linear: &Linear, x: Tensor<D>) -> Tensor<D> {
    let dims = x.dims();
    let weight = linear.weight.val();
    let [n_in, n_out] = weight.dims();
    let rows = dims[..D - 1].iter().product::<usize>();
    if !kernel_takes(linear, &x, rows) {
        // One `[rows, in]·[in, out]` product: burn keeps `[B, T, in]` as `B` products (its
        // tiling rule is a GPU's), whose weight gradient is `B` products and a sum over them.
        let mut out = dims;
        out[D - 1] = n_out;
        return linear.forward(x.reshape([rows, n_in])).reshape(out);
    }
    let x = x.reshape([rows, n_in]).into_dispatch();
    let y = <Dispatch as LinearOps>::rows_matmul(x, weight.into_dispatch());
    let y = with_bias(linear, Tensor::<2>::from_dispatch(y));
    let mut out = dims;
    out[D - 1] = n_out;
    y.reshape(out)
}

/// `a·b` for `a: [.., M, K]` and `b: [.., K, N]` with the same leading dims: in exact mode on
/// burn-flex inference one `few_rows` product per matrix (each output adds its products in order of
/// `k`), burn's `matmul` otherwise.
pub fn matmul<const D: usize>(a: Tensor<D>, b: Tensor<D>) -> Tensor<D> {
    let (da, db) = (a.dims(), b.dims());
    let [m, k, n] = [da[D - 2], da[D - 1], db[D - 1]];
    let f32s = a.dtype() == DType::F32 && b.dtype() == DType::F32;
    let same_batch = da[..D - 2] == db[..D - 2] && db[D - 2] == k;
    let ours = exact() && on_cpu_inference(&a.device()) && f32s && same_batch && m * k * n > 0;
    if !ours {
        return a.matmul(b);
    }
    let device = a.device();
    let host = |t: Tensor<D>| -> Vec<f32> { t.into_data().try_into_vec().expect("f32 tensors") };
    let (a, b) = (host(a), host(b));
    let mut y = vec![0.0f32; a.len() / k * n];
    let pairs = a.chunks_exact(m * k).zip(b.chunks_exact(k * n));
    for ((a, b), y) in pairs.zip(y.chunks_exact_mut(m * n)) {
        product(a, b, [k, n], y);
    }
    let mut shape = da;
    shape[D - 1] = n;
    Tensor::from_data(TensorData::new(y, shape), &device)
}

impl LinearOps for Flex {
    fn rows_matmul(x: FlexTensor, w: FlexTensor) -> FlexTensor {
        let (x, w) = (contiguous(x), contiguous(w));
        let [rows, n_in] = x.layout().shape().dims::<2>();
        let n_out = w.layout().shape().dims::<2>()[1];
        let xs = &x.storage::<f32>()[..rows * n_in];
        let ws = &w.storage::<f32>()[..n_in * n_out];
        let mut y = vec![0.0f32; rows * n_out];
        product(xs, ws, [n_in, n_out], &mut y);
        FlexTensor::from_data(TensorData::new(y, [rows, n_out]))
    }

    fn rows_matmul_shared(s: FlexTensor, x: FlexTensor, w: FlexTensor) -> FlexTensor {
        let (s, x, w) = (contiguous(s), contiguous(x), contiguous(w));
        let n_s = s.layout().shape().dims::<2>()[1];
        let [rows, n_x] = x.layout().shape().dims::<2>();
        let n_out = w.layout().shape().dims::<2>()[1];
        let (w_s, w_x) = w.storage::<f32>()[..(n_s + n_x) * n_out].split_at(n_s * n_out);
        let mut first = vec![0.0f32; n_out];
        product(&s.storage::<f32>()[..n_s], w_s, [n_s, n_out], &mut first);
        let mut y = first.repeat(rows);
        product(&x.storage::<f32>()[..rows * n_x], w_x, [n_x, n_out], &mut y);
        FlexTensor::from_data(TensorData::new(y, [rows, n_out]))
    }
}

/// `y += x·W`: [`few_rows`] (compiled for AVX-512 where the CPU has it), or in wasm the
/// explicit-SIMD kernel (`rows_simd`: the same sums in the same order, in tiles of rows, or
/// multiply-adds in fast mode in the relaxed-SIMD build).
fn product(x: &[f32], w: &[f32], dims: [usize; 2], y: &mut [f32]) {
    #[cfg(target_arch = "wasm32")]
    super::rows_simd::product::<ROWS_OF_W>(x, w, dims, y, !exact());
    #[cfg(not(target_arch = "wasm32"))]
    wide(
        #[inline(always)]
        || few_rows(x, w, dims, y),
    );
}

/// `y += x·W` for the rows of `x` (`n_in` values each): `ROWS_OF_W` rows of `W` per pass over
/// each output row, each output adding its products in order of `k`, then the remainder rows of
/// `W` one at a time.
#[cfg(not(target_arch = "wasm32"))]
#[inline(always)]
fn few_rows(x: &[f32], w: &[f32], [n_in, n_out]: [usize; 2], y: &mut [f32]) {
    let blocks = w.chunks_exact(ROWS_OF_W * n_out);
    let rest = blocks.remainder();
    for (b, wb) in blocks.enumerate() {
        let w: [&[f32]; ROWS_OF_W] = std::array::from_fn(|i| &wb[i * n_out..][..n_out]);
        for (xr, yr) in x.chunks_exact(n_in).zip(y.chunks_exact_mut(n_out)) {
            let x = &xr[ROWS_OF_W * b..][..ROWS_OF_W];
            for (o, y) in yr.iter_mut().enumerate() {
                let mut acc = *y;
                for (x, w) in x.iter().zip(&w) {
                    acc += x * w[o];
                }
                *y = acc;
            }
        }
    }
    let first = n_in - rest.len() / n_out.max(1);
    for (k, wr) in (first..).zip(rest.chunks_exact(n_out)) {
        for (xr, yr) in x.chunks_exact(n_in).zip(y.chunks_exact_mut(n_out)) {
            let xv = xr[k];
            yr.iter_mut().zip(wr).for_each(|(y, &w)| *y += xv * w);
        }
    }
}
