//! Dropout fused into `φ`'s GELU and residual adds (`fused::gelu_dropout`, `fused::add_dropout`,
//! burn-flex training) against the separate ops (`Dropout::forward` after the same GELU without
//! dropout, and before a plain add): the same values and gradients, bit for bit, from the same
//! seed, and the stream left where the separate ops leave it.

use burn::tensor::{Device, Tensor, TensorData};
use dpwm::dropout::{Dropout, training};
use dpwm::fused;
use dpwm::rng::Rng;

fn draw(shape: [usize; 3], seed: u64, device: &Device) -> Tensor<3> {
    let mut rng = Rng::new(seed);
    let v = (0..shape.iter().product())
        .map(|_| 2.0 * rng.normal() as f32)
        .collect();
    Tensor::from_data(TensorData::new(v, shape), device)
}

type Op<'a> = &'a dyn Fn(Tensor<3>, Tensor<3>) -> Tensor<3>;

fn values(x: Tensor<3>) -> Vec<f32> {
    x.into_data().try_to_vec::<f32>().unwrap()
}

/// `f(x, h)` followed by one more dropout (so the stream's position after `f` counts), and the
/// gradients of `Σ w ⊙ ·` with respect to `x` and `h`.
fn run(f: Op, x: &Tensor<3>, h: &Tensor<3>) -> [Vec<f32>; 3] {
    let (x, h) = (x.clone().require_grad(), h.clone().require_grad());
    let w = draw(x.dims(), 9, &x.device());
    let y = training(5, || Dropout::new(0.3).forward(f(x.clone(), h.clone())));
    let grads = (y.clone() * w).sum().backward();
    let grad = |t: &Tensor<3>| {
        t.grad(&grads)
            .map_or_else(Vec::new, |g| values(Tensor::from_inner(g)))
    };
    [values(y), grad(&x), grad(&h)]
}

#[test]
fn fused_dropout_matches_the_separate_ops() {
    let device = Device::flex().autodiff();
    // 4810 values: the factors are drawn in chunks of 2048, and an odd count ends mid-draw.
    let shape = [2, 37, 65];
    let (x, h) = (draw(shape, 1, &device), draw(shape, 2, &device));
    for prob in [0.1, 0.5] {
        let (d, none) = (Dropout::new(prob), Dropout::new(0.0));
        let cases: [(&str, Op, Op); 2] = [
            (
                "gelu",
                &|x, h| fused::gelu_dropout(x * h, d.prob),
                &|x, h| d.forward(fused::gelu_dropout(x * h, none.prob)),
            ),
            ("add", &|x, h| fused::add_dropout(x, h, d.prob), &|x, h| {
                x + d.forward(h)
            }),
        ];
        for (name, fused, separate) in cases {
            let (got, want) = (run(fused, &x, &h), run(separate, &x, &h));
            for (what, (a, b)) in ["y", "dx", "dh"].iter().zip(got.iter().zip(&want)) {
                assert!(
                    !b.is_empty() && b.iter().any(|v| *v != 0.0),
                    "{name} {what}: empty"
                );
                let first = a
                    .iter()
                    .zip(b)
                    .position(|(x, y)| x.to_bits() != y.to_bits());
                assert_eq!(first, None, "{name}, p {prob}: {what} differs first there");
            }
            // `dh` is 0 where either mask drops: with probability 1 − (1 − p)(1 − 0.3).
            let zeros = want[2].iter().filter(|v| **v == 0.0).count() as f64;
            let (dropped, expected) = (zeros / want[2].len() as f64, 1.0 - (1.0 - prob) * 0.7);
            assert!(
                (dropped - expected).abs() < 0.05,
                "{name}, p {prob}: {dropped} dropped"
            );
        }
    }
}
