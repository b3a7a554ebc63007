//! Contact geometry: the conical wheel's rolling radius and the rail head's
//! curvature at the contact point (docs/MODEL.md §4, Eq. 3.19, 3.36, 3.37).

/// Rolling radius of the conical wheel when the contact point has moved
/// y laterally: R_w = r_o − y·tan λ.
pub fn wheel_radius(r_o: f64, y: f64, tan_conicity: f64) -> f64 {
    r_o - y * tan_conicity
}

/// 132RE rail head profile f(y) = P1 y⁵ + … + P6 (m), highest power first.
///
/// **Decision (profile coefficients)**, docs/MODEL.md §4: P1 = −2.4749e-11; the
/// printed "×10^11" lost its minus sign (with +11 the head would fall 25 m
/// over 10 mm).
pub const RAIL_PROFILE: [f64; 6] = [
    -2.4749e-11,
    -899.0,
    8.7881e-14,
    -6.8877e-2,
    -4.5924e-17,
    -1.5865e-4,
];

/// Height of the rail head at lateral position y.
pub fn rail_profile(y: f64) -> f64 {
    RAIL_PROFILE.iter().fold(0.0, |acc, p| acc * y + p)
}

/// Radius of curvature of the rail head at y: (1 + f'²)^{3/2} / |f''|.
///
/// f'' = 20 P1 y³ + 12 P2 y² + 6 P3 y + 2 P4 is below −0.13 for every y
/// (P2 and P4 are both negative and P1, P3 are negligible), so the radius
/// is always finite.
pub fn rail_radius(y: f64) -> f64 {
    let [p1, p2, p3, p4, p5, _] = RAIL_PROFILE;
    let slope = (((5.0 * p1 * y + 4.0 * p2) * y + 3.0 * p3) * y + 2.0 * p4) * y + p5;
    let curvature = ((20.0 * p1 * y + 12.0 * p2) * y + 6.0 * p3) * y + 2.0 * p4;
    let s = 1.0 + slope * slope;
    s * s.sqrt() / curvature.abs()
}

/// The principal curvatures at the contact point, 1/R_w and 1/R_r, and
/// the reciprocal of their sum. Hertz's stiffness and the contact ellipse
/// both need them in every right-hand side; divisions are the dearest
/// arithmetic there, so they are taken once per instant.
/// R_r and dR_r/dy at lateral contact position `y` (for the Jacobian,
/// docs/MODEL.md §10): R_r = s^{3/2}/|f″| with s = 1 + f′², so
/// dR_r/dy = 3 s^{1/2} f′ f″/|f″| − s^{3/2} sign(f″) f‴/f″².
pub fn rail_radius_rate(y: f64) -> (f64, f64) {
    let [p1, p2, p3, p4, p5, _] = RAIL_PROFILE;
    let slope = (((5.0 * p1 * y + 4.0 * p2) * y + 3.0 * p3) * y + 2.0 * p4) * y + p5;
    let curvature = ((20.0 * p1 * y + 12.0 * p2) * y + 6.0 * p3) * y + 2.0 * p4;
    let third = (60.0 * p1 * y + 24.0 * p2) * y + 6.0 * p3;
    let s = 1.0 + slope * slope;
    let root_s = s.sqrt();
    let magnitude = curvature.abs();
    let sign = if curvature < 0.0 { -1.0 } else { 1.0 };
    let radius = s * root_s / magnitude;
    let rate =
        3.0 * root_s * slope * curvature / magnitude - s * root_s * sign * third / (curvature * curvature);
    (radius, rate)
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Curvatures {
    /// 1/R_w.
    pub wheel: f64,
    /// 1/R_r.
    pub rail: f64,
    /// 1/(1/R_w + 1/R_r) = R_o/2.
    pub inv_sum: f64,
}

impl Curvatures {
    pub fn new(r_w: f64, r_r: f64) -> Self {
        let (wheel, rail) = (1.0 / r_w, 1.0 / r_r);
        Curvatures {
            wheel,
            rail,
            inv_sum: 1.0 / (wheel + rail),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rail_radius_at_the_centre_is_the_papers_7_259_m() {
        // R_r(0) = 1/|2 P4| exactly, since f'(0) ≈ 0.
        assert!((rail_radius(0.0) - 1.0 / (2.0 * 0.068877)).abs() < 1e-9);
        assert!((rail_radius(0.0) - 7.259).abs() < 5e-4);
    }

    #[test]
    fn rail_radius_shrinks_away_from_the_centre() {
        // |f''| grows with y² (P2 < 0), so the head is more curved off-centre.
        assert!(rail_radius(0.005) < rail_radius(0.0));
        assert!(rail_radius(-0.005) < rail_radius(0.0));
        // Against a finite-difference curvature of the profile itself.
        let (y, h) = (0.004, 1e-5);
        let d1 = (rail_profile(y + h) - rail_profile(y - h)) / (2.0 * h);
        let d2 = (rail_profile(y + h) - 2.0 * rail_profile(y) + rail_profile(y - h)) / (h * h);
        let fd = (1.0 + d1 * d1).powf(1.5) / d2.abs();
        assert!(
            (rail_radius(y) - fd).abs() / fd < 1e-5,
            "{} vs {fd}",
            rail_radius(y)
        );
    }

    #[test]
    fn the_rail_radius_rate_is_its_derivative() {
        for y in [-8e-3, -3e-3, 0.0, 1e-4, 2.5e-3, 6e-3] {
            let (r, rate) = rail_radius_rate(y);
            assert_eq!(r.to_bits(), rail_radius(y).to_bits());
            let h = 1e-7;
            let fd = (rail_radius(y + h) - rail_radius(y - h)) / (2.0 * h);
            assert!(
                (rate - fd).abs() <= 1e-6 * fd.abs() + 1e-6,
                "y = {y}: {rate} vs {fd}"
            );
        }
    }

    #[test]
    fn wheel_radius_follows_the_cone() {
        assert_eq!(wheel_radius(0.46, 0.0, 0.05), 0.46);
        // Moving right (y > 0) puts the contact on a smaller radius.
        assert!((wheel_radius(0.46, 0.002, 0.05) - 0.4599).abs() < 1e-15);
    }
}
