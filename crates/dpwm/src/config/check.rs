//! The checks and serde predicates every config uses.

use super::env::ObsSpace;
use crate::error::{Error, Result};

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

pub(super) fn is_false(b: &bool) -> bool {
    !*b
}
