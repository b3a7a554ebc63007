//! Sparse regression of a polynomial-chaos surrogate: orthogonal matching
//! pursuit (OMP) over a candidate basis larger than the design, with the
//! number of terms chosen per time by the *corrected* leave-one-out error of
//! Blatman & Sudret (2011), as UQLab and OpenTURNS do.
//!
//! Why by hand: no maintained crate does OMP with a LOO choice over many
//! right-hand sides; it is a Gram–Schmidt loop on nalgebra vectors.
//!
//! One path (order in which terms enter) is shared by a block of times, the
//! term entering being the one most correlated with the block's residuals
//! (each time weighted by its own variance, "simultaneous OMP"); each time
//! then stops the path where its own corrected LOO is smallest. Sharing the
//! path makes the correlations an update per step (S + Q + S·B operations)
//! instead of a product of the whole design with the residuals.
//!
//! With the active columns orthonormalised (Q_k), everything a step needs
//! is incremental: residual r ← r − q (qᵀr), hat diagonal h_i ← h_i + q_i²,
//! LOO residual e_i = r_i / (1 − h_i) (exactly the error at point i of the
//! refit without it), and tr((A_kᵀA_k)⁻¹) = ‖R_k⁻¹‖²_F from the triangular
//! factor. The corrected LOO is
//! `Σ e_i² / Σ (y_i − ȳ)² · Q/(Q − k) · (1 + tr((A_kᵀA_k)⁻¹))`.

use crate::error::{Error, Result};
use nalgebra::{DMatrix, DVector};

/// Times per shared path: enough to amortise the path, few enough that the
/// terms that matter may change over the run.
pub const PATH_BLOCK: usize = 128;
/// Stop a path after this many steps without a better LOO at any of its times.
const PATIENCE: usize = 20;
/// At most this many terms per surrogate.
pub const MAX_TERMS: usize = 300;
/// A candidate whose part orthogonal to the active columns is below this
/// fraction of its norm adds nothing the active ones do not span.
const DEPENDENT: f64 = 1e-8;
/// Points with 1 − h_i below this are interpolated; the LOO is undefined there.
const LEVERAGE_GUARD: f64 = 1e-8;

/// A sparse fit of every time (column) of Y.
#[derive(Debug, Clone)]
pub struct SparseFit {
    /// S × T coefficients, zero outside each time's chosen terms.
    pub coef: DMatrix<f64>,
    /// Corrected relative LOO error per time at the chosen size.
    pub loo: Vec<f64>,
    /// The same without the correction factor: Σe²/Σ(y − ȳ)², which equals the
    /// error of refits without each point on the chosen terms.
    pub loo_plain: Vec<f64>,
    /// Number of terms chosen per time (≥ 1, the constant).
    pub terms: Vec<usize>,
}

/// OMP with corrected-LOO choice of every column of `y` (Q × T) on the
/// candidate design matrix `a` (Q × S, column 0 the constant term).
pub fn sparse_fit(a: &DMatrix<f64>, y: &DMatrix<f64>) -> Result<SparseFit> {
    let (q, s) = a.shape();
    if y.nrows() != q || q < 3 || s == 0 {
        return Err(Error::new(
            "points",
            format!(
                "{} responses for {q} points and {s} terms (need Q ≥ 3)",
                y.nrows()
            ),
        ));
    }
    if let Some(v) = y.iter().chain(a.iter()).find(|v| !v.is_finite()) {
        return Err(Error::new("output", format!("value {v} is not finite")));
    }
    let t_len = y.ncols();
    let mut out = SparseFit {
        coef: DMatrix::zeros(s, t_len),
        loo: vec![0.0; t_len],
        loo_plain: vec![0.0; t_len],
        terms: vec![1; t_len],
    };
    let norms: Vec<f64> = a.column_iter().map(|c| c.norm()).collect();
    let starts: Vec<usize> = (0..t_len).step_by(PATH_BLOCK).collect();
    let width = |start: usize| PATH_BLOCK.min(t_len - start);
    let fit = |&start: &usize| fit_block(a, &norms, &y.columns(start, width(start)).into_owned());
    // The blocks share nothing but `a`: natively they are fitted in
    // parallel, each exactly as alone, so the result is the same bit for bit
    // on any number of threads (and in wasm, one block after another).
    #[cfg(all(feature = "parallel", not(target_arch = "wasm32")))]
    let blocks: Vec<SparseFit> = {
        use rayon::prelude::*;
        starts.par_iter().map(fit).collect()
    };
    #[cfg(not(all(feature = "parallel", not(target_arch = "wasm32"))))]
    let blocks: Vec<SparseFit> = starts.iter().map(fit).collect();
    for (&start, block) in starts.iter().zip(&blocks) {
        let w = width(start);
        out.coef.columns_mut(start, w).copy_from(&block.coef);
        out.loo[start..start + w].copy_from_slice(&block.loo);
        out.loo_plain[start..start + w].copy_from_slice(&block.loo_plain);
        out.terms[start..start + w].copy_from_slice(&block.terms);
    }
    Ok(out)
}

