//! Training and evaluation windows `(o_t, a_{t:t+K−1}, o_{t+K})` that never cross an episode
//! boundary, and their assembly into batches.

use burn::tensor::{Device, Tensor, TensorData};
use dpwm::input::frame_to_chw;
use dpwm::rng::Rng;
use dpwm::{ActionBatch, ActionSpace, ActionValues, ObsSpace};
use serde::{Deserialize, Serialize};

use crate::data::{Episode, Frames};

/// How the training horizon `K` is drawn per sample (paper Sec. 2.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum HorizonDist {
    /// `K ~ U{1..K_max}`.
    Uniform,
    /// `K = ⌊exp(u · ln(K_max + 1))⌋`, `u ~ U[0, 1)`, clamped to `1..=K_max`: as many samples per
    /// octave of `K`.
    LogUniform,
    /// Each sample uniform or log-uniform with probability ½ (beyond the paper: short horizons
    /// get ~8× the uniform share, long ones keep half of theirs).
    Mix,
}

pub fn sample_k(rng: &mut Rng, dist: HorizonDist, k_max: usize) -> usize {
    match dist {
        HorizonDist::Uniform => rng.range(1, k_max),
        HorizonDist::LogUniform => {
            let k = (rng.uniform() * ((k_max + 1) as f64).ln()).exp().floor() as usize;
            k.clamp(1, k_max)
        }
        HorizonDist::Mix => match rng.uniform() < 0.5 {
            true => sample_k(rng, HorizonDist::Uniform, k_max),
            false => sample_k(rng, HorizonDist::LogUniform, k_max),
        },
    }
}

/// Start `start` of episode `episode`, horizon `k`: `o_start`, `a_{start..start+k}`, `o_{start+k}`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Window {
    pub episode: usize,
    pub start: usize,
    pub k: usize,
}

/// A uniformly drawn window of horizon `k` among all that fit in `episodes`, or `None` when no
/// episode is longer than `k` steps.
pub fn sample_window(rng: &mut Rng, episodes: &[Episode], k: usize) -> Option<Window> {
    let starts = |e: &Episode| (e.steps + 1).saturating_sub(k);
    let total: usize = episodes.iter().map(starts).sum();
    if total == 0 {
        return None;
    }
    let mut r = rng.range(0, total - 1);
    for (episode, e) in episodes.iter().enumerate() {
        let n = starts(e);
        if r < n {
            return Some(Window {
                episode,
                start: r,
                k,
            });
        }
        r -= n;
    }
    None
}

/// The fixed evaluation set: for each horizon, `per_horizon` windows drawn from `seed` (the same
/// cases for every model scored on this dataset).
pub fn eval_windows(
    episodes: &[Episode],
    horizons: &[usize],
    per_horizon: usize,
    seed: u64,
) -> Vec<(usize, Vec<Window>)> {
    horizons
        .iter()
        .map(|&k| {
            let mut rng = Rng::new(seed ^ (k as u64).wrapping_mul(0x9E37_79B9));
            let windows = (0..per_horizon)
                .filter_map(|_| sample_window(&mut rng, episodes, k))
                .collect();
            (k, windows)
        })
        .collect()
}

/// Observation `t` of an episode in the model's layout (states raw, frames `C×H×W` in `[0, 1]`).
pub fn observation(e: &Episode, t: usize, space: ObsSpace) -> Vec<f32> {
    let d = space.numel();
    match (&e.obs, space) {
        (Frames::F32(v), _) => v[t * d..(t + 1) * d].to_vec(),
        (
            Frames::U8(v),
            ObsSpace::Pixels {
                channels,
                height,
                width,
            },
        ) => frame_to_chw(&v[t * d..(t + 1) * d], channels, height, width)
            .expect("episode frames were checked on load"),
        (Frames::U8(_), ObsSpace::State { .. }) => unreachable!("u8 observations are frames"),
    }
}

/// A model's input at `t` when it reads `frames` observations ([`dpwm::DpwmConfig::frames`]):
/// `o_{t−frames+1} … o_t` back to back, the episode's first observation repeated before its
/// start (no motion seen yet).
pub fn model_input(e: &Episode, t: usize, space: ObsSpace, frames: usize) -> Vec<f32> {
    (0..frames)
        .flat_map(|i| observation(e, (t + i + 1).saturating_sub(frames), space))
        .collect()
}

/// The last of the `[B, frames · D]` inputs' observations, `o_t`: `[B, D]`.
pub fn last_observation(obs: Tensor<2>, d: usize) -> Tensor<2> {
    let [b, n] = obs.dims();
    obs.slice([0..b, n - d..n])
}

/// `[B · P, D]` raw observations: row `b · P + p` is window `b`'s `horizons[b · P + p]` steps
/// after its start.
pub fn observations(
    episodes: &[Episode],
    windows: &[Window],
    horizons: &[usize],
    obs: ObsSpace,
    device: &Device,
) -> Tensor<2> {
    let p = horizons.len() / windows.len();
    let v: Vec<f32> = (horizons.iter().enumerate())
        .flat_map(|(i, &k)| {
            let w = &windows[i / p];
            observation(&episodes[w.episode], w.start + k, obs)
        })
        .collect();
    Tensor::from_data(TensorData::new(v, [horizons.len(), obs.numel()]), device)
}

/// A batch on the device: raw start observations (`[B, frames · D]`, see [`model_input`]),
/// padded actions, and raw endpoint targets (`[B, D]`).
pub struct Batch {
    pub obs: Tensor<2>,
    pub actions: ActionBatch,
    pub target: Tensor<2>,
}

pub fn batch(
    episodes: &[Episode],
    windows: &[Window],
    (obs, frames): (ObsSpace, usize),
    actions: ActionSpace,
    device: &Device,
) -> Batch {
    let (b, d, step) = (windows.len(), obs.numel(), actions.step_len());
    let t = windows.iter().map(|w| w.k).max().unwrap_or(1);
    let (mut o, mut target) = (
        Vec::with_capacity(b * d * frames),
        Vec::with_capacity(b * d),
    );
    let mut a = vec![0f32; b * t * step];
    for (i, w) in windows.iter().enumerate() {
        let e = &episodes[w.episode];
        o.extend(model_input(e, w.start, obs, frames));
        target.extend(observation(e, w.start + w.k, obs));
        a[i * t * step..(i * t + w.k) * step]
            .copy_from_slice(&e.actions[w.start * step..(w.start + w.k) * step]);
    }
    let values = match actions {
        ActionSpace::Continuous { dim } => {
            ActionValues::Continuous(Tensor::from_data(TensorData::new(a, [b, t, dim]), device))
        }
        ActionSpace::Discrete { .. } => {
            let ids: Vec<i64> = a.iter().map(|&v| v as i64).collect();
            ActionValues::Discrete(Tensor::from_data(TensorData::new(ids, [b, t]), device))
        }
    };
    let tensor = |v: Vec<f32>, n| Tensor::from_data(TensorData::new(v, [b, n]), device);
    Batch {
        obs: tensor(o, d * frames),
        actions: ActionBatch::from_tensors(values, windows.iter().map(|w| w.k).collect()),
        target: tensor(target, d),
    }
}
