//! The equations of motion (docs/MODEL.md §1, Eq. 3.41–3.42).

use super::contact::{evaluate, Contact, Normal};
use super::state::{State, DIM};
use super::system::Model;

/// ẋ = f(t, x). The contact is evaluated once from the same state and
/// instant, so forces and damping are never lagged by a step (docs/MODEL.md §9).
pub fn derivatives(model: &Model, t: f64, x: &State, dx: &mut [f64; DIM]) {
    let contact = evaluate(model, t, x, Normal::Dynamic);
    accelerations(model, x, &contact, dx);
}

/// The mass–spring–damper balance for a given contact.
///
/// **Decision (track coupling)**, docs/MODEL.md §1: the track spring and damper
/// hold the rail to the ground (K_track·z_r, C_track·ż_r), as the paper's
/// Figure 3.12 draws it; the printed wheel-to-rail form is unstable.
pub fn accelerations(model: &Model, x: &State, contact: &Contact, dx: &mut [f64; DIM]) {
    let (p, d) = (&model.params, &model.derived);
    let suspension = p.c_vertical * (x.dz_b() - x.dz_w()) + p.k_vertical * (x.z_b() - x.z_w());
    let f = &contact.forces;
    let track = &contact.support;
    dx[0] = x.dz_b();
    dx[1] = -suspension * d.inv_m_body;
    dx[2] = x.dz_w();
    dx[3] = (suspension - f.vertical + p.m_wheel * p.gravity) * d.inv_m_wheel;
    dx[4] = x.dz_r();
    dx[5] = (f.vertical - track.damping * x.dz_r() - track.stiffness * x.z_r()) * d.inv_m_rail;
    dx[6] = x.dy();
    dx[7] = (f.lateral - p.c_lateral * x.dy() - p.k_lateral * x.y()) * d.inv_m_wheel;
    dx[8] = x.dpsi();
    dx[9] = (f.yaw_moment - p.c_yaw * x.dpsi() - p.k_yaw * x.psi()) * d.inv_j_wheel;
}
