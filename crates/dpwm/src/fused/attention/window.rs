//! Where `φ`'s attention looks: the [`Window`] of one pass (the samples' rows, heads, reach and
//! dropout) and the kernels' views of it ([`Heads`], [`Samples`]).

use burn::tensor::Device;

use super::band::Band;
use crate::fused::rows::Rows;

/// The attention pattern of one pass of `φ`, shared by every layer: where each sample's steps lie
/// among the rows, the heads side by side in a row, the keys each query sees before (`back`) and
/// after (`ahead`) itself among its sample's steps, and the dropout on the probabilities.
#[derive(Clone, Debug)]
pub struct Window {
    pub lengths: Vec<usize>,
    pub starts: Vec<usize>,
    pub heads: usize,
    pub back: usize,
    pub ahead: usize,
    pub dropout: f64,
    /// The plain body's padded length and band of keys (padded rows only).
    pub(super) plain: Option<(usize, Band)>,
}

impl Window {
    /// For the rows `rows` lays out.
    pub fn new(
        rows: &Rows,
        heads: usize,
        (back, ahead): (usize, usize),
        dropout: f64,
        device: &Device,
    ) -> Self {
        let plain = (!rows.packed).then(|| {
            let band = Band::new(&rows.lengths, rows.steps, (back, ahead), device);
            (rows.steps, band)
        });
        Self {
            lengths: rows.lengths.clone(),
            starts: rows.starts.clone(),
            heads,
            back,
            ahead,
            dropout,
            plain,
        }
    }

    /// The kernels' view of rows of `d` values.
    pub(super) fn heads(&self, d: usize) -> Heads {
        let t = self.lengths.iter().copied().max().unwrap_or(0);
        Heads::new(t, d, self.heads, (self.back, self.ahead))
    }

    pub(super) fn samples(&self) -> Samples<'_> {
        let (lengths, starts) = (&self.lengths[..], &self.starts[..]);
        Samples { lengths, starts }
    }
}

/// Where each sample's steps lie among the rows: `starts[b]..starts[b] + lengths[b]`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Samples<'a> {
    pub lengths: &'a [usize],
    pub starts: &'a [usize],
}

impl Samples<'_> {
    /// `(b, first row, length)` of every sample.
    pub fn each(&self) -> impl Iterator<Item = (usize, usize, usize)> + '_ {
        let pairs = self.starts.iter().zip(self.lengths);
        pairs.enumerate().map(|(b, (&s, &l))| (b, s, l))
    }
}

/// How a row of `D` holds `heads` heads side by side, the longest sample `t`, and the window each
/// query sees.
#[derive(Clone, Copy, Debug)]
pub(super) struct Heads {
    pub t: usize,
    pub d: usize,
    pub heads: usize,
    pub back: usize,
    pub ahead: usize,
    /// `d / heads`, kept (a division in the inner loops otherwise).
    dh: usize,
}

impl Heads {
    pub fn new(t: usize, d: usize, heads: usize, (back, ahead): (usize, usize)) -> Self {
        let dh = d / heads;
        Self {
            t,
            d,
            heads,
            back,
            ahead,
            dh,
        }
    }

    #[inline(always)]
    pub fn dh(&self) -> usize {
        self.dh
    }

    /// Key slots per query: `back + 1 + ahead`.
    pub fn slots(&self) -> usize {
        self.back + 1 + self.ahead
    }

    /// Where head `h` of step `i` of the sample whose steps start at row `start` begins.
    #[inline(always)]
    pub fn at(&self, start: usize, i: usize, h: usize) -> usize {
        (start + i) * self.d + h * self.dh()
    }

    /// Where query `i`'s slots start in `[B, H, T, slots]` (slot `r` holds key `i + r − back`).
    #[inline(always)]
    pub fn row(&self, batch: usize, h: usize, i: usize) -> usize {
        ((batch * self.heads + h) * self.t + i) * self.slots()
    }

    /// The keys query `i` of a sequence of `len` real steps sees.
    #[inline(always)]
    pub fn keys(&self, i: usize, len: usize) -> std::ops::RangeInclusive<usize> {
        i.saturating_sub(self.back)..=(i + self.ahead).min(len - 1)
    }
}
