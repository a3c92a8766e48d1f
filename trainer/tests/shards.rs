//! A training step's shards (`train.shards`): the batch is split, the objective is not, and the
//! thread count does not change the numbers.

use burn::tensor::Device;
use dpwm::rng::Rng;
use dpwm::{ModelConfig, Network};
use dpwm_trainer::config::TrainConfig;
use dpwm_trainer::data::Dataset;
use dpwm_trainer::optim::Adam;
use dpwm_trainer::train::{Part, shards, train_step};
use dpwm_trainer::windows::{Window, sample_window};

mod common;
use common::{collect_random, parameters, tmp};

/// 12 windows of K in 1..=40 from a real hopper-hop dataset, a cpu-small DPWM with `dropout`, and
/// the batch cut into `n` shards.
struct Setup {
    data: Dataset,
    config: ModelConfig,
    windows: Vec<Window>,
    device: Device,
}

impl Setup {
    fn new(name: &str, dropout: f64) -> Self {
        let out = tmp(name);
        collect_random("hopper-hop", 2, 1, 80, &out);
        let data = Dataset::load(&out).unwrap();
        let mut config = ModelConfig::preset("dpwm", "cpu-small", "hopper-hop").unwrap();
        if let ModelConfig::Dpwm(c) = &mut config {
            c.action_encoder.dropout = dropout;
        }
        let mut rng = Rng::new(3);
        let windows = (0..12)
            .map(|_| {
                let k = rng.range(1, 40);
                sample_window(&mut rng, &data.train, k).unwrap()
            })
            .collect();
        let device = Device::flex().autodiff();
        Self {
            data,
            config,
            windows,
            device,
        }
    }

    fn shards(&self, n: usize) -> Vec<Vec<Part>> {
        let normalizer = self.data.normalizer().unwrap();
        let w = self.windows.iter().map(|&w| w.into()).collect();
        let t = TrainConfig {
            shards: n,
            buckets: 2,
            ..Default::default()
        };
        shards(&self.data, w, &t, 1, normalizer.as_ref(), &self.device)
    }

    /// Two optimizer steps on the batch in `n` shards: the losses and the final parameters.
    fn two_steps(&self, n: usize) -> (Vec<f32>, Vec<f32>) {
        let mut net = Network::new(&self.config, 0, &self.device).unwrap();
        let mut adam = Adam::default();
        let batch = self.shards(n);
        let mut losses = vec![];
        for step in 0..2 {
            let s = train_step(net, &mut adam, &batch, step, 1e-3, 1.0);
            net = s.net;
            losses.push(s.loss);
        }
        (losses, parameters(&net))
    }
}

impl Drop for Setup {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.data.dir);
    }
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

#[test]
fn shards_split_the_batch_not_the_objective() {
    let s = Setup::new("shards-objective", 0.0);
    let sizes: Vec<usize> = s.shards(3).iter().map(|parts| parts.len()).collect();
    assert_eq!(sizes, [2, 2, 2], "each shard in `buckets` parts");
    let (one, one_net) = s.two_steps(1);
    for n in [2, 3] {
        let (many, many_net) = s.two_steps(n);
        for (a, b) in one.iter().zip(&many) {
            assert!(
                (a - b).abs() <= 1e-5 * a.abs(),
                "{n} shards: loss {b} vs {a}"
            );
        }
        let worst = one_net
            .iter()
            .zip(&many_net)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f32::max);
        assert!(worst < 1e-5, "{n} shards: parameters differ by {worst}");
    }
}

#[test]
fn the_thread_count_does_not_change_a_sharded_step() {
    let s = Setup::new("shards-threads", 0.1);
    let one = pool(1).install(|| s.two_steps(2));
    let two = pool(2).install(|| s.two_steps(2));
    assert_eq!(one.0, two.0, "losses");
    assert!(one.1 == two.1, "parameters after two steps");
    let other_split = pool(2).install(|| s.two_steps(3));
    assert_ne!(one.0, other_split.0, "dropout streams follow the shards");
}
