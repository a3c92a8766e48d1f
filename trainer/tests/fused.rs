//! Training goes through `dpwm::fused` too: on an autodiff device each function must be burn's
//! own op, so the gradients reach its input (the fused CPU path leaves the graph), except GELU,
//! LayerNorm, GroupNorm + SiLU and the convolutions, whose flex kernels have their own backward
//! (`fused::GeluOps`, …): they must give burn's gradients.
//! `φ`'s attention: `tests/attention.rs`.

use burn::nn::GroupNormConfig;
use burn::tensor::activation::{gelu, sigmoid, silu};
use burn::tensor::{Device, Distribution, Tensor, TensorData};
use dpwm::dropout::Dropout;
use dpwm::fused;

type Op<'a> = &'a dyn Fn(Tensor<4>) -> Tensor<4>;

fn values(x: Tensor<4>) -> Vec<f32> {
    x.into_data().try_to_vec::<f32>().unwrap()
}

/// `d Σ(f(x)·w) / dx` for a fixed random `w` (from its own stream: the device's is shared by the
/// tests running beside this one).
fn gradient(f: impl Fn(Tensor<4>) -> Tensor<4>, x: &Tensor<4>) -> Vec<f32> {
    let x = x.clone().require_grad();
    let mut rng = dpwm::rng::Rng::new(13);
    let w: Vec<f32> = (0..x.shape().num_elements())
        .map(|_| rng.uniform() as f32)
        .collect();
    let w = Tensor::<4>::from_data(TensorData::new(w, x.dims()), &x.device());
    let grads = (f(x.clone()) * w).sum().backward();
    let grad = x.grad(&grads).expect("x takes part in the graph");
    values(Tensor::from_inner(grad).reshape(x.dims()))
}

/// The sigmoid's own backward (burn-flex training: one pass with the vectorized `exp`, the
/// gradient from the saved output) against burn's `sigmoid`: values and gradients within 1e-6.
#[test]
fn sigmoid_backward_matches_burn() {
    let device = Device::flex().autodiff();
    device.seed(11);
    let x = Tensor::<4>::random([2, 8, 6, 6], Distribution::Normal(0.0, 4.0), &device);
    let forward = scaled_diff(
        &values(fused::sigmoid(x.clone())),
        &values(sigmoid(x.clone())),
    );
    assert!(forward <= 1e-6, "values {forward:e}");
    device.seed(12);
    let want = gradient(sigmoid, &x);
    device.seed(12);
    let backward = scaled_diff(&gradient(fused::sigmoid, &x), &want);
    assert!(backward <= 1e-6, "gradients {backward:e}");
    assert!(want.iter().any(|g| g.abs() > 1e-2), "all gradients near 0");
}

/// Largest `|a − b| / max(1, |b|)`.
fn scaled_diff(a: &[f32], b: &[f32]) -> f32 {
    assert_eq!(a.len(), b.len());
    let d = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / y.abs().max(1.0));
    d.fold(0.0, f32::max)
}

/// GELU's own backward (`fused::gelu_dropout` without dropout, as `φ`'s FFN runs it in training)
/// against burn's `gelu` (erf from libm): the same values and gradients
/// within 1e-6, on a contiguous input, a transposed view (the kernel copies it first) and an
/// input that is also used elsewhere in the graph (its buffer is shared).
#[test]
fn gelu_backward_matches_burn() {
    let none = Dropout::new(0.0);
    let device = Device::flex().autodiff();
    let n = 2 * 8 * 30 * 31;
    let v = (0..n)
        .map(|i| ((i * 7919) % 2001) as f32 / 100.0 - 10.0)
        .collect();
    let x = Tensor::<4>::from_data(TensorData::new(v, [2, 8, 30, 31]), &device);
    let cases: [(Op, Op); 3] = [
        (&|x| fused::gelu_dropout(x, none.prob), &gelu),
        (
            &|x| fused::gelu_dropout(x.swap_dims(2, 3), none.prob).swap_dims(2, 3),
            &|x| gelu(x.swap_dims(2, 3)).swap_dims(2, 3),
        ),
        (&|x| fused::gelu_dropout(x.clone(), none.prob) + x, &|x| {
            gelu(x.clone()) + x
        }),
    ];
    for (i, (ours, burn)) in cases.iter().enumerate() {
        let forward = scaled_diff(&values(ours(x.clone())), &values(burn(x.clone())));
        assert!(forward <= 1e-6, "case {i}: values {forward:e}");
        device.seed(13);
        let want = gradient(burn, &x);
        device.seed(13);
        let backward = scaled_diff(&gradient(ours, &x), &want);
        assert!(backward <= 1e-6, "case {i}: gradients {backward:e}");
    }
}

