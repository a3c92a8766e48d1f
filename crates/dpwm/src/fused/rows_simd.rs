//! `linear.rs`'s few-row product written with wasm's SIMD instructions: 16 outputs at a time in
//! four independent chains (the compiler's vectorization of the plain loop keeps one), each
//! output adding its products in order of `k` as the plain kernel does, so exact mode keeps its
//! bits. Built with the `relaxed-simd` feature, fast mode's step is one `f32x4.relaxed_madd`
//! (fused where the CPU has FMA); that module is the package's second one, chosen at init where
//! the engine validates it (scripts/build-pkg.sh).

use core::arch::wasm32::{f32x4_add, f32x4_mul, f32x4_splat, v128, v128_load, v128_store};

/// Outputs per step: four vectors of four.
const LANES: usize = 16;

/// `y += x·W` (`x`: rows of `n_in`, `W`: `[n_in, n_out]` row-major), `R` rows of `W` per pass;
/// multiply-adds where `fused` and the module has relaxed SIMD, a product then a sum otherwise.
pub(super) fn few_rows<const R: usize>(
    x: &[f32],
    w: &[f32],
    dims: [usize; 2],
    y: &mut [f32],
    fused: bool,
) {
    #[cfg(feature = "relaxed-simd")]
    if fused {
        return few_rows_relaxed::<R>(x, w, dims, y);
    }
    let _ = fused;
    rows::<R>(x, w, dims, y, |x, w, acc| f32x4_add(acc, f32x4_mul(x, w)));
}

#[cfg(feature = "relaxed-simd")]
#[target_feature(enable = "relaxed-simd")]
fn few_rows_relaxed<const R: usize>(x: &[f32], w: &[f32], dims: [usize; 2], y: &mut [f32]) {
    use core::arch::wasm32::f32x4_relaxed_madd;
    rows::<R>(x, w, dims, y, |x, w, acc| f32x4_relaxed_madd(x, w, acc));
}

/// The loops, `step(x, w, acc)` being `acc + x·w` lane by lane: `R` rows of `W` per pass over each
/// output row, as `linear::few_rows`.
#[inline(always)]
fn rows<const R: usize>(
    x: &[f32],
    w: &[f32],
    [n_in, n_out]: [usize; 2],
    y: &mut [f32],
    step: impl Fn(v128, v128, v128) -> v128,
) {
    let wide = n_out / LANES * LANES;
    for k in (0..n_in).step_by(R) {
        let rows = (n_in - k).min(R);
        let wb = &w[k * n_out..][..rows * n_out];
        for (xr, yr) in x.chunks_exact(n_in).zip(y.chunks_exact_mut(n_out)) {
            let xr = &xr[k..][..rows];
            let xs: [v128; R] = std::array::from_fn(|i| f32x4_splat(xr[i.min(rows - 1)]));
            for o in (0..wide).step_by(LANES) {
                // SAFETY: `o + 16 ≤ n_out`: 16 values of `yr` and of each of `wb`'s `rows` rows.
                unsafe {
                    let at = |p: *const f32, j: usize| p.add(o + 4 * j) as *const v128;
                    let mut acc: [v128; 4] = std::array::from_fn(|j| v128_load(at(yr.as_ptr(), j)));
                    for (i, &x) in xs.iter().enumerate().take(rows) {
                        let wi = wb.as_ptr().add(i * n_out);
                        for (j, acc) in acc.iter_mut().enumerate() {
                            *acc = step(x, v128_load(at(wi, j)), *acc);
                        }
                    }
                    for (j, acc) in acc.into_iter().enumerate() {
                        v128_store(at(yr.as_ptr(), j) as *mut v128, acc);
                    }
                }
            }
            for (o, y) in yr.iter_mut().enumerate().skip(wide) {
                *y = (0..rows).fold(*y, |acc, i| acc + xr[i] * wb[i * n_out + o]);
            }
        }
    }
}
