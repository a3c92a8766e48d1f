//! `dpwm train`: the endpoint objective (paper Eq. `eq:k_step_loss`) for every model kind, with
//! exact resume.
//!
//! Each step's randomness (windows, K, dropout) is drawn from `(seed, step)` alone, so a run
//! resumed from a checkpoint (weights, Adam moments, step) continues bit for bit. Dropout draws
//! from per-thread streams seeded per step and shard, so it also holds with any number of
//! threads and for trainings side by side in one process.

use std::io::Write;
use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use burn::module::Module;
use burn::tensor::{Device, Tensor};
use dpwm::ball::Labels;
use dpwm::input::repeat_rows;
use dpwm::rng::Rng;
use dpwm::{ActionBatch, Metadata, Model, Network, Normalizer, Provenance, Target, WorldModel};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use crate::checkpoint;
use crate::config::{RunConfig, TrainConfig};
use crate::data::Dataset;
use crate::eval::{EvalResult, evaluate};
use crate::optim::{Adam, Grads, cosine_lr};
use crate::report::write_run;
use crate::windows::{Window, batch, last_observation, observations, sample_k, sample_window};

/// A stream seed for `(seed, step)`.
pub fn step_seed(seed: u64, step: u64) -> u64 {
    Rng::new(seed ^ step.wrapping_mul(0xA24B_AED4_963E_E407)).next_u64()
}

/// One optimizer step on the endpoint MSE (Eq. `eq:k_step_loss`, in normalized space).
///
/// The batch comes in shards, each in parts of similar `K` (see [`shards`]). Every shard runs
/// forward and backward on its own fork of `net`, in parallel where rayon has threads, with the
/// dropout stream `seed + shard index`; the gradients are summed in shard order. The loss is the
/// mean over all parts of all shards, so the result is the full batch's and does not depend on
/// the number of threads.
pub fn train_step(
    net: Network,
    adam: &mut Adam,
    shards: &[Vec<Part>],
    seed: u64,
    lr: f64,
    clip: f64,
) -> Step {
    // The batch's values, or its total weight where the values are weighted.
    let n: f64 = shards
        .iter()
        .flatten()
        .map(|p| match &p.weight {
            None => p.target.dims().iter().product::<usize>() as f64,
            Some(w) => w.clone().sum().into_scalar::<f64>(),
        })
        .sum();
    let device = net.devices()[0].clone();
    let results: Vec<(Grads, f32)> = shards
        .par_iter()
        .enumerate()
        .map(|(i, parts)| {
            dpwm::dropout::training(seed.wrapping_add(i as u64), || {
                let fork = net.clone().fork(&device);
                let loss = parts
                    .iter()
                    .map(|p| {
                        let target = Target {
                            values: p.target.clone(),
                            weight: p.weight.clone(),
                            ball: p.ball.clone(),
                        };
                        match &p.horizons {
                            None => fork.endpoint_loss(p.obs.clone(), &p.actions, target),
                            Some(h) => fork.horizons_loss(p.obs.clone(), &p.actions, h, target),
                        }
                    })
                    .reduce(|a, b| a + b)
                    .expect("a shard has at least one part")
                    / n;
                let grads = Grads::of(&fork, &loss.backward());
                (grads, loss.into_scalar::<f32>())
            })
        })
        .collect();
    let (grads, loss) = results
        .into_iter()
        .reduce(|(g, l), (h, m)| (g + h, l + m))
        .expect("a batch has at least one shard");
    let (net, grad_norm) = adam.step(net, &grads, lr, clip);
    Step {
        net,
        loss,
        grad_norm,
    }
}

/// What [`train_step`] gives back.
pub struct Step {
    /// The updated network.
    pub net: Network,
    /// The batch's loss before the update.
    pub loss: f32,
    /// The gradient norm before clipping.
    pub grad_norm: f64,
}

