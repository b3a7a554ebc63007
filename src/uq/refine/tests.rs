//! The adaptive loop's tests (`super`, docs/adaptive.md "The loop"): the
//! state machine against the loop as first written, budgets, settling, and
//! one input's grid.

use super::*;
use crate::uq::design::{collocation_points, Scheme};

const TIMES: usize = 21;

/// The loop as it was written before [`Refiner`] (one function over a
/// batch runner), kept as the reference the state machine must equal.
fn reference_refine(
    dims: &[Jacobi],
    design: &[Vec<f64>],
    design_y: &DMatrix<f64>,
    opts: &RefineOptions,
    run: &mut RunBatch<'_>,
) -> Result<Refined> {
    let (sample_points, mut surrogates) = first_surrogates(dims, design, design_y, opts)?;
    let t_len = design_y.ncols();
    let samples = surrogate_samples(dims.len(), opts.samples);
    let all_times: Vec<usize> = (0..t_len).collect();
    let mut current: Vec<usize> = (0..surrogates.len()).collect();
    let fresh_seq = FreshPoints::new(dims, design.len(), opts.seed);
    let m = batch_size(opts.target, samples);
    let mut best_err = vec![f64::INFINITY; t_len];
    let mut source = vec![Source::Sampling; t_len];
    let mut hopeless = vec![0u8; t_len];
    let mut fresh_points: Vec<Vec<f64>> = Vec::new();
    let mut fresh = DMatrix::<f64>::zeros(0, t_len);
    let mut rounds = Vec::new();
    let mut settled = Vec::new();
    let mut pending: Vec<usize> = all_times.clone();
    while !pending.is_empty() && fresh_points.len() < opts.budget {
        let mut batch = m.min(opts.budget - fresh_points.len());
        if fresh_points.len() < sampling_runs(opts.target) {
            batch = batch.min(sampling_runs(opts.target) - fresh_points.len());
        }
        let pts = fresh_seq.take(fresh_points.len(), batch);
        let info = BatchInfo {
            planned: fresh_points.len() + batch,
            settled: {
                let left = pending.iter().filter(|&&t| hopeless[t] >= 2).count();
                left > 0 && (pending.len() - left) as f64 <= LIVE_SHARE * t_len as f64
            },
        };
        let y = run(&pts, info)?;
        if y.nrows() != batch || y.ncols() != t_len {
            return Err(Error::new(
                "runs",
                "a batch returned responses of the wrong shape",
            ));
        }
        let mut round_best = vec![f64::INFINITY; t_len];
        for &k in &current {
            let errs = surrogate_errors(&surrogates[k], &sample_points, &pts, &y, &pending, f64::INFINITY);
            for (&t, e) in pending.iter().zip(errs) {
                if e < best_err[t] {
                    best_err[t] = e;
                    source[t] = Source::Surrogate(k);
                }
                round_best[t] = round_best[t].min(e);
            }
        }
        if !current.is_empty() {
            let e_after = sampling_error(fresh_points.len() + batch);
            for &t in &pending {
                hopeless[t] = if round_best[t] >= HOPELESS.min(2.0 * e_after) {
                    hopeless[t] + 1
                } else {
                    0
                };
            }
        }
        settled.push(info.settled);
        fresh = stack(&fresh, &y);
        fresh_points.extend(pts);
        rounds.push(batch);
        let e_samp = sampling_error(fresh_points.len());
        for t in 0..t_len {
            if e_samp < best_err[t] {
                best_err[t] = e_samp;
                source[t] = Source::Sampling;
            }
        }
        pending.retain(|&t| best_err[t] > opts.target);
        if pending.is_empty() || fresh_points.len() >= opts.budget {
            break;
        }
        let refit: Vec<usize> = pending.iter().copied().filter(|&t| hopeless[t] < 2).collect();
        current = if refit.is_empty() {
            Vec::new()
        } else {
            let mut train = design.to_vec();
            train.extend(fresh_points.iter().cloned());
            let y_train = stack(design_y, &fresh);
            let order = richer_order(dims.len(), opts.order, rounds.len() + 1, train.len());
            surrogates.push(sparse_surrogate(dims, order, &train, &y_train, &refit)?);
            vec![surrogates.len() - 1]
        };
    }
    let pdf_error = best_err.iter().map(|e| e.min(1.0)).collect();
    Ok(Refined {
        surrogates,
        source,
        pdf_error,
        fresh_points,
        fresh,
        sample_points,
        rounds,
        settled,
        grid: 0,
        grid_y: DMatrix::zeros(0, t_len),
    })
}

