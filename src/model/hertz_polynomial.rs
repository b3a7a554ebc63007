//! Hertz's m and n (docs/MODEL.md §6, Eq. 3.24, Table 3.2) as piecewise
//! polynomials in cos θ, for the right-hand side.
//!
//! The closed forms take θ = acos(cos θ) (an atan), θ^0.05 (a table and a
//! series), sin θ (a square root) and three divisions: together about a
//! fifth of a right-hand side. docs/MODEL.md §6 allows any approximation
//! within 10⁻¹⁰ relative of them. On cos θ ∈ [1/2, 31/32) (θ from 0.25 to
//! 1.05 rad: the paper's cases sit near cos θ = 0.88, the wheel radius's
//! whole range at y = 0 spans 0.66–0.95) each of 60 pieces of width 1/128
//! holds the degree-7 interpolants of m and n at the piece's Chebyshev
//! points: within 3·10⁻¹¹ relative (tested below against libm's acos and
//! pow on a dense grid). Outside it the caller keeps the closed forms.
//!
//! The table is computed by the compiler (plain IEEE arithmetic in const
//! fns, since libm is not const): θ at each node by Newton's method on
//! cos θ = c with Taylor series for sine and cosine, θ^0.05 by bisection.
//! Evaluating it is plain additions and multiplications, so the same bits
//! natively and in wasm.

/// The first piece starts here.
const LOW: f64 = 0.5;
/// Pieces per unit of cos θ (a power of two: the piece index and the
/// local variable are exact).
const PER_UNIT: f64 = 128.0;
const PIECES: usize = 60;
/// The last piece ends here (31/32).
pub const HIGH: f64 = LOW + PIECES as f64 / PER_UNIT;
const DEGREE: usize = 7;
const NODES: usize = DEGREE + 1;

/// Table 3.2 (the same values as contact_ellipse.rs's closed forms).
const A_M: f64 = -1.086419051477;
const B_M: f64 = -0.106496432832;
const D_M: f64 = 1.057885958251;
const A_N: f64 = -0.7734444080706;
const B_N: f64 = 0.256695354565;
const D_N: f64 = -0.280958376499;

/// One piece: the monomial coefficients of m and n in x ∈ [−1, 1], the
/// piece's cos θ mapped linearly (constant term first).
#[derive(Debug, Clone, Copy)]
struct Piece {
    m: [f64; NODES],
    n: [f64; NODES],
}

static TABLE: [Piece; PIECES] = build();

/// (m, n) at cos θ = `c`, or None outside [1/2, 31/32) (and for NaN).
#[inline]
pub fn hertz_coefficients_of_cosine(c: f64) -> Option<(f64, f64)> {
    if !(LOW..HIGH).contains(&c) {
        return None;
    }
    // c − 1/2 is exact (Sterbenz) and so is the scaling; u − i too.
    let u = (c - LOW) * PER_UNIT;
    // Through u32: one conversion (to u64 it takes x86-64 a dozen instructions).
    let i = (u as u32 as usize).min(PIECES - 1);
    let x = 2.0 * (u - i as f64) - 1.0;
    let p = &TABLE[i];
    let (mut m, mut n) = (p.m[DEGREE], p.n[DEGREE]);
    let mut k = DEGREE;
    while k > 0 {
        k -= 1;
        m = m * x + p.m[k];
        n = n * x + p.n[k];
    }
    Some((m, n))
}

/// (m, n) and their derivatives in cos θ at `c` (for the Jacobian), or
/// None where [`hertz_coefficients_of_cosine`] declines.
pub fn hertz_coefficients_and_rates(c: f64) -> Option<((f64, f64), (f64, f64))> {
    let mn = hertz_coefficients_of_cosine(c)?;
    let u = (c - LOW) * PER_UNIT;
    // Through u32: one conversion (to u64 it takes x86-64 a dozen instructions).
    let i = (u as u32 as usize).min(PIECES - 1);
    let x = 2.0 * (u - i as f64) - 1.0;
    let p = &TABLE[i];
    let (mut dm, mut dn) = (DEGREE as f64 * p.m[DEGREE], DEGREE as f64 * p.n[DEGREE]);
    let mut k = DEGREE - 1;
    while k > 0 {
        dm = dm * x + k as f64 * p.m[k];
        dn = dn * x + k as f64 * p.n[k];
        k -= 1;
    }
    // x = 2·PER_UNIT·(c − start) − 1
    let dx_dc = 2.0 * PER_UNIT;
    Some((mn, (dm * dx_dc, dn * dx_dc)))
}

