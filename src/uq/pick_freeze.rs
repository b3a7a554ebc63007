//! First-order and total Sobol indices from a pick-freeze design
//! (docs/adaptive.md, "Total Sobol indices"): N points A, N independent
//! points B, and for every input k the points AB_k (A with its k-th
//! coordinate taken from B), N·(d + 2) runs in all.
//!
//! With f centred on the mean of f(A) ∪ f(B) and V their variance:
//! - first order (Saltelli et al. 2010, their (b)):
//!   `S1_k = mean(f(B)·(f(AB_k) − f(A))) / V`;
//! - total (Jansen 1999): `ST_k = mean((f(A) − f(AB_k))²) / (2V)`.
//!
//! The intervals are a seeded bootstrap over the N rows (a row's A, B and
//! AB_k runs resampled together): the estimate ± z·(the resamples' standard
//! deviation). Every index is then clipped to [0, 1] and S1 to at most ST
//! (the estimators do not enforce either), and the first-order estimates of
//! a time scaled down where they sum above 1; [`PickFreezeSobol::clipped`]
//! counts the values moved, which the report states.
//!
//! Why by hand: no crate computes Sobol indices over many outputs at once;
//! the work is a few matrix products (resample weights × per-row terms).

use super::jacobi::Jacobi;
use super::sobol_sampling::{resample_weights, Z_95};
use crate::error::{Error, Result};
use nalgebra::DMatrix;
use rand::{RngCore, SeedableRng};
use rand_pcg::Pcg64;

/// Bootstrap resamples behind each interval.
pub const BOOTSTRAP: usize = 200;
/// The fewest rows N an estimate is made from: the bootstrap's coverage
/// is checked from here on (tests/integration/uq_sobol_total.rs), not below.
pub const MIN_ROWS: usize = 100;

/// Indices per input and time, `[dim][t]`, with their 95 % intervals.
#[derive(Debug, Clone, PartialEq)]
pub struct PickFreezeSobol {
    pub first: Vec<Vec<f64>>,
    pub first_ci: Vec<Vec<[f64; 2]>>,
    pub total: Vec<Vec<f64>>,
    pub total_ci: Vec<Vec<[f64; 2]>>,
    /// Estimates moved by the clipping to [0, 1], to S1 ≤ ST or to Σ S1 ≤ 1.
    pub clipped: usize,
}

/// The runs a design of N rows needs for `d` inputs: N·(d + 2).
pub fn runs_needed(rows: usize, d: usize) -> usize {
    rows * (d + 2)
}

/// The rows N a budget of `runs` buys for `d` inputs when the A runs are
/// already made (the study's direct runs): N·(d + 1) more runs.
pub fn rows_for_budget(runs: usize, d: usize) -> usize {
    runs / (d + 1)
}

/// The B points: N independent seeded points of the inputs' distributions
/// (a stream of their own, apart from the design's, the fresh points' and
/// the PDF's).
pub fn b_points(dims: &[Jacobi], rows: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = b_stream(seed);
    (0..rows).map(|_| b_row(dims, &mut rng)).collect()
}

/// B point `i` alone, as [`b_points`] gives it (the stream's draws before
/// it skipped), so that any worker can run any point of the design.
pub fn b_point(dims: &[Jacobi], i: usize, seed: u64) -> Vec<f64> {
    let mut rng = b_stream(seed);
    for _ in 0..i * dims.len() {
        rng.next_u64();
    }
    b_row(dims, &mut rng)
}

fn b_stream(seed: u64) -> Pcg64 {
    Pcg64::seed_from_u64(seed ^ 0x7069_636b_5f66_7265)
}

/// The next row of the B stream: one draw per input, through its inverse CDF.
fn b_row(dims: &[Jacobi], rng: &mut Pcg64) -> Vec<f64> {
    let tiny = 1.0 / (1u64 << 53) as f64;
    dims.iter()
        .map(|j| {
            let u = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
            j.inverse_cdf(u.clamp(tiny, 1.0 - tiny))
        })
        .collect()
}

/// The AB_k points, input k after input k − 1: row i of block k is A_i with
/// its k-th coordinate from B_i (N·d points).
pub fn ab_points(a: &[Vec<f64>], b: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let d = a.first().map_or(0, Vec::len);
    (0..d)
        .flat_map(|k| {
            a.iter().zip(b).map(move |(ra, rb)| {
                let mut p = ra.clone();
                p[k] = rb[k];
                p
            })
        })
        .collect()
}

