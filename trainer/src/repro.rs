//! `dpwm repro`: the newcomer's train-and-evaluate job, at a scale that runs in minutes. Collects
//! a small real cheetah-run random dataset, trains DPWM_{K=100} (the paper's and the CPU recipe),
//! the one-step model, ADM_{K=3} and MoSim at the cpu-small preset with the embedded configs
//! (`trainer/configs/quick/`), evaluates them on the same windows and writes one table and one
//! plot. The full study at CPU scale (every task, hours) is `scripts/repro-dmc.sh`.

use std::path::Path;

use anyhow::{Result, bail};

use crate::config::RunConfig;
use crate::data::Dataset;
use crate::{python, report, train};

const CONFIGS: [(&str, &str); 5] = [
    ("dpwm", include_str!("../configs/quick/dpwm.toml")),
    (
        "dpwm_recipe",
        include_str!("../configs/quick/dpwm_recipe.toml"),
    ),
    ("one_step", include_str!("../configs/quick/one_step.toml")),
    ("adm", include_str!("../configs/quick/adm.toml")),
    ("mosim", include_str!("../configs/quick/mosim.toml")),
];

pub fn run(out: &Path) -> Result<()> {
    let configs: Vec<RunConfig> = CONFIGS
        .iter()
        .map(|(_, text)| Ok(toml::from_str(text)?))
        .collect::<Result<_>>()?;
    let data_dir = configs[0].data.clone();
    if !data_dir.join("meta.json").exists() {
        python::check()?;
        let args = [
            "dmc",
            "--task",
            "cheetah-run",
            "--policy",
            "random",
            "--episodes",
            "30",
            "--eval-episodes",
            "5",
            "--seed",
            "0",
        ];
        let status = python::collect_command(&args, &data_dir)?.status()?;
        if !status.success() {
            bail!("collecting {} failed", data_dir.display());
        }
    }
    let data = Dataset::load(&data_dir)?;
    let mut results = Vec::new();
    for c in &configs {
        let dir = out.join(&c.name);
        let run = train::train_and_evaluate(c, &data, &dir, &burn::tensor::Device::flex(), true)?;
        crate::say!("{}: trained in {:.0} s", c.name, run.seconds)?;
        results.push(run.result);
    }
    let stem = out.join("report");
    let md = report::write_report(&results, &configs[0].eval.horizons, &stem)?;
    crate::say!(
        "{md}\ntable: {}\nplot: {}",
        stem.with_extension("md").display(),
        stem.with_extension("png").display()
    )?;
    Ok(())
}
