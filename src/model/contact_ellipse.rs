//! The Hertzian contact ellipse: semi-axes from the normal force and the
//! curvatures (docs/MODEL.md §6, Eq. 3.20–3.25, Table 3.2).

use super::cube_root::cube_root;
use super::geometry::Curvatures;
use super::hertz_polynomial::hertz_coefficients_of_cosine;
use super::select::{larger, smaller};
use super::twentieth_root::twentieth_root;
use std::f64::consts::{FRAC_PI_2, PI};

/// Semi-axes of the contact ellipse: a longitudinal, b lateral (m).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Ellipse {
    pub a: f64,
    pub b: f64,
}

/// Table 3.2, fitted closed forms of Hertz's m and n. The printed table
/// labels its second column with m; it is n (docs/MODEL.md §6).
const A_M: f64 = -1.086419051477;
const B_M: f64 = -0.106496432832;
const C_M: f64 = 1.35;
const D_M: f64 = 1.057885958251;
const A_N: f64 = -0.7734444080706;
const B_N: f64 = 0.256695354565;
const C_N: f64 = 0.2;
const D_N: f64 = -0.280958376499;
// `coefficients_at` builds θ^C_N and θ^C_M from θ^0.05 (C_N = 4·0.05, C_M = 1 + 7·0.05).
const _: () = assert!(C_M == 1.0 + 7.0 * 0.05 && C_N == 4.0 * 0.05);

/// Hertz coefficients (m, n) at the curvature angle θ (rad), Eq. 3.24.
pub fn hertz_coefficients(theta: f64) -> (f64, f64) {
    coefficients_at(theta, libm::cos(theta), libm::sin(theta))
}

/// Eq. 3.24 from θ, cos θ and sin θ. This runs in every right-hand side, so
/// the trigonometry is shared: tan(θ − π/2) = −cos θ / sin θ, and both
/// powers of θ come from one twentieth root.
fn coefficients_at(theta: f64, cos_theta: f64, sin_theta: f64) -> (f64, f64) {
    let t = -cos_theta / sin_theta;
    // θ^C_N and θ^C_M share one power: with w = θ^0.05, θ^0.2 = w⁴ and
    // θ^1.35 = θ·w⁷ (checked against C_N, C_M above).
    let w = twentieth_root(theta);
    let w2 = w * w;
    let w4 = w2 * w2;
    let m = A_M * t + B_M / (theta * w4 * w2 * w) + D_M;
    let n = 1.0 / (A_N * t + 1.0) + B_N * w4 + D_N * sin_theta;
    (m, n)
}

/// cos θ = K4/K3 of Eq. 3.25 for a conical wheel on a straight rail,
/// yawed by ψ, with K3 = ½(1/R_w + 1/R_r) and
/// K4 = ½√((1/R_w)² + (1/R_r)² − 2 cos 2ψ/(R_w R_r)); clamped to [0, 1]
/// against rounding (K4 ≤ K3 always). The radicand is written
/// (1/R_w − 1/R_r)² + 4 sin²ψ/(R_w R_r), the same number without the
/// cancellation of 1 − cos 2ψ, and with the yaw's sine (see [`small_sine`]).
pub(crate) fn curvature_cosine(k: &Curvatures, psi: f64) -> f64 {
    let (kw, kr) = (k.wheel, k.rail);
    let (difference, sine) = (kw - kr, small_sine(psi));
    let twice_k4 = (difference * difference + 4.0 * kw * kr * (sine * sine)).sqrt();
    (twice_k4 * k.inv_sum).clamp(0.0, 1.0)
}

/// cos θ of [`curvature_cosine`] and its rates (for the Jacobian,
/// docs/MODEL.md §10): along y, where the curvatures move at `dkw`, `dkr`
/// and 1/(1/R_w + 1/R_r) at `dinv`, and along ψ. With
/// q = √((k_w − k_r)² + 4 k_w k_r sin²ψ) and cos θ = q·inv_sum:
/// dq = ((k_w − k_r)(dk_w − dk_r) + 2 sin²ψ (dk_w k_r + k_w dk_r))/q along y,
/// dq = 4 k_w k_r sin ψ cos ψ / q along ψ. Zero rates where q = 0.
pub(crate) fn curvature_cosine_rates(
    k: &Curvatures,
    (dkw, dkr, dinv): (f64, f64, f64),
    psi: f64,
) -> (f64, f64, f64) {
    let (kw, kr) = (k.wheel, k.rail);
    let cos_theta = curvature_cosine(k, psi);
    let (difference, sine) = (kw - kr, small_sine(psi));
    let q = (difference * difference + 4.0 * kw * kr * (sine * sine)).sqrt();
    if q.is_nan() || q <= 0.0 {
        return (cos_theta, 0.0, 0.0);
    }
    let dq_y = (difference * (dkw - dkr) + 2.0 * (sine * sine) * (dkw * kr + kw * dkr)) / q;
    let cos_psi = (1.0 - sine * sine).sqrt();
    let dq_psi = 4.0 * kw * kr * sine * cos_psi / q;
    (cos_theta, dq_y * k.inv_sum + q * dinv, dq_psi * k.inv_sum)
}

