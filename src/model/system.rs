//! `Model`: validated parameters turned, once, into the constants a run
//! needs, so the right-hand side does no repeated work.

use super::excitation::Track;
use super::friction::CofConstants;
use super::kalker::KalkerTable;
use super::parameters::Params;
use crate::error::{Error, Result};
use std::f64::consts::PI;

/// Multipliers for the uncertain quantities that are not parameters but
/// intermediate results of the model (docs/MODEL.md §11). 1 leaves the model as is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactFactors {
    /// Scales the semi-axis a wherever it is used after Eq. 3.20.
    pub a: f64,
    /// Scales the semi-axis b wherever it is used after Eq. 3.20.
    pub b: f64,
    /// Scales the ratio a/b inside the CoF only (Eq. 3.57).
    pub a_over_b: f64,
    /// Scales the y used for the contact geometry.
    pub lateral: f64,
}

impl Default for ContactFactors {
    fn default() -> Self {
        ContactFactors {
            a: 1.0,
            b: 1.0,
            a_over_b: 1.0,
            lateral: 1.0,
        }
    }
}

impl ContactFactors {
    fn validate(&self) -> Result<()> {
        for (id, v) in [
            ("a", self.a),
            ("b", self.b),
            ("a_over_b", self.a_over_b),
            ("lateral", self.lateral),
        ] {
            // `lateral` may flip the sign of y's effect only through δ ≥ 1,
            // which the study refuses; here any finite factor is a model.
            let positive = id == "lateral" || v > 0.0;
            if !v.is_finite() || !positive {
                return Err(Error::new(
                    id,
                    format!(
                        "factor {v} must be finite{}",
                        if positive { "" } else { " and > 0" }
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// A ready-to-run wheel–rail system.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    pub params: Params,
    pub factors: ContactFactors,
    pub(crate) derived: Derived,
}

/// Constants derived from the parameters once per run.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Derived {
    /// 1/M_b, 1/M_w, 1/M_r (the derived m_rail) and 1/J_w: the equations of motion multiply by
    /// them instead of dividing in every right-hand side.
    pub inv_m_body: f64,
    pub inv_m_wheel: f64,
    pub inv_m_rail: f64,
    pub inv_j_wheel: f64,
    /// Roughness frequency V/γ in Hz (ω_r = 2πV/γ).
    pub roughness_frequency: f64,
    pub track: Track,
    pub conicity: f64,
    pub tan_conicity: f64,
    pub sin_conicity: f64,
    pub cos_conicity: f64,
    /// E' = (E_w + E_r)/2 = E for equal steels.
    pub e_prime: f64,
    /// K1 + K2 of Eq. 3.21.
    pub compliance: f64,
    pub kalker: KalkerTable,
    pub sigma_tan: f64,
    pub cof: CofConstants,
}

impl Model {
    /// Validates every parameter and factor and derives the run constants.
    pub fn new(params: Params, factors: ContactFactors) -> Result<Model> {
        params.validate()?;
        factors.validate()?;
        let p = &params;
        let conicity = p.conicity.to_radians();
        let sigma_long = p.sigma_long_in_use();
        let derived = Derived {
            inv_m_body: 1.0 / p.m_body,
            inv_m_wheel: 1.0 / p.m_wheel,
            inv_m_rail: 1.0 / p.rail_mass(),
            inv_j_wheel: 1.0 / p.j_wheel,
            roughness_frequency: p.train_speed / p.wavelength,
            track: Track {
                k_pad: p.k_pad,
                k_sleeper: p.k_sleeper,
                k_ballast: p.k_ballast,
                c_pad: p.c_pad,
                c_sleeper: p.c_sleeper,
                c_ballast: p.c_ballast,
                sleeper_frequency: p.train_speed / p.sleeper_distance,
            },
            conicity,
            tan_conicity: libm::tan(conicity),
            sin_conicity: libm::sin(conicity),
            cos_conicity: libm::cos(conicity),
            // Wheel and rail are the same steel (docs/MODEL.md §2).
            e_prime: p.young,
            compliance: 2.0 * (1.0 - p.poisson * p.poisson) / (PI * p.young),
            kalker: KalkerTable::for_poisson(p.poisson),
            sigma_tan: libm::hypot(sigma_long, p.sigma_lat),
            cof: CofConstants {
                c1: p.c1,
                c2: p.c2,
                c3: p.c3,
                c4: p.c4,
                c5: p.c5,
                d: p.d,
            },
        };
        Ok(Model {
            params,
            factors,
            derived,
        })
    }

    /// The default case of the paper.
    pub fn paper_default() -> Model {
        Model::new(Params::default(), ContactFactors::default()).expect("defaults are valid")
    }
}
