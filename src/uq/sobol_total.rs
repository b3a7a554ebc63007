//! First-order and total Sobol indices of a surrogate that a validation
//! batch shows to explain the variance, with intervals that carry the
//! surrogate's residual (docs/adaptive.md, "Total Sobol indices").
//!
//! A surrogate g of the model f is accepted at a time where its Q² on m
//! fresh runs never used by its fit, `Q² = 1 − mean(r²)/var(f)` with
//! r = f − g, is at least [`Q2_MIN`], whatever its PDF's KS bound says.
//!
//! The interval. Each partial variance is a squared seminorm of f: the
//! first-order numerator V_k = ‖E[f | ζ_k] − E f‖², the total one
//! VT_k = ‖f − E[f | ζ_∼k]‖², the variance V = ‖f − E f‖², each the norm of
//! a linear map of f. So with f = g + r and ρ ≥ ‖r‖ (L²), by the triangle
//! inequality √V_k(f) lies within ρ of √V_k(g), and so for VT_k and V. g's
//! are exact sums of squares of its coefficients, hence
//!
//! `S(f) ∈ [ (√V_k(g) − ρ)₊² / (√V(g) + ρ)²,  (√V_k(g) + ρ)² / (√V(g) − ρ)₊² ] ∩ [0, 1]`
//!
//! for every index at once. ρ² is a one-sided 95 % upper bound on E[r²]
//! from the batch (mean(r²) + 1.645·sd(r²)/√m, the normal approximation),
//! so the intervals hold together with about 95 % probability. They are
//! worst-case in how the residual lies, so they are wide where Q² is near
//! the threshold (at Q² = 0.99 an index of 0.3 gets ≈ [0.17, 0.52]).

use super::basis::PceBasis;
use super::statistics::sobol_indices;
use nalgebra::DMatrix;

/// The least validation Q² at which a surrogate's indices are given.
pub const Q2_MIN: f64 = 0.9;
/// The fewest validation runs a Q² is read from.
pub const MIN_VALIDATION: usize = 30;
/// One-sided 95 % normal quantile, for the bound on E[r²].
const Z_ONE_SIDED_95: f64 = 1.644_853_626_951_472_2;

/// A validation batch's verdict per time: Q² and the bound ρ on ‖f − g‖.
#[derive(Debug, Clone, PartialEq)]
pub struct Validation {
    pub q2: Vec<f64>,
    pub rho: Vec<f64>,
}

/// Q² and ρ per time from the model's responses `y` and the surrogate's
/// predictions `pred` at the same m fresh points (m × T each). A time where
/// the runs are constant to round-off has Q² = 1 if the residuals are too, else 0.
pub fn validate(y: &DMatrix<f64>, pred: &DMatrix<f64>) -> Validation {
    let m = y.nrows() as f64;
    let (mut q2, mut rho) = (Vec::new(), Vec::new());
    for (yc, pc) in y.column_iter().zip(pred.column_iter()) {
        let mean = yc.mean();
        let var = yc.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / m;
        let r2: Vec<f64> = yc.iter().zip(pc.iter()).map(|(a, b)| (a - b) * (a - b)).collect();
        let ms = r2.iter().sum::<f64>() / m;
        let sd = (r2.iter().map(|v| (v - ms).powi(2)).sum::<f64>() / (m - 1.0).max(1.0)).sqrt();
        let flat = var <= 1e-24 * (mean * mean + var);
        q2.push(match (flat, ms <= 1e-24 * (mean * mean + var)) {
            (true, true) => 1.0,
            (true, false) => 0.0,
            _ => 1.0 - ms / var,
        });
        rho.push((ms + Z_ONE_SIDED_95 * sd / m.sqrt()).max(0.0).sqrt());
    }
    Validation { q2, rho }
}

/// Indices per input and time, `[dim][t]`, with their intervals.
#[derive(Debug, Clone, PartialEq)]
pub struct SurrogateSobol {
    pub first: Vec<Vec<f64>>,
    pub first_ci: Vec<Vec<[f64; 2]>>,
    pub total: Vec<Vec<f64>>,
    pub total_ci: Vec<Vec<[f64; 2]>>,
}

/// The indices of the surrogate `coef` (S × T on `basis`) with the
/// intervals of a residual bounded by `rho` per time (module doc).
pub fn surrogate_sobol(basis: &PceBasis, coef: &DMatrix<f64>, rho: &[f64]) -> SurrogateSobol {
    let (first, total) = sobol_indices(basis, coef);
    let var = super::statistics::variance(coef);
    let ci = |s: &[Vec<f64>]| -> Vec<Vec<[f64; 2]>> {
        s.iter()
            .map(|row| {
                row.iter()
                    .enumerate()
                    .map(|(t, &v)| residual_interval(v, var[t], rho[t]))
                    .collect()
            })
            .collect()
    };
    SurrogateSobol {
        first_ci: ci(&first),
        total_ci: ci(&total),
        first,
        total,
    }
}

/// The interval of an index `s` of g (variance `var`) for f within ρ of g.
pub fn residual_interval(s: f64, var: f64, rho: f64) -> [f64; 2] {
    let (a, sigma) = ((s * var).sqrt(), var.sqrt());
    let lo = (a - rho).max(0.0).powi(2) / (sigma + rho).powi(2);
    let below = (sigma - rho).max(0.0);
    let hi = if below > 0.0 {
        ((a + rho).powi(2) / (below * below)).min(1.0)
    } else {
        1.0
    };
    if lo.is_finite() {
        [lo.min(s), hi.max(s)]
    } else {
        [0.0, 1.0]
    }
}
