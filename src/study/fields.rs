//! Reading a JSON object field by field, so that every type error names
//! the field (serde's own messages do not, and serde-wasm-bindgen's lose
//! the path). Used for configs that arrive from JavaScript.

use crate::error::{Error, Result};
use serde_json::{Map, Value};

/// A JSON object whose fields are taken one by one; what is left over at
/// the end is an unknown field.
pub struct Fields {
    prefix: String,
    map: Map<String, Value>,
}

impl Fields {
    pub fn new(value: Value, prefix: &str) -> Result<Self> {
        match value {
            Value::Object(map) => Ok(Fields {
                prefix: prefix.to_string(),
                map,
            }),
            Value::Null => Ok(Fields {
                prefix: prefix.to_string(),
                map: Map::new(),
            }),
            other => {
                let field = if prefix.is_empty() {
                    "config"
                } else {
                    prefix.trim_end_matches('.')
                };
                Err(Error::new(field, format!("expected an object, got {other}")))
            }
        }
    }

    pub fn name(&self, key: &str) -> String {
        format!("{}{key}", self.prefix)
    }

    /// Removes and returns `key` unless absent or null.
    pub fn take(&mut self, key: &str) -> Option<Value> {
        self.map.remove(key).filter(|v| !v.is_null())
    }

    pub fn f64(&mut self, key: &str) -> Result<Option<f64>> {
        match self.take(key) {
            None => Ok(None),
            Some(v) => v
                .as_f64()
                .filter(|x| x.is_finite())
                .map(Some)
                .ok_or_else(|| self.wrong(key, "a finite number", &v)),
        }
    }

    pub fn usize(&mut self, key: &str) -> Result<Option<usize>> {
        match self.take(key) {
            None => Ok(None),
            Some(v) => as_count(&v)
                .map(Some)
                .ok_or_else(|| self.wrong(key, "a whole number ≥ 0", &v)),
        }
    }

    pub fn u64(&mut self, key: &str) -> Result<Option<u64>> {
        self.usize(key).map(|o| o.map(|n| n as u64))
    }

    pub fn string(&mut self, key: &str) -> Result<Option<String>> {
        match self.take(key) {
            None => Ok(None),
            Some(Value::String(s)) => Ok(Some(s)),
            Some(v) => Err(self.wrong(key, "a string", &v)),
        }
    }

    pub fn wrong(&self, key: &str, expected: &str, got: &Value) -> Error {
        Error::new(self.name(key), format!("expected {expected}, got {got}"))
    }

    /// Refuses whatever was not taken.
    pub fn finish(self) -> Result<()> {
        match self.map.keys().next() {
            None => Ok(()),
            Some(k) => Err(Error::new(format!("{}{k}", self.prefix), "unknown field")),
        }
    }
}

/// A JSON number that is a whole count (JS sends 4 as 4.0 sometimes).
fn as_count(v: &Value) -> Option<usize> {
    if let Some(n) = v.as_u64() {
        return usize::try_from(n).ok();
    }
    v.as_f64()
        .filter(|x| *x >= 0.0 && x.fract() == 0.0 && *x < 9.0e15)
        .map(|x| x as usize)
}
