//! Collocation designs: where in ζ-space the deterministic model is run.
//!
//! Low-discrepancy and random schemes produce uniform u ∈ (0, 1)^n that are
//! mapped to ζ through each dimension's inverse Beta CDF, so the points
//! follow the input distribution; the Gauss scheme uses the tensor
//! Gauss–Jacobi nodes directly (docs/MODEL.md §12).

use super::basis::MAX_ORDER;
use super::jacobi::{gauss_rule, Jacobi};
use crate::error::{Error, Result};
use rand::{RngCore, SeedableRng};
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Most collocation points a design may have: each costs one full
/// simulation, and the design matrix is Q × S.
pub const MAX_POINTS: usize = 100_000;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Scheme {
    /// The paper's advice for few dimensions, and the default.
    #[default]
    Hammersley,
    Halton,
    /// Seeded Pcg64: the same seed gives the same points on every platform.
    Random,
    /// Tensor Gauss–Jacobi nodes, (order + 1)^n points.
    Gauss,
}

impl Scheme {
    pub const ALL: [Scheme; 4] = [Scheme::Hammersley, Scheme::Halton, Scheme::Random, Scheme::Gauss];

    /// The lowercase name used in configs and on the command line.
    pub fn id(self) -> &'static str {
        match self {
            Scheme::Hammersley => "hammersley",
            Scheme::Halton => "halton",
            Scheme::Random => "random",
            Scheme::Gauss => "gauss",
        }
    }
}

impl fmt::Display for Scheme {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.id())
    }
}

impl FromStr for Scheme {
    type Err = Error;

    fn from_str(s: &str) -> Result<Scheme> {
        Scheme::ALL
            .into_iter()
            .find(|sc| sc.id().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| {
                Error::new(
                    "scheme",
                    format!("'{s}' is not one of hammersley, halton, random, gauss"),
                )
            })
    }
}

/// The paper's number of collocation points: Q = 3S for one uncertain
/// parameter, 2S otherwise (15, 30, 70 for S = 5, 15, 35).
pub fn default_points(n_dims: usize, size: usize) -> usize {
    if n_dims == 1 {
        size.saturating_mul(3)
    } else {
        size.saturating_mul(2)
    }
}

/// The Q collocation points ζ_i ∈ [−1, 1]^n, one `Vec` of n coordinates each.
///
/// `q` is the number of points for Hammersley, Halton and Random; Gauss
/// ignores it (its count is (order + 1)^n). `order` matters only for Gauss,
/// `seed` only for Random. Whether Q ≥ S is checked by
/// [`crate::uq::fit::Collocation::new`], which sees the basis.
pub fn collocation_points(
    scheme: Scheme,
    dims: &[Jacobi],
    q: usize,
    order: usize,
    seed: u64,
) -> Result<Vec<Vec<f64>>> {
    let n = dims.len();
    if n == 0 {
        return Err(Error::new(
            "uncertain",
            "no uncertain parameter given (need at least one)",
        ));
    }
    if scheme == Scheme::Gauss {
        return gauss_tensor(dims, order);
    }
    if q == 0 || q > MAX_POINTS {
        return Err(Error::new(
            "points",
            format!("{q} is outside the allowed range 1..={MAX_POINTS}"),
        ));
    }
    let mut pts = Vec::with_capacity(q);
    match scheme {
        Scheme::Hammersley | Scheme::Halton => {
            let bases = first_primes(n);
            for i in 0..q {
                let point = dims
                    .iter()
                    .enumerate()
                    .map(|(k, j)| {
                        let u = match (scheme, k) {
                            (Scheme::Hammersley, 0) => (i as f64 + 0.5) / q as f64,
                            (Scheme::Hammersley, _) => radical_inverse(i as u64 + 1, bases[k - 1]),
                            _ => radical_inverse(i as u64 + 1, bases[k]),
                        };
                        j.inverse_cdf(u)
                    })
                    .collect();
                pts.push(point);
            }
        }
        Scheme::Random => {
            let mut rng = Pcg64::seed_from_u64(seed);
            for _ in 0..q {
                let mut point = vec![0.0; n];
                random_zeta(&mut rng, dims, &mut point);
                pts.push(point);
            }
        }
        Scheme::Gauss => unreachable!("handled above"),
    }
    Ok(pts)
}

/// A u strictly inside (0, 1) from 52 random bits: (k + ½)/2^52 is exact in
/// a double (53 significant bits) and never hits 0 or 1, so the inverse CDF never returns an endpoint where a Beta density
/// with α or β < 0 is infinite. Integer arithmetic plus one exact scaling:
/// identical on every platform.
#[inline]
pub(crate) fn open_unit(bits: u64) -> f64 {
    ((bits >> 12) as f64 + 0.5) * (1.0 / (1u64 << 52) as f64)
}

