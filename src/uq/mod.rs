//! Polynomial chaos: Jacobi basis, designs, collocation fit, statistics, PDFs (docs/MODEL.md §12).
//!
//! Pure math over ζ ∈ [−1, 1]^n with a Jacobi(α, β) family per dimension; it
//! knows nothing of the wheel–rail model.

pub mod basis;
mod column_stats;
pub mod compare;
pub mod design;
pub mod fit;
pub mod fresh_points;
pub mod grid_bound;
pub mod jacobi;
pub mod ks_bound;
pub mod multi_index;
pub mod pdf;
pub mod pick_freeze;
pub mod refine;
pub mod sobol_sampling;
pub mod sobol_total;
pub mod sparse;
pub mod statistics;
pub mod surrogate;
mod surrogate_error;

#[cfg(test)]
mod test_support;
