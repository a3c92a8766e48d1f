//! `SiLU(GroupNorm(x))` on `[B, C, H, W]`, every block of `E` and `D` (App. `app:hyper`), in two
//! passes per group, with its own backward on burn-flex for training.
//!
//! burn runs it as a dozen element-wise ops, each a pass over the frame with its own node, and
//! more backward. Per group of `m` values: `x̂ = (x − μ)/σ`, `y = γ_c·x̂ + β_c`, `z = y·s(y)`
//! with `s` the logistic function. Backward from `dz`: `dy = dz·s(y)·(1 + y·(1 − s(y)))`,
//! `dγ_c = Σ dy·x̂`, `dβ_c = Σ dy` and, with `d = dy·γ_c`,
//! `dx = (1/σ)·(d − mean(d) − x̂·mean(d·x̂))` over the group, from the saved `x̂` and `1/σ`.

use burn::backend::flex::{Flex, FlexTensor};
use burn::backend::tensor::FloatTensor;
use burn::backend::{Backend, DType, Dispatch, backend_extension};
use burn::nn::GroupNorm;
use burn::tensor::{Shape, Tensor, activation};

use super::kernel::{
    contiguous, exp, lane_dot, lane_sum, on_cpu_inference, on_cpu_training, tensor, values, wide,
};

/// `SiLU(GroupNorm(x))` as a backend operation; autodiff (feature `autodiff`) adds the
/// backward pass. Flex only (the function below sends every other device to burn's ops).
#[backend_extension(Flex, Autodiff: cfg(feature = "autodiff"))]
pub trait GroupNormOps: Backend {
    /// `SiLU(γ·x̂ + β)` over `groups` groups of channels.
    fn group_norm_silu(
        x: FloatTensor<Self>,
        gamma: FloatTensor<Self>,
        beta: FloatTensor<Self>,
        groups: usize,
        epsilon: f64,
    ) -> FloatTensor<Self>;
}

/// The kernels behind the autodiff op.
pub trait GroupNormKernels: GroupNormOps {
    /// `[z, x̂, 1/σ]`, `1/σ` one value per sample and group.
    fn group_norm_silu_forward(
        x: FloatTensor<Self>,
        gamma: FloatTensor<Self>,
        beta: FloatTensor<Self>,
        groups: usize,
        epsilon: f64,
    ) -> [FloatTensor<Self>; 3];

    /// `[dx, dγ, dβ]` from the saved `x̂`, `1/σ`, `γ`, `β` and the output's gradient.
    fn group_norm_silu_backward(
        xhat: FloatTensor<Self>,
        rstd: FloatTensor<Self>,
        gamma: FloatTensor<Self>,
        beta: FloatTensor<Self>,
        grad: FloatTensor<Self>,
    ) -> [FloatTensor<Self>; 3];
}

/// `SiLU(norm(x))`: on burn-flex the kernels here (with their backward on an autodiff device),
/// burn's ops elsewhere.
pub fn group_norm_silu(norm: &GroupNorm, x: Tensor<4>) -> Tensor<4> {
    let device = x.device();
    let ours = on_cpu_inference(&device) || on_cpu_training(&device);
    let (Some(gamma), Some(beta)) = (&norm.gamma, &norm.beta) else {
        return activation::silu(norm.forward(x));
    };
    if !ours || !norm.affine || x.dtype() != DType::F32 {
        return activation::silu(norm.forward(x));
    }
    Tensor::from_dispatch(<Dispatch as GroupNormOps>::group_norm_silu(
        x.into_dispatch(),
        gamma.val().into_dispatch(),
        beta.val().into_dispatch(),
        norm.num_groups,
        norm.epsilon,
    ))
}