/// Beyond this |ψ| [`small_sine`] is libm's.
const SMALL_YAW: f64 = 0.125;

/// sin ψ: for |ψ| ≤ 1/8 (the yaw stays near 10⁻³ rad) its Taylor series
/// to ψ¹¹, whose next term is below 10⁻²⁴ of the sum, within an ulp or
/// two of libm's (tested); libm's beyond. libm's sine was one call of
/// every right-hand side (≈ 5 % of a run's instructions); the series is a
/// few multiplications, plain IEEE arithmetic as everywhere in the model.
fn small_sine(psi: f64) -> f64 {
    if psi.abs() > SMALL_YAW {
        return libm::sin(psi);
    }
    const C3: f64 = -1.0 / 6.0;
    const C5: f64 = 1.0 / 120.0;
    const C7: f64 = -1.0 / 5040.0;
    const C9: f64 = 1.0 / 362880.0;
    const C11: f64 = -1.0 / 39916800.0;
    let z = psi * psi;
    psi + psi * z * (C3 + z * (C5 + z * (C7 + z * (C9 + z * C11))))
}

/// The curvature angle θ = acos(K4/K3) of Eq. 3.25.
pub fn curvature_angle(r_w: f64, r_r: f64, psi: f64) -> f64 {
    libm::acos(curvature_cosine(&Curvatures::new(r_w, r_r), psi))
}

/// Semi-axes for the normal force `f_n`, with `compliance` = K1 + K2 of
/// Eq. 3.21. No contact (F_n = 0) gives a = b = 0.
///
/// **Decision (which is a, which is b)**, docs/MODEL.md §6: the paper's rule of its
/// Figure 3.7, not its later shortcut "L1 is always a": when R_r ≥ R_w the
/// lateral axis is the longer one.
pub fn contact_ellipse(f_n: f64, r_w: f64, r_r: f64, psi: f64, compliance: f64) -> Ellipse {
    ellipse(f_n, &Curvatures::new(r_w, r_r), psi, compliance)
}

/// [`contact_ellipse`] from the curvatures the contact has already taken.
pub fn ellipse(f_n: f64, k: &Curvatures, psi: f64, compliance: f64) -> Ellipse {
    if f_n <= 0.0 {
        return Ellipse::default();
    }
    let cos_theta = curvature_cosine(k, psi);
    let (m, n) = hertz_coefficients_of_cosine(cos_theta).unwrap_or_else(|| closed_forms_at_cosine(cos_theta));
    // (3π F (K1+K2) / (4 K3))^(1/3), with 1/(4 K3) = ½·inv_sum.
    let scale = cube_root(1.5 * PI * f_n * compliance * k.inv_sum);
    let (l1, l2) = (m * scale, n * scale);
    let (short, long) = (smaller(l1, l2), larger(l1, l2));
    if k.rail <= k.wheel {
        Ellipse { a: short, b: long }
    } else {
        Ellipse { a: long, b: short }
    }
}

