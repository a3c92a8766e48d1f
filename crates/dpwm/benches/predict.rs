//! Native inference latency of `Model::predict`, the calls `benches/node/predict.mjs` times in
//! wasm: the paper-size state DPWM (cheetah-run) at K = 1, 16, 100, 200, 400, batch 1 and 64;
//! the Pong pixel DPWM (cpu-small and paper) for one frame at K = 16 (from the frame, and from
//! its cached `encode`) and a 70-frame prefix trajectory. `RAYON_NUM_THREADS=1 cargo bench -p dpwm --bench predict` for one thread.

use std::time::Duration;

use burn::tensor::Device;
use criterion::{Criterion, criterion_group, criterion_main};
use dpwm::{Model, ModelConfig};

fn model(env: &str, preset: &str) -> Model {
    let config = ModelConfig::preset("dpwm", preset, env).unwrap();
    Model::new(config, env, 0, &Device::flex()).unwrap()
}

fn state(c: &mut Criterion) {
    let m = model("cheetah-run", "paper");
    let obs = vec![0.1f32; 18];
    let mut g = c.benchmark_group("state paper");
    g.sample_size(10).measurement_time(Duration::from_secs(3));
    for k in [1, 16, 100, 200, 400] {
        let a: Vec<f32> = (0..k * 6).map(|i| (i as f32).sin()).collect();
        g.bench_function(format!("predict K={k} batch 1"), |b| {
            b.iter(|| m.predict(&obs, &[&a]).unwrap())
        });
    }
    let a: Vec<f32> = (0..100 * 6).map(|i| (i as f32).sin()).collect();
    let obs64 = vec![0.1f32; 64 * 18];
    let batch = vec![a.as_slice(); 64];
    g.bench_function("predict K=100 batch 64", |b| {
        b.iter(|| m.predict(&obs64, &batch).unwrap())
    });
}

fn pixels(c: &mut Criterion) {
    for preset in ["cpu-small", "paper"] {
        let m = model("pong", preset);
        let frame = vec![0.15f32; 3 * 160 * 160];
        let a: Vec<f32> = (0..70).map(|i| (i % 4) as f32).collect();
        let mut g = c.benchmark_group(format!("pong {preset}"));
        g.sample_size(10).measurement_time(Duration::from_secs(3));
        g.bench_function("predict 1 frame K=16", |b| {
            b.iter(|| m.predict(&frame, &[&a[..16]]).unwrap())
        });
        let s0 = m.encode(&frame).unwrap();
        g.bench_function("predict_encoded 1 frame K=16", |b| {
            b.iter(|| m.predict_encoded(&s0, &[&a[..16]]).unwrap())
        });
        g.bench_function("predict_prefixes 70 frames", |b| {
            b.iter(|| m.predict_prefixes(&frame, &a).unwrap())
        });
    }
}

criterion_group!(benches, state, pixels);
criterion_main!(benches);
