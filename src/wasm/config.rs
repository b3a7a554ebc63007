//! JS config -> StudyConfig. The study's own JSON reader names the field at
//! fault (unknown keys included); this only turns the JS value into JSON.

use serde_json::Value;
use wasm_bindgen::JsValue;

use crate::error::Error;
use crate::study::StudyConfig;

pub fn config_from_js(v: JsValue) -> Result<StudyConfig, Error> {
    if v.is_undefined() || v.is_null() || !v.is_object() || js_sys::Array::is_array(&v) {
        return Err(Error::new("config", "expected an object with the pce options, e.g. {preset: \"marr\"}"));
    }
    // NaN and ±Infinity (an empty number box) become null, which the study refuses by name.
    let value: Value = serde_wasm_bindgen::from_value(v).map_err(|e| Error::new("config", e.to_string()))?;
    StudyConfig::from_json(value)
}
