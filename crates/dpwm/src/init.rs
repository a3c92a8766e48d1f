//! Seeded, thread-independent parameter initialization.
//!
//! burn's CPU backends draw from one global RNG, so two models built at once on two threads
//! would interleave their draws. We instead redraw every parameter from its own stream, seeded by
//! `(seed, parameter path)`, with PyTorch's default schemes: Linear/Conv/ConvTranspose weights and
//! biases `U(-1/√fan_in, 1/√fan_in)` (`fan_in` as PyTorch computes it from the weight), Embedding
//! `N(0, 1)`, norms ones and zeros. The same seed gives the same weights on every target.

use burn::module::{Module, Param};
use burn::tensor::{Tensor, TensorData};

use crate::param_path::{self, ParamMapper, ParamPath};
use crate::rng::Rng;

/// FNV-1a, to turn a parameter path into a stream seed.
fn hash(seed: u64, path: &str) -> u64 {
    path.bytes().fold(0xcbf2_9ce4_8422_2325 ^ seed, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

struct Reinit {
    seed: u64,
    /// `fan_in` of the enclosing layer, found from its weight (visited before its bias).
    fan_in: usize,
}

impl ParamMapper for Reinit {
    fn param<const D: usize>(
        &mut self,
        at: &ParamPath,
        param: Param<Tensor<D>>,
    ) -> Param<Tensor<D>> {
        // `lazy_shape`: burn's own (ChaCha) initialization never runs; these values replace it.
        let dims = param.lazy_shape().dims::<D>();
        let n: usize = dims.iter().product();
        let (layer, name) = (at.layer(), at.name());
        let mut rng = Rng::new(hash(self.seed, &at.dotted()));
        let values: Vec<f32> = match (layer, name) {
            ("Struct:Embedding", _) => (0..n).map(|_| rng.normal() as f32).collect(),
            ("Struct:LayerNorm" | "Struct:GroupNorm", "gamma") => vec![1.0; n],
            ("Struct:LayerNorm" | "Struct:GroupNorm", "beta") => vec![0.0; n],
            (_, "weight") => {
                self.fan_in = match (layer, D) {
                    ("Struct:Linear", _) => dims[0],
                    // PyTorch takes fan_in from dim 1 for Conv (in/groups) and ConvTranspose (out/groups).
                    (_, 4) => dims[1] * dims[2] * dims[3],
                    _ => dims[D - 1],
                };
                uniform(&mut rng, n, self.fan_in)
            }
            _ => uniform(&mut rng, n, self.fan_in.max(1)),
        };
        let device = param.lazy_device();
        let id = param.id;
        param.transform_for_load(
            Tensor::from_data(TensorData::new(values, dims), &device),
            id,
        )
    }
}

fn uniform(rng: &mut Rng, n: usize, fan_in: usize) -> Vec<f32> {
    let bound = 1.0 / (fan_in as f64).sqrt();
    (0..n)
        .map(|_| ((2.0 * rng.uniform() - 1.0) * bound) as f32)
        .collect()
}

/// Redraws every float parameter of `module` from `seed` (see the module docs).
pub fn reinit<M: Module>(module: M, seed: u64) -> M {
    param_path::map(module, &mut Reinit { seed, fan_in: 1 })
}
