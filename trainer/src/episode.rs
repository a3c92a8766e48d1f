//! One held-out episode slice for the browser demo (`dpwm episode`): the ground-truth frames, the
//! actions, and the native model's prediction quality on them — the golden that the browser
//! test compares the page with.

use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result, bail, ensure};
use dpwm::objects::Scores;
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
    /// `T` actions; `frames.rgb.gz` holds the `before + T + 1` frames `o_{−before} … o_T`
    /// (`H×W×3` bytes each; the episode's first frame repeated before its start).
    pub actions: Vec<u8>,
    /// Frames before `o_0` that the model reads with it (`frames − 1`, [`dpwm::DpwmConfig::frames`]).
    pub before: usize,
    pub height: usize,
    pub width: usize,
    /// Native `mse[t−1]`, t = 1..=T: the pixel MSE (values in `[0, 1]`, over `H×W×3`) of the
    /// quantized prediction `D(g(E(o_0), φ(a_{0:t})))` against `o_t`, as the page computes it.
    pub native_mse: Vec<f64>,
    /// Same for the trivial reference "copy `o_0`".
    pub copy_mse: Vec<f64>,
    /// Native `objects[t−1]`: Pong's objects in that prediction against `o_t`
    /// (`dpwm::objects::Scores`).
    pub objects: Vec<Scores>,
    /// The same predictions re-anchored, one entry per period asked for (`--reanchor`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub reanchored: Vec<Reanchored>,
}

impl EpisodeSlice {
    /// At t = 1, 16, 100, 200, 400: the MSE and the agent paddle's |Δy| of the one-pass
    /// prediction and of each re-anchored one; then over every t, the median |Δy| and the share
    /// of frames where the paddle's row IoU is at least ½.
    pub fn table(&self) -> String {
        let dy = |o: &Scores| o.agent_dy.map_or("–".into(), |d| format!("{d:.1}"));
        let mut s = String::from("t | one pass: MSE, agent |Δy| | copy o_0 MSE");
        for r in &self.reanchored {
            s += &format!(" | every {}", r.every);
        }
        for t in [1, 16, 100, 200, 400]
            .into_iter()
            .filter(|&t| t <= self.native_mse.len())
        {
            let (m, c) = (self.native_mse[t - 1], self.copy_mse[t - 1]);
            s += &format!("\n{t} | {m:.3e}, {} | {c:.3e}", dy(&self.objects[t - 1]));
            for r in &self.reanchored {
                s += &format!(" | {:.3e}, {}", r.native_mse[t - 1], dy(&r.objects[t - 1]));
            }
        }
        let summary = |o: &[Scores]| {
            let mut d: Vec<f32> = o.iter().filter_map(|x| x.agent_dy).collect();
            d.sort_by(f32::total_cmp);
            let sharp = o
                .iter()
                .filter(|x| x.agent_iou.is_some_and(|i| i >= 0.5))
                .count();
            let median = d.get(d.len() / 2).copied().unwrap_or(f32::NAN);
            let share = 100.0 * sharp as f64 / d.len().max(1) as f64;
            format!("{median:.1} px, IoU ≥ ½ in {share:.0} %")
        };
        s += &format!(
            "\nall t: agent |Δy| median | {} | –",
            summary(&self.objects)
        );
        for r in &self.reanchored {
            s += &format!(" | {}", summary(&r.objects));
        }
        s
    }
}

/// Frame `t` predicted from the model's own frame at the last anchor `⌊(t − 1) / every⌋ · every`
/// (the real `o_0` for the first) and the actions since, as the page's play mode re-anchors.
#[derive(Serialize)]
pub struct Reanchored {
    pub every: usize,
    pub native_mse: Vec<f64>,
    pub objects: Vec<Scores>,
}

/// Pixel MSE (values in `[0, 1]`, over `H×W×3`) of an RGBA prediction against RGB truth, as
/// the page computes it.
fn mse(truth: &[u8], rgba: &[u8]) -> f64 {
    let rgb = rgba.chunks_exact(4).flat_map(|p| &p[..3]);
    let sum: f64 = truth
        .iter()
        .zip(rgb)
        .map(|(&a, &b)| ((a as f64 - b as f64) / 255.0).powi(2))
        .sum();
    sum / truth.len() as f64
}

/// The RGBA predictions of frames `1..=T` from `start`, the model's input at `t = 0` (RGB
/// bytes: `frames` frames, `o_0` last), re-anchored every `every` steps (`every ≥ T`: one pass
/// from `o_0` each) on the model's own last frames; 16 prefixes per call stay within a call's
/// limits.
pub(crate) fn predict_slice(
    model: &Model,
    start: &[u8],
    actions: &[f32],
    every: usize,
) -> Result<Vec<u8>> {
    let mut pred: Vec<u8> = vec![];
    let mut seen = start.to_vec();
    for a in (0..actions.len()).step_by(every.max(1)) {
        let anchor = &seen[seen.len() - start.len()..];
        let s = model.encode(&model.observation(dpwm::Observation::U8(anchor))?)?;
        let end = (a + every).min(actions.len());
        for chunk in (a + 1..=end).collect::<Vec<_>>().chunks(16) {
            let seqs: Vec<&[f32]> = chunk.iter().map(|&t| &actions[a..t]).collect();
            pred.extend(model.frames_rgba(&model.predict_encoded(&s, &seqs)?)?);
        }
        // `seen`: the input frames, then every predicted frame so far, as RGB.
        let new = &pred[(seen.len() - start.len()) / 3 * 4..];
        seen.extend(new.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]));
    }
    Ok(pred)
}

