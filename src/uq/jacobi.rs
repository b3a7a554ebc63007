//! One-dimensional Jacobi polynomials, orthonormal under the Beta *probability*
//! density ∝ (1 − ζ)^α (1 + ζ)^β on [−1, 1] (docs/MODEL.md §11–12), their Gauss rule,
//! and the input distribution's CDF and inverse CDF.
//!
//! ζ = 2x − 1 with x ~ Beta(β + 1, α + 1) on [0, 1]: 1 + ζ = 2x carries the
//! exponent β, 1 − ζ = 2(1 − x) carries α.
//!
//! The polynomials come from the three-term recurrence of the *orthonormal*
//! family, ζ ψ_k = b_{k+1} ψ_{k+1} + a_k ψ_k + b_k ψ_{k−1}. Its coefficients
//! already contain the normalisation (b_k² is the ratio of consecutive
//! squared norms of the classical P_k^{(α,β)}, i.e. the Γ-function ratio
//! h_k/h_{k−1} written out), so no Γ of large arguments is ever formed and the
//! values stay O(1)-accurate up to p ≈ 20 and beyond, where scaling the
//! classical polynomials by √h_k would lose digits. The tests check the result
//! against the classical polynomials normalised with `ln_gamma`.

use crate::error::{Error, Result};
use nalgebra::{DMatrix, SymmetricEigen};
use statrs::distribution::{Beta, ContinuousCDF};

/// Largest accepted shape exponent. Beyond it the Beta density is a spike of
/// width ~1/√α, nothing a user means by "uncertain", and statrs' incomplete
/// Beta routines are untested there.
pub const MAX_EXPONENT: f64 = 1000.0;

/// How far in u a quantile from statrs may miss the CDF's bracket before it
/// is bisected again: its ordinary error is far below, the misses it makes
/// next to an end far above (1e-3 to 1e-2).
const QUANTILE_SLACK: f64 = 1e-9;

/// A Jacobi family (α, β). Fields are private so that every value in use has
/// passed [`Jacobi::new`]'s checks; read them with [`Jacobi::alpha`] and
/// [`Jacobi::beta`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jacobi {
    alpha: f64,
    beta: f64,
}

impl Jacobi {
    /// α, β > −1 (the density must be integrable) and ≤ [`MAX_EXPONENT`].
    pub fn new(alpha: f64, beta: f64) -> Result<Jacobi> {
        check_exponent("alpha", alpha)?;
        check_exponent("beta", beta)?;
        Ok(Jacobi { alpha, beta })
    }

    /// Legendre: the uniform distribution on [−1, 1].
    pub fn uniform() -> Jacobi {
        Jacobi {
            alpha: 0.0,
            beta: 0.0,
        }
    }

    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    pub fn beta(&self) -> f64 {
        self.beta
    }

    /// Diagonal recurrence coefficient a_k = E[ζ ψ_k²].
    fn a(&self, k: usize) -> f64 {
        let (al, be) = (self.alpha, self.beta);
        if k == 0 {
            // The general formula is 0/0 when α + β = 0.
            return (be - al) / (al + be + 2.0);
        }
        let s = 2.0 * k as f64 + al + be;
        (be - al) * (be + al) / (s * (s + 2.0))
    }

    /// Off-diagonal recurrence coefficient b_k = E[ζ ψ_k ψ_{k−1}] > 0, k ≥ 1.
    fn b(&self, k: usize) -> f64 {
        let (al, be) = (self.alpha, self.beta);
        let kf = k as f64;
        let s = 2.0 * kf + al + be;
        let b2 = if k == 1 {
            // The factor (k + α + β)/(2k + α + β − 1) is 0/0 at α + β = −1.
            4.0 * (1.0 + al) * (1.0 + be) / (s * s * (s + 1.0))
        } else {
            4.0 * kf * (kf + al) * (kf + be) * (kf + al + be) / (s * s * (s + 1.0) * (s - 1.0))
        };
        b2.sqrt()
    }

    /// The recurrence coefficients up to degree `p`, computed once so that a
    /// basis evaluated at thousands of points does no divisions or roots.
    pub(crate) fn recurrence(&self, p: usize) -> Recurrence {
        let a = (0..p).map(|k| self.a(k)).collect();
        // b[k] = b_{k+1}, k = 0..p−1.
        let b: Vec<f64> = (1..=p).map(|k| self.b(k)).collect();
        let inv_b = b.iter().map(|v| 1.0 / v).collect();
        Recurrence { a, b, inv_b }
    }

