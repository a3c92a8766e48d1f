//! Batched, validated model inputs: action sequences of per-sample length `K` and the state
//! normalization stored with the weights.

use burn::tensor::{Device, Int, Tensor, TensorData};
use serde::{Deserialize, Serialize};

use crate::config::ActionSpace;
use crate::error::{Error, Result, check_finite, check_len, check_values};

/// Action values of a padded batch.
#[derive(Clone, Debug)]
pub enum ActionValues {
    /// `[B, T, A]` real actions.
    Continuous(Tensor<3>),
    /// `[B, T]` action indices.
    Discrete(Tensor<2, Int>),
}

/// A batch of action sequences padded to the longest, `T`; sample `b` has `lengths[b]` valid
/// steps (its horizon `K`), and its padding never changes its prediction.
#[derive(Clone, Debug)]
pub struct ActionBatch {
    pub values: ActionValues,
    pub lengths: Vec<usize>,
}

impl ActionBatch {
    /// Builds a batch from one flat sequence per sample (`K × step_len` values each), checking
    /// lengths, finiteness and discrete ranges against `space`.
    pub fn new(space: ActionSpace, sequences: &[&[f32]], device: &Device) -> Result<Self> {
        let step = space.step_len();
        let mut lengths = Vec::with_capacity(sequences.len());
        for (b, seq) in sequences.iter().enumerate() {
            if seq.is_empty() || seq.len() % step != 0 {
                return Err(Error::Shape {
                    what: format!("action sequence {b}"),
                    expected: format!("a positive multiple of {step} values (K steps × {step})"),
                    got: seq.len().to_string(),
                });
            }
            check_values(&format!("action sequence {b}"), seq)?;
            if let ActionSpace::Discrete { n } = space
                && let Some(step) = seq
                    .iter()
                    .position(|&v| v < 0.0 || v >= n as f32 || v.fract() != 0.0)
            {
                return Err(Error::ActionOutOfRange {
                    sequence: b,
                    step,
                    value: seq[step],
                    n,
                });
            }
            lengths.push(seq.len() / step);
        }
        if sequences.is_empty() {
            return Err(Error::Shape {
                what: "action batch".into(),
                expected: "at least one sequence".into(),
                got: "0".into(),
            });
        }
        let t = *lengths.iter().max().unwrap_or(&1);
        let mut flat = vec![0f32; sequences.len() * t * step];
        for (b, seq) in sequences.iter().enumerate() {
            flat[b * t * step..b * t * step + seq.len()].copy_from_slice(seq);
        }
        let b = sequences.len();
        let values = match space {
            ActionSpace::Continuous { dim } => ActionValues::Continuous(Tensor::from_data(
                TensorData::new(flat, [b, t, dim]),
                device,
            )),
            ActionSpace::Discrete { .. } => {
                let ids: Vec<i64> = flat.iter().map(|&v| v as i64).collect();
                ActionValues::Discrete(Tensor::from_data(TensorData::new(ids, [b, t]), device))
            }
        };
        Ok(Self { values, lengths })
    }

    /// Builds a batch from tensors already on the device (the trainer's path); `lengths` must be
    /// in `1..=T`.
    pub fn from_tensors(values: ActionValues, lengths: Vec<usize>) -> Self {
        Self { values, lengths }
    }

    pub fn batch_size(&self) -> usize {
        self.lengths.len()
    }

    /// Padded length `T`.
    pub fn steps(&self) -> usize {
        match &self.values {
            ActionValues::Continuous(t) => t.dims()[1],
            ActionValues::Discrete(t) => t.dims()[1],
        }
    }

    pub fn device(&self) -> Device {
        match &self.values {
            ActionValues::Continuous(t) => t.device(),
            ActionValues::Discrete(t) => t.device(),
        }
    }

    /// Steps `range` of every sample, with lengths clipped to it (used by rollouts).
    pub fn slice_steps(&self, range: core::ops::Range<usize>) -> Self {
        let values = match &self.values {
            ActionValues::Continuous(t) => {
                ActionValues::Continuous(t.clone().narrow(1, range.start, range.len()))
            }
            ActionValues::Discrete(t) => {
                ActionValues::Discrete(t.clone().narrow(1, range.start, range.len()))
            }
        };
        let lengths = self
            .lengths
            .iter()
            .map(|&l| l.clamp(range.start, range.end) - range.start)
            .map(|l| l.max(1))
            .collect();
        Self { values, lengths }
    }

