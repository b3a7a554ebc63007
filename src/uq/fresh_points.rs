//! Fresh input points for validation and direct sampling: the Halton
//! sequence continued past a design, randomised by one seeded
//! Cranley–Patterson shift per dimension.
//!
//! Nested: the first k points of a longer request are the k points of a
//! shorter one, so a study can ask for more and keep what it has. Each point
//! is uniform on (0, 1)^n before the inverse Beta CDF (the shift makes it
//! so), which is what the error bounds of `ks_bound` need of a single point;
//! the points are more evenly spread than independent ones.
//!
//! With one input the sequence may begin with a level of the nested grid
//! of the input's quantiles (`grid_bound`, [`FreshPoints::with_grid`]):
//! point k is then grid point k below the grid's size, and Halton point
//! k − size after it, so k still names one point whatever the caller.

use super::design::{first_primes, radical_inverse};
use super::grid_bound::nested_u;
use super::jacobi::Jacobi;
use rand::{RngCore, SeedableRng};
use rand_pcg::Pcg64;

/// A seeded, shifted Halton sequence in ζ-space starting at Halton index `start`.
#[derive(Debug, Clone)]
pub struct FreshPoints {
    dims: Vec<Jacobi>,
    bases: Vec<u64>,
    shift: Vec<f64>,
    start: u64,
    /// Points of the one input's quantile grid before the Halton points.
    grid: usize,
    /// That grid's base (its level 0's midpoints) and the runs of it to
    /// skip (those already made: the design's).
    grid_base: usize,
    grid_skip: usize,
}

impl FreshPoints {
    /// Points `start + 1, start + 2, …` of the Halton sequence (index 0 is
    /// never used: its radical inverse is 0), shifted by a seeded offset.
    pub fn new(dims: &[Jacobi], start: usize, seed: u64) -> FreshPoints {
        // A stream of its own, apart from the design's and the PDF's samples.
        let mut rng = Pcg64::seed_from_u64(seed ^ 0x6672_6573_685f_7074);
        let shift = dims
            .iter()
            .map(|_| (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
            .collect();
        FreshPoints {
            dims: dims.to_vec(),
            bases: first_primes(dims.len()),
            shift,
            start: start as u64,
            grid: 0,
            grid_base: 1,
            grid_skip: 0,
        }
    }

    /// The same sequence after `count` points of the one input's nested
    /// quantile grid on `base` midpoints (`grid_bound::nested_u`), its first
    /// `skip` runs left out (made already); no grid with several inputs.
    pub fn with_grid(self, base: usize, skip: usize, count: usize) -> FreshPoints {
        let grid = if self.dims.len() == 1 { count } else { 0 };
        FreshPoints {
            grid,
            grid_base: base.max(1),
            grid_skip: skip,
            ..self
        }
    }

    /// The grid points at the start of the sequence.
    pub fn grid(&self) -> usize {
        self.grid
    }

    /// Points `from..from + count` of the sequence.
    pub fn take(&self, from: usize, count: usize) -> Vec<Vec<f64>> {
        (from..from + count).map(|i| self.point(i)).collect()
    }

    fn point(&self, i: usize) -> Vec<f64> {
        if i < self.grid {
            return vec![self.dims[0].inverse_cdf(nested_u(self.grid_base, self.grid_skip + i))];
        }
        let index = self.start + (i - self.grid) as u64 + 1;
        self.dims
            .iter()
            .zip(&self.bases)
            .zip(&self.shift)
            .map(|((jacobi, &b), &s)| {
                let u = radical_inverse(index, b) + s;
                let u = if u >= 1.0 { u - 1.0 } else { u };
                // Strictly inside (0, 1): the inverse CDF is finite there for any α, β.
                let tiny = 1.0 / (1u64 << 53) as f64;
                jacobi.inverse_cdf(u.clamp(tiny, 1.0 - tiny))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn a_grid_comes_first_and_the_halton_points_follow_unchanged() {
        let dims = vec![Jacobi::new(1.0, 2.0).unwrap()];
        let plain = FreshPoints::new(&dims, 15, 4);
        let f = FreshPoints::new(&dims, 15, 4).with_grid(1, 0, 27);
        let pts = f.take(0, 60);
        for (k, p) in pts[..27].iter().enumerate() {
            assert_eq!(p[0], dims[0].inverse_cdf(nested_u(1, k)), "grid point {k}");
        }
        let on15 = FreshPoints::new(&dims, 15, 4).with_grid(15, 15, 30);
        assert_eq!(on15.take(0, 1)[0][0], dims[0].inverse_cdf(0.5 / 45.0));
        assert_eq!(on15.take(30, 5), plain.take(0, 5));
        assert_eq!(pts[27..].to_vec(), plain.take(0, 33));
        assert_eq!(f.take(20, 15), pts[20..35].to_vec());
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn nested_seeded_and_evenly_spread() {
        let dims = vec![Jacobi::uniform(); 2];
        let f = FreshPoints::new(&dims, 30, 5);
        let long = f.take(0, 200);
        assert_eq!(f.take(0, 50), long[..50].to_vec());
        assert_eq!(f.take(50, 10), long[50..60].to_vec());
        assert_eq!(FreshPoints::new(&dims, 30, 5).take(0, 200), long);
        assert_ne!(FreshPoints::new(&dims, 30, 6).take(0, 5), long[..5].to_vec());
        // no grid with two inputs
        assert_eq!(
            FreshPoints::new(&dims, 30, 5).with_grid(1, 0, 9).take(0, 200),
            long
        );
        // Uniform ζ: every quarter of each axis holds close to a quarter of the points.
        for k in 0..2 {
            for q in 0..4 {
                let lo = -1.0 + 0.5 * q as f64;
                let c = long.iter().filter(|p| p[k] >= lo && p[k] < lo + 0.5).count();
                assert!((c as i64 - 50).abs() <= 3, "dim {k} quarter {q}: {c}");
            }
        }
    }
}
