//! Parameter count of every model kind and preset: `cargo run -p dpwm --example params`
//! (`-- --names ENV KIND PRESET` lists the stored tensor names and shapes).

use burn::module::Module;
use burn::tensor::Device;
use dpwm::{Model, ModelConfig};

fn main() -> dpwm::Result<()> {
    let device = Device::flex();
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("--names") {
        let [env, kind, preset] = [1, 2, 3].map(|i| args.get(i).cloned().unwrap_or_default());
        let model = Model::new(ModelConfig::preset(&kind, &preset, &env)?, &env, 0, &device)?;
        for (name, shape) in model.tensor_shapes() {
            println!("{name:<48} {shape:?}");
        }
        return Ok(());
    }
    println!("| env | kind | preset | parameters |\n|---|---|---|---:|");
    for env in [
        "cheetah-run",
        "humanoid-walk",
        "hopper-hop",
        "walker-run",
        "pong",
    ] {
        for kind in ["dpwm", "one_step", "adm"] {
            for preset in ["paper", "cpu-small"] {
                let Ok(config) = ModelConfig::preset(kind, preset, env) else {
                    continue;
                };
                if config.validate().is_err() {
                    continue; // the baselines take states only
                }
                let model = Model::new(config, env, 0, &device)?;
                let n: usize = model.network.num_params();
                println!("| {env} | {kind} | {preset} | {n} |");
            }
        }
    }
    Ok(())
}