/// LayerNorm's own backward against burn's `LayerNorm` (ten ops through autodiff): the same
/// values and gradients for `x`, `γ` and `β` within 1e-5, on tokens (`[B, T, D]`, `D` no
/// multiple of the kernel's 8 lanes, rows far from zero mean) and on `g`'s `[B, D]` rows.
#[test]
fn layer_norm_backward_matches_burn() {
    use burn::module::Param;
    use burn::nn::LayerNormConfig;
    let device = Device::flex().autodiff();
    let fixed = |n: usize, scale: f32, offset: f32| -> Vec<f32> {
        let v = (0..n).map(|i| ((i * 7919) % 1009) as f32 / 1009.0 - 0.5);
        v.map(|x| x * scale + offset).collect()
    };
    for dims in [vec![2, 7, 45], vec![16, 64]] {
        let d = *dims.last().unwrap();
        let mut norm = LayerNormConfig::new(d).init(&device);
        let param = |v: Vec<f32>| Param::from_tensor(Tensor::<1>::from_data(v.as_slice(), &device));
        norm.gamma = param(fixed(d, 1.0, 1.0));
        norm.beta = Some(param(fixed(d, 0.4, 0.1)));
        let n = dims.iter().product();
        let x = Tensor::<1>::from_data(fixed(n, 6.0, 20.0).as_slice(), &device).require_grad();
        let w = Tensor::<1>::from_data(fixed(n, 2.0, 0.3).as_slice(), &device);
        let run = |fused: bool| {
            let xs = x.clone().reshape([n / d, d]);
            let y = if fused {
                fused::layer_norm(&norm, xs)
            } else {
                norm.forward(xs)
            };
            let y = y.reshape([n]);
            let grads = (y.clone() * w.clone()).sum().backward();
            let grad = |t: &Tensor<1>| -> Vec<f32> {
                let g = t.grad(&grads).expect("takes part in the graph");
                Tensor::<1>::from_inner(g).into_data().try_to_vec().unwrap()
            };
            let beta = norm.beta.as_ref().unwrap().val();
            let y = y.into_data().try_to_vec::<f32>().unwrap();
            [y, grad(&x), grad(&norm.gamma.val()), grad(&beta)]
        };
        let (ours, burn) = (run(true), run(false));
        for (what, (a, b)) in ["y", "dx", "dγ", "dβ"].iter().zip(ours.iter().zip(&burn)) {
            let diff = scaled_diff(a, b);
            assert!(diff <= 1e-5, "{dims:?} {what}: {diff:e}");
        }
    }
}

/// `SiLU(GroupNorm(x))` with its own backward (`fused::GroupNormOps`) against burn's GroupNorm
/// and SiLU: the same values and gradients (input, `γ`, `β`) within 1e-5, on D's shapes (8
/// groups) and on an input also used elsewhere in the graph.
#[test]
fn group_norm_silu_backward_matches_burn() {
    use burn::module::Param;
    let device = Device::flex().autodiff();
    let fixed = |n: usize, scale: f32, offset: f32| -> Vec<f32> {
        let v = (0..n).map(|i| ((i * 7919) % 1009) as f32 / 1009.0 - 0.5);
        v.map(|x| x * scale + offset).collect()
    };
    for (dims, groups, reuse) in [([2, 16, 10, 10], 8, false), ([3, 8, 5, 7], 4, true)] {
        let c = dims[1];
        let mut norm = GroupNormConfig::new(groups, c).init(&device);
        let param = |v: Vec<f32>| Param::from_tensor(Tensor::<1>::from_data(v.as_slice(), &device));
        norm.gamma = Some(param(fixed(c, 1.0, 1.0)));
        norm.beta = Some(param(fixed(c, 0.4, 0.1)));
        let n: usize = dims.iter().product();
        let x = Tensor::<1>::from_data(fixed(n, 6.0, 2.0).as_slice(), &device).require_grad();
        let r = Tensor::<1>::from_data(fixed(n, 2.0, 0.3).as_slice(), &device);
        let run = |ours: bool| {
            let xs = x.clone().reshape(dims);
            let y = match ours {
                true => fused::group_norm_silu(&norm, xs.clone()),
                false => silu(norm.forward(xs.clone())),
            };
            let y = if reuse { y + xs } else { y };
            let y = y.reshape([n]);
            let grads = (y.clone() * r.clone()).sum().backward();
            let grad = |t: &Tensor<1>| -> Vec<f32> {
                let g = t.grad(&grads).expect("takes part in the graph");
                Tensor::<1>::from_inner(g).into_data().try_to_vec().unwrap()
            };
            let (gamma, beta) = (norm.gamma.as_ref().unwrap(), norm.beta.as_ref().unwrap());
            let y = y.into_data().try_to_vec::<f32>().unwrap();
            [y, grad(&x), grad(&gamma.val()), grad(&beta.val())]
        };
        let (ours, burn) = (run(true), run(false));
        for (what, (a, b)) in ["y", "dx", "dγ", "dβ"].iter().zip(ours.iter().zip(&burn)) {
            let diff = scaled_diff(a, b);
            assert!(diff <= 1e-5, "{dims:?} {what}: {diff:e}");
        }
    }
}

