//! `linear.rs`'s product written with wasm's SIMD instructions, each output adding its products in
//! order of `k` as the plain kernel does, so exact mode keeps its bits. The outputs of a tile of
//! rows stay in registers over all of `k` (4 rows × 8 outputs: eight independent chains, each
//! step of `W` loaded once for four rows); the rows left over stream `W` in order. Built with the `relaxed-simd` feature,
//! fast mode's step is one `f32x4.relaxed_madd` (fused where the CPU has FMA); that module is the
//! package's second one, chosen at init where the engine validates it (scripts/build-pkg.sh).

use core::arch::wasm32::{f32x4_add, f32x4_mul, f32x4_splat, v128, v128_load, v128_store};

/// Rows of `x` per tile: from this many on, a product takes [`tile`].
const TILE: usize = 4;

/// `y += x·W` (`x`: rows of `n_in`, `W`: `[n_in, n_out]` row-major), `R` rows of `W` per pass
/// where `W` is streamed; multiply-adds where `fused` and the module has relaxed SIMD, a product
/// then a sum otherwise.
pub(super) fn product<const R: usize>(
    x: &[f32],
    w: &[f32],
    dims: [usize; 2],
    y: &mut [f32],
    fused: bool,
) {
    #[cfg(feature = "relaxed-simd")]
    if fused {
        return product_relaxed::<R>(x, w, dims, y);
    }
    let _ = fused;
    rows::<R>(x, w, dims, y, |x, w, acc| f32x4_add(acc, f32x4_mul(x, w)));
}

#[cfg(feature = "relaxed-simd")]
#[target_feature(enable = "relaxed-simd")]
fn product_relaxed<const R: usize>(x: &[f32], w: &[f32], dims: [usize; 2], y: &mut [f32]) {
    use core::arch::wasm32::f32x4_relaxed_madd;
    rows::<R>(x, w, dims, y, |x, w, acc| f32x4_relaxed_madd(x, w, acc));
}

/// The tiles of `TILE` rows, then the rows left over by [`stream`]; `step(x, w, acc)` is
/// `acc + x·w` lane by lane.
#[inline(always)]
fn rows<const R: usize>(
    x: &[f32],
    w: &[f32],
    dims: [usize; 2],
    y: &mut [f32],
    step: impl Fn(v128, v128, v128) -> v128 + Copy,
) {
    let [n_in, n_out] = dims;
    let xs = x.chunks_exact(TILE * n_in);
    let x_rest = xs.remainder();
    let mut ys = y.chunks_exact_mut(TILE * n_out);
    for (xt, yt) in xs.zip(&mut ys) {
        tile(xt, w, dims, yt, step);
    }
    stream::<R>(x_rest, w, dims, ys.into_remainder(), step);
}

/// A few rows: `W` read in order, `R` of its rows per pass over each output row, 16 outputs at a
/// time in four chains (the compiler's vectorization of the plain loop keeps one).
#[inline(always)]
fn stream<const R: usize>(
    x: &[f32],
    w: &[f32],
    [n_in, n_out]: [usize; 2],
    y: &mut [f32],
    step: impl Fn(v128, v128, v128) -> v128,
) {
    let wide = n_out / 16 * 16;
    for k in (0..n_in).step_by(R) {
        let rows = (n_in - k).min(R);
        let wb = &w[k * n_out..][..rows * n_out];
        for (xr, yr) in x.chunks_exact(n_in).zip(y.chunks_exact_mut(n_out)) {
            let xr = &xr[k..][..rows];
            let xs: [v128; R] = std::array::from_fn(|i| f32x4_splat(xr[i.min(rows - 1)]));
            for o in (0..wide).step_by(16) {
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

/// `TILE` rows, 8 outputs per step held in `2 · TILE` vectors over all of `k`; the outputs past
/// the last whole step one at a time, in the same order of `k`.
#[inline(always)]
fn tile(
    x: &[f32],
    w: &[f32],
    [n_in, n_out]: [usize; 2],
    y: &mut [f32],
    step: impl Fn(v128, v128, v128) -> v128,
) {
    const T: usize = TILE;
    const V: usize = 2;
    assert!(x.len() == T * n_in && y.len() == T * n_out && w.len() >= n_in * n_out);
    let width = 4 * V;
    let wide = n_out / width * width;
    for o in (0..wide).step_by(width) {
        // SAFETY: `o + width ≤ n_out`, so every load and store lies in row `t < T` of `y`
        // (`T · n_out` values) or row `k < n_in` of `W`, and `x`'s reads in its `T · n_in` values.
        unsafe {
            let at = |p: *const f32, j: usize| p.add(o + 4 * j) as *const v128;
            let yp = y.as_mut_ptr();
            let mut acc: [[v128; V]; T] = std::array::from_fn(|t| {
                std::array::from_fn(|j| v128_load(at(yp.add(t * n_out), j)))
            });
            for k in 0..n_in {
                let wk = w.as_ptr().add(k * n_out);
                let wv: [v128; V] = std::array::from_fn(|j| v128_load(at(wk, j)));
                for (t, acc) in acc.iter_mut().enumerate() {
                    let xs = f32x4_splat(*x.get_unchecked(t * n_in + k));
                    for (acc, &wv) in acc.iter_mut().zip(&wv) {
                        *acc = step(xs, wv, *acc);
                    }
                }
            }
            for (t, acc) in acc.into_iter().enumerate() {
                for (j, acc) in acc.into_iter().enumerate() {
                    v128_store(at(yp.add(t * n_out), j) as *mut v128, acc);
                }
            }
        }
    }
    for (xr, yr) in x.chunks_exact(n_in).zip(y.chunks_exact_mut(n_out)) {
        for (o, y) in yr.iter_mut().enumerate().skip(wide) {
            *y = (0..n_in).fold(*y, |acc, k| acc + xr[k] * w[k * n_out + o]);
        }
    }
}