/// sin x and cos x by their Taylor series, for |x| ≤ π (within a few ulp).
const fn sin_cos(x: f64) -> (f64, f64) {
    let (mut s, mut c) = (0.0, 0.0);
    let (mut term_s, mut term_c) = (x, 1.0);
    let mut k = 0;
    while k < 30 {
        s += term_s;
        c += term_c;
        let (a, b) = ((2 * k + 2) as f64, (2 * k + 3) as f64);
        term_s = -term_s * x * x / (a * b);
        term_c = -term_c * x * x / ((2 * k + 1) as f64 * a);
        k += 1;
    }
    (s, c)
}

/// θ = acos(c) for c ∈ [1/2, 1): Newton's method on cos θ = c from π/4.
const fn arc_cosine(c: f64) -> f64 {
    let mut theta = 0.785;
    let mut k = 0;
    while k < 40 {
        let (s, co) = sin_cos(theta);
        theta += (co - c) / s;
        k += 1;
    }
    theta
}

/// x^(1/20) for x ∈ [2⁻²⁰, 1.5], by bisection on w²⁰ = x over [1/2, 1.1].
const fn twentieth_root(x: f64) -> f64 {
    let (mut lo, mut hi) = (0.5f64, 1.1f64);
    let mut k = 0;
    while k < 70 {
        let mid = 0.5 * (lo + hi);
        let w2 = mid * mid;
        let w4 = w2 * w2;
        let w20 = (w4 * w4) * (w4 * w4) * w4;
        if w20 < x {
            lo = mid;
        } else {
            hi = mid;
        }
        k += 1;
    }
    0.5 * (lo + hi)
}

/// The closed forms of Eq. 3.24 at cos θ = c (as contact_ellipse.rs has them).
const fn closed_forms(c: f64) -> (f64, f64) {
    let theta = arc_cosine(c);
    let (s, _) = sin_cos(theta);
    let t = -c / s;
    let w = twentieth_root(theta);
    let (w2, w4) = (w * w, w * w * w * w);
    let m = A_M * t + B_M / (theta * w4 * w2 * w) + D_M;
    let n = 1.0 / (A_N * t + 1.0) + B_N * w4 + D_N * s;
    (m, n)
}

