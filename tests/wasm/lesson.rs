//! `lessonCheckClaim` in wasm measures what `wheelrail lesson check`
//! measures natively: a claim on the nominal run bit for bit (the default
//! run's samples of fixture `simulate`), and an `error` claim's adaptive
//! study with the same runs and, to the fits' rounding, the same stated
//! error as fixture `pce_marr_adaptive` (`make web-fixtures` writes both
//! with the native CLI; tests/wasm/engine.rs and tests/wasm/adaptive.rs say
//! why the model is bit-identical and the fits are not quite). On wasm the
//! export itself is called; natively the library function it wraps.

use serde_json::{json, Value};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

#[cfg(target_arch = "wasm32")]
fn fixture(name: &str) -> Option<String> {
    let text = match name {
        "simulate" => include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/target/web-fixtures/simulate.json"
        )),
        _ => include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/target/web-fixtures/pce_marr_adaptive.json"
        )),
    };
    Some(text.to_string())
}

#[cfg(not(target_arch = "wasm32"))]
fn fixture(name: &str) -> Option<String> {
    std::fs::read_to_string(format!(
        "{}/target/web-fixtures/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .ok()
}

/// The claim checked as the page's worker checks it: `{ id, …, value, holds }`.
#[cfg(target_arch = "wasm32")]
fn check(claim: &Value) -> Value {
    let js = wheelrail::wasm::lesson::lesson_check_claim(&claim.to_string()).expect("the claim is measured");
    let text = js_sys::JSON::stringify(&js).expect("JSON").as_string().unwrap();
    serde_json::from_str(&text).unwrap()
}

#[cfg(not(target_arch = "wasm32"))]
thread_local! {
    /// Kept between claims, as the export keeps its own.
    static CHECKER: std::cell::RefCell<wheelrail::lesson::Checker> = Default::default();
}

#[cfg(not(target_arch = "wasm32"))]
fn check(claim: &Value) -> Value {
    let checked =
        CHECKER.with(|c| wheelrail::lesson::check_claim_json(&claim.to_string(), &mut c.borrow_mut()));
    serde_json::to_value(checked.unwrap()).unwrap()
}

/// The fixture's number at `path` exactly as printed (serde_json's
/// float_roundtrip parser is correctly rounded).
fn fixture_number(fx: &Value, path: &[&str], k: usize) -> f64 {
    let mut v = fx;
    for p in path {
        v = &v[*p];
    }
    v[k].as_f64().expect("a number")
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn a_value_claim_is_the_native_runs_sample_bit_for_bit() {
    let Some(text) = fixture("simulate") else {
        eprintln!("no target/web-fixtures/simulate.json (make web-fixtures): nothing to compare");
        return;
    };
    let fx: Value = serde_json::from_str(&text).unwrap();
    let k = 1234;
    let t = fixture_number(&fx, &["t"], k);
    let claim = json!({ "id": "mu", "text": "μ at a time", "kind": "value", "series": "mu_total", "at": t,
                        "between": [0, 1], "unit": "" });
    let r = check(&claim);
    let native = fixture_number(&fx, &["series", "mu_total"], k);
    assert_eq!(r["value"].as_f64().unwrap().to_bits(), native.to_bits(), "{r}");
    assert_eq!(r["holds"], json!((0.0..=1.0).contains(&native)));
    assert_eq!(
        (r["id"].as_str(), r["kind"].as_str(), r["expected"].as_str()),
        (Some("mu"), Some("value"), Some("in [0, 1]"))
    );
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn an_error_claim_runs_the_native_adaptive_study() {
    let Some(text) = fixture("pce_marr_adaptive") else {
        eprintln!("no target/web-fixtures/pce_marr_adaptive.json (make web-fixtures): nothing to compare");
        return;
    };
    let fx: Value = serde_json::from_str(&text).unwrap();
    let setting = json!({ "preset": "marr", "set": { "t_end": 1 } });
    let runs = check(
        &json!({ "id": "r", "text": "", "kind": "error", "measure": "runs", "setting": setting, "at_least": 0 }),
    );
    assert_eq!(runs["value"].as_f64(), fx["runs"].as_f64());
    let stated = check(
        &json!({ "id": "s", "text": "", "kind": "error", "measure": "stated_max", "setting": setting, "at_least": 0 }),
    );
    let native = fx["pdf_error"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(Value::as_f64)
        .fold(f64::NEG_INFINITY, f64::max);
    // Three surrogate-sample counts, as tests/wasm/adaptive.rs allows.
    assert!(
        (stated["value"].as_f64().unwrap() - native).abs() <= 3e-4,
        "{stated} vs {native}"
    );
}
