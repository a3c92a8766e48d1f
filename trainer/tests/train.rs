//! Training through the library API: exact resume, determinism, config errors, learning.

use std::path::PathBuf;

use dpwm::config::{ActionEncoderConfig, DynamicsConfig, StateEncoderConfig};
use dpwm::{DpwmConfig, ModelConfig};
use dpwm_trainer::config::{EvalConfig, ModelSpec, RunConfig, TrainConfig};
use dpwm_trainer::data::Dataset;
use dpwm_trainer::{eval, train};

fn flex() -> burn::tensor::Device {
    burn::tensor::Device::flex()
}

mod common;
use common::{collect_random, tmp};

fn dataset(name: &str) -> Dataset {
    let out = tmp(name);
    collect_random("hopper-hop", 2, 1, 120, &out);
    Dataset::load(&out).unwrap()
}

fn tiny(data: &Dataset, kind: &str, k_max: usize, steps: u64) -> RunConfig {
    let config = match kind {
        "dpwm" => {
            let mut c = DpwmConfig::new(data.obs_space, data.action_space);
            c.latent = 32;
            c.state_encoder = StateEncoderConfig {
                width: 32,
                layers: 2,
            };
            c.action_encoder = ActionEncoderConfig {
                d_model: 32,
                layers: 1,
                heads: 2,
                ..Default::default()
            };
            c.dynamics = DynamicsConfig {
                hidden: 32,
                blocks: 2,
            };
            Some(ModelConfig::Dpwm(c))
        }
        _ => None,
    };
    RunConfig {
        name: kind.into(),
        data: data.dir.clone(),
        model: ModelSpec {
            kind: kind.into(),
            preset: "cpu-small".into(),
            config,
            ..Default::default()
        },
        train: TrainConfig {
            steps,
            batch: 8,
            k_max,
            checkpoint_every: 3,
            lr: 1e-3,
            ..Default::default()
        },
        eval: EvalConfig {
            horizons: vec![1, 10, 50],
            curve: vec![],
            windows: 16,
            ..Default::default()
        },
    }
}

