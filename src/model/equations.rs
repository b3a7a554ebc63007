//! The equations of motion (docs/MODEL.md §1, Eq. 3.41–3.42) and their
//! Jacobian.

use nalgebra::SMatrix;

use super::contact::{evaluate_under, Contact, Excitation, Normal};
use super::contact_ellipse::curvature_cosine_rates;
use super::creep::ContactForces;
use super::cube_root::cube_root;
use super::excitation::roughness_rate;
use super::geometry::{rail_radius_rate, Curvatures};
use super::hertz::{gamma_half, gamma_half_rate};
use super::hertz_polynomial::hertz_coefficients_and_rates;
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
/// sides spent (1, the contact evaluation; 3 where y and ψ take
/// differences).
///
/// The suspension, the track and the kinematic rows are linear: their
/// entries are written down. Of the contact columns, those of the approach
/// h_o = z_w − z_r + r(t) (so z_w, z_r and, through r and the track's
/// K_track(t), C_track(t), ∂f/∂t) and of ẏ and ψ̇ are exact in closed form
/// ([`ContactRates`]), and so are the y and ψ columns ([`lateral_rates`])
/// wherever Hertz's m and n come from their polynomial pieces; elsewhere
/// those two are forward differences of the whole right-hand side.
pub fn jacobian(
    model: &Model,
    t: f64,
    x: &State,
    f0: &[f64; DIM],
    jac: &mut SMatrix<f64, DIM, DIM>,
    f_t: &mut [f64; DIM],
) -> u64 {
    let excitation = Excitation::at(model, t);
    let contact = evaluate_under(model, &excitation, x, Normal::Dynamic);
    let dr = roughness_rate(model.params.marr, model.derived.roughness_frequency, t);
    jacobian_under(model, (&excitation, dr), &contact, t, x, f0, jac, f_t) + 1
}

/// [`jacobian`] with the excitation at t and its roughness rate dr/dt,
/// and the contact at (t, x), given (the integrator has just evaluated
/// them); returns the right-hand sides spent besides that contact (0; 2
/// where y and ψ take differences).
#[allow(clippy::too_many_arguments)]
pub fn jacobian_under(
    model: &Model,
    (excitation, dr): (&Excitation, f64),
    contact: &Contact,
    t: f64,
    x: &State,
    f0: &[f64; DIM],
    jac: &mut SMatrix<f64, DIM, DIM>,
    f_t: &mut [f64; DIM],
) -> u64 {
    let (p, d) = (&model.params, &model.derived);
    let track = contact.support;
    *jac = SMatrix::zeros();
    let (kv, cv) = (p.k_vertical, p.c_vertical);
    let (mb, mw, mr, mj) = (d.inv_m_body, d.inv_m_wheel, d.inv_m_rail, d.inv_j_wheel);
    // The contact forces on the wheel (and, opposite, F_v on the rail).
    let rates = ContactRates::of(model, contact);
    let put = |jac: &mut SMatrix<f64, DIM, DIM>, j: usize, g: &ContactForces| {
        jac[(3, j)] = -g.vertical * mw;
        jac[(5, j)] = g.vertical * mr;
        jac[(7, j)] = g.lateral * mw;
        jac[(9, j)] = g.yaw_moment * mj;
    };
    put(jac, 2, &rates.approach);
    put(jac, 7, &rates.dy);
    put(jac, 9, &rates.dpsi);
    let spent = match lateral_rates(model, x, contact) {
        Some((along_y, along_psi)) => {
            put(jac, 6, &along_y);
            put(jac, 8, &along_psi);
            jac[(7, 6)] -= p.k_lateral * mw;
            jac[(9, 8)] -= p.k_yaw * mj;
            0
        }
        None => {
            // m and n outside their polynomial pieces: forward differences
            // of the whole right-hand side (the springs included).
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
            2
        }
    };
    // z_r enters only through h_o, with the opposite sign.
    for i in [3, 5, 7, 9] {
        jac[(i, 4)] = -jac[(i, 2)];
    }
    // ∂f/∂t: the roughness moves h_o, the track support varies under the wheel.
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
    spent
}

