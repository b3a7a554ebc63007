//! A refusal inside a lesson file: the 1-based line and what is wrong.
//!
//! The CLI prints it as `FILE:LINE: message`, the wasm boundary throws it as
//! `line LINE: message`; both name the line a teacher has to fix.

use crate::error::Error;
use std::fmt;

/// What is wrong with a lesson, and on which line of its file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LessonError {
    pub line: usize,
    pub message: String,
}

impl LessonError {
    pub fn new(line: usize, message: impl Into<String>) -> Self {
        LessonError {
            line,
            message: message.into(),
        }
    }

    /// A crate error (a refused setting, a failed run) met on `line`.
    pub fn at(line: usize, context: &str, e: Error) -> Self {
        LessonError::new(line, format!("{context}: {e}"))
    }
}

impl fmt::Display for LessonError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}: {}", self.line, self.message)
    }
}

impl std::error::Error for LessonError {}

impl From<LessonError> for Error {
    fn from(e: LessonError) -> Error {
        Error::new(format!("line {}", e.line), e.message)
    }
}

pub type LessonResult<T> = std::result::Result<T, LessonError>;