/// Truth beside prediction at each `t` of `ts`, a row each, at twice the size: a PNG.
pub(crate) fn write_pictures<'a>(
    path: &Path,
    ts: &[usize],
    truth: impl Fn(usize) -> &'a [u8],
    pred: &[u8],
    height: usize,
    width: usize,
) -> Result<()> {
    use plotters::prelude::*;
    let (scale, gap) = (2, 8);
    let (w, h) = (width * scale, height * scale);
    let size = (2 * w + 3 * gap, ts.len() * (h + gap) + gap);
    let root = BitMapBackend::new(path, (size.0 as u32, size.1 as u32)).into_drawing_area();
    root.fill(&WHITE)?;
    let plane = height * width;
    for (row, &t) in ts.iter().enumerate() {
        let rgba = &pred[(t - 1) * plane * 4..t * plane * 4];
        let rgb: Vec<u8> = rgba
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect();
        for (col, frame) in [truth(t), &rgb[..]].into_iter().enumerate() {
            let (x0, y0) = (gap + col * (w + gap), gap + row * (h + gap));
            for (i, p) in frame.chunks_exact(3).enumerate() {
                let (x, y) = (x0 + (i % width) * scale, y0 + (i / width) * scale);
                let colour = RGBColor(p[0], p[1], p[2]);
                for (dx, dy) in (0..scale).flat_map(|dx| (0..scale).map(move |dy| (dx, dy))) {
                    root.draw_pixel(((x + dx) as i32, (y + dy) as i32), &colour)?;
                }
            }
        }
    }
    root.present()?;
    Ok(())
}

/// Per frame `t = 1..=T`: the MSE and the objects of `pred` (RGBA) against `truth(t)`.
fn scores<'a>(
    pred: &[u8],
    truth: impl Fn(usize) -> &'a [u8],
    height: usize,
    width: usize,
) -> Result<(Vec<f64>, Vec<Scores>)> {
    let plane = height * width * 4;
    let mut out = (vec![], vec![]);
    for (i, p) in pred.chunks_exact(plane).enumerate() {
        out.0.push(mse(truth(i + 1), p));
        out.1.push(dpwm::objects::compare_bytes(
            p,
            truth(i + 1),
            height,
            width,
        )?);
    }
    Ok(out)
}

/// What `dpwm episode` exports: evaluation episode `episode`, steps `start..start+steps`, the
/// re-anchoring periods to predict it with too, and where to draw truth beside prediction.
pub struct Slice<'a> {
    pub episode: usize,
    pub start: usize,
    pub steps: usize,
    pub reanchor: &'a [usize],
    pub pictures: Option<&'a Path>,
}

/// Writes `episode.json` and `frames.rgb.gz` for `slice` into `out`.
pub fn export(model: &Model, data: &Dataset, slice: &Slice, out: &Path) -> Result<EpisodeSlice> {
    let Slice {
        episode,
        start,
        steps,
        reanchor,
        pictures,
    } = *slice;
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
    let before = model.config().frames() - 1;
    let frames: Vec<u8> = (0..before + steps + 1)
        .flat_map(|i| &all[(start + i).saturating_sub(before) * n..][..n])
        .copied()
        .collect();
    let actions = &ep.actions[start..start + steps];

    // One pass from o_0 per frame, and the same with every re-anchoring period asked for.
    let truth = |t: usize| &frames[(before + t) * n..][..n];
    // The model's input at t = 0: o_0 and the frames before it.
    let input = &frames[..(before + 1) * n];
    let one_pass = predict_slice(model, input, actions, steps)?;
    let (native_mse, objects) = scores(&one_pass, truth, height, width)?;
    if let Some(path) = pictures {
        let ts: Vec<usize> = [1, 16, 100].into_iter().filter(|&t| t <= steps).collect();
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        }
        write_pictures(path, &ts, truth, &one_pass, height, width)
            .with_context(|| format!("writing the pictures to {}", path.display()))?;
    }
    let first = model.frames_rgba(&model.observation(dpwm::Observation::U8(truth(0)))?)?;
    let copy_mse = (1..=steps).map(|t| mse(truth(t), &first)).collect();
    let reanchored = reanchor
        .iter()
        .map(|&every| {
            let pred = predict_slice(model, input, actions, every)?;
            let (native_mse, objects) = scores(&pred, truth, height, width)?;
            Ok(Reanchored {
                every,
                native_mse,
                objects,
            })
        })
        .collect::<Result<Vec<_>>>()?;

    std::fs::create_dir_all(out)?;
    let mut gz = GzEncoder::new(Vec::new(), Compression::best());
    gz.write_all(&frames)?;
    write_atomic(&out.join("frames.rgb.gz"), &gz.finish()?)?;
    let slice = EpisodeSlice {
        env: data.meta.env.clone(),
        source: ep.file.clone(),
        start,
        actions: actions.iter().map(|&a| a as u8).collect(),
        before,
        height,
        width,
        native_mse,
        copy_mse,
        objects,
        reanchored,
    };
    write_atomic(&out.join("episode.json"), &serde_json::to_vec(&slice)?)?;
    Ok(slice)
}
