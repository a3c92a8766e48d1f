//! Shared helpers for the integration tests.
#![allow(dead_code)] // each test binary uses a subset

use burn::tensor::Device;
use dpwm::rng::Rng;
use dpwm::{Model, ModelConfig};

pub fn device() -> Device {
    Device::flex()
}

pub fn model(kind: &str, preset: &str, env: &str, seed: u64) -> Model {
    Model::new(
        ModelConfig::preset(kind, preset, env).unwrap(),
        env,
        seed,
        &device(),
    )
    .unwrap()
}

/// `n` values uniform in `[-1, 1)`.
pub fn values(rng: &mut Rng, n: usize) -> Vec<f32> {
    (0..n).map(|_| (2.0 * rng.uniform() - 1.0) as f32).collect()
}

/// `k` discrete actions in `0..n`.
pub fn discrete(rng: &mut Rng, k: usize, n: usize) -> Vec<f32> {
    (0..k).map(|_| rng.range(0, n - 1) as f32).collect()
}

pub fn max_abs_diff(a: &[f32], b: &[f32]) -> f32 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f32::max)
}