/// Eq. 3.24 at cos θ, where `hertz_polynomial`'s pieces do not reach.
fn closed_forms_at_cosine(cos_theta: f64) -> (f64, f64) {
    // θ = acos(cos θ), taken as atan(sin θ / cos θ) from the sin θ that
    // Eq. 3.24 needs anyway: libm's acos takes a square root in software
    // in wasm (its sqrt intrinsic needs nightly there), atan takes none.
    // For cos θ > 0 this is what libm's atan2(sin θ, cos θ) returns, bit
    // for bit, without its quadrant cases; cos θ = 0 is θ = π/2.
    let sin_theta = larger(1.0 - cos_theta * cos_theta, 0.0).sqrt();
    let theta = if cos_theta > 0.0 {
        libm::atan(sin_theta / cos_theta)
    } else {
        FRAC_PI_2
    };
    coefficients_at(theta, cos_theta, sin_theta)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn steel_compliance() -> f64 {
        2.0 * (1.0 - 0.3 * 0.3) / (PI * 2.1e11)
    }

    #[test]
    fn static_ellipse_matches_the_paper() {
        // Hand calculation: θ = acos((1/0.46 − 1/7.259)/(1/0.46 + 1/7.259)) = 0.4925 rad,
        // m ≈ 2.81, n ≈ 0.499, (3π F (K1+K2)/(4 K3))^{1/3} ≈ 3.534 mm.
        let e = contact_ellipse(800.0 * 9.81, 0.46, 7.259, 0.0, steel_compliance());
        assert!((e.b - 9.93e-3).abs() < 0.05e-3, "b = {}", e.b);
        assert!((e.a - 1.76e-3).abs() < 0.05e-3, "a = {}", e.a);
    }

    #[test]
    fn hertz_m_and_n_by_hand() {
        // θ = 0.4925 rad: tan(θ − π/2) = −1.86357, θ^1.35 = 0.384369, θ^0.2 = 0.867923,
        // sin θ = 0.472830 (worked out with Python's math module, an independent libm),
        // so m = 2.024640 − 0.277067 + 1.057886 = 2.805439 and n = 0.409606 + 0.222792 − 0.132846 = 0.499552.
        let (m, n) = hertz_coefficients(0.4925);
        assert!((m - 2.805439).abs() < 1e-6, "m = {m}");
        assert!((n - 0.499552).abs() < 1e-6, "n = {n}");
    }

    #[test]
    fn the_small_yaw_sine_is_libms_within_two_ulp() {
        let ulps = |a: f64, b: f64| (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs();
        for k in 0..=200_000 {
            let psi = SMALL_YAW * (k as f64 / 100_000.0 - 1.0);
            for x in [psi, psi * 1e-3, psi * 1e-9] {
                let d = ulps(small_sine(x), libm::sin(x));
                assert!(d <= 2, "ψ = {x:e}: {d} ulp");
            }
        }
        for x in [0.13, -0.5, 1.0, 3.0] {
            assert_eq!(small_sine(x), libm::sin(x));
        }
    }

    #[test]
    fn the_curvature_cosine_is_eq_3_25_with_the_yaw() {
        // K4/K3 from Eq. 3.25 as printed, with libm's cos 2ψ
        let (r_w, r_r) = (0.46, 7.259);
        for psi in [0.0, 1e-4, -3e-3, 0.05, 0.1, 0.3] {
            let (kw, kr) = (1.0 / r_w, 1.0 / r_r);
            let k4 = 0.5 * (kw * kw + kr * kr - 2.0 * kw * kr * libm::cos(2.0 * psi)).sqrt();
            let expected = k4 / (0.5 * (kw + kr));
            let c = curvature_cosine(&Curvatures::new(r_w, r_r), psi);
            assert!((c - expected).abs() < 1e-14, "ψ = {psi}: {c} against {expected}");
        }
    }

    #[test]
    fn the_polynomial_m_and_n_meet_the_closed_forms_at_the_default_contact() {
        let k = Curvatures::new(0.46, 7.259);
        let c = curvature_cosine(&k, 0.0);
        let polynomial = hertz_coefficients_of_cosine(c).expect("inside the pieces");
        let closed = closed_forms_at_cosine(c);
        assert!((polynomial.0 / closed.0 - 1.0).abs() < 1e-10);
        assert!((polynomial.1 / closed.1 - 1.0).abs() < 1e-10);
    }

    #[test]
    fn curvature_angle_by_hand() {
        let (kw, kr): (f64, f64) = (1.0 / 0.46, 1.0 / 7.259);
        let expected = ((kw - kr) / (kw + kr)).acos();
        assert!((curvature_angle(0.46, 7.259, 0.0) - expected).abs() < 1e-12);
        assert!((expected - 0.4925).abs() < 1e-3);
    }

    #[test]
    fn m_and_n_of_a_circle_like_contact_are_close() {
        // θ → π/2 means equal curvatures: the ellipse becomes a circle, m ≈ n ≈ 1.
        let (m, n) = hertz_coefficients(FRAC_PI_2);
        assert!(
            (m - 1.0).abs() < 0.02 && (n - 1.0).abs() < 0.02,
            "m = {m}, n = {n}"
        );
    }

    #[test]
    fn axes_swap_when_the_rail_is_more_curved() {
        let c = steel_compliance();
        let flat_rail = contact_ellipse(7848.0, 0.46, 7.259, 0.0, c);
        let sharp_rail = contact_ellipse(7848.0, 7.259, 0.46, 0.0, c);
        assert!(flat_rail.b > flat_rail.a);
        assert!(sharp_rail.a > sharp_rail.b);
        assert_eq!(contact_ellipse(0.0, 0.46, 7.259, 0.0, c), Ellipse::default());
    }

    #[test]
    fn axes_grow_as_the_cube_root_of_the_load() {
        let c = steel_compliance();
        let e1 = contact_ellipse(1000.0, 0.46, 7.259, 0.0, c);
        let e8 = contact_ellipse(8000.0, 0.46, 7.259, 0.0, c);
        assert!((e8.a / e1.a - 2.0).abs() < 1e-12 && (e8.b / e1.b - 2.0).abs() < 1e-12);
    }
}
