//! A fitted surrogate of the adaptive study (docs/adaptive.md): what
//! `refine` fits and `surrogate_error` checks, so that neither file needs
//! the other's internals.

use super::basis::PceBasis;
use nalgebra::DMatrix;

/// A fitted surrogate: a (compact) basis and its coefficients, S × T; only
/// the columns of the times it was fitted for are meaningful.
#[derive(Debug, Clone)]
pub struct Surrogate {
    pub basis: PceBasis,
    pub coef: DMatrix<f64>,
    /// Runs it was fitted on.
    pub fitted_on: usize,
}
