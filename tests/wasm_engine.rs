//! The engine in wasm computes what the native CLI computes.
//!
//! `make web-test-wasm` first runs the native CLI into target/web-fixtures/
//! (`simulate --format json`, `pce --preset marr --format json`); on wasm the
//! fixtures are compiled in, natively they are read if present. The same
//! tests run on both (`wasm-bindgen-test` on node, `cargo test` natively).
//!
//! Tolerance, relative to each series' largest magnitude: measured 1.5e-9 at
//! most (dz_r, mu_stick), with the same 17444 accepted steps. The cause: native
//! code calls glibc's sin/cos/exp/powf/acos/cbrt/hypot, wasm calls Rust's libm
//! port, and last-bit differences grow a little along 4 s of integration. Once
//! the model calls the `libm` crate on both targets the runs are bit-identical
//! and TOL can be 0; until then 1e-8 (still far below any physical meaning).

use serde_json::Value;
use wheelrail::model::{simulate, ContactFactors, Model, Output, Params, SolverOptions, Trajectory};
use wheelrail::study::{analyse, run_all, StudyConfig, StudyPlan};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

const TOL: f64 = 1e-8;
/// PCE statistics of the marr preset: each of the 15 runs carries the
/// difference above, and a few runs that lose contact amplify it (measured:
/// mean 7.4e-6 relative); a sample on a bin edge can change bins.
const TOL_STATS: f64 = 1e-4;
const TOL_DENSITY: f64 = 2e-3;
/// The LOO error is a ratio over a variance that nearly vanishes at some times
/// (measured: 8.8e-3 relative to its largest value).
const TOL_LOO: f64 = 2e-2;

#[cfg(target_arch = "wasm32")]
fn fixture(name: &str) -> Option<Value> {
    let text = match name {
        "simulate" => include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/target/web-fixtures/simulate.json")),
        "pce_marr" => include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/target/web-fixtures/pce_marr.json")),
        _ => return None,
    };
    Some(serde_json::from_str(text).expect("fixture is JSON"))
}

#[cfg(not(target_arch = "wasm32"))]
fn fixture(name: &str) -> Option<Value> {
    let path = format!("{}/target/web-fixtures/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).ok()?;
    Some(serde_json::from_str(&text).expect("fixture is JSON"))
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(|x| x.as_f64().unwrap_or(f64::NAN)).collect()
}

/// Largest difference relative to the reference's largest magnitude (0 for identical).
fn rel_diff(got: &[f64], want: &[f64]) -> f64 {
    assert_eq!(got.len(), want.len(), "lengths");
    let scale = want.iter().fold(0.0_f64, |m, x| m.max(x.abs())).max(f64::MIN_POSITIVE);
    got.iter().zip(want).map(|(a, b)| if a == b { 0.0 } else { (a - b).abs() / scale }).fold(0.0, f64::max)
}

fn assert_close(what: &str, got: &[f64], want: &[f64]) {
    let d = rel_diff(got, want);
    assert!(d <= TOL, "{what}: differs from native by {d:e} (relative), more than {TOL:e}");
}

fn default_run() -> Trajectory {
    let model = Model::new(Params::default(), ContactFactors::default()).expect("default model");
    simulate(&model, &SolverOptions::default()).expect("default run")
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn default_trajectory_matches_native() {
    let tr = default_run();
    assert_eq!(tr.t.len(), 2101, "t = 0, 1/525, ..., 4 s");
    let Some(fx) = fixture("simulate") else {
        eprintln!("no target/web-fixtures/simulate.json (make web-fixtures): checked the run only");
        return;
    };
    assert_close("t", &tr.t, &floats(&fx["t"]));
    let series = fx["series"].as_object().expect("series");
    assert!(!series.is_empty());
    let mut diffs: Vec<(f64, &str)> = series
        .iter()
        .map(|(id, want)| {
            let o = Output::from_id(id).unwrap_or_else(|| panic!("unknown output {id} in the fixture"));
            (rel_diff(tr.get(o), &floats(want)), id.as_str())
        })
        .collect();
    diffs.sort_by(|a, b| b.0.total_cmp(&a.0));
    let steps = (fx["stats"]["steps"].as_u64(), tr.stats.steps as u64);
    let identical = diffs.iter().filter(|d| d.0 == 0.0).count();
    assert!(
        diffs[0].0 <= TOL,
        "{identical} of {} series bit-identical; the largest relative differences from native: {:?}; accepted steps native/wasm {:?}",
        diffs.len(),
        &diffs[..diffs.len().min(6)],
        steps
    );
    // same solver path, not just the same samples
    assert_eq!(steps.0, Some(steps.1), "accepted steps");
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn marr_preset_statistics_match_native() {
    let config = StudyConfig::from_json(serde_json::json!({"preset": "marr"})).expect("config");
    let plan = StudyPlan::new(config).expect("plan");
    assert_eq!((plan.basis_size(), plan.n_points()), (5, 15));
    let det = plan.run_deterministic().expect("deterministic");
    let runs = run_all(&plan).expect("runs");
    let r = analyse(&plan, &det, &runs, None).expect("analyse");
    assert!(r.mean.iter().chain(&r.std).all(|x| x.is_finite()), "finite statistics");
    let Some(fx) = fixture("pce_marr") else {
        eprintln!("no target/web-fixtures/pce_marr.json (make web-fixtures): checked the run only");
        return;
    };
    assert_eq!(fx["collocation"]["S"].as_u64(), Some(5));
    assert_eq!(fx["collocation"]["Q"].as_u64(), Some(15));
    let cond = fx["collocation"]["cond"].as_f64().expect("cond");
    assert!((plan.cond() - cond).abs() <= TOL * cond, "cond(A) {} vs native {cond}", plan.cond());
    assert_close("deterministic", &r.deterministic, &floats(&fx["deterministic"]));
    let mut worst: Vec<(String, f64)> = Vec::new();
    let mut check = |what: &str, got: &[f64], want: &[f64]| worst.push((what.to_string(), rel_diff(got, want)));
    check("mean", &r.mean, &floats(&fx["mean"]));
    check("std", &r.std, &floats(&fx["std"]));
    for q in ["p05", "p50", "p95"] {
        let got = match q {
            "p05" => &r.quantiles.p05,
            "p50" => &r.quantiles.p50,
            _ => &r.quantiles.p95,
        };
        check(q, got, &floats(&fx["quantiles"][q]));
    }
    check("loo_error", &r.loo_error, &floats(&fx["loo_error"]));
    for (id, v) in &r.sobol_first {
        check(&format!("sobol_first.{id}"), v, &floats(&fx["sobol_first"][id]));
    }
    let bad: Vec<_> = worst.iter().filter(|w| !(w.1 <= if w.0 == "loo_error" { TOL_LOO } else { TOL_STATS })).collect();
    assert!(bad.is_empty(), "statistics differ from native by more than {TOL_STATS:e} (relative): {bad:?}; all: {worst:?}");
    let density = fx["pdf"]["density"].as_array().expect("density");
    assert_eq!(density.len(), r.pdf.density.len());
    let mut dmax = 0.0_f64;
    for (got, want) in r.pdf.density.iter().zip(density) {
        let want = floats(want);
        assert_eq!(got.len(), want.len());
        dmax = got.iter().zip(&want).map(|(a, b)| (a - b).abs()).fold(dmax, f64::max);
    }
    assert!(dmax <= TOL_DENSITY, "pdf density differs from native by {dmax} (absolute probability)");
}
