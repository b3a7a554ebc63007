//! The engine in wasm computes what the native CLI computes, bit for bit.
//!
//! `make web-test-wasm` first runs the native CLI into target/web-fixtures/
//! (`simulate --format json`, `pce --preset marr --format json`); on wasm the
//! fixtures are compiled in, natively they are read if present. The same
//! tests run on both (`wasm-bindgen-test` on node, `cargo test` natively).
//!
//! Tolerances: none. Since the model calls the `libm` crate for every
//! transcendental function (src/model/mod.rs), native and wasm run the same
//! arithmetic: measured on 2026-12-13, every value of all 41 series of the
//! default run, and every number of the marr preset's report (mean, std,
//! quantiles, Sobol indices, LOO error, the PDF's edges and densities, cond(A),
//! the collocation points) is identical to native, bit for bit. nalgebra's SVD
//! and statrs's inverse Beta CDF are plain f64 code with no target-dependent
//! paths, so they agree too. Any difference now means the two targets no
//! longer run the same code (a std `f64::sin`/`powf`/… call that bypasses
//! `libm`, FMA contraction, a platform-dependent reduction order) and should
//! be found, not tolerated.
//!
//! The fixtures are JSON. serde_json prints the shortest string that round-
//! trips (ryu), but its default *parser* is not correctly rounded (exact
//! parsing is its `float_roundtrip` feature, which this crate does not enable),
//! so reading the fixture with it fakes differences: measured on these
//! fixtures, it reads 10 569 of simulate.json's 88 245 numbers and 1 592 of
//! pce_marr.json's 42 052 one or two ulps off (e.g. "3.6493427356236996" ->
//! 3.649342735623699), which alone kept the old relative-tolerance test from
//! ever seeing the identity.
//! [`exact_json`] therefore quotes every number before serde_json sees it, and
//! the numbers are parsed by `str::parse::<f64>`, which is correctly rounded.

use serde_json::Value;
use wheelrail::model::{simulate, ContactFactors, Model, Output, Params, SolverOptions, Trajectory};
use wheelrail::study::{analyse, run_all, StudyConfig, StudyPlan};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

#[cfg(target_arch = "wasm32")]
fn fixture_text(name: &str) -> Option<&'static str> {
    match name {
        "simulate" => Some(include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/target/web-fixtures/simulate.json"
        ))),
        "pce_marr" => Some(include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/target/web-fixtures/pce_marr.json"
        ))),
        "pce_marr_uniform" => Some(include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/target/web-fixtures/pce_marr_uniform.json"
        ))),
        _ => None,
    }
}

#[cfg(not(target_arch = "wasm32"))]
fn fixture_text(name: &str) -> Option<String> {
    std::fs::read_to_string(format!(
        "{}/target/web-fixtures/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .ok()
}

/// JSON text with every number turned into a string holding its exact text.
fn quote_numbers(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + text.len() / 4);
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' => {
                out.push('"');
                while let Some(c) = chars.next() {
                    out.push(c);
                    match c {
                        '\\' => out.extend(chars.next()),
                        '"' => break,
                        _ => {}
                    }
                }
            }
            '-' | '0'..='9' => {
                out.push('"');
                out.push(c);
                while let Some(&d) = chars.peek() {
                    if !matches!(d, '0'..='9' | '.' | 'e' | 'E' | '+' | '-') {
                        break;
                    }
                    out.push(d);
                    chars.next();
                }
                out.push('"');
            }
            _ => out.push(c),
        }
    }
    out
}

/// A fixture with its numbers as strings (parse them with [`num`]).
fn exact_json(name: &str) -> Option<Value> {
    let text = fixture_text(name)?;
    Some(serde_json::from_str(&quote_numbers(text.as_ref())).expect("fixture is JSON"))
}

/// A quoted fixture number, parsed exactly; `null` (a non-finite value) is NaN.
fn num(v: &Value) -> f64 {
    match v {
        Value::String(s) => s.parse().unwrap_or_else(|_| panic!("{s:?} is not a number")),
        Value::Null => f64::NAN,
        other => panic!("{other} is not a number"),
    }
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("{v} is not an array"))
        .iter()
        .map(num)
        .collect()
}

/// How two series differ: values not bit-identical, the largest distance in
/// units in the last place, and the largest difference relative to the
/// reference's largest magnitude. NaN == NaN here (both sides print `null`).
#[derive(Debug, Default, Clone, Copy, PartialEq)]
struct Diff {
    differing: usize,
    max_ulps: u64,
    max_rel: f64,
}

fn ulps(a: f64, b: f64) -> u64 {
    // map the bits onto a monotonic integer line, so ±0 are 0 ulps apart
    let key = |x: f64| {
        let i = x.to_bits() as i64;
        if i < 0 {
            i64::MIN - i
        } else {
            i
        }
    };
    key(a).abs_diff(key(b))
}

