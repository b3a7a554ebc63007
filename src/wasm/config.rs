//! JS config -> StudyConfig. The study's own JSON reader names the field at
//! fault (unknown keys included); this only turns the JS value into JSON.

use serde_json::Value;
use wasm_bindgen::JsValue;

use crate::error::Error;
use crate::study::StudyConfig;

pub fn config_from_js(v: JsValue) -> Result<StudyConfig, Error> {
    if v.is_undefined() || v.is_null() || !v.is_object() || js_sys::Array::is_array(&v) {
        return Err(Error::new(
            "config",
            "expected an object with the pce options, e.g. {preset: \"marr\"}",
        ));
    }
    // JSON has no NaN or ±Infinity (they would turn into null = "use the default"): refuse them by name.
    if let Some(path) = non_finite(&v, String::new(), 0) {
        return Err(Error::new(path, "is not a finite number (NaN or ±Infinity)"));
    }
    let value: Value = serde_wasm_bindgen::from_value(v).map_err(|e| Error::new("config", e.to_string()))?;
    StudyConfig::from_json(value)
}

/// The key path of the first NaN/±Infinity number in a JS value (depth-limited).
fn non_finite(v: &JsValue, path: String, depth: usize) -> Option<String> {
    if let Some(x) = v.as_f64() {
        return (!x.is_finite()).then(|| if path.is_empty() { "config".into() } else { path });
    }
    if depth > 4 || !v.is_object() {
        return None;
    }
    if js_sys::Array::is_array(v) {
        let a = js_sys::Array::from(v);
        return (0..a.length()).find_map(|i| non_finite(&a.get(i), format!("{path}[{i}]"), depth + 1));
    }
    let entries = js_sys::Object::entries(&js_sys::Object::from(v.clone()));
    (0..entries.length()).find_map(|i| {
        let kv = js_sys::Array::from(&entries.get(i));
        let key = kv.get(0).as_string().unwrap_or_default();
        let p = if path.is_empty() {
            key
        } else {
            format!("{path}.{key}")
        };
        non_finite(&kv.get(1), p, depth + 1)
    })
}
