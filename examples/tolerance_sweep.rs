//! Measures an integrator at several tolerances, the way the defaults were
//! chosen (docs/integrator.md): on the default run and on the 8 paper
//! quantities at ζ = ±1 (δ = 0.5), the worst change of μ_total when both
//! tolerances are halved and the worst distance to Dormand–Prince at rtol
//! 1e-10, with the default run's counts and time.
//! `cargo run --release --example tolerance_sweep -- [rodas5p|dopri5] [RTOL,ATOL ...]`
use wheelrail::model::*;
use wheelrail::study::{UncertainInput, UNCERTAIN_QUANTITIES};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let method = args
        .first()
        .map(|m| Method::from_id(m).expect("rodas5p or dopri5"))
        .unwrap_or_default();
    let mut tolerances: Vec<(f64, f64)> = args
        .iter()
        .skip(1)
        .map(|a| {
            let (r, t) = a.split_once(',').expect("RTOL,ATOL");
            (r.parse().unwrap(), t.parse().unwrap())
        })
        .collect();
    if tolerances.is_empty() {
        tolerances = vec![
            (1e-3, 1e-6),
            (3e-4, 1e-7),
            (1e-4, 1e-7),
            (1e-4, 1e-8),
            (3e-5, 1e-8),
            (1e-5, 1e-9),
        ];
    }
    let base = Params::default();
    let mut cases = vec![("default".to_string(), Model::paper_default())];
    for (id, _) in UNCERTAIN_QUANTITIES {
        let input = UncertainInput::new(id, 0.5, 1.0, 1.0, &base).unwrap();
        for zeta in [-1.0, 1.0] {
            let (mut p, mut f) = (base.clone(), ContactFactors::default());
            input.apply(zeta, &mut p, &mut f).unwrap();
            cases.push((format!("{id}@{zeta}"), Model::new(p, f).unwrap()));
        }
    }
    let reference_options = SolverOptions {
        method: Method::Dopri5,
        rtol: 1e-10,
        atol: 1e-12,
    };
    let references: Vec<Trajectory> = cases
        .iter()
        .map(|(_, m)| simulate(m, &reference_options).unwrap())
        .collect();
    let d = |x: &Trajectory, y: &Trajectory| {
        x.get(Output::MuTotal)
            .iter()
            .zip(y.get(Output::MuTotal))
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max)
    };
    for (rtol, atol) in tolerances {
        let o = SolverOptions { method, rtol, atol };
        let half = SolverOptions {
            rtol: rtol / 2.0,
            atol: atol / 2.0,
            ..o
        };
        let (mut halving, mut vs_ref) = ((0.0, ""), (0.0, ""));
        for ((name, m), r) in cases.iter().zip(&references) {
            let Ok(a) = simulate(m, &o) else {
                println!("  {name}: failed");
                continue;
            };
            let h = d(&a, &simulate(m, &half).unwrap());
            let e = d(&a, r);
            if h > halving.0 {
                halving = (h, name);
            }
            if e > vs_ref.0 {
                vs_ref = (e, name);
            }
        }
        let a = simulate(&cases[0].1, &o).unwrap();
        let t0 = std::time::Instant::now();
        for _ in 0..10 {
            simulate(&cases[0].1, &o).unwrap();
        }
        let s = a.stats;
        println!(
            "{} rtol {rtol:e} atol {atol:e}: steps {} rej {} rhs {} jac {} lu {} | halving {:.2e} ({}) | vs ref {:.2e} ({}) | {:.2} ms",
            method.id(), s.steps, s.rejected, s.rhs_evals, s.jacobians, s.lu,
            halving.0, halving.1, vs_ref.0, vs_ref.1,
            t0.elapsed().as_secs_f64() * 100.0
        );
    }
}
