//! The default integrator (Rodas5P) against Dormand–Prince at rtol 1e-10
//! on the default run and on every paper quantity at its ±50 % extremes,
//! and under tolerance halving (docs/MODEL.md §10); the `method` option;
//! runs that cannot go on.

use wheelrail::model::{simulate, ContactFactors, Method, Model, Output, Params, SolverOptions, Trajectory};
use wheelrail::study::{UncertainInput, UNCERTAIN_QUANTITIES};

/// The accuracy asked of the default: |Δμ_total| at every sample.
const CRITERION: f64 = 1e-3;

const REFERENCE: SolverOptions = SolverOptions {
    method: Method::Dopri5,
    rtol: 1e-10,
    atol: 1e-12,
};

/// The default case and the 8 uncertain quantities at ζ = ±1 with δ = 0.5.
fn cases() -> Vec<(String, Model)> {
    let base = Params::default();
    let mut cases = vec![("default".to_string(), Model::paper_default())];
    for (id, _) in UNCERTAIN_QUANTITIES {
        let input = UncertainInput::new(id, 0.5, 1.0, 1.0, &base).unwrap();
        for zeta in [-1.0, 1.0] {
            let (mut params, mut factors) = (base.clone(), ContactFactors::default());
            input.apply(zeta, &mut params, &mut factors).unwrap();
            cases.push((
                format!("{id} at ζ = {zeta}"),
                Model::new(params, factors).unwrap(),
            ));
        }
    }
    cases
}

fn worst_difference(a: &Trajectory, b: &Trajectory) -> f64 {
    a.get(Output::MuTotal)
        .iter()
        .zip(b.get(Output::MuTotal))
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max)
}

fn halved(o: SolverOptions) -> SolverOptions {
    SolverOptions {
        rtol: o.rtol / 2.0,
        atol: o.atol / 2.0,
        ..o
    }
}

#[test]
fn the_default_is_rodas5p() {
    assert_eq!(SolverOptions::DEFAULT.method, Method::Rodas5p);
    assert_eq!(SolverOptions::default(), SolverOptions::DEFAULT);
    let traj = simulate(&Model::paper_default(), &SolverOptions::default()).unwrap();
    assert_eq!(traj.stats.method, Method::Rodas5p);
    assert!(traj.stats.jacobians > 0 && traj.stats.lu >= traj.stats.steps);
}

#[test]
fn the_default_keeps_mu_within_1e_3_of_a_tight_dormand_prince_everywhere() {
    for (name, model) in cases() {
        let reference = simulate(&model, &REFERENCE).unwrap();
        let run = simulate(&model, &SolverOptions::DEFAULT).unwrap();
        let d = worst_difference(&run, &reference);
        assert!(d <= CRITERION, "{name}: max |Δμ_total| = {d:e}");
        let h = worst_difference(&run, &simulate(&model, &halved(SolverOptions::DEFAULT)).unwrap());
        assert!(
            h < CRITERION,
            "{name}: halving the tolerances moves μ_total by {h:e}"
        );
    }
}

#[test]
fn both_methods_agree_on_every_output_of_the_default_run() {
    // The other outputs too, relative to each one's range (the wheel and
    // rail states, the contact, the forces).
    let model = Model::paper_default();
    let reference = simulate(&model, &REFERENCE).unwrap();
    let run = simulate(&model, &SolverOptions::DEFAULT).unwrap();
    for &o in Output::ALL {
        let (r, a) = (reference.get(o), run.get(o));
        let range = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let worst = r.iter().zip(a).fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
        assert!(
            worst <= 2e-2 * range + 1e-12,
            "{}: {worst:e} of {range:e}",
            o.id()
        );
    }
}

