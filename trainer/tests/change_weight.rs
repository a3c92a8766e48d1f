//! `train.change_weight` (frames, beyond the paper): values that changed since the start frame
//! weigh more in the loss; a weight of ones is the plain objective, bit for bit.

use burn::tensor::{Device, Tensor, TensorData};
use dpwm::rng::Rng;
use dpwm::{ModelConfig, Network, WorldModel};
use dpwm_trainer::config::TrainConfig;
use dpwm_trainer::data::Dataset;
use dpwm_trainer::optim::Adam;
use dpwm_trainer::train::{Part, Sample, change_weight, shards, train, train_step};
use dpwm_trainer::windows::sample_window;

mod common;
use common::{collect_pong, collect_random, tmp};

fn rows(v: Vec<f32>, b: usize) -> Tensor<2> {
    let w = v.len() / b;
    Tensor::from_data(TensorData::new(v, [b, w]), &Device::flex())
}

#[test]
fn changed_values_weigh_one_plus_w() {
    // One start frame, two targets of it (P = 2): changes of 0.04 do not count, 0.06 and 1 do.
    let obs = rows(vec![0.0, 0.5, 1.0, 0.2], 1);
    let target = rows(vec![0.04, 0.5, 0.0, 0.2, 0.0, 0.56, 1.0, 0.14], 2);
    let w: Vec<f32> = change_weight(obs, target, 3.0)
        .into_data()
        .try_to_vec()
        .unwrap();
    assert_eq!(w, [1.0, 1.0, 4.0, 1.0, 1.0, 4.0, 1.0, 4.0]);
}

/// A cpu-small DPWM with two small conv blocks on real Pong frames, one batch of 6 windows.
fn pong_batch(dir: &std::path::Path) -> (Dataset, ModelConfig, Vec<Sample>) {
    collect_pong(1, 1, 80, dir);
    let data = Dataset::load(dir).unwrap();
    let mut config = ModelConfig::preset("dpwm", "cpu-small", "pong").unwrap();
    if let ModelConfig::Dpwm(c) = &mut config {
        c.pixel_codec.channels = vec![8, 8];
    }
    let mut rng = Rng::new(5);
    let samples = (0..6)
        .map(|_| {
            let k = rng.range(1, 20);
            Sample::from(sample_window(&mut rng, &data.train, k).unwrap())
        })
        .collect();
    (data, config, samples)
}

#[test]
fn a_weight_of_ones_is_the_plain_loss_and_changes_weigh_more() {
    let dir = tmp("change-weight");
    let (data, config, samples) = pong_batch(&dir);
    let device = Device::flex().autodiff();
    let step = |t: &TrainConfig, ones: bool| {
        let mut parts = shards(&data, samples.clone(), t, 1, None, &device);
        if ones {
            for p in parts.iter_mut().flatten() {
                p.weight = Some(p.target.ones_like());
            }
        }
        let net = Network::new(&config, 0, &device).unwrap();
        let s = train_step(net, &mut Adam::default(), &parts, 0, 1e-3, 1.0);
        (s.loss, s.grad_norm)
    };
    let plain = TrainConfig::default();
    let weighted = TrainConfig {
        change_weight: 20.0,
        ..Default::default()
    };
    let (loss, norm) = step(&plain, false);
    assert_eq!(
        step(&plain, true),
        (loss, norm),
        "a weight of ones changes nothing"
    );
    // The weighted loss is `Σ w (pred − target)² / Σ w` over the batch, by hand from `forward`
    // (in f64; the step sums 460 800 values in f32).
    let (w_loss, w_norm) = step(&weighted, false);
    let parts: Vec<Part> = shards(&data, samples, &weighted, 1, None, &device)
        .into_iter()
        .flatten()
        .collect();
    let net = Network::new(&config, 0, &device).unwrap();
    let (mut sum, mut total, mut changed) = (0.0f64, 0.0f64, 0usize);
    for p in &parts {
        let pred: Vec<f32> = net
            .forward(p.obs.clone(), &p.actions)
            .into_data()
            .try_to_vec()
            .unwrap();
        let target: Vec<f32> = p.target.clone().into_data().try_to_vec().unwrap();
        let w: Vec<f32> = p.weight.clone().unwrap().into_data().try_to_vec().unwrap();
        for ((x, y), w) in pred.iter().zip(&target).zip(&w) {
            sum += (*w as f64) * ((x - y) as f64).powi(2);
            total += *w as f64;
            changed += (*w == 21.0) as usize;
        }
    }
    let want = sum / total;
    assert!(changed > 0, "Pong frames change between a window's ends");
    assert!(
        ((w_loss as f64) - want).abs() <= 2e-4 * want,
        "weighted loss {w_loss} vs {want} by hand"
    );
    assert!(w_loss != loss && w_norm != norm);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn change_weight_on_states_is_refused() {
    let out = tmp("change-weight-states");
    collect_random("hopper-hop", 1, 1, 40, &out);
    let data = Dataset::load(&out).unwrap();
    let mut c = dpwm_trainer::config::RunConfig::parse(&format!(
        "name = \"x\"\ndata = \"{}\"\n[model]\nkind = \"dpwm\"\npreset = \"cpu-small\"\n[train]\nsteps = 1\nbatch = 2\nk_max = 5\nchange_weight = 2.0\n",
        out.display()
    ))
    .unwrap();
    c.eval.windows = 1;
    let Err(e) = train(&c, &data, &out.join("run"), &Device::flex(), false, None) else {
        panic!("change_weight on states trained");
    };
    assert!(format!("{e:#}").contains("train.change_weight"), "{e:#}");
    std::fs::remove_dir_all(out).unwrap();
}
