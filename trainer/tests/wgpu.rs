//! The trainer on burn's wgpu backend (here Mesa's lavapipe, a Vulkan driver on the CPU): a tiny
//! state DPWM and a tiny pixel DPWM trained, evaluated and saved through wgpu agree with the same
//! runs on flex, and their weights become golden fixtures (`target/wgpu-golden/`, the format of
//! `tests/fixtures.rs`, outputs computed natively on flex) that the npm package must reproduce in
//! Node (`node tests/node/wgpu-golden.mjs target/wgpu-golden`). Run by `make test-wgpu`; the
//! measured differences are printed and documented in docs/gpu.md.
#![cfg(feature = "wgpu")]

mod common;
#[path = "../../tests/fixtures.rs"]
mod fixtures;

use std::path::{Path, PathBuf};

use burn::tensor::Device;
use dpwm::config::{ActionEncoderConfig, DynamicsConfig, StateEncoderConfig};
use dpwm::{DpwmConfig, Model, ModelConfig};
use dpwm_trainer::config::{EvalConfig, ModelSpec, RunConfig, TrainConfig};
use dpwm_trainer::data::Dataset;
use dpwm_trainer::{backend, eval, train};

use common::{collect_pong, collect_random, parameters, tmp};
use fixtures::scaled_diff as scaled;

/// A tiny DPWM for `data` (a small MLP codec, or two 8-channel conv blocks for frames).
fn tiny(data: &Dataset, name: &str) -> RunConfig {
    let mut c = DpwmConfig::new(data.obs_space, data.action_space);
    c.latent = 32;
    c.state_encoder = StateEncoderConfig {
        width: 32,
        layers: 2,
    };
    c.pixel_codec.channels = vec![8, 8];
    c.action_encoder = ActionEncoderConfig {
        d_model: 32,
        layers: 2,
        heads: 2,
        dropout: 0.0,
        ..Default::default()
    };
    c.dynamics = DynamicsConfig {
        hidden: 32,
        blocks: 2,
    };
    RunConfig {
        name: name.into(),
        data: data.dir.clone(),
        model: ModelSpec {
            kind: "dpwm".into(),
            config: Some(ModelConfig::Dpwm(c)),
            ..Default::default()
        },
        train: TrainConfig {
            steps: 12,
            batch: 8,
            k_max: 30,
            lr: 1e-3,
            checkpoint_every: 12,
            ..Default::default()
        },
        eval: EvalConfig {
            horizons: vec![1, 10, 30],
            curve: vec![],
            windows: 16,
            ..Default::default()
        },
    }
}