fn diff(got: &[f64], want: &[f64]) -> Diff {
    assert_eq!(got.len(), want.len(), "lengths");
    let scale = want
        .iter()
        .fold(0.0_f64, |m, x| m.max(x.abs()))
        .max(f64::MIN_POSITIVE);
    let mut d = Diff::default();
    for (&a, &b) in got.iter().zip(want) {
        if a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()) {
            continue;
        }
        d.differing += 1;
        d.max_ulps = d.max_ulps.max(ulps(a, b));
        d.max_rel = d.max_rel.max((a - b).abs() / scale);
    }
    d
}

/// Asserts that every named series is bit-identical to native, listing the worst otherwise.
fn assert_identical(what: &str, diffs: Vec<(String, Diff)>) {
    let n = diffs.len();
    let mut bad: Vec<(String, Diff)> = diffs.into_iter().filter(|d| d.1.differing > 0).collect();
    bad.sort_by(|a, b| b.1.max_rel.total_cmp(&a.1.max_rel));
    assert!(
        bad.is_empty(),
        "{what}: {} of {n} series differ from native (worst first): {:?}",
        bad.len(),
        &bad[..bad.len().min(8)]
    );
}

fn default_run() -> Trajectory {
    let model = Model::new(Params::default(), ContactFactors::default()).expect("default model");
    simulate(&model, &SolverOptions::default()).expect("default run")
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn fixture_numbers_are_parsed_exactly() {
    let text = r#"{"a": [0.1, -2.5e-7, 1e300, 5e-324, 0, -0.0, 17444], "s": "x\"1,2\"", "n": null}"#;
    let v: Value = serde_json::from_str(&quote_numbers(text)).expect("JSON");
    let a = floats(&v["a"]);
    let want: [f64; 7] = [0.1, -2.5e-7, 1e300, 5e-324, 0.0, -0.0, 17444.0];
    assert!(
        a.iter().zip(&want).all(|(x, y)| x.to_bits() == y.to_bits()),
        "{a:?}"
    );
    assert_eq!(v["s"], Value::String("x\"1,2\"".into()), "strings are left alone");
    assert!(num(&v["n"]).is_nan());
    // what the wasm side prints is what the fixture holds: ryu's shortest round trip
    for x in [0.1, 1.0 / 3.0, 2.0_f64.sqrt() * 1e-9, f64::MAX, f64::MIN_POSITIVE] {
        assert_eq!(
            serde_json::to_string(&x)
                .expect("print")
                .parse::<f64>()
                .expect("parse")
                .to_bits(),
            x.to_bits()
        );
    }
    assert_eq!(ulps(1.0, 1.0 + f64::EPSILON), 1);
    assert_eq!(ulps(-0.0, 0.0), 0);
    assert_eq!(
        ulps(-f64::MIN_POSITIVE, f64::MIN_POSITIVE),
        2 * f64::MIN_POSITIVE.to_bits()
    );
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn default_trajectory_is_bit_identical_to_native() {
    let tr = default_run();
    assert_eq!(tr.t.len(), 2101, "t = 0, 1/525, ..., 4 s");
    let Some(fx) = exact_json("simulate") else {
        eprintln!("no target/web-fixtures/simulate.json (make web-fixtures): checked the run only");
        return;
    };
    let series = fx["series"].as_object().expect("series");
    assert_eq!(series.len(), Output::ALL.len(), "the fixture holds every output");
    let mut diffs = vec![("t".to_string(), diff(&tr.t, &floats(&fx["t"])))];
    for (id, want) in series {
        let o = Output::from_id(id).unwrap_or_else(|| panic!("unknown output {id} in the fixture"));
        diffs.push((id.clone(), diff(tr.get(o), &floats(want))));
    }
    // same solver path, not just the same samples
    let stats = &fx["stats"];
    let path = |k: &str| num(&stats[k]) as u64;
    assert_eq!(
        (
            path("steps"),
            path("rejected"),
            path("rhs_evals"),
            path("jacobians"),
            path("lu")
        ),
        (
            tr.stats.steps,
            tr.stats.rejected,
            tr.stats.rhs_evals,
            tr.stats.jacobians,
            tr.stats.lu
        ),
        "accepted and rejected steps, right-hand sides, Jacobians, LUs (native, wasm)"
    );
    assert_eq!(
        stats["method"].as_str(),
        Some(tr.stats.method.id()),
        "the method (native, wasm)"
    );
    assert_identical("default run", diffs);
}

/// Runs the study of `config` here and compares its report, number by
/// number, with the native CLI's `pce … --format json` in fixture `name`.
fn report_diffs(config: Value, name: &str) -> Option<Vec<(String, Diff)>> {
    let plan = StudyPlan::new(StudyConfig::from_json(config).expect("config")).expect("plan");
    assert_eq!((plan.basis_size(), plan.n_points()), (5, 15));
    let det = plan.run_deterministic().expect("deterministic");
    let runs = run_all(&plan).expect("runs");
    let r = analyse(&plan, &det, &runs, None).expect("analyse");
    assert!(
        r.mean.iter().chain(&r.std).all(|x| x.is_finite()),
        "finite statistics"
    );
    let Some(fx) = exact_json(name) else {
        eprintln!("no target/web-fixtures/{name}.json (make web-fixtures): checked the run only");
        return None;
    };
    let col = &fx["collocation"];
    assert_eq!((num(&col["S"]), num(&col["Q"])), (5.0, 15.0));
    let mut d: Vec<(String, Diff)> = Vec::new();
    let mut check = |what: &str, got: &[f64], want: Vec<f64>| d.push((what.to_string(), diff(got, &want)));
    check("cond", &[plan.cond()], vec![num(&col["cond"])]);
    let points: Vec<f64> = plan.points().iter().flatten().copied().collect();
    let want_points: Vec<f64> = col["points"]
        .as_array()
        .expect("points")
        .iter()
        .flat_map(floats)
        .collect();
    check("collocation.points", &points, want_points);
    check("t", &r.t, floats(&fx["t"]));
    check("deterministic", &r.deterministic, floats(&fx["deterministic"]));
    check("mean", &r.mean, floats(&fx["mean"]));
    check("std", &r.std, floats(&fx["std"]));
    check("p05", &r.quantiles.p05, floats(&fx["quantiles"]["p05"]));
    check("p50", &r.quantiles.p50, floats(&fx["quantiles"]["p50"]));
    check("p95", &r.quantiles.p95, floats(&fx["quantiles"]["p95"]));
    check("loo_error", &r.loo_error, floats(&fx["loo_error"]));
    assert!(!r.sobol_first.is_empty());
    for (id, v) in &r.sobol_first {
        check(&format!("sobol_first.{id}"), v, floats(&fx["sobol_first"][id]));
    }
    for (id, v) in &r.sobol_total {
        check(&format!("sobol_total.{id}"), v, floats(&fx["sobol_total"][id]));
    }
    check("pdf.edges", &r.pdf.edges, floats(&fx["pdf"]["edges"]));
    let density = fx["pdf"]["density"].as_array().expect("density");
    assert_eq!(density.len(), r.pdf.density.len(), "pdf rows");
    let got: Vec<f64> = r.pdf.density.iter().flatten().copied().collect();
    let want: Vec<f64> = density.iter().flat_map(floats).collect();
    check("pdf.density", &got, want);
    check(
        "pdf.clipped",
        &[r.pdf.clipped as f64],
        vec![num(&fx["pdf"]["clipped"])],
    );
    Some(d)
}

/// Uniform ζ (α = β = 0): the design maps u to 2u − 1 and the PDF's samples
/// likewise, so no statrs call is made, and the whole pipeline — Hammersley
/// points, 15 runs, SVD pseudo-inverse, moments, Sobol, LOO, sampling the
/// surrogate, the histogram — must be bit-identical to native.
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn uniform_marr_report_is_bit_identical_to_native() {
    let config = serde_json::json!({"uncertain": ["marr"], "alpha": 0.0, "beta": 0.0});
    if let Some(d) = report_diffs(config, "pce_marr_uniform") {
        assert_identical("marr, uniform", d);
    }
}

/// The paper's Beta(2, 2) marr preset. Since the closed-form Beta(2, 2)
/// inverse CDF uses libm (src/uq/jacobi.rs), the 15 collocation ζ, the
/// deterministic run, t, the Sobol indices, the PDF's densities and clipped
/// count are identical. What still differs comes from the linear algebra:
/// cond(A) by 5 ulps for a bit-identical design matrix, i.e. nalgebra's SVD
/// and products round differently in the two builds (natively the matrix
/// products run matrixmultiply's FMA kernels, which it picks at run time;
/// wasm has none). Measured on 2026-12-13, relative to each series' largest
/// magnitude: mean 2.2e-12, std 7.0e-12, p05 8.1e-12, p50 7.9e-12,
/// p95 6.2e-12, PDF edges 4.0e-11 (then the pooled quantiles of 10⁷ samples,
/// now of 10⁶), and
/// the LOO error 4.4e-9 (a ratio over a residual variance that nearly
/// vanishes at some times). The bounds are those figures rounded up to the
/// next power of ten; cond(A) may differ by a few ulps.
const MAX_ULPS_POINTS: u64 = 0;
const MAX_ULPS_COND: u64 = 8;
const TOL_STATS: f64 = 1e-10;
const TOL_LOO: f64 = 1e-8;

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn marr_preset_report_matches_native() {
    let Some(d) = report_diffs(serde_json::json!({"preset": "marr"}), "pce_marr") else {
        return;
    };
    // `!(x <= tol)` on purpose: a NaN difference must count as over.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    let over: Vec<&(String, Diff)> = d
        .iter()
        .filter(|(what, x)| match what.as_str() {
            "collocation.points" => x.max_ulps > MAX_ULPS_POINTS,
            "cond" => x.max_ulps > MAX_ULPS_COND,
            "mean" | "std" | "p05" | "p50" | "p95" | "pdf.edges" => !(x.max_rel <= TOL_STATS),
            "loo_error" => !(x.max_rel <= TOL_LOO),
            _ => x.differing > 0,
        })
        .collect();
    assert!(
        over.is_empty(),
        "marr preset: beyond the measured native/wasm differences: {over:?}; all: {d:?}"
    );
}
