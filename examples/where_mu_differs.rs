//! Where in time a method's μ_total departs from Dormand–Prince at rtol
//! 1e-10 on one case: `cargo run --release --example where_mu_differs -- PARAM=VALUE RTOL ATOL`.
use wheelrail::model::*;
fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let mut p = Params::default();
    let (id, v) = a[0].split_once('=').unwrap();
    p.set(id, v.parse().unwrap()).unwrap();
    let m = Model::new(p, ContactFactors::default()).unwrap();
    let r = simulate(
        &m,
        &SolverOptions {
            method: Method::Dopri5,
            rtol: 1e-10,
            atol: 1e-12,
        },
    )
    .unwrap();
    let o = SolverOptions {
        method: Method::Rodas5p,
        rtol: a[1].parse().unwrap(),
        atol: a[2].parse().unwrap(),
    };
    let x = simulate(&m, &o).unwrap();
    let mut d: Vec<(f64, f64, f64, f64)> =
        r.t.iter()
            .enumerate()
            .map(|(k, t)| {
                (
                    (x.get(Output::MuTotal)[k] - r.get(Output::MuTotal)[k]).abs(),
                    *t,
                    r.get(Output::FN)[k],
                    r.get(Output::MuTotal)[k],
                )
            })
            .collect();
    d.sort_by(|p, q| q.0.total_cmp(&p.0));
    for e in d.iter().take(12) {
        println!("Δμ {:.2e} at t {:.4} (F_n {:.0}, μ {:.3})", e.0, e.1, e.2, e.3);
    }
    println!("{:?}", x.stats);
}