    /// ψ_0 … ψ_p at `zeta` into `out[0..=p]` (ψ_0 = 1).
    ///
    /// # Panics
    /// If `out.len() < p + 1` (a caller's bug, not user input).
    pub fn eval_all(&self, p: usize, zeta: f64, out: &mut [f64]) {
        // Coefficients on the fly: no allocation per call. Bulk callers
        // (basis, designs) precompute them once via `recurrence`.
        let out = &mut out[..=p];
        out[0] = 1.0;
        if p == 0 {
            return;
        }
        let mut b_k = self.b(1);
        out[1] = (zeta - self.a(0)) / b_k;
        for k in 1..p {
            let b_next = self.b(k + 1);
            out[k + 1] = ((zeta - self.a(k)) * out[k] - b_k * out[k - 1]) / b_next;
            b_k = b_next;
        }
    }

    /// P(ζ_input ≤ zeta). 0 below −1, 1 above 1; NaN for NaN.
    pub fn cdf(&self, zeta: f64) -> f64 {
        if zeta.is_nan() {
            return f64::NAN;
        }
        if zeta <= -1.0 {
            return 0.0;
        }
        if zeta >= 1.0 {
            return 1.0;
        }
        let x = 0.5 * (zeta + 1.0);
        if zeta > 0.0 {
            // The upper half through its tail: 1 − X is Beta(α + 1, β + 1),
            // and 1 − ζ is exact there, while (ζ + 1)/2 rounds the last bits
            // of a ζ near 1 away (ζ = 1 − 2⁻⁵³ gives x = 1), which with
            // α near −1, where a real share of the mass lies that close to
            // 1, made the CDF read 1 too early.
            if let Ok(tail) = Beta::new(self.alpha + 1.0, self.beta + 1.0) {
                return (1.0 - tail.cdf(0.5 * (1.0 - zeta))).clamp(0.0, 1.0);
            }
        }
        match self.beta_distribution() {
            Some(d) => d.cdf(x).clamp(0.0, 1.0),
            None => x,
        }
    }

    /// The ζ with cdf(ζ) = u. u ≤ 0 gives −1, u ≥ 1 gives 1 (statrs would
    /// panic outside [0, 1]); NaN for NaN. Callers that need interior points
    /// pass u strictly inside (0, 1).
    pub fn inverse_cdf(&self, u: f64) -> f64 {
        if u.is_nan() {
            return f64::NAN;
        }
        if u <= 0.0 {
            return -1.0;
        }
        if u >= 1.0 {
            return 1.0;
        }
        if self.alpha == 0.0 && self.beta == 0.0 {
            // Uniform: exact, and spares an iterative inversion.
            return 2.0 * u - 1.0;
        }
        if self.alpha == 1.0 && self.beta == 1.0 {
            return beta22_inverse_cdf(u);
        }
        let z = match self.beta_distribution() {
            Some(d) => {
                let x = d.inverse_cdf(u);
                if x.is_finite() {
                    (2.0 * x - 1.0).clamp(-1.0, 1.0)
                } else {
                    2.0 * u - 1.0
                }
            }
            None => 2.0 * u - 1.0,
        };
        if self.alpha.min(self.beta) < 0.0 {
            self.bracketed(z, u)
        } else {
            z
        }
    }

    /// `z` if the CDF at its neighbouring doubles brackets u, else the ζ
    /// bisection finds. statrs's Beta quantile loses its accuracy where an
    /// exponent below 0 piles the mass up within a few doubles of an end
    /// (by up to 1 % in u; never with both exponents ≥ 0), so such inputs
    /// are checked, at two CDF evaluations each. The check allows statrs's
    /// ordinary error (QUANTILE_SLACK in u): demanding the exact bracket
    /// would send many ordinary quantiles to the slow bisection.
    fn bracketed(&self, z: f64, u: f64) -> f64 {
        let brackets = |z: f64| {
            self.cdf(z.next_down().max(-1.0)) - QUANTILE_SLACK <= u
                && u <= self.cdf(z.next_up().min(1.0)) + QUANTILE_SLACK
        };
        if brackets(z) {
            return z;
        }
        let (mut lo, mut hi) = (-1.0f64, 1.0f64);
        loop {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                return hi;
            }
            if self.cdf(mid) < u {
                lo = mid;
            } else {
                hi = mid;
            }
        }
    }

    /// Beta(β + 1, α + 1) on [0, 1]. Always `Some` for a checked Jacobi; the
    /// Option only keeps this free of `unwrap`.
    fn beta_distribution(&self) -> Option<Beta> {
        Beta::new(self.beta + 1.0, self.alpha + 1.0).ok()
    }
}