/// The indices from the responses at A and B (N × T each) and at the AB
/// points (N·d × T, in [`ab_points`]' order), bootstrap seeded by `seed`.
pub fn pick_freeze_indices(
    y_a: &DMatrix<f64>,
    y_b: &DMatrix<f64>,
    y_ab: &DMatrix<f64>,
    seed: u64,
) -> Result<PickFreezeSobol> {
    let (n, t_len) = y_a.shape();
    if n < MIN_ROWS || y_b.shape() != (n, t_len) || y_ab.ncols() != t_len || y_ab.nrows() % n != 0 {
        return Err(Error::new(
            "runs",
            format!(
                "A {}×{}, B {}×{}, AB {}×{}: a pick-freeze estimate needs A and B alike with at least {MIN_ROWS} rows and AB a multiple of them",
                n,
                t_len,
                y_b.nrows(),
                y_b.ncols(),
                y_ab.nrows(),
                y_ab.ncols()
            ),
        ));
    }
    if y_a
        .iter()
        .chain(y_b.iter())
        .chain(y_ab.iter())
        .any(|v| !v.is_finite())
    {
        return Err(Error::new("output", "a response is not finite"));
    }
    let d = y_ab.nrows() / n;
    let w = resample_weights(n, BOOTSTRAP, seed ^ 0x7066_5f62_6f6f_7473);
    let nf = n as f64;
    // Centred per time on the mean of A ∪ B, so that a large offset does not
    // cancel in the products.
    let centre: Vec<f64> = (0..t_len)
        .map(|t| (y_a.column(t).sum() + y_b.column(t).sum()) / (2.0 * nf))
        .collect();
    let centred = |m: &DMatrix<f64>| DMatrix::from_fn(m.nrows(), t_len, |i, t| m[(i, t)] - centre[t]);
    let (a, b) = (centred(y_a), centred(y_b));
    // Per resample and time: Σ w (a + b), Σ w (a² + b²) for the variance.
    let s1 = &w * (&a + &b);
    let s2 = &w * (a.map(|v| v * v) + b.map(|v| v * v));
    let var = DMatrix::from_fn(w.nrows(), t_len, |r, t| {
        let m = s1[(r, t)] / (2.0 * nf);
        s2[(r, t)] / (2.0 * nf) - m * m
    });
    let mut out = PickFreezeSobol {
        first: vec![vec![0.0; t_len]; d],
        first_ci: vec![vec![[0.0; 2]; t_len]; d],
        total: vec![vec![0.0; t_len]; d],
        total_ci: vec![vec![[0.0; 2]; t_len]; d],
        clipped: 0,
    };
    for k in 0..d {
        let ab = centred(&y_ab.rows(k * n, n).into_owned());
        let diff = &ab - &a;
        let first_terms = b.component_mul(&diff);
        let total_terms = diff.map(|v| v * v);
        let vf = &w * first_terms;
        let vt = &w * total_terms;
        for t in 0..t_len {
            let est = |sums: &DMatrix<f64>, r: usize, half: f64| {
                let v = var[(r, t)];
                if v > 1e-24 * (centre[t] * centre[t] + v) {
                    half * sums[(r, t)] / nf / v
                } else {
                    0.0
                }
            };
            let f = interval((0..w.nrows()).map(|r| est(&vf, r, 1.0)).collect());
            let tt = interval((0..w.nrows()).map(|r| est(&vt, r, 0.5)).collect());
            let (f, tt, moved) = clip(f, tt);
            out.clipped += moved;
            out.first[k][t] = f.0;
            out.first_ci[k][t] = f.1;
            out.total[k][t] = tt.0;
            out.total_ci[k][t] = tt.1;
        }
    }
    for t in 0..t_len {
        out.clipped += cap_first_sum(&mut out, t);
    }
    Ok(out)
}

/// Σ_k S1_k ≤ 1 at time `t` (the first-order parts of the variance are
/// disjoint; the estimator does not enforce it): first-order estimates
/// whose sum exceeds 1 are scaled down to sum to 1, which keeps S1 ≤ ST, and
/// each interval still holds its estimate. Returns the estimates moved.
fn cap_first_sum(out: &mut PickFreezeSobol, t: usize) -> usize {
    let sum: f64 = out.first.iter().map(|row| row[t]).sum();
    if sum <= 1.0 {
        return 0;
    }
    let mut moved = 0;
    for k in 0..out.first.len() {
        let s = out.first[k][t] / sum;
        moved += usize::from(s != out.first[k][t]);
        out.first[k][t] = s;
        out.first_ci[k][t][0] = out.first_ci[k][t][0].min(s);
    }
    moved
}

/// (estimate, [estimate ± z·sd]) from the data's value (first) and the resamples'.
fn interval(v: Vec<f64>) -> (f64, [f64; 2]) {
    let s = v[0];
    let boots = (v.len() - 1) as f64;
    let m = v[1..].iter().sum::<f64>() / boots;
    let sd = (v[1..].iter().map(|x| (x - m).powi(2)).sum::<f64>() / (boots - 1.0)).sqrt();
    (s, [s - Z_95 * sd, s + Z_95 * sd])
}

type Est = (f64, [f64; 2]);

/// Both into [0, 1] and S1 ≤ ST (estimate and interval ends); the count of
/// estimates (not interval ends) this moved.
fn clip(first: Est, total: Est) -> (Est, Est, usize) {
    let unit = |(s, [lo, hi]): Est| (s.clamp(0.0, 1.0), [lo.clamp(0.0, 1.0), hi.clamp(0.0, 1.0)]);
    let (f, t) = (unit(first), unit(total));
    let mut moved = usize::from(f.0 != first.0) + usize::from(t.0 != total.0);
    let s1 = f.0.min(t.0);
    moved += usize::from(s1 != f.0);
    let f = (s1, [f.1[0].min(s1), f.1[1].min(t.1[1]).max(s1)]);
    (f, t, moved)
}
