//! Observations as users hold them (a state vector; a frame as `H×W×3` RGB or `H×W×4` RGBA
//! bytes, or floats in `[0, 1]`) to and from the model's layout, for every target.

use crate::config::ObsSpace;
use crate::error::{Error, Result, check_finite};
use crate::input::{chw_to_rgba, frame_to_chw};

/// One observation as given by a caller.
#[derive(Clone, Copy, Debug)]
pub enum Observation<'a> {
    /// A state, or a frame `H×W×C` with values in `[0, 1]`.
    F32(&'a [f32]),
    /// A frame `H×W×C` with values `0..=255` (`C` = 3, or 4 with alpha, as in `ImageData`).
    U8(&'a [u8]),
}

/// `obs` in a model's flat layout for `space` (states as they are, frames `C×H×W` in `[0, 1]`).
pub fn to_layout(space: ObsSpace, obs: Observation) -> Result<Vec<f32>> {
    match (space, obs) {
        (ObsSpace::State { .. }, Observation::F32(v)) => Ok(v.to_vec()),
        (ObsSpace::State { dim }, Observation::U8(_)) => Err(Error::Shape {
            what: "observation".into(),
            expected: format!("a Float32Array state of {dim} values"),
            got: "bytes".into(),
        }),
        (
            ObsSpace::Pixels {
                channels,
                height,
                width,
            },
            obs,
        ) => {
            let plane = height * width;
            let (n, bytes): (usize, Vec<u8>) = match obs {
                Observation::U8(v) => (v.len(), v.to_vec()),
                Observation::F32(v) => {
                    check_finite("frame", v)?;
                    if let Some(i) = v.iter().position(|x| !(0.0..=1.0).contains(x)) {
                        return Err(Error::Shape {
                            what: format!("frame value at index {i}"),
                            expected: "a value in [0, 1]".into(),
                            got: v[i].to_string(),
                        });
                    }
                    (
                        v.len(),
                        v.iter().map(|&x| (x * 255.0).round() as u8).collect(),
                    )
                }
            };
            let c = match n {
                _ if n == plane * channels => channels,
                _ if n == plane * 4 && channels == 3 => 4,
                _ => {
                    return Err(Error::Shape {
                        what: "frame".into(),
                        expected: format!("{height}×{width}×{channels} values (or ×4 RGBA)"),
                        got: n.to_string(),
                    });
                }
            };
            let rgb: Vec<u8> = if c == channels {
                bytes
            } else {
                bytes
                    .chunks_exact(c)
                    .flat_map(|px| px[..channels].to_vec())
                    .collect()
            };
            frame_to_chw(&rgb, channels, height, width)
        }
    }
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