/// The paper's default Beta(2, 2), F(x) = x²(3 − 2x), inverted in closed
/// form: the PDF sampler calls this ~10⁴ times, 20× faster than iterating.
/// The cubic's root is x = ½ − sin(π/6 − s) with s = ⅔·asin(√u); written as
/// x = 2 sin(s/2) cos(π/6 − s/2) it has no cancellation in the lower tail,
/// and the upper half uses ζ(u) = −ζ(1 − u) (1 − u is exact there), so the
/// result is as accurate as a ζ near ±1 can be.
fn beta22_inverse_cdf(u: f64) -> f64 {
    let lower = |u: f64| {
        // libm, not the platform's asin/sin/cos, so the design points are the
        // same bits natively and in wasm (see src/model/mod.rs).
        let s = (2.0 / 3.0) * libm::asin(u.sqrt());
        let x = 2.0 * libm::sin(0.5 * s) * libm::cos(std::f64::consts::FRAC_PI_6 - 0.5 * s);
        2.0 * x - 1.0
    };
    if u <= 0.5 {
        lower(u)
    } else {
        -lower(1.0 - u)
    }
}

fn check_exponent(field: &str, v: f64) -> Result<()> {
    if !(v.is_finite() && v > -1.0 && v <= MAX_EXPONENT) {
        return Err(Error::new(
            field,
            format!(
                "{v} is outside the allowed range (-1, {MAX_EXPONENT}] (the Beta density must be integrable)"
            ),
        ));
    }
    Ok(())
}

/// Precomputed orthonormal recurrence of one family up to a fixed degree.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Recurrence {
    a: Vec<f64>,
    b: Vec<f64>,
    inv_b: Vec<f64>,
}

impl Recurrence {
    /// Highest degree this recurrence evaluates.
    pub(crate) fn degree(&self) -> usize {
        self.a.len()
    }

    /// ψ_0 … ψ_{out.len()−1} at `zeta`; `out.len()` must not exceed degree + 1.
    #[inline]
    pub(crate) fn eval(&self, zeta: f64, out: &mut [f64]) {
        let Some(first) = out.first_mut() else {
            return;
        };
        *first = 1.0;
        if out.len() == 1 {
            return;
        }
        out[1] = (zeta - self.a[0]) * self.inv_b[0];
        for k in 1..out.len() - 1 {
            out[k + 1] = ((zeta - self.a[k]) * out[k] - self.b[k - 1] * out[k - 1]) * self.inv_b[k];
        }
    }
}

/// Gauss–Jacobi rule with `n` nodes for the probability density of
/// Jacobi(α, β), by Golub–Welsch: the nodes are the eigenvalues of the
/// symmetric tridiagonal Jacobi matrix of the orthonormal recurrence, the
/// weights the squared first components of its unit eigenvectors (the
/// measure has total mass 1). Nodes ascending, weights summing to 1; exact
/// for polynomials of degree ≤ 2n − 1.
///
/// Returns empty vectors for n = 0 or for (α, β) that [`Jacobi::new`] refuses.
pub fn gauss_jacobi(n: usize, alpha: f64, beta: f64) -> (Vec<f64>, Vec<f64>) {
    match Jacobi::new(alpha, beta) {
        Ok(j) if n > 0 => gauss_rule(&j, n),
        _ => (Vec::new(), Vec::new()),
    }
}

