//! The page's heavy settings are refused at the wasm boundary by name (the
//! estimate, a worker's budget and what to lower) before any run, instead
//! of trapping with "unreachable" once an allocation fails
//! (docs/MODEL.md §15, "Memory"). Natively the same plans are checked
//! against the same estimate.

use serde_json::{json, Value};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

/// The case: `run({preset: 'marr', set: {t_end: 60, sample_rate: 20000}})`.
fn heavy() -> Value {
    json!({"preset": "marr", "set": {"t_end": 60, "sample_rate": 20000}})
}

const HEAVY_START: &str = "sample_rate: t_end × sample_rate (1200001 times) × 16 runs × 41 outputs needs ~";
const HEAVY_END: &str = "; the limit here is 1.0 GiB (a browser worker's share): lower sample_rate or t_end";

#[cfg(not(target_arch = "wasm32"))]
#[test]
fn the_page_estimate_exceeds_a_worker_and_the_default_study_fits() {
    use wheelrail::study::{page_estimate, MemoryBudget, StudyConfig, StudyPlan};
    let plan = |v: Value| StudyPlan::new(StudyConfig::from_json(v).unwrap()).unwrap();
    let budget = MemoryBudget::wasm_worker();
    let msg = budget
        .check(&page_estimate(&plan(heavy())))
        .unwrap_err()
        .to_string();
    assert!(msg.starts_with(HEAVY_START) && msg.ends_with(HEAVY_END), "{msg}");
    for fits in [
        json!({"preset": "marr"}),
        json!({"preset": "marr+track_stiffness+sleeper_distance"}),
        json!({"preset": "marr", "set": {"t_end": 20}}),
    ] {
        budget
            .check(&page_estimate(&plan(fits.clone())))
            .unwrap_or_else(|e| panic!("{fits}: {e}"));
    }
}

/// Every case the page offers fits a worker at its defaults, the paper's
/// method and the adaptive study alike, `all` included (990 design runs).
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn every_preset_fits_a_worker_at_its_defaults() {
    use wheelrail::study::{adaptive_plan, page_estimate, MemoryBudget, StudyConfig, StudyPlan, PRESETS};
    let budget = MemoryBudget::wasm_worker();
    for name in PRESETS.iter().map(|(n, _)| *n).chain(["all"]) {
        let paper = StudyConfig::from_json(json!({"preset": name})).unwrap();
        let adaptive = StudyConfig::from_json(json!({"preset": name, "adaptive": true})).unwrap();
        for plan in [StudyPlan::new(paper).unwrap(), adaptive_plan(&adaptive).unwrap()] {
            let e = page_estimate(&plan);
            budget.check(&e).unwrap_or_else(|err| panic!("{name}: {err}"));
        }
    }
}

#[cfg(target_arch = "wasm32")]
mod js {
    use super::*;
    use wasm_bindgen::{JsCast, JsValue};
    use wheelrail::wasm::{check_config, Study};

    fn message(e: JsValue) -> String {
        String::from(
            e.dyn_into::<js_sys::Error>()
                .expect("a JS Error, not a trap")
                .message(),
        )
    }

    fn js(v: &Value) -> JsValue {
        js_sys::JSON::parse(&v.to_string()).expect("JSON")
    }

    #[wasm_bindgen_test]
    fn the_heavy_page_study_is_refused_by_name() {
        for m in [
            message(Study::new(js(&heavy())).err().expect("refused")),
            message(check_config(js(&heavy())).err().expect("refused")),
        ] {
            assert!(m.starts_with(HEAVY_START) && m.ends_with(HEAVY_END), "{m}");
        }
    }

    #[wasm_bindgen_test]
    fn the_heavy_adaptive_study_is_refused_by_name() {
        let mut cfg = heavy();
        cfg["adaptive"] = json!(true);
        let m = message(Study::new(js(&cfg)).err().expect("refused"));
        assert!(
            m.starts_with("sample_rate: t_end × sample_rate (1200001 times)"),
            "{m}"
        );
        assert!(m.ends_with(HEAVY_END), "{m}");
    }

    #[wasm_bindgen_test]
    fn a_long_study_within_the_budget_is_accepted() {
        let cfg = json!({"preset": "marr", "set": {"t_end": 20}});
        let s = Study::new(js(&cfg)).expect("within a worker's budget");
        assert_eq!(s.n_points(), 15);
    }
}
