//! The one error type of the crate: every refusal names the field at fault.
//!
//! Users type parameter ids and option names; an error that names them is
//! one they can act on. The CLI prints it on one line, the wasm boundary
//! turns it into a JS `Error` with the same text.

use std::fmt;

/// A refused input or a failed run, naming the field (parameter id or
/// option name) and saying what was wrong and what is allowed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Error {
    pub field: String,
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
