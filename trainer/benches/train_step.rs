//! Training throughput (samples/s) of one optimizer step — forward, backward, Adam — for the DPWM
//! state model on cheetah-run shapes, K ~ U{1..100}, per preset, CPU backend and number of shards
//! (the batch's parallel parts; rayon's threads: `RAYON_NUM_THREADS`), and for the Pong pixel
//! DPWM of the demo (preset cpu-recipe, batch 16, K drawn as its config draws it, `mix` up to 400).
//! `cargo bench -p dpwm-trainer --bench train_step [--features ndarray,wgpu]`; figures in
//! docs/benchmarks.md (wgpu: docs/gpu.md).

use burn::tensor::{Device, Tensor, TensorData};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use dpwm::rng::Rng;
use dpwm::{ActionBatch, ActionSpace, ModelConfig, Network};
use dpwm_trainer::optim::Adam;
use dpwm_trainer::train::{Part, train_step};
use dpwm_trainer::windows::{HorizonDist, sample_k};

/// The shapes of one benchmarked step.
struct Shapes {
    space: ActionSpace,
    /// Values per observation (a state, or a `3×160×160` frame).
    obs: usize,
    horizons: HorizonDist,
    k_max: usize,
}

const STATE: Shapes = Shapes {
    space: ActionSpace::Continuous { dim: 6 },
    obs: 18,
    horizons: HorizonDist::Uniform,
    k_max: 100,
};
const PONG: Shapes = Shapes {
    space: ActionSpace::Discrete { n: 4 },
    obs: 3 * 160 * 160,
    horizons: HorizonDist::Mix,
    k_max: 400,
};

/// A batch dealt into `shards` shards of 4 parts of similar K each (as `train::shards` cuts it).
fn inputs(device: &Device, shapes: &Shapes, batch: usize, shards: usize) -> Vec<Vec<Part>> {
    let mut rng = Rng::new(1);
    let mut seqs: Vec<Vec<f32>> = (0..batch)
        .map(|_| {
            let k = sample_k(&mut rng, shapes.horizons, shapes.k_max);
            (0..k * shapes.space.step_len())
                .map(|_| match shapes.space {
                    ActionSpace::Discrete { n } => rng.range(0, n - 1) as f32,
                    ActionSpace::Continuous { .. } => (2.0 * rng.uniform() - 1.0) as f32,
                })
                .collect()
        })
        .collect();
    seqs.sort_by_key(Vec::len);
    let mut values = |n: usize| {
        let v: Vec<f32> = (0..n * shapes.obs).map(|_| rng.normal() as f32).collect();
        Tensor::from_data(TensorData::new(v, [n, shapes.obs]), device)
    };
    (0..shards)
        .map(|s| {
            let mine: Vec<&Vec<f32>> = seqs.iter().skip(s).step_by(shards).collect();
            mine.chunks(mine.len().div_ceil(4))
                .map(|chunk| {
                    let refs: Vec<&[f32]> = chunk.iter().map(|v| v.as_slice()).collect();
                    let actions = ActionBatch::new(shapes.space, &refs, device).unwrap();
                    Part {
                        obs: values(chunk.len()),
                        actions,
                        target: values(chunk.len()),
                        weight: None,
                        ball: None,
                        horizons: None,
                    }
                })
                .collect()
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    // As `dpwm` itself runs.
    dpwm_trainer::memory::keep_freed_memory();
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
        let steps = [
            ("cheetah-run", "cpu-small", 64, &STATE),
            ("cheetah-run", "paper", 256, &STATE),
            ("pong", "cpu-recipe", 16, &PONG),
        ];
        for (env, preset, batch, shapes) in steps {
            for shards in [1, 2] {
                if gpu && (preset != "cpu-small" || shards == 2) {
                    continue;
                }
                let device = dpwm_trainer::backend::device(backend).unwrap().autodiff();
                let config = ModelConfig::preset("dpwm", preset, env).unwrap();
                let mut net = Some(Network::new(&config, 0, &device).unwrap());
                let mut adam = Adam::default();
                let parts = inputs(&device, shapes, batch, shards);
                let name = match env {
                    "pong" => format!("{backend}/pong-{preset}/batch{batch}/shards{shards}"),
                    _ => format!("{backend}/{preset}/batch{batch}/shards{shards}"),
                };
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
