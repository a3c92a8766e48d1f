//! Training throughput (samples/s) of one optimizer step — forward, backward, Adam — for the DPWM
//! state model on cheetah-run shapes, K ~ U{1..100}, per preset, CPU backend and number of shards
//! (the batch's parallel parts; rayon's threads: `RAYON_NUM_THREADS`).
//! `cargo bench -p dpwm-trainer --bench train_step [--features ndarray,wgpu]`; figures in
//! docs/benchmarks.md (wgpu: docs/gpu.md).

use burn::tensor::{Device, Tensor, TensorData};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use dpwm::rng::Rng;
use dpwm::{ActionBatch, ActionSpace, ModelConfig, Network};
use dpwm_trainer::optim::Adam;
use dpwm_trainer::train::{Part, train_step};

/// A batch dealt into `shards` shards of 4 parts of similar K each (as `train::shards` cuts it).
fn inputs(device: &Device, batch: usize, shards: usize) -> Vec<Vec<Part>> {
    let mut rng = Rng::new(1);
    let mut seqs: Vec<Vec<f32>> = (0..batch)
        .map(|_| {
            (0..rng.range(1, 100) * 6)
                .map(|_| (2.0 * rng.uniform() - 1.0) as f32)
                .collect()
        })
        .collect();
    seqs.sort_by_key(Vec::len);
    let mut values = |n: usize| {
        let v: Vec<f32> = (0..n * 18).map(|_| rng.normal() as f32).collect();
        Tensor::from_data(TensorData::new(v, [n, 18]), device)
    };
    (0..shards)
        .map(|s| {
            let mine: Vec<&Vec<f32>> = seqs.iter().skip(s).step_by(shards).collect();
            mine.chunks(mine.len().div_ceil(4))
                .map(|chunk| {
                    let refs: Vec<&[f32]> = chunk.iter().map(|v| v.as_slice()).collect();
                    let actions =
                        ActionBatch::new(ActionSpace::Continuous { dim: 6 }, &refs, device)
                            .unwrap();
                    Part {
                        obs: values(chunk.len()),
                        actions,
                        target: values(chunk.len()),
                        weight: None,
                        horizons: None,
                    }
                })
                .collect()
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("train_step");
    group
        .sample_size(10)
        .warm_up_time(std::time::Duration::from_secs(1));
    for backend in dpwm_trainer::backend::available() {
        if backend == "cuda" {
            continue; // no CUDA device here
        }
        // wgpu (built with --features wgpu): here lavapipe, a Vulkan driver on the CPU
        // (docs/gpu.md); its cpu-small step only, one shard.
        let gpu = backend == "wgpu";
        for (preset, batch) in [("cpu-small", 64), ("paper", 256)] {
            for shards in [1, 2] {
                if gpu && (preset == "paper" || shards == 2) {
                    continue;
                }
                let device = dpwm_trainer::backend::device(backend).unwrap().autodiff();
                let config = ModelConfig::preset("dpwm", preset, "cheetah-run").unwrap();
                let mut net = Some(Network::new(&config, 0, &device).unwrap());
                let mut adam = Adam::default();
                let parts = inputs(&device, batch, shards);
                let name = format!("{backend}/{preset}/batch{batch}/shards{shards}");
                group.throughput(Throughput::Elements(batch as u64));
                group.bench_function(name, |b| {
                    b.iter(|| {
                        let s = train_step(net.take().unwrap(), &mut adam, &parts, 0, 3e-4, 1.0);
                        net = Some(s.net);
                        s.loss
                    })
                });
            }
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
