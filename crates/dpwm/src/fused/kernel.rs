//! What the fused kernels share: the device check, the numerics mode, the one-pass map, the
//! vector-width dispatch and the branch-free `exp`/`erfc` they vectorize.

use std::cell::Cell;

use burn::backend::flex::FlexTensor;
use burn::tensor::{Device, Shape, Tensor, TensorData};

/// How burn-flex inference multiplies matrices (docs/numerics.md).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Numerics {
    /// The fastest kernel of each target: `gemm`'s, which picks FMA and AVX-512 where the CPU has
    /// them, so another CPU or wasm rounds differently (within 1e-6 on a DPWM pass).
    #[default]
    Fast,
    /// Every product and convolution as one fixed-order sum without FMA: the same bits on every
    /// x86-64, aarch64 and wasm (every other inference kernel already is).
    Exact,
}

impl Numerics {
    /// Its name in configs, on the command line and in JS: `"fast"` or `"exact"`.
    pub fn name(self) -> &'static str {
        match self {
            Numerics::Fast => "fast",
            Numerics::Exact => "exact",
        }
    }
}

impl std::str::FromStr for Numerics {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "fast" => Ok(Numerics::Fast),
            "exact" => Ok(Numerics::Exact),
            other => Err(format!(
                "numerics: expected \"fast\" or \"exact\", got {other:?}"
            )),
        }
    }
}

thread_local! {
    static NUMERICS: Cell<Numerics> = const { Cell::new(Numerics::Fast) };
}

/// Runs `f` with `numerics` on this thread, then gives the thread its mode back (also on a panic).
pub fn with_numerics<R>(numerics: Numerics, f: impl FnOnce() -> R) -> R {
    struct Restore(Numerics);
    impl Drop for Restore {
        fn drop(&mut self) {
            NUMERICS.with(|n| n.set(self.0));
        }
    }
    let _restore = Restore(NUMERICS.with(|n| n.replace(numerics)));
    f()
}

/// This thread's mode ([`with_numerics`]).
pub(crate) fn exact() -> bool {
    NUMERICS.with(|n| n.get()) == Numerics::Exact
}

/// burn-flex without autodiff. (An autodiff device compares equal to its inner device, so the
/// check must ask for autodiff too: leaving the graph would cut the gradients.)
pub(crate) fn on_cpu_inference(device: &Device) -> bool {
    *device == Device::flex() && !device.is_autodiff()
}

/// burn-flex with autodiff, where the backend extensions (feature `autodiff`) run their own
/// backward kernels.
pub(crate) fn on_cpu_training(device: &Device) -> bool {
    *device == Device::flex() && device.is_autodiff() && cfg!(feature = "autodiff")
}

/// The values of a contiguous f32 tensor.
pub(super) fn values(t: &FlexTensor) -> &[f32] {
    &t.storage::<f32>()[..t.layout().num_elements()]
}

/// A flex tensor of `v`.
pub(super) fn tensor(v: Vec<f32>, shape: impl Into<Shape>) -> FlexTensor {
    FlexTensor::from_data(TensorData::new(v, shape))
}

/// `f` on every value in one pass on burn-flex inference; burn's `op` otherwise.
pub(super) fn map<const D: usize>(
    x: Tensor<D>,
    op: impl FnOnce(Tensor<D>) -> Tensor<D>,
    f: impl Fn(f32) -> f32,
) -> Tensor<D> {
    let device = x.device();
    if !on_cpu_inference(&device) {
        return op(x);
    }
    let mut data = x.into_data();
    let v = data.as_mut_slice::<f32>().expect("float tensors are f32");
    wide(
        #[inline(always)]
        || v.iter_mut().for_each(|x| *x = f(*x)),
    );
    Tensor::from_data(data, &device)
}

/// `t` laid out contiguously from offset 0 (a copy only where it is a view).
pub(super) fn contiguous(t: FlexTensor) -> FlexTensor {
    if t.is_contiguous() && t.layout().start_offset() == 0 {
        t
    } else {
        t.to_contiguous()
    }
}

/// Runs `f` compiled for AVX-512 where the CPU has it, so the loops above vectorize 16 lanes wide
/// instead of x86-64's baseline 4 (SSE2): the same IEEE operations (no FMA), so the same bits.
/// Elsewhere (wasm: simd128 is on at compile time) `f` as it is.
#[inline(always)]
pub(crate) fn wide<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    {
        #[target_feature(enable = "avx512f")]
        fn avx512<R>(f: impl FnOnce() -> R) -> R {
            f()
        }
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU has AVX-512F.
            return unsafe { avx512(f) };
        }
    }
    f()
}

