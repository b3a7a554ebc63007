//! The page's heavy settings are refused at the wasm boundary by name (the
//! estimate, a worker's budget and what to lower) before any run, instead
//! of trapping with "unreachable" once an allocation fails
//! (docs/MODEL.md §15, "Memory"); one that fits only with the study's own
//! output kept runs that way. Natively the same plans are checked against
//! the same estimate.

use serde_json::{json, Value};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

/// Too heavy for a worker with every output kept, light enough with only
/// the study's output: the marr case over a minute at 10 kHz.
fn heavy() -> Value {
    json!({"preset": "marr", "set": {"t_end": 60, "sample_rate": 10000}})
}

/// The case: `run({preset: 'marr', set: {t_end: 60, sample_rate:
/// 20000}})`, refused even with only the study's output kept (the fit's
/// matrices and the report over 1.2 million times outweigh the runs).
fn heavier() -> Value {
    json!({"preset": "marr", "set": {"t_end": 60, "sample_rate": 20000}})
}

#[cfg(not(target_arch = "wasm32"))]
const HEAVY_ALL: &str = "sample_rate: t_end × sample_rate (600001 times) × 16 runs × 41 outputs needs ~";
const HEAVIER: &str = "sample_rate: t_end × sample_rate (1200001 times) × 16 runs × 2 outputs (only the study's output and the spectrum's series kept) needs ~";
const LIMIT: &str = "; the limit here is 1.0 GiB (a browser worker's share): lower sample_rate or t_end";

#[cfg(not(target_arch = "wasm32"))]
fn plan(v: Value) -> wheelrail::study::StudyPlan {
    use wheelrail::study::{StudyConfig, StudyPlan};
    StudyPlan::new(StudyConfig::from_json(v).unwrap()).unwrap()
}

/// A minute at 10 kHz exceeds a worker with every output kept, and the page
/// runs it keeping only μ_total (the study's output) and z_r (the
/// spectrum's); the studies that fit keep every output, as before.
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn the_heavy_page_study_keeps_one_output_and_the_default_study_all() {
    use wheelrail::model::Output;
    use wheelrail::study::{page_estimate, page_plan, MemoryBudget};
    let budget = MemoryBudget::wasm_worker();
    let msg = budget
        .check(&page_estimate(&plan(heavy())))
        .unwrap_err()
        .to_string();
    assert!(msg.starts_with(HEAVY_ALL) && msg.ends_with(LIMIT), "{msg}");
    let narrow = page_plan(plan(heavy()), &budget).expect("fits with one output");
    assert_eq!(narrow.recorded(), [Output::ZR, Output::MuTotal]);
    assert_eq!(
        narrow.deterministic_recorded(),
        [Output::ZR, Output::FN, Output::MuTotal]
    );
    let e = page_estimate(&narrow);
    assert!(
        e.what
            .contains("(only the study's output and the spectrum's series kept)"),
        "{}",
        e.what
    );
    assert!(e.bytes < 0.8 * (1u64 << 30) as f64, "{e:?}");
    for fits in [
        json!({"preset": "marr"}),
        json!({"preset": "marr+track_stiffness+sleeper_distance"}),
        json!({"preset": "marr", "set": {"t_end": 20}}),
    ] {
        let p = page_plan(plan(fits.clone()), &budget).unwrap_or_else(|e| panic!("{fits}: {e}"));
        assert_eq!(p.recorded(), Output::ALL, "{fits}");
    }
}

/// Heavier still, the study is refused by name, with the estimate of the
/// one-output form: the smallest the page can do.
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn a_study_too_heavy_even_with_one_output_is_refused_by_name() {
    use wheelrail::study::{page_plan, MemoryBudget};
    let msg = page_plan(plan(heavier()), &MemoryBudget::wasm_worker())
        .unwrap_err()
        .to_string();
    assert!(msg.starts_with(HEAVIER) && msg.ends_with(LIMIT), "{msg}");
}

/// A run keeping only some outputs crosses to the fit worker as those
/// series alone and comes back whole: the same bits, the rest empty.
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn a_run_of_some_outputs_round_trips_through_its_flat_form() {
    use wheelrail::model::{Output, Trajectory};
    let p = plan(json!({"preset": "marr"})).recording(&[Output::ZR]);
    let run = p.run_point(3).unwrap();
    let flat = run.to_flat();
    let back = Trajectory::from_flat_of(run.t.clone(), p.recorded(), &flat).unwrap();
    assert_eq!(back.series, run.series);
    assert!(back.recorded(Output::MuTotal) && !back.recorded(Output::FN));
    let short = Trajectory::from_flat_of(run.t.clone(), p.recorded(), &flat[1..]);
    assert_eq!(short.unwrap_err().field, "trajectory");
    assert!(Trajectory::from_flat(run.t.clone(), &flat).is_err());
}

