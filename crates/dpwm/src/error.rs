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
    /// A configuration value is invalid.
    #[error("invalid config: {0}")]
    Config(String),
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