#[test]
fn dormand_prince_is_still_there_by_name_with_its_own_tolerances() {
    let o = SolverOptions::for_method(Method::Dopri5);
    assert_eq!(o, SolverOptions::DOPRI5);
    let traj = simulate(&Model::paper_default(), &o).unwrap();
    assert_eq!(traj.stats.method, Method::Dopri5);
    assert_eq!((traj.stats.jacobians, traj.stats.lu), (0, 0));
    // Its cost at its tolerances, which the explicit stability floor sets.
    assert!(traj.stats.steps > 10_000, "{:?}", traj.stats);
    let rodas = simulate(&Model::paper_default(), &SolverOptions::DEFAULT).unwrap();
    assert!(rodas.stats.steps * 4 < traj.stats.steps, "{:?}", rodas.stats);
}

#[test]
fn a_method_is_named_or_refused_by_name() {
    assert_eq!(
        SolverOptions::parse_method("method", "dopri5").unwrap(),
        Method::Dopri5
    );
    assert_eq!(
        SolverOptions::parse_method("method", "rodas5p").unwrap(),
        Method::Rodas5p
    );
    let e = SolverOptions::parse_method("method", "euler").unwrap_err();
    assert_eq!(e.field, "method");
    assert_eq!(e.message, "\"euler\" is not one of dopri5, rodas5p");
}

#[test]
fn the_flat_trajectory_carries_the_method_and_its_counts() {
    for o in [SolverOptions::DOPRI5, SolverOptions::RODAS5P] {
        let p = Params {
            t_end: 0.2,
            ..Params::default()
        };
        let traj = simulate(&Model::new(p, ContactFactors::default()).unwrap(), &o).unwrap();
        let back = Trajectory::from_flat(traj.t.clone(), &traj.to_flat()).unwrap();
        assert_eq!(back, traj);
    }
    let mut flat = simulate(&Model::paper_default(), &SolverOptions::DEFAULT)
        .unwrap()
        .to_flat();
    let t = wheelrail::model::sample_times(4.0, 525.0);
    // The method's index, the last of the stats.
    flat[t.len() * Output::ALL.len() + Trajectory::FLAT_STATS - 1] = 7.0;
    assert_eq!(Trajectory::from_flat(t, &flat).unwrap_err().field, "trajectory");
}

#[test]
fn a_run_that_cannot_converge_stops_with_an_error_naming_the_time() {
    // A wheel of 100 t under 30 m/s² on a soft, undamped track sinks metres.
    let p = Params {
        m_wheel: 1e5,
        gravity: 30.0,
        k_pad: 0.0,
        k_sleeper: 0.0,
        k_ballast: 1e5,
        c_pad: 0.0,
        c_sleeper: 0.0,
        c_ballast: 0.0,
        ..Params::default()
    };
    let model = Model::new(p, ContactFactors::default()).unwrap();
    for method in Method::ALL {
        let e = simulate(&model, &SolverOptions::for_method(*method)).unwrap_err();
        assert_eq!(e.field, "simulation");
        assert!(
            e.message.contains("t = ") && e.message.contains("unstable"),
            "{e}"
        );
    }
}

#[test]
fn the_cli_takes_a_method_and_reports_it_in_the_stats() {
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_wheelrail"))
            .args(args)
            .output()
            .unwrap()
    };
    for (flag, method, implicit) in [(None, "rodas5p", true), (Some("dopri5"), "dopri5", false)] {
        let mut args = vec!["simulate", "--series", "mu_total", "--set", "t_end=0.2"];
        if let Some(m) = flag {
            args.extend(["--method", m]);
        }
        let out = run(&args);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let stats = &v["stats"];
        assert_eq!(stats["method"], method);
        assert_eq!(stats["jacobians"].as_u64().unwrap() > 0, implicit, "{stats}");
        assert_eq!(stats["lu"].as_u64().unwrap() > 0, implicit, "{stats}");
    }
    let out = run(&["simulate", "--method", "euler"]);
    assert!(!out.status.success());
    assert_eq!(
        String::from_utf8_lossy(&out.stderr).trim(),
        "error: method: \"euler\" is not one of dopri5, rodas5p"
    );
}
