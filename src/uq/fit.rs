//! The collocation fit: least squares of the Q model runs on the S basis
//! terms, by an SVD pseudo-inverse computed once per design (docs/MODEL.md §12,
//! Eq. 2.29). Every output and every sample time then costs one row of a
//! single matrix product, never a solve of its own.

use super::basis::PceBasis;
use crate::error::{Error, Result};
use nalgebra::DMatrix;

/// Singular values below this fraction of the largest count as zero when
/// deciding the rank. At cond(A) ≥ 1e10 the fit would amplify the ODE
/// solver's ~1e-6 relative noise beyond any meaning, and duplicate or
/// coplanar points land far below (~1e-16).
pub const RANK_TOLERANCE: f64 = 1e-10;

/// Largest accepted design matrix, Q·S entries (80 MB of doubles); the SVD
/// of anything larger would take minutes and exhaust a browser's memory.
pub const MAX_DESIGN_ENTRIES: usize = 10_000_000;

/// Points with 1 − h_i below this are interpolated whatever their value (the
/// rest of the design cannot predict them); leaving them out is undefined,
/// so the LOO error skips them.
pub(crate) const LEVERAGE_GUARD: f64 = 1e-8;

/// A design ready to fit: basis, points, design matrix A (Q × S), its
/// pseudo-inverse, condition number and leverages.
#[derive(Debug, Clone)]
pub struct Collocation {
    basis: PceBasis,
    points: Vec<Vec<f64>>,
    design: DMatrix<f64>,
    pinv: DMatrix<f64>,
    /// Diagonal of the hat matrix A·A⁺, h_i = Σ_j U_ij² (U thin, Q × S).
    leverage: Vec<f64>,
    cond: f64,
}

impl Collocation {
    /// Refuses (field `points`) a point with the wrong number of coordinates
    /// or outside [−1, 1]^n, fewer points than basis terms, a design matrix
    /// too large, and a rank-deficient design.
    pub fn new(basis: PceBasis, points: Vec<Vec<f64>>) -> Result<Collocation> {
        let (q, s, n) = (points.len(), basis.size(), basis.n_dims());
        if q < s {
            return Err(Error::new(
                "points",
                format!("{q} is fewer than the {s} basis terms (need Q >= S)"),
            ));
        }
        if q.saturating_mul(s) > MAX_DESIGN_ENTRIES {
            return Err(Error::new(
                "points",
                format!("{q} points × {s} basis terms exceed the maximum design size of {MAX_DESIGN_ENTRIES} entries"),
            ));
        }
        for (i, p) in points.iter().enumerate() {
            if p.len() != n {
                return Err(Error::new(
                    "points",
                    format!(
                        "point {i} has {} coordinates but there are {n} uncertain parameters",
                        p.len()
                    ),
                ));
            }
            // A hair of tolerance for points computed as 2x − 1 in floating point.
            if let Some(z) = p.iter().find(|z| z.is_nan() || z.abs() > 1.0 + 1e-12) {
                return Err(Error::new(
                    "points",
                    format!("point {i} has coordinate {z}, outside [-1, 1]"),
                ));
            }
        }
        let design = basis.matrix(&points);
        let svd = design
            .clone()
            .try_svd(true, true, 5.0 * f64::EPSILON, 10_000 + 100 * s)
            .ok_or_else(|| Error::new("points", "the SVD of the design matrix did not converge"))?;
        let sv = &svd.singular_values;
        let (smax, smin) = (sv[0], sv[s - 1]); // sorted descending by `try_svd`
        if smin.is_nan() || smin <= RANK_TOLERANCE * smax {
            let rank = sv.iter().filter(|&&v| v > RANK_TOLERANCE * smax).count();
            return Err(Error::new(
                "points",
                format!(
                    "the {q}-point design has rank {rank} < {s} basis terms (duplicate or degenerate points; \
                     smallest/largest singular value {:.3e}); use more or different points",
                    smin / smax
                ),
            ));
        }
        let (Some(u), Some(v_t)) = (svd.u, svd.v_t) else {
            return Err(Error::new(
                "points",
                "the SVD of the design matrix returned no singular vectors",
            ));
        };
        // A⁺ = V Σ⁻¹ Uᵀ: scale the rows of Uᵀ, then one product.
        let mut ut_scaled = u.transpose();
        for (r, mut row) in ut_scaled.row_iter_mut().enumerate() {
            row /= sv[r];
        }
        let pinv = v_t.transpose() * ut_scaled;
        let leverage = u.row_iter().map(|row| row.norm_squared()).collect();
        Ok(Collocation {
            basis,
            points,
            design,
            pinv,
            leverage,
            cond: smax / smin,
        })
    }

    /// cond(A) = σ_max / σ_min.
    pub fn cond(&self) -> f64 {
        self.cond
    }

    pub fn n_points(&self) -> usize {
        self.points.len()
    }

    pub fn basis(&self) -> &PceBasis {
        &self.basis
    }

    pub fn points(&self) -> &[Vec<f64>] {
        &self.points
    }

    /// A (Q × S), A_ij = Ψ_j(ζ_i).
    pub fn design_matrix(&self) -> &DMatrix<f64> {
        &self.design
    }

