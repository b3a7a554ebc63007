//! The lessons' exports: `lessonParse` (a lesson file's metadata and
//! blocks, or an `Error` naming the line) and `lessonCheckClaim` (one claim
//! measured by the same code as `wheelrail lesson check`, `crate::lesson`:
//! bit for bit on the nominal run and the paper's study, to the fits'
//! rounding on the adaptive one, see docs/lessons.md). The claim's studies run synchronously,
//! so the page calls it in a worker; the worker keeps the runs and studies
//! of its recent claims, so the claims of a lesson that share a setting
//! share its run, as in the CLI.

use super::{js_err, to_js, JsResult};
use crate::error::Error;
use crate::lesson::{check_claim_json, parse_lesson, Checker};
use std::cell::RefCell;
use wasm_bindgen::prelude::*;

/// More runs and studies than one lesson needs: past it the cache starts afresh.
const MAX_CACHED: usize = 32;

thread_local! {
    static CHECKER: RefCell<Checker> = RefCell::new(Checker::new());
}

/// `{ meta, blocks: [{ kind, line, json }] }` of a lesson file's text.
#[wasm_bindgen(js_name = lessonParse)]
pub fn lesson_parse(text: &str) -> JsResult<JsValue> {
    let lesson = parse_lesson(text).map_err(|e| js_err(Error::from(e)))?;
    to_js(&lesson)
}

/// `{ id, text, kind, value, expected, unit, holds }` of one claim block's JSON text.
#[wasm_bindgen(js_name = lessonCheckClaim)]
pub fn lesson_check_claim(claim_json: &str) -> JsResult<JsValue> {
    let checked = CHECKER.with(|c| {
        let mut checker = c.borrow_mut();
        if checker.cached() > MAX_CACHED {
            *checker = Checker::new();
        }
        check_claim_json(claim_json, &mut checker)
    });
    to_js(&checked.map_err(js_err)?)
}
