//! LayerNorm over the last axis, `y = γ·(x − μ)/√(σ² + ε) + β`, with its own backward on
//! burn-flex for training: the pre-norm layers of `φ` and every block of `g` (Sec. 2.3).
//!
//! burn's autodiff runs LayerNorm as the ten ops it is made of, each a pass over the tokens with
//! its own node, and more passes backward. Here the forward is one pass that keeps
//! `x̂ = (x − μ)/σ` and `1/σ` per row, and the backward one more:
//! `dx = (1/σ)·(g·γ − mean(g·γ) − x̂·mean(g·γ·x̂))`, `dγ = Σ g·x̂`, `dβ = Σ g` over the rows.
//! Inference on burn-flex runs the same forward (its statistics in one fixed order on every
//! target, where burn-flex's reductions follow the CPU's vector width); other backends run
//! burn's LayerNorm.

use burn::backend::flex::{Flex, FlexTensor};
use burn::backend::tensor::FloatTensor;
use burn::backend::{Backend, DType, Dispatch, backend_extension};
use burn::nn::{LayerNorm, LayerNormConfig};
use burn::tensor::{Shape, Tensor};

use super::kernel::{
    contiguous, lane_sum, on_cpu_inference, on_cpu_training, tensor, values, wide,
};

/// LayerNorm as a backend operation; autodiff (feature `autodiff`) adds the backward pass.
#[backend_extension(Flex, Autodiff: cfg(feature = "autodiff"))]
pub trait LayerNormOps: Backend {
    /// burn's LayerNorm (the default body), with `β`.
    fn fused_layer_norm(
        x: FloatTensor<Self>,
        gamma: FloatTensor<Self>,
        beta: FloatTensor<Self>,
        epsilon: f64,
    ) -> FloatTensor<Self> {
        Self::layer_norm(x, gamma, Some(beta), epsilon)
    }
}

impl LayerNormOps for Flex {
    fn fused_layer_norm(
        x: FlexTensor,
        gamma: FlexTensor,
        beta: FlexTensor,
        epsilon: f64,
    ) -> FlexTensor {
        let shape = x.layout().shape().clone();
        tensor(normalize(x, gamma, beta, epsilon, None), shape)
    }
}

/// `norm(x)`: on burn-flex the kernel below (with its own backward on an autodiff device);
/// burn's elsewhere. For
/// LayerNorms built with the default `ε` (`LayerNormConfig::new(d)`, as every one of the model
/// crate): burn keeps `ε` private, so this cannot read another one.
pub fn layer_norm<const D: usize>(norm: &LayerNorm, x: Tensor<D>) -> Tensor<D> {
    let device = x.device();
    let [width] = norm.gamma.dims();
    let fits = x.dtype() == DType::F32 && x.dims()[D - 1] == width;
    let ours = on_cpu_training(&device) || on_cpu_inference(&device);
    let Some(beta) = norm.beta.as_ref().filter(|_| ours && fits) else {
        return norm.forward(x);
    };
    let epsilon = LayerNormConfig::new(width).epsilon;
    Tensor::from_dispatch(<Dispatch as LayerNormOps>::fused_layer_norm(
        x.into_dispatch(),
        norm.gamma.val().into_dispatch(),
        beta.val().into_dispatch(),
        epsilon,
    ))
}

/// The kernels behind the autodiff op (f32, last axis).
pub trait LayerNormKernels: Backend {
    /// `[y, x̂, 1/σ]`, `1/σ` one value per row.
    fn layer_norm_forward(
        x: FloatTensor<Self>,
        gamma: FloatTensor<Self>,
        beta: FloatTensor<Self>,
        epsilon: f64,
    ) -> [FloatTensor<Self>; 3];

    /// `[dx, dγ, dβ]` from the saved `x̂`, `1/σ` and `γ`, and the output's gradient `g`.
    fn layer_norm_backward(
        xhat: FloatTensor<Self>,
        rstd: FloatTensor<Self>,
        gamma: FloatTensor<Self>,
        grad: FloatTensor<Self>,
    ) -> [FloatTensor<Self>; 3];
}

impl LayerNormKernels for Flex {
    fn layer_norm_forward(
        x: FlexTensor,
        gamma: FlexTensor,
        beta: FlexTensor,
        epsilon: f64,
    ) -> [FlexTensor; 3] {
        let shape = x.layout().shape().clone();
        let mut saved = (Vec::new(), Vec::new());
        let y = normalize(x, gamma, beta, epsilon, Some(&mut saved));
        let rows = Shape::from(vec![saved.1.len()]);
        [
            tensor(y, shape.clone()),
            tensor(saved.0, shape),
            tensor(saved.1, rows),
        ]
    }