/// Normalized start observations, actions and normalized endpoint targets of some samples; with
/// `horizons`, `P` targets per sample ([`WorldModel::horizons_loss`]); with `weight`, one
/// weight per target value (`train.change_weight`); with `ball`, the true frames' ball
/// (`train.ball_weight`).
pub struct Part {
    pub obs: Tensor<2>,
    pub actions: ActionBatch,
    pub target: Tensor<2>,
    pub weight: Option<Tensor<2>>,
    pub ball: Option<Labels>,
    pub horizons: Option<Vec<usize>>,
}

/// A training window and the horizons it supervises: its own `K` alone (the paper), or also
/// `train.prefix_targets − 1` more prefixes.
#[derive(Clone, Debug)]
pub struct Sample {
    pub window: Window,
    /// Empty: the endpoint only.
    pub extra: Vec<usize>,
}

impl From<Window> for Sample {
    fn from(window: Window) -> Self {
        Self {
            window,
            extra: vec![],
        }
    }
}

/// Deals `samples`, sorted by `K`, into `shards` shards of equal size and like `K` (window `i`
/// to shard `i mod shards`), and cuts each into `buckets` parts of similar length, so that short
/// sequences are not padded to the batch's longest (same loss, less compute). `t` gives the
/// shards, the buckets and the loss's weights; `frames` the observations one input holds.
pub fn shards(
    data: &Dataset,
    mut samples: Vec<Sample>,
    t: &TrainConfig,
    frames: usize,
    normalizer: Option<&Normalizer>,
    device: &Device,
) -> Vec<Vec<Part>> {
    samples.sort_by_key(|s| s.window.k);
    let shards = t.shards.clamp(1, samples.len().max(1));
    (0..shards)
        .map(|s| {
            let mine: Vec<Sample> = samples.iter().skip(s).step_by(shards).cloned().collect();
            let size = mine.len().div_ceil(t.buckets.max(1));
            mine.chunks(size)
                .map(|chunk| part(data, chunk, (t, frames), normalizer, device))
                .collect()
        })
        .collect()
}

/// The weight of each target value under `train.change_weight = w`: `1 + w` where the frame
/// changed since the start (`|o_{t+K} − o_t| > CHANGED` in that channel), else 1 — the objects
/// that moved, where they went and where they were. `obs` may hold several frames per input
/// (the last is `o_t`).
pub fn change_weight(obs: Tensor<2>, target: Tensor<2>, w: f64) -> Tensor<2> {
    let [b, d] = [obs.dims()[0], target.dims()[1]];
    let p = target.dims()[0] / b;
    let o_t = last_observation(obs, d);
    let changed = (target - repeat_rows(o_t, p)).abs().greater_elem(CHANGED);
    changed.float() * w + 1.0
}

/// A value changed by more than this (of the `[0, 1]` range) counts as changed.
pub const CHANGED: f64 = 0.05;

fn part(
    data: &Dataset,
    samples: &[Sample],
    (t, frames): (&TrainConfig, usize),
    normalizer: Option<&Normalizer>,
    device: &Device,
) -> Part {
    let windows: Vec<Window> = samples.iter().map(|s| s.window).collect();
    let (space, train) = (data.obs_space, &data.train);
    let b = batch(train, &windows, (space, frames), data.action_space, device);
    // Every sample supervises as many horizons (the extra ones, then its own K).
    let horizons = (samples.iter().any(|s| !s.extra.is_empty())).then(|| {
        (samples.iter())
            .flat_map(|s| s.extra.iter().copied().chain([s.window.k]))
            .collect::<Vec<usize>>()
    });
    let target = match &horizons {
        None => b.target,
        Some(h) => observations(train, &windows, h, space, device),
    };
    let (obs, target) = match normalizer {
        Some(n) => (n.normalize(b.obs), n.normalize(target)),
        None => (b.obs, target),
    };
    let change = t.change_weight;
    let weight = (change > 0.0).then(|| change_weight(obs.clone(), target.clone(), change));
    let ball = match space {
        dpwm::ObsSpace::Pixels { height, width, .. } if t.ball_weight > 0.0 => {
            let labels = Labels::of_frames(&target, height, width, t.ball_weight);
            Some(Labels {
                mirror: t.ball_mirror,
                ..labels
            })
        }
        _ => None,
    };
    Part {
        obs,
        actions: b.actions,
        target,
        weight,
        ball,
        horizons,
    }
}

