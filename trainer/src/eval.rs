//! `dpwm eval`: endpoint MSE on fixed evaluation windows, in raw state space (paper Tab. 1),
//! normalized space (Tab. 2), or on `[0, 1]` pixels (Tab. 5).

use std::path::Path;

use anyhow::Result;
use dpwm::{Model, Normalizer, WorldModel};
use indicatif::ProgressBar;
use serde::{Deserialize, Serialize};

use crate::config::EvalConfig;
use crate::data::Dataset;
use crate::windows::{Window, batch, eval_windows};

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct HorizonScore {
    pub k: usize,
    /// Windows scored (fewer than asked when evaluation episodes are short).
    pub windows: usize,
    pub mse_raw: f64,
    pub mse_normalized: f64,
    /// Predictions that were not finite (the paper's N/A); excluded from the means.
    pub non_finite: usize,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct EvalResult {
    pub model: String,
    pub kind: String,
    pub env: String,
    pub dataset: String,
    pub dataset_hash: String,
    pub train_steps: u64,
    pub k_max: usize,
    pub scores: Vec<HorizonScore>,
}

/// Scores `model` on the evaluation split of `data` at every horizon of `horizons`.
pub fn evaluate(
    model: &Model,
    name: &str,
    data: &Dataset,
    horizons: &[usize],
    c: &EvalConfig,
) -> Result<EvalResult> {
    let sets = eval_windows(&data.eval, horizons, c.windows, c.seed);
    let bar = ProgressBar::new(sets.iter().map(|(_, w)| w.len() as u64).sum());
    let scores = sets
        .iter()
        .map(|(k, windows)| score(model, data, *k, windows, c.batch, &bar))
        .collect();
    bar.finish_and_clear();
    Ok(EvalResult {
        model: name.to_string(),
        kind: model.meta.kind.clone(),
        env: data.meta.env.clone(),
        dataset: data.dir.display().to_string(),
        dataset_hash: data.hash.clone(),
        train_steps: model.meta.provenance.steps,
        k_max: model.meta.provenance.k_max,
        scores,
    })
}

fn score(
    model: &Model,
    data: &Dataset,
    k: usize,
    windows: &[Window],
    chunk: usize,
    bar: &ProgressBar,
) -> HorizonScore {
    let (mut raw, mut norm, mut n, mut bad) = (0f64, 0f64, 0usize, 0usize);
    let d = data.obs_len();
    let identity = Normalizer::identity(d);
    let normalizer = model.meta.normalizer.as_ref().unwrap_or(&identity);
    for part in windows.chunks(chunk.max(1)) {
        let b = batch(
            &data.eval,
            part,
            data.obs_space,
            data.action_space,
            &model.device,
        );
        let pred = normalizer.denormalize(
            model
                .network
                .rollout(normalizer.normalize(b.obs), &b.actions),
        );
        let pred = pred.into_data().try_to_vec::<f32>().expect("f32");
        let target = b.target.into_data().try_to_vec::<f32>().expect("f32");
        for (p, t) in pred.chunks(d).zip(target.chunks(d)) {
            if p.iter().any(|v| !v.is_finite()) {
                bad += 1;
                continue;
            }
            let (mut r, mut s) = (0f64, 0f64);
            for i in 0..d {
                let e = (p[i] - t[i]) as f64;
                r += e * e;
                let std = normalizer.std[i] as f64;
                s += e * e / (std * std);
            }
            raw += r / d as f64;
            norm += s / d as f64;
            n += 1;
        }
        bar.inc(part.len() as u64);
    }
    let mean = |x: f64| if n > 0 { x / n as f64 } else { f64::NAN };
    HorizonScore {
        k,
        windows: n + bad,
        mse_raw: mean(raw),
        mse_normalized: mean(norm),
        non_finite: bad,
    }
}

/// Writes `eval.json` into `dir` (atomically).
pub fn write(dir: &Path, result: &EvalResult, file: &str) -> Result<()> {
    let path = dir.join(file);
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, serde_json::to_string_pretty(result)?)?;
    std::fs::rename(tmp, path)?;
    Ok(())
}