    fn layer_norm_backward(
        xhat: FlexTensor,
        rstd: FlexTensor,
        gamma: FlexTensor,
        grad: FlexTensor,
    ) -> [FlexTensor; 3] {
        let (xhat, rstd, gamma) = (contiguous(xhat), contiguous(rstd), contiguous(gamma));
        let mut grad = contiguous(grad);
        let shape = gamma.layout().shape().clone();
        let (hs, rs, g) = (values(&xhat), values(&rstd), values(&gamma));
        let (n, d) = (hs.len(), g.len());
        let (mut dgamma, mut dbeta) = (vec![0.0f64; d], vec![0.0f64; d]);
        let dys = &mut grad.storage_mut::<f32>()[..n];
        wide(
            #[inline(always)]
            || {
                let rows = dys.chunks_exact_mut(d).zip(hs.chunks_exact(d));
                for ((dy, h), &r) in rows.zip(rs) {
                    for j in 0..d {
                        dgamma[j] += (dy[j] * h[j]) as f64;
                        dbeta[j] += dy[j] as f64;
                    }
                    let (a, b) = row_sums(dy, g, h);
                    let (a, b) = ((a / d as f64) as f32, (b / d as f64) as f32);
                    for j in 0..d {
                        dy[j] = r * (dy[j] * g[j] - a - h[j] * b);
                    }
                }
            },
        );
        let narrow = |v: Vec<f64>| v.into_iter().map(|x| x as f32).collect();
        let (dgamma, dbeta) = (narrow(dgamma), narrow(dbeta));
        [grad, tensor(dgamma, shape.clone()), tensor(dbeta, shape)]
    }
}

/// `y = γ·x̂ + β` row by row, the statistics as [`lane_sum`]s in f64; with `saved`, also `x̂` and
/// `1/σ` per row (for the backward).
fn normalize(
    x: FlexTensor,
    gamma: FlexTensor,
    beta: FlexTensor,
    epsilon: f64,
    mut saved: Option<&mut (Vec<f32>, Vec<f32>)>,
) -> Vec<f32> {
    let (x, gamma, beta) = (contiguous(x), contiguous(gamma), contiguous(beta));
    let (xs, g, b) = (values(&x), values(&gamma), values(&beta));
    let (n, d) = (xs.len(), g.len());
    let mut y = vec![0.0f32; n];
    if let Some((xhat, rstd)) = saved.as_deref_mut() {
        (*xhat, *rstd) = (vec![0.0f32; n], Vec::with_capacity(n / d.max(1)));
    }
    wide(
        #[inline(always)]
        || {
            for (i, (row, y)) in xs.chunks_exact(d).zip(y.chunks_exact_mut(d)).enumerate() {
                let mean = lane_sum(row, |x| x) / d as f64;
                let var = lane_sum(row, |x| (x - mean) * (x - mean)) / d as f64;
                let (mean, r) = (mean as f32, (1.0 / (var + epsilon).sqrt()) as f32);
                match saved.as_deref_mut() {
                    Some((xhat, rstd)) => {
                        let h = &mut xhat[i * d..][..d];
                        for j in 0..d {
                            h[j] = (row[j] - mean) * r;
                            y[j] = h[j] * g[j] + b[j];
                        }
                        rstd.push(r);
                    }
                    None => {
                        for j in 0..d {
                            y[j] = (row[j] - mean) * r * g[j] + b[j];
                        }
                    }
                }
            }
        },
    );
    y
}

/// `(Σ a·b, Σ a·b·c)` in f64, in 8 running sums each so the loop vectorizes.
#[inline(always)]
fn row_sums(a: &[f32], b: &[f32], c: &[f32]) -> (f64, f64) {
    let (a8, b8, c8) = (a.chunks_exact(8), b.chunks_exact(8), c.chunks_exact(8));
    let rest = a8
        .remainder()
        .iter()
        .zip(b8.remainder())
        .zip(c8.remainder());
    let (mut s, mut t) = rest.fold((0.0, 0.0), |(s, t), ((&a, &b), &c)| {
        let ab = a as f64 * b as f64;
        (s + ab, t + ab * c as f64)
    });
    let (mut s8, mut t8) = ([0.0f64; 8], [0.0f64; 8]);
    for ((a, b), c) in a8.zip(b8).zip(c8) {
        for k in 0..8 {
            let ab = a[k] as f64 * b[k] as f64;
            s8[k] += ab;
            t8[k] += ab * c[k] as f64;
        }
    }
    s += s8.iter().sum::<f64>();
    t += t8.iter().sum::<f64>();
    (s, t)
}

#[cfg(feature = "autodiff")]
mod autodiff {
    use burn::backend::Autodiff;
    use burn::backend::autodiff::checkpoint::strategy::CheckpointStrategy;
    use burn::backend::tensor::FloatTensor;

    use super::super::backward::{Grads, record};
    use super::{LayerNormKernels, LayerNormOps};

    impl<B: LayerNormKernels, C: CheckpointStrategy> LayerNormOps for Autodiff<B, C> {
        fn fused_layer_norm(
            x: FloatTensor<Self>,
            gamma: FloatTensor<Self>,
            beta: FloatTensor<Self>,
            epsilon: f64,
        ) -> FloatTensor<Self> {
            let ((x, x_node), (gamma, gamma_node)) = (x.into_parts(), gamma.into_parts());
            let (beta, beta_node) = beta.into_parts();
            // Keeps `x̂`, `1/σ` and `γ`; gives `x`, `γ` and `β` their gradients.
            let grads: Grads<B, (), [FloatTensor<B>; 3], 3> = |(), [xhat, rstd, gamma], grad, _| {
                B::layer_norm_backward(xhat, rstd, gamma, grad).map(Some)
            };
            record::<B, C, _, _, _, 3>(
                [x_node, gamma_node, beta_node],
                (x, gamma, beta),
                ((), grads),
                |(x, gamma, beta)| {
                    let [y, xhat, rstd] = B::layer_norm_forward(x, gamma.clone(), beta, epsilon);
                    (y, [xhat, rstd, gamma])
                },
                |(x, gamma, beta)| B::layer_norm(x, gamma, Some(beta), epsilon),
            )
        }
    }
}
