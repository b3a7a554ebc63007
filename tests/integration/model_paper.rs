//! The deterministic model against what the paper reports (docs/MODEL.md §14)
//! and against itself under tolerance halving.

use wheelrail::model::{simulate, ContactFactors, Model, Output, Params, SolverOptions, Trajectory};

fn default_run() -> Trajectory {
    simulate(&Model::paper_default(), &SolverOptions::default()).unwrap()
}

fn max_abs(s: &[f64]) -> f64 {
    s.iter().fold(0.0, |m: f64, v| m.max(v.abs()))
}

fn window<'a>(traj: &'a Trajectory, o: Output, t0: f64, t1: f64) -> impl Iterator<Item = f64> + 'a {
    traj.t
        .iter()
        .zip(traj.get(o))
        .filter(move |(t, _)| **t >= t0 && **t <= t1)
        .map(|(_, v)| *v)
}

#[test]
fn default_run_is_finite_and_sampled_at_525_hz() {
    let traj = default_run();
    assert_eq!(traj.t.len(), 2101);
    assert_eq!(traj.t[0], 0.0);
    assert!((traj.t[2100] - 4.0).abs() < 1e-12);
    assert_eq!(traj.series.len(), Output::ALL.len());
    for &o in Output::ALL {
        assert!(
            traj.get(o).iter().all(|v| v.is_finite()),
            "{} has a non-finite sample",
            o.id()
        );
    }
    assert!(traj.stats.steps > 0 && traj.stats.rhs_evals >= 6 * traj.stats.steps);
}

#[test]
fn first_row_is_the_static_contact() {
    // Decision (t = 0): F_n = M_w·g; R_w, R_r and K_H as the paper reports them.
    let traj = default_run();
    assert!((traj.get(Output::FN)[0] - 800.0 * 9.81).abs() < 1e-9);
    assert!((traj.get(Output::RW)[0] - 0.46).abs() < 1e-15);
    assert!((traj.get(Output::RR)[0] - 7.259).abs() < 1e-3);
    assert!((traj.get(Output::KH)[0] - 1.5448e11).abs() / 1.5448e11 < 5e-3);
    let (a, b) = (traj.get(Output::A)[0], traj.get(Output::B)[0]);
    assert!(
        b > a && (a - 1.8e-3).abs() < 0.1e-3 && (b - 9.9e-3).abs() < 0.1e-3,
        "a = {a}, b = {b}"
    );
}

#[test]
fn lateral_and_yaw_motion_match_the_paper() {
    let traj = default_run();
    let y = max_abs(traj.get(Output::Y));
    let psi = max_abs(traj.get(Output::Psi)).to_degrees();
    assert!((y - 2.2e-3).abs() < 0.2e-3, "max |y| = {y:e} m, paper 2.2 mm");
    assert!((psi - 0.283).abs() < 0.01, "max ψ = {psi}°, paper 0.283°");
    let spin = *traj.get(Output::XiSpin).last().unwrap();
    assert!((spin - 0.11).abs() < 0.005, "spin creepage {spin}, paper ≈ 0.11");
}

#[test]
fn friction_trends_match_the_paper() {
    let traj = default_run();
    // μ_slip is near zero for the first 0.3 s (but for brief spikes, a few % of
    // the steady level, where the yaw oscillation brings the sliding speed through 0) …
    let early: Vec<f64> = window(&traj, Output::MuSlip, 0.0, 0.3).collect();
    let early_mean = early.iter().sum::<f64>() / early.len() as f64;
    let early_peak = early.iter().copied().fold(0.0, f64::max);
    let late: Vec<f64> = window(&traj, Output::MuSlip, 2.0, 4.0).collect();
    let late_mean = late.iter().sum::<f64>() / late.len() as f64;
    assert!(
        early_mean < 0.01 * late_mean,
        "μ_slip before 0.3 s averages {early_mean}, steady level {late_mean}"
    );
    assert!(
        early_peak < 0.1 * late_mean,
        "μ_slip before 0.3 s peaks at {early_peak}"
    );
    // … and steady after about 2 s.
    let spread = late.iter().fold(0.0, |m: f64, v| m.max((v - late_mean).abs()));
    assert!(
        spread < 0.1 * late_mean,
        "μ_slip varies by {spread} around {late_mean} after 2 s"
    );
    // μ_stick peaks at the start (within the first half second).
    let stick = traj.get(Output::MuStick);
    let k_max = (0..stick.len())
        .max_by(|&i, &j| stick[i].total_cmp(&stick[j]))
        .unwrap();
    assert!(traj.t[k_max] < 0.5, "μ_stick peaks at t = {}", traj.t[k_max]);
    assert!(traj
        .get(Output::MuTotal)
        .iter()
        .zip(traj.get(Output::MuSlip))
        .zip(stick)
        .all(|((t, s), k)| (t - s - k).abs() < 1e-15));
}

