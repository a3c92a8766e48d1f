//! Where a batch's action steps lie among the rows of `φ`'s tokens (Sec. 2.3), and the pooling
//! that reads them: on burn-flex the real steps packed one sample after another, so that no
//! row-wise op of `φ` works on padding; on the tensor path (other devices) padded to the longest.

use burn::tensor::{Device, Int, Tensor, TensorData};

use super::kernel::{on_cpu_inference, on_cpu_training};
use super::linear::matmul;

/// Where a batch's steps lie among the rows of `φ`'s tokens: on burn-flex the real steps of each
/// sample one after another (`packed`: every row-wise op — the projections, LayerNorm, the FFN —
/// skips the padding), elsewhere `steps` rows per sample, padded.
pub struct Rows {
    pub lengths: Vec<usize>,
    pub starts: Vec<usize>,
    pub steps: usize,
    pub packed: bool,
}

impl Rows {
    /// For samples of `lengths` steps, padded to `steps`, on `device`.
    pub fn new(lengths: &[usize], steps: usize, device: &Device) -> Self {
        let packed = on_cpu_inference(device) || on_cpu_training(device);
        let lengths = lengths.to_vec();
        let starts = match packed {
            true => (lengths.iter())
                .scan(0, |row, &len| Some(std::mem::replace(row, *row + len)))
                .collect(),
            false => (0..lengths.len()).map(|b| b * steps).collect(),
        };
        Self {
            lengths,
            starts,
            steps,
            packed,
        }
    }

    /// Rows in all.
    pub fn count(&self) -> usize {
        match self.packed {
            true => self.lengths.iter().sum(),
            false => self.lengths.len() * self.steps,
        }
    }

    /// The padded steps `b · steps + i` that are real (`i < lengths[b]`), in order: the rows of
    /// the packed layout, as indices for `select`.
    pub(crate) fn padded_real(&self, device: &Device) -> Tensor<1, Int> {
        let steps = self.steps;
        let real = |(b, &len): (usize, &usize)| (0..len).map(move |i| (b * steps + i) as i64);
        let v: Vec<i64> = self.lengths.iter().enumerate().flat_map(real).collect();
        let n = v.len();
        Tensor::from_data(TensorData::new(v, [n]), device)
    }

    /// For each padded step `b · steps + i`, the row that holds it (padding: the sample's last
    /// step), as indices for `select`.
    pub(crate) fn padded(&self, device: &Device) -> Tensor<1, Int> {
        let index = |(&start, &len): (&usize, &usize)| {
            (0..self.steps).map(move |i| (start + i.min(len - 1)) as i64)
        };
        let v: Vec<i64> = self
            .starts
            .iter()
            .zip(&self.lengths)
            .flat_map(index)
            .collect();
        Tensor::from_data(
            TensorData::new(v, [self.lengths.len() * self.steps]),
            device,
        )
    }
}

/// `Σ_i w(k, i) · token_i` for each of the `P = horizons.len() / B` prefix lengths `k` of each
/// sample, its steps `i` the rows `rows` gives it among `tokens: [R, D]`: `[B · P, D]`. Where
/// every sample holds `L = R / B` rows of its own (equal lengths, or the padded layout), one
/// `[P, L]·[L, D]` product per sample; otherwise one product with a `[B · P, R]` matrix of the
/// weights. Both add each output's terms in order of its rows (the other samples' zeros aside).
pub fn pool(
    tokens: Tensor<2>,
    rows: &Rows,
    horizons: &[usize],
    w: fn(usize, usize) -> f32,
) -> Tensor<2> {
    let (b, r) = (rows.starts.len(), rows.count());
    let p = horizons.len() / b;
    let l = r / b;
    let blocks = r % b == 0 && (rows.starts.iter().enumerate()).all(|(i, &s)| s == i * l);
    let width = if blocks { l } else { r };
    let mut m = vec![0.0f32; b * p * width];
    for (n, (&k, line)) in horizons.iter().zip(m.chunks_exact_mut(width)).enumerate() {
        let start = if blocks { 0 } else { rows.starts[n / p] };
        for (i, v) in line[start..][..k].iter_mut().enumerate() {
            *v = w(k, i);
        }
    }
    let device = tokens.device();
    match blocks {
        true => {
            let d = tokens.dims()[1];
            let m = Tensor::<3>::from_data(TensorData::new(m, [b, p, l]), &device);
            matmul(m, tokens.reshape([b, l, d])).reshape([b * p, d])
        }
        false => matmul(
            Tensor::from_data(TensorData::new(m, [b * p, r]), &device),
            tokens,
        ),
    }
}
