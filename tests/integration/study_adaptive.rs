//! The adaptive study on the real model and through the CLI.
#![cfg(not(target_arch = "wasm32"))]

use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::process::Command;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use wheelrail::study::{
    adaptive_study, adaptive_study_with, analyse, run_all, Progress, Silent, StudyConfig, StudyPlan,
};
use wheelrail::uq::refine::sampling_runs;

fn config(v: Value) -> StudyConfig {
    StudyConfig::from_json(v).unwrap()
}

#[test]
/// marr's μ is monotone in its ζ at every time, so the loop's first
/// batch, the grid of the input's quantiles, certifies every time at once,
/// in fewer runs than a sampled picture needs (docs/adaptive.md).
fn marr_is_certified_by_its_grid_with_one_batch() {
    // μ is monotone in marr's ζ at every time: the design's 15 midpoints
    // refined to 45 by 30 fresh runs state 3/90 = 0.033 everywhere
    // (docs/adaptive.md, "One input: the direct runs on a grid")
    let r = adaptive_study(&config(json!({"preset": "marr", "adaptive": true})), &Silent).unwrap();
    assert_eq!(r.rounds, vec![30], "rounds {:?}", r.rounds);
    assert!(
        r.runs <= 150 && r.runs < sampling_runs(0.05) / 2,
        "{} runs",
        r.runs
    );
    assert_eq!(r.runs, 1 + 15 + r.rounds.iter().sum::<usize>());
    assert!(r.pdf_method.iter().all(|m| *m == "grid"));
    let worst = r.pdf_error.iter().copied().fold(0.0, f64::max);
    assert!(worst <= 3.0 / 90.0, "largest stated error {worst}");
    assert_eq!(r.notes.len(), 1, "{:?}", r.notes);
    assert!(r.notes[0].contains("45 direct runs on a grid"), "{:?}", r.notes);
    assert!(r.sobol_first["marr"]
        .iter()
        .all(|s| s == &Some(1.0) || s == &Some(0.0)));
    let t = r.t.len();
    for v in [
        &r.mean,
        &r.std,
        &r.pdf_error,
        &r.quantiles.p05,
        &r.quantiles.p95,
        &r.loo_error,
    ] {
        assert_eq!(v.len(), t);
        assert!(v.iter().all(|x| x.is_finite()));
    }
    assert!(r.sobol_first["marr"].iter().all(|s| s.is_some()));
    assert_eq!(r.pdf.density.len(), t);
    for row in &r.pdf.density {
        let sum: f64 = row.iter().sum();
        assert!(sum == 0.0 || (sum - 1.0).abs() < 1e-9);
    }
}

#[test]
fn bad_adaptive_settings_are_refused_naming_the_field() {
    for (v, field) in [
        (json!({"preset": "marr", "target_error": 0.0}), "target_error"),
        (json!({"preset": "marr", "target_error": 1.0}), "target_error"),
        (json!({"preset": "marr", "target_error": -0.2}), "target_error"),
        (json!({"preset": "marr", "max_runs": 15}), "max_runs"),
        (json!({"preset": "marr", "max_runs": 100_001}), "max_runs"),
        (json!({"preset": "marr", "points": 4}), "points"),
        (json!({"preset": "a+b", "points": 14}), "points"),
    ] {
        let e = adaptive_study(&config(v.clone()), &Silent).unwrap_err();
        assert_eq!(e.field, field, "{v}: {e}");
    }
}

/// Counts what the study reports and can cancel after `stop_after` runs.
struct Counter {
    done: AtomicUsize,
    total_max: AtomicUsize,
    stop_after: usize,
    bad: AtomicBool,
}

impl Progress for Counter {
    fn runs(&self, done: usize, total: usize) {
        if done > total {
            self.bad.store(true, Ordering::Relaxed);
        }
        self.done.fetch_max(done, Ordering::Relaxed);
        self.total_max.fetch_max(total, Ordering::Relaxed);
    }
    fn cancelled(&self) -> bool {
        self.done.load(Ordering::Relaxed) >= self.stop_after
    }
}

fn counter(stop_after: usize) -> Counter {
    Counter {
        done: AtomicUsize::new(0),
        total_max: AtomicUsize::new(0),
        stop_after,
        bad: AtomicBool::new(false),
    }
}

#[test]
fn progress_counts_every_run_and_cancel_stops_the_study() {
    let c = config(json!({"preset": "marr", "set": {"t_end": 0.5}}));
    let p = counter(usize::MAX);
    let r = adaptive_study(&c, &p).unwrap();
    assert_eq!(p.done.load(Ordering::Relaxed), r.runs);
    assert_eq!(p.total_max.load(Ordering::Relaxed), r.runs);
    assert!(!p.bad.load(Ordering::Relaxed), "done above total");
    let e = adaptive_study(&c, &counter(20)).unwrap_err();
    assert_eq!(e.field, "cancelled");
}

