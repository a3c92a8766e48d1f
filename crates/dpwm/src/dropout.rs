//! Dropout with PyTorch's semantics: during training each element is zeroed with probability
//! `p` and the rest are scaled by `1 / (1 − p)`; at inference it is the identity.
//!
//! Same contract as `burn::nn::Dropout` (active only on an autodiff device), but the mask comes
//! from SplitMix64 in one pass instead of one ChaCha float draw per element, which cost ~16 % of
//! a training step (docs/benchmarks.md). Each call seeds its stream with one draw from the
//! device's RNG, so `device.seed(s)` still makes a run repeatable.

use burn::module::Module;
use burn::tensor::{Distribution, Tensor, TensorData};

use crate::init::Rng;

#[derive(Module, Debug)]
pub struct Dropout {
    pub prob: f64,
}

impl Dropout {
    /// `prob` in `[0, 1)`; validated with the rest of the model config.
    pub fn new(prob: f64) -> Self {
        Self { prob }
    }

    pub fn forward<const D: usize>(&self, x: Tensor<D>) -> Tensor<D> {
        let device = x.device();
        if self.prob == 0.0 || !device.is_autodiff() {
            return x;
        }
        // Two uniform f32 draws give the stream its seed (their bit patterns, 46 random bits).
        let draw: Vec<f32> = Tensor::<1>::random([2], Distribution::Default, &device)
            .into_data()
            .try_into_vec::<f32>()
            .expect("f32 draws");
        let mut rng = Rng::new(((draw[0].to_bits() as u64) << 32) | draw[1].to_bits() as u64);
        let shape = x.shape();
        let n = shape.num_elements();
        let threshold = (self.prob * 4_294_967_296.0) as u64; // drop when a u32 draw is below
        let keep = (1.0 / (1.0 - self.prob)) as f32;
        let mut mask = Vec::with_capacity(n + 1);
        while mask.len() < n {
            let r = rng.next_u64();
            for half in [r & 0xFFFF_FFFF, r >> 32] {
                mask.push(if half < threshold { 0.0 } else { keep });
            }
        }
        mask.truncate(n);
        x * Tensor::from_data(TensorData::new(mask, shape), &device)
    }
}
