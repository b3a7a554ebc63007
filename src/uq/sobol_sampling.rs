//! First-order Sobol indices from given data: the direct runs an adaptive
//! study has already made, at the times where no surrogate validates
//! (docs/adaptive.md). No run is added: the budget is the budget.
//!
//! S1_k = Var(E[Y | ζ_k]) / Var(Y). Sorted by ζ_k, the n runs fall into M
//! bins of equal count (M ≈ √n); the spread of the bin means estimates the
//! numerator (the "given data" or conditional-variance estimator of
//! Plischke 2010 and Strong & Oakley 2012). Binning alone is biased upward by
//! the noise in the bin means, E[SSB] = n·Var(E[Y | bin]) + (M − 1)·σ²_within,
//! so the within-bin mean square is taken off as in a one-way ANOVA:
//!
//! `S1 = (SSB − (M − 1)/(n − M) · SSW) / SST`, clamped to [0, 1].
//!
//! What is left is the bin's own smoothing (E[Y | ζ_k] varying inside a
//! bin), small against the sampling spread at these n. At the study's
//! quasi-random fresh points the bin means are less noisy than at
//! independent ones, so there the correction takes off a little too much:
//! on Ishigami's function (indices known in closed form) at 740 runs the
//! estimates come out ≈ 0.02 low, at independent points unbiased to about
//! that, both well inside the intervals. Low rather than high also keeps
//! Σ S1 ≤ 1.
//!
//! The interval is a seeded bootstrap over the runs ([`BOOTSTRAP`]
//! resamples, the same for every time, the bins kept from the data): the
//! estimate ± z·(the resamples' standard deviation), clipped to [0, 1]. The
//! spread rather than the resamples' percentiles, because a resample holds
//! only about 63 % of the runs, which shifts its estimate more than its
//! spread.
//!
//! Total indices need a pick-freeze design (`pick_freeze`, (d + 1)·n more
//! runs) or a validated surrogate (`sobol_total`); not estimated here.
//!
//! Why by hand: no crate computes given-data Sobol indices. The work is
//! matrix products: per input and bin, the resamples' weights of its runs
//! times their responses, (R × n_b)·(n_b × T).

use crate::error::{Error, Result};
use nalgebra::DMatrix;
use rand::{RngCore, SeedableRng};
use rand_pcg::Pcg64;

/// Bootstrap resamples behind each interval.
pub const BOOTSTRAP: usize = 100;
/// The intervals' two-sided normal quantile (95 %).
pub const Z_95: f64 = 1.959_963_984_540_054;
/// The fewest runs an estimate is made from (two bins of five).
pub const MIN_RUNS: usize = 10;

/// First-order indices per input and time, `[dim][t]`, with their intervals.
#[derive(Debug, Clone, PartialEq)]
pub struct GivenDataSobol {
    pub first: Vec<Vec<f64>>,
    /// The interval [lo, hi] around `first`, within [0, 1].
    pub lo: Vec<Vec<f64>>,
    pub hi: Vec<Vec<f64>>,
}

