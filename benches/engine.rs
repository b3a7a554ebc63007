//! Criterion benchmarks of the engine's hot paths: the default deterministic
//! run (integrator + right-hand side) and the right-hand side alone.
//! `cargo run --release -- bench` prints the end-to-end figures.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use wheelrail::model::equations::derivatives;
use wheelrail::model::state::State;
use wheelrail::model::{simulate, Model, SolverOptions};

fn default_run(c: &mut Criterion) {
    let model = Model::paper_default();
    let stats = simulate(&model, &SolverOptions::default()).unwrap().stats;
    eprintln!(
        "default run: {} steps, {} rejected, {} rhs evals",
        stats.steps, stats.rejected, stats.rhs_evals
    );
    let mut group = c.benchmark_group("model");
    group.sample_size(30);
    group.bench_function("default_run_4s", |b| {
        b.iter(|| simulate(black_box(&model), &SolverOptions::default()).unwrap())
    });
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

criterion_group!(benches, default_run, right_hand_side);
criterion_main!(benches);