/// Best (corrected LOO, plain LOO, terms) of one time so far.
#[derive(Clone, Copy)]
struct Best {
    loo: f64,
    plain: f64,
    terms: usize,
}

fn fit_block(a: &DMatrix<f64>, norms: &[f64], y: &DMatrix<f64>) -> SparseFit {
    let (q, s) = a.shape();
    let b = y.ncols();
    let k_max = s.min(q - 2).min(MAX_TERMS);
    let ss_tot: Vec<f64> = y
        .column_iter()
        .map(|c| {
            let m = c.mean();
            c.iter().map(|v| (v - m) * (v - m)).sum()
        })
        .collect();
    let mean_sq: Vec<f64> = y.column_iter().map(|c| c.norm_squared()).collect();
    // Constant to round-off: nothing to predict beyond the mean.
    let flat: Vec<bool> = (0..b)
        .map(|t| ss_tot[t] <= 1e-24 * mean_sq[t] || ss_tot[t] == 0.0)
        .collect();
    let weight: Vec<f64> = (0..b)
        .map(|t| if flat[t] { 0.0 } else { 1.0 / ss_tot[t] })
        .collect();

    let mut basis_q: Vec<DVector<f64>> = Vec::with_capacity(k_max);
    let mut active: Vec<usize> = Vec::with_capacity(k_max);
    let mut r_inv = DMatrix::<f64>::zeros(k_max, k_max);
    let mut z = DMatrix::<f64>::zeros(k_max, b);
    let mut resid = y.clone();
    let mut corr = a.tr_mul(&resid);
    let mut h = DVector::<f64>::zeros(q);
    let mut excluded = vec![false; s];
    let mut tr_inv = 0.0;
    let mut best = vec![
        Best {
            loo: f64::INFINITY,
            plain: f64::INFINITY,
            terms: 1
        };
        b
    ];
    let mut stale = 0;
    while active.len() < k_max {
        let k = active.len();
        let Some(j) = next_term(k, &corr, norms, &weight, &excluded) else {
            break;
        };
        excluded[j] = true;
        let col = a.column(j).into_owned();
        let mut v = col.clone();
        let mut r_col = vec![0.0; k + 1];
        // Gram–Schmidt twice ("twice is enough") keeps Q_k orthonormal.
        for _ in 0..2 {
            for (i, qi) in basis_q.iter().enumerate() {
                let c = qi.dot(&v);
                r_col[i] += c;
                v.axpy(-c, qi, 1.0);
            }
        }
        let nv = v.norm();
        // NaN counts as dependent too.
        if nv.is_nan() || nv <= DEPENDENT * norms[j].max(f64::MIN_POSITIVE) {
            continue;
        }
        v /= nv;
        r_col[k] = nv;
        // New column of R⁻¹ (upper triangular): x = −R_k⁻¹ r / nv, then 1/nv.
        let mut col_norm2 = 0.0;
        for i in 0..k {
            let mut acc = 0.0;
            for l in i..k {
                acc += r_inv[(i, l)] * r_col[l];
            }
            let x = -acc / nv;
            r_inv[(i, k)] = x;
            col_norm2 += x * x;
        }
        r_inv[(k, k)] = 1.0 / nv;
        col_norm2 += 1.0 / (nv * nv);
        tr_inv += col_norm2;
        // z_k = qᵀ r (= qᵀ y, q ⟂ the earlier columns); residuals and correlations follow.
        let zk = v.transpose() * &resid; // 1 × B
        resid.ger(-1.0, &v, &zk.transpose(), 1.0);
        let aq = a.tr_mul(&v); // S
        corr.ger(-1.0, &aq, &zk.transpose(), 1.0);
        z.row_mut(k).copy_from(&zk);
        h.zip_apply(&v, |hi, qi| *hi += qi * qi);
        basis_q.push(v);
        active.push(j);
        let terms = k + 1;
        if q <= terms + 1 {
            break;
        }
        let improved = score_step(q, terms, tr_inv, &h, &resid, &ss_tot, &flat, &mut best);
        stale = if improved { 0 } else { stale + 1 };
        if stale >= PATIENCE {
            break;
        }
    }
    let mut coef = DMatrix::zeros(s, b);
    for t in 0..b {
        let kb = best[t].terms.min(active.len());
        // β = R_kb⁻¹ z_kb: the leading block of R⁻¹ is the inverse of R's.
        for i in 0..kb {
            let mut acc = 0.0;
            for l in i..kb {
                acc += r_inv[(i, l)] * z[(l, t)];
            }
            coef[(active[i], t)] = acc;
        }
    }
    SparseFit {
        coef,
        loo: best
            .iter()
            .map(|x| if x.loo.is_finite() { x.loo } else { 1.0 })
            .collect(),
        loo_plain: best
            .iter()
            .map(|x| if x.plain.is_finite() { x.plain } else { 1.0 })
            .collect(),
        terms: best.iter().map(|x| x.terms.min(active.len()).max(1)).collect(),
    }
}

