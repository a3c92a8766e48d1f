//! `train.init_normalizer`: a warm start on a grown dataset keeps the weights' normalization
//! (model-based RL rounds); without it another dataset's statistics are refused.

use std::process::Command;

use burn::tensor::Device;
use dpwm::Model;

mod common;
use common::{collect_random, tmp};

fn train(config: &std::path::Path, out: &std::path::Path) -> (bool, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_dpwm"))
        .args([
            "train",
            "--config",
            config.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stderr).to_string(),
    )
}

#[test]
fn a_warm_start_keeps_its_normalization_only_when_asked() {
    let root = tmp("init-normalizer");
    std::fs::create_dir_all(&root).unwrap();
    let (a, b) = (root.join("a"), root.join("b"));
    collect_random("cheetah-run", 1, 1, 40, &a);
    let args = [
        "dmc",
        "--task",
        "cheetah-run",
        "--policy",
        "random",
        "--episodes",
        "2",
    ];
    let more = ["--eval-episodes", "1", "--max-steps", "50", "--seed", "1"];
    common::collect(&[&args[..], &more[..]].concat(), &b);
    let config = |name: &str, data: &std::path::Path, init: &str| {
        let path = root.join(format!("{name}.toml"));
        let text = format!(
            "name = \"{name}\"\ndata = \"{}\"\n[model]\nkind = \"one_step\"\npreset = \"cpu-small\"\n[train]\nsteps = 3\nbatch = 8\nk_max = 1\n{init}\n[eval]\nhorizons = [1]\ncurve = [1]\nwindows = 4\n",
            data.display()
        );
        std::fs::write(&path, text).unwrap();
        path
    };
    let first = root.join("first");
    assert!(train(&config("first", &a, ""), &first).0);
    let init = format!("init = \"{}\"", first.join("model.safetensors").display());
    let (ok, err) = train(&config("refused", &b, &init), &root.join("refused"));
    assert!(
        !ok && err.contains("another dataset's normalization"),
        "{err}"
    );
    let kept = format!("{init}\ninit_normalizer = true");
    let (ok, err) = train(&config("kept", &b, &kept), &root.join("kept"));
    assert!(ok, "{err}");
    let load =
        |d: &str| Model::load(&root.join(d).join("model.safetensors"), &Device::flex()).unwrap();
    assert_eq!(load("kept").meta.normalizer, load("first").meta.normalizer);
    let (ok, err) = train(
        &config("alone", &b, "init_normalizer = true"),
        &root.join("alone"),
    );
    assert!(!ok && err.contains("set train.init"), "{err}");
}