/// First-order indices of the responses `y` (n runs × T times) at the runs'
/// input points `points` (n, each with one ζ per input), with bootstrap
/// intervals from a generator seeded by `seed`.
pub fn first_order_given_data(points: &[Vec<f64>], y: &DMatrix<f64>, seed: u64) -> Result<GivenDataSobol> {
    let n = points.len();
    if n < MIN_RUNS || y.nrows() != n {
        return Err(Error::new(
            "runs",
            format!(
                "{} responses at {n} points: a given-data Sobol estimate needs them equal and at least {MIN_RUNS}",
                y.nrows()
            ),
        ));
    }
    let d = points[0].len();
    if points
        .iter()
        .any(|p| p.len() != d || p.iter().any(|z| !z.is_finite()))
        || d == 0
    {
        return Err(Error::new(
            "points",
            "every point needs the same finite coordinates",
        ));
    }
    if y.iter().any(|v| !v.is_finite()) {
        return Err(Error::new("output", "a response is not finite"));
    }
    let weights = resample_weights(n, BOOTSTRAP, seed ^ 0x736f_626f_6c5f_6264);
    // Centred on each time's mean: the sums of squares then do not cancel
    // for an output with a large offset (F_n ~ 1e5 N).
    let mut yc = y.clone();
    let mut flat = vec![false; y.ncols()];
    for (mut col, flat) in yc.column_iter_mut().zip(flat.iter_mut()) {
        let mean = col.mean();
        col.add_scalar_mut(-mean);
        let ss = col.norm_squared();
        // Constant to round-off (std below 1e-12 of the RMS): no variance to share.
        *flat = ss <= 1e-24 * (mean * mean * n as f64 + ss);
    }
    let sq = yc.map(|v| v * v);
    let sums = Sums {
        n: n as f64,
        tot_s: &weights * &yc,
        tot_q: &weights * &sq,
        weights: &weights,
        yc: &yc,
    };
    let bins = bin_count(n);
    let one = |k: usize| sums.estimates(&input_bins(points, k, bins));
    #[cfg(all(feature = "parallel", not(target_arch = "wasm32")))]
    let est: Vec<DMatrix<f64>> = {
        use rayon::prelude::*;
        (0..d).into_par_iter().map(one).collect()
    };
    #[cfg(not(all(feature = "parallel", not(target_arch = "wasm32"))))]
    let est: Vec<DMatrix<f64>> = (0..d).map(one).collect();
    let t_len = y.ncols();
    let mut out = GivenDataSobol {
        first: vec![vec![0.0; t_len]; d],
        lo: vec![vec![0.0; t_len]; d],
        hi: vec![vec![0.0; t_len]; d],
    };
    let boots = BOOTSTRAP as f64;
    for (k, e) in est.iter().enumerate() {
        for t in (0..t_len).filter(|&t| !flat[t]) {
            let s1 = e[(0, t)];
            let m = (1..=BOOTSTRAP).map(|r| e[(r, t)]).sum::<f64>() / boots;
            let var = (1..=BOOTSTRAP).map(|r| (e[(r, t)] - m).powi(2)).sum::<f64>() / (boots - 1.0);
            let half = Z_95 * var.sqrt();
            out.first[k][t] = s1;
            out.lo[k][t] = (s1 - half).max(0.0);
            out.hi[k][t] = (s1 + half).min(1.0);
        }
    }
    Ok(out)
}

/// M ≈ √n bins, at least two, each of at least five runs.
fn bin_count(n: usize) -> usize {
    ((n as f64).sqrt().round() as usize).clamp(2, n / 5)
}

/// The runs of each bin of input `k`: in ascending ζ_k (ties by index), M
/// runs of equal count (± 1). The resamples keep these bins.
fn input_bins(points: &[Vec<f64>], k: usize, bins: usize) -> Vec<Vec<usize>> {
    let n = points.len();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| points[a][k].total_cmp(&points[b][k]).then(a.cmp(&b)));
    let mut out = vec![Vec::new(); bins];
    for (pos, i) in order.into_iter().enumerate() {
        out[pos * bins / n].push(i);
    }
    out
}

/// The multiplicity of every run (R × n, R = 1 + `resamples`): row 0 the
/// data (all 1), then one row per resample with replacement, drawn from the
/// stream `seed` (each caller salts its own, apart from the design's, the
/// fresh points' and the PDF's). Also the pick-freeze design's bootstrap.
pub(super) fn resample_weights(n: usize, resamples: usize, seed: u64) -> DMatrix<f64> {
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut w = DMatrix::zeros(1 + resamples, n);
    w.row_mut(0).fill(1.0);
    for r in 1..=resamples {
        for _ in 0..n {
            // Lemire's multiply-shift from a u64: the same index on every
            // platform (a usize range would sample differently on wasm32).
            let i = ((u128::from(rng.next_u64()) * n as u128) >> 64) as usize;
            w[(r, i)] += 1.0;
        }
    }
    w
}

