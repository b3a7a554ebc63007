//! The crate-wide error: every refusal names the offending field (a parameter
//! id or a config field such as `points`, `t0`, `window`) so a user knows
//! what to change.

use std::fmt;

/// A refusal of user input or of a computation that cannot go on.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Error {
    /// The parameter id or config field at fault.
    pub field: String,
    /// What is wrong with it: its value and what is allowed.
    pub message: String,
}

impl Error {
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        Error {
            field: field.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.field, self.message)
    }
}

impl std::error::Error for Error {}

pub type Result<T> = std::result::Result<T, Error>;
