//! Training throughput (samples/s) of one optimizer step — forward, backward, Adam — for the DPWM
//! state model on cheetah-run shapes, K ~ U{1..100}, per preset and CPU backend.
//! `cargo bench -p dpwm-trainer --bench train_step [--features ndarray]`; figures in docs/benchmarks.md.

use burn::tensor::{Device, Tensor, TensorData};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use dpwm::init::Rng;
use dpwm::{ActionBatch, ActionSpace, ModelConfig, Network};
use dpwm_trainer::optim::Adam;
use dpwm_trainer::train::train_step;

fn inputs(device: &Device, batch: usize) -> (Tensor<2>, ActionBatch, Tensor<2>) {
    let mut rng = Rng::new(0);
    let mut v = |n: usize| (0..n).map(|_| rng.normal() as f32).collect::<Vec<_>>();
    let obs = Tensor::from_data(TensorData::new(v(batch * 18), [batch, 18]), device);
    let target = Tensor::from_data(TensorData::new(v(batch * 18), [batch, 18]), device);
    let mut rng = Rng::new(1);
    let seqs: Vec<Vec<f32>> = (0..batch)
        .map(|_| {
            (0..rng.range(1, 100) * 6)
                .map(|_| (2.0 * rng.uniform() - 1.0) as f32)
                .collect()
        })
        .collect();
    let refs: Vec<&[f32]> = seqs.iter().map(Vec::as_slice).collect();
    let actions = ActionBatch::new(ActionSpace::Continuous { dim: 6 }, &refs, device).unwrap();
    (obs, actions, target)
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("train_step");
    group
        .sample_size(10)
        .warm_up_time(std::time::Duration::from_secs(1));
    for backend in dpwm_trainer::backend::available() {
        if !matches!(backend, "flex" | "ndarray") {
            continue; // GPU backends are not measured on this machine
        }
        for (preset, batch) in [("cpu-small", 64), ("paper", 256)] {
            let device = dpwm_trainer::backend::device(backend).unwrap().autodiff();
            let config = ModelConfig::preset("dpwm", preset, "cheetah-run").unwrap();
            let mut net = Some(Network::new(&config, 0, &device).unwrap());
            let mut adam = Adam::default();
            let (obs, actions, target) = inputs(&device, batch);
            group.throughput(Throughput::Elements(batch as u64));
            group.bench_function(format!("{backend}/{preset}/batch{batch}"), |b| {
                b.iter(|| {
                    let (n, loss, _) = train_step(
                        net.take().unwrap(),
                        &mut adam,
                        obs.clone(),
                        &actions,
                        target.clone(),
                        3e-4,
                        1.0,
                    );
                    net = Some(n);
                    loss
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
