//! Every published cheetah-run random-data model (docs/results/weights/cheetah-run/random/)
//! reproduces its committed evaluation (docs/results/dmc/cheetah-run/random/<run>.json): the
//! held-out episodes collected again (seed 0's evaluation split: the same episode seeds as the
//! full dataset's), then `dpwm eval` with the table's windows. To 1e-5 everywhere, but for the
//! one-step model's rollout beyond K = 16: a chaotic 100-step recursion carries each rounding
//! difference of a kernel change (its exact and fast numerics differ by 3–8 % there), so it is
//! held to 15 % (docs/results.md says so beside its numbers).

use std::process::Command;

mod common;
use common::{collect_random, tmp};

fn mse(eval: &serde_json::Value, k: u64) -> f64 {
    let scores = eval["scores"].as_array().expect("scores");
    let s = scores.iter().find(|s| s["k"] == k).expect("a score at K");
    s["mse_raw"].as_f64().expect("mse_raw")
}

#[test]
fn the_published_weights_reproduce_their_committed_evaluations() {
    let root = tmp("published");
    let data = root.join("data");
    // One training episode and seed 0's ten evaluation episodes, 1000 steps each.
    collect_random("cheetah-run", 1, 10, 1000, &data);
    let repo = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let runs = [
        ("dpwm", "dpwm"),
        ("dpwm-5min", "dpwm_5min"),
        ("dpwm-recipe", "dpwm_recipe"),
        ("one-step", "one_step"),
        ("adm-k3", "adm3"),
        ("adm-k100", "adm100"),
        ("mosim", "mosim"),
    ];
    for (file, run) in runs {
        let weights = repo.join(format!(
            "docs/results/weights/cheetah-run/random/{file}.safetensors"
        ));
        let out = root.join(run);
        let status = Command::new(env!("CARGO_BIN_EXE_dpwm"))
            .args([
                "eval",
                "--weights",
                weights.to_str().unwrap(),
                "--data",
                data.to_str().unwrap(),
            ])
            .args([
                "--horizons",
                "1,16,100,200",
                "--windows",
                "128",
                "--out",
                out.to_str().unwrap(),
            ])
            .output()
            .unwrap();
        assert!(
            status.status.success(),
            "{file}: {}",
            String::from_utf8_lossy(&status.stderr)
        );
        let read = |p: std::path::PathBuf| -> serde_json::Value {
            serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
        };
        let got = read(out.join("eval.json"));
        let want = read(repo.join(format!("docs/results/dmc/cheetah-run/random/{run}.json")));
        for k in [1, 16, 100, 200] {
            let (g, w) = (mse(&got, k), mse(&want, k));
            let tol = if run == "one_step" && k > 16 {
                0.15
            } else {
                1e-5
            };
            assert!(
                (g - w).abs() <= tol * w.abs().max(1.0),
                "{file} at K = {k}: eval gives {g}, the committed table {w}"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&root);
}
