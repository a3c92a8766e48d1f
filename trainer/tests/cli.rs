//! The `dpwm` binary end to end: train → eval → report on a tiny real dataset, and its errors.

use std::path::PathBuf;
use std::process::{Command, Stdio};

mod common;
use common::{collect_random, tmp};

/// A fresh, existing directory.
fn dir(name: &str) -> PathBuf {
    let d = tmp(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn dpwm(args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_dpwm"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.success(),
        format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ),
    )
}

#[test]
fn train_eval_report() {
    let root = dir("e2e");
    let data = root.join("data");
    collect_random("walker-run", 2, 1, 60, &data);
    for (kind, k_max) in [("one_step", 1), ("adm", 3)] {
        let config = root.join(format!("{kind}.toml"));
        std::fs::write(
            &config,
            format!(
                "name = \"{kind}\"\ndata = \"{}\"\n[model]\nkind = \"{kind}\"\npreset = \"cpu-small\"\n[train]\nsteps = 5\nbatch = 8\nk_max = {k_max}\n[eval]\nhorizons = [1, 16]\ncurve = [1, 4, 16, 32]\nwindows = 8\n",
                data.display()
            ),
        )
        .unwrap();
        let run = root.join(kind);
        let (ok, out) = dpwm(&[
            "train",
            "--config",
            config.to_str().unwrap(),
            "--out",
            run.to_str().unwrap(),
        ]);
        assert!(ok, "{out}");
        assert!(out.contains("| 16 |"), "the table is printed: {out}");
        for f in [
            "model.safetensors",
            "metrics.csv",
            "eval.json",
            "config.toml",
            "checkpoint.json",
        ] {
            assert!(run.join(f).exists(), "{kind}: {f}");
        }
    }
    // `--seed`: the same seed, the same weights; another seed, others; the name says which.
    let config = root.join("one_step.toml");
    let seeded = |seed: &str, out: &str| {
        let run = root.join(out);
        let args = [
            "train",
            "--config",
            config.to_str().unwrap(),
            "--seed",
            seed,
        ];
        let (ok, text) = dpwm(&[&args[..], &["--out", run.to_str().unwrap()]].concat());
        assert!(ok, "{text}");
        let eval = std::fs::read_to_string(run.join("eval.json")).unwrap();
        assert!(eval.contains(&format!("\"one_step-seed{seed}\"")), "{eval}");
        std::fs::read(run.join("model.safetensors")).unwrap()
    };
    let (a, b) = (seeded("7", "seed7"), seeded("7", "seed7-again"));
    assert!(a == b, "one seed, one set of weights");
    assert!(
        a != seeded("8", "seed8"),
        "another seed draws other weights"
    );
    let weights = root.join("adm/model.safetensors");
    let (ok, out) = dpwm(&[
        "eval",
        "--weights",
        weights.to_str().unwrap(),
        "--data",
        data.to_str().unwrap(),
        "--horizons",
        "1,5",
        "--windows",
        "4",
        "--backend",
        "flex",
        "--out",
        root.join("again").to_str().unwrap(),
    ]);
    assert!(ok && out.contains("| 5 |"), "{out}");
    // `dpwm data DIR | head -0`: the reader gone before the output comes, a quiet success.
    let mut child = Command::new(env!("CARGO_BIN_EXE_dpwm"))
        .args(["data", data.to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && err.is_empty(), "{err}");
    let stem = root.join("report");
    let (ok, out) = dpwm(&[
        "report",
        root.join("one_step").to_str().unwrap(),
        root.join("adm").to_str().unwrap(),
        "--horizons",
        "1,16",
        "--out",
        stem.to_str().unwrap(),
    ]);
    assert!(ok, "{out}");
    let md = std::fs::read_to_string(stem.with_extension("md")).unwrap();
    assert!(
        md.contains("one_step (one_step, 5 steps)") && md.contains("adm (adm, 5 steps)"),
        "{md}"
    );
    let png = std::fs::read(stem.with_extension("png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    assert!(
        std::fs::read_to_string(stem.with_extension("svg"))
            .unwrap()
            .contains("<svg")
    );
    std::fs::remove_dir_all(root).unwrap();
}

#[test]
fn errors_name_the_problem() {
    let root = dir("errors");
    let (ok, out) = dpwm(&[
        "eval",
        "--weights",
        root.join("nope.safetensors").to_str().unwrap(),
        "--data",
        root.to_str().unwrap(),
    ]);
    assert!(!ok && out.contains("nope.safetensors"), "{out}");
    let bad = root.join("bad.safetensors");
    std::fs::write(&bad, b"not a weights file").unwrap();
    let (ok, out) = dpwm(&[
        "eval",
        "--weights",
        bad.to_str().unwrap(),
        "--data",
        root.to_str().unwrap(),
    ]);
    assert!(!ok && out.contains("truncated"), "{out}");
    let config = root.join("c.toml");
    std::fs::write(
        &config,
        "name = \"x\"\ndata = \"missing-dir\"\n[model]\nkind = \"dpwm\"\n",
    )
    .unwrap();
    let (ok, out) = dpwm(&["train", "--config", config.to_str().unwrap()]);
    assert!(!ok && out.contains("missing-dir/meta.json"), "{out}");
    let (ok, out) = dpwm(&[
        "train",
        "--config",
        config.to_str().unwrap(),
        "--backend",
        "cuda",
    ]);
    assert!(
        !ok && (out.contains("backend 'cuda' is not in this build") || out.contains("missing-dir")),
        "{out}"
    );
    let (ok, out) = dpwm(&[
        "play",
        "--weights",
        bad.to_str().unwrap(),
        "--data",
        root.to_str().unwrap(),
        "--every",
        "0",
        "--out",
        root.join("play.json").to_str().unwrap(),
    ]);
    assert!(
        !ok && out.contains("--every: 0 is outside 1..=128"),
        "{out}"
    );
    std::fs::remove_dir_all(root).unwrap();
}
