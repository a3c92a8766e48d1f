//! The checks and serde predicates every config uses.

use std::fmt::Debug;

use super::env::ObsSpace;
use crate::error::{Error, Result};

/// Largest width of any layer (hidden sizes, `d_model`, latent, channels).
pub const MAX_WIDTH: usize = 4096;

/// Longest action sequence a prediction accepts: 10× the paper's `K_max`. (Attention is banded,
/// so cost grows linearly in `T`; the limit bounds the work one call can ask for.)
pub const MAX_HORIZON: usize = 1000;
/// Largest depth of any stack (layers, blocks, heads, conv blocks).
pub const MAX_DEPTH: usize = 64;

/// `value` in `lo..=hi` (NaN never is), else an error naming `name` and the range.
pub(super) fn within<T: PartialOrd + Debug>(name: &str, value: T, lo: T, hi: T) -> Result<()> {
    match lo <= value && value <= hi {
        true => Ok(()),
        false => bad(format!("{name} = {value:?} is outside {lo:?}..={hi:?}")),
    }
}

/// A layer width in `1..=MAX_WIDTH`.
pub(super) fn width(name: &str, value: usize) -> Result<()> {
    within(name, value, 1, MAX_WIDTH)
}

/// A stack depth in `lo..=MAX_DEPTH`.
pub(super) fn depth(name: &str, value: usize, lo: usize) -> Result<()> {
    within(name, value, lo, MAX_DEPTH)
}

pub(super) fn bad(message: String) -> Result<()> {
    Err(Error::Config(message))
}

pub(super) fn check_dropout(p: f64) -> Result<()> {
    match (0.0..1.0).contains(&p) {
        true => Ok(()),
        false => bad(format!("dropout {p} must be in [0, 1)")),
    }
}

pub(super) fn check_state(obs: ObsSpace, model: &str) -> Result<()> {
    match obs {
        ObsSpace::State { .. } => Ok(()),
        ObsSpace::Pixels { .. } => bad(format!("{model} takes state observations")),
    }
}

pub(super) fn unknown_preset(name: &str, known: &str) -> Error {
    Error::Config(format!("unknown preset '{name}' (known: {known})"))
}

pub(super) fn is_zero(n: &usize) -> bool {
    *n == 0
}

pub(super) fn is_zero_f32(x: &f32) -> bool {
    *x == 0.0
}

pub(super) fn is_false(b: &bool) -> bool {
    !*b
}

pub(super) fn is_one(n: &usize) -> bool {
    *n == 1
}