/// One input's N samples on a grid: ζ at the midpoints (i + ½)/N of its
/// probability scale, the adaptive study's surrogate samples with one input
/// (their distribution is certainly within d/(2N) of a degree-d surrogate's,
/// `ks_bound`). In a scrambled order, the stride `GRID_STRIDE` or the next
/// one coprime to N, so that any prefix is spread over the whole range
/// (`pdf`'s pooled range reads a prefix) and consecutive values do not
/// fall into one histogram bucket after another.
pub fn midpoint_grid(dim: &Jacobi, n: usize) -> Vec<f64> {
    if n == 0 {
        return Vec::new();
    }
    let stride = (GRID_STRIDE..)
        .find(|&s| gcd(s, n) == 1)
        .expect("a stride coprime to n exists");
    (0..n)
        .map(|i| dim.inverse_cdf((((i * stride) % n) as f64 + 0.5) / n as f64))
        .collect()
}

/// A prime near N / e² for the default N = 50 000.
const GRID_STRIDE: usize = 6_761;

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// One random point of the input distribution into `out` (length n).
#[inline]
pub(crate) fn random_zeta(rng: &mut Pcg64, dims: &[Jacobi], out: &mut [f64]) {
    for (o, j) in out.iter_mut().zip(dims) {
        *o = j.inverse_cdf(open_unit(rng.next_u64()));
    }
}

fn gauss_tensor(dims: &[Jacobi], order: usize) -> Result<Vec<Vec<f64>>> {
    if order > MAX_ORDER {
        return Err(Error::new(
            "order",
            format!("{order} is above the maximum {MAX_ORDER}"),
        ));
    }
    let m = order + 1;
    let count = (0..dims.len()).try_fold(1usize, |acc, _| acc.checked_mul(m).filter(|&c| c <= MAX_POINTS));
    let Some(count) = count else {
        return Err(Error::new(
            "points",
            format!(
                "a gauss design of order {order} in {} dimensions has {m}^{} points, above the maximum {MAX_POINTS}",
                dims.len(),
                dims.len()
            ),
        ));
    };
    let rules: Vec<Vec<f64>> = dims.iter().map(|j| gauss_rule(j, m).0).collect();
    // Point i's digits in base m select the node of each dimension, first
    // dimension fastest.
    let pts = (0..count)
        .map(|i| {
            let mut rest = i;
            rules
                .iter()
                .map(|nodes| {
                    let x = nodes[rest % m];
                    rest /= m;
                    x
                })
                .collect()
        })
        .collect();
    Ok(pts)
}

/// Van der Corput radical inverse: the base-b digits of i mirrored about the
/// radix point. In (0, 1) for i ≥ 1.
pub fn radical_inverse(mut i: u64, base: u64) -> f64 {
    let b = base as f64;
    let mut inv_base = 1.0 / b;
    let mut r = 0.0;
    while i > 0 {
        r += (i % base) as f64 * inv_base;
        i /= base;
        inv_base /= b;
    }
    r
}

/// The first `n` primes 2, 3, 5, … (trial division; n is the number of
/// uncertain parameters, small).
pub(crate) fn first_primes(n: usize) -> Vec<u64> {
    let mut primes: Vec<u64> = Vec::with_capacity(n);
    let mut c = 2u64;
    while primes.len() < n {
        if primes.iter().take_while(|&&p| p * p <= c).all(|&p| c % p != 0) {
            primes.push(c);
        }
        c += 1;
    }
    primes
}

#[cfg(test)]
mod tests {
    use super::*;

    fn uniform(n: usize) -> Vec<Jacobi> {
        vec![Jacobi::uniform(); n]
    }