#[test]
fn resumed_run_matches_uninterrupted_run_bit_for_bit() {
    let data = dataset("resume");
    let c = tiny(&data, "dpwm", 50, 8);
    let (a, b) = (tmp("run-a"), tmp("run-b"));
    let straight = train::train(&c, &data, &a, &flex(), false, None).unwrap();
    let stopped = train::train(&c, &data, &b, &flex(), false, Some(5)).unwrap();
    assert_eq!(stopped.model.meta.provenance.steps, 5);
    assert!(
        !b.join("model.safetensors").exists(),
        "an interrupted run has no final weights"
    );
    let resumed = train::train(&c, &data, &b, &flex(), true, None).unwrap();
    assert_eq!(
        resumed.model.to_bytes().unwrap(),
        straight.model.to_bytes().unwrap()
    );
    assert_eq!(
        std::fs::read(a.join("model.safetensors")).unwrap(),
        std::fs::read(b.join("model.safetensors")).unwrap()
    );
    let rows = |d: &PathBuf| {
        std::fs::read_to_string(d.join("metrics.csv"))
            .unwrap()
            .lines()
            .map(|l| l.rsplit_once(',').unwrap().0.to_string())
            .collect::<Vec<_>>()
    };
    assert_eq!(
        rows(&a),
        rows(&b),
        "same losses, learning rates and gradient norms"
    );
    for d in [a, b, data.dir] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

#[test]
fn baselines_train_and_evaluate() {
    let data = dataset("baselines");
    for (kind, k_max) in [("one_step", 1), ("adm", 3)] {
        let c = tiny(&data, kind, k_max, 4);
        let dir = tmp(kind);
        let trained = train::train(&c, &data, &dir, &flex(), false, None).unwrap();
        let result = eval::evaluate(&trained.model, kind, &data, &[1, 10, 50], &c.eval).unwrap();
        assert_eq!(result.scores.len(), 3);
        assert!(
            result
                .scores
                .iter()
                .all(|s| s.windows == 16 && s.mse_raw.is_finite()),
            "{kind}: {:?}",
            result.scores
        );
        let one_thread = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let again = one_thread
            .install(|| eval::evaluate(&trained.model, kind, &data, &[1, 10, 50], &c.eval))
            .unwrap();
        assert_eq!(
            serde_json::to_string(&again).unwrap(),
            serde_json::to_string(&result).unwrap(),
            "{kind}: the horizons in parallel or in turn, the same scores"
        );
        std::fs::remove_dir_all(dir).unwrap();
    }
    std::fs::remove_dir_all(data.dir).unwrap();
}

#[test]
fn training_lowers_the_endpoint_loss() {
    let data = dataset("learn");
    let c = RunConfig {
        train: TrainConfig {
            steps: 60,
            batch: 16,
            k_max: 10,
            lr: 1e-3,
            checkpoint_every: 60,
            ..Default::default()
        },
        ..tiny(&data, "dpwm", 10, 60)
    };
    let dir = tmp("learn-run");
    train::train(&c, &data, &dir, &flex(), false, None).unwrap();
    let losses: Vec<f64> = std::fs::read_to_string(dir.join("metrics.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    let first: f64 = losses[..10].iter().sum::<f64>() / 10.0;
    let last: f64 = losses[losses.len() - 10..].iter().sum::<f64>() / 10.0;
    assert!(last < 0.7 * first, "loss {first:.3} → {last:.3}");
    for d in [dir, data.dir] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

#[test]
fn bad_configs_name_the_field() {
    let write = |text: &str| {
        let p = tmp("cfg").with_extension("toml");
        std::fs::write(&p, text).unwrap();
        let e = format!("{:#}", RunConfig::from_file(&p).unwrap_err());
        std::fs::remove_file(p).unwrap();
        e
    };
    let base = "name = \"x\"\ndata = \"d\"\n[model]\nkind = \"dpwm\"\n";
    assert!(write(&format!("{base}[train]\nk_max = 0\n")).contains("train.k_max"));
    assert!(write(&format!("{base}[train]\nstepz = 3\n")).contains("unknown field `stepz`"));
    assert!(
        write("name = \"x\"\ndata = \"d\"\n[model]\nkind = \"one_step\"\n")
            .contains("train.k_max must be 1")
    );
    let data = dataset("mismatch");
    let mut c = tiny(&data, "dpwm", 10, 1);
    c.model.config = Some(ModelConfig::preset("dpwm", "cpu-small", "cheetah-run").unwrap());
    let e = format!("{:#}", c.model_config(&data).unwrap_err());
    assert!(
        e.contains("model.config.obs") && e.contains("does not match the dataset"),
        "{e}"
    );
    std::fs::remove_dir_all(data.dir).unwrap();
}

#[test]
fn fine_tuning_starts_from_the_init_weights() {
    let data = dataset("init");
    let base_dir = tmp("init-base");
    let base = train::train(
        &tiny(&data, "dpwm", 50, 6),
        &data,
        &base_dir,
        &flex(),
        false,
        None,
    )
    .unwrap();
    // A learning rate too small to move an f32 weight: the fine-tuned model is the init model.
    let mut c = tiny(&data, "dpwm", 50, 1);
    c.train.init = Some(base_dir.join("model.safetensors"));
    (c.train.lr, c.train.lr_min) = (1e-30, 1e-30);
    let tuned_dir = tmp("init-tuned");
    let tuned = train::train(&c, &data, &tuned_dir, &flex(), false, None).unwrap();
    assert_eq!(tuned.model.meta.provenance.steps, 7, "6 init steps + 1");
    let obs = vec![0.1f32; tuned.model.obs_len()];
    let actions = vec![0.3f32; 6 * 4]; // K = 6 hopper actions
    assert_eq!(
        tuned.model.predict(&obs, &[&actions]).unwrap(),
        base.model.predict(&obs, &[&actions]).unwrap()
    );
    // A fresh init would predict something else.
    let fresh = train::train(
        &tiny(&data, "dpwm", 50, 1),
        &data,
        &tmp("init-fresh"),
        &flex(),
        false,
        None,
    )
    .unwrap();
    assert_ne!(
        fresh.model.predict(&obs, &[&actions]).unwrap(),
        base.model.predict(&obs, &[&actions]).unwrap()
    );
    // Weights of another model are refused, naming the file and the difference.
    let mut other = tiny(&data, "one_step", 1, 1);
    other.train.init = Some(base_dir.join("model.safetensors"));
    let err = train::train(&other, &data, &tmp("init-other"), &flex(), false, None)
        .err()
        .expect("a dpwm init for a one_step run");
    let msg = format!("{err:#}");
    assert!(
        msg.contains("train.init") && msg.contains("different model"),
        "{msg}"
    );
    for d in [
        base_dir,
        tuned_dir,
        tmp("init-fresh"),
        tmp("init-other"),
        data.dir,
    ] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// The options beyond the paper (residual output, horizon code, no dropout, K mix, warm-up)
/// reach the saved model and keep the run exactly resumable; on another kind they are refused.
#[test]
fn recipe_options_train_and_resume_bit_for_bit() {
    let data = dataset("options");
    let mut c = tiny(&data, "dpwm", 50, 6);
    (c.model.residual, c.model.horizon_code, c.model.dropout) = (Some(true), Some(8), Some(0.0));
    c.train.horizon = dpwm_trainer::windows::HorizonDist::Mix;
    c.train.warmup = 2;
    let (a, b) = (tmp("options-a"), tmp("options-b"));
    let straight = train::train(&c, &data, &a, &flex(), false, None).unwrap();
    let ModelConfig::Dpwm(d) = straight.model.config() else {
        unreachable!()
    };
    assert!(d.residual && d.action_encoder.horizon_code == 8 && d.action_encoder.dropout == 0.0);
    train::train(&c, &data, &b, &flex(), false, Some(3)).unwrap();
    let resumed = train::train(&c, &data, &b, &flex(), true, None).unwrap();
    assert_eq!(
        resumed.model.to_bytes().unwrap(),
        straight.model.to_bytes().unwrap()
    );

    let mut adm = tiny(&data, "adm", 3, 2);
    adm.model.residual = Some(true);
    let e = adm.model_config(&data).unwrap_err().to_string();
    assert!(e.contains("DPWM options"), "{e}");
    for d in [a, b, data.dir] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

#[test]
fn warm_up_rises_linearly_then_follows_the_cosine() {
    use dpwm_trainer::optim::cosine_lr;
    let lr = |s| cosine_lr(s, 110, 10, 1e-3, 0.0);
    assert!((lr(0) - 1e-4).abs() < 1e-12 && (lr(9) - 1e-3).abs() < 1e-12);
    assert!((lr(10) - 1e-3).abs() < 1e-12, "the cosine starts at lr");
    assert!((lr(60) - 5e-4).abs() < 1e-12 && lr(110) < 1e-12);
    assert_eq!(
        cosine_lr(0, 100, 0, 1e-3, 0.0),
        1e-3,
        "no warm-up: the paper's schedule"
    );
}

/// `dpwm` keeps freed memory in the process (src/memory.rs): glibc takes both settings.
#[test]
fn the_allocator_keeps_freed_memory() {
    let glibc = cfg!(all(target_os = "linux", target_env = "gnu"));
    assert_eq!(dpwm_trainer::memory::keep_freed_memory(), glibc);
}
