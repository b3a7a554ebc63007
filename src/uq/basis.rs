//! The multivariate polynomial-chaos basis: products of 1-D orthonormal Jacobi
//! polynomials, one family per uncertain parameter, total degree ≤ p.
//! Ψ_j(ζ) = Π_k ψ^{(k)}_{α_jk}(ζ_k) with α_j the j-th multi-index.

use super::jacobi::{Jacobi, Recurrence};
use super::multi_index::{basis_size, total_degree};
use crate::error::{Error, Result};
use nalgebra::DMatrix;

/// Highest accepted total degree. The recurrence is stable well beyond, but
/// designs and fits grow as (p + 1)^n and nobody needs more to see a surrogate fail.
pub const MAX_ORDER: usize = 30;

/// Largest accepted number of basis terms S. A fit needs Q ≥ S points and an
/// SVD of the Q × S design matrix; at S = 2000 that is already tens of MB
/// and many seconds, more would only exhaust memory (especially in wasm).
pub const MAX_BASIS_SIZE: usize = 2000;

#[derive(Debug, Clone, PartialEq)]
pub struct PceBasis {
    dims: Vec<Jacobi>,
    order: usize,
    indices: Vec<Vec<usize>>,
    /// The same multi-indices, term-major in one allocation, for the hot loop.
    flat: Vec<usize>,
    recurrences: Vec<Recurrence>,
}

impl PceBasis {
    /// One Jacobi family per uncertain dimension (n ≥ 1), total degree `order`.
    pub fn new(dims: Vec<Jacobi>, order: usize) -> Result<PceBasis> {
        if dims.is_empty() {
            return Err(Error::new(
                "uncertain",
                "no uncertain parameter given (need at least one)",
            ));
        }
        if order > MAX_ORDER {
            return Err(Error::new(
                "order",
                format!("{order} is above the maximum {MAX_ORDER}"),
            ));
        }
        let n = dims.len();
        let size = basis_size(n, order);
        if size > MAX_BASIS_SIZE {
            return Err(Error::new(
                "order",
                format!(
                    "{order} with {n} uncertain parameters gives {} basis terms, above the maximum {MAX_BASIS_SIZE}",
                    if size == usize::MAX { "too many".to_string() } else { size.to_string() }
                ),
            ));
        }
        let indices = total_degree(n, order);
        let flat = indices.iter().flatten().copied().collect();
        let recurrences = dims.iter().map(|j| j.recurrence(order)).collect();
        Ok(PceBasis {
            dims,
            order,
            indices,
            flat,
            recurrences,
        })
    }

    /// The terms of `full` at `keep` (positions in its graded order, the
    /// constant first): the compact basis of a sparse surrogate, so sampling
    /// it costs its terms only.
    pub fn subset(full: &PceBasis, keep: &[usize]) -> Result<PceBasis> {
        if keep.first() != Some(&0) || keep.iter().any(|&j| j >= full.size()) {
            return Err(Error::new(
                "terms",
                "a sub-basis starts with the constant and keeps terms of the basis",
            ));
        }
        let indices: Vec<Vec<usize>> = keep.iter().map(|&j| full.indices[j].clone()).collect();
        let flat = indices.iter().flatten().copied().collect();
        Ok(PceBasis {
            dims: full.dims.clone(),
            order: full.order,
            indices,
            flat,
            recurrences: full.recurrences.clone(),
        })
    }

    /// S, the number of basis terms.
    pub fn size(&self) -> usize {
        self.indices.len()
    }

    pub fn n_dims(&self) -> usize {
        self.dims.len()
    }

    pub fn order(&self) -> usize {
        self.order
    }

    /// The largest total degree among its terms: a sparse sub-basis's may be
    /// below [`order`](Self::order), the degree of the basis it came from.
    pub fn degree(&self) -> usize {
        self.indices
            .iter()
            .map(|i| i.iter().sum::<usize>())
            .max()
            .unwrap_or(0)
    }

    pub fn dims(&self) -> &[Jacobi] {
        &self.dims
    }

    /// Multi-indices in graded order; index 0 is the constant term.
    pub fn indices(&self) -> &[Vec<usize>] {
        &self.indices
    }

    /// Ψ_0 … Ψ_{S−1} at one point ζ (length n, finite) into `out` (length S).
    pub fn eval(&self, zeta: &[f64], out: &mut [f64]) -> Result<()> {
        if zeta.len() != self.n_dims() {
            return Err(Error::new(
                "zeta",
                format!(
                    "point has {} coordinates but the basis has {} dimensions",
                    zeta.len(),
                    self.n_dims()
                ),
            ));
        }
        if let Some(z) = zeta.iter().find(|z| !z.is_finite()) {
            return Err(Error::new("zeta", format!("coordinate {z} is not finite")));
        }
        if out.len() != self.size() {
            return Err(Error::new(
                "out",
                format!(
                    "output has length {} but the basis has {} terms",
                    out.len(),
                    self.size()
                ),
            ));
        }
        self.evaluator().eval(zeta, out);
        Ok(())
    }