impl GroupNormOps for Flex {
    fn group_norm_silu(
        x: FlexTensor,
        gamma: FlexTensor,
        beta: FlexTensor,
        groups: usize,
        epsilon: f64,
    ) -> FlexTensor {
        let (gamma, beta) = (contiguous(gamma), contiguous(beta));
        let [_, c, h, w] = x.layout().shape().dims::<4>();
        let mut x = contiguous(x);
        let n = x.layout().num_elements();
        let (g, b) = (values(&gamma), values(&beta));
        if let Some(xs) = x.try_storage_mut::<f32>() {
            // Inference: nothing else holds `x`, so in place.
            forward(&mut xs[..n], [g, b], [c, h * w], groups, epsilon, None);
            return x;
        }
        let mut z = values(&x).to_vec();
        forward(&mut z, [g, b], [c, h * w], groups, epsilon, None);
        tensor(z, x.layout().shape().clone())
    }
}

impl GroupNormKernels for Flex {
    fn group_norm_silu_forward(
        x: FlexTensor,
        gamma: FlexTensor,
        beta: FlexTensor,
        groups: usize,
        epsilon: f64,
    ) -> [FlexTensor; 3] {
        let (x, gamma, beta) = (contiguous(x), contiguous(gamma), contiguous(beta));
        let shape = x.layout().shape().clone();
        let [b, c, h, w] = shape.dims::<4>();
        let mut z = values(&x).to_vec();
        let mut xhat = vec![0f32; z.len()];
        let mut rstd = Vec::with_capacity(b * groups);
        let saved = Some((&mut xhat[..], &mut rstd));
        let params = [values(&gamma), values(&beta)];
        forward(&mut z, params, [c, h * w], groups, epsilon, saved);
        let rows = Shape::from(vec![rstd.len()]);
        [
            tensor(z, shape.clone()),
            tensor(xhat, shape),
            tensor(rstd, rows),
        ]
    }

    fn group_norm_silu_backward(
        xhat: FlexTensor,
        rstd: FlexTensor,
        gamma: FlexTensor,
        beta: FlexTensor,
        grad: FlexTensor,
    ) -> [FlexTensor; 3] {
        let (xhat, rstd) = (contiguous(xhat), contiguous(rstd));
        let (gamma, beta) = (contiguous(gamma), contiguous(beta));
        let mut grad = contiguous(grad);
        let [b, c, h, w] = xhat.layout().shape().dims::<4>();
        let (hs, rs, g, be) = (values(&xhat), values(&rstd), values(&gamma), values(&beta));
        let (plane, groups) = (h * w, rs.len() / b);
        let per_group = c / groups * plane;
        let (mut dgamma, mut dbeta) = (vec![0.0f64; c], vec![0.0f64; c]);
        let dz = &mut grad.storage_mut::<f32>()[..b * c * plane];
        wide(
            #[inline(always)]
            || {
                let chunks = dz
                    .chunks_exact_mut(per_group)
                    .zip(hs.chunks_exact(per_group));
                for (i, ((d, h), &r)) in chunks.zip(rs).enumerate() {
                    let first = (i % groups) * (c / groups);
                    let (mut sum, mut dot) = (0.0f64, 0.0f64);
                    let planes = d.chunks_exact_mut(plane).zip(h.chunks_exact(plane));
                    for (j, (d, h)) in planes.enumerate() {
                        let (gc, bc) = (g[first + j], be[first + j]);
                        for (d, &h) in d.iter_mut().zip(h) {
                            let y = h * gc + bc;
                            let s = 1.0 / (1.0 + exp(-y));
                            *d *= s * (1.0 + y * (1.0 - s));
                        }
                        let (s, t) = (lane_sum(d, |v| v), lane_dot(d, h));
                        dbeta[first + j] += s;
                        dgamma[first + j] += t;
                        sum += s * gc as f64;
                        dot += t * gc as f64;
                        d.iter_mut().for_each(|d| *d *= gc);
                    }
                    let m = per_group as f64;
                    let (a, bb) = ((sum / m) as f32, (dot / m) as f32);
                    for (d, &h) in d.iter_mut().zip(h) {
                        *d = r * (*d - a - h * bb);
                    }
                }
            },
        );
        let narrow = |v: Vec<f64>| v.into_iter().map(|x| x as f32).collect();
        let shape = gamma.layout().shape().clone();
        [
            grad,
            tensor(narrow(dgamma), shape.clone()),
            tensor(narrow(dbeta), shape),
        ]
    }
}

