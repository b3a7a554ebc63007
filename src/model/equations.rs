//! The equations of motion (docs/MODEL.md §1, Eq. 3.41–3.42) and their
//! Jacobian.

use nalgebra::SMatrix;

use super::contact::{evaluate_under, Contact, Excitation, Normal};
use super::creep::ContactForces;
use super::excitation::roughness_rate;
use super::rosenbrock::increment;
use super::state::{State, DIM};
use super::system::Model;

/// ẋ = f(t, x). The contact is evaluated once from the same state and
/// instant, so forces and damping are never lagged by a step (docs/MODEL.md §9).
pub fn derivatives(model: &Model, t: f64, x: &State, dx: &mut [f64; DIM]) {
    derivatives_under(model, &Excitation::at(model, t), x, dx);
}

/// [`derivatives`] at the instant whose excitation is `excitation`.
pub fn derivatives_under(model: &Model, excitation: &Excitation, x: &State, dx: &mut [f64; DIM]) {
    let contact = evaluate_under(model, excitation, x, Normal::Dynamic);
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
/// for the Rosenbrock method (docs/MODEL.md §10); returns the right-hand
/// sides spent (3: one contact evaluation and two differences).
///
/// The suspension, the track and the kinematic rows are linear: their
/// entries are written down. Of the contact columns, those of the approach
/// h_o = z_w − z_r + r(t) (so z_w, z_r and, through r and the track's
/// K_track(t), C_track(t), ∂f/∂t) and of ẏ and ψ̇ are exact in closed form
/// ([`ContactRates`]). The y and ψ columns go through the radii, the
/// curvature angle, Hertz's m and n and the Kalker table's interpolation:
/// not worth deriving, they stay forward differences of the whole
/// right-hand side.
pub fn jacobian(
    model: &Model,
    t: f64,
    x: &State,
    f0: &[f64; DIM],
    jac: &mut SMatrix<f64, DIM, DIM>,
    f_t: &mut [f64; DIM],
) -> u64 {
    jacobian_under(model, &Excitation::at(model, t), t, x, f0, jac, f_t)
}

/// [`jacobian`] with the excitation at t given.
pub fn jacobian_under(
    model: &Model,
    excitation: &Excitation,
    t: f64,
    x: &State,
    f0: &[f64; DIM],
    jac: &mut SMatrix<f64, DIM, DIM>,
    f_t: &mut [f64; DIM],
) -> u64 {
    let (p, d) = (&model.params, &model.derived);
    let contact = evaluate_under(model, excitation, x, Normal::Dynamic);
    let track = contact.support;
    *jac = SMatrix::zeros();
    let mut shifted = *x;
    let mut df = [0.0; DIM];
    for j in [6, 8] {
        shifted.0[j] = x.0[j] + increment(x.0[j]);
        let delta = shifted.0[j] - x.0[j];
        derivatives_under(model, excitation, &shifted, &mut df);
        for i in 0..DIM {
            jac[(i, j)] = (df[i] - f0[i]) / delta;
        }
        shifted.0[j] = x.0[j];
    }
    let (kv, cv) = (p.k_vertical, p.c_vertical);
    let (mb, mw, mr, mj) = (d.inv_m_body, d.inv_m_wheel, d.inv_m_rail, d.inv_j_wheel);
    // The contact forces on the wheel (and, opposite, F_v on the rail).
    let rates = ContactRates::of(model, &contact);
    let mut put = |j: usize, g: &ContactForces| {
        jac[(3, j)] = -g.vertical * mw;
        jac[(5, j)] = g.vertical * mr;
        jac[(7, j)] = g.lateral * mw;
        jac[(9, j)] = g.yaw_moment * mj;
    };
    put(2, &rates.approach);
    put(7, &rates.dy);
    put(9, &rates.dpsi);
    // z_r enters only through h_o, with the opposite sign.
    for i in [3, 5, 7, 9] {
        jac[(i, 4)] = -jac[(i, 2)];
    }
    // ∂f/∂t: the roughness moves h_o, the track support varies under the wheel.
    let dr = roughness_rate(p.marr, d.roughness_frequency, t);
    let support_rate = d.track.support_rate(t);
    for i in 0..DIM {
        f_t[i] = jac[(i, 2)] * dr;
    }
    f_t[5] -= (support_rate.stiffness * x.z_r() + support_rate.damping * x.dz_r()) * mr;
    // The velocities, the suspension, the track and the lateral and yaw
    // springs' dampers (their springs are in the difference columns).
    for i in [0, 2, 4, 6, 8] {
        jac[(i, i + 1)] = 1.0;
    }
    jac[(1, 0)] = -kv * mb;
    jac[(1, 1)] = -cv * mb;
    jac[(1, 2)] = kv * mb;
    jac[(1, 3)] = cv * mb;
    jac[(3, 0)] = kv * mw;
    jac[(3, 1)] = cv * mw;
    jac[(3, 2)] -= kv * mw;
    jac[(3, 3)] = -cv * mw;
    jac[(5, 4)] -= track.stiffness * mr;
    jac[(5, 5)] = -track.damping * mr;
    jac[(7, 7)] -= p.c_lateral * mw;
    jac[(9, 9)] -= p.c_yaw * mj;
    3
}

/// The derivatives of the contact forces (F_v, F_l, M_z) in h_o, ẏ and ψ̇
/// at one contact (docs/MODEL.md §5–8, Eq. 3.30, 3.20, 3.33–3.40).
///
/// F_n = K_H·h_o^{3/2}, so dF_n/dh_o = 3/2·K_H·h_o^{1/2} = 3/2·F_n/h_o. The
/// semi-axes both go as F_n^{1/3} (Eq. 3.20: m, n and the curvatures do not
/// depend on F_n), so a/b and the Kalker coefficients stay put, G·a·b goes
/// as h_o, √(ab) as h_o^{1/2}, and each term of Kalker's F_lat and M_spin is
/// a power of h_o. The creepages are linear in ẏ and ψ̇ (Eq. 3.33–3.35)
/// with coefficients that do not involve them, and so are the creep forces.
/// Out of contact every creep force is zero, and so are all the rates.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct ContactRates {
    approach: ContactForces,
    dy: ContactForces,
    dpsi: ContactForces,
}

