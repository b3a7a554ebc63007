//! The default integrator meets the accuracy criterion on a seeded random
//! draw of 200 settings (docs/integrator.md, "The accuracy criterion"):
//! |Δμ_total| ≤ 1e-3·max(1, |μ_total|) against Dormand–Prince at rtol 1e-10
//! wherever F_n is at least 5 % of the static contact force, and the same
//! intervals without contact to within one sample period.
//!
//! The draw's seed is fixed; set WHEELRAIL_FRESH_PROPTEST=1 for a fresh one
//! (printed, so a failure can be replayed with WHEELRAIL_ACCURACY_SEED).
//! `examples/accuracy_draw.rs` runs any draw and prints its worst cases.

use crate::accuracy_support;

use accuracy_support::{draw, judge, judge_all, line, Setting, CRITERION};
use wheelrail::model::{simulate, Model, SolverOptions};

const SETTINGS: usize = 200;
const FIXED_SEED: u64 = 20;

fn seed() -> u64 {
    if let Some(s) = std::env::var_os("WHEELRAIL_ACCURACY_SEED") {
        return s.to_str().and_then(|s| s.parse().ok()).expect("a u64 seed");
    }
    if std::env::var_os("WHEELRAIL_FRESH_PROPTEST").is_some() {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos() as u64);
        return nanos ^ 0x9e37_79b9_7f4a_7c15;
    }
    FIXED_SEED
}

#[test]
fn the_default_meets_the_criterion_on_every_drawn_setting() {
    let seed = seed();
    println!("accuracy draw: seed {seed} ({SETTINGS} settings)");
    let outcomes = judge_all(&draw(seed, SETTINGS));
    let failures: Vec<String> = outcomes
        .iter()
        .enumerate()
        .filter(|(_, o)| !o.passes())
        .map(|(i, o)| line(i, o))
        .collect();
    let worst = outcomes.iter().map(|o| o.worst).fold(0.0, f64::max);
    println!("worst {worst:.2e} (criterion {CRITERION:e})");
    assert!(
        failures.is_empty(),
        "seed {seed}: {} of {SETTINGS} settings miss the criterion:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The two settings of the issue that missed 1e-3 before contact loss was
/// located as an event (5.7e-2 and 6.4e-2 at every sample).
#[test]
fn the_issue_s_two_settings_meet_the_criterion() {
    for setting in [
        Setting(vec![("train_speed", 1.0)]),
        Setting(vec![
            ("k_pad", 1.118e8 / 110e6 * 2.0 - 2.0),
            ("wavelength", 0.3526 / 0.5 * 2.0 - 2.0),
            ("k_lateral", 3.34e6 / 2300e3 * 2.0 - 2.0),
        ]),
    ] {
        let outcome = judge(&setting);
        assert!(outcome.passes(), "{}", line(0, &outcome));
    }
}

#[test]
fn the_default_run_loses_contact_once_in_its_first_20_ms() {
    // The wheel leaves the rail at about 5 ms and lands at about 14 ms
    // (docs/MODEL.md §10); both integrators locate it to well within a
    // sample (1.9 ms).
    let model = Model::paper_default();
    let run = simulate(&model, &SolverOptions::DEFAULT).unwrap();
    let reference = simulate(&model, &accuracy_support::REFERENCE).unwrap();
    assert_eq!(run.contact_lost.len(), 1, "{:?}", run.contact_lost);
    let ([from, to], [rf, rt]) = (run.contact_lost[0], reference.contact_lost[0]);
    assert!(
        0.0038 < from && from < 0.0057 && 0.0133 < to && to < 0.0152,
        "{from} {to}"
    );
    assert!(
        (from - rf).abs() < 1e-5 && (to - rt).abs() < 1e-5,
        "{from} {to} vs {rf} {rt}"
    );
    // The charts' shaded stretch (F_n under 5 % of static, at the samples)
    // holds the located interval, to a sample on either side.
    let period = 1.0 / model.params.sample_rate;
    let off = run.off_rail();
    assert!(
        off.iter()
            .any(|&[a, b]| a - period <= from && to <= b + period && b - a < to - from + 3.0 * period),
        "{off:?} vs [{from}, {to}]"
    );
}
