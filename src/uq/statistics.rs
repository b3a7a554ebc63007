//! Statistics read straight off the PCE coefficients (S × T, one column per
//! sample time). Orthonormality makes them sums of squares: mean = c_0,
//! variance = Σ_{j≥1} c_j², and a Sobol index is the share of that sum
//! carried by the terms that involve the parameter.
//!
//! Coefficient matrices are expected to come from [`Collocation::fit`] on the
//! same basis; a matrix with a different row count is read up to the shorter
//! of the two, never out of bounds.

use super::basis::PceBasis;
use super::fit::{Collocation, LEVERAGE_GUARD};
use crate::error::{Error, Result};
use nalgebra::DMatrix;

/// The mean over time: E[Y(t)] = c_0(t).
pub fn mean(coef: &DMatrix<f64>) -> Vec<f64> {
    if coef.nrows() == 0 {
        return vec![0.0; coef.ncols()];
    }
    coef.row(0).iter().copied().collect()
}

/// Var[Y(t)] = Σ_{j≥1} c_j(t)².
pub fn variance(coef: &DMatrix<f64>) -> Vec<f64> {
    coef.column_iter()
        .map(|c| c.iter().skip(1).map(|v| v * v).sum())
        .collect()
}

/// The standard deviation over time.
pub fn std(coef: &DMatrix<f64>) -> Vec<f64> {
    variance(coef).into_iter().map(f64::sqrt).collect()
}

/// First-order Sobol indices, `[dim][t]`: the variance share of the terms in
/// which only that dimension appears. 0 where the variance is 0 or only
/// round-off (std below 1e-12 of the RMS value).
pub fn sobol_first(basis: &PceBasis, coef: &DMatrix<f64>) -> Vec<Vec<f64>> {
    sobol_indices(basis, coef).0
}

/// Total Sobol indices, `[dim][t]`: the variance share of every term in
/// which that dimension appears (alone or with others). 0 where the variance is 0.
pub fn sobol_total(basis: &PceBasis, coef: &DMatrix<f64>) -> Vec<Vec<f64>> {
    sobol_indices(basis, coef).1
}

/// (first, total) in one pass over the coefficients.
pub fn sobol_indices(basis: &PceBasis, coef: &DMatrix<f64>) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let n = basis.n_dims();
    let t_len = coef.ncols();
    let terms = basis.size().min(coef.nrows());
    // Per term: the dimensions it involves, and whether it involves only one.
    let involved: Vec<Vec<usize>> = basis.indices()[..terms]
        .iter()
        .map(|a| {
            a.iter()
                .enumerate()
                .filter(|(_, &d)| d > 0)
                .map(|(k, _)| k)
                .collect()
        })
        .collect();
    let mut first = vec![vec![0.0; t_len]; n];
    let mut total = vec![vec![0.0; t_len]; n];
    let mut acc_first = vec![0.0; n];
    let mut acc_total = vec![0.0; n];
    for (t, c) in coef.column_iter().enumerate() {
        acc_first.fill(0.0);
        acc_total.fill(0.0);
        let mut var = 0.0;
        for (j, dims) in involved.iter().enumerate().skip(1) {
            let c2 = c[j] * c[j];
            var += c2;
            if let [k] = dims[..] {
                acc_first[k] += c2;
            }
            for &k in dims {
                acc_total[k] += c2;
            }
        }
        let c0 = if terms > 0 { c[0] } else { 0.0 };
        if is_round_off(var, c0 * c0 + var) {
            continue; // stays 0
        }
        for k in 0..n {
            first[k][t] = share(acc_first[k], var);
            total[k][t] = share(acc_total[k], var);
        }
    }
    (first, total)
}

/// A variance this small against the mean square (std below 1e-12 of the
/// RMS value) is the round-off of fitting a constant, not variation: its
/// "shares" would be noise, so indices and errors report 0 there.
fn is_round_off(var: f64, mean_square: f64) -> bool {
    !var.is_finite() || var <= 1e-24 * mean_square
}