pub struct Trained {
    pub model: Model,
    pub seconds: f64,
}

/// Trains `config` into `dir` (`metrics.csv`, checkpoints, `model.safetensors`). With `resume`,
/// continues from the checkpoint in `dir` if there is one. `stop_after` ends the run early at
/// that step, as an interruption would (tests).
pub fn train(
    config: &RunConfig,
    data: &Dataset,
    dir: &Path,
    device: &Device,
    resume: bool,
    stop_after: Option<u64>,
) -> Result<Trained> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create run directory {}", dir.display()))?;
    let model_config = config.model_config(data)?;
    let t = &config.train;
    if t.change_weight > 0.0 && !matches!(data.obs_space, dpwm::ObsSpace::Pixels { .. }) {
        anyhow::bail!("train.change_weight weighs changed pixels: it needs frames, not states");
    }
    let ball_head = matches!(&model_config, dpwm::ModelConfig::Dpwm(c) if c.ball);
    if t.ball_weight > 0.0 && !ball_head {
        anyhow::bail!("train.ball_weight weighs the ball head's loss: it needs model.ball = true");
    }
    let serving = matches!(&model_config, dpwm::ModelConfig::Dpwm(c) if c.ball_serve);
    if t.ball_mirror && !(serving && t.ball_weight > 0.0) {
        anyhow::bail!(
            "train.ball_mirror mirrors the ball head's serves: it needs model.ball_serve = true and train.ball_weight > 0"
        );
    }
    if t.ball_lr_scale != 1.0 && !ball_head {
        anyhow::bail!(
            "train.ball_lr_scale is the ball head's learning rate: it needs model.ball = true"
        );
    }
    let device = device.clone().autodiff();
    let normalizer = match (&t.init, t.init_normalizer) {
        (Some(path), true) => {
            let init = Model::load(path, &Device::flex())
                .with_context(|| format!("train.init {}", path.display()))?;
            init.meta.normalizer
        }
        (None, true) => {
            anyhow::bail!("train.init_normalizer keeps train.init's normalization: set train.init")
        }
        (_, false) => data.normalizer()?,
    };
    let provenance = Provenance {
        dataset_hash: data.hash.clone(),
        k_max: t.k_max,
        steps: 0,
        seed: t.seed,
    };
    let meta = Metadata::new(
        model_config.clone(),
        &data.meta.env,
        normalizer.clone(),
        provenance,
    );
    std::fs::write(dir.join("config.toml"), toml::to_string(config)?)?;

    // `base_steps`: optimizer steps already in `train.init`'s weights (a checkpoint's provenance
    // counts them too).
    let (mut net, mut adam, start, base_steps) = match resume
        .then(|| checkpoint::load(dir, &device))
        .transpose()?
        .flatten()
    {
        Some((model, adam, step)) => {
            let base = model.meta.provenance.steps.saturating_sub(step);
            (model.network, adam, step, base)
        }
        None => {
            let (net, base) = initial(config, &meta, &device)?;
            (net, Adam::default(), 0, base)
        }
    };
    adam.lr_scales = vec![("ball".into(), t.ball_lr_scale)];
    let mut metrics = checkpoint::metrics_file(dir, start)?;
    let end = stop_after.unwrap_or(t.steps).min(t.steps);
    let bar = ProgressBar::new(t.steps).with_position(start);
    bar.set_style(ProgressStyle::with_template(
        "{prefix} {bar:30} {pos}/{len} [{elapsed} < {eta}] {msg}",
    )?);
    bar.set_prefix(config.name.clone());
    let clock = Instant::now();
    let frames = meta.config.frames();
    for step in start..end {
        let seed = step_seed(t.seed, step);
        let mut rng = Rng::new(seed);
        let samples: Vec<Sample> = (0..t.batch)
            .map(|_| {
                let k = sample_k(&mut rng, t.horizon, t.k_max);
                let window = sample_window(&mut rng, &data.train, k)
                    .with_context(|| format!("no training episode is longer than K = {k} steps"))?;
                let extra = (1..t.prefix_targets).map(|_| rng.range(1, k)).collect();
                Ok(Sample { window, extra })
            })
            .collect::<Result<_>>()?;
        let shards = shards(data, samples, t, frames, normalizer.as_ref(), &device);
        let lr = cosine_lr(step, t.steps, t.warmup, t.lr, t.lr_min);
        let Step {
            net: updated,
            loss,
            grad_norm,
        } = train_step(net, &mut adam, &shards, seed, lr, t.clip);
        net = updated;
        let rate = ((step - start + 1) as usize * t.batch) as f64 / clock.elapsed().as_secs_f64();
        writeln!(metrics, "{},{loss},{lr},{grad_norm},{rate:.1}", step + 1)?;
        bar.set_position(step + 1);
        bar.set_message(format!("loss {loss:.4} | {rate:.0} samples/s"));
        if !loss.is_finite() {
            anyhow::bail!("loss became {loss} at step {}", step + 1);
        }
        if (step + 1) % t.checkpoint_every == 0 || step + 1 == end {
            metrics.flush()?;
            let mut m = meta.clone();
            m.provenance.steps = step + 1 + base_steps;
            checkpoint::save(
                dir,
                &Model::from_parts(net.clone(), m, device.clone()),
                &adam,
                step + 1,
            )?;
        }
    }
    bar.finish();
    let mut m = meta;
    m.provenance.steps = end + base_steps;
    let model = Model::from_parts(net.valid(), m, device.clone().inner());
    if end == t.steps {
        model.save(&dir.join("model.safetensors"))?;
    }
    Ok(Trained {
        model,
        seconds: clock.elapsed().as_secs_f64(),
    })
}