    /// Reusable scratch for evaluating many points without allocating per point.
    pub(crate) fn evaluator(&self) -> BasisEvaluator<'_> {
        BasisEvaluator {
            basis: self,
            table: vec![0.0; self.n_dims() * (self.order + 1)],
        }
    }

    /// The matrix with row i = Ψ(ζ_i), for points already checked to have n
    /// coordinates each. A block of rows at a time: the 1-D polynomials of
    /// the block's points first, then each term as a run of its column,
    /// multiplied in the order of [`BasisEvaluator::eval`] (the same bits)
    /// but over the block's points together rather than point by point.
    pub(crate) fn matrix(&self, points: &[Vec<f64>]) -> DMatrix<f64> {
        let (n, s, dims) = (points.len(), self.size(), self.n_dims());
        let stride = self.order + 1;
        // zeroed by the allocator: its pages are written once, below
        let mut m = DMatrix::from_vec(n, s, vec![0.0; n * s]);
        let mut table = vec![0.0; dims * stride * ROW_BLOCK];
        let mut one = vec![0.0; stride];
        for start in (0..n).step_by(ROW_BLOCK) {
            let rows = ROW_BLOCK.min(n - start);
            // table[(k·(p+1) + d)·rows + r] = ψ^{(k)}_d(ζ_k) at point start + r
            for (r, z) in points[start..start + rows].iter().enumerate() {
                for (k, (rec, &zk)) in self.recurrences.iter().zip(z).enumerate() {
                    rec.eval(zk, &mut one);
                    for (d, &v) in one.iter().enumerate() {
                        table[(k * stride + d) * rows + r] = v;
                    }
                }
            }
            for (j, alpha) in self.flat.chunks_exact(dims).enumerate() {
                let col = &mut m.as_mut_slice()[j * n + start..j * n + start + rows];
                col.fill(1.0);
                for (k, &d) in alpha.iter().enumerate() {
                    let psi = &table[(k * stride + d) * rows..(k * stride + d + 1) * rows];
                    for (v, &t) in col.iter_mut().zip(psi) {
                        *v *= t;
                    }
                }
            }
        }
        m
    }
}

/// Points per block of [`PceBasis::matrix`]: the block's 1-D polynomials
/// and a column's run stay in cache.
const ROW_BLOCK: usize = 256;

pub(crate) struct BasisEvaluator<'a> {
    basis: &'a PceBasis,
    /// ψ^{(k)}_d(ζ_k) at [k·(p+1) + d].
    table: Vec<f64>,
}

impl BasisEvaluator<'_> {
    /// Unchecked: `zeta.len() == n`, `out.len() == S`.
    #[inline]
    pub(crate) fn eval(&mut self, zeta: &[f64], out: &mut [f64]) {
        let b = self.basis;
        let stride = b.order + 1;
        for (k, (rec, z)) in b.recurrences.iter().zip(zeta).enumerate() {
            debug_assert_eq!(rec.degree(), b.order);
            rec.eval(*z, &mut self.table[k * stride..(k + 1) * stride]);
        }
        let n = b.n_dims();
        for (o, alpha) in out.iter_mut().zip(b.flat.chunks_exact(n)) {
            let mut v = 1.0;
            for (k, &d) in alpha.iter().enumerate() {
                v *= self.table[k * stride + d];
            }
            *o = v;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn product_of_one_dimensional_polynomials() {
        let j1 = Jacobi::new(1.0, 1.0).unwrap();
        let j2 = Jacobi::new(2.0, 0.5).unwrap();
        let b = PceBasis::new(vec![j1, j2], 3).unwrap();
        assert_eq!(b.size(), 10);
        let z = [0.3, -0.6];
        let mut out = vec![0.0; 10];
        b.eval(&z, &mut out).unwrap();
        let (mut p1, mut p2) = ([0.0; 4], [0.0; 4]);
        j1.eval_all(3, z[0], &mut p1);
        j2.eval_all(3, z[1], &mut p2);
        for (idx, v) in b.indices().iter().zip(&out) {
            assert!((v - p1[idx[0]] * p2[idx[1]]).abs() < 1e-14);
        }
        assert_eq!(out[0], 1.0);
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn the_matrix_rows_are_the_points_evaluations_bit_for_bit() {
        // Enough points for several row blocks and a last one shorter: every
        // row must be `eval` at its point, bit for bit.
        let dims = vec![
            Jacobi::new(1.0, 1.0).unwrap(),
            Jacobi::new(2.0, 0.5).unwrap(),
            Jacobi::uniform(),
        ];
        let b = PceBasis::new(dims, 4).unwrap();
        let n = 1000;
        let pts: Vec<Vec<f64>> = (0..n)
            .map(|i| {
                let u = (i as f64 + 0.5) / n as f64;
                vec![
                    2.0 * u - 1.0,
                    1.0 - 2.0 * (u * 7.0).fract(),
                    (u * 13.0).fract() * 2.0 - 1.0,
                ]
            })
            .collect();
        let m = b.matrix(&pts);
        let mut row = vec![0.0; b.size()];
        for (i, z) in pts.iter().enumerate() {
            b.eval(z, &mut row).unwrap();
            for (j, v) in row.iter().enumerate() {
                assert_eq!(m[(i, j)].to_bits(), v.to_bits(), "point {i}, term {j}");
            }
        }
        assert_eq!(b.matrix(&pts[..3]).nrows(), 3);
        assert_eq!(b.matrix(&[]).nrows(), 0);
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn refusals_name_the_field() {
        let u = Jacobi::uniform();
        assert_eq!(PceBasis::new(vec![], 2).unwrap_err().field, "uncertain");
        assert_eq!(PceBasis::new(vec![u], MAX_ORDER + 1).unwrap_err().field, "order");
        assert_eq!(PceBasis::new(vec![u; 12], 12).unwrap_err().field, "order");
        let b = PceBasis::new(vec![u; 2], 2).unwrap();
        let mut out = vec![0.0; 6];
        assert_eq!(b.eval(&[0.0], &mut out).unwrap_err().field, "zeta");
        assert_eq!(b.eval(&[0.0, f64::NAN], &mut out).unwrap_err().field, "zeta");
        assert_eq!(b.eval(&[0.0, 0.0], &mut out[..5]).unwrap_err().field, "out");
        // Order 0 is a valid (constant) surrogate.
        assert_eq!(PceBasis::new(vec![u; 3], 0).unwrap().size(), 1);
    }
}