/// sin(ω t (1 + δ ζ)): smooth early, a phase spread over ζ late, so the
/// loop validates, refits and ends up sampling some times (several rounds).
fn response(z: f64, k: usize) -> f64 {
    let t = 4.0 * k as f64 / (TIMES - 1) as f64;
    (2.0 * std::f64::consts::PI * 1.5 * t * (1.0 + 0.5 * z)).sin()
}

fn setup(budget: usize) -> (Vec<Jacobi>, Vec<Vec<f64>>, DMatrix<f64>, RefineOptions) {
    setup_of(response, budget, false)
}

/// One input under Beta(2, 2), a design of 15 Hammersley points and `f(ζ, k)`
/// on it at 21 times, with the grid on or off.
fn setup_of(
    f: fn(f64, usize) -> f64,
    budget: usize,
    grid: bool,
) -> (Vec<Jacobi>, Vec<Vec<f64>>, DMatrix<f64>, RefineOptions) {
    let dims = vec![Jacobi::new(1.0, 1.0).unwrap()];
    let design = collocation_points(Scheme::Hammersley, &dims, 15, 4, 0).unwrap();
    let y = DMatrix::from_fn(15, TIMES, |i, k| f(design[i][0], k));
    let opts = RefineOptions {
        target: 0.05,
        budget,
        samples: 5000,
        seed: 3,
        order: 4,
        grid,
    };
    (dims, design, y, opts)
}

fn runner() -> impl FnMut(&[Vec<f64>], BatchInfo) -> Result<DMatrix<f64>> {
    |pts: &[Vec<f64>], _| Ok(DMatrix::from_fn(pts.len(), TIMES, |i, k| response(pts[i][0], k)))
}

fn info(r: &Refiner, planned: usize) -> BatchInfo {
    BatchInfo {
        planned,
        settled: r.settled(),
    }
}

fn assert_same(a: &Refined, b: &Refined) {
    assert_eq!(a.source, b.source);
    assert_eq!(a.pdf_error, b.pdf_error);
    assert_eq!(a.rounds, b.rounds);
    assert_eq!(a.settled, b.settled);
    assert_eq!(a.fresh_points, b.fresh_points);
    assert_eq!(a.fresh, b.fresh);
    assert_eq!(a.sample_points, b.sample_points);
    assert_eq!(a.surrogates.len(), b.surrogates.len());
    for (s, r) in a.surrogates.iter().zip(&b.surrogates) {
        assert_eq!(s.coef, r.coef);
        assert_eq!(s.fitted_on, r.fitted_on);
        assert_eq!(s.basis.size(), r.basis.size());
    }
}

#[test]
fn the_state_machine_gives_the_old_loops_result() {
    let (dims, design, y, opts) = setup(600);
    let want = reference_refine(&dims, &design, &y, &opts, &mut runner()).unwrap();
    assert!(
        want.rounds.len() >= 3,
        "rounds {:?}: the case should refine",
        want.rounds
    );
    assert!(want.source.contains(&Source::Sampling) && want.source.contains(&Source::Surrogate(0)));
    let got = refine(&dims, &design, &y, &opts, &mut runner()).unwrap();
    assert_same(&got, &want);
}

