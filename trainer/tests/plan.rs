//! `dpwm plan` end to end in the real simulator (dm_control through the collectors' server): a
//! short closed loop, its dataset, its resumption, and its errors.

use std::path::Path;
use std::process::Command;

use burn::tensor::Device;
use dpwm::{Model, ModelConfig};
use dpwm_trainer::data::Dataset;

mod common;
use common::tmp;

fn dpwm(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_dpwm"))
        .args(args)
        .output()
        .unwrap();
    let text = |b: &[u8]| String::from_utf8_lossy(b).to_string();
    (out.status.success(), text(&out.stdout), text(&out.stderr))
}

/// A freshly initialized causal DPWM of cheetah-run, saved to `path`.
fn weights(path: &Path) {
    let mut config = ModelConfig::preset("dpwm", "cpu-recipe", "cheetah-run").unwrap();
    if let ModelConfig::Dpwm(c) = &mut config {
        (c.latent, c.dynamics.hidden, c.action_encoder.d_model) = (32, 32, 32);
    }
    let model = Model::new(config, "cheetah-run", 0, &Device::flex()).unwrap();
    model.save(path).unwrap();
}

const SMALL: [&str; 10] = [
    "--samples",
    "8",
    "--iterations",
    "1",
    "--elites",
    "2",
    "--horizon",
    "6",
    "--max-steps",
    "12",
];

#[test]
fn plans_in_the_simulator_saves_a_dataset_and_resumes() {
    let root = tmp("plan");
    std::fs::create_dir_all(&root).unwrap();
    let w = root.join("model.safetensors");
    weights(&w);
    let out = root.join("run");
    let args = |episodes: &'static str| {
        let mut a = vec![
            "plan",
            "--weights",
            w.to_str().unwrap(),
            "--task",
            "cheetah-run",
        ];
        a.extend([
            "--episodes",
            episodes,
            "--seed",
            "3",
            "--out",
            out.to_str().unwrap(),
        ]);
        a.extend(SMALL);
        a.into_iter().map(String::from).collect::<Vec<_>>()
    };
    let run = |a: Vec<String>| dpwm(&a.iter().map(|s| s.as_str()).collect::<Vec<_>>());
    let (ok, first, err) = run(args("1"));
    assert!(ok, "{first}{err}");
    assert!(first.contains("seed 3000000: return"), "{first}");
    // A second episode resumes after the first one, which keeps its return.
    let (ok, second, err) = run(args("2"));
    assert!(ok, "{second}{err}");
    let line = first.lines().next().unwrap();
    assert!(
        second.contains(line),
        "the first episode is kept: {line} in {second}"
    );
    assert!(second.contains("seed 3000001: return"), "{second}");
    let plan: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("plan.json")).unwrap()).unwrap();
    assert_eq!(plan["episodes"].as_array().unwrap().len(), 2);
    assert_eq!(plan["episodes"][1]["steps"], 12);
    assert!(plan["decisions_per_s"].as_f64().unwrap() > 0.0);
    assert_eq!(plan["settings"]["samples"], 8);
    // The episodes are a dataset the trainer reads, with the simulator's rewards.
    let data = Dataset::load(&out).unwrap();
    assert_eq!(data.train.len(), 2);
    assert_eq!(data.train[0].steps, 12);
    let e = dpwm_trainer::reward_check::check(&data, &data.train).unwrap();
    assert!(
        e.max_abs < 1e-5,
        "the planner's reward is the simulator's: {e:?}"
    );
    // The same directory with other settings is refused, not mixed.
    let mut other = args("2");
    let samples = other.len() - 9;
    other[samples] = "9".into(); // --samples 9
    let (ok, _, err) = run(other);
    assert!(
        !ok && err.contains("another model, task, seed or settings"),
        "{err}"
    );
}

#[test]
fn plan_errors_are_named() {
    let root = tmp("plan-errors");
    std::fs::create_dir_all(&root).unwrap();
    let w = root.join("model.safetensors");
    weights(&w);
    let (w, out) = (w.to_str().unwrap(), root.join("out"));
    let out = out.to_str().unwrap();
    let base = ["plan", "--weights", w, "--out", out];
    let cases: [(&[&str], &str); 4] = [
        (
            &["--task", "hopper-hop"],
            "is a model of cheetah-run, not of hopper-hop",
        ),
        (
            &["--task", "cheetah-run", "--samples", "1"],
            "planner: samples = 1 is outside",
        ),
        (
            &["--task", "cheetah-run", "--noise", "0"],
            "planner: noise = 0 is outside",
        ),
        (
            &["--task", "cheetah-run", "--seed", "5000"],
            "--seed: 5000 is outside",
        ),
    ];
    for (extra, expected) in cases {
        let args: Vec<&str> = base.iter().chain(extra).copied().collect();
        let (ok, _, err) = dpwm(&args);
        assert!(!ok && err.contains(expected), "{extra:?}: {err}");
        assert_eq!(err.lines().count(), 1, "one line: {err}");
    }
}