    /// Repeats a one-sample batch once per entry of `lengths`, with those lengths (prefix queries).
    pub fn repeat(&self, lengths: Vec<usize>) -> Self {
        let n = lengths.len();
        let values = match &self.values {
            ActionValues::Continuous(t) => ActionValues::Continuous(t.clone().repeat_dim(0, n)),
            ActionValues::Discrete(t) => ActionValues::Discrete(t.clone().repeat_dim(0, n)),
        };
        Self { values, lengths }
    }

    /// `P = horizons.len() / B` prefixes of each sample: row `b · P + p` is sample `b`'s first
    /// `horizons[b · P + p]` steps (each in `1..=` its length).
    pub fn prefixes_of(&self, horizons: &[usize]) -> Self {
        let (b, device) = (self.batch_size(), self.device());
        let p = horizons.len() / b;
        let rows: Vec<i64> = (0..b as i64)
            .flat_map(|i| std::iter::repeat_n(i, p))
            .collect();
        let rows = Tensor::<1, Int>::from_data(TensorData::new(rows, [b * p]), &device);
        let steps = horizons.iter().copied().max().unwrap_or(1);
        let values = match &self.values {
            ActionValues::Continuous(t) => {
                ActionValues::Continuous(t.clone().narrow(1, 0, steps).select(0, rows))
            }
            ActionValues::Discrete(t) => {
                ActionValues::Discrete(t.clone().narrow(1, 0, steps).select(0, rows))
            }
        };
        Self {
            values,
            lengths: horizons.to_vec(),
        }
    }

    /// `[B, T, A]` real features per step: the actions themselves, or one-hot codes of `n`.
    pub fn features(&self, space: ActionSpace) -> Tensor<3> {
        match (&self.values, space) {
            (ActionValues::Continuous(t), _) => t.clone(),
            (ActionValues::Discrete(t), ActionSpace::Discrete { n }) => {
                t.clone().one_hot(n).float()
            }
            (ActionValues::Discrete(t), ActionSpace::Continuous { dim }) => {
                t.clone().one_hot(dim).float()
            }
        }
    }

    /// Checks that this batch fits a model with action space `space` and horizon limit `max`.
    pub fn check(&self, space: ActionSpace, max: usize) -> Result<()> {
        let got = match &self.values {
            ActionValues::Continuous(t) => ActionSpace::Continuous { dim: t.dims()[2] },
            ActionValues::Discrete(_) => match space {
                ActionSpace::Discrete { .. } => space,
                _ => ActionSpace::Discrete { n: 0 },
            },
        };
        if got != space {
            return Err(Error::ActionSpace {
                expected: format!("{space:?}"),
                got: format!("{got:?}"),
            });
        }
        match self.lengths.iter().find(|&&k| k == 0 || k > max) {
            Some(&k) => Err(Error::Horizon { k, max }),
            None => Ok(()),
        }
    }
}

/// Each row of `x: [B, W]` `p` times in a row: `[B · p, W]`.
pub fn repeat_rows(x: Tensor<2>, p: usize) -> Tensor<2> {
    let [b, w] = x.dims();
    x.unsqueeze_dim::<3>(1).repeat_dim(1, p).reshape([b * p, w])
}

/// Per-dimension state statistics; models see `(s − mean) / std` (paper Sec. 3.1: training in
/// normalized state space).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Normalizer {
    pub mean: Vec<f32>,
    pub std: Vec<f32>,
}

impl Normalizer {
    /// The identity for `dim` values (pixels, or an untrained model).
    pub fn identity(dim: usize) -> Self {
        Self {
            mean: vec![0.0; dim],
            std: vec![1.0; dim],
        }
    }