impl ContactRates {
    fn of(model: &Model, c: &Contact) -> ContactRates {
        if c.f_n <= 0.0 {
            return ContactRates::default();
        }
        let (p, d) = (&model.params, &model.derived);
        let (a, b) = (c.ellipse.a, c.ellipse.b);
        let k = &c.kalker;
        let xi = &c.creepage;
        let gab = p.shear * a * b;
        let root_ab = (a * b).sqrt();
        // F_lat = lat_1 + lat_2 ∝ h, h^{3/2}; M_spin = spin_1 + spin_2 ∝ h^{3/2}, h².
        let lat_1 = -gab * k.c22 * xi.lat;
        let lat_2 = -gab * root_ab * k.c23 * xi.spin;
        let spin_1 = gab * root_ab * k.c23 * xi.lat;
        let spin_2 = -gab * a * b * k.c33 * xi.spin;
        let inv_h = 1.0 / c.h_o;
        let approach = (
            1.5 * c.f_n * inv_h,
            (lat_1 + 1.5 * lat_2) * inv_h,
            (1.5 * spin_1 + 2.0 * spin_2) * inv_h,
        );
        // ∂ξ_lat/∂ẏ = 1/V; ∂ξ_spin/∂ψ̇ = 1/V (ξ_long does not reach the forces).
        let inv_v = 1.0 / p.train_speed;
        let dy = (0.0, -gab * k.c22 * inv_v, gab * root_ab * k.c23 * inv_v);
        let dpsi = (0.0, -gab * root_ab * k.c23 * inv_v, -gab * a * b * k.c33 * inv_v);
        let resolve = |(f_n, f_lat, m_spin): (f64, f64, f64)| ContactForces {
            vertical: f_n * d.cos_conicity - f_lat * d.sin_conicity,
            lateral: f_n * d.sin_conicity + f_lat * d.cos_conicity,
            yaw_moment: m_spin * d.cos_conicity,
        };
        ContactRates {
            approach: resolve(approach),
            dy: resolve(dy),
            dpsi: resolve(dpsi),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::rosenbrock::finite_difference_jacobian;

    type Jacobian = SMatrix<f64, DIM, DIM>;

    /// Each entry of `jac` within 1e-5 of its row's largest entry of the
    /// differences `full` (+ 1e-9), and ∂f/∂t within `rel_t` of its
    /// difference (+ 1e-6); `at` says where, in the message.
    fn assert_jacobians_agree(
        (jac, f_t): (&Jacobian, &[f64; DIM]),
        (full, full_t): (&Jacobian, &[f64; DIM]),
        rel_t: f64,
        at: &str,
    ) {
        for i in 0..DIM {
            let scale = (0..DIM).fold(0.0f64, |m, j| m.max(full[(i, j)].abs()));
            for j in 0..DIM {
                let d = (jac[(i, j)] - full[(i, j)]).abs();
                assert!(
                    d <= 1e-5 * scale + 1e-9,
                    "{at}: J[{i}][{j}] = {:e}, differences give {:e}",
                    jac[(i, j)],
                    full[(i, j)]
                );
            }
            assert!(
                (f_t[i] - full_t[i]).abs() <= rel_t * full_t[i].abs() + 1e-6,
                "{at}: ∂f/∂t[{i}] = {:e}, differences give {:e}",
                f_t[i],
                full_t[i]
            );
        }
    }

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
            assert_eq!(spent, 3);
            let (mut full, mut full_t) = (SMatrix::<f64, DIM, DIM>::zeros(), [0.0; DIM]);
            finite_difference_jacobian(
                |t, y, dy| derivatives(&model, t, &State(*y), dy),
                t,
                &x.0,
                &f0,
                &mut full,
                &mut full_t,
            );
            assert_jacobians_agree((&jac, &f_t), (&full, &full_t), 1e-5, &format!("t = {t}"));
        }
    }
    /// Central differences of the whole right-hand side, each step a small
    /// fraction of its variable's scale (of h_o for z_w and z_r), so their
    /// error is far below the forward differences' of `jacobian`.
    fn central_jacobian(model: &Model, t: f64, x: &State) -> (SMatrix<f64, DIM, DIM>, [f64; DIM]) {
        let h = (x.z_w() - x.z_r()
            + crate::model::excitation::roughness(model.params.marr, model.derived.roughness_frequency, t))
        .abs();
        let scale = [1e-4, 1e-2, h, 1e-2, h, 1e-2, 1e-3, 1e-2, 1e-3, 1e-2];
        let (mut jac, mut f_t) = (SMatrix::<f64, DIM, DIM>::zeros(), [0.0; DIM]);
        let (mut up, mut down) = ([0.0; DIM], [0.0; DIM]);
        for j in 0..DIM {
            let step = 1e-4 * scale[j];
            let (mut xu, mut xd) = (*x, *x);
            xu.0[j] += step;
            xd.0[j] -= step;
            derivatives(model, t, &xu, &mut up);
            derivatives(model, t, &xd, &mut down);
            for i in 0..DIM {
                jac[(i, j)] = (up[i] - down[i]) / (xu.0[j] - xd.0[j]);
            }
        }
        // r(t) moves h_o at up to r_max·ω_r ≈ 5e-3 m/s: a step of 1e-4·h/5e-3.
        let step = 2e-2 * h;
        derivatives(model, t + step, x, &mut up);
        derivatives(model, t - step, x, &mut down);
        for i in 0..DIM {
            f_t[i] = (up[i] - down[i]) / (2.0 * step);
        }
        (jac, f_t)
    }