fn losses(dir: &Path) -> Vec<f32> {
    std::fs::read_to_string(dir.join("metrics.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect()
}

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/wgpu-golden")
}

/// Trains `config` on flex and on wgpu from the same seed, checks that the losses, the weights,
/// the scores and the predictions agree within `tol` (relative: losses over the steps; weights,
/// largest; eval MSE; predictions of the saved weights), and writes the fixtures. GPU kernels sum
/// in other orders than flex, and Adam turns the tiny differences of a near-zero gradient into
/// steps of up to `lr` in either direction, so a few weights differ by a few `lr` while 99 % agree
/// to 1e-4.
fn agrees_with_flex(data: &Dataset, name: &str, tol: [f32; 4]) {
    let config = tiny(data, name);
    let (flex, gpu) = (Device::flex(), backend::device("wgpu").unwrap());
    let (dir_f, dir_g) = (tmp(&format!("{name}-flex")), tmp(&format!("{name}-wgpu")));
    let on_flex = train::train(&config, data, &dir_f, &flex, false, None).unwrap();
    let on_gpu = train::train(&config, data, &dir_g, &gpu, false, None).unwrap();

    let (lf, lg) = (losses(&dir_f), losses(&dir_g));
    let loss = lf
        .iter()
        .zip(&lg)
        .map(|(a, b)| (a - b).abs() / a.abs())
        .fold(0.0, f32::max);
    let first = (lf[0] - lg[0]).abs() / lf[0];
    let (pf, pg) = (
        parameters(&on_flex.model.network),
        parameters(&on_gpu.model.network),
    );
    let weights = scaled(&pf, &pg);
    let mut each: Vec<f32> = pf.iter().zip(&pg).map(|(a, b)| (a - b).abs()).collect();
    each.sort_by(f32::total_cmp);
    let (median, p99) = (each[each.len() / 2], each[each.len() * 99 / 100]);
    let score = |m: &Model| -> Vec<f32> {
        let r = eval::evaluate(m, "dpwm", data, &config.eval.horizons, &config.eval).unwrap();
        r.scores.iter().map(|s| s.mse_raw as f32).collect()
    };
    // The wgpu-trained weights, saved and loaded back on flex: what a user does after a GPU run.
    let saved = dir_g.join("model.safetensors");
    let reloaded = Model::load(&saved, &flex).unwrap();
    let (scores_f, scores_g) = (score(&on_flex.model), score(&on_gpu.model));
    let scores = scores_f
        .iter()
        .zip(&scores_g)
        .map(|(a, b)| (a - b).abs() / a)
        .fold(0.0, f32::max);
    let mut io_gpu = fixtures::inputs(&on_gpu.model, 7);
    let mut io_flex = io_gpu.clone();
    fixtures::run(&on_gpu.model, &mut io_gpu);
    fixtures::run(&reloaded, &mut io_flex);
    let predictions = fixtures::HORIZONS
        .iter()
        .map(|k| {
            let key = format!("pred.K{k}");
            scaled(io_flex[&key].f32(), io_gpu[&key].f32())
        })
        .fold(0.0, f32::max);
    eprintln!(
        "{name}: wgpu vs flex — loss at step 1 {first:.1e}, over {} steps {loss:.1e}; weights {weights:.1e} (|Δ| median {median:.1e}, p99 {p99:.1e}, of {}); \
         eval MSE {scores:.1e}; predictions of the saved weights (wgpu vs flex) {predictions:.1e}",
        lf.len(),
        each.len()
    );
    assert_eq!(lf.len(), lg.len());
    assert!(loss <= tol[0], "{name}: losses differ by {loss}");
    assert!(weights <= tol[1], "{name}: weights differ by {weights}");
    assert!(
        p99 <= 1e-4,
        "{name}: 1 % of the weights differ by more than {p99}"
    );
    assert!(scores <= tol[2], "{name}: eval MSE differs by {scores}");
    assert!(
        predictions <= tol[3],
        "{name}: predictions differ by {predictions}"
    );

    // Fixtures for the Node check: the wgpu-trained weights, and the flex-trained ones beside
    // them (the same check on weights that never saw wgpu).
    let flex_saved = dir_f.join("model.safetensors");
    let mut io_control = fixtures::inputs(&on_flex.model, 7);
    fixtures::run(&Model::load(&flex_saved, &flex).unwrap(), &mut io_control);
    let golden = golden_dir();
    std::fs::create_dir_all(&golden).unwrap();
    let control = name.replacen("wgpu", "flex", 1);
    for (fixture, weights, io) in [
        (name, &saved, &io_flex),
        (&control, &flex_saved, &io_control),
    ] {
        std::fs::copy(weights, golden.join(format!("{fixture}.safetensors"))).unwrap();
        std::fs::write(
            golden.join(format!("{fixture}.io.safetensors")),
            fixtures::serialize(io),
        )
        .unwrap();
    }
    for d in [dir_f, dir_g] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

#[test]
fn state_dpwm_trains_on_wgpu_as_on_flex() {
    let out = tmp("wgpu-state-data");
    collect_random("hopper-hop", 2, 1, 120, &out);
    let data = Dataset::load(&out).unwrap();
    agrees_with_flex(&data, "wgpu-state-dpwm", [1e-4, 1e-2, 1e-4, 1e-5]);
    std::fs::remove_dir_all(out).unwrap();
}

#[test]
fn pixel_dpwm_trains_on_wgpu_as_on_flex() {
    let out = tmp("wgpu-pixel-data");
    collect_pong(1, 1, 80, &out);
    let data = Dataset::load(&out).unwrap();
    agrees_with_flex(&data, "wgpu-pixel-dpwm", [1e-4, 1e-2, 1e-4, 1e-5]);
    std::fs::remove_dir_all(out).unwrap();
}