/// A convolution of `E` or `D` for [`conv_backward_matches_burn`].
#[derive(Clone, Copy, Debug)]
enum Conv {
    /// `c → c_out` channels on a `size × size` input, kernel `k`, stride, padding, with a bias.
    Plain([usize; 6], bool),
    /// `c → c_out` channels, `size × size` → `2·size × 2·size` (k = 4, stride 2, padding 1).
    Transposed([usize; 3], bool),
}

/// The convolutions have their own backward on flex (`fused::ConvOps`): the same outputs and
/// gradients (input, kernel, bias) as burn's `conv2d` and `conv_transpose2d`, within 1e-5 — on an
/// RGB input without bias, E's and D's shapes, another kernel and stride, and with an input that
/// takes no gradient (E's first block in training: the frame).
#[test]
fn conv_backward_matches_burn() {
    use burn::tensor::module::{conv_transpose2d, conv2d};
    use burn::tensor::ops::{ConvOptions, ConvTransposeOptions};
    let device = Device::flex().autodiff();
    // Fixed values, not burn's device RNG: that is global, shared with the tests beside this one.
    let fixed = |dims: [usize; 4], scale: f32, f: fn(f32) -> f32| {
        let v = (0..dims.iter().product())
            .map(|i| scale * f(i as f32))
            .collect();
        Tensor::<4>::from_data(TensorData::new(v, dims), &device)
    };
    let cases = [
        Conv::Plain([3, 8, 16, 4, 2, 1], false),
        Conv::Plain([8, 16, 10, 4, 2, 1], true),
        Conv::Plain([5, 6, 9, 3, 1, 1], true),
        Conv::Transposed([8, 3, 5], true),
        Conv::Transposed([16, 8, 6], false),
    ];
    for case in cases {
        for input_grad in [true, false] {
            let (c, c_out, size, weight_dims) = match case {
                Conv::Plain([c, c_out, size, k, ..], _) => (c, c_out, size, [c_out, c, k, k]),
                Conv::Transposed([c, c_out, size], _) => (c, c_out, size, [c, c_out, 4, 4]),
            };
            let x = fixed([2, c, size, size], 1.0, |i| (0.37 * i).sin());
            let weight = fixed(weight_dims, 0.3, |i| (1.3 * i).cos());
            let bias = fixed([1, 1, 1, c_out], 0.5, |i| (2.1 * i + 0.4).sin()).reshape([c_out]);
            let run = |ours: bool| {
                let x = if input_grad {
                    x.clone().require_grad()
                } else {
                    x.clone()
                };
                let (weight, bias) = (weight.clone().require_grad(), bias.clone().require_grad());
                let y = match (case, ours) {
                    (Conv::Plain([.., stride, padding], with_bias), true) => {
                        let b = with_bias.then(|| bias.clone());
                        fused::conv2d(x.clone(), weight.clone(), b, stride, padding)
                    }
                    (Conv::Plain([.., stride, padding], with_bias), false) => {
                        let options = ConvOptions::new([stride; 2], [padding; 2], [1, 1], 1);
                        let b = with_bias.then(|| bias.clone());
                        conv2d(x.clone(), weight.clone(), b, options)
                    }
                    (Conv::Transposed(_, with_bias), true) => {
                        let b = with_bias.then(|| bias.clone());
                        fused::conv_transpose2d(x.clone(), weight.clone(), b)
                    }
                    (Conv::Transposed(_, with_bias), false) => {
                        let options = ConvTransposeOptions::new([2, 2], [1, 1], [0, 0], [1, 1], 1);
                        let b = with_bias.then(|| bias.clone());
                        conv_transpose2d(x.clone(), weight.clone(), b, options)
                    }
                };
                let r = fixed(y.dims(), 1.0, |i| (0.71 * i).cos());
                let g = (y.clone() * r).sum().backward();
                let grad4 = |t: &Tensor<4>| t.grad(&g).map(|g| values(Tensor::from_inner(g)));
                let grad1 = |t: &Tensor<1>| {
                    let g = t.grad(&g).map(|g| Tensor::<1>::from_inner(g).into_data());
                    g.map(|g| g.try_to_vec::<f32>().unwrap())
                };
                [Some(values(y)), grad4(&x), grad4(&weight), grad1(&bias)]
            };
            let (ours, burn) = (run(true), run(false));
            for (what, (a, b)) in ["y", "dx", "dW", "db"].iter().zip(ours.iter().zip(&burn)) {
                match (a, b) {
                    (Some(a), Some(b)) => {
                        let diff = scaled_diff(a, b);
                        assert!(diff <= 1e-5, "{case:?} {what}: {diff:e}");
                        assert!(
                            b.iter().any(|v| v.abs() > 1e-3),
                            "{case:?} {what}: all zero"
                        );
                    }
                    (a, b) => assert_eq!(a.is_some(), b.is_some(), "{case:?} {what}"),
                }
            }
            assert_eq!(ours[1].is_some(), input_grad, "{case:?} dx");
        }
    }
}
