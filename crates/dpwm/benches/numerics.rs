//! What exact numerics cost natively (docs/numerics.md): per model file and K, the median time of
//! one `Model::predict` (batch 1) in fast and in exact mode, measured in alternating rounds in one
//! process so both see the same phases of a noisy machine, and the ratio exact / fast.
//! `benches/node/numerics.mjs` is the wasm half, on the same files.
//!
//! `cargo bench -p dpwm --bench numerics -- [--rounds N] MODEL.safetensors...` (`make
//! bench-numerics` writes the models and runs both halves).

use std::time::Instant;

use burn::tensor::Device;
use dpwm::{ActionSpace, Model, Numerics};

/// The horizons timed: one step, past the attention window, the paper's `K_max`.
const HORIZONS: [usize; 3] = [1, 16, 100];

type Result<T> = std::result::Result<T, Box<dyn std::error::Error>>;

fn main() -> Result<()> {
    let mut args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let rounds = match args.iter().position(|a| a == "--rounds") {
        Some(at) => {
            let n = args.get(at + 1).and_then(|n| n.parse().ok());
            let n = n.ok_or("--rounds needs a whole number")?;
            args.drain(at..at + 2);
            n
        }
        None => 9,
    };
    println!("| model | K | fast ms | exact ms | exact / fast |");
    println!("|---|---:|---:|---:|---:|");
    for file in &args {
        let fast = Model::load(file.as_ref(), &Device::flex())?;
        let mut exact = Model::load(file.as_ref(), &Device::flex())?;
        exact.set_numerics(Numerics::Exact)?;
        let name = format!(
            "{} ({})",
            file.rsplit('/').next().unwrap_or(file),
            fast.meta.kind
        );
        let obs = vec![0.15f32; fast.obs_len()];
        for k in HORIZONS {
            let actions = actions(fast.config().actions(), k);
            let call = |m: &Model| -> Result<f64> {
                let t = Instant::now();
                m.predict(&obs, &[&actions])?;
                Ok(t.elapsed().as_secs_f64() * 1e3)
            };
            // Untimed first calls, then one call of each per round, their order alternating.
            let (mut f, mut e) = (vec![], vec![]);
            for round in 0..rounds + 2 {
                let (a, b) = match round % 2 {
                    0 => (call(&fast)?, call(&exact)?),
                    _ => {
                        let b = call(&exact)?;
                        (call(&fast)?, b)
                    }
                };
                if round >= 2 {
                    f.push(a);
                    e.push(b);
                }
            }
            let (f, e) = (median(f), median(e));
            println!("| {name} | {k} | {f:.3} | {e:.3} | {:.2} |", e / f);
        }
    }
    Ok(())
}

fn actions(space: ActionSpace, k: usize) -> Vec<f32> {
    match space {
        ActionSpace::Continuous { dim } => (0..k * dim).map(|i| (i as f32).sin()).collect(),
        ActionSpace::Discrete { n } => (0..k).map(|i| (i % n) as f32).collect(),
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}
