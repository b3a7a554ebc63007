//! Measures the integrator at several tolerances on the default run: steps,
//! the change of μ_total when both tolerances are halved, and the error
//! against a tight reference. `cargo run --release --example tolerance_sweep`.
use wheelrail::model::*;
fn main() {
    let m = Model::paper_default();
    let reference = simulate(
        &m,
        &SolverOptions {
            rtol: 1e-10,
            atol: 1e-13,
        },
    )
    .unwrap();
    for (rtol, atol) in [
        (1e-3, 1e-6),
        (1e-4, 1e-7),
        (1e-4, 1e-8),
        (1e-5, 1e-8),
        (1e-5, 1e-9),
        (1e-6, 1e-9),
        (1e-3, 1e-9),
        (1e-4, 1e-9),
    ] {
        let a = simulate(&m, &SolverOptions { rtol, atol }).unwrap();
        let b = simulate(
            &m,
            &SolverOptions {
                rtol: rtol / 2.0,
                atol: atol / 2.0,
            },
        )
        .unwrap();
        let d = |x: &Trajectory, y: &Trajectory| {
            x.get(Output::MuTotal)
                .iter()
                .zip(y.get(Output::MuTotal))
                .map(|(p, q)| (p - q).abs())
                .fold(0.0, f64::max)
        };
        let t0 = std::time::Instant::now();
        for _ in 0..5 {
            simulate(&m, &SolverOptions { rtol, atol }).unwrap();
        }
        println!(
            "rtol {rtol:e} atol {atol:e}: steps {} rej {} rhs {} | halving {:.2e} | vs ref {:.2e} | {:?}",
            a.stats.steps,
            a.stats.rejected,
            a.stats.rhs_evals,
            d(&a, &b),
            d(&a, &reference),
            t0.elapsed() / 5
        );
    }
}
