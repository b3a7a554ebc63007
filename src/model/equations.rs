//! The equations of motion (docs/MODEL.md §1, Eq. 3.41–3.42) and their
//! Jacobian.

use nalgebra::SMatrix;

use super::contact::{evaluate, Contact, Normal};
use super::rosenbrock::increment;
use super::select::larger;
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

/// ∂f/∂x into `jac` and ∂f/∂t into `f_t` at (t, x), where `f0` = f(t, x),
/// for the Rosenbrock method (docs/MODEL.md §10); returns the right-hand sides spent (6).
///
/// The suspension, the track and the kinematic rows are linear: their
/// entries are written down. The contact forces are not (Hertz's
/// K_H·h_o^{3/2}, the ellipse, the Kalker table): their columns come from
/// forward differences of the whole right-hand side in z_w, y, ẏ, ψ, ψ̇
/// and t. The contact reads z_w and z_r only through h_o = z_w − z_r + r,
/// so the z_r column is the z_w column's contact part with its sign
/// turned, plus the track spring.
pub fn jacobian(
    model: &Model,
    t: f64,
    x: &State,
    f0: &[f64; DIM],
    jac: &mut SMatrix<f64, DIM, DIM>,
    f_t: &mut [f64; DIM],
) -> u64 {
    let (p, d) = (&model.params, &model.derived);
    let track = d.track.support(t);
    jac.fill(0.0);
    let mut shifted = *x;
    let mut df = [0.0; DIM];
    let mut column = |jac: &mut SMatrix<f64, DIM, DIM>, j: usize, step: f64| {
        shifted.0[j] = x.0[j] + step;
        let delta = shifted.0[j] - x.0[j];
        derivatives(model, t, &shifted, &mut df);
        for i in 0..DIM {
            jac[(i, j)] = (df[i] - f0[i]) / delta;
        }
        shifted.0[j] = x.0[j];
    };
    // The increment of z_w is sized to the approach h_o (~1e-5 m), not to z_w.
    column(
        jac,
        2,
        (f64::EPSILON * larger(1e-10, (x.z_w() - x.z_r()).abs())).sqrt(),
    );
    for j in 6..DIM {
        column(jac, j, increment(x.0[j]));
    }
    let later = t + increment(t);
    derivatives(model, later, x, &mut df);
    let dt = later - t;
    for i in 0..DIM {
        f_t[i] = (df[i] - f0[i]) / dt;
    }
    let (kv, cv) = (p.k_vertical, p.c_vertical);
    let (mb, mw, mr) = (d.inv_m_body, d.inv_m_wheel, d.inv_m_rail);
    // z_r: minus the contact part of the z_w column, and the track spring.
    for i in [5, 7, 9] {
        jac[(i, 4)] = -jac[(i, 2)];
    }
    jac[(3, 4)] = -(jac[(3, 2)] + kv * mw);
    jac[(5, 4)] -= track.stiffness * mr;
    // The velocities and the suspension.
    for i in [0, 2, 4] {
        jac[(i, i + 1)] = 1.0;
    }
    jac[(1, 0)] = -kv * mb;
    jac[(1, 1)] = -cv * mb;
    jac[(1, 3)] = cv * mb;
    jac[(3, 0)] = kv * mw;
    jac[(3, 1)] = cv * mw;
    jac[(3, 3)] = -cv * mw;
    jac[(5, 5)] = -track.damping * mr;
    6
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::rosenbrock::finite_difference_jacobian;

    #[test]
    fn the_jacobian_matches_finite_differences_of_the_whole_right_hand_side() {
        let model = Model::paper_default();
        for (t, x) in [
            (
                1.234,
                [1e-3, 0.01, 4e-5, 1e-3, 3e-5, 2e-3, 1e-4, 1e-3, 1e-4, 1e-3],
            ),
            (
                0.4,
                [2e-3, -0.02, 1.1e-4, 3e-3, 1e-4, -1e-3, -2e-3, 0.05, 3e-3, -0.1],
            ),
        ] {
            let x = State(x);
            let mut f0 = [0.0; DIM];
            derivatives(&model, t, &x, &mut f0);
            let (mut jac, mut f_t) = (SMatrix::<f64, DIM, DIM>::zeros(), [0.0; DIM]);
            let spent = jacobian(&model, t, &x, &f0, &mut jac, &mut f_t);
            assert_eq!(spent, 6);
            let (mut full, mut full_t) = (SMatrix::<f64, DIM, DIM>::zeros(), [0.0; DIM]);
            finite_difference_jacobian(
                |t, y, dy| derivatives(&model, t, &State(*y), dy),
                t,
                &x.0,
                &f0,
                &mut full,
                &mut full_t,
            );
            for i in 0..DIM {
                let scale = (0..DIM).fold(0.0f64, |m, j| m.max(full[(i, j)].abs()));
                for j in 0..DIM {
                    let d = (jac[(i, j)] - full[(i, j)]).abs();
                    assert!(
                        d <= 1e-5 * scale + 1e-9,
                        "t = {t}: J[{i}][{j}] = {:e}, differences give {:e}",
                        jac[(i, j)],
                        full[(i, j)]
                    );
                }
                assert!(
                    (f_t[i] - full_t[i]).abs() <= 1e-5 * full_t[i].abs() + 1e-6,
                    "∂f/∂t[{i}]: {:e} against {:e}",
                    f_t[i],
                    full_t[i]
                );
            }
        }
    }
}