#[test]
fn a_snapshot_after_a_round_is_the_loop_stopped_by_its_budget_there() {
    let (dims, design, y, opts) = setup(600);
    let mut r = Refiner::new(&dims, &design, &y, &opts).unwrap();
    let before = r.snapshot();
    assert!(before.source.iter().all(|s| *s == Source::Surrogate(0)));
    assert!(before.pdf_error.iter().all(|&e| e == 1.0));
    assert_eq!(r.max_error(), 1.0);
    let mut run = runner();
    let mut spent = 0;
    for _ in 0..2 {
        let (start, count) = r.next_batch().unwrap().expect("a batch");
        assert_eq!(start, spent);
        r.feed(&run(&r.points(start, count), info(&r, start + count)).unwrap())
            .unwrap();
        spent += count;
        let stopped = reference_refine(
            &dims,
            &design,
            &y,
            &RefineOptions {
                budget: spent,
                ..opts.clone()
            },
            &mut runner(),
        )
        .unwrap();
        assert_same(&r.snapshot(), &stopped);
        assert!(r.max_error() > 0.0 && r.max_error() <= 1.0);
    }
}

#[test]
fn a_batch_of_the_wrong_shape_is_refused_naming_runs() {
    let (dims, design, y, opts) = setup(100);
    let mut r = Refiner::new(&dims, &design, &y, &opts).unwrap();
    let e = r.feed(&DMatrix::zeros(3, TIMES + 1)).unwrap_err();
    assert_eq!(e.field, "runs");
    let e = r.feed(&DMatrix::zeros(101, TIMES)).unwrap_err();
    assert_eq!(e.field, "runs");
    let e = Refiner::new(&dims, &design, &y, &RefineOptions { target: 1.0, ..opts }).unwrap_err();
    assert_eq!(e.field, "target_error");
}

#[test]
fn the_last_batch_is_what_the_direct_runs_need_for_the_target() {
    assert_eq!(sampling_runs(0.05), 738);
    for target in [0.01, 0.05, 0.1, 0.2, 0.5] {
        let n = sampling_runs(target);
        assert!(
            sampling_error(n) <= target && sampling_error(n - 1) > target,
            "{target}"
        );
    }
    // At 0.2 a batch has 28 runs and the direct runs need 47: the second
    // batch is the 19 that remain, and it ends the loop within the target.
    let (dims, design, y, opts) = setup(600);
    let opts = RefineOptions { target: 0.2, ..opts };
    let m = batch_size(0.2, opts.samples);
    let need = sampling_runs(0.2);
    assert!(m < need && need < 2 * m, "m {m}, need {need}");
    let r = refine(&dims, &design, &y, &opts, &mut runner()).unwrap();
    assert_eq!(r.rounds, vec![m, need - m]);
    assert!(r.source.contains(&Source::Sampling));
    assert!(r.pdf_error.iter().all(|&e| e <= 0.2), "{:?}", r.pdf_error);
    assert_same(
        &r,
        &reference_refine(&dims, &design, &y, &opts, &mut runner()).unwrap(),
    );
}

#[test]
fn a_time_left_to_sampling_is_not_fitted_again() {
    let (dims, design, y, opts) = setup(600);
    let mut r = Refiner::new(&dims, &design, &y, &opts).unwrap();
    let mut run = runner();
    let mut left = 0;
    while let Some((start, count)) = r.next_batch().unwrap() {
        // `next_batch` fitted the surrogate this batch checks, if any
        let given_up: Vec<usize> = r
            .pending
            .iter()
            .copied()
            .filter(|&t| r.hopeless[t] >= 2)
            .collect();
        for &k in &r.current {
            for &t in &given_up {
                assert!(
                    r.surrogates[k].coef.column(t).iter().all(|&c| c == 0.0),
                    "time {t}"
                );
            }
        }
        left = left.max(given_up.len());
        r.feed(&run(&r.points(start, count), info(&r, start + count)).unwrap())
            .unwrap();
    }
    assert!(left > 0, "the case should leave some time to sampling");
    // hopeless: ½, or twice what the direct runs state after the batch
    assert_eq!(hopeless_from(sampling_error(129)), 2.0 * sampling_error(129));
    assert_eq!(hopeless_from(sampling_error(5)), HOPELESS);
}

