//! One held-out episode slice for the browser demo (`dpwm episode`): the ground-truth frames, the
//! actions, and the native model's prediction quality on them — the golden that the browser
//! test compares the page with.

use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result, bail, ensure};
use dpwm::{Model, ObsSpace};
use flate2::{Compression, write::GzEncoder};
use serde::Serialize;

use crate::checkpoint::write_atomic;
use crate::data::{Dataset, Frames};

/// `episode.json`.
#[derive(Serialize)]
pub struct EpisodeSlice {
    pub env: String,
    /// Dataset file of the evaluation episode, and the first step of the slice.
    pub source: String,
    pub start: usize,
    /// `T` actions; `frames.rgb.gz` holds the `T + 1` frames `o_0 … o_T` (`H×W×3` bytes each).
    pub actions: Vec<u8>,
    pub height: usize,
    pub width: usize,
    /// Native `mse[t−1]`, t = 1..=T: the pixel MSE (values in `[0, 1]`, over `H×W×3`) of the
    /// quantized prediction `D(g(E(o_0), φ(a_{0:t})))` against `o_t`, as the page computes it.
    pub native_mse: Vec<f64>,
    /// Same for the trivial reference "copy `o_0`".
    pub copy_mse: Vec<f64>,
    /// Native `objects[t−1]`: Pong's objects in that prediction against `o_t`
    /// (`dpwm::objects::Scores`).
    pub objects: Vec<dpwm::objects::Scores>,
}

/// Writes `episode.json` and `frames.rgb.gz` for evaluation episode `episode`, steps
/// `start..start+steps`, into `out`.
pub fn export(
    model: &Model,
    data: &Dataset,
    episode: usize,
    start: usize,
    steps: usize,
    out: &Path,
) -> Result<EpisodeSlice> {
    let ObsSpace::Pixels { height, width, .. } = data.obs_space else {
        bail!(
            "dpwm episode exports frames: {} has states",
            data.dir.display()
        );
    };
    data.check_fits(model.config(), "the model's config")?;
    let ep = data
        .eval
        .get(episode)
        .with_context(|| format!("no evaluation episode {episode}"))?;
    ensure!(
        steps >= 1 && start.checked_add(steps).is_some_and(|end| end <= ep.steps),
        "episode {episode} has {} steps: no slice of {steps} steps from step {start}",
        ep.steps
    );
    let Frames::U8(all) = &ep.obs else {
        bail!("frames must be stored as bytes")
    };
    let n = height * width * 3;
    let frames = &all[start * n..(start + steps + 1) * n];
    let actions = &ep.actions[start..start + steps];

    // Frame t is predict(o_0, a_{0:t}); 16 prefixes per call stay within a call's limits.
    let o0 = model.observation(dpwm::Observation::U8(&frames[..n]))?;
    let s0 = model.encode(&o0)?;
    let mut pred = vec![];
    for chunk in (1..=steps).collect::<Vec<_>>().chunks(16) {
        let seqs: Vec<&[f32]> = chunk.iter().map(|&t| &actions[..t]).collect();
        pred.extend(model.frames_rgba(&model.predict_encoded(&s0, &seqs)?)?);
    }
    let mse = |t: usize, rgba: &[u8]| -> f64 {
        let truth = &frames[t * n..(t + 1) * n];
        let rgb = rgba.chunks_exact(4).flat_map(|p| &p[..3]);
        let sum: f64 = truth
            .iter()
            .zip(rgb)
            .map(|(&a, &b)| ((a as f64 - b as f64) / 255.0).powi(2))
            .sum();
        sum / n as f64
    };
    let plane = height * width * 4;
    let native_mse = (1..=steps)
        .map(|t| mse(t, &pred[(t - 1) * plane..t * plane]))
        .collect();
    let objects = (1..=steps)
        .map(|t| {
            let (p, truth) = (
                &pred[(t - 1) * plane..t * plane],
                &frames[t * n..(t + 1) * n],
            );
            dpwm::objects::compare_bytes(p, truth, height, width)
        })
        .collect::<dpwm::Result<Vec<_>>>()?;
    let first = model.frames_rgba(&o0)?;
    let copy_mse = (1..=steps).map(|t| mse(t, &first)).collect();

    std::fs::create_dir_all(out)?;
    let mut gz = GzEncoder::new(Vec::new(), Compression::best());
    gz.write_all(frames)?;
    write_atomic(&out.join("frames.rgb.gz"), &gz.finish()?)?;
    let slice = EpisodeSlice {
        env: data.meta.env.clone(),
        source: ep.file.clone(),
        start,
        actions: actions.iter().map(|&a| a as u8).collect(),
        height,
        width,
        native_mse,
        copy_mse,
        objects,
    };
    write_atomic(&out.join("episode.json"), &serde_json::to_vec(&slice)?)?;
    Ok(slice)
}
