//! The 3-D dry coefficient-of-friction model (docs/MODEL.md §9, Eq. 3.4,
//! 3.5): a slip part driven by the sliding speed and a stick part, both
//! moderated by the contact resistance R*.

/// The empirical constants c1…c5 and d (section 3.1 of the paper).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CofConstants {
    pub c1: f64,
    pub c2: f64,
    pub c3: f64,
    pub c4: f64,
    pub c5: f64,
    pub d: f64,
}

/// What the CoF is evaluated from, at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CofInputs {
    pub young: f64,
    pub poisson: f64,
    pub speed: f64,
    /// Semi-axes as used after Eq. 3.20 (uncertain factors applied).
    pub a: f64,
    pub b: f64,
    /// The ratio a/b inside the CoF: a/b times the `a_over_b` factor.
    pub a_over_b: f64,
    pub c11: f64,
    pub c22: f64,
    pub v_tan: f64,
    pub f_n: f64,
    pub h_o: f64,
    /// σ_tan = √(σ_long² + σ_lat²).
    pub sigma_tan: f64,
}

/// The CoF and its intermediate quantities.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Friction {
    /// Contact damping c_long, c_lat of Eq. 3.5 (N·s/m).
    pub c_long: f64,
    pub c_lat: f64,
    pub v_star: f64,
    pub r_star: f64,
    pub mu_slip: f64,
    pub mu_stick: f64,
    pub mu_total: f64,
}

/// Eq. 3.4–3.5.
///
/// **Decision (degenerate cases)**, docs/MODEL.md §9: without contact (h_o ≤ 0 or
/// F_n = 0) all three μ are 0, and V* = 0 gives μ_slip = 0. A smooth rail
/// (σ_tan = 0) makes T → −∞, so R* takes its limit 1.
pub fn coefficient_of_friction(k: &CofConstants, x: &CofInputs) -> Friction {
    if x.h_o <= 0.0 || x.f_n <= 0.0 || x.a <= 0.0 || x.b <= 0.0 {
        return Friction::default();
    }
    let damping = x.young * x.a * x.b / (2.0 * (1.0 + x.poisson) * x.speed);
    let (c_long, c_lat) = (damping * x.c11, damping * x.c22);
    let v_star = std::f64::consts::PI * x.v_tan * libm::hypot(c_long, c_lat) / x.f_n;
    // T = −d·h_o·b/(σ_tan·a), with b/a the reciprocal of the CoF's a/b.
    let r_star = if x.sigma_tan > 0.0 {
        -libm::expm1(-k.d * x.h_o / (x.sigma_tan * x.a_over_b))
    } else {
        1.0
    };
    let shape = x.a_over_b * x.a_over_b * r_star;
    let mu_slip = if v_star > 0.0 && r_star > 0.0 {
        k.c1 * libm::pow(v_star / r_star, 0.28) * libm::exp(-k.c2 * v_star.sqrt()) / (1.0 + k.c3 * shape)
    } else {
        0.0
    };
    let mu_stick = k.c4 / (1.0 + k.c5 * shape);
    Friction {
        c_long,
        c_lat,
        v_star,
        r_star,
        mu_slip,
        mu_stick,
        mu_total: mu_slip + mu_stick,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PAPER: CofConstants = CofConstants {
        c1: 2.31,
        c2: 7.0,
        c3: 0.322,
        c4: 7.0,
        c5: 33800.0,
        d: 0.0245,
    };

    fn static_contact() -> CofInputs {
        CofInputs {
            young: 2.1e11,
            poisson: 0.3,
            speed: 20.0,
            a: 1.76e-3,
            b: 9.93e-3,
            a_over_b: 1.76 / 9.93,
            c11: 3.5,
            c22: 2.6,
            v_tan: 1e-3,
            f_n: 7848.0,
            h_o: 1.37e-5,
            sigma_tan: 20e-6 / 2f64.sqrt(),
        }
    }

    #[test]
    fn closed_form_at_a_static_contact() {
        let x = static_contact();
        let f = coefficient_of_friction(&PAPER, &x);
        let c = 2.1e11 * x.a * x.b / (2.0 * 1.3 * 20.0);
        assert!((f.c_long - c * 3.5).abs() < 1e-6 * f.c_long);
        let v_star = std::f64::consts::PI * 1e-3 * c * 3.5f64.hypot(2.6) / 7848.0;
        assert!((f.v_star - v_star).abs() < 1e-12 * v_star);
        let r = 1.0 - (-0.0245 * x.h_o * x.b / (x.sigma_tan * x.a)).exp();
        assert!((f.r_star - r).abs() < 1e-12);
        let g = (x.a / x.b).powi(2) * r;
        assert!((f.mu_stick - 7.0 / (1.0 + 33800.0 * g)).abs() < 1e-12);
        let slip = 2.31 * (v_star / r).powf(0.28) * (-7.0 * v_star.sqrt()).exp() / (1.0 + 0.322 * g);
        assert!((f.mu_slip - slip).abs() < 1e-12);
        assert_eq!(f.mu_total, f.mu_slip + f.mu_stick);
    }

    #[test]
    fn degenerate_cases_are_zero_not_nan() {
        let lost = coefficient_of_friction(
            &PAPER,
            &CofInputs {
                h_o: -1e-7,
                f_n: 0.0,
                ..static_contact()
            },
        );
        assert_eq!(lost, Friction::default());
        let rolling = coefficient_of_friction(
            &PAPER,
            &CofInputs {
                v_tan: 0.0,
                ..static_contact()
            },
        );
        assert_eq!(rolling.mu_slip, 0.0);
        assert!(rolling.mu_stick > 0.0);
        let smooth = coefficient_of_friction(
            &PAPER,
            &CofInputs {
                sigma_tan: 0.0,
                ..static_contact()
            },
        );
        assert_eq!(smooth.r_star, 1.0);
        assert!(smooth.mu_total.is_finite());
    }

    #[test]
    fn barely_touching_gives_the_full_stick_value() {
        // R* → 0 as h_o → 0+: μ_stick → c4, the spike the paper's figures show.
        let f = coefficient_of_friction(
            &PAPER,
            &CofInputs {
                h_o: 1e-15,
                ..static_contact()
            },
        );
        assert!((f.mu_stick - 7.0).abs() < 1e-6);
    }
}
