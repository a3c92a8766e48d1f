//! One error type for everything that can fail on user input.

/// What went wrong, in words that name the offending value.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum Error {
    /// An input has the wrong number of elements or the wrong dimensions.
    #[error("{what}: expected {expected}, got {got}")]
    Shape {
        what: String,
        expected: String,
        got: String,
    },
    /// An input holds NaN or ±Inf.
    #[error("{what}: value {value} at index {index} is not finite")]
    NotFinite {
        what: String,
        index: usize,
        value: f32,
    },
    /// A finite input whose magnitude is beyond what the model computes with in f32.
    #[error("{what}: value {value:e} at index {index} is outside -{max:e}..={max:e}")]
    TooLarge {
        what: String,
        index: usize,
        value: f32,
        max: f32,
    },
    /// A call asks for more work than one call may do.
    #[error("{what}: {got} is more than the {max} one call may ask for; split the call")]
    TooMuchWork {
        what: String,
        got: usize,
        max: usize,
    },
    /// The model computed a non-finite value from finite inputs.
    #[error(
        "the prediction is not finite (value {value} at index {index}): the inputs lie too far outside what this model computes with"
    )]
    Diverged { index: usize, value: f32 },
    /// A discrete action index is outside `0..n`.
    #[error(
        "action sequence {sequence}, step {step}: {value} is not a discrete action of this model (0..{n})"
    )]
    ActionOutOfRange {
        sequence: usize,
        step: usize,
        value: f32,
        n: usize,
    },
    /// The kind of action (continuous or discrete) does not match the model.
    #[error("action space mismatch: the model expects {expected}, got {got}")]
    ActionSpace { expected: String, got: String },
    /// An action sequence has length zero or above the supported limit.
    #[error("horizon {k} is outside the supported range 1..={max}")]
    Horizon { k: usize, max: usize },
    /// Encoded observations from another model (other weights) than the one asked.
    #[error(
        "these observations were encoded by another model ({encoded_by}), not this one ({this})"
    )]
    OtherModel { encoded_by: String, this: String },
    /// A configuration value is invalid.
    #[error("invalid config: {0}")]
    Config(String),
    /// Exact numerics asked of a model on another device than burn-flex.
    #[error("exact numerics run on the CPU device (burn-flex) only; this model is on {device}")]
    ExactDevice { device: String },
    /// A weights file could not be read or does not match its own metadata.
    #[error("weights file: {0}")]
    Weights(String),
}

pub type Result<T> = core::result::Result<T, Error>;

/// Checks that every value is finite, naming the first one that is not.
pub(crate) fn check_finite(what: &str, values: &[f32]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(Error::NotFinite {
            what: what.to_string(),
            index,
            value: values[index],
        }),
    }
}

/// Largest magnitude of a state value or a continuous action a model accepts.
pub const MAX_MAGNITUDE: f32 = 1e6;

/// Checks that every value is finite and within `±MAX_MAGNITUDE`, naming the first that is not.
pub(crate) fn check_values(what: &str, values: &[f32]) -> Result<()> {
    check_finite(what, values)?;
    match values.iter().position(|v| v.abs() > MAX_MAGNITUDE) {
        None => Ok(()),
        Some(index) => Err(Error::TooLarge {
            what: what.to_string(),
            index,
            value: values[index],
            max: MAX_MAGNITUDE,
        }),
    }
}

/// Checks a length, naming the input.
pub(crate) fn check_len(what: &str, got: usize, expected: usize) -> Result<()> {
    if got == expected {
        Ok(())
    } else {
        Err(Error::Shape {
            what: what.to_string(),
            expected: format!("{expected} values"),
            got: format!("{got}"),
        })
    }
}
