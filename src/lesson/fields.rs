//! A block's JSON object read field by field, so that every refusal names
//! the block's line, its id and the field (serde's messages name none).

use super::error::{LessonError, LessonResult};
use serde_json::{Map, Value};

/// The fields of one block (or of one part of a `compare` claim) not yet read.
pub struct Fields {
    line: usize,
    context: String,
    map: Map<String, Value>,
}

impl Fields {
    /// `context` names the block in messages, e.g. `claim 'peak-30'`.
    pub fn new(value: Value, line: usize, context: &str) -> LessonResult<Fields> {
        match value {
            Value::Object(map) => Ok(Fields {
                line,
                context: context.to_string(),
                map,
            }),
            other => Err(LessonError::new(
                line,
                format!("{context}: expected one JSON object, got {other}"),
            )),
        }
    }

    /// How messages name the block, e.g. `claim 'peak-30'`.
    pub fn context(&self) -> &str {
        &self.context
    }

    pub fn line(&self) -> usize {
        self.line
    }

    /// A refusal of `field`, naming the block.
    pub fn error(&self, field: &str, message: impl std::fmt::Display) -> LessonError {
        LessonError::new(self.line, format!("{}: {field}: {message}", self.context))
    }

    pub fn has(&self, key: &str) -> bool {
        self.map.get(key).is_some_and(|v| !v.is_null())
    }

    /// Removes and returns `key` unless absent or null.
    pub fn take(&mut self, key: &str) -> Option<Value> {
        self.map.remove(key).filter(|v| !v.is_null())
    }

    pub fn string(&mut self, key: &str) -> LessonResult<Option<String>> {
        match self.take(key) {
            None => Ok(None),
            Some(Value::String(s)) => Ok(Some(s)),
            Some(v) => Err(self.error(key, format!("expected a string, got {v}"))),
        }
    }

    pub fn required_string(&mut self, key: &str) -> LessonResult<String> {
        self.string(key)?.ok_or_else(|| self.error(key, "missing"))
    }

    pub fn f64(&mut self, key: &str) -> LessonResult<Option<f64>> {
        match self.take(key) {
            None => Ok(None),
            Some(v) => number(&v)
                .map(Some)
                .ok_or_else(|| self.error(key, format!("expected a finite number, got {v}"))),
        }
    }

    /// `[lo, hi]` with lo < hi.
    pub fn interval(&mut self, key: &str) -> LessonResult<Option<(f64, f64)>> {
        let Some(v) = self.take(key) else {
            return Ok(None);
        };
        match v
            .as_array()
            .map(|a| a.iter().map(number).collect::<Vec<_>>())
            .as_deref()
        {
            Some([Some(lo), Some(hi)]) if lo < hi => Ok(Some((*lo, *hi))),
            _ => Err(self.error(key, format!("expected [lo, hi] with lo < hi, got {v}"))),
        }
    }

    /// Refuses whatever was not read.
    pub fn finish(self) -> LessonResult<()> {
        match self.map.keys().next() {
            None => Ok(()),
            Some(k) => Err(self.error(k, "unknown field")),
        }
    }
}

fn number(v: &Value) -> Option<f64> {
    v.as_f64().filter(|x| x.is_finite())
}