#[test]
fn contact_is_lost_only_in_the_first_tens_of_ms() {
    let traj = default_run();
    let lost: Vec<f64> = traj
        .t
        .iter()
        .zip(traj.get(Output::FN))
        .filter(|(_, f)| **f == 0.0)
        .map(|(t, _)| *t)
        .collect();
    assert!(!lost.is_empty(), "the paper reports contact loss early on");
    assert!(lost.iter().all(|t| *t < 0.05), "contact lost at {lost:?}");
    // While lost, K_H and all three μ are reported as 0.
    for (k, f) in traj.get(Output::FN).iter().enumerate() {
        if *f == 0.0 {
            assert_eq!(traj.get(Output::KH)[k], 0.0);
            assert_eq!(traj.get(Output::MuTotal)[k], 0.0);
        }
    }
}

#[test]
fn body_settles_and_wheel_and_rail_follow_the_roughness() {
    let traj = default_run();
    assert!(
        max_abs(traj.get(Output::ZB)) < 0.05,
        "body displacement stays under 5 cm"
    );
    let body_late = window(&traj, Output::ZB, 2.0, 4.0).fold(0.0, |m: f64, v| m.max(v.abs()));
    assert!(
        body_late < 0.1 * max_abs(traj.get(Output::ZB)),
        "body settled by 2 s"
    );
    // The wheel–rail approach carries the 20 µm roughness at 40 Hz: its late spread is of that order.
    let h: Vec<f64> = window(&traj, Output::HO, 2.0, 4.0).collect();
    let (lo, hi) = h
        .iter()
        .fold((f64::MAX, f64::MIN), |(l, u), v| (l.min(*v), u.max(*v)));
    assert!(hi - lo > 1e-6 && hi - lo < 1e-4, "h_o spread {} m", hi - lo);
}

fn worst_mu_change(model: &Model, options: SolverOptions) -> f64 {
    let a = simulate(model, &options).unwrap();
    let b = simulate(
        model,
        &SolverOptions {
            rtol: options.rtol / 2.0,
            atol: options.atol / 2.0,
            ..options
        },
    )
    .unwrap();
    a.get(Output::MuTotal)
        .iter()
        .zip(b.get(Output::MuTotal))
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max)
}

#[test]
fn halving_the_default_tolerances_changes_mu_by_less_than_1e_3() {
    let change = worst_mu_change(&Model::paper_default(), SolverOptions::default());
    assert!(change < 1e-3, "max |Δμ_total| = {change:e}");
}

/// Each of the paper's uncertain quantities at its ±50 % extremes.
fn extremes() -> Vec<(String, Model)> {
    let mut cases = Vec::new();
    for scale in [0.5, 1.5] {
        let mut push = |name: &str, params: Params, factors: ContactFactors| {
            cases.push((format!("{name}×{scale}"), Model::new(params, factors).unwrap()));
        };
        let base = Params::default();
        push(
            "marr",
            Params {
                marr: base.marr * scale,
                ..base.clone()
            },
            ContactFactors::default(),
        );
        push(
            "sleeper_distance",
            Params {
                sleeper_distance: base.sleeper_distance * scale,
                ..base.clone()
            },
            ContactFactors::default(),
        );
        push(
            "track_stiffness",
            Params {
                k_pad: base.k_pad * scale,
                k_sleeper: base.k_sleeper * scale,
                k_ballast: base.k_ballast * scale,
                ..base.clone()
            },
            ContactFactors::default(),
        );
        push(
            "track_damping",
            Params {
                c_pad: base.c_pad * scale,
                c_sleeper: base.c_sleeper * scale,
                c_ballast: base.c_ballast * scale,
                ..base.clone()
            },
            ContactFactors::default(),
        );
        let f = ContactFactors::default();
        push("a_over_b", base.clone(), ContactFactors { a_over_b: scale, ..f });
        push("a", base.clone(), ContactFactors { a: scale, ..f });
        push("b", base.clone(), ContactFactors { b: scale, ..f });
        push("lateral", base.clone(), ContactFactors { lateral: scale, ..f });
    }
    cases
}

#[test]
fn every_paper_quantity_at_plus_minus_50_percent_runs_finite_and_converges() {
    for (name, model) in extremes() {
        let traj = simulate(&model, &SolverOptions::default()).unwrap_or_else(|e| panic!("{name}: {e}"));
        for &o in Output::ALL {
            assert!(
                traj.get(o).iter().all(|v| v.is_finite()),
                "{name}: {} not finite",
                o.id()
            );
        }
        let change = worst_mu_change(&model, SolverOptions::default());
        assert!(
            change < 1e-3,
            "{name}: halving the tolerances moves μ_total by {change:e}"
        );
    }
}

#[test]
fn a_run_that_leaves_the_physical_range_fails_with_a_reason() {
    // Valid but extreme: a heavy wheel on a soft, undamped track sinks metres.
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
    let e = simulate(
        &Model::new(p, ContactFactors::default()).unwrap(),
        &SolverOptions::default(),
    )
    .unwrap_err();
    assert_eq!(e.field, "simulation");
    assert!(e.message.contains("unstable"), "{e}");
}