/// The derivatives of the contact forces (F_v, F_l, M_z) in y and in ψ at
/// one contact, by the chain rule through docs/MODEL.md §4–8 (Eq. 3.19–3.40):
/// y moves R_w (linearly) and R_r (the rail profile), so the curvatures,
/// K_H (Γ/2's segment slope), cos θ, Hertz's m and n (their polynomial
/// pieces' derivatives), the ellipse, Kalker's coefficients (the slope of
/// the table's segment) and ξ_spin; ψ moves cos θ and ξ_lat. At a kink
/// (a table's knot, the a ↔ b swap) this is the one-sided derivative of
/// the piece the point is in. None where m and n leave their pieces
/// (the caller takes differences there).
fn lateral_rates(model: &Model, x: &State, c: &Contact) -> Option<(ContactForces, ContactForces)> {
    if c.f_n <= 0.0 {
        return Some((ContactForces::default(), ContactForces::default()));
    }
    // A semi-axis scaled to nothing (√(ab) = 0 below): differences.
    if c.ellipse.a <= 0.0 || c.ellipse.b <= 0.0 {
        return None;
    }
    let (p, d, f) = (&model.params, &model.derived, &model.factors);
    // The radii and curvatures, per unit of y.
    let (r_w, (r_r, dr_r)) = (c.r_w, rail_radius_rate(x.y() * f.lateral));
    let (dr_w, dr_r) = (-f.lateral * d.tan_conicity, f.lateral * dr_r);
    let k = Curvatures::new(r_w, r_r);
    let (kw, kr, inv) = (k.wheel, k.rail, k.inv_sum);
    let (dkw, dkr) = (-kw * kw * dr_w, -kr * kr * dr_r);
    let dinv = -inv * inv * (dkw + dkr);
    // K_H ∝ √(inv_sum/Γ), and F_n ∝ K_H (h_o does not move with y).
    let cos_k = -(kw - kr) * inv;
    let dcos_k = -(dkw - dkr) * inv - (kw - kr) * dinv;
    let dgamma = gamma_half_rate(cos_k) * dcos_k;
    let df_n = c.f_n * 0.5 * (dinv / inv - dgamma / gamma_half(cos_k));
    // The ellipse: L = (m or n)·scale, scale ∝ (F_n·inv_sum)^{1/3}.
    let (cos_theta, dc_y, dc_psi) = curvature_cosine_rates(&k, (dkw, dkr, dinv), x.psi());
    let ((m, n), (dm, dn)) = hertz_coefficients_and_rates(cos_theta)?;
    let scale = cube_root(1.5 * std::f64::consts::PI * c.f_n * d.compliance * inv);
    let dlog_scale = (df_n / c.f_n + dinv / inv) / 3.0;
    let (l1, l2) = (m * scale, n * scale);
    let dl1 = (dm * dc_y * scale + l1 * dlog_scale, dm * dc_psi * scale);
    let dl2 = (dn * dc_y * scale + l2 * dlog_scale, dn * dc_psi * scale);
    // as contact_ellipse's `smaller` and `larger` pick them
    let (short, long) = (if l1 < l2 { dl1 } else { dl2 }, if l1 > l2 { dl1 } else { dl2 });
    let (da, db) = if kr <= kw { (short, long) } else { (long, short) };
    let (da, db) = ((da.0 * f.a, da.1 * f.a), (db.0 * f.b, db.1 * f.b));
    let (a, b) = (c.ellipse.a, c.ellipse.b);
    let kal = &c.kalker;
    let xi = &c.creepage;
    let (ab, root_ab) = (a * b, (a * b).sqrt());
    // One direction: (dF_n, da, db, dξ_lat, dξ_spin) → the forces' rates.
    let direction = |df_n: f64, da: f64, db: f64, dxi_lat: f64, dxi_spin: f64| {
        let dk = d.kalker.rate(a, b, da, db);
        let dab = da * b + a * db;
        let droot = dab / (2.0 * root_ab);
        let df_lat = -p.shear
            * (dab * (kal.c22 * xi.lat + root_ab * kal.c23 * xi.spin)
                + ab * (dk.c22 * xi.lat
                    + kal.c22 * dxi_lat
                    + droot * kal.c23 * xi.spin
                    + root_ab * dk.c23 * xi.spin
                    + root_ab * kal.c23 * dxi_spin));
        let dm_spin = -p.shear
            * (dab * (-root_ab * kal.c23 * xi.lat + ab * kal.c33 * xi.spin)
                + ab * (-droot * kal.c23 * xi.lat - root_ab * dk.c23 * xi.lat - root_ab * kal.c23 * dxi_lat
                    + dab * kal.c33 * xi.spin
                    + ab * dk.c33 * xi.spin
                    + ab * kal.c33 * dxi_spin));
        ContactForces {
            vertical: df_n * d.cos_conicity - df_lat * d.sin_conicity,
            lateral: df_n * d.sin_conicity + df_lat * d.cos_conicity,
            yaw_moment: dm_spin * d.cos_conicity,
        }
    };
    // ξ_spin = (V λ/R_w + ψ̇)/V moves with R_w; ξ_lat = (ẏ − Vψ)/V with ψ.
    let dxi_spin = -d.conicity * dr_w / (r_w * r_w);
    Some((
        direction(df_n, da.0, db.0, 0.0, dxi_spin),
        direction(0.0, da.1, db.1, -1.0, 0.0),
    ))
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
            (
                0.7,
                [2e-3, -0.02, 1.1e-4, 3e-3, 1e-4, -1e-3, 1e-2, 0.05, 3e-3, -0.1],
            ),
        ] {
            let x = State(x);
            let mut f0 = [0.0; DIM];
            derivatives(&model, t, &x, &mut f0);
            let (mut jac, mut f_t) = (SMatrix::<f64, DIM, DIM>::zeros(), [0.0; DIM]);
            let spent = jacobian(&model, t, &x, &f0, &mut jac, &mut f_t);
            // y and ψ in closed form, except where m and n leave their
            // polynomial pieces (y = 10 mm: cos θ ≈ 0.37)
            assert_eq!(spent, if x.y() > 5e-3 { 3 } else { 1 }, "t = {t}");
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

    /// The paper's model and one with every uncertain contact factor away from 1.
    fn two_models() -> [Model; 2] {
        let factors = crate::model::system::ContactFactors {
            a: 1.3,
            b: 0.7,
            a_over_b: 1.1,
            lateral: 1.2,
        };
        [
            Model::paper_default(),
            Model::new(crate::model::parameters::Params::default(), factors).unwrap(),
        ]
    }

    /// State k of a fixed, spread set: (t, x, h_o), in contact (h_o from
    /// 3e-6 to 1.5e-4 m, lateral and yaw both ways) or, with `in_flight`, not.
    fn spread_state(model: &Model, k: usize, in_flight: bool) -> (f64, State, f64) {
        let u = |m: f64| libm::sin(1.7 * k as f64 * m + m);
        let t = 2.0 + 1.99 * u(0.37);
        let r = crate::model::excitation::roughness(model.params.marr, model.derived.roughness_frequency, t);
        let h = if in_flight {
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
        (t, x, h)
    }

    #[test]
    fn the_closed_form_contact_columns_match_central_differences_at_many_states() {
        let models = two_models();
        // A fixed, spread set of states: in contact (h_o from 3e-6 to 1.5e-4 m,
        // lateral and yaw both ways) and in flight.
        let mut checked = [0; 2];
        for model in &models {
            for k in 0..60 {
                let (t, x, h) = spread_state(model, k, k % 6 == 5);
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

    #[test]
    fn the_y_and_psi_columns_match_central_differences_entry_by_entry() {
        // Closer than the whole-Jacobian test above: each contact entry of
        // the two closed-form columns within 1e-6 of its own central
        // difference (those columns went through every table and
        // polynomial piece of the contact; measured: within 3e-8).
        let models = two_models();
        for model in &models {
            for k in 0..60 {
                let (t, x, _) = spread_state(model, k, false);
                let mut f0 = [0.0; DIM];
                derivatives(model, t, &x, &mut f0);
                let (mut jac, mut f_t) = (SMatrix::<f64, DIM, DIM>::zeros(), [0.0; DIM]);
                assert_eq!(jacobian(model, t, &x, &f0, &mut jac, &mut f_t), 1);
                for j in [6, 8] {
                    let (mut xu, mut xd) = (x, x);
                    xu.0[j] += 1e-7;
                    xd.0[j] -= 1e-7;
                    let (mut up, mut down) = ([0.0; DIM], [0.0; DIM]);
                    derivatives(model, t, &xu, &mut up);
                    derivatives(model, t, &xd, &mut down);
                    for i in [3, 5, 7, 9] {
                        let central = (up[i] - down[i]) / (xu.0[j] - xd.0[j]);
                        assert!(
                            (jac[(i, j)] - central).abs() <= 1e-6 * central.abs(),
                            "k = {k}: J[{i}][{j}] = {:e}, central differences {central:e}",
                            jac[(i, j)]
                        );
                    }
                }
            }
        }
    }
}