/// The network a run starts from and its optimizer steps so far: `train.init`'s weights
/// (checked against the run's model config and normalization) or a fresh seeded init.
fn initial(config: &RunConfig, meta: &Metadata, device: &Device) -> Result<(Network, u64)> {
    let Some(path) = &config.train.init else {
        return Ok((Network::new(&meta.config, config.train.seed, device)?, 0));
    };
    let model =
        Model::load(path, device).with_context(|| format!("train.init {}", path.display()))?;
    let (steps, held) = (model.meta.provenance.steps, model.meta.config.clone());
    let normalizer = model.meta.normalizer;
    // The same model, or a DPWM the run grows (more frames read, a skip path): `Network::grown_to`.
    let Some(network) = model
        .network
        .grown_to(&held, &meta.config, config.train.seed)
    else {
        anyhow::bail!(
            "train.init {} holds a different model ({} {:?}) than this run's config ({} {:?})",
            path.display(),
            model.meta.kind,
            held,
            meta.kind,
            meta.config
        );
    };
    if normalizer != meta.normalizer {
        anyhow::bail!(
            "train.init {} was trained with another dataset's normalization",
            path.display()
        );
    }
    Ok((network, steps))
}

/// Trains `config` into `dir`, evaluates the result on the dataset's evaluation split at the
/// table's and the curve's horizons, and writes eval.json/md/png/svg there.
pub fn train_and_evaluate(
    config: &RunConfig,
    data: &Dataset,
    dir: &Path,
    device: &Device,
    resume: bool,
) -> Result<Evaluated> {
    let trained = train(config, data, dir, device, resume, None)?;
    let result = evaluate(
        &trained.model,
        &config.name,
        data,
        &config.eval.all_horizons(),
        &config.eval,
    )?;
    let table = write_run(dir, &result, &config.eval.horizons)?;
    Ok(Evaluated {
        result,
        table,
        seconds: trained.seconds,
    })
}

/// What [`train_and_evaluate`] gives back.
pub struct Evaluated {
    pub result: EvalResult,
    /// The run's table (eval.md).
    pub table: String,
    /// Seconds of training in this process (not counting a resumed run's earlier part).
    pub seconds: f64,
}