    /// Mean and standard deviation of `rows` (each `dim` values); a constant dimension gets std 1.
    pub fn fit(rows: &[f32], dim: usize) -> Result<Self> {
        if dim == 0 || rows.is_empty() || !rows.len().is_multiple_of(dim) {
            return Err(Error::Shape {
                what: "normalizer data".into(),
                expected: format!("a positive multiple of {dim}"),
                got: rows.len().to_string(),
            });
        }
        check_finite("normalizer data", rows)?;
        let n = (rows.len() / dim) as f64;
        let mut mean = vec![0f64; dim];
        let mut sq = vec![0f64; dim];
        for row in rows.chunks(dim) {
            for (i, &v) in row.iter().enumerate() {
                mean[i] += v as f64;
                sq[i] += (v as f64) * (v as f64);
            }
        }
        let mean: Vec<f64> = mean.iter().map(|m| m / n).collect();
        let std = sq
            .iter()
            .zip(&mean)
            .map(|(s, m)| (s / n - m * m).max(0.0).sqrt())
            .map(|s| if s < 1e-6 { 1.0 } else { s as f32 });
        Ok(Self {
            mean: mean.iter().map(|&m| m as f32).collect(),
            std: std.collect(),
        })
    }

    pub fn dim(&self) -> usize {
        self.mean.len()
    }

    /// Checks the statistics themselves (used when loading a weights file).
    pub fn check(&self, dim: usize) -> Result<()> {
        check_len("normalizer mean", self.mean.len(), dim)?;
        check_len("normalizer std", self.std.len(), dim)?;
        check_finite("normalizer mean", &self.mean)?;
        check_finite("normalizer std", &self.std)?;
        if let Some(i) = self.mean.iter().position(|m| m.abs() > 1e6) {
            return Err(Error::Weights(format!(
                "normalizer mean[{i}] = {} is outside -1e6..=1e6",
                self.mean[i]
            )));
        }
        match self.std.iter().position(|s| !(1e-6..=1e6).contains(s)) {
            Some(i) => Err(Error::Weights(format!(
                "normalizer std[{i}] = {} is outside 1e-6..=1e6",
                self.std[i]
            ))),
            None => Ok(()),
        }
    }

    fn stats(&self, device: &Device) -> (Tensor<2>, Tensor<2>) {
        let d = self.dim();
        let mean = Tensor::from_data(TensorData::new(self.mean.clone(), [1, d]), device);
        let std = Tensor::from_data(TensorData::new(self.std.clone(), [1, d]), device);
        (mean, std)
    }

    /// `[B, D]` raw → normalized.
    pub fn normalize(&self, x: Tensor<2>) -> Tensor<2> {
        let (mean, std) = self.stats(&x.device());
        (x - mean) / std
    }

    /// `[B, D]` normalized → raw.
    pub fn denormalize(&self, x: Tensor<2>) -> Tensor<2> {
        let (mean, std) = self.stats(&x.device());
        x * std + mean
    }
}

/// An `H×W×C` u8 frame (as stored in datasets and given by browsers) → the model's `C×H×W`
/// values in `[0, 1]`.
pub fn frame_to_chw(hwc: &[u8], channels: usize, height: usize, width: usize) -> Result<Vec<f32>> {
    check_len("frame", hwc.len(), channels * height * width)?;
    let mut out = vec![0f32; hwc.len()];
    for (i, px) in hwc.chunks_exact(channels).enumerate() {
        for (c, &v) in px.iter().enumerate() {
            out[c * height * width + i] = v as f32 / 255.0;
        }
    }
    Ok(out)
}

/// The model's `C×H×W` values in `[0, 1]` → an `H×W×4` RGBA u8 image (alpha 255), ready for a
/// browser's `ImageData`. Channels beyond the first three are dropped; one channel is grey.
pub fn chw_to_rgba(chw: &[f32], channels: usize, height: usize, width: usize) -> Result<Vec<u8>> {
    check_len("frame", chw.len(), channels * height * width)?;
    let plane = height * width;
    let mut out = vec![255u8; plane * 4];
    for i in 0..plane {
        for c in 0..3 {
            let v = chw[c.min(channels - 1) * plane + i];
            out[i * 4 + c] = (v.clamp(0.0, 1.0) * 255.0).round() as u8;
        }
    }
    Ok(out)
}