#[test]
fn all_eight_at_once_from_fewer_runs_than_basis_terms() {
    let c = config(json!({"preset": "all", "set": {"t_end": 0.4}, "max_runs": 400}));
    let r = adaptive_study(&c, &Silent).unwrap();
    assert_eq!(r.collocation.parameters.len(), 8);
    // 90 design runs (the paper's rule at order 2) for an order-4 basis of 495 terms.
    assert_eq!(r.collocation.q, 90);
    assert!(r.runs <= 400);
    let mut sampled = 0;
    for k in 0..r.t.len() {
        let mut sum_first = 0.0;
        for id in &r.collocation.parameters {
            let interval = r.sobol_first_interval[id][k];
            match (r.sobol_first[id][k], r.sobol_total[id][k]) {
                // From a surrogate: the PDF's (no legacy interval) or one
                // whose validation Q² passes (its interval).
                (Some(s1), Some(st)) => {
                    let source = r.sobol_source[k];
                    assert!(source == "surrogate" || source == "surrogate_q2", "{source}");
                    assert_eq!(interval.is_none(), source == "surrogate");
                    if source == "surrogate_q2" {
                        assert!(r.sobol_q2[k].unwrap() >= 0.9);
                    }
                    assert!((0.0..=1.0).contains(&s1) && s1 <= st + 1e-12 && st <= 1.0 + 1e-12);
                    sum_first += s1;
                }
                // From the direct runs: first-order only, inside its interval.
                (Some(s1), None) => {
                    let [lo, hi] = interval.expect("an interval");
                    assert_eq!(r.pdf_method[k], "sampling");
                    assert_eq!(r.sobol_source[k], "given_data");
                    assert!(r.sobol_note[k].is_some() && r.sobol_total_ci[id][k].is_none());
                    assert!(
                        0.0 <= lo && lo <= s1 && s1 <= hi && hi <= 1.0,
                        "{id} at {k}: {lo} {s1} {hi}"
                    );
                    sum_first += s1;
                    sampled += 1;
                }
                other => panic!("{id} at {k}: {other:?}"),
            }
        }
        assert!(sum_first <= 1.0 + 1e-9, "ΣS1 = {sum_first} at {k}");
    }
    assert!(sampled > 0, "the test needs times shown from direct runs");
    assert!(r.pdf_error.iter().all(|e| (0.0..=1.0).contains(e)));
}

/// `--sobol-total` (the library's `adaptive_study_with`): a pick-freeze
/// design within the budget the loop leaves, at the times no surrogate
/// gives the indices; every index there with its interval, S1 ≤ ST.
#[test]
fn a_pick_freeze_design_gives_the_total_indices_no_surrogate_gives() {
    let c = config(json!({"preset": "all", "set": {"t_end": 0.2}, "target_error": 0.13, "max_runs": 1300}));
    let r = adaptive_study_with(&c, &Silent, true).unwrap();
    let plain = adaptive_study(&c, &Silent).unwrap();
    let fresh: usize = r.rounds.iter().sum();
    assert_eq!(r.runs, 1 + r.collocation.q + fresh + r.sobol_runs);
    assert!(
        r.runs <= 1300 && r.sobol_runs > 0,
        "{} runs, {} pick-freeze",
        r.runs,
        r.sobol_runs
    );
    let mut picked = 0;
    for k in 0..r.t.len() {
        // Where the plain study gives first order only, the design gives both.
        let was = plain.sobol_source[k];
        assert_eq!(
            r.sobol_source[k],
            if was == "given_data" { "pick_freeze" } else { was }
        );
        if r.sobol_source[k] != "pick_freeze" {
            continue;
        }
        picked += 1;
        for id in &r.collocation.parameters {
            let (s1, st) = (r.sobol_first[id][k].unwrap(), r.sobol_total[id][k].unwrap());
            let [l1, h1] = r.sobol_first_ci[id][k].unwrap();
            let [lt, ht] = r.sobol_total_ci[id][k].unwrap();
            assert!(0.0 <= l1 && l1 <= s1 && s1 <= h1 && h1 <= 1.0, "{id} at {k}");
            assert!(0.0 <= lt && lt <= st && st <= ht && ht <= 1.0, "{id} at {k}");
            assert!(s1 <= st, "{id} at {k}: {s1} > {st}");
        }
    }
    assert!(picked > 0, "the test needs times no surrogate covers");
}

