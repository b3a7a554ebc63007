//! The adaptive study in wasm decides what the native CLI decides: the same
//! runs, the same source per time, and the same numbers to the linear
//! algebra's rounding (fixture `pce_marr_adaptive`, written by
//! `make web-fixtures`: `pce --preset marr --adaptive --set t_end=1`).
//!
//! Every run, point and stated error follows from bit-identical model runs
//! (see tests/wasm/engine.rs); the fits go through nalgebra's products,
//! which natively use FMA kernels picked at run time and in wasm do not, so
//! the statistics get the same relative tolerance as the marr preset there,
//! and the stated errors a few sample counts (see below).

use serde_json::Value;
use wheelrail::study::{adaptive_study, Silent, StudyConfig};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

#[cfg(target_arch = "wasm32")]
fn fixture() -> Option<String> {
    Some(
        include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/target/web-fixtures/pce_marr_adaptive.json"
        ))
        .to_string(),
    )
}

#[cfg(not(target_arch = "wasm32"))]
fn fixture() -> Option<String> {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/target/web-fixtures/pce_marr_adaptive.json"
    ))
    .ok()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().unwrap_or(f64::NAN))
        .collect()
}

fn max_rel(got: &[f64], want: &[f64]) -> f64 {
    assert_eq!(got.len(), want.len());
    let scale = want.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300);
    got.iter()
        .zip(want)
        .map(|(a, b)| (a - b).abs() / scale)
        .fold(0.0, f64::max)
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn adaptive_marr_matches_native() {
    let config = serde_json::json!({"preset": "marr", "adaptive": true, "set": {"t_end": 1.0}});
    let r = adaptive_study(&StudyConfig::from_json(config).unwrap(), &Silent).expect("study");
    let Some(text) = fixture() else {
        eprintln!("no target/web-fixtures/pce_marr_adaptive.json (make web-fixtures): checked the run only");
        return;
    };
    let fx: Value = serde_json::from_str(&text).expect("fixture is JSON");
    assert_eq!(r.runs as u64, fx["runs"].as_u64().unwrap());
    let methods: Vec<&str> = fx["pdf_method"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m.as_str().unwrap())
        .collect();
    assert_eq!(r.pdf_method, methods);
    assert_eq!(r.t, floats(&fx["t"]));
    assert_eq!(r.deterministic, floats(&fx["deterministic"]));
    let mut over = Vec::new();
    for (what, got, want) in [
        ("mean", &r.mean, floats(&fx["mean"])),
        ("std", &r.std, floats(&fx["std"])),
        ("p05", &r.quantiles.p05, floats(&fx["quantiles"]["p05"])),
        ("p50", &r.quantiles.p50, floats(&fx["quantiles"]["p50"])),
        ("p95", &r.quantiles.p95, floats(&fx["quantiles"]["p95"])),
        ("pdf.edges", &r.pdf.edges, floats(&fx["pdf"]["edges"])),
    ] {
        let d = max_rel(got, &want);
        if d > 1e-10 {
            over.push((what, d));
        }
    }
    // A stated error counts surrogate samples in a band of width ε: a
    // sample on a bucket's edge may fall either side with the fits'
    // rounding, one count in N (marr's grid: 10 000, 1e-4; it was 2.1e-5
    // at most with 50 000 random samples). Allowed: three counts.
    let want = floats(&fx["pdf_error"]);
    let d = r
        .pdf_error
        .iter()
        .zip(&want)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    if d > 3e-4 {
        over.push(("pdf_error", d));
    }
    assert!(over.is_empty(), "beyond the linear algebra's rounding: {over:?}");
}