/// `z = SiLU(γ·x̂ + β)` in place, group by group (`[C, H·W]` per sample), the statistics as
/// [`lane_sum`]s in f64; with `saved`, also `x̂` and `1/σ` per group (for the backward).
fn forward(
    v: &mut [f32],
    [gamma, beta]: [&[f32]; 2],
    [c, plane]: [usize; 2],
    groups: usize,
    epsilon: f64,
    mut saved: Option<(&mut [f32], &mut Vec<f32>)>,
) {
    let per_group = c / groups * plane;
    wide(
        #[inline(always)]
        || {
            for (i, group) in v.chunks_exact_mut(per_group).enumerate() {
                let n = group.len() as f64;
                let mean = lane_sum(group, |x| x) / n;
                let var = lane_sum(group, |x| (x - mean) * (x - mean)) / n;
                let inv = (1.0 / (var + epsilon).sqrt()) as f32;
                let mean = mean as f32;
                let first = (i % groups) * (c / groups);
                let xhat = saved.as_mut().map(|(xhat, rstd)| {
                    rstd.push(inv);
                    &mut xhat[i * per_group..][..per_group]
                });
                match xhat {
                    None => {
                        for (j, channel) in group.chunks_exact_mut(plane).enumerate() {
                            let scale = gamma[first + j] * inv;
                            let shift = beta[first + j];
                            for x in channel.iter_mut() {
                                let y = (*x - mean) * scale + shift;
                                *x = y / (1.0 + exp(-y));
                            }
                        }
                    }
                    Some(xhat) => {
                        let planes = group
                            .chunks_exact_mut(plane)
                            .zip(xhat.chunks_exact_mut(plane));
                        for (j, (channel, hs)) in planes.enumerate() {
                            let (g, b) = (gamma[first + j], beta[first + j]);
                            for (x, h) in channel.iter_mut().zip(hs) {
                                *h = (*x - mean) * inv;
                                let y = *h * g + b;
                                *x = y / (1.0 + exp(-y));
                            }
                        }
                    }
                }
            }
        },
    );
}

#[cfg(feature = "autodiff")]
mod autodiff {
    use burn::backend::Autodiff;
    use burn::backend::autodiff::checkpoint::strategy::CheckpointStrategy;
    use burn::backend::tensor::FloatTensor;

    use super::super::backward::{Grads, record};
    use super::{GroupNormKernels, GroupNormOps};

    impl<B: GroupNormKernels, C: CheckpointStrategy> GroupNormOps for Autodiff<B, C> {
        fn group_norm_silu(
            x: FloatTensor<Self>,
            gamma: FloatTensor<Self>,
            beta: FloatTensor<Self>,
            groups: usize,
            epsilon: f64,
        ) -> FloatTensor<Self> {
            let ((x, x_node), (gamma, gamma_node)) = (x.into_parts(), gamma.into_parts());
            let (beta, beta_node) = beta.into_parts();
            // Keeps `x̂`, `1/σ`, `γ` and `β`; gives `x`, `γ` and `β` their gradients.
            let grads: Grads<B, (), [FloatTensor<B>; 4], 3> =
                |(), [xhat, rstd, gamma, beta], grad, _| {
                    B::group_norm_silu_backward(xhat, rstd, gamma, beta, grad).map(Some)
                };
            record::<B, C, _, _, _, 3>(
                [x_node, gamma_node, beta_node],
                (x, gamma, beta),
                ((), grads),
                |(x, gamma, beta)| {
                    let [z, xhat, rstd] =
                        B::group_norm_silu_forward(x, gamma.clone(), beta.clone(), groups, epsilon);
                    (z, [xhat, rstd, gamma, beta])
                },
                |(x, gamma, beta)| B::group_norm_silu(x, gamma, beta, groups, epsilon),
            )
        }
    }
}
