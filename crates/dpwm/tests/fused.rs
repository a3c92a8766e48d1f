//! The fused inference kernels (`dpwm::fused`) against burn's own ops on the same inputs.

mod common;
use burn::module::Param;
use burn::nn::{GroupNormConfig, LinearConfig};
use burn::tensor::activation::{gelu, sigmoid, silu};
use burn::tensor::{Tensor, TensorData};
use common::*;
use dpwm::fused;
use dpwm::rng::Rng;

/// Largest `|a − b| / max(1, |b|)`.
fn scaled_diff(a: Tensor<4>, b: Tensor<4>) -> f32 {
    let a: Vec<f32> = a.into_data().try_into_vec().unwrap();
    let b: Vec<f32> = b.into_data().try_into_vec().unwrap();
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs() / y.abs().max(1.0))
        .fold(0.0, f32::max)
}

fn tensor(rng: &mut Rng, dims: [usize; 4], scale: f32, offset: f32) -> Tensor<4> {
    let v = values(rng, dims.iter().product());
    let v = v.into_iter().map(|x| x * scale + offset).collect();
    Tensor::from_data(TensorData::new(v, dims), &device())
}

/// Against the same function in f64: within 1e-6 or no further than burn's ops, with learned
/// scales and shifts, inputs far from zero mean (where f32 sums lose digits), small and large
/// planes, and a group whose length is no multiple of the kernel's 8 lanes.
#[test]
fn group_norm_silu_matches_burn() {
    let mut rng = Rng::new(7);
    for (dims, groups, scale, offset) in [
        ([2, 64, 10, 10], 8, 1.0, 0.0),
        ([1, 32, 80, 80], 8, 3.0, 50.0),
        ([3, 256, 5, 5], 32, 0.1, -4.0),
        ([1, 6, 7, 3], 3, 10.0, 0.5),
    ] {
        let c = dims[1];
        let mut norm = GroupNormConfig::new(groups, c).init(&device());
        let gamma = Tensor::<1>::from_data(TensorData::new(values(&mut rng, c), [c]), &device());
        let beta = Tensor::<1>::from_data(TensorData::new(values(&mut rng, c), [c]), &device());
        norm.gamma = Some(Param::from_tensor(gamma * 2.0));
        norm.beta = Some(Param::from_tensor(beta));
        let x = tensor(&mut rng, dims, scale, offset);
        let exact = exact(&norm, x.clone());
        let burn = scaled_diff(silu(norm.forward(x.clone())), exact.clone());
        let ours = scaled_diff(fused::group_norm_silu(&norm, x), exact);
        assert!(
            ours <= burn.max(1e-6),
            "{dims:?}, {groups} groups: fused {ours:e}, burn's ops {burn:e} from f64"
        );
    }
}

#[test]
fn gelu_matches_burn() {
    let mut rng = Rng::new(10);
    let x = tensor(&mut rng, [2, 3, 40, 41], 8.0, 0.0);
    let d = scaled_diff(fused::gelu(x.clone()), gelu(x));
    assert!(d <= 1e-6, "{d:e}");
}

#[test]
fn sigmoid_matches_burn() {
    let mut rng = Rng::new(8);
    let x = tensor(&mut rng, [2, 3, 40, 40], 30.0, 0.0);
    let d = scaled_diff(fused::sigmoid(x.clone()), sigmoid(x));
    assert!(d <= 1e-6, "{d:e}");
}

#[test]
fn silu_matches_burn() {
    let mut rng = Rng::new(9);
    let x = tensor(&mut rng, [2, 3, 40, 40], 30.0, 0.0);
    let d = scaled_diff(fused::silu(x.clone()), silu(x));
    assert!(d <= 1e-6, "{d:e}");
}

/// `SiLU(GroupNorm(x))` with statistics and arithmetic in f64.
fn exact(norm: &burn::nn::GroupNorm, x: Tensor<4>) -> Tensor<4> {
    let dims = x.dims();
    let vec = |t: Tensor<1>| -> Vec<f32> { t.into_data().try_into_vec().unwrap() };
    let v = vec(x.flatten(0, 3));
    let gamma = vec(norm.gamma.as_ref().unwrap().val());
    let beta = vec(norm.beta.as_ref().unwrap().val());
    let (c, plane) = (dims[1], dims[2] * dims[3]);
    let per = c / norm.num_groups * plane;
    let mut out = vec![0f32; v.len()];
    for (i, group) in v.chunks(per).enumerate() {
        let n = group.len() as f64;
        let m = group.iter().map(|&x| x as f64).sum::<f64>() / n;
        let var = group.iter().map(|&x| (x as f64 - m).powi(2)).sum::<f64>() / n;
        for (k, &x) in group.iter().enumerate() {
            let ch = (i * per + k) / plane % c;
            let y =
                (x as f64 - m) / (var + norm.epsilon).sqrt() * gamma[ch] as f64 + beta[ch] as f64;
            out[i * per + k] = (y / (1.0 + (-y).exp())) as f32;
        }
    }
    Tensor::from_data(TensorData::new(out, dims), &device())
}

