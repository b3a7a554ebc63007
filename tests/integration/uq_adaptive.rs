//! The adaptive loop on responses whose distribution at every "time" is
//! known: its stated KS error must bound the true one (at ≥ ~95 % of the
//! times), a smooth response must stay with the surrogate, and one whose
//! phase moves with ζ (like the sleeper passing) must fall back to sampling.
#![cfg(not(target_arch = "wasm32"))]

use nalgebra::DMatrix;
use wheelrail::uq::compare::ks_statistic;
use wheelrail::uq::design::{collocation_points, Scheme};
use wheelrail::uq::jacobi::Jacobi;
use wheelrail::uq::refine::{batch_size, refine, BatchInfo, RefineOptions, Refined, Source};

const TIMES: usize = 41;

fn time(k: usize) -> f64 {
    4.0 * k as f64 / (TIMES - 1) as f64
}

/// 200 000 stratified quantiles of ζ: f on them is the truth (exact to ~1e-5 in KS).
fn grid(dim: &Jacobi) -> Vec<f64> {
    let m = 200_000;
    (0..m)
        .map(|j| dim.inverse_cdf((j as f64 + 0.5) / m as f64))
        .collect()
}

fn study(f: &dyn Fn(f64, f64) -> f64, budget: usize) -> (Jacobi, Refined, usize) {
    let dim = Jacobi::new(1.0, 1.0).unwrap();
    let dims = vec![dim];
    let design = collocation_points(Scheme::Hammersley, &dims, 15, 4, 0).unwrap();
    let y = DMatrix::from_fn(15, TIMES, |i, k| f(design[i][0], time(k)));
    let opts = RefineOptions {
        target: 0.05,
        budget,
        samples: 5000,
        seed: 1,
        order: 4,
        grid: false,
    };
    let mut run = |pts: &[Vec<f64>], _: BatchInfo| -> wheelrail::error::Result<DMatrix<f64>> {
        Ok(DMatrix::from_fn(pts.len(), TIMES, |i, k| f(pts[i][0], time(k))))
    };
    let r = refine(&dims, &design, &y, &opts, &mut run).unwrap();
    (dim, r, 15)
}

/// Times where the stated error is below the true KS distance.
fn misses(dim: &Jacobi, f: &dyn Fn(f64, f64) -> f64, r: &Refined) -> Vec<(usize, f64, f64)> {
    let zeta = grid(dim);
    (0..TIMES)
        .filter_map(|k| {
            let truth: Vec<f64> = zeta.iter().map(|&z| f(z, time(k))).collect();
            let ks = ks_statistic(&r.reported_values(k), &truth);
            (r.pdf_error[k] < ks).then_some((k, r.pdf_error[k], ks))
        })
        .collect()
}

#[test]
fn a_smooth_response_stays_with_the_surrogate_and_adds_only_the_validation_runs() {
    let f = |z: f64, t: f64| {
        1.0 + 0.3 * t * z + 0.2 * (z * z - 0.2) * t.sin() - 0.05 * t * z.powi(3) + 1e-5 * t * (3.0 * z).sin()
    };
    let (dim, r, _) = study(&f, 1000);
    assert!(r.source.iter().all(|s| *s != Source::Sampling), "{:?}", r.source);
    assert_eq!(r.rounds, vec![batch_size(0.05, 5000)]);
    assert!(r.fresh_runs() < 150, "{} validation runs", r.fresh_runs());
    // t = 0: f is the constant 1 there, its error is the validation's share only.
    assert!(r.pdf_error.iter().all(|&e| e <= 0.05), "{:?}", r.pdf_error);
    let m = misses(&dim, &f, &r);
    assert!(m.len() <= TIMES / 20, "stated error below the true KS at {m:?}");
}

#[test]
fn a_response_whose_phase_moves_with_zeta_is_sampled_where_no_surrogate_holds() {
    // sin(ω t (1 + δ ζ)): at t = 4 the phase spans 2π·5·4·0.5·2 ≈ 126 rad across ζ.
    let f = |z: f64, t: f64| (2.0 * std::f64::consts::PI * 5.0 * t * (1.0 + 0.5 * z)).sin();
    let (dim, r, _) = study(&f, 1000);
    assert_eq!(r.source[TIMES - 1], Source::Sampling);
    assert!(
        r.source[0] != Source::Sampling,
        "t = 0 is a constant: the surrogate holds"
    );
    let sampled = r.source.iter().filter(|s| **s == Source::Sampling).count();
    assert!(sampled >= TIMES / 2, "{sampled} sampled times");
    // ≈ 738 direct runs reach 0.05 by DKW; the budget allows it.
    assert!(
        r.fresh_runs() >= 738 && r.fresh_runs() <= 1000,
        "{}",
        r.fresh_runs()
    );
    assert!(r.pdf_error.iter().all(|&e| e <= 0.05), "{:?}", r.pdf_error);
    let m = misses(&dim, &f, &r);
    assert!(m.len() <= TIMES / 20, "stated error below the true KS at {m:?}");
}

#[test]
fn a_budget_too_small_for_the_target_is_stated_not_hidden() {
    let f = |z: f64, t: f64| (2.0 * std::f64::consts::PI * 5.0 * t * (1.0 + 0.5 * z)).sin();
    let (dim, r, _) = study(&f, 200);
    assert_eq!(r.fresh_runs(), 200);
    assert!(r.pdf_error[TIMES - 1] > 0.05, "200 runs cannot certify 0.05 here");
    let m = misses(&dim, &f, &r);
    assert!(m.len() <= TIMES / 20, "stated error below the true KS at {m:?}");
}