/// Keeping only the study's output changes none of its results: the same
/// runs, fit, report and spectrum, bit for bit, as with every output kept.
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn one_output_recorded_gives_the_same_bits_as_all() {
    use wheelrail::study::{analyse, plan_fft, run_all};
    let cfg = json!({"preset": "marr", "output": "F_v"});
    let all = plan(cfg.clone());
    let narrow = plan(cfg).recording(&[wheelrail::model::Output::ZR]);
    assert_eq!(narrow.recorded().len(), 2);
    let study = |p: &wheelrail::study::StudyPlan| {
        let det = p.run_deterministic().unwrap();
        let runs = run_all(p).unwrap();
        let report = serde_json::to_string(&analyse(p, &det, &runs, None).unwrap()).unwrap();
        let fft = serde_json::to_string(&plan_fft(p, &det, &runs).unwrap()).unwrap();
        (report, fft)
    };
    let (a, b) = (study(&all), study(&narrow));
    assert!(a.0 == b.0, "the reports differ");
    assert!(a.1 == b.1, "the spectra differ");
}

/// Every case the page offers fits a worker at its defaults, the paper's
/// method and the adaptive study alike, `all` included (990 design runs),
/// every output kept.
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn every_preset_fits_a_worker_at_its_defaults() {
    use wheelrail::model::Output;
    use wheelrail::study::{
        adaptive_plan, page_estimate, page_plan, MemoryBudget, StudyConfig, StudyPlan, PRESETS,
    };
    let budget = MemoryBudget::wasm_worker();
    for name in PRESETS.iter().map(|(n, _)| *n).chain(["all"]) {
        let paper = StudyConfig::from_json(json!({"preset": name})).unwrap();
        let adaptive = StudyConfig::from_json(json!({"preset": name, "adaptive": true})).unwrap();
        for plan in [StudyPlan::new(paper).unwrap(), adaptive_plan(&adaptive).unwrap()] {
            let e = page_estimate(&plan);
            budget.check(&e).unwrap_or_else(|err| panic!("{name}: {err}"));
            assert_eq!(
                page_plan(plan, &budget).unwrap().recorded(),
                Output::ALL,
                "{name}"
            );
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
    fn the_heavy_page_study_is_accepted_keeping_one_output() {
        let s = Study::new(js(&heavy())).expect("accepted with one output kept");
        assert_eq!(s.n_points(), 15);
        check_config(js(&heavy())).expect("accepted");
    }

    fn get(o: &JsValue, key: &str) -> JsValue {
        js_sys::Reflect::get(o, &key.into()).expect("property")
    }

    /// A study that fits only narrowed runs through the boundary as the
    /// page runs it: its runs cross with their recorded series alone, the
    /// fit and a refit for a kept output work, and another output is
    /// refused by name.
    #[wasm_bindgen_test]
    fn a_narrowed_study_runs_fits_and_names_an_output_it_did_not_keep() {
        let cfg = json!({"preset": "marr", "adaptive": false, "set": {"t_end": 10, "sample_rate": 20000}});
        let mut s = Study::new(js(&cfg)).expect("accepted narrowed");
        let det = s.run_deterministic().unwrap();
        s.note_deterministic(&det).unwrap();
        let n = det.get_index(0) as usize;
        assert!(
            det.length() as usize >= 1 + 4 * n + 7,
            "three series and the times"
        );
        assert!((det.length() as usize) < 1 + 5 * n, "no more");
        s.add_deterministic(&det.to_vec()).unwrap();
        for i in 0..s.n_points() {
            let p = s.run_point(i).unwrap();
            assert!((p.length() as usize) < 1 + 4 * n, "two series and the times");
            s.note_point(i, &p).unwrap();
            s.add_point(i, &p.to_vec()).unwrap();
        }
        let summary = s.fit().expect("fit");
        assert_eq!(get(&summary, "output").as_string().unwrap(), "mu_total");
        assert!(get(&summary, "mean_last").as_f64().unwrap().is_finite());
        let m = message(s.refit("F_n").expect_err("not kept"));
        assert_eq!(
            m,
            "output: this study kept only z_r and mu_total to fit in the page's memory; run it again for F_n"
        );
        let z = s.refit("z_r").expect("kept");
        assert_eq!(get(&z, "output").as_string().unwrap(), "z_r");
    }

    #[wasm_bindgen_test]
    fn a_heavier_page_study_is_refused_by_name() {
        for m in [
            message(Study::new(js(&heavier())).err().expect("refused")),
            message(check_config(js(&heavier())).expect_err("refused")),
        ] {
            assert!(m.starts_with(HEAVIER) && m.ends_with(LIMIT), "{m}");
        }
    }

    #[wasm_bindgen_test]
    fn the_heavier_adaptive_study_is_refused_by_name() {
        let mut cfg = heavier();
        cfg["adaptive"] = json!(true);
        let m = message(Study::new(js(&cfg)).err().expect("refused"));
        assert!(
            m.starts_with("sample_rate: t_end × sample_rate (1200001 times)")
                && m.contains("2 outputs (only the study's output and the spectrum's series kept)"),
            "{m}"
        );
        assert!(m.ends_with(LIMIT), "{m}");
    }

    #[wasm_bindgen_test]
    fn a_long_study_within_the_budget_is_accepted() {
        let cfg = json!({"preset": "marr", "set": {"t_end": 20}});
        let s = Study::new(js(&cfg)).expect("within a worker's budget");
        assert_eq!(s.n_points(), 15);
    }
}
