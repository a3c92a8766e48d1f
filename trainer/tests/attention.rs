//! `φ`'s RoPE and local attention on burn-flex — the inference kernels and the training ops
//! with their own backward (`fused::rope`, `fused::local_attention` on packed rows) — against the
//! plain bodies every other device runs (padded rows: dense score matrices up to 128 steps, chunks
//! of 32 queries beyond), and the training op's dropout against finite differences.

use burn::tensor::{Device, Tensor, TensorData};
use dpwm::action::ActionEncoder;
use dpwm::config::ActionEncoderConfig;
use dpwm::dropout::training;
use dpwm::fused::{self, Rope, Rows, Window};
use dpwm::init::reinit;
use dpwm::rng::Rng;
use dpwm::{ActionBatch, ActionSpace};

fn values<const D: usize>(x: Tensor<D>) -> Vec<f32> {
    x.into_data().try_to_vec::<f32>().unwrap()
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

/// The window and rotation of samples of `lengths` steps, sample `b` from row `b · T`: packed
/// (the kernels take the padded rows as they are) or padded (the plain bodies).
fn layout(
    lengths: &[usize],
    (heads, reach, theta, drop): (usize, (usize, usize), f32, f64),
    (d, packed): (usize, bool),
    device: &Device,
) -> (Window, Rope) {
    let t = lengths[0];
    let starts = (0..lengths.len()).map(|b| b * t).collect();
    let (lengths, steps) = (lengths.to_vec(), t);
    let rows = Rows {
        lengths,
        starts,
        steps,
        packed,
    };
    let window = Window::new(&rows, heads, reach, drop, device);
    (window, Rope::new(&rows, d / heads, theta, device))
}

/// RoPE on `q` and `k`, then the attention, on rows `[B · T, D]` of `[B, T, D]`.
fn rope_attention(
    q: Tensor<3>,
    k: Tensor<3>,
    v: Tensor<3>,
    (window, rope): &(Window, Rope),
) -> Tensor<3> {
    let shape = q.dims();
    let rows = |x: Tensor<3>| x.reshape([shape[0] * shape[1], shape[2]]);
    let (q, k) = (fused::rope(rows(q), rope), fused::rope(rows(k), rope));
    fused::local_attention(q, k, rows(v), window).reshape(shape)
}

/// `[B, T, D]` of `N(0, 1)` values from `seed`.
fn draw(shape: [usize; 3], seed: u64, device: &Device) -> Tensor<3> {
    let mut rng = Rng::new(seed);
    let v = (0..shape.iter().product())
        .map(|_| rng.normal() as f32)
        .collect();
    Tensor::from_data(TensorData::new(v, shape), device)
}

/// 1 on the real steps of each sample, 0 on the padding, times a random weight: `[B, T, D]`.
fn real_weights(lengths: &[usize], [b, t, d]: [usize; 3], device: &Device) -> Tensor<3> {
    let mut rng = Rng::new(9);
    let v = (0..b * t * d)
        .map(|n| (n / d % t < lengths[n / (t * d)]) as u8 as f32 * rng.uniform() as f32)
        .collect();
    Tensor::from_data(TensorData::new(v, [b, t, d]), device)
}

/// `y` and the gradients of `Σ w ⊙ y` with respect to `q, k, v`.
fn with_grads(
    attend: impl Fn(Tensor<3>, Tensor<3>, Tensor<3>) -> Tensor<3>,
    [q, k, v]: [&Tensor<3>; 3],
    w: &Tensor<3>,
) -> [Vec<f32>; 4] {
    let [q, k, v] = [q, k, v].map(|x| x.clone().require_grad());
    let y = attend(q.clone(), k.clone(), v.clone());
    let grads = (y.clone() * w.clone()).sum().backward();
    let grad = |x: &Tensor<3>| values(Tensor::<3>::from_inner(x.grad(&grads).unwrap()));
    [values(y * w.clone()), grad(&q), grad(&k), grad(&v)]
}

/// The training ops' output and gradients, and the inference kernels' output, within 1e-5 of the
/// plain bodies: a batch padded to 300 steps (banded: chunk edges, sequences ending mid-chunk), one
/// of 100 (dense, the DMC study's `K_max`) and one of 30 (shorter than a query block); the paper's
/// window and the causal one; heads of 64 dims and of 40.
#[test]
fn attention_kernels_match_the_tensor_path() {
    let device = Device::flex().autodiff();
    let d_model = ActionEncoderConfig::default().d_model;
    // Heads of 64 dims (16 at a time in the kernels) and one of 40 (then pairs).
    for (causal, d_model, heads) in [(false, d_model, 4), (true, d_model, 4), (false, 40, 1)] {
        let config = ActionEncoderConfig {
            dropout: 0.0,
            causal,
            d_model,
            heads,
            ..Default::default()
        };
        let (heads, theta, d) = (config.heads, config.rope_theta, config.d_model);
        let op = (heads, config.reach(), theta, 0.0);
        for lengths in [vec![300, 150, 47], vec![100, 64, 3, 1], vec![30]] {
            let t = lengths[0];
            let shape = [lengths.len(), t, d];
            let qkv = [1, 2, 3].map(|seed| draw(shape, seed, &device));
            let w = real_weights(&lengths, shape, &device);
            let plain = layout(&lengths, op, (d, false), &device);
            let packed = layout(&lengths, op, (d, true), &device);
            let tensors = |q, k, v| rope_attention(q, k, v, &plain);
            let fused = |q, k, v| rope_attention(q, k, v, &packed);
            let want = with_grads(tensors, qkv.each_ref(), &w);
            let got = with_grads(fused, qkv.each_ref(), &w);
            for (what, (a, b)) in ["y", "dq", "dk", "dv"].iter().zip(got.iter().zip(&want)) {
                let diff = scaled_diff(a, b);
                assert!(diff < 1e-5, "{lengths:?} causal {causal}: {what} {diff:e}");
                assert!(b.iter().any(|x| x.abs() > 1e-3), "{what} is all zero");
            }
            let inference = Device::flex();
            let [q, k, v] = qkv
                .each_ref()
                .map(|x| Tensor::<3>::from_data(x.to_data(), &inference));
            let packed = layout(&lengths, op, (d, true), &inference);
            let y = rope_attention(q, k, v, &packed);
            let y = values(y * Tensor::from_data(w.to_data(), &inference));
            let diff = scaled_diff(&y, &want[0]);
            assert!(
                diff < 1e-5,
                "{lengths:?} causal {causal}: inference {diff:e}"
            );
        }
    }
}

/// With dropout on the probabilities, the training op's gradient is the derivative of what it
/// computes (the same mask in each evaluation, from the same seed): `⟨∇f, u⟩` against
/// `(f(x + εu) − f(x − εu)) / 2ε` along a random direction `u` of `q, k, v` together; and the
/// mask is used (the output differs from the one without dropout) and repeatable.
#[test]
fn attention_dropout_gradient_matches_finite_differences() {
    let device = Device::flex().autodiff();
    // Packed rows: sample 1's 25 steps right after sample 0's 40.
    let rows = Rows {
        lengths: vec![40, 25],
        starts: vec![0, 40],
        steps: 40,
        packed: true,
    };
    let (heads, reach, theta) = (4, (10, 10), 10_000.0);
    let shape = [1, 65, 32];
    let qkv = [1, 2, 3].map(|seed| draw(shape, seed, &device));
    let u = [4, 5, 6].map(|seed| draw(shape, seed, &device));
    let w = real_weights(&[65], shape, &device);
    let f = |qkv: [Tensor<3>; 3], drop| {
        let [q, k, v] = qkv.map(|x| x.reshape([65, 32]));
        let window = Window::new(&rows, heads, reach, drop, &device);
        let rope = Rope::new(&rows, 32 / heads, theta, &device);
        let (q, k) = (fused::rope(q, &rope), fused::rope(k, &rope));
        training(7, || fused::local_attention(q, k, v, &window)).reshape(shape)
    };
    let total = |y: Tensor<3>| (y * w.clone()).sum().into_scalar::<f32>() as f64;
    let [q, k, v] = qkv.clone().map(|x| x.require_grad());
    let grads = (f([q.clone(), k.clone(), v.clone()], 0.3) * w.clone())
        .sum()
        .backward();
    let along: f64 = [&q, &k, &v]
        .iter()
        .zip(&u)
        .map(|(x, u)| {
            let g = Tensor::<3>::from_inner(x.grad(&grads).unwrap());
            (g * u.clone()).sum().into_scalar::<f32>() as f64
        })
        .sum();
    let eps = 1e-2;
    let shifted = |sign: f32| {
        let x = std::array::from_fn(|i| qkv[i].clone() + u[i].clone() * (sign * eps));
        total(f(x, 0.3))
    };
    let numeric = (shifted(1.0) - shifted(-1.0)) / (2.0 * eps as f64);
    let error = (along - numeric).abs() / numeric.abs().max(1.0);
    assert!(
        error < 1e-2,
        "⟨∇f, u⟩ {along} vs finite differences {numeric}"
    );
    let (with, again) = (total(f(qkv.clone(), 0.3)), total(f(qkv.clone(), 0.3)));
    assert_eq!(with, again, "the same seed draws the same mask");
    assert!(
        (with - total(f(qkv, 0.0))).abs() > 1e-3,
        "dropout changes nothing"
    );
}

/// The encoder's tokens at inference (the fused kernel) and in training (the training op, dropout
/// off), the same weights: a batch padded to 300 steps and one of 30; both windows.
#[test]
fn encoder_tokens_agree_in_inference_and_training() {
    let d_model = ActionEncoderConfig::default().d_model;
    // Heads of 64 dims (16 at a time in the kernels) and one of 40 (then pairs).
    for (causal, d_model, heads) in [(false, d_model, 4), (true, d_model, 4), (false, 40, 1)] {
        let config = ActionEncoderConfig {
            dropout: 0.0,
            causal,
            d_model,
            heads,
            ..Default::default()
        };
        let space = ActionSpace::Continuous { dim: 3 };
        let mut rng = Rng::new(21);
        let mut draw =
            |n: usize| -> Vec<f32> { (0..n).map(|_| 2.0 * rng.uniform() as f32 - 1.0).collect() };
        let (a, b, c, d) = (draw(300 * 3), draw(150 * 3), draw(47 * 3), draw(30 * 3));
        let tokens = |device: &Device, seqs: &[&[f32]]| -> Vec<f32> {
            let encoder = reinit(ActionEncoder::new(&config, space, device), 22);
            let batch = ActionBatch::new(space, seqs, device).unwrap();
            let x = values(encoder.tokens(&batch));
            let (t, width) = (batch.steps(), config.d_model);
            // The real steps only: padded ones are unspecified.
            let real = |(n, len): (usize, &usize)| x[n * t * width..][..len * width].to_vec();
            batch.lengths.iter().enumerate().flat_map(real).collect()
        };
        for seqs in [vec![&a[..], &b, &c], vec![&d[..]]] {
            let inference = tokens(&Device::flex(), &seqs);
            let training = tokens(&Device::flex().autodiff(), &seqs);
            let diff = scaled_diff(&inference, &training);
            assert!(
                diff < 1e-5,
                "{} sequences, causal {causal}: {diff:e}",
                seqs.len()
            );
        }
    }
}