/// The loop driven by hand, the runs of its settled batches perturbed by
/// `shift` (as a looser integrator would); the refiner at the end.
fn drive(shift: f64) -> Refiner {
    let (dims, design, y, opts) = setup(600);
    let mut r = Refiner::new(&dims, &design, &y, &opts).unwrap();
    let mut seen = Vec::new();
    loop {
        // known before `next_batch` refits, and the same after it
        let settled = r.settled();
        let Some((start, count)) = r.next_batch().unwrap() else {
            break;
        };
        assert_eq!(r.settled(), settled);
        seen.push(settled);
        let pts = r.points(start, count);
        let s = if settled { shift } else { 0.0 };
        let y = DMatrix::from_fn(count, TIMES, |i, k| {
            response(pts[i][0], k) + s * ((start + i) as f64).sin()
        });
        r.feed(&y).unwrap();
    }
    assert!(!seen[0] && seen.contains(&true), "{seen:?}");
    assert!(
        seen.windows(2).all(|w| !w[0] || w[1]),
        "once settled, settled: {seen:?}"
    );
    assert_eq!(r.settled, seen);
    r
}

#[test]
fn a_settled_loop_runs_on_to_the_same_count_whatever_its_runs_say() {
    // From the settled batch on, the runs (perturbed here, as by a looser
    // integrator) move no round and no stated error at a time left to
    // sampling; they may move only the source of a time still validated.
    let exact = drive(0.0);
    let loose = drive(1e-3);
    assert_eq!(exact.rounds, loose.rounds);
    assert_ne!(exact.fresh, loose.fresh);
    let left: Vec<usize> = (0..TIMES).filter(|&t| exact.hopeless[t] >= 2).collect();
    assert!(!left.is_empty());
    for &t in &left {
        assert!(loose.hopeless[t] >= 2, "time {t}");
        assert_eq!(exact.source[t], Source::Sampling, "time {t}");
        assert_eq!(loose.source[t], Source::Sampling, "time {t}");
        assert_eq!(exact.best_err[t], loose.best_err[t], "time {t}");
    }
    // (the budget, 600, ends this case before the direct runs reach 0.05)
    let e_samp = sampling_error(loose.fresh_points.len());
    assert!(
        loose.best_err.iter().all(|&e| e <= e_samp),
        "{:?}",
        loose.best_err
    );
}

/// The loop with the grid on over `f` ([`setup_of`]).
fn grid_loop(f: fn(f64, usize) -> f64, budget: usize) -> (Jacobi, Refined) {
    let (dims, design, y, opts) = setup_of(f, budget, true);
    let mut run =
        |pts: &[Vec<f64>], _: BatchInfo| Ok(DMatrix::from_fn(pts.len(), TIMES, |i, k| f(pts[i][0], k)));
    (dims[0], refine(&dims, &design, &y, &opts, &mut run).unwrap())
}

#[test]
fn a_smooth_response_of_one_input_is_certified_by_the_grid_in_fewer_runs_than_dkw() {
    // y = ζ + c_k: monotone at every time, its distribution the input's
    // own law shifted, F(y) = F_ζ(y − c_k), a closed form
    let f = |z: f64, k: usize| z + 0.1 * k as f64;
    let (dim, r) = grid_loop(f, 1000);
    // the design is the midpoint grid of 15: 30 fresh runs refine it to 45
    assert_eq!(r.rounds, vec![30], "one batch: the grid's 30 new runs");
    assert_eq!(r.grid, 30);
    assert!(r.fresh_runs() < sampling_runs(0.05) / 9);
    assert!(r.source.iter().all(|s| *s == Source::Grid), "{:?}", r.source);
    for k in 0..TIMES {
        let stated = r.pdf_error[k];
        // a monotone response: one crossing and the two ends
        assert_eq!(stated, 3.0 / 90.0, "time {k}");
        let shown = r.reported_values(k);
        assert_eq!(shown.len(), 45);
        let true_ks =
            crate::uq::test_support::ks_to(&shown, |y: f64| dim.cdf((y - 0.1 * k as f64).clamp(-1.0, 1.0)));
        assert!(
            stated >= true_ks,
            "time {k}: stated {stated} below the true {true_ks}"
        );
    }
}

