//! Lessons (docs/lessons.md): Markdown files whose every claim about the
//! model is checked against it. A lesson file is parsed and checked whole
//! before anything runs ([`parse_lesson`]); a [`Checker`] then measures
//! each claim with the study layer's public functions, reusing one run or
//! study for the claims that share a setting. `lesson` sits above `study`:
//! nothing below it knows lessons exist.

mod blocks;
mod claim;
mod document;
mod error;
mod evaluate;
mod expectation;
mod fields;
mod front_matter;
mod setting;
mod study_report;

pub use claim::{Claim, ErrorMeasure, Quantity, Reduce, Relation, Span, Stat, KINDS};
pub use document::{parse_lesson, Block, BlockKind, Lesson, SECTIONS};
pub use error::{LessonError, LessonResult};
pub use evaluate::{reduce, Checked, Checker};
pub use expectation::{number, Expectation, Order};
pub use front_matter::{Meta, LEVELS};
pub use setting::{Adaptive, Setting};

use crate::error::{Error, Result};

/// Checks one claim given as its block's JSON text (what the page's worker
/// sends `lessonCheckClaim`), with `checker`'s runs and studies.
pub fn check_claim_json(text: &str, checker: &mut Checker) -> Result<Checked> {
    let value: serde_json::Value =
        serde_json::from_str(text).map_err(|e| Error::new("claim", format!("invalid JSON: {e}")))?;
    let claim = Claim::from_json(value, 1).map_err(|e| Error::new("claim", e.message))?;
    checker.check(&claim).map_err(|e| Error::new("claim", e.message))
}