/// What every input's estimate shares: the weighted totals per resample
/// and time (R × T), as matrix products.
struct Sums<'a> {
    n: f64,
    weights: &'a DMatrix<f64>,
    /// The responses centred per time (n × T).
    yc: &'a DMatrix<f64>,
    /// Σ w y and Σ w y² per resample and time.
    tot_s: DMatrix<f64>,
    tot_q: DMatrix<f64>,
}

impl Sums<'_> {
    /// The estimate per resample and time (R × T) for an input's bins: each
    /// bin's weighted sums are one product (R × n_b)·(n_b × T).
    fn estimates(&self, bins: &[Vec<usize>]) -> DMatrix<f64> {
        let (r_len, t_len) = self.tot_s.shape();
        let mut ssb = DMatrix::<f64>::zeros(r_len, t_len);
        let mut used = vec![0usize; r_len];
        for runs in bins {
            let w = self.weights.select_columns(runs);
            let s = &w * self.yc.select_rows(runs);
            let count: Vec<f64> = w.row_iter().map(|row| row.sum()).collect();
            for (u, &c) in used.iter_mut().zip(&count) {
                *u += usize::from(c > 0.0);
            }
            // An empty bin of a resample has sums 0: it adds 0.
            let inv: Vec<f64> = count
                .iter()
                .map(|&c| if c > 0.0 { 1.0 / c } else { 0.0 })
                .collect();
            for (mut acc, col) in ssb.column_iter_mut().zip(s.column_iter()) {
                for ((a, &v), &i) in acc.iter_mut().zip(col.iter()).zip(&inv) {
                    *a += v * v * i;
                }
            }
        }
        DMatrix::from_fn(r_len, t_len, |r, t| {
            let grand = self.tot_s[(r, t)] * self.tot_s[(r, t)] / self.n;
            let sst = self.tot_q[(r, t)] - grand;
            let between = ssb[(r, t)] - grand;
            let within = (sst - between).max(0.0);
            let m = used[r] as f64;
            let shrink = (m - 1.0) / (self.n - m);
            if sst > 0.0 {
                ((between - shrink * within) / sst).clamp(0.0, 1.0)
            } else {
                0.0
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::uq::fresh_points::FreshPoints;
    use crate::uq::jacobi::Jacobi;
    use crate::uq::test_support::lcg;

    /// Ishigami's function at ζ ∈ [−1, 1]³ (x = πζ), a = 7, b = 0.1.
    fn ishigami(z: &[f64]) -> f64 {
        let x: Vec<f64> = z.iter().map(|v| std::f64::consts::PI * v).collect();
        x[0].sin() + 7.0 * x[1].sin().powi(2) + 0.1 * x[2].powi(4) * x[0].sin()
    }

    /// The closed form: S1 = (V1, V2, 0)/V with V1 = (1 + bπ⁴/5)²/2, V2 = a²/8,
    /// V13 = b²π⁸(1/18 − 1/50), V = V1 + V2 + V13 (Sobol & Levitan 1999).
    fn ishigami_first() -> [f64; 3] {
        let (a, b, pi4) = (7.0f64, 0.1f64, std::f64::consts::PI.powi(4));
        let v1 = 0.5 * (1.0 + b * pi4 / 5.0).powi(2);
        let v2 = a * a / 8.0;
        let v13 = b * b * pi4 * pi4 * (1.0 / 18.0 - 1.0 / 50.0);
        let v = v1 + v2 + v13;
        [v1 / v, v2 / v, 0.0]
    }

    /// n runs at the study's fresh points (a shifted Halton sequence) or,
    /// `iid`, at independent uniform points.
    fn runs(n: usize, seed: u64, iid: bool) -> (Vec<Vec<f64>>, DMatrix<f64>) {
        let dims = vec![Jacobi::uniform(); 3];
        let pts: Vec<Vec<f64>> = if iid {
            lcg(3 * n, seed)
                .chunks(3)
                .map(|u| u.iter().map(|v| 2.0 * v - 1.0).collect())
                .collect()
        } else {
            FreshPoints::new(&dims, 0, seed).take(0, n)
        };
        // Two "times": Ishigami, and it scaled and shifted (same indices).
        let y = DMatrix::from_fn(n, 2, |i, t| {
            let v = ishigami(&pts[i]);
            if t == 0 {
                v
            } else {
                1e5 + 3.0 * v
            }
        });
        (pts, y)
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn the_closed_form_is_the_literatures() {
        let s = ishigami_first();
        assert!(
            (s[0] - 0.3139).abs() < 1e-4 && (s[1] - 0.4424).abs() < 1e-4,
            "{s:?}"
        );
    }

    /// 740 runs, about what a study samples for 0.05; at the study's
    /// quasi-random points the estimate is pessimistic by ≈ 0.02 (their bin
    /// means are less noisy than the correction assumes), at independent
    /// points unbiased to about that; both within the intervals.
    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn ishigami_within_its_intervals() {
        for iid in [false, true] {
            within_intervals(iid);
        }
    }

    fn within_intervals(iid: bool) {
        let truth = ishigami_first();
        let (mut covered, mut total) = (0, 0);
        for seed in 1..=20u64 {
            let (pts, y) = runs(740, seed, iid);
            let s = first_order_given_data(&pts, &y, seed).unwrap();
            for (k, &want) in truth.iter().enumerate() {
                let inside = s.lo[k][0] <= want && want <= s.hi[k][0];
                covered += usize::from(inside);
                total += 1;
                assert!(s.lo[k][0] <= s.first[k][0] && s.first[k][0] <= s.hi[k][0]);
                let (lo, hi) = (s.lo[k][0], s.hi[k][0]);
                assert!(hi - lo < 0.15, "seed {seed}, input {k}: {lo}..{hi}");
                // Scaled and shifted by 1e5: the same indices to round-off.
                assert!((s.first[k][1] - s.first[k][0]).abs() < 1e-9);
            }
            if seed == 1 {
                for (k, &want) in truth.iter().enumerate() {
                    assert!(
                        s.lo[k][0] <= want && want <= s.hi[k][0],
                        "iid {iid}, input {k}: {s:?}"
                    );
                }
            }
        }
        assert!(
            covered * 100 >= 90 * total,
            "iid {iid}: {covered} of {total} intervals hold the closed form"
        );
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn a_constant_time_has_no_shares_and_bad_input_is_refused() {
        let (pts, _) = runs(50, 1, false);
        let y = DMatrix::from_element(50, 1, 2.5);
        let s = first_order_given_data(&pts, &y, 1).unwrap();
        assert!((0..3).all(|k| s.first[k][0] == 0.0 && s.hi[k][0] == 0.0));
        assert_eq!(
            first_order_given_data(&pts[..9], &y.rows(0, 9).into_owned(), 1)
                .unwrap_err()
                .field,
            "runs"
        );
        assert_eq!(
            first_order_given_data(&pts, &y.rows(0, 40).into_owned(), 1)
                .unwrap_err()
                .field,
            "runs"
        );
        let mut bad = y.clone();
        bad[(3, 0)] = f64::NAN;
        assert_eq!(first_order_given_data(&pts, &bad, 1).unwrap_err().field, "output");
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn the_same_seed_gives_the_same_intervals() {
        let (pts, y) = runs(200, 4, false);
        let a = first_order_given_data(&pts, &y, 9).unwrap();
        assert_eq!(a, first_order_given_data(&pts, &y, 9).unwrap());
        assert_ne!(a.lo, first_order_given_data(&pts, &y, 10).unwrap().lo);
    }
}
