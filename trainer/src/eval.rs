//! `dpwm eval`: endpoint MSE on fixed evaluation windows, in raw state space (paper Tab. 1),
//! normalized space (Tab. 2), or on `[0, 1]` pixels (Tab. 5).

use anyhow::Result;
use dpwm::fused::with_numerics;
use dpwm::{Model, Normalizer, ObsSpace, WorldModel};
use indicatif::ProgressBar;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::config::EvalConfig;
use crate::data::Dataset;
use crate::object_scores::{ObjectScores, compare_frames, stats};
use crate::windows::{Window, batch, eval_windows, last_observation, observation};

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct HorizonScore {
    pub k: usize,
    /// Windows scored (fewer than asked when evaluation episodes are short).
    pub windows: usize,
    pub mse_raw: f64,
    pub mse_normalized: f64,
    /// Predictions that were not finite (the paper's N/A); excluded from the means.
    pub non_finite: usize,
    /// The trivial reference on the same windows: predict `o_{t+K} = o_t` (copy the start).
    pub copy_mse_raw: f64,
    pub copy_mse_normalized: f64,
    /// The second trivial reference: predict the mean training observation, whatever `K`.
    #[serde(default)]
    pub mean_mse_raw: f64,
    #[serde(default)]
    pub mean_mse_normalized: f64,
    /// Pong's object metrics (frames only): what a blur cannot pass.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub objects: Option<ObjectScores>,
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

/// Scores `model` on the evaluation split of `data` at every horizon of `horizons`, the horizons in
/// parallel on rayon's threads (each one's sums in a fixed order, so any thread count gives the
/// same numbers).
pub fn evaluate(
    model: &Model,
    name: &str,
    data: &Dataset,
    horizons: &[usize],
    c: &EvalConfig,
) -> Result<EvalResult> {
    let sets = eval_windows(&data.eval, horizons, c.windows, c.seed);
    let mean = mean_observation(data);
    let bar = ProgressBar::new(sets.iter().map(|(_, w)| w.len() as u64).sum());
    let scores = sets
        .par_iter()
        .map(|(k, windows)| score(model, data, &mean, *k, windows, c.batch, &bar))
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

/// The mean of every training observation, in the model's layout.
fn mean_observation(data: &Dataset) -> Vec<f32> {
    let mut sum = vec![0f64; data.obs_len()];
    let mut n = 0usize;
    for e in &data.train {
        for t in 0..=e.steps {
            for (s, v) in sum.iter_mut().zip(observation(e, t, data.obs_space)) {
                *s += v as f64;
            }
            n += 1;
        }
    }
    sum.into_iter()
        .map(|s| (s / n.max(1) as f64) as f32)
        .collect()
}

/// Raw and normalized squared error of one prediction, per dimension.
fn errors(p: &[f32], t: &[f32], std: &[f32]) -> (f64, f64) {
    let d = p.len() as f64;
    let (mut raw, mut norm) = (0f64, 0f64);
    for ((&p, &t), &s) in p.iter().zip(t).zip(std) {
        let e = (p - t) as f64;
        raw += e * e;
        norm += e * e / (s as f64 * s as f64);
    }
    (raw / d, norm / d)
}

fn score(
    model: &Model,
    data: &Dataset,
    mean_obs: &[f32],
    k: usize,
    windows: &[Window],
    chunk: usize,
    bar: &ProgressBar,
) -> HorizonScore {
    let (mut raw, mut norm, mut n, mut bad) = (0f64, 0f64, 0usize, 0usize);
    let (mut copy_raw, mut copy_norm, mut mean_raw, mut mean_norm) = (0f64, 0f64, 0f64, 0f64);
    let d = data.obs_len();
    let identity = Normalizer::identity(d);
    let normalizer = model.meta.normalizer.as_ref().unwrap_or(&identity);
    // Frames: the objects of the model's, copy o_t's and mean o's predictions against the truth.
    let mut objects = [vec![], vec![], vec![]];
    for part in windows.chunks(chunk.max(1)) {
        let b = batch(
            &data.eval,
            part,
            (data.obs_space, model.config().frames()),
            data.action_space,
            &model.device,
        );
        let o_t = last_observation(b.obs.clone(), d);
        let obs = o_t.into_data().try_to_vec::<f32>().expect("f32");
        // States are normalized; frames (which a model may read several of) are not.
        let rollout =
            |obs| with_numerics(model.numerics(), || model.network.rollout(obs, &b.actions));
        let pred = match &model.meta.normalizer {
            Some(n) => n.denormalize(rollout(n.normalize(b.obs))),
            None => rollout(b.obs),
        };
        let pred = pred.into_data().try_to_vec::<f32>().expect("f32");
        let target = b.target.into_data().try_to_vec::<f32>().expect("f32");
        for ((p, t), o) in pred.chunks(d).zip(target.chunks(d)).zip(obs.chunks(d)) {
            let (cr, cn) = errors(o, t, &normalizer.std);
            copy_raw += cr;
            copy_norm += cn;
            let (mr, mn) = errors(mean_obs, t, &normalizer.std);
            mean_raw += mr;
            mean_norm += mn;
            if let ObsSpace::Pixels {
                channels,
                height,
                width,
            } = data.obs_space
            {
                for (list, p) in objects.iter_mut().zip([p, o, mean_obs]) {
                    list.push(compare_frames(p, t, channels, height, width));
                }
            }
            if p.iter().any(|v| !v.is_finite()) {
                bad += 1;
                continue;
            }
            let (r, s) = errors(p, t, &normalizer.std);
            raw += r;
            norm += s;
            n += 1;
        }
        bar.inc(part.len() as u64);
    }
    let mean = |x: f64, n: usize| if n > 0 { x / n as f64 } else { f64::NAN };
    HorizonScore {
        k,
        windows: n + bad,
        mse_raw: mean(raw, n),
        mse_normalized: mean(norm, n),
        non_finite: bad,
        copy_mse_raw: mean(copy_raw, n + bad),
        copy_mse_normalized: mean(copy_norm, n + bad),
        mean_mse_raw: mean(mean_raw, n + bad),
        mean_mse_normalized: mean(mean_norm, n + bad),
        objects: matches!(data.obs_space, ObsSpace::Pixels { .. }).then(|| {
            let [model, copy, mean] = objects.map(|c| stats(&c));
            ObjectScores { model, copy, mean }
        }),
    }
}