#[test]
fn an_aliased_response_falls_back_to_the_halton_runs_honestly() {
    // sin(300ζ): ≈ 95 periods, aliased on 45 points; no polynomial of
    // the refinements' orders follows it either
    let f = |z: f64, k: usize| (300.0 * z + k as f64).sin();
    let (_, r) = grid_loop(f, 1000);
    assert_eq!(r.rounds[0], 30);
    assert!(!r.source.contains(&Source::Grid), "{:?}", r.source);
    assert!(r.source.iter().all(|s| *s == Source::Sampling), "{:?}", r.source);
    // the direct runs' DKW counts the Halton runs only, up to the target's
    assert_eq!(r.direct_runs(), sampling_runs(0.05));
    assert_eq!(r.fresh_runs(), 30 + sampling_runs(0.05));
    assert!(r
        .pdf_error
        .iter()
        .all(|&e| e == sampling_error(sampling_runs(0.05))));
    assert_eq!(r.reported_values(0).len(), sampling_runs(0.05));
}

#[test]
fn the_grid_is_a_function_of_the_options_and_comes_first() {
    let (dims, design, _, opts) = setup(1000);
    let on = RefineOptions {
        grid: true,
        ..opts.clone()
    };
    let runs = |o: &RefineOptions, design: &[Vec<f64>]| grid_plan(&dims, design, o).map(|g| g.runs);
    assert_eq!(runs(&opts, &design), None);
    // on the design's 15 midpoints: 45 for 0.05 (30 fresh runs)
    assert_eq!(runs(&on, &design), Some(30));
    // cheaper from one point: 243 for 0.01 (not 405 − 15), 27 for 0.1 (not 45 − 15)
    assert_eq!(
        runs(
            &RefineOptions {
                target: 0.01,
                ..on.clone()
            },
            &design
        ),
        Some(243)
    );
    assert_eq!(
        runs(
            &RefineOptions {
                target: 0.1,
                ..on.clone()
            },
            &design
        ),
        Some(27)
    );
    assert_eq!(
        runs(
            &RefineOptions {
                budget: 29,
                ..on.clone()
            },
            &design
        ),
        None
    );
    assert_eq!(
        runs(
            &RefineOptions {
                budget: 20,
                ..on.clone()
            },
            &design
        ),
        None
    );
    // a design that is no midpoint grid: the grid from one point
    let moved: Vec<Vec<f64>> = design.iter().map(|z| vec![z[0] * 0.99]).collect();
    assert_eq!(runs(&on, &moved), Some(81));
    assert_eq!(grid_plan(&[dims[0], dims[0]], &design, &on), None);
    let seq = fresh_sequence(&dims, &design, &on);
    let halton = fresh_sequence(&dims, &design, &opts);
    assert_eq!(seq.take(30, 40), halton.take(0, 40));
    assert_eq!(seq.take(0, 1)[0][0], dims[0].inverse_cdf(0.5 / 45.0));
}

#[test]
fn a_grid_batch_cut_short_states_nothing_and_the_rest_completes_it() {
    let (dims, design, y, opts) = setup(1000);
    let opts = RefineOptions { grid: true, ..opts };
    let mut r = Refiner::new(&dims, &design, &y, &opts).unwrap();
    let mut run = runner();
    assert_eq!(r.next_batch().unwrap(), Some((0, 30)));
    r.feed(&run(&r.points(0, 13), info(&r, 13)).unwrap()).unwrap();
    let snap = r.snapshot();
    assert!(snap.pdf_error.iter().all(|&e| e == 1.0));
    assert!(snap.source.iter().all(|s| *s == Source::Surrogate(0)));
    assert_eq!(r.next_batch().unwrap(), Some((13, 17)));
    r.feed(&run(&r.points(13, 17), info(&r, 30)).unwrap()).unwrap();
    // sin(ω t (1 + ζ/2)) is 0 at t = 0 and turns less early than late:
    // the grid states an error at some times, the first among them; the
    // others still show the first surrogate, unvalidated
    let snap = r.snapshot();
    assert_eq!(snap.source[0], Source::Grid, "{:?}", snap.source);
    for t in 0..TIMES {
        if snap.source[t] == Source::Grid {
            assert!(snap.pdf_error[t] < 1.0, "time {t}");
        } else {
            assert_eq!(snap.pdf_error[t], 1.0, "time {t}");
        }
    }
}
