//! Rough cost of each piece of the right-hand side (ns per call), to see
//! where a step's time goes. `cargo run --release --example rhs_parts`.
use std::hint::black_box;
use std::time::Instant;
use wheelrail::model::contact_ellipse::contact_ellipse;
use wheelrail::model::equations::derivatives;
use wheelrail::model::excitation::roughness;
use wheelrail::model::geometry::rail_radius;
use wheelrail::model::hertz::hertz_stiffness;
use wheelrail::model::kalker::KalkerTable;
use wheelrail::model::state::State;
use wheelrail::model::Model;

fn time(name: &str, mut f: impl FnMut(f64) -> f64) {
    let n = 2_000_000;
    let mut best = f64::MAX;
    for _ in 0..5 {
        let start = Instant::now();
        let mut acc = 0.0;
        for i in 0..n {
            acc += f(1e-4 + i as f64 * 1e-13);
        }
        black_box(acc);
        best = best.min(start.elapsed().as_nanos() as f64 / n as f64);
    }
    println!("{name:<16} {best:6.1} ns");
}

fn main() {
    let model = Model::paper_default();
    let kalker = KalkerTable::for_poisson(0.3);
    let c = 2.0 * (1.0 - 0.09) / (std::f64::consts::PI * 2.1e11);
    time("rhs", |y| {
        let x = State([1e-3, 0.0, 4e-5, 1e-3, 3e-5, 1e-3, y, 1e-3, 1e-4, 1e-3]);
        let mut dx = [0.0; 10];
        derivatives(&model, 1.234 + y, &x, &mut dx);
        dx[3]
    });
    time("roughness", |t| roughness(20e-6, 40.0, 3.0 + t));
    time("rail_radius", rail_radius);
    time("hertz_stiffness", |y| hertz_stiffness(2.1e11, 0.46 - y, 7.259));
    time("contact_ellipse", |y| {
        contact_ellipse(7848.0 + y, 0.46, 7.259, y, c).a
    });
    time("kalker", |y| kalker.lookup(1.7e-3 + y, 9.9e-3).c23);
    libm_costs();
}

fn libm_costs() {
    time("acos", |x| libm::acos(0.88 + x));
    time("log", |x| libm::log(0.49 + x));
    time("exp", |x| libm::exp(-0.95 + x));
    time("cbrt", |x| libm::cbrt(4.4e-8 + x * 1e-9));
    time("sin small", |x| libm::sin(0.001 + x));
    time("cos small", |x| libm::cos(0.002 + x));
    time("pow", |x| libm::pow(0.49 + x, 1.35));
}
