//! RoPE, the rotary position code of `φ`'s queries and keys (Sec. 2.3; `action.rs` documents the
//! form), as one op on the rows of `φ`'s tokens ([`Rows`]): its plain body rotates padded rows
//! with tensor ops (every device but burn-flex); burn-flex rotates the packed rows in place, and
//! trains through an op whose backward is the rotation's transpose (`sin` negated).

use std::sync::Arc;

use burn::backend::flex::{Flex, FlexTensor};
use burn::backend::tensor::FloatTensor;
use burn::backend::{Backend, Dispatch, backend_extension};
use burn::tensor::{Device, Tensor, TensorData};

use super::kernel::{contiguous, on_cpu_training, tensor, values, wide};
use super::rows::Rows;

/// RoPE's `cos` and `sin` for positions `offset..offset + steps` and head size `d`, `[steps, d]`
/// row-major (dims `i` and `i + d / 2` share a frequency); `libm`'s `pow` and `sin`/`cos`, the
/// same bits on every target.
pub fn rope_tables(steps: usize, d: usize, offset: usize, theta: f32) -> (Vec<f32>, Vec<f32>) {
    let freqs: Vec<f32> = (0..d / 2)
        .map(|i| libm::powf(theta, -2.0 * i as f32 / d as f32))
        .collect();
    let (mut cos, mut sin) = (Vec::with_capacity(steps * d), Vec::with_capacity(steps * d));
    for p in offset..offset + steps {
        let (s, c): (Vec<f32>, Vec<f32>) =
            freqs.iter().map(|f| libm::sincosf(p as f32 * f)).unzip();
        for _ in 0..2 {
            cos.extend_from_slice(&c);
            sin.extend_from_slice(&s);
        }
    }
    (cos, sin)
}

/// The rotation of one pass of `φ`, built once and shared by every layer: heads of `dh` dims side
/// by side in each row, step `i` of every sample at position `i`.
#[derive(Clone, Debug)]
pub struct Rope {
    rotation: Rotation,
    /// The plain body's tables, `[1, T, 1, dh]` (padded rows only).
    plain: Option<(Tensor<4>, Tensor<4>)>,
}

/// What the kernels need: where each sample's steps lie among the rows, and the tables `[T, dh]`.
#[derive(Clone, Debug)]
pub struct Rotation {
    lengths: Vec<usize>,
    starts: Vec<usize>,
    dh: usize,
    cos: Arc<[f32]>,
    sin: Arc<[f32]>,
}

impl Rope {
    /// For the rows `rows` lays out, heads of `dh` dims, frequency base `theta`.
    pub fn new(rows: &Rows, dh: usize, theta: f32, device: &Device) -> Self {
        let t = rows.steps;
        let (cos, sin) = rope_tables(t, dh, 0, theta);
        let plain = (!rows.packed).then(|| {
            let table = |v: &[f32]| {
                Tensor::<2>::from_data(TensorData::new(v.to_vec(), [t, dh]), device)
                    .reshape([1, t, 1, dh])
            };
            (table(&cos), table(&sin))
        });
        let rotation = Rotation {
            lengths: rows.lengths.clone(),
            starts: rows.starts.clone(),
            dh,
            cos: cos.into(),
            sin: sin.into(),
        };
        Self { rotation, plain }
    }
}

/// `x: [R, D]` (queries or keys, the heads side by side in `D`) rotated by RoPE, the rows laid
/// out as `rope` was built for.
pub fn rope(x: Tensor<2>, rope: &Rope) -> Tensor<2> {
    if let Some((cos, sin)) = &rope.plain {
        return rope_plain(x, cos, sin);
    }
    let device = x.device();
    if on_cpu_training(&device) {
        let rotation = rope.rotation.clone();
        return Tensor::from_dispatch(<Dispatch as RopeOps>::rotary(x.into_dispatch(), rotation));
    }
    let d = x.dims()[1];
    let mut data = x.into_data();
    let v = data.as_mut_slice::<f32>().expect("float tensors are f32");
    wide(
        #[inline(always)]
        || rotate(v, d, &rope.rotation),
    );
    Tensor::from_data(data, &device)
}

