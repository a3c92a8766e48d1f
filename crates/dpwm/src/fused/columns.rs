//! The layouts both directions of the convolutions of `E` and `D` share: the im2col columns of
//! a frame, and the gather of a transposed convolution's taps into its output.

use std::borrow::Cow;

/// The columns of one sample for a convolution, written into `cols` (zeros, `C·k·k × H'·W'`): row
/// `(ci, ki, kj)` holds input pixel `(s·y + ki − p, s·x + kj − p)` at column `(y, x)`, zero
/// outside the frame. Each input line is first split into its `s` phases (phase `r` holds
/// columns `r, r + s, …`), so that every line of the columns is one contiguous copy: input
/// column `s·x + q` is phase `q mod s` at `x + ⌊q / s⌋`.
#[inline(always)]
pub(super) fn im2col(
    sample: &[f32],
    [_, h, w]: [usize; 3],
    [oh, ow]: [usize; 2],
    k: usize,
    stride: usize,
    padding: usize,
    cols: &mut [f32],
) {
    let pw = w.div_ceil(stride);
    let phases: Cow<[f32]> = match stride {
        1 => Cow::Borrowed(sample),
        _ => {
            let mut phases = vec![0f32; sample.len() / w * stride * pw];
            let lines = sample
                .chunks_exact(w)
                .zip(phases.chunks_exact_mut(stride * pw));
            for (line, dst) in lines {
                for (r, dst) in dst.chunks_exact_mut(pw).enumerate() {
                    dst.iter_mut()
                        .zip(line[r..].iter().step_by(stride))
                        .for_each(|(d, &v)| *d = v);
                }
            }
            Cow::Owned(phases)
        }
    };
    for (row, dst) in cols.chunks_exact_mut(oh * ow).enumerate() {
        let (ci, ki, kj) = (row / (k * k), row / k % k, row % k);
        // Output columns whose input column lies inside the frame.
        let x_lo = padding.saturating_sub(kj).div_ceil(stride);
        let x_hi = ow.min((w + padding).saturating_sub(kj).div_ceil(stride));
        if x_lo >= x_hi {
            continue;
        }
        let q = kj as isize - padding as isize;
        let (phase, shift) = (q.rem_euclid(stride as isize), q.div_euclid(stride as isize));
        let first = (x_lo as isize + shift) as usize;
        for (y, dst) in dst.chunks_exact_mut(ow).enumerate() {
            let Some(iy) = (stride * y + ki).checked_sub(padding).filter(|&iy| iy < h) else {
                continue;
            };
            let line = (ci * h + iy) * stride * pw + phase as usize * pw;
            dst[x_lo..x_hi].copy_from_slice(&phases[line + first..][..x_hi - x_lo]);
        }
    }
}

/// `(k, input offset)` of the two taps of [`conv_transpose2d`](super::conv_transpose2d) that
/// reach output parity 0 and 1, per axis.
const TAPS: [[(usize, isize); 2]; 2] = [[(1, 0), (3, -1)], [(0, 1), (2, 0)]];

/// Row `oy` of one output channel of [`conv_transpose2d`](super::conv_transpose2d) from its 16
/// tap planes (`H·W` each): the even and the odd columns summed apart in `halves` (contiguous
/// adds), then interleaved.
#[inline(always)]
pub(super) fn output_row(
    line: &mut [f32],
    planes: &[f32],
    oy: usize,
    [h, w]: [usize; 2],
    bias: f32,
    halves: &mut [f32],
) {
    halves.fill(bias);
    let (even, odd) = halves.split_at_mut(w);
    for &(ky, dy) in &TAPS[oy % 2] {
        let Some(iy) = (oy / 2).checked_add_signed(dy).filter(|&iy| iy < h) else {
            continue;
        };
        for (half, taps_x) in [&mut *even, &mut *odd].into_iter().zip(&TAPS) {
            for &(kx, dx) in taps_x {
                let src = &planes[(ky * 4 + kx) * h * w + iy * w..][..w];
                // Output column `2x + parity` takes input column `x + dx`.
                let (dst, src) = match dx {
                    0 => (&mut half[..], src),
                    1 => (&mut half[..w - 1], &src[1..]),
                    _ => (&mut half[1..], &src[..w - 1]),
                };
                dst.iter_mut().zip(src).for_each(|(d, s)| *d += s);
            }
        }
    }
    for (pair, (&e, &o)) in line.chunks_exact_mut(2).zip(even.iter().zip(odd.iter())) {
        pair[0] = e;
        pair[1] = o;
    }
}
