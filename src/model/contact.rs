//! The contact at one instant: geometry, normal force, ellipse, Kalker
//! coefficients, creepage and forces, in the order of the paper's
//! algorithm (Figure 3.14, steps 1–6). Both the equations of motion and the
//! recorded outputs read it, so the two can never disagree.

use super::contact_ellipse::{ellipse, Ellipse};
use super::creep::{
    contact_forces, creep_forces, creepage, ContactForces, CreepForces, Creepage, Kinematics,
};
use super::excitation::{roughness, TrackSupport};
use super::geometry::{rail_radius, wheel_radius, Curvatures};
use super::hertz::{normal_force, static_approach, stiffness};
use super::kalker::KalkerCoefficients;
use super::state::State;
use super::system::Model;

/// Everything the contact computes at one instant (plain data, on the stack).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Contact {
    pub roughness: f64,
    pub support: TrackSupport,
    pub r_w: f64,
    pub r_r: f64,
    /// Relative approach h_o; > 0 in contact.
    pub h_o: f64,
    /// Hertzian stiffness; reported 0 while contact is lost.
    pub k_h: f64,
    pub f_n: f64,
    /// Semi-axes with the uncertain factors applied.
    pub ellipse: Ellipse,
    pub kalker: KalkerCoefficients,
    pub creepage: Creepage,
    pub creep: CreepForces,
    pub forces: ContactForces,
}

/// How the normal contact is found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Normal {
    /// From the state: h_o = z_w − z_r + r(t).
    Dynamic,
    /// **Decision (t = 0)**, docs/MODEL.md §5: the static contact, F_n = M_w·g and
    /// h_o = (M_w·g/K_H)^{2/3}; the t = 0 output row uses it.
    Static,
}

/// What the contact needs of the time t: the roughness under the wheel
/// and the track's support there (docs/MODEL.md §3). A step of the
/// integrator evaluates several states at one instant (the Jacobian's,
/// the last stages', the next step's first), so it keeps these.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Excitation {
    pub roughness: f64,
    pub support: TrackSupport,
}

impl Excitation {
    pub fn at(model: &Model, t: f64) -> Excitation {
        let (p, d) = (&model.params, &model.derived);
        Excitation {
            roughness: roughness(p.marr, d.roughness_frequency, t),
            support: d.track.support(t),
        }
    }
}

/// Evaluates the contact of `model` at time `t` in state `x`.
pub fn evaluate(model: &Model, t: f64, x: &State, normal: Normal) -> Contact {
    evaluate_under(model, &Excitation::at(model, t), x, normal)
}

/// [`evaluate`] at the instant whose excitation is `excitation`.
#[inline(always)]
pub fn evaluate_under(model: &Model, excitation: &Excitation, x: &State, normal: Normal) -> Contact {
    let (p, d, f) = (&model.params, &model.derived, &model.factors);
    let r = excitation.roughness;
    // Step 1: radii at the contact point. **Decision (lateral)**, docs/MODEL.md §11:
    // an uncertain lateral displacement scales the y of the geometry only.
    let y_contact = x.y() * f.lateral;
    let r_w = wheel_radius(p.wheel_radius, y_contact, d.tan_conicity);
    let r_r = rail_radius(y_contact);
    // Step 2: Hertzian stiffness and normal force.
    let curvatures = Curvatures::new(r_w, r_r);
    let k_h = stiffness(d.e_prime, &curvatures);
    let (h_o, f_n) = match normal {
        Normal::Dynamic => {
            let h = x.z_w() - x.z_r() + r;
            (h, normal_force(k_h, h))
        }
        Normal::Static => {
            let load = p.m_wheel * p.gravity;
            (static_approach(k_h, load), load)
        }
    };
    // Step 3: ellipse (then the uncertain factors, docs/MODEL.md §11) and creepage.
    let hertz = ellipse(f_n, &curvatures, x.psi(), d.compliance);
    let ellipse = Ellipse {
        a: hertz.a * f.a,
        b: hertz.b * f.b,
    };
    let creepage = creepage(&Kinematics {
        speed: p.train_speed,
        half_gauge: p.half_gauge,
        conicity: d.conicity,
        mean_radius: p.wheel_radius,
        rolling_radius: r_w,
        dy: x.dy(),
        psi: x.psi(),
        dpsi: x.dpsi(),
    });
    // Steps 4–6: Kalker coefficients, creep forces, contact forces.
    let kalker = d.kalker.lookup(ellipse.a, ellipse.b);
    let creep = creep_forces(p.shear, ellipse.a, ellipse.b, &kalker, &creepage);
    let forces = contact_forces(f_n, &creep, d.sin_conicity, d.cos_conicity);
    Contact {
        roughness: r,
        support: excitation.support,
        r_w,
        r_r,
        h_o,
        k_h: if f_n > 0.0 { k_h } else { 0.0 },
        f_n,
        ellipse,
        kalker,
        creepage,
        creep,
        forces,
    }
}