/// The plain body: `x · cos + rotate_half(x) · sin` on the padded rows seen as `[B, T, H, dh]`.
pub fn rope_plain(x: Tensor<2>, cos: &Tensor<4>, sin: &Tensor<4>) -> Tensor<2> {
    let [r, d] = x.dims();
    let [_, t, _, dh] = cos.dims();
    let x = x.reshape([r / t, t, d / dh, dh]);
    let half = dh / 2;
    let x1 = x.clone().narrow(3, 0, half);
    let x2 = x.clone().narrow(3, half, half);
    let rotated = Tensor::cat(vec![x2.neg(), x1], 3);
    (x * cos.clone() + rotated * sin.clone()).reshape([r, d])
}

/// RoPE in place on every head of the samples' rows of `x` (rows of `d`; rotate-half: dim
/// `i < dh / 2` pairs with `i + dh / 2`), as [`rope_plain`] computes it.
#[inline(always)]
fn rotate(x: &mut [f32], d: usize, r: &Rotation) {
    let (dh, cos, sin) = (r.dh, &r.cos[..], &r.sin[..]);
    let half = dh / 2;
    for (&start, &len) in r.starts.iter().zip(&r.lengths) {
        for (i, tokens) in x[start * d..][..len * d].chunks_exact_mut(d).enumerate() {
            let (c, s) = (&cos[i * dh..][..dh], &sin[i * dh..][..dh]);
            for head in tokens.chunks_exact_mut(dh) {
                let (x1, x2) = head.split_at_mut(half);
                for i in 0..half {
                    let (a, b) = (x1[i], x2[i]);
                    x1[i] = a * c[i] - b * s[i];
                    x2[i] = b * c[half + i] + a * s[half + i];
                }
            }
        }
    }
}

/// RoPE as a backend operation (flex, and autodiff with feature `autodiff`):
/// `dx` is `dy` rotated back.
#[backend_extension(Flex, Autodiff: cfg(feature = "autodiff"))]
pub trait RopeOps: Backend {
    /// `x: [R, D]` rotated as [`rope`] does.
    fn rotary(x: FloatTensor<Self>, rotation: Rotation) -> FloatTensor<Self>;
}

impl RopeOps for Flex {
    fn rotary(x: FlexTensor, rotation: Rotation) -> FlexTensor {
        let x = contiguous(x);
        let shape = x.layout().shape().clone();
        let d = shape.dims::<2>()[1];
        let mut v = values(&x).to_vec();
        wide(
            #[inline(always)]
            || rotate(&mut v, d, &rotation),
        );
        tensor(v, shape)
    }
}

#[cfg(feature = "autodiff")]
mod autodiff {
    use burn::backend::Autodiff;
    use burn::backend::autodiff::checkpoint::strategy::CheckpointStrategy;
    use burn::backend::tensor::FloatTensor;

    use super::super::backward::{Grads, record};
    use super::{RopeOps, Rotation};

    impl Rotation {
        /// The inverse rotation, which is also the transpose: `sin` negated.
        fn inverse(&self) -> Self {
            let sin = self.sin.iter().map(|s| -s).collect();
            Self {
                sin,
                ..self.clone()
            }
        }
    }

    impl<B: RopeOps, C: CheckpointStrategy> RopeOps for Autodiff<B, C> {
        fn rotary(x: FloatTensor<Self>, rotation: Rotation) -> FloatTensor<Self> {
            let (x, node) = x.into_parts();
            // Keeps nothing: the rotation is linear.
            let grads: Grads<B, _, _, 1> =
                |rotation: Rotation, (), grad, _| [Some(B::rotary(grad, rotation.inverse()))];
            let tracked = |(x, rotation)| (B::rotary(x, rotation), ());
            let untracked = |(x, rotation)| B::rotary(x, rotation);
            let inputs = (x, rotation.clone());
            record::<B, C, _, _, _, 1>([node], inputs, (rotation, grads), tracked, untracked)
        }
    }
}
