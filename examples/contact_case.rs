//! One drawn setting of `accuracy_draw` around its worst sample:
//! `cargo run --release --example contact_case -- SEED INDEX [RTOL ATOL]`.
#[path = "../tests/integration/accuracy_support.rs"]
mod accuracy_support;
use accuracy_support::{draw, REFERENCE};
use wheelrail::model::{simulate, Output, SolverOptions};
fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let setting = draw(a[0].parse().unwrap(), a[1].parse::<usize>().unwrap() + 1)
        .pop()
        .unwrap();
    let model = setting.model();
    let mut o = SolverOptions::DEFAULT;
    if a.len() > 3 {
        o.rtol = a[2].parse().unwrap();
        o.atol = a[3].parse().unwrap();
    }
    let (r, x) = (
        simulate(&model, &REFERENCE).unwrap(),
        simulate(&model, &o).unwrap(),
    );
    println!(
        "{}\nreference {:?}\nrun       {:?}\n{:?}",
        setting.describe(),
        r.contact_lost,
        x.contact_lost,
        x.stats
    );
    let (mr, mx, f) = (r.get(Output::MuTotal), x.get(Output::MuTotal), r.get(Output::FN));
    let k = (0..mr.len())
        .filter(|&k| f[k] >= 0.05 * f[0])
        .max_by(|&i, &j| (mr[i] - mx[i]).abs().total_cmp(&(mr[j] - mx[j]).abs()))
        .unwrap();
    for j in k.saturating_sub(4)..(k + 4).min(mr.len()) {
        println!(
            "t {:.5} F_n {:9.1} h_o {:.3e} μ_ref {:.5} μ {:.5} Δ {:.2e}",
            r.t[j],
            f[j],
            r.get(Output::HO)[j],
            mr[j],
            mx[j],
            mx[j] - mr[j]
        );
    }
}
