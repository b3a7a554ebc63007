//! Random study configurations, valid and invalid: each either yields
//! finite statistics or is refused with an error naming a field; none panics.
//! Cases come from a fixed seed; set WHEELRAIL_FRESH_PROPTEST=1 for new ones.

use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use serde_json::{json, Value};
use wheelrail::study::{analyse, run_all, StudyConfig, StudyPlan};

const IDS: &[&str] = &[
    "marr",
    "a_over_b",
    "a",
    "b",
    "lateral",
    "track_stiffness",
    "track_damping",
    "sleeper_distance",
    "train_speed",
    "conicity",
    "c5",
    "sigma_lat",
    "bogus",
];
const SCHEMES: &[&str] = &["hammersley", "halton", "random", "gauss", "sobol"];
const SETS: &[&str] = &[
    "train_speed",
    "m_wheel",
    "marr",
    "poisson",
    "k_ballast",
    "nonsense",
];

fn config() -> impl Strategy<Value = Value> {
    (
        proptest::sample::subsequence(IDS, 1..=3),
        -0.3f64..1.3,
        -1.5f64..4.0,
        -1.5f64..4.0,
        0usize..5,
        proptest::option::of(0usize..40),
        proptest::sample::select(SCHEMES),
        any::<u64>(),
        0usize..25,
        (proptest::sample::select(SETS), -0.3f64..2.0),
        proptest::option::of((-0.5f64..1.0, -0.5f64..1.5)),
    )
        .prop_map(
            |(ids, delta, alpha, beta, order, points, scheme, seed, bins, (set_id, set_scale), range)| {
                // Short runs keep the property test quick; the physics is the same.
                let mut set = json!({"t_end": 0.06});
                // Around the default: mostly valid, sometimes out of range or negative.
                let nominal = wheelrail::model::Params::default().get(set_id).unwrap_or(1.0);
                set[set_id] = json!(set_scale * nominal);
                let mut c = json!({
                    "uncertain": ids, "delta": delta, "alpha": alpha, "beta": beta, "order": order,
                    "scheme": scheme, "seed": seed, "bins": bins, "samples": 200, "set": set,
                });
                if let Some(q) = points {
                    c["points"] = json!(q);
                }
                if let Some((lo, hi)) = range {
                    c["range"] = json!([lo, hi]);
                }
                c
            },
        )
}

fn known_field(field: &str) -> bool {
    let base = field.split(['.', '[']).next().unwrap_or("");
    [
        "uncertain",
        "delta",
        "alpha",
        "beta",
        "order",
        "points",
        "scheme",
        "seed",
        "bins",
        "samples",
        "range",
        "simulation",
        "set",
    ]
    .contains(&base)
        || wheelrail::model::parameters::spec(base).is_ok()
        || SETS.contains(&base)
}

/// Studies `c`; Ok(true) if it ran, Ok(false) if refused by name.
fn check(c: &Value) -> Result<bool, TestCaseError> {
    let outcome = StudyConfig::from_json(c.clone())
        .and_then(StudyPlan::new)
        .and_then(|plan| {
            let det = plan.run_deterministic()?;
            let runs = run_all(&plan)?;
            analyse(&plan, &det, &runs, None)
        });
    match outcome {
        Ok(r) => {
            for v in [&r.mean, &r.std, &r.loo_error, &r.quantiles.p05, &r.quantiles.p95] {
                prop_assert!(v.iter().all(|x| x.is_finite()), "non-finite statistics for {c}");
            }
            for rows in r.sobol_first.values().chain(r.sobol_total.values()) {
                prop_assert!(rows.iter().all(|x| x.is_finite()));
            }
            Ok(true)
        }
        Err(e) => {
            prop_assert!(
                known_field(&e.field) && !e.message.is_empty(),
                "unnamed refusal {e} for {c}"
            );
            Ok(false)
        }
    }
}

/// Cases from a fixed seed, so CI cannot flake; `WHEELRAIL_FRESH_PROPTEST=1`
/// draws new ones (proptest prints a failing case's seed to replay it).
fn seed() -> RngSeed {
    if std::env::var_os("WHEELRAIL_FRESH_PROPTEST").is_some() {
        RngSeed::Random
    } else {
        RngSeed::Fixed(21)
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, rng_seed: seed(), ..ProptestConfig::default() })]
    #[test]
    fn a_config_is_either_studied_or_refused_by_name(c in config()) {
        check(&c)?;
    }
}

/// The property must not hold vacuously: a good share of the random
/// configurations really run (and the rest are refused by name).
#[test]
fn random_configs_both_run_and_get_refused() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::{Config, TestRunner};
    let mut runner = TestRunner::new_with_rng(
        Config::default(),
        proptest::test_runner::TestRng::deterministic_rng(proptest::test_runner::RngAlgorithm::ChaCha),
    );
    let (mut ran, mut refused) = (0, 0);
    for _ in 0..60 {
        let c = config().new_tree(&mut runner).unwrap().current();
        if check(&c).unwrap() {
            ran += 1
        } else {
            refused += 1
        }
    }
    assert!(ran >= 10 && refused >= 10, "{ran} ran, {refused} refused");
}
