//! `dpwm reward`: the planner's reward function ([`dpwm::Reward`]) on a dataset's true states
//! against the rewards dm_control recorded for them: how much of a planning result is the
//! reward's error rather than the model's.

use std::path::Path;

use anyhow::{Result, bail};
use dpwm::Reward;

use crate::data::{Dataset, Episode, Frames};

/// The reward's error on one split's episodes.
#[derive(Debug, serde::Serialize)]
pub struct RewardError {
    pub task: String,
    pub steps: usize,
    /// `|r(s_{t+1}) − r_t|`: mean and largest over steps.
    pub mean_abs: f64,
    pub max_abs: f64,
    /// `|Σ r(s) − Σ r|` per episode, the largest, and the largest episode return.
    pub max_return_error: f64,
    pub max_return: f64,
}

/// Compares `r(s_{t+1})` with the recorded `r_t` on every step of `episodes`.
pub fn check(data: &Dataset, episodes: &[Episode]) -> Result<RewardError> {
    let reward = Reward::for_env(&data.meta.env)?;
    let d = data.obs_len();
    let mut e = RewardError {
        task: data.meta.env.clone(),
        steps: 0,
        mean_abs: 0.0,
        max_abs: 0.0,
        max_return_error: 0.0,
        max_return: 0.0,
    };
    for ep in episodes {
        let (Frames::F32(obs), Some(recorded)) = (&ep.obs, &ep.rewards) else {
            bail!("episode {}: no states or no rewards to compare", ep.file);
        };
        let (mut ours, mut theirs) = (0.0, 0.0);
        for (t, &r) in recorded.iter().enumerate() {
            let mine = reward.of(&obs[(t + 1) * d..(t + 2) * d]) as f64;
            let err = (mine - r as f64).abs();
            (e.mean_abs, e.max_abs) = (e.mean_abs + err, e.max_abs.max(err));
            (ours, theirs) = (ours + mine, theirs + r as f64);
        }
        e.steps += recorded.len();
        e.max_return_error = e.max_return_error.max((ours - theirs).abs());
        e.max_return = e.max_return.max(theirs);
    }
    e.mean_abs /= e.steps.max(1) as f64;
    Ok(e)
}

/// `dpwm reward`: [`check`] on `split` (train or eval) of the dataset `data`, as one line.
pub fn run(data: &Path, split: &str) -> Result<String> {
    let d = Dataset::load(data)?;
    let episodes = match split {
        "train" => &d.train,
        "eval" => &d.eval,
        other => bail!("--split: '{other}' is not train or eval"),
    };
    let e = check(&d, episodes)?;
    Ok(format!(
        "{} ({split}, {} steps): |r(s) - r| mean {:.2e}, max {:.2e}; episode return error at most {:.2e} (returns up to {:.1})",
        e.task, e.steps, e.mean_abs, e.max_abs, e.max_return_error, e.max_return
    ))
}