    /// ζ = 2u − 1 exactly for the uniform family, so u is recoverable.
    fn u_of(pts: &[Vec<f64>]) -> Vec<Vec<f64>> {
        pts.iter()
            .map(|p| p.iter().map(|z| 0.5 * (z + 1.0)).collect())
            .collect()
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn radical_inverses_by_hand() {
        let r = |i, b| radical_inverse(i, b);
        assert_eq!([r(1, 2), r(2, 2), r(3, 2)], [0.5, 0.25, 0.75]);
        assert!((r(1, 3) - 1.0 / 3.0).abs() < 1e-16);
        assert!((r(2, 3) - 2.0 / 3.0).abs() < 1e-16);
        assert!((r(3, 3) - 1.0 / 9.0).abs() < 1e-16);
        assert!((r(4, 3) - 4.0 / 9.0).abs() < 1e-16);
        assert_eq!(first_primes(5), vec![2, 3, 5, 7, 11]);
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn halton_first_points_by_hand() {
        let u = u_of(&collocation_points(Scheme::Halton, &uniform(3), 3, 4, 0).unwrap());
        let want = [
            [0.5, 1.0 / 3.0, 0.2],
            [0.25, 2.0 / 3.0, 0.4],
            [0.75, 1.0 / 9.0, 0.6],
        ];
        for (got, want) in u.iter().zip(&want) {
            for (g, w) in got.iter().zip(want) {
                assert!((g - w).abs() < 1e-15, "{got:?} vs {want:?}");
            }
        }
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn hammersley_first_points_by_hand() {
        let u = u_of(&collocation_points(Scheme::Hammersley, &uniform(3), 4, 4, 0).unwrap());
        let want = [
            [0.125, 0.5, 1.0 / 3.0],
            [0.375, 0.25, 2.0 / 3.0],
            [0.625, 0.75, 1.0 / 9.0],
            [0.875, 0.125, 4.0 / 9.0],
        ];
        for (got, want) in u.iter().zip(&want) {
            for (g, w) in got.iter().zip(want) {
                assert!((g - w).abs() < 1e-15, "{got:?} vs {want:?}");
            }
        }
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn beta_mapping_follows_the_inverse_cdf() {
        let j = Jacobi::new(1.0, 1.0).unwrap();
        let pts = collocation_points(Scheme::Halton, &[j], 3, 4, 0).unwrap();
        // Beta(2, 2) median is ½ ↔ ζ = 0; F(x) = x²(3 − 2x) = ¼ at ζ(u = ¼).
        assert!(pts[0][0].abs() < 1e-14);
        let x = 0.5 * (pts[1][0] + 1.0);
        assert!((x * x * (3.0 - 2.0 * x) - 0.25).abs() < 1e-13);
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn random_is_reproducible_and_inside() {
        let dims = [Jacobi::new(-0.5, -0.5).unwrap(), Jacobi::new(3.0, 1.0).unwrap()];
        let a = collocation_points(Scheme::Random, &dims, 50, 4, 7).unwrap();
        let b = collocation_points(Scheme::Random, &dims, 50, 4, 7).unwrap();
        let c = collocation_points(Scheme::Random, &dims, 50, 4, 8).unwrap();
        assert_eq!(a, b);
        assert_ne!(a, c);
        assert!(a.iter().flatten().all(|z| z.abs() <= 1.0));
        assert!(open_unit(0) > 0.0 && open_unit(u64::MAX) < 1.0);
        // Pinned bits: Pcg64 from seed 7 is fixed by rand_pcg's stream
        // definition; this guards against an accidental change of generator.
        let mut rng = Pcg64::seed_from_u64(7);
        let first = open_unit(rng.next_u64());
        let uni = collocation_points(Scheme::Random, &uniform(1), 1, 0, 7).unwrap();
        assert_eq!(uni[0][0], 2.0 * first - 1.0);
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn gauss_tensor_counts_and_nodes() {
        let dims = uniform(2);
        let pts = collocation_points(Scheme::Gauss, &dims, 0, 2, 0).unwrap();
        assert_eq!(pts.len(), 9);
        // 3-point Gauss–Legendre: 0, ±√(3/5).
        let r = (0.6f64).sqrt();
        assert!((pts[0][0] + r).abs() < 1e-14 && (pts[0][1] + r).abs() < 1e-14);
        assert_eq!(pts[4], vec![0.0, 0.0]);
        assert!((pts[5][0] - r).abs() < 1e-14 && pts[5][1] == 0.0);
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn refusals_name_the_field() {
        assert_eq!(
            collocation_points(Scheme::Halton, &[], 5, 2, 0)
                .unwrap_err()
                .field,
            "uncertain"
        );
        assert_eq!(
            collocation_points(Scheme::Halton, &uniform(1), 0, 2, 0)
                .unwrap_err()
                .field,
            "points"
        );
        assert_eq!(
            collocation_points(Scheme::Gauss, &uniform(8), 0, 9, 0)
                .unwrap_err()
                .field,
            "points"
        );
        assert_eq!(
            collocation_points(Scheme::Gauss, &uniform(1), 0, 99, 0)
                .unwrap_err()
                .field,
            "order"
        );
        assert_eq!("Gauss".parse::<Scheme>().unwrap(), Scheme::Gauss);
        assert_eq!("sobol".parse::<Scheme>().unwrap_err().field, "scheme");
        assert_eq!(
            serde_json::to_string(&Scheme::Hammersley).unwrap(),
            "\"hammersley\""
        );
        assert_eq!(default_points(1, 5), 15);
        assert_eq!(default_points(3, 35), 70);
    }
}