/// The im2col convolution against burn's: `E`'s stride-2 blocks (RGB in, a 5×5 plane out), a
/// stride-1 3×3 kernel, batches, with and without bias.
#[test]
fn conv2d_matches_burn() {
    use burn::tensor::module::conv2d;
    use burn::tensor::ops::ConvOptions;
    let mut rng = Rng::new(9);
    for (x_dims, c_out, k, stride, padding, bias) in [
        ([1, 3, 160, 160], 16, 4, 2, 1, true),
        ([2, 16, 80, 80], 32, 4, 2, 1, true),
        ([3, 64, 10, 10], 64, 4, 2, 1, false),
        ([1, 5, 9, 7], 4, 3, 1, 1, true),
        ([2, 2, 6, 6], 3, 2, 2, 0, false),
    ] {
        let x = tensor(&mut rng, x_dims, 1.0, 0.2);
        let weight = tensor(&mut rng, [c_out, x_dims[1], k, k], 0.3, 0.0);
        let bias = bias.then(|| {
            Tensor::<1>::from_data(TensorData::new(values(&mut rng, c_out), [c_out]), &device())
        });
        let options = ConvOptions::new([stride; 2], [padding; 2], [1, 1], 1);
        let burn = conv2d(x.clone(), weight.clone(), bias.clone(), options);
        let ours = fused::conv2d(x, weight, bias, stride, padding);
        assert_eq!(ours.dims(), burn.dims(), "{x_dims:?}");
        let diff = scaled_diff(ours, burn);
        assert!(
            diff < 1e-5,
            "{x_dims:?} k={k} s={stride} p={padding}: {diff}"
        );
    }
}

/// The sub-pixel transposed convolution against burn's: `D`'s blocks (a 5×5 bottleneck up, the
/// last block down to RGB), odd sizes, batches, with and without bias.
#[test]
fn conv_transpose2d_matches_burn() {
    use burn::tensor::module::conv_transpose2d;
    use burn::tensor::ops::ConvTransposeOptions;
    let mut rng = Rng::new(10);
    for (x_dims, c_out, bias) in [
        ([1, 64, 5, 5], 64, true),
        ([2, 16, 80, 80], 3, true),
        ([3, 5, 7, 6], 4, false),
        ([1, 2, 1, 1], 2, true),
    ] {
        let x = tensor(&mut rng, x_dims, 1.0, 0.2);
        let weight = tensor(&mut rng, [x_dims[1], c_out, 4, 4], 0.3, 0.0);
        let bias = bias.then(|| {
            Tensor::<1>::from_data(TensorData::new(values(&mut rng, c_out), [c_out]), &device())
        });
        let options = ConvTransposeOptions::new([2, 2], [1, 1], [0, 0], [1, 1], 1);
        let burn = conv_transpose2d(x.clone(), weight.clone(), bias.clone(), options);
        let ours = fused::conv_transpose2d(x, weight, bias);
        assert_eq!(ours.dims(), burn.dims(), "{x_dims:?}");
        let diff = scaled_diff(ours, burn);
        assert!(diff < 1e-5, "{x_dims:?} → {c_out}: {diff}");
    }
}

/// The few-rows product against burn's `Linear`: one to four rows (the kernel), five (burn's
/// path behind the same call), inputs whose length is no multiple of the kernel's 8 rows of `W`.
#[test]
fn linear_matches_burn() {
    let mut rng = Rng::new(31);
    for (rows, n_in, n_out) in [(1, 512, 1024), (2, 7, 5), (4, 258, 33), (5, 64, 16)] {
        let mut linear = LinearConfig::new(n_in, n_out).init(&device());
        let w = values(&mut rng, n_in * n_out);
        linear.weight = Param::from_tensor(Tensor::from_data(
            TensorData::new(w, [n_in, n_out]),
            &device(),
        ));
        let x = Tensor::<2>::from_data(
            TensorData::new(values(&mut rng, rows * n_in), [rows, n_in]),
            &device(),
        );
        let ours = fused::linear(&linear, x.clone()).unsqueeze::<4>();
        let burn = linear.forward(x).unsqueeze::<4>();
        let diff = scaled_diff(ours, burn);
        assert!(diff < 1e-5, "{rows}×{n_in} by {n_in}×{n_out}: {diff:e}");
    }
}

/// `linear_cat` with one row of `s` for every row of `x` (a planner's plans from one state) gives
/// the concatenation's bits where its kernel runs: exact mode at any rows, fast mode at up to four
/// (natively; wasm takes the kernel at every size, `tests/node/planner.test.mjs`).
#[test]
fn linear_cat_with_one_shared_row_keeps_the_bits() {
    let mut rng = Rng::new(37);
    let cases = [(fused::Numerics::Exact, 37), (fused::Numerics::Fast, 3)];
    for ((numerics, rows), (n_s, n_x, n_out)) in
        cases.into_iter().zip([(128, 272, 512), (5, 9, 33)])
    {
        let mut linear = LinearConfig::new(n_s + n_x, n_out).init(&device());
        let w = values(&mut rng, (n_s + n_x) * n_out);
        let w = TensorData::new(w, [n_s + n_x, n_out]);
        linear.weight = Param::from_tensor(Tensor::from_data(w, &device()));
        let s = Tensor::<2>::from_data(TensorData::new(values(&mut rng, n_s), [1, n_s]), &device());
        let x = values(&mut rng, rows * n_x);
        let x = Tensor::<2>::from_data(TensorData::new(x, [rows, n_x]), &device());
        let bits = |t: Tensor<2>| -> Vec<u32> {
            let v: Vec<f32> = t.into_data().try_into_vec().unwrap();
            v.iter().map(|v| v.to_bits()).collect()
        };
        fused::with_numerics(numerics, || {
            let shared = fused::linear_cat(&linear, s.clone(), x.clone());
            let cat = Tensor::cat(vec![s.clone().repeat_dim(0, rows), x.clone()], 1);
            let whole = fused::linear(&linear, cat);
            assert_eq!(bits(shared), bits(whole), "{numerics:?}, {rows} rows");
        });
    }
}
