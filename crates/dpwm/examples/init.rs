//! Writes a freshly initialized (seed 0, untrained) model, e.g. for benchmarks:
//! `cargo run --release -p dpwm --example init -- ENV KIND PRESET OUT.safetensors`.

use burn::tensor::Device;
use dpwm::{Model, ModelConfig};

fn main() -> dpwm::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [env, kind, preset, out] = [0, 1, 2, 3].map(|i| args.get(i).cloned().unwrap_or_default());
    if out.is_empty() {
        eprintln!("usage: init ENV KIND PRESET OUT.safetensors");
        std::process::exit(2);
    }
    let model = Model::new(
        ModelConfig::preset(&kind, &preset, &env)?,
        &env,
        0,
        &Device::flex(),
    )?;
    model.save(std::path::Path::new(&out))?;
    println!("{out}: {env} {kind} {preset}");
    Ok(())
}