/// Chebyshev interpolants of m and n on each piece, turned into monomials
/// in the piece's x.
const fn build() -> [Piece; PIECES] {
    let empty = Piece {
        m: [0.0; NODES],
        n: [0.0; NODES],
    };
    let mut table = [empty; PIECES];
    // cos(π(k + ½)/N) and cos(π j (k + ½)/N) of the nodes, shared by all pieces.
    let mut node = [0.0; NODES];
    let mut basis = [[0.0; NODES]; NODES];
    let mut k = 0;
    while k < NODES {
        let angle = core::f64::consts::PI * (k as f64 + 0.5) / NODES as f64;
        node[k] = sin_cos(angle).1;
        let mut j = 0;
        while j < NODES {
            // reduce j·angle to [−π, π] for the series
            let mut a = j as f64 * angle;
            while a > core::f64::consts::PI {
                a -= 2.0 * core::f64::consts::PI;
            }
            basis[j][k] = sin_cos(a).1;
            j += 1;
        }
        k += 1;
    }
    // the monomial coefficients of T_0 … T_DEGREE
    let mut cheb = [[0.0; NODES]; NODES];
    cheb[0][0] = 1.0;
    cheb[1][1] = 1.0;
    let mut j = 2;
    while j < NODES {
        let mut p = 0;
        while p < NODES {
            let up = if p > 0 { 2.0 * cheb[j - 1][p - 1] } else { 0.0 };
            cheb[j][p] = up - cheb[j - 2][p];
            p += 1;
        }
        j += 1;
    }
    let mut i = 0;
    while i < PIECES {
        let start = LOW + i as f64 / PER_UNIT;
        let (mut fm, mut fn_) = ([0.0; NODES], [0.0; NODES]);
        let mut k = 0;
        while k < NODES {
            let (m, n) = closed_forms(start + (node[k] + 1.0) / (2.0 * PER_UNIT));
            fm[k] = m;
            fn_[k] = n;
            k += 1;
        }
        let mut j = 0;
        while j < NODES {
            let (mut am, mut an) = (0.0, 0.0);
            let mut k = 0;
            while k < NODES {
                am += fm[k] * basis[j][k];
                an += fn_[k] * basis[j][k];
                k += 1;
            }
            let weight = if j == 0 { 1.0 } else { 2.0 } / NODES as f64;
            let mut p = 0;
            while p < NODES {
                table[i].m[p] += weight * am * cheb[j][p];
                table[i].n[p] += weight * an * cheb[j][p];
                p += 1;
            }
            j += 1;
        }
        i += 1;
    }
    table
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eq. 3.24 from libm's acos, sin and pow: independent of the table's
    /// const arithmetic and of the model's own twentieth root.
    fn reference(c: f64) -> (f64, f64) {
        let theta = libm::acos(c);
        let t = libm::tan(theta - std::f64::consts::FRAC_PI_2);
        let m = A_M * t + B_M / libm::pow(theta, 1.35) + D_M;
        let n = 1.0 / (A_N * t + 1.0) + B_N * libm::pow(theta, 0.2) + D_N * libm::sin(theta);
        (m, n)
    }

    #[test]
    fn within_1e_10_relative_of_the_closed_forms_on_a_dense_grid() {
        let steps = 200_000;
        let mut worst = (0.0f64, 0.0f64);
        for k in 0..steps {
            let c = LOW + (HIGH - LOW) * k as f64 / steps as f64;
            let (m, n) = hertz_coefficients_of_cosine(c).unwrap();
            let (em, en) = reference(c);
            worst.0 = worst.0.max((m / em - 1.0).abs());
            worst.1 = worst.1.max((n / en - 1.0).abs());
        }
        assert!(worst.0 < 1e-10 && worst.1 < 1e-10, "worst {worst:?}");
        // and at every piece's edges, from both sides
        for i in 0..=PIECES {
            let edge = LOW + i as f64 / PER_UNIT;
            for c in [
                f64::from_bits(edge.to_bits() - 1),
                edge,
                f64::from_bits(edge.to_bits() + 1),
            ] {
                if let Some((m, n)) = hertz_coefficients_of_cosine(c) {
                    let (em, en) = reference(c);
                    assert!((m / em - 1.0).abs() < 1e-10, "m at {c}");
                    assert!((n / en - 1.0).abs() < 1e-10, "n at {c}");
                }
            }
        }
    }

    #[test]
    fn the_rates_are_the_closed_forms_derivatives() {
        for k in 0..2000 {
            let c = LOW + (HIGH - LOW) * (k as f64 + 0.5) / 2000.0;
            let (_, (dm, dn)) = hertz_coefficients_and_rates(c).unwrap();
            let h = 1e-6;
            let (up, down) = (reference(c + h), reference(c - h));
            let (fm, fn_) = ((up.0 - down.0) / (2.0 * h), (up.1 - down.1) / (2.0 * h));
            assert!(
                (dm - fm).abs() <= 1e-6 * fm.abs() + 1e-7,
                "dm at {c}: {dm} vs {fm}"
            );
            assert!(
                (dn - fn_).abs() <= 1e-6 * fn_.abs() + 1e-7,
                "dn at {c}: {dn} vs {fn_}"
            );
        }
    }

    #[test]
    fn outside_its_range_it_declines() {
        let below = f64::from_bits(LOW.to_bits() - 1);
        for c in [0.0, 0.3, below, HIGH, 0.99, 1.0, f64::NAN] {
            assert!(hertz_coefficients_of_cosine(c).is_none(), "c = {c}");
        }
        assert!(hertz_coefficients_of_cosine(LOW).is_some());
        assert!(hertz_coefficients_of_cosine(f64::from_bits(HIGH.to_bits() - 1)).is_some());
    }

    #[test]
    fn the_const_helpers_agree_with_libm() {
        for k in 0..=100 {
            let c = LOW + (HIGH - LOW) * k as f64 / 100.0;
            assert!((arc_cosine(c) - libm::acos(c)).abs() < 1e-15, "acos {c}");
            let x = 0.2 + 1.2 * k as f64 / 100.0;
            let (s, co) = sin_cos(x);
            assert!((s - libm::sin(x)).abs() < 1e-15 && (co - libm::cos(x)).abs() < 1e-15);
            assert!((twentieth_root(x) / libm::pow(x, 0.05) - 1.0).abs() < 1e-15);
        }
    }
}
