//! One planner decision (`Planner::decide`, docs/planning.md) per model kind and horizon: the
//! CPU recipe's causal DPWM, the one-step MLP and ADM_{K=3} (cpu-small, cheetah-run), at
//! H = 12, 50, 100 with 64 samples, 2 iterations, the reward read at every step (stride 1) and
//! every 5th. `cargo bench -p dpwm --bench plan`.

use std::time::Duration;

use burn::tensor::Device;
use criterion::{Criterion, criterion_group, criterion_main};
use dpwm::{Model, ModelConfig, PlanSettings, Planner};

fn model(kind: &str) -> Model {
    let preset = if kind == "dpwm" {
        "cpu-recipe"
    } else {
        "cpu-small"
    };
    let config = ModelConfig::preset(kind, preset, "cheetah-run").unwrap();
    Model::new(config, "cheetah-run", 0, &Device::flex()).unwrap()
}

fn decide(c: &mut Criterion) {
    let obs = vec![0.1f32; 18];
    for kind in ["dpwm", "one_step", "adm"] {
        let m = model(kind);
        let mut g = c.benchmark_group(format!("plan {kind}"));
        g.sample_size(10).measurement_time(Duration::from_secs(3));
        for horizon in [12, 50, 100] {
            for stride in [1, 5] {
                let settings = PlanSettings {
                    samples: 64,
                    iterations: 2,
                    elites: 8,
                    horizon,
                    stride,
                    ..Default::default()
                };
                let mut planner = Planner::new(&m, settings).unwrap();
                g.bench_function(format!("H={horizon} stride {stride}"), |b| {
                    b.iter(|| planner.decide(&m, &obs).unwrap())
                });
            }
        }
    }
}

criterion_group!(benches, decide);
criterion_main!(benches);