/// `erfc(z)` to a relative error below 1.2e-7 (the Chebyshev fit `erfcc` of Numerical Recipes,
/// Sec. 6.2: `t·e^{−z² + P(t)}`, `t = 1 / (1 + |z|/2)`), and `erfc(z) = 2 − erfc(−z)` below 0;
/// branch-free like [`exp`].
#[inline(always)]
#[allow(clippy::excessive_precision)] // the published digits
pub(super) fn erfc(z: f32) -> f32 {
    let a = z.abs();
    let t = 1.0 / (1.0 + 0.5 * a);
    let mut p = 0.170_872_77;
    for c in [
        -0.822_152_23,
        1.488_515_87,
        -1.135_203_98,
        0.278_868_07,
        -0.186_288_06,
        0.096_784_18,
        0.374_091_96,
        1.000_023_68,
        -1.265_512_23,
    ] {
        p = p * t + c;
    }
    let e = t * exp(p - a * a);
    if z < 0.0 { 2.0 - e } else { e }
}

/// `Σ f(x)` over `xs` in f64, in 8 running sums so the loop vectorizes (one running sum is a
/// chain the compiler must keep in order). f64: a group holds up to 51,200 values.
#[inline(always)]
pub(super) fn lane_sum(xs: &[f32], f: impl Fn(f64) -> f64) -> f64 {
    const LANES: usize = 8;
    let mut acc = [0.0f64; LANES];
    let chunks = xs.chunks_exact(LANES);
    let rest: f64 = chunks.remainder().iter().map(|&x| f(x as f64)).sum();
    for chunk in chunks {
        for (a, &x) in acc.iter_mut().zip(chunk) {
            *a += f(x as f64);
        }
    }
    acc.iter().sum::<f64>() + rest
}

/// `Σ a·b` in f64, in 8 running sums like [`lane_sum`].
#[inline(always)]
pub(super) fn lane_dot(a: &[f32], b: &[f32]) -> f64 {
    const LANES: usize = 8;
    let mut acc = [0.0f64; LANES];
    let (a8, b8) = (a.chunks_exact(LANES), b.chunks_exact(LANES));
    let rest: f64 = (a8.remainder().iter().zip(b8.remainder()))
        .map(|(&a, &b)| a as f64 * b as f64)
        .sum();
    for (a, b) in a8.zip(b8) {
        for k in 0..LANES {
            acc[k] += a[k] as f64 * b[k] as f64;
        }
    }
    acc.iter().sum::<f64>() + rest
}

/// `e^x` within 2 ulp of `f32::exp` on `[−87, 88]`, 0 below it (where `e^x` nears the
/// subnormals, which cost x86 about a hundred cycles per operation in the products that follow),
/// clamped above it; NaN stays NaN. `x = n·ln 2 + r` with `ln 2` split in two (Cody–Waite), `e^r`
/// by its Taylor series to degree 7 (`|r| ≤ ln 2 / 2`: remainder below 6e-9), `2^n` written into
/// the exponent bits. No branches, no float-to-int conversion (Rust's saturates lane by lane),
/// no `mul_add` (a library call in wasm, which has no fused multiply-add): loops over it vectorize.
#[inline(always)]
pub(super) fn exp(x: f32) -> f32 {
    const LN2_HI: f32 = 0.693_359_4;
    const LN2_LO: f32 = -2.121_944_4e-4;
    // 1.5 · 2^23: `t = y + ROUND` rounds `y` to an integer `n`, held in the low bits of `t`.
    const ROUND: f32 = 12_582_912.0;
    let tiny = x < -87.0;
    let x = x.clamp(-87.0, 88.0);
    let t = x * std::f32::consts::LOG2_E + ROUND;
    let n = t - ROUND;
    let r = x - n * LN2_HI - n * LN2_LO;
    let mut p = 1.0 / 5040.0;
    for c in [
        1.0 / 720.0,
        1.0 / 120.0,
        1.0 / 24.0,
        1.0 / 6.0,
        0.5,
        1.0,
        1.0,
    ] {
        p = p * r + c;
    }
    // `(n + 127) << 23`, the bits of `2^n`, from `t`'s bits `0x4B40_0000 + n`.
    let two_n = t.to_bits().wrapping_sub(0x4B40_0000 - 127) << 23;
    let e = p * f32::from_bits(two_n);
    if tiny { 0.0 } else { e }
}

#[cfg(test)]
mod tests {
    use super::exp;

    /// Every 97th f32 in the range, against the library `exp`.
    #[test]
    fn exp_is_within_two_ulp() {
        let (lo, hi) = ((-87.0f32).to_bits(), 88.0f32.to_bits());
        let negative = ((-0.0f32).to_bits()..lo).step_by(97).map(f32::from_bits);
        let positive = (0..hi).step_by(97).map(f32::from_bits);
        for x in negative.chain(positive) {
            let (want, got) = (x.exp(), exp(x));
            let ulp = (want.to_bits() as i64 - got.to_bits() as i64).abs();
            assert!(ulp <= 2, "exp({x:e}) = {got:e}, want {want:e} ({ulp} ulp)");
        }
        assert!(exp(f32::NAN).is_nan());
        assert_eq!(exp(-87.5), 0.0);
        assert_eq!(exp(1e4), exp(88.0));
    }
}
