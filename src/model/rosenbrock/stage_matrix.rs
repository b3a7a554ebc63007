//! The stage systems (I/(hγ) − J)·k = r of a Rosenbrock step: one LU per
//! step attempt, one solve per stage, in plain IEEE arithmetic so that
//! native and wasm runs stay bit-identical (see the parent module).

use nalgebra::SMatrix;

/// The iteration matrix E = I/(hγ) − J of one step attempt, factorised,
/// and the solves E·k = r of its stages. Kept in place from step to step
/// (no copy of the matrices per attempt).
///
/// For a second-order problem ([`Problem::SECOND_ORDER`]) row 2i of J is
/// the unit vector of component 2i + 1, so with s = 1/(hγ), K = ∂a/∂q and
/// C = ∂a/∂q̇ (a the accelerations, rows 2i + 1 of f) the system
/// s·k_q − k_v = r_q, −K·k_q + (s·I − C)·k_v = r_v is exactly
/// (s·I − C − hγ·K)·k_v = r_v + hγ·K·r_q, then k_q = hγ·(r_q + k_v):
/// one LU of N/2 unknowns instead of N (an eighth of the work) and solves
/// a quarter of the size, the Schur complement of the velocity block
/// (Hairer & Wanner, Solving ODEs II, §IV.7 on second-order problems). In
/// exact arithmetic the same k; the rounding differs.
pub(super) struct StageMatrix<const N: usize> {
    /// The LU factors (of the reduced matrix in its top-left N/2 × N/2
    /// corner when `second_order`).
    lu: [[f64; N]; N],
    perm: [usize; N],
    /// 1/U_ii: the back-substitution multiplies (a division's latency,
    /// five in a chain per solve and eight solves per step, was the
    /// larger part of the solves' time; measured in docs/integrator.md).
    inv_diagonal: [f64; N],
    second_order: bool,
    /// hγ and hγ·K (top-left N/2 × N/2), for the second-order form.
    h_gamma: f64,
    scaled_stiffness: [[f64; N]; N],
}

// Index loops: the elimination reads like the textbook's, in its order.
#[allow(clippy::needless_range_loop)]
impl<const N: usize> StageMatrix<N> {
    pub(super) fn new(second_order: bool) -> Self {
        assert!(!second_order || N % 2 == 0, "a second-order state has pairs");
        StageMatrix {
            lu: [[0.0; N]; N],
            perm: [0; N],
            inv_diagonal: [0.0; N],
            second_order,
            h_gamma: 0.0,
            scaled_stiffness: [[0.0; N]; N],
        }
    }

    /// Factorises I/(hγ) − J; false when it is singular or not finite.
    pub(super) fn factorise(&mut self, jac: &SMatrix<f64, N, N>, h_gamma: f64) -> bool {
        let diagonal = 1.0 / h_gamma;
        self.h_gamma = h_gamma;
        if self.second_order {
            let m = N / 2;
            for i in 0..m {
                for j in 0..m {
                    let k = h_gamma * jac[(2 * i + 1, 2 * j)];
                    self.scaled_stiffness[i][j] = k;
                    let c = jac[(2 * i + 1, 2 * j + 1)];
                    self.lu[i][j] = if i == j { diagonal - c - k } else { -c - k };
                }
            }
            lu_in_place(&mut self.lu, &mut self.perm, &mut self.inv_diagonal, m)
        } else {
            for i in 0..N {
                for j in 0..N {
                    self.lu[i][j] = if i == j {
                        diagonal - jac[(i, j)]
                    } else {
                        -jac[(i, j)]
                    };
                }
            }
            lu_in_place(&mut self.lu, &mut self.perm, &mut self.inv_diagonal, N)
        }
    }

    /// b ← (I/(hγ) − J)⁻¹·b.
    pub(super) fn solve_mut(&self, b: &mut [f64; N]) {
        if self.second_order {
            let m = N / 2;
            let mut v = [0.0; N];
            for i in 0..m {
                let mut sum = b[2 * i + 1];
                for j in 0..m {
                    sum += self.scaled_stiffness[i][j] * b[2 * j];
                }
                v[i] = sum;
            }
            lu_solve(&self.lu, &self.perm, &self.inv_diagonal, m, &mut v);
            for i in 0..m {
                b[2 * i] = self.h_gamma * (b[2 * i] + v[i]);
                b[2 * i + 1] = v[i];
            }
        } else {
            lu_solve(&self.lu, &self.perm, &self.inv_diagonal, N, b);
        }
    }
}

/// Gaussian elimination with partial pivoting on the top-left m × m of a
/// plain row-major array, with the pivots' reciprocals in `inv_diagonal`;
/// false when a pivot is zero or not finite.
/// nalgebra's `LU` does the same through generic column views, which for
/// a 10×10 matrix factorised every step cost more than the arithmetic
/// (docs/integrator.md); the pivot order and the operations are fixed
/// (no `mul_add`), so the result is the same on every target.
#[allow(clippy::needless_range_loop)]
fn lu_in_place<const N: usize>(
    a: &mut [[f64; N]; N],
    perm: &mut [usize; N],
    inv_diagonal: &mut [f64; N],
    m: usize,
) -> bool {
    for (i, p) in perm.iter_mut().enumerate() {
        *p = i;
    }
    for col in 0..m {
        let mut pivot = col;
        for row in col + 1..m {
            if a[row][col].abs() > a[pivot][col].abs() {
                pivot = row;
            }
        }
        let p = a[pivot][col];
        if !(p.is_finite() && p != 0.0) {
            return false;
        }
        a.swap(col, pivot);
        perm.swap(col, pivot);
        let inv = 1.0 / p;
        inv_diagonal[col] = inv;
        for row in col + 1..m {
            let factor = a[row][col] * inv;
            a[row][col] = factor;
            for j in col + 1..m {
                a[row][j] -= factor * a[col][j];
            }
        }
    }
    true
}

/// x ← (LU)⁻¹·x on the first m components, with the factors of [`lu_in_place`].
#[allow(clippy::needless_range_loop)]
fn lu_solve<const N: usize>(
    lu: &[[f64; N]; N],
    perm: &[usize; N],
    inv_diagonal: &[f64; N],
    m: usize,
    x: &mut [f64; N],
) {
    let b = *x;
    for i in 0..m {
        x[i] = b[perm[i]];
    }
    for i in 0..m {
        let mut v = x[i];
        for j in 0..i {
            v -= lu[i][j] * x[j];
        }
        x[i] = v;
    }
    for i in (0..m).rev() {
        let mut v = x[i];
        for j in i + 1..m {
            v -= lu[i][j] * x[j];
        }
        x[i] = v * inv_diagonal[i];
    }
}
