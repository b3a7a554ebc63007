//! Criterion benchmarks of the engine's hot paths: the default deterministic
//! run with each integrator (Rodas5P, the default, and Dormand–Prince), the
//! right-hand side alone and the Jacobian Rodas5P takes each step.
//! `cargo run --release -- bench` prints the end-to-end figures.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use nalgebra::SMatrix;
use wheelrail::model::equations::{derivatives, jacobian};
use wheelrail::model::state::State;
use wheelrail::model::{simulate, Method, Model, SolverOptions};

fn default_run(c: &mut Criterion) {
    let model = Model::paper_default();
    let mut group = c.benchmark_group("model");
    group.sample_size(30);
    for &method in Method::ALL {
        let options = SolverOptions::for_method(method);
        let s = simulate(&model, &options).unwrap().stats;
        eprintln!(
            "default run, {}: {} steps, {} rejected, {} rhs evals, {} Jacobians, {} LUs",
            method.id(),
            s.steps,
            s.rejected,
            s.rhs_evals,
            s.jacobians,
            s.lu
        );
        group.bench_function(format!("default_run_4s_{}", method.id()), |b| {
            b.iter(|| simulate(black_box(&model), &options).unwrap())
        });
    }
    group.finish();
}

fn right_hand_side(c: &mut Criterion) {
    let model = Model::paper_default();
    let x = State([1e-3, 0.0, 4e-5, 1e-3, 3e-5, 1e-3, 1e-4, 1e-3, 1e-4, 1e-3]);
    let mut dx = [0.0; 10];
    c.bench_function("model/rhs", |b| {
        b.iter(|| {
            derivatives(black_box(&model), black_box(1.234), black_box(&x), &mut dx);
            dx[3]
        })
    });
}

fn jacobian_of_the_contact(c: &mut Criterion) {
    let model = Model::paper_default();
    let x = State([1e-3, 0.0, 4e-5, 1e-3, 3e-5, 1e-3, 1e-4, 1e-3, 1e-4, 1e-3]);
    let mut f0 = [0.0; 10];
    derivatives(&model, 1.234, &x, &mut f0);
    let mut jac = SMatrix::<f64, 10, 10>::zeros();
    let mut f_t = [0.0; 10];
    c.bench_function("model/jacobian", |b| {
        b.iter(|| {
            jacobian(
                black_box(&model),
                black_box(1.234),
                black_box(&x),
                &f0,
                &mut jac,
                &mut f_t,
            );
            jac[(5, 4)]
        })
    });
}

criterion_group!(benches, default_run, right_hand_side, jacobian_of_the_contact);
criterion_main!(benches);