    #[test]
    fn the_closed_form_contact_columns_match_central_differences_at_many_states() {
        let factors = crate::model::system::ContactFactors {
            a: 1.3,
            b: 0.7,
            a_over_b: 1.1,
            lateral: 1.2,
        };
        let models = [
            Model::paper_default(),
            Model::new(crate::model::parameters::Params::default(), factors).unwrap(),
        ];
        // A fixed, spread set of states: in contact (h_o from 3e-6 to 1.5e-4 m,
        // lateral and yaw both ways) and in flight.
        let mut checked = [0; 2];
        for model in &models {
            for k in 0..60 {
                let u = |m: f64| libm::sin(1.7 * k as f64 * m + m);
                let t = 2.0 + 1.99 * u(0.37);
                let r = crate::model::excitation::roughness(
                    model.params.marr,
                    model.derived.roughness_frequency,
                    t,
                );
                let h = if k % 6 == 5 {
                    -2e-5 * (1.5 + u(1.1))
                } else {
                    3e-6 + 1.5e-4 * (0.5 + 0.5 * u(2.3))
                };
                let z_r = 1e-4 * u(0.9);
                let x = State([
                    2e-3 * u(0.3),
                    0.02 * u(0.5),
                    h + z_r - r,
                    0.03 * u(0.7),
                    z_r,
                    0.01 * u(1.3),
                    4e-3 * u(1.7),
                    0.05 * u(1.9),
                    3e-3 * u(2.9),
                    0.08 * u(3.1),
                ]);
                let mut f0 = [0.0; DIM];
                derivatives(model, t, &x, &mut f0);
                let (mut jac, mut f_t) = (SMatrix::<f64, DIM, DIM>::zeros(), [0.0; DIM]);
                jacobian(model, t, &x, &f0, &mut jac, &mut f_t);
                let (full, full_t) = central_jacobian(model, t, &x);
                let at = format!("k = {k}, h = {h:e}");
                assert_jacobians_agree((&jac, &f_t), (&full, &full_t), 1e-6, &at);
                checked[usize::from(h > 0.0)] += 1;
            }
        }
        assert_eq!(checked, [20, 100]);
    }
}