/// part / whole for a part of a sum of squares; 0 for a zero or non-finite whole.
fn share(part: f64, whole: f64) -> f64 {
    if whole > 0.0 && whole.is_finite() {
        (part / whole).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// Relative leave-one-out error per time, in closed form (no refits):
/// e_i = (y_i − ŷ_i)/(1 − h_i) is exactly the error at point i of the fit
/// without point i, and the result is mean_i(e_i²) / var(y) with the
/// population variance of the Q outputs at that time — i.e.
/// Σe_i² / Σ(y_i − ȳ)², 0 for a perfect surrogate, ≈ 1 or above for one no
/// better than the mean.
///
/// Guards: 0 where the outputs are constant to round-off (std below 1e-12
/// of their RMS: nothing to predict); points with h_i ≈ 1 are skipped (without them the design is
/// singular, so their LOO error is undefined); if every point is such
/// (Q = S) the error is unknown and reported as 1.0, so that a warning
/// threshold flags it rather than passing it as perfect.
///
/// Refuses Y or coefficients whose shapes do not match the design (field
/// `points` / `coefficients`) and non-finite Y (field `output`).
pub fn loo_error(colloc: &Collocation, y: &DMatrix<f64>, coef: &DMatrix<f64>) -> Result<Vec<f64>> {
    colloc.check_y(y)?;
    let s = colloc.basis().size();
    if coef.nrows() != s || coef.ncols() != y.ncols() {
        return Err(Error::new(
            "coefficients",
            format!(
                "coefficients are {}×{} but the design needs {s}×{} (basis terms × times)",
                coef.nrows(),
                coef.ncols(),
                y.ncols()
            ),
        ));
    }
    let fitted = colloc.design_matrix() * coef;
    let h = colloc.leverages();
    let q = y.nrows() as f64;
    let out = y
        .column_iter()
        .zip(fitted.column_iter())
        .map(|(yc, fc)| {
            let ybar = yc.sum() / q;
            let var: f64 = yc.iter().map(|v| (v - ybar) * (v - ybar)).sum::<f64>() / q;
            if is_round_off(var, ybar * ybar + var) {
                return 0.0;
            }
            let (mut sum, mut used) = (0.0, 0usize);
            for ((yi, fi), hi) in yc.iter().zip(fc.iter()).zip(h) {
                let d = 1.0 - hi;
                if d > LEVERAGE_GUARD {
                    let e = (yi - fi) / d;
                    sum += e * e;
                    used += 1;
                }
            }
            if used == 0 {
                return 1.0;
            }
            let r = sum / used as f64 / var;
            if r.is_finite() {
                r
            } else {
                1.0
            }
        })
        .collect();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::uq::design::{collocation_points, Scheme};
    use crate::uq::jacobi::Jacobi;

    fn fit_fn(
        dims: &[Jacobi],
        order: usize,
        scheme: Scheme,
        q: usize,
        f: impl Fn(&[f64]) -> f64,
    ) -> (PceBasis, DMatrix<f64>) {
        let basis = PceBasis::new(dims.to_vec(), order).unwrap();
        let pts = collocation_points(scheme, dims, q, order, 1).unwrap();
        let y = DMatrix::from_fn(pts.len(), 1, |i, _| f(&pts[i]));
        let col = Collocation::new(basis.clone(), pts).unwrap();
        let c = col.fit(&y).unwrap();
        (basis, c)
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn moments_of_a_function_of_beta_inputs() {
        // ζ ~ Beta(2, 2) on [−1, 1]: E[ζ²] = 1/5, E[ζ⁴] = 3/35.
        let dims = vec![Jacobi::new(1.0, 1.0).unwrap(); 2];
        let (basis, c) = fit_fn(&dims, 4, Scheme::Hammersley, 30, |z| z[0] + z[1] * z[1]);
        let var = 0.2 + (3.0 / 35.0 - 0.04);
        assert!((mean(&c)[0] - 0.2).abs() < 1e-12);
        assert!((variance(&c)[0] - var).abs() < 1e-12);
        assert!((std(&c)[0] - var.sqrt()).abs() < 1e-12);
        // Additive: first = total = each term's own variance share.
        let (s1, st) = sobol_indices(&basis, &c);
        let want = [0.2 / var, (3.0 / 35.0 - 0.04) / var];
        for k in 0..2 {
            assert!((s1[k][0] - want[k]).abs() < 1e-12);
            assert!((st[k][0] - want[k]).abs() < 1e-12);
        }
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn interaction_shows_in_total_not_first() {
        // f = ζ₁ζ₂ (uniform): no first-order effect, all of it interaction.
        let dims = vec![Jacobi::uniform(); 3];
        let (basis, c) = fit_fn(&dims, 3, Scheme::Halton, 40, |z| z[0] * z[1]);
        let (s1, st) = sobol_indices(&basis, &c);
        assert!(s1.iter().all(|s| s[0].abs() < 1e-12));
        assert!((st[0][0] - 1.0).abs() < 1e-12 && (st[1][0] - 1.0).abs() < 1e-12);
        assert!(st[2][0].abs() < 1e-12);
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn constant_output_gives_zero_indices_not_nan() {
        let dims = vec![Jacobi::uniform(); 2];
        let (basis, c) = fit_fn(&dims, 2, Scheme::Halton, 12, |_| 3.5);
        let (s1, st) = sobol_indices(&basis, &c);
        assert!(s1
            .iter()
            .chain(&st)
            .flatten()
            .all(|&v| v.is_finite() && v.abs() < 1e-12));
        let z = DMatrix::<f64>::zeros(6, 4);
        assert!(sobol_first(&basis, &z).iter().flatten().all(|&v| v == 0.0));
        assert_eq!(mean(&z), vec![0.0; 4]);
    }

    /// Ishigami, x_i = πζ_i uniform, a = 7, b = 0.1. Analytic indices
    /// (Sobol' & Levitan 1999): V = a²/8 + bπ⁴/5 + b²π⁸/18 + ½.
    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn ishigami_sobol_indices() {
        let (a, b) = (7.0, 0.1);
        let pi = std::f64::consts::PI;
        let f = |z: &[f64]| {
            let x: Vec<f64> = z.iter().map(|v| pi * v).collect();
            x[0].sin() + a * x[1].sin().powi(2) + b * x[2].powi(4) * x[0].sin()
        };
        let dims = vec![Jacobi::uniform(); 3];
        // Order 10 on the 11³ Gauss grid: index errors ~2e-5 (order 12 gets
        // ~1e-7 but its SVD takes a minute in an unoptimised test build).
        let (basis, c) = fit_fn(&dims, 10, Scheme::Gauss, 0, f);
        let v = a * a / 8.0 + b * pi.powi(4) / 5.0 + b * b * pi.powi(8) / 18.0 + 0.5;
        let v1 = 0.5 * (1.0 + b * pi.powi(4) / 5.0).powi(2);
        let v2 = a * a / 8.0;
        let v13 = b * b * pi.powi(8) * (1.0 / 18.0 - 1.0 / 50.0);
        assert!((mean(&c)[0] - a / 2.0).abs() < 1e-6);
        assert!((variance(&c)[0] - v).abs() / v < 1e-4);
        let (s1, st) = sobol_indices(&basis, &c);
        let checks = [
            (s1[0][0], v1 / v, 0.3139),
            (s1[1][0], v2 / v, 0.4424),
            (s1[2][0], 0.0, 0.0),
            (st[0][0], (v1 + v13) / v, 0.5576),
            (st[1][0], v2 / v, 0.4424),
            (st[2][0], v13 / v, 0.2437),
        ];
        for (got, exact, printed) in checks {
            assert!(
                (exact - printed).abs() < 1e-4,
                "closed form {exact} vs literature {printed}"
            );
            assert!((got - exact).abs() < 2e-4, "PCE {got} vs {exact}");
        }
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn loo_closed_form_matches_explicit_refits() {
        let dims = vec![Jacobi::new(1.0, 1.0).unwrap(), Jacobi::uniform()];
        let basis = PceBasis::new(dims.clone(), 2).unwrap();
        let pts = collocation_points(Scheme::Halton, &dims, 12, 2, 0).unwrap();
        let f = |z: &[f64], t: usize| ((1.0 + t as f64) * z[0]).exp() + z[1].powi(3) * (t as f64 - 1.0);
        let y = DMatrix::from_fn(12, 3, |i, t| f(&pts[i], t));
        let col = Collocation::new(basis.clone(), pts.clone()).unwrap();
        let c = col.fit(&y).unwrap();
        let loo = loo_error(&col, &y, &c).unwrap();
        let mut psi = vec![0.0; basis.size()];
        for t in 0..3 {
            let mut sum = 0.0;
            for i in 0..12 {
                let rest: Vec<Vec<f64>> = pts
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| *k != i)
                    .map(|(_, p)| p.clone())
                    .collect();
                let yr = DMatrix::from_fn(11, 1, |r, _| f(&rest[r], t));
                let ci = Collocation::new(basis.clone(), rest).unwrap().fit(&yr).unwrap();
                basis.eval(&pts[i], &mut psi).unwrap();
                let pred: f64 = psi.iter().zip(ci.column(0).iter()).map(|(a, b)| a * b).sum();
                sum += (f(&pts[i], t) - pred).powi(2);
            }
            let yc: Vec<f64> = (0..12).map(|i| y[(i, t)]).collect();
            let ybar = yc.iter().sum::<f64>() / 12.0;
            let var = yc.iter().map(|v| (v - ybar).powi(2)).sum::<f64>() / 12.0;
            let want = sum / 12.0 / var;
            assert!(want > 1e-6, "the case must have a non-trivial error");
            assert!((loo[t] - want).abs() < 1e-9 * want, "t={t}: {} vs {want}", loo[t]);
        }
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn loo_guards() {
        let dims = vec![Jacobi::uniform()];
        let basis = PceBasis::new(dims.clone(), 2).unwrap();
        // Q = S: every point is interpolated, LOO unknown → 1.
        let pts = collocation_points(Scheme::Hammersley, &dims, 3, 2, 0).unwrap();
        let col = Collocation::new(basis.clone(), pts.clone()).unwrap();
        let y = DMatrix::from_fn(3, 2, |i, t| if t == 0 { 2.0 } else { pts[i][0].exp() });
        let c = col.fit(&y).unwrap();
        assert_eq!(loo_error(&col, &y, &c).unwrap(), vec![0.0, 1.0]);
        // An exact quadratic: 0 LOO error.
        let pts = collocation_points(Scheme::Hammersley, &dims, 9, 2, 0).unwrap();
        let col = Collocation::new(basis, pts.clone()).unwrap();
        let y = DMatrix::from_fn(9, 1, |i, _| 1.0 + pts[i][0] - pts[i][0].powi(2));
        let c = col.fit(&y).unwrap();
        assert!(loo_error(&col, &y, &c).unwrap()[0] < 1e-20);
        assert_eq!(
            loo_error(&col, &y, &DMatrix::zeros(2, 1)).unwrap_err().field,
            "coefficients"
        );
    }
}