pub(crate) fn gauss_rule(j: &Jacobi, n: usize) -> (Vec<f64>, Vec<f64>) {
    if n == 0 {
        return (Vec::new(), Vec::new());
    }
    let mut m = DMatrix::<f64>::zeros(n, n);
    for k in 0..n {
        m[(k, k)] = j.a(k);
        if k + 1 < n {
            let b = j.b(k + 1);
            m[(k, k + 1)] = b;
            m[(k + 1, k)] = b;
        }
    }
    let eig = SymmetricEigen::new(m);
    let mut pairs: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            let v0 = eig.eigenvectors[(0, i)];
            (eig.eigenvalues[i], v0 * v0)
        })
        .collect();
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
    let (mut nodes, mut weights): (Vec<f64>, Vec<f64>) = pairs.into_iter().unzip();
    if j.alpha == j.beta {
        // Make a symmetric rule exactly symmetric (and its middle node exactly
        // 0), so symmetric designs do not carry eigen-solver round-off.
        for i in 0..n / 2 {
            let k = n - 1 - i;
            let x = 0.5 * (nodes[k] - nodes[i]);
            let w = 0.5 * (weights[i] + weights[k]);
            nodes[i] = -x;
            nodes[k] = x;
            weights[i] = w;
            weights[k] = w;
        }
        if n % 2 == 1 {
            nodes[n / 2] = 0.0;
        }
    }
    let total: f64 = weights.iter().sum();
    for w in &mut weights {
        *w /= total;
    }
    (nodes, weights)
}

#[cfg(test)]
mod tests {
    use super::*;
    use statrs::function::gamma::ln_gamma;

    /// E[ζ^m] for ζ = 2x − 1, x ~ Beta(a, b): binomial expansion of the Beta
    /// raw moments E[x^r] = Π_{i<r} (a + i)/(a + b + i). Independent of the
    /// recurrence.
    /// Also returns Σ|terms|: the alternating sum loses digits, so the tolerance scales with it.
    fn beta_moment(alpha: f64, beta: f64, m: usize) -> (f64, f64) {
        let (a, b) = (beta + 1.0, alpha + 1.0);
        let raw = |r: usize| {
            (0..r)
                .map(|i| (a + i as f64) / (a + b + i as f64))
                .product::<f64>()
        };
        let mut binom = 1.0;
        let (mut sum, mut scale) = (0.0, 0.0);
        for r in 0..=m {
            // C(m, r) 2^r x^r (−1)^{m−r}
            let sign = if (m - r) % 2 == 0 { 1.0 } else { -1.0 };
            let term = binom * 2f64.powi(r as i32) * raw(r);
            sum += sign * term;
            scale += term;
            binom = binom * (m - r) as f64 / (r + 1) as f64;
        }
        (sum, scale)
    }

    /// Classical P_n^{(α,β)} by its textbook recurrence, divided by its norm
    /// under the probability density, computed from ln Γ.
    fn classical_orthonormal(alpha: f64, beta: f64, n: usize, x: f64) -> f64 {
        let (a, b) = (alpha, beta);
        let mut p0 = 1.0;
        let mut p1 = 0.5 * (a - b + (a + b + 2.0) * x);
        let pn = if n == 0 {
            p0
        } else {
            for k in 2..=n {
                let k = k as f64;
                let c = 2.0 * k + a + b;
                let a1 = 2.0 * k * (k + a + b) * (c - 2.0);
                let a2 = (c - 1.0) * (a * a - b * b);
                let a3 = (c - 2.0) * (c - 1.0) * c;
                let a4 = 2.0 * (k + a - 1.0) * (k + b - 1.0) * c;
                let p2 = ((a2 + a3 * x) * p1 - a4 * p0) / a1;
                p0 = p1;
                p1 = p2;
            }
            p1
        };
        // h_n / h_0 with h_n = 2^{a+b+1}/(2n+a+b+1) Γ(n+a+1)Γ(n+b+1)/(Γ(n+a+b+1) n!)
        let nf = n as f64;
        let ln_h = |nf: f64| {
            -(2.0 * nf + a + b + 1.0).ln() + ln_gamma(nf + a + 1.0) + ln_gamma(nf + b + 1.0)
                - ln_gamma(nf + a + b + 1.0)
                - ln_gamma(nf + 1.0)
        };
        // h_0 = 2^{a+b+1} B(a+1, b+1); the common 2^{a+b+1} cancels. At n = 0
        // with a + b = −1 the formula is 0·∞: use the Beta function form.
        let ln_h0 = ln_gamma(a + 1.0) + ln_gamma(b + 1.0) - ln_gamma(a + b + 2.0);
        let ln_hn = if n == 0 { ln_h0 } else { ln_h(nf) };
        pn / (0.5 * (ln_hn - ln_h0)).exp()
    }

