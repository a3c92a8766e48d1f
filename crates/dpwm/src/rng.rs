//! The crate's one random stream: SplitMix64, the same numbers on every platform (weight init,
//! dropout, the trainer's sampling).

/// SplitMix64's increment, `γ`.
const GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// SplitMix64's output function.
#[inline(always)]
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// SplitMix64: tiny, fast, and the same stream on every platform.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed ^ GAMMA)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(GAMMA);
        mix(self.0)
    }

    /// The next `n` draws of [`Self::next_u64`] as an iterator whose steps do not wait on each
    /// other (draw `i` is `mix(state + i·γ)`), so a loop over it pipelines and vectorizes.
    pub fn draws(&mut self, n: usize) -> impl Iterator<Item = u64> + use<> {
        let start = self.0;
        self.0 = start.wrapping_add(GAMMA.wrapping_mul(n as u64));
        (1..n as u64 + 1).map(move |i| mix(start.wrapping_add(GAMMA.wrapping_mul(i))))
    }

    /// Moves past the next `n` draws.
    pub fn skip(&mut self, n: usize) {
        self.0 = self.0.wrapping_add(GAMMA.wrapping_mul(n as u64));
    }

    /// Uniform in `[0, 1)`.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform integer in `lo..=hi`.
    pub fn range(&mut self, lo: usize, hi: usize) -> usize {
        lo + (self.next_u64() % (hi - lo + 1) as u64) as usize
    }

    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.uniform();
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (core::f64::consts::TAU * u2).cos()
    }
}
