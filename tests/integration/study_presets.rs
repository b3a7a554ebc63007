//! Every paper preset on the real model, and what docs/MODEL.md §12 says of the
//! surrogate's quality.

use serde_json::json;
use wheelrail::model::Output;
use wheelrail::study::{
    analyse, analyse_before_pdf, analyse_with_pdf, pdf_inputs, pdf_part, run_all, StudyConfig, StudyPlan,
    PRESETS,
};
use wheelrail::uq::pdf::PdfOverTime;

fn study(preset: &str, samples: usize) -> (StudyPlan, wheelrail::study::PceReport) {
    let plan = StudyPlan::new(StudyConfig {
        preset: Some(preset.into()),
        samples,
        ..StudyConfig::default()
    })
    .unwrap();
    let det = plan.run_deterministic().unwrap();
    let runs = run_all(&plan).unwrap_or_else(|e| panic!("{preset}: {e}"));
    let report = analyse(&plan, &det, &runs, None).unwrap();
    (plan, report)
}

fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

#[test]
fn every_paper_preset_yields_finite_statistics_with_the_papers_design_sizes() {
    for (name, ids) in PRESETS {
        let (plan, r) = study(name, 500);
        let (s, q) = match ids.len() {
            1 => (5, 15),
            2 => (15, 30),
            _ => (35, 70),
        };
        assert_eq!(
            (plan.basis_size(), plan.n_points()),
            (s, q),
            "{name}: the paper's S and Q"
        );
        assert!(plan.cond().is_finite() && plan.cond() >= 1.0);
        for (what, v) in [
            ("mean", &r.mean),
            ("std", &r.std),
            ("loo", &r.loo_error),
            ("p05", &r.quantiles.p05),
            ("p95", &r.quantiles.p95),
        ] {
            assert!(all_finite(v), "{name}: {what} not finite");
        }
        for id in ids.iter() {
            assert!(
                all_finite(&r.sobol_first[*id]) && all_finite(&r.sobol_total[*id]),
                "{name}: Sobol of {id}"
            );
            assert!(r.sobol_first[*id]
                .iter()
                .zip(&r.sobol_total[*id])
                .all(|(f, t)| *f <= t + 1e-9 && *t <= 1.0 + 1e-9));
        }
        for row in &r.pdf.density {
            let sum: f64 = row.iter().sum();
            assert!(
                (sum - 1.0).abs() < 1e-9 || sum == 0.0,
                "{name}: a PDF column sums to {sum}"
            );
        }
        assert!(r
            .quantiles
            .p05
            .iter()
            .zip(&r.quantiles.p95)
            .all(|(lo, hi)| lo <= hi));
    }
}

#[test]
fn marr_surrogate_is_excellent_and_sleeper_distance_is_not() {
    // docs/MODEL.md §12: the MARR-only surrogate's relative LOO error stays below 1e-3; with ±50 %
    // sleeper distance the phase drift defeats a degree-4 polynomial (0.1 and more).
    let (_, marr) = study("marr", 500);
    let worst = marr.loo_error.iter().copied().fold(0.0, f64::max);
    assert!(worst < 1e-3, "marr: LOO reaches {worst}");
    let (_, dist) = study("sleeper_distance", 500);
    let late = dist.loo_error[dist.loo_error.len() / 2..]
        .iter()
        .copied()
        .fold(0.0, f64::max);
    assert!(late > 0.1, "sleeper_distance: late LOO only {late}");
}

#[test]
fn one_uncertain_parameter_explains_all_the_variance() {
    let (_, r) = study("marr", 500);
    for (k, (&f, &sd)) in r.sobol_first["marr"].iter().zip(&r.std).enumerate() {
        if sd > 1e-9 {
            assert!((f - 1.0).abs() < 1e-9, "S_marr = {f} at sample {k}");
        }
    }
    // A rougher rail spreads μ: the spread late in the run is well above zero.
    assert!(r.std.last().copied().unwrap() > 1e-3);
    assert_eq!(r.output, Output::MuTotal.id());
}

#[test]
fn reporting_settings_are_refused_before_any_run() {
    // A plan is cheap; runs are not: bad PDF or FFT settings must fail at planning.
    for (config, field) in [
        (
            StudyConfig {
                bins: 0,
                ..StudyConfig::default()
            },
            "bins",
        ),
        (
            StudyConfig {
                samples: 3,
                ..StudyConfig::default()
            },
            "samples",
        ),
        (
            StudyConfig {
                range: Some([1.0, 0.0]),
                ..StudyConfig::default()
            },
            "range",
        ),
        (
            StudyConfig {
                fft: wheelrail::study::FftConfig {
                    t0: Some(3.0),
                    t1: Some(2.0),
                    ..Default::default()
                },
                ..StudyConfig::default()
            },
            "t1",
        ),
        (
            StudyConfig {
                fft: wheelrail::study::FftConfig {
                    window: "kaiser".into(),
                    ..Default::default()
                },
                ..StudyConfig::default()
            },
            "window",
        ),
        (
            StudyConfig {
                fft: wheelrail::study::FftConfig {
                    series: "nope".into(),
                    ..Default::default()
                },
                ..StudyConfig::default()
            },
            "series",
        ),
    ] {
        let config = StudyConfig {
            preset: Some("marr".into()),
            ..config
        };
        assert_eq!(StudyPlan::new(config).unwrap_err().field, field);
    }
}

#[test]
fn the_pdf_in_parts_joins_to_the_whole_analysis() {
    // What the page does with its workers: range and blocks from the fit
    // worker, one part per block elsewhere, joined; the report must be the
    // one `analyse` gives, bit for bit.
    let cfg = StudyConfig::from_json(json!({"preset": "marr", "set": {"t_end": 0.5}})).unwrap();
    let plan = StudyPlan::new(cfg).unwrap();
    let det = plan.run_deterministic().unwrap();
    let runs = run_all(&plan).unwrap();
    for output in [None, Some("F_n")] {
        let whole = analyse(&plan, &det, &runs, output).unwrap();
        let inputs = pdf_inputs(&plan, &runs, output, 2).unwrap();
        assert_eq!(inputs.blocks.len(), 2, "two workers' worth of time chunks");
        let parts = inputs
            .blocks
            .iter()
            .map(|&(t0, tc)| {
                pdf_part(&plan, &inputs.coef.columns(t0, tc).into_owned(), inputs.range).unwrap()
            })
            .collect();
        let joined = PdfOverTime::join(parts).unwrap();
        // the page's fit worker: the statistics while the parts are computed, then the PDF
        let before = analyse_before_pdf(&plan, &det, &runs, output).unwrap();
        let prepared = before.finish(joined.clone()).unwrap();
        let split = analyse_with_pdf(&plan, &det, &runs, output, joined).unwrap();
        for report in [&split, &prepared] {
            assert_eq!(
                serde_json::to_string(report).unwrap(),
                serde_json::to_string(&whole).unwrap()
            );
        }
    }
    // A PDF of the wrong length is refused by name.
    let short = pdf_part(
        &plan,
        &pdf_inputs(&plan, &runs, None, 1)
            .unwrap()
            .coef
            .columns(0, 3)
            .into_owned(),
        (0.0, 1.0),
    )
    .unwrap();
    assert_eq!(
        analyse_with_pdf(&plan, &det, &runs, None, short.clone())
            .unwrap_err()
            .field,
        "pdf"
    );
    let before = analyse_before_pdf(&plan, &det, &runs, None).unwrap();
    assert_eq!(before.finish(short).unwrap_err().field, "pdf");
}