#[test]
fn all_eight_sobol_indices_over_time_are_consistent() {
    let c = config(json!({"preset": "all", "order": 2, "set": {"t_end": 0.4}}));
    let plan = StudyPlan::new(c).unwrap();
    assert_eq!((plan.basis_size(), plan.n_points()), (45, 90));
    let det = plan.run_deterministic().unwrap();
    let r = analyse(&plan, &det, &run_all(&plan).unwrap(), None).unwrap();
    for k in 0..r.t.len() {
        let mut sum_first = 0.0;
        for id in &r.collocation.parameters {
            let (s1, st) = (r.sobol_first[id][k], r.sobol_total[id][k]);
            assert!(
                (0.0..=1.0 + 1e-12).contains(&s1) && s1 <= st + 1e-12 && st <= 1.0 + 1e-12,
                "{id} at {k}"
            );
            sum_first += s1;
        }
        assert!(sum_first <= 1.0 + 1e-9, "ΣS1 = {sum_first} at {k}");
    }
}

fn wheelrail(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_wheelrail"))
        .args(args)
        .output()
        .expect("the binary runs")
}

#[test]
fn the_cli_adds_runs_pdf_error_and_pdf_method_and_says_what_is_shown() {
    let out = wheelrail(&[
        "pce",
        "--preset",
        "sleeper_distance",
        "--adaptive",
        "--max-runs",
        "300",
        "--set",
        "t_end=1",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let t = v["t"].as_array().unwrap().len();
    assert!(v["runs"].as_u64().unwrap() <= 300);
    assert_eq!(v["pdf_error"].as_array().unwrap().len(), t);
    let methods: BTreeMap<String, usize> =
        v["pdf_method"]
            .as_array()
            .unwrap()
            .iter()
            .fold(BTreeMap::new(), |mut m, x| {
                *m.entry(x.as_str().unwrap().to_string()).or_default() += 1;
                m
            });
    assert!(
        methods
            .keys()
            .all(|k| k == "surrogate" || k == "sampling" || k == "grid"),
        "{methods:?}"
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("leave-one-out"), "{err}");
    assert!(
        methods.contains_key("sampling"),
        "the test needs times from direct runs: {methods:?}"
    );
    assert!(err.contains("direct runs (error ≤"), "{err}");
    // One uncertain input: where its PDF comes from direct runs, all the
    // variance is that input's, S1 = ST = 1 exactly.
    for (k, m) in v["pdf_method"].as_array().unwrap().iter().enumerate() {
        let (s1, st) = (
            &v["sobol_first"]["sleeper_distance"][k],
            &v["sobol_total"]["sleeper_distance"][k],
        );
        let interval = &v["sobol_first_interval"]["sleeper_distance"][k];
        let (std, mean) = (v["std"][k].as_f64().unwrap(), v["mean"][k].as_f64().unwrap());
        if (m == "sampling" || m == "grid") && std > 1e-9 * mean.abs() {
            assert_eq!(
                (s1, st, interval),
                (&json!(1.0), &json!(1.0), &json!([1.0, 1.0])),
                "at {k}"
            );
        } else if m == "surrogate" {
            assert!(s1.is_number() && st.is_number() && interval.is_null(), "at {k}");
        }
    }
    for (args, field) in [
        (
            vec!["pce", "--preset", "marr", "--adaptive", "--target-error", "1.5"],
            "target_error",
        ),
        (
            vec!["pce", "--preset", "marr", "--adaptive", "--max-runs", "10"],
            "max_runs",
        ),
        (
            vec!["pce", "--preset", "marr", "--adaptive", "--points", "3"],
            "points",
        ),
    ] {
        let out = wheelrail(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            !out.status.success() && err.contains(field) && !err.contains("panicked"),
            "{args:?}: {err}"
        );
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    }
}

/// The page's path (src/wasm/adaptive.rs, natively): the loop driven one
/// batch at a time, each fresh point run by its index (`run_fresh`, as a
/// pool worker does), the report from `adaptive_report`, gives the CLI's
/// report; the charts of it carry the stated errors and survive the trip
/// between threads.
#[test]
fn the_loop_driven_point_by_point_gives_the_studys_report() {
    use wheelrail::study::chart_data::ChartData;
    use wheelrail::study::{
        adaptive_plan, adaptive_report, fresh_atol, plan_fft, refine_options, response_matrix, run_fresh_at,
        SAMPLING_ATOL,
    };
    use wheelrail::uq::refine::Refiner;
    // the sleeper passing: more than one round, sampled times, null Sobol indices
    let cfg = config(
        json!({"preset": "sleeper_distance", "adaptive": true, "max_runs": 560, "set": {"t_end": 0.5}}),
    );
    let want = adaptive_study(&cfg, &Silent).unwrap();
    let plan = adaptive_plan(&cfg).unwrap();
    let output = wheelrail::model::Output::from_id(&cfg.output).unwrap();
    let det = plan.run_deterministic().unwrap();
    let runs = run_all(&plan).unwrap();
    let design_y = response_matrix(&runs, output).unwrap();
    let dims = plan.basis().dims().to_vec();
    let mut r = Refiner::new(&dims, plan.points(), &design_y, &refine_options(&cfg, &plan)).unwrap();
    let mut atols = Vec::new();
    while let Some((start, count)) = r.next_batch().unwrap() {
        // each batch at its own tolerance, as the page's pool runs it
        let atol = fresh_atol(&cfg, r.settled());
        atols.push(atol.unwrap_or(plan.solver_options().atol));
        let rows: Vec<Vec<f64>> = (start..start + count)
            .map(|k| run_fresh_at(&plan, k, atol).unwrap().get(output).to_vec())
            .collect();
        let y = nalgebra::DMatrix::from_fn(count, design_y.ncols(), |i, t| rows[i][t]);
        r.feed(&y).unwrap();
    }
    assert!(r.is_over());
    let got = adaptive_report(&plan, &cfg, &det, &design_y, &r.finish(), output).unwrap();
    assert_eq!(
        serde_json::to_value(&got).unwrap(),
        serde_json::to_value(&want).unwrap()
    );
    assert!(want.rounds.len() >= 2, "rounds {:?}", want.rounds);
    // the rounds after the loop's runs were settled ran at the integrator's default
    assert_eq!(want.rounds_atol, atols);
    assert_eq!(atols[0], wheelrail::study::ADAPTIVE_ATOL);
    assert!(atols.contains(&SAMPLING_ATOL), "{atols:?}");
    let fft = plan_fft(&plan, &det, &runs).unwrap();
    let charts = ChartData::from_adaptive(output, &got, &fft);
    assert_eq!(charts.pdf_error, got.pdf_error);
    let over = charts.over_target();
    assert_eq!(
        over.iter().filter(|&&o| o).count(),
        got.pdf_error.iter().filter(|&&e| e > 0.05).count()
    );
    let (meta, data) = charts.pack();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let back = ChartData::unpack(&meta, &data).unwrap().pack();
    assert_eq!(
        (back.0, bits(&back.1)),
        (meta, bits(&data)),
        "pack ∘ unpack is the identity"
    );
    // a time from direct runs: the chart shows the report's index there (with
    // one input it is 1 exactly), and a gap (NaN) where the report has none
    if let Some(k) = got.pdf_method.iter().position(|m| *m == "sampling") {
        let id = &got.collocation.parameters[0];
        match got.sobol_first[id][k] {
            Some(s) => assert_eq!(charts.first[0][k], s),
            None => assert!(charts.first[0][k].is_nan()),
        }
    }
    let mut svg = String::new();
    {
        use plotters::prelude::*;
        let area = SVGBackend::with_string(&mut svg, (600, 300)).into_drawing_area();
        charts.draw_sobol(&area, 1.0).unwrap();
        charts.draw_heatmap_cells(&area, 1.0, false).unwrap();
    }
}

/// Cancel during the one input's grid batch (the page feeds the runs that
/// arrived): the report of that snapshot states nothing and shows the
/// paper's surrogate, unvalidated; it once panicked, slicing the direct
/// runs after a grid that was not all there.
#[test]
fn a_report_after_a_grid_batch_cut_short_states_nothing() {
    use wheelrail::study::{adaptive_plan, adaptive_report, refine_options, response_matrix, run_fresh};
    use wheelrail::uq::refine::Refiner;
    let cfg =
        config(json!({"preset": "marr", "adaptive": true, "target_error": 0.01, "set": {"t_end": 0.1}}));
    let plan = adaptive_plan(&cfg).unwrap();
    let output = wheelrail::model::Output::from_id(&cfg.output).unwrap();
    let det = plan.run_deterministic().unwrap();
    let design_y = response_matrix(&run_all(&plan).unwrap(), output).unwrap();
    let dims = plan.basis().dims().to_vec();
    let mut r = Refiner::new(&dims, plan.points(), &design_y, &refine_options(&cfg, &plan)).unwrap();
    assert_eq!(
        r.next_batch().unwrap(),
        Some((0, 243)),
        "the grid of 243 for 0.01"
    );
    let rows: Vec<Vec<f64>> = (0..10)
        .map(|k| run_fresh(&plan, k).unwrap().get(output).to_vec())
        .collect();
    r.feed(&nalgebra::DMatrix::from_fn(10, design_y.ncols(), |i, t| {
        rows[i][t]
    }))
    .unwrap();
    let got = adaptive_report(&plan, &cfg, &det, &design_y, &r.snapshot(), output).unwrap();
    assert_eq!(got.runs, 1 + 15 + 10);
    assert!(got.pdf_error.iter().all(|&e| e == 1.0));
    assert!(got.pdf_method.iter().all(|m| *m == "surrogate"));
}