    /// Hat-matrix diagonal h_i ∈ [0, 1]: how much point i's own value decides
    /// its fitted value.
    pub fn leverages(&self) -> &[f64] {
        &self.leverage
    }

    /// Coefficients (S × T) for Y (Q × T, row i = the output of run i over
    /// time): C = A⁺·Y, one product for all times.
    ///
    /// Refuses Y with a row count other than Q (field `points`) or with a
    /// non-finite value (field `output`: a failed run must not become NaN
    /// statistics).
    pub fn fit(&self, y: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        self.check_y(y)?;
        Ok(&self.pinv * y)
    }

    pub(crate) fn check_y(&self, y: &DMatrix<f64>) -> Result<()> {
        if y.nrows() != self.n_points() {
            return Err(Error::new(
                "points",
                format!(
                    "the output matrix has {} rows but the design has {} points",
                    y.nrows(),
                    self.n_points()
                ),
            ));
        }
        if let Some(pos) = y.iter().position(|v| !v.is_finite()) {
            let (i, t) = (pos % y.nrows(), pos / y.nrows());
            return Err(Error::new(
                "output",
                format!("value {} of run {i} at time index {t} is not finite", y[(i, t)]),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::uq::design::{collocation_points, Scheme};
    use crate::uq::jacobi::Jacobi;

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn reproduces_any_polynomial_of_degree_p_exactly() {
        let dims = vec![
            Jacobi::new(1.0, 1.0).unwrap(),
            Jacobi::new(2.0, 0.5).unwrap(),
            Jacobi::uniform(),
        ];
        let basis = PceBasis::new(dims.clone(), 4).unwrap();
        let pts = collocation_points(Scheme::Hammersley, &dims, 70, 4, 0).unwrap();
        let col = Collocation::new(basis.clone(), pts.clone()).unwrap();
        assert!(col.cond() >= 1.0 && col.cond() < 1e4, "cond {}", col.cond());
        // Monomials with arbitrary coefficients, two "times".
        let f = |z: &[f64], t: usize| {
            let (x, y, w) = (z[0], z[1], z[2]);
            let s = 1.0 + t as f64;
            0.7 - 1.3 * x + 2.0 * x * y * w + s * y.powi(4) - 0.4 * x * x * w * w + 3.0 * w.powi(3) * x
                - s * y * y
        };
        let y = DMatrix::from_fn(70, 2, |i, t| f(&pts[i], t));
        let c = col.fit(&y).unwrap();
        assert_eq!(c.shape(), (35, 2));
        let test_pts = collocation_points(Scheme::Random, &dims, 40, 4, 3).unwrap();
        let mut psi = vec![0.0; 35];
        for z in &test_pts {
            basis.eval(z, &mut psi).unwrap();
            for t in 0..2 {
                let v: f64 = psi.iter().zip(c.column(t).iter()).map(|(a, b)| a * b).sum();
                assert!((v - f(z, t)).abs() < 1e-10, "{v} vs {}", f(z, t));
            }
        }
        let h = col.leverages();
        assert!(h.iter().all(|&v| (0.0..=1.0 + 1e-12).contains(&v)));
        // trace of the hat matrix = S
        assert!((h.iter().sum::<f64>() - 35.0).abs() < 1e-9);
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn refuses_too_few_and_rank_deficient_designs() {
        let dims = vec![Jacobi::uniform(); 2];
        let basis = PceBasis::new(dims.clone(), 2).unwrap();
        let pts = collocation_points(Scheme::Halton, &dims, 5, 2, 0).unwrap();
        let e = Collocation::new(basis.clone(), pts).unwrap_err();
        assert_eq!(e.field, "points");
        assert!(e.message.contains('5') && e.message.contains('6'), "{e}");
        // 12 points, but only 3 distinct: rank 3 < 6.
        let distinct = collocation_points(Scheme::Halton, &dims, 3, 2, 0).unwrap();
        let dup: Vec<Vec<f64>> = (0..12).map(|i| distinct[i % 3].clone()).collect();
        let e = Collocation::new(basis.clone(), dup).unwrap_err();
        assert_eq!(e.field, "points");
        assert!(e.message.contains("rank 3"), "{e}");
        // Points on a line ζ₂ = ζ₁ cannot separate ζ₁² from ζ₁ζ₂.
        let line: Vec<Vec<f64>> = (0..20).map(|i| vec![i as f64 / 20.0 - 0.5; 2]).collect();
        assert_eq!(Collocation::new(basis.clone(), line).unwrap_err().field, "points");
        let outside = vec![vec![0.0, 1.5]; 10];
        assert_eq!(
            Collocation::new(basis.clone(), outside).unwrap_err().field,
            "points"
        );
        let short = vec![vec![0.0]; 10];
        assert_eq!(
            Collocation::new(basis.clone(), short).unwrap_err().field,
            "points"
        );
        let ok = Collocation::new(
            basis,
            collocation_points(Scheme::Halton, &dims, 12, 2, 0).unwrap(),
        )
        .unwrap();
        assert_eq!(ok.fit(&DMatrix::zeros(11, 3)).unwrap_err().field, "points");
        let mut y = DMatrix::zeros(12, 3);
        y[(4, 2)] = f64::NAN;
        assert_eq!(ok.fit(&y).unwrap_err().field, "output");
    }
}
