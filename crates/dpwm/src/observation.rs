//! Observations as users hold them (a state vector; a frame as `H×W×3` RGB or `H×W×4` RGBA
//! bytes, or floats in `[0, 1]`) to and from the model's layout, for every target.

use crate::config::ObsSpace;
use crate::error::{Error, Result, check_finite};
use crate::input::{chw_to_rgba, frame_to_chw};

/// Observations as given by a caller: one, or several back to back.
#[derive(Clone, Copy, Debug)]
pub enum Observation<'a> {
    /// States, or frames `H×W×C` with values in `[0, 1]`.
    F32(&'a [f32]),
    /// Frames `H×W×C` with values `0..=255`: RGB, or RGBA (`C` = 4, as in `ImageData`) where the
    /// length is not a whole number of RGB frames.
    U8(&'a [u8]),
    /// As [`Observation::U8`], but RGBA wherever the length is a whole number of RGBA frames
    /// (a `Uint8ClampedArray`, as `ImageData.data` is).
    U8Rgba(&'a [u8]),
}

/// `obs` in a model's flat layout for `space` (states as they are, frames `C×H×W` in `[0, 1]`),
/// back to back.
pub fn to_layout(space: ObsSpace, obs: Observation) -> Result<Vec<f32>> {
    let ObsSpace::Pixels {
        channels,
        height,
        width,
    } = space
    else {
        return match obs {
            Observation::F32(v) => Ok(v.to_vec()),
            _ => Err(Error::Shape {
                what: "observation".into(),
                expected: format!("a Float32Array state of {} values", space.numel()),
                got: "bytes".into(),
            }),
        };
    };
    let (bytes, prefer_rgba): (Vec<u8>, bool) = match obs {
        Observation::U8(v) => (v.to_vec(), false),
        Observation::U8Rgba(v) => (v.to_vec(), true),
        Observation::F32(v) => {
            check_finite("frame", v)?;
            if let Some(i) = v.iter().position(|x| !(0.0..=1.0).contains(x)) {
                return Err(Error::Shape {
                    what: format!("frame value at index {i}"),
                    expected: "a value in [0, 1]".into(),
                    got: v[i].to_string(),
                });
            }
            let bytes = v.iter().map(|&x| (x * 255.0).round() as u8).collect();
            (bytes, false)
        }
    };
    let (n, plane) = (bytes.len(), height * width);
    let fits = |c: usize| n > 0 && n.is_multiple_of(plane * c);
    let c = match (fits(channels), channels == 3 && fits(4)) {
        (true, true) if prefer_rgba => 4,
        (true, _) => channels,
        (false, true) => 4,
        (false, false) => {
            return Err(Error::Shape {
                what: "frames".into(),
                expected: format!(
                    "one or more {height}×{width}×{channels} frames (or ×4 RGBA) back to back"
                ),
                got: format!("{n} values"),
            });
        }
    };
    let mut out = Vec::with_capacity(n / c * channels);
    for frame in bytes.chunks_exact(plane * c) {
        let rgb: Vec<u8> = match c == channels {
            true => frame.to_vec(),
            false => frame
                .chunks_exact(c)
                .flat_map(|px| px[..channels].to_vec())
                .collect(),
        };
        out.extend(frame_to_chw(&rgb, channels, height, width)?);
    }
    Ok(out)
}

/// Predicted frames (flat `C×H×W` each, back to back) as `H×W×4` RGBA bytes each.
pub fn frames_rgba(space: ObsSpace, frames: &[f32]) -> Result<Vec<u8>> {
    let ObsSpace::Pixels {
        channels,
        height,
        width,
    } = space
    else {
        return Err(Error::Config("a state model has no frames".into()));
    };
    let n = channels * height * width;
    let mut out = Vec::with_capacity(frames.len() / n * height * width * 4);
    for f in frames.chunks(n) {
        out.extend(chw_to_rgba(f, channels, height, width)?);
    }
    Ok(out)
}