    const FAMILIES: [(f64, f64); 5] = [(0.0, 0.0), (1.0, 1.0), (4.0, 4.0), (2.0, 0.5), (-0.5, 0.3)];

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn gauss_weights_sum_to_one_and_reproduce_beta_moments() {
        for &(al, be) in &FAMILIES {
            for n in [1usize, 2, 5, 12] {
                let (x, w) = gauss_jacobi(n, al, be);
                assert_eq!(x.len(), n);
                assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-14);
                assert!(x.windows(2).all(|p| p[0] < p[1]));
                for m in 0..2 * n {
                    let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(m as i32)).sum();
                    let (exact, scale) = beta_moment(al, be, m);
                    assert!(
                        (q - exact).abs() < 1e-14 * scale.max(1.0),
                        "α={al} β={be} n={n} m={m}: {q} vs {exact}"
                    );
                }
            }
        }
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn basis_is_orthonormal_under_gauss_quadrature() {
        let p = 20;
        for &(al, be) in &FAMILIES {
            let j = Jacobi::new(al, be).unwrap();
            let (x, w) = gauss_jacobi(p + 2, al, be);
            let mut gram = vec![0.0; (p + 1) * (p + 1)];
            let mut psi = vec![0.0; p + 1];
            for (xi, wi) in x.iter().zip(&w) {
                j.eval_all(p, *xi, &mut psi);
                for r in 0..=p {
                    for c in 0..=p {
                        gram[r * (p + 1) + c] += wi * psi[r] * psi[c];
                    }
                }
            }
            for r in 0..=p {
                for c in 0..=p {
                    let want = if r == c { 1.0 } else { 0.0 };
                    let got = gram[r * (p + 1) + c];
                    assert!((got - want).abs() < 1e-12, "α={al} β={be} ({r},{c}) = {got}");
                }
            }
        }
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn recurrence_matches_classical_jacobi_normalised_by_ln_gamma() {
        let mut psi = vec![0.0; 13];
        for &(al, be) in &FAMILIES {
            let j = Jacobi::new(al, be).unwrap();
            for &x in &[-1.0, -0.73, 0.0, 0.31, 0.999, 1.0] {
                j.eval_all(12, x, &mut psi);
                for (n, v) in psi.iter().enumerate() {
                    let want = classical_orthonormal(al, be, n, x);
                    assert!(
                        (v - want).abs() < 1e-10 * want.abs().max(1.0),
                        "α={al} β={be} n={n} x={x}: {v} vs {want}"
                    );
                }
            }
        }
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn legendre_values_by_hand() {
        let mut psi = [0.0; 3];
        Jacobi::uniform().eval_all(2, 0.5, &mut psi);
        // √3 ζ and √5 (3ζ² − 1)/2
        assert!((psi[1] - 3f64.sqrt() * 0.5).abs() < 1e-15);
        assert!((psi[2] - 5f64.sqrt() * (0.75 - 1.0) / 2.0).abs() < 1e-15);
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn inverse_cdf_round_trips_and_matches_closed_forms() {
        // Beta(2, 2) on [0, 1]: F(x) = x²(3 − 2x).
        let j = Jacobi::new(1.0, 1.0).unwrap();
        for i in 1..200 {
            let u = i as f64 / 200.0;
            let z = j.inverse_cdf(u);
            let x = 0.5 * (z + 1.0);
            assert!((x * x * (3.0 - 2.0 * x) - u).abs() < 1e-12, "u={u}");
        }
        let uni = Jacobi::uniform();
        assert_eq!(uni.inverse_cdf(0.25), -0.5);
        assert!((uni.cdf(-0.5) - 0.25).abs() < 1e-15);
        for &(al, be) in &FAMILIES {
            let j = Jacobi::new(al, be).unwrap();
            for &u in &[1e-9, 1e-4, 0.01, 0.3, 0.5, 0.77, 0.99, 1.0 - 1e-7] {
                let z = j.inverse_cdf(u);
                assert!((-1.0..=1.0).contains(&z));
                // Near ζ = 1 with α < 0 the quantile sits within a few ulp of 1,
                // so the round trip is limited by the spacing of doubles there.
                let tol = if 1.0 - u < 1e-6 { 1e-9 } else { 1e-13 };
                assert!((j.cdf(z) - u).abs() < tol, "α={al} β={be} u={u}");
            }
        }
        // Asymmetric orientation: β > α puts mass towards +1.
        let j = Jacobi::new(0.0, 3.0).unwrap();
        assert!(j.inverse_cdf(0.5) > 0.0);
        assert_eq!(j.inverse_cdf(0.0), -1.0);
        assert_eq!(j.inverse_cdf(1.0), 1.0);
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn cdf_keeps_its_tails_next_to_both_ends() {
        // β = 0: X = (1 + ζ)/2 is Beta(1, α + 1), F = 1 − ((1 − ζ)/2)^(α+1);
        // α = 0: Beta(β + 1, 1), F = ((1 + ζ)/2)^(β+1). With an exponent near
        // −1 a real share of the mass lies within an ulp of the end (a case
        // proptest found: α = −0.8994, ζ = 1 − 2⁻⁵³ read F = 1, not 0.977).
        for e in [-0.899445509839262, -0.5, 0.0, 2.0] {
            let upper = Jacobi::new(e, 0.0).unwrap();
            let lower = Jacobi::new(0.0, e).unwrap();
            for d in [f64::EPSILON / 2.0, 1e-12, 1e-6, 0.1, 0.7] {
                // the distance to the end that ζ really has (exact: Sterbenz)
                let (z_up, z_low) = (1.0 - d, -1.0 + d);
                let tail = |d: f64| libm::pow(0.5 * d, e + 1.0);
                // 1 − F(ζ) is good to ~1e-16 absolute: the bound is relative
                // for tail shares above 1e-4, 1e-16 absolute below
                let (got, want) = (1.0 - upper.cdf(z_up), tail(1.0 - z_up));
                assert!(
                    (got - want).abs() <= 1e-12 * want.max(1e-4),
                    "α={e} d={d}: {got} vs {want}"
                );
                let (got, want) = (lower.cdf(z_low), tail(z_low + 1.0));
                assert!((got - want).abs() <= 1e-12 * want, "β={e} d={d}: {got} vs {want}");
            }
        }
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn quantiles_next_to_an_end_are_bracketed_by_the_cdf() {
        // cases where statrs's quantile was off by up to 1 % in u (found by
        // a stress of the property test below in tests/integration/uq_proptest.rs)
        for (al, be, u) in [
            (-0.899445509839262, 0.0, 0.9904758453610798),
            (42.87235003358239, -0.8850041736053436, 0.0336124927963799),
            (-0.8052505452895975, 40.85358717989294, 0.9998559378116737),
            (-0.8994722868857434, 17.68972203684239, 0.9543734021970317),
            (-0.5, -0.897430773868915, 0.027535980904745405),
        ] {
            let j = Jacobi::new(al, be).unwrap();
            let z = j.inverse_cdf(u);
            let (below, above) = (j.cdf(z.next_down().max(-1.0)), j.cdf(z.next_up().min(1.0)));
            assert!(
                below <= u && u <= above,
                "α={al} β={be} u={u}: z={z}, cdf {below}..{above}"
            );
        }
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn beta22_closed_form_matches_the_iterative_inverse() {
        let d = Beta::new(2.0, 2.0).unwrap();
        for i in 0..=1000 {
            let u = (i as f64 + 0.5) / 1001.0;
            let general = 2.0 * d.inverse_cdf(u) - 1.0;
            assert!((beta22_inverse_cdf(u) - general).abs() < 1e-14, "u={u}");
        }
        // Lower tail: the cubic holds to the precision ζ can carry near −1.
        for u in [1e-8, 1e-5, 0.999_99] {
            let x = 0.5 * (beta22_inverse_cdf(u) + 1.0);
            assert!(
                (x * x * (3.0 - 2.0 * x) - u).abs() < 1e-12 * u.min(1.0 - u),
                "u={u}"
            );
        }
        assert!(beta22_inverse_cdf(0.5).abs() < 1e-15);
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn refuses_non_integrable_exponents() {
        assert_eq!(Jacobi::new(-1.0, 0.0).unwrap_err().field, "alpha");
        assert_eq!(Jacobi::new(0.0, f64::NAN).unwrap_err().field, "beta");
        assert_eq!(Jacobi::new(0.0, 1e4).unwrap_err().field, "beta");
        assert!(gauss_jacobi(3, -2.0, 0.0).0.is_empty());
        assert!(gauss_jacobi(0, 0.0, 0.0).0.is_empty());
    }
}
