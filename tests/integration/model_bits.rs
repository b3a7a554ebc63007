//! The runs' outputs pinned to the bit: a hash of every output at every
//! sample, the solver's counts and the intervals without contact, for the
//! default run, the eight paper quantities at ζ = ±1, a seeded draw of the
//! accuracy test's settings, the adaptive studies' tolerance and
//! Dormand–Prince. Work on the integrator's or the contact's speed must
//! leave these unchanged (docs/integrator.md, "The run's cost"); a change
//! that is meant to move the trajectory updates them, and says why in
//! its commit.
//!
//! `WHEELRAIL_PRINT_BITS=1` prints every case's hash in the form of the
//! table below instead of asserting.

use crate::accuracy_support;

use accuracy_support::draw;
use wheelrail::model::{simulate, ContactFactors, Method, Model, Params, SolverOptions, Trajectory};
use wheelrail::study::{UncertainInput, UNCERTAIN_QUANTITIES};

/// FNV-1a (64 bits) over the bits of every value a run returns.
fn fingerprint(run: &Trajectory) -> u64 {
    let mut hash = 0xcbf2_9ce4_8422_2325u64;
    let mut eat = |v: u64| {
        for byte in v.to_le_bytes() {
            hash ^= u64::from(byte);
            hash = hash.wrapping_mul(0x0100_0000_01b3);
        }
    };
    for &t in &run.t {
        eat(t.to_bits());
    }
    for series in &run.series {
        eat(series.len() as u64);
        for v in series {
            eat(v.to_bits());
        }
    }
    let s = &run.stats;
    for count in [s.steps, s.rejected, s.rhs_evals, s.jacobians, s.lu] {
        eat(count);
    }
    for end in run.contact_lost.iter().flatten() {
        eat(end.to_bits());
    }
    hash
}

fn at_zeta(id: &str, zeta: f64) -> Model {
    let base = Params::default();
    let input = UncertainInput::new(id, 0.5, 1.0, 1.0, &base).unwrap();
    let (mut params, mut factors) = (base.clone(), ContactFactors::default());
    input.apply(zeta, &mut params, &mut factors).unwrap();
    Model::new(params, factors).unwrap()
}

/// Every case: its name, its model and its solver.
fn cases() -> Vec<(String, Model, SolverOptions)> {
    let default = SolverOptions::DEFAULT;
    let mut cases = vec![("default".to_string(), Model::paper_default(), default)];
    for (id, _) in UNCERTAIN_QUANTITIES {
        for zeta in [-1.0, 1.0] {
            cases.push((format!("{id} {zeta}"), at_zeta(id, zeta), default));
        }
    }
    for (k, setting) in draw(20, 8).iter().enumerate() {
        cases.push((format!("draw 20 #{k}"), setting.model(), default));
    }
    let adaptive_atol = SolverOptions {
        atol: 5e-8,
        ..default
    };
    cases.push((
        "default, atol 5e-8".to_string(),
        Model::paper_default(),
        adaptive_atol,
    ));
    cases.push((
        "marr 1, atol 5e-8".to_string(),
        at_zeta("marr", 1.0),
        adaptive_atol,
    ));
    let short = Params {
        t_end: 0.5,
        ..Params::default()
    };
    cases.push((
        "dopri5, 0.5 s".to_string(),
        Model::new(short, ContactFactors::default()).unwrap(),
        SolverOptions::for_method(Method::Dopri5),
    ));
    cases
}

/// Recorded before the speed work of docs/integrator.md, "The run's cost".
const PINNED: &[(&str, u64)] = &[
    ("default", 0x26af47ce1d1c14c3),
    ("marr -1", 0xe0000532536e3742),
    ("marr 1", 0xdd84e021d083ea24),
    ("a_over_b -1", 0xb20eefee1a45ca04),
    ("a_over_b 1", 0x1095ed2cf0523136),
    ("a -1", 0x2772b7c168a20f63),
    ("a 1", 0xe69a0ac2ec52e662),
    ("b -1", 0x7fe9ae08e473bcd2),
    ("b 1", 0x303a60d371707104),
    ("lateral -1", 0x73da009ef7b3e242),
    ("lateral 1", 0x2275b42cf0a1f8b5),
    ("track_stiffness -1", 0xc9fb67c6f1567029),
    ("track_stiffness 1", 0xfabe9488a72cfd62),
    ("track_damping -1", 0x388e35623131f093),
    ("track_damping 1", 0x438f99269d68c9cd),
    ("sleeper_distance -1", 0xa05d992031c7bd48),
    ("sleeper_distance 1", 0xfe39f05357667d23),
    ("draw 20 #0", 0x6e21d9302ecb8d21),
    ("draw 20 #1", 0xdddcfc429770cca5),
    ("draw 20 #2", 0x80fd31378fe03184),
    ("draw 20 #3", 0x123beed963d3eeab),
    ("draw 20 #4", 0x15389399a23eefc1),
    ("draw 20 #5", 0x95654e7087c79e7b),
    ("draw 20 #6", 0xb746387a86725565),
    ("draw 20 #7", 0x7ea69dd383adaed0),
    ("default, atol 5e-8", 0x88a525958efb3ebb),
    ("marr 1, atol 5e-8", 0xde3e9c1872a0dcbf),
    ("dopri5, 0.5 s", 0x02624a2824935d76),
];

#[test]
fn every_run_is_bit_identical_to_the_pinned_one() {
    let print = std::env::var_os("WHEELRAIL_PRINT_BITS").is_some();
    let mut wrong = Vec::new();
    let cases = cases();
    assert!(
        print || cases.len() == PINNED.len(),
        "{} cases, {} pinned",
        cases.len(),
        PINNED.len()
    );
    for (k, (name, model, options)) in cases.iter().enumerate() {
        let run = simulate(model, options).unwrap();
        let hash = fingerprint(&run);
        if print {
            println!("    (\"{name}\", 0x{hash:016x}),");
            continue;
        }
        let (pinned_name, pinned) = PINNED[k];
        assert_eq!(pinned_name, name, "case {k}");
        if hash != pinned {
            wrong.push(format!(
                "{name}: 0x{hash:016x}, pinned 0x{pinned:016x} ({:?})",
                run.stats
            ));
        }
    }
    assert!(wrong.is_empty(), "runs changed:\n{}", wrong.join("\n"));
}