/// The constant first; then the unused candidate with the largest
/// variance-weighted squared correlation with the residuals.
fn next_term(
    k: usize,
    corr: &DMatrix<f64>,
    norms: &[f64],
    weight: &[f64],
    excluded: &[bool],
) -> Option<usize> {
    if k == 0 {
        return (!excluded[0]).then_some(0);
    }
    let mut best: Option<(usize, f64)> = None;
    for (j, row) in corr.row_iter().enumerate() {
        if excluded[j] || norms[j] == 0.0 {
            continue;
        }
        let score: f64 = row.iter().zip(weight).map(|(c, w)| c * c * w).sum::<f64>() / (norms[j] * norms[j]);
        if best.is_none_or(|(_, s)| score > s) {
            best = Some((j, score));
        }
    }
    best.map(|(j, _)| j)
}

/// Scores every time of the block after a step with `terms` terms; true if
/// any time found a better size.
#[allow(clippy::too_many_arguments)]
fn score_step(
    q: usize,
    terms: usize,
    tr_inv: f64,
    h: &DVector<f64>,
    resid: &DMatrix<f64>,
    ss_tot: &[f64],
    flat: &[bool],
    best: &mut [Best],
) -> bool {
    if h.iter().any(|&hi| 1.0 - hi < LEVERAGE_GUARD) {
        return false;
    }
    let factor = q as f64 / (q - terms) as f64 * (1.0 + tr_inv);
    let mut improved = false;
    for (t, r) in resid.column_iter().enumerate() {
        let plain = if flat[t] {
            0.0
        } else {
            r.iter()
                .zip(h.iter())
                .map(|(ri, hi)| (ri / (1.0 - hi)).powi(2))
                .sum::<f64>()
                / ss_tot[t]
        };
        // Below 1e-20 the fit is exact to round-off: such sizes tie at 0.
        let loo = if plain * factor < 1e-20 {
            0.0
        } else {
            plain * factor
        };
        // Ties (a perfect fit, or a flat time) keep the smaller surrogate.
        if loo < best[t].loo * (1.0 - 1e-9) || (loo < best[t].loo && !best[t].loo.is_finite()) {
            best[t] = Best { loo, plain, terms };
            improved = true;
        }
    }
    improved
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::uq::basis::PceBasis;
    use crate::uq::design::{collocation_points, Scheme};
    use crate::uq::jacobi::Jacobi;

    fn design(n: usize, order: usize, q: usize, seed: u64) -> (PceBasis, Vec<Vec<f64>>, DMatrix<f64>) {
        let dims = vec![Jacobi::new(1.0, 1.0).unwrap(); n];
        let basis = PceBasis::new(dims.clone(), order).unwrap();
        let pts = collocation_points(Scheme::Random, &dims, q, order, seed).unwrap();
        let a = basis.matrix(&pts);
        (basis, pts, a)
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn recovers_a_sparse_polynomial_from_fewer_points_than_terms() {
        // 3 dimensions, order 6: 84 candidate terms, 40 points, 5 true terms.
        let (basis, _, a) = design(3, 6, 40, 7);
        let truth = [(0, 1.5), (1, -0.7), (9, 0.4), (30, 0.25), (70, -0.3)];
        let mut c = DVector::zeros(basis.size());
        for (j, v) in truth {
            c[j] = v;
        }
        let y = DMatrix::from_column_slice(40, 1, (&a * &c).as_slice());
        let fit = sparse_fit(&a, &y).unwrap();
        assert!(
            fit.terms[0] >= truth.len() && fit.terms[0] < 40,
            "{}",
            fit.terms[0]
        );
        for j in 0..basis.size() {
            assert!(
                (fit.coef[(j, 0)] - c[j]).abs() < 1e-9,
                "term {j}: {} vs {}",
                fit.coef[(j, 0)],
                c[j]
            );
        }
        assert!(fit.loo[0] < 1e-12, "{}", fit.loo[0]);
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn its_leave_one_out_is_that_of_refits() {
        let (_, pts, a) = design(2, 5, 30, 3);
        // A smooth non-polynomial response: the fit is not exact, the LOO is not 0.
        let y = DMatrix::from_fn(30, 2, |i, t| {
            let (x, w) = (pts[i][0], pts[i][1]);
            (1.0 + t as f64) * (0.5 * x + w * w).exp() + (3.0 * x * w).sin()
        });
        let fit = sparse_fit(&a, &y).unwrap();
        for t in 0..2 {
            let active: Vec<usize> = (0..a.ncols()).filter(|&j| fit.coef[(j, t)] != 0.0).collect();
            assert_eq!(active.len(), fit.terms[t]);
            let yt: Vec<f64> = y.column(t).iter().copied().collect();
            let ybar = yt.iter().sum::<f64>() / 30.0;
            let ss: f64 = yt.iter().map(|v| (v - ybar).powi(2)).sum();
            let mut press = 0.0;
            for out in 0..30 {
                let rows: Vec<usize> = (0..30).filter(|&i| i != out).collect();
                let sub = DMatrix::from_fn(29, active.len(), |r, c| a[(rows[r], active[c])]);
                let rhs = DVector::from_fn(29, |r, _| yt[rows[r]]);
                let beta = sub.svd(true, true).solve(&rhs, 1e-14).unwrap();
                let pred: f64 = active
                    .iter()
                    .zip(beta.iter())
                    .map(|(&j, b)| a[(out, j)] * b)
                    .sum();
                press += (yt[out] - pred).powi(2);
            }
            let brute = press / ss;
            assert!(brute > 1e-8, "the test needs an inexact fit");
            assert!(
                (fit.loo_plain[t] - brute).abs() < 1e-8 * brute.max(1.0),
                "time {t}: {} vs refits {brute}",
                fit.loo_plain[t]
            );
            assert!(fit.loo[t] >= fit.loo_plain[t]);
        }
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn flat_times_keep_the_constant_and_bad_input_is_refused() {
        let (_, _, a) = design(1, 4, 10, 1);
        let y = DMatrix::from_element(10, 1, 2.5);
        let fit = sparse_fit(&a, &y).unwrap();
        assert_eq!(fit.terms[0], 1);
        assert!((fit.coef[(0, 0)] - 2.5).abs() < 1e-12);
        assert_eq!(sparse_fit(&a, &DMatrix::zeros(9, 1)).unwrap_err().field, "points");
        let mut bad = DMatrix::zeros(10, 1);
        bad[(3, 0)] = f64::NAN;
        assert_eq!(sparse_fit(&a, &bad).unwrap_err().field, "output");
    }

    /// Blocks of times are fitted in parallel natively: the same fit, bit
    /// for bit, on one thread as on two.
    #[cfg(all(feature = "parallel", not(target_arch = "wasm32")))]
    #[test]
    fn the_fit_is_the_same_on_one_thread_as_on_two() {
        let (_, pts, a) = design(3, 5, 60, 5);
        let t_len = 2 * PATH_BLOCK + 7;
        let y = DMatrix::from_fn(60, t_len, |i, t| {
            let (x, w, v) = (pts[i][0], pts[i][1], pts[i][2]);
            (0.5 * x + (t as f64 / 40.0) * w).exp() + (3.0 * x * v + t as f64).sin()
        });
        let on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| sparse_fit(&a, &y).unwrap())
        };
        let (one, two) = (on(1), on(2));
        assert_eq!(one.coef, two.coef);
        assert_eq!(one.loo, two.loo);
        assert_eq!(one.terms, two.terms);
        // and each block is the fit of its times alone
        let last = sparse_fit(&a, &y.columns(2 * PATH_BLOCK, 7).into_owned()).unwrap();
        assert_eq!(last.coef, two.coef.columns(2 * PATH_BLOCK, 7).into_owned());
        assert!(two.terms.iter().any(|&k| k > 3), "{:?}", two.terms);
    }
}
