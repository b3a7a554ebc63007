//! Creepage, Kalker's linear creep forces and the resulting contact forces
//! on wheel and rail (docs/MODEL.md §8, Eq. 3.33–3.40).

use super::kalker::KalkerCoefficients;

/// Wheel and rail motion at the contact that creepage is made from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    /// Train speed V.
    pub speed: f64,
    pub half_gauge: f64,
    /// Conicity λ in radians.
    pub conicity: f64,
    pub mean_radius: f64,
    /// Rolling radius R_w at the contact point.
    pub rolling_radius: f64,
    pub dy: f64,
    pub psi: f64,
    pub dpsi: f64,
}

/// Creepages (dimensionless; spin in 1/m) and sliding velocities (m/s).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Creepage {
    pub long: f64,
    pub lat: f64,
    pub spin: f64,
    /// Sliding velocities V_long, V_lat of the wheel over the rail.
    pub v_long: f64,
    pub v_lat: f64,
}

impl Creepage {
    /// V_tan = √(V_long² + V_lat²), the tangential sliding speed of the CoF.
    pub fn v_tan(&self) -> f64 {
        libm::hypot(self.v_long, self.v_lat)
    }
}

/// Eq. 3.33–3.35 (small yaw and conicity).
///
/// **Decision (signs)**, docs/MODEL.md §8: V_lat_w = ẏ − Vψ as derived in Eq. 3.33
/// (the stochastic chapters print +Vψ), and Ω_w uses V/R_w as section 4.1
/// explains it.
pub fn creepage(k: &Kinematics) -> Creepage {
    let v = k.speed;
    let v_long_wheel = v + k.half_gauge * k.dpsi;
    let v_lat_wheel = k.dy - v * k.psi;
    let spin_wheel = v / k.rolling_radius * k.conicity + k.dpsi;
    // The rail rolls at the wheel's rolling radius, does not slide sideways
    // and does not spin.
    let v_long_rail = v * k.rolling_radius / k.mean_radius;
    let v_long = v_long_wheel - v_long_rail;
    let v_lat = v_lat_wheel;
    // Creepages are velocities over V: one division, three products.
    let inv_v = 1.0 / v;
    Creepage {
        long: v_long * inv_v,
        lat: v_lat * inv_v,
        spin: spin_wheel * inv_v,
        v_long,
        v_lat,
    }
}

/// Creep forces in the contact plane and the spin moment.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CreepForces {
    pub f_long: f64,
    pub f_lat: f64,
    pub m_spin: f64,
}

/// Kalker's linear theory, Eq. 3.38, with G the combined shear modulus
/// 1/G = ½(1/G_w + 1/G_r) (Eq. 3.39: G itself for equal steels).
pub fn creep_forces(shear: f64, a: f64, b: f64, c: &KalkerCoefficients, xi: &Creepage) -> CreepForces {
    let gab = shear * a * b;
    let root_ab = (a * b).sqrt();
    CreepForces {
        f_long: -gab * c.c11 * xi.long,
        f_lat: -gab * (c.c22 * xi.lat + root_ab * c.c23 * xi.spin),
        m_spin: -gab * (-root_ab * c.c23 * xi.lat + a * b * c.c33 * xi.spin),
    }
}

/// Forces the contact puts on the wheel (and, opposite, the rail).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactForces {
    /// Vertical force F_v.
    pub vertical: f64,
    /// Lateral force F_l.
    pub lateral: f64,
    /// Yaw moment M_z.
    pub yaw_moment: f64,
}

/// Eq. 3.40: the normal force and the lateral creep force act in the contact
/// plane, tilted by the conicity; F_long has no vertical or lateral part.
pub fn contact_forces(f_n: f64, creep: &CreepForces, sin_l: f64, cos_l: f64) -> ContactForces {
    ContactForces {
        vertical: f_n * cos_l - creep.f_lat * sin_l,
        lateral: f_n * sin_l + creep.f_lat * cos_l,
        yaw_moment: creep.m_spin * cos_l,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn centred() -> Kinematics {
        Kinematics {
            speed: 20.0,
            half_gauge: 0.72365,
            conicity: 2.86f64.to_radians(),
            mean_radius: 0.46,
            rolling_radius: 0.46,
            dy: 0.0,
            psi: 0.0,
            dpsi: 0.0,
        }
    }

    #[test]
    fn a_centred_wheel_only_spins() {
        let xi = creepage(&centred());
        assert!(xi.long.abs() < 1e-15 && xi.lat == 0.0);
        // ξ_spin = λ/r_o = 0.0499/0.46 ≈ 0.1085: the paper's "spin creepage ≈ 0.11".
        assert!((xi.spin - 2.86f64.to_radians() / 0.46).abs() < 1e-15);
        assert!((xi.spin - 0.1085).abs() < 1e-3);
    }

    #[test]
    fn creepage_signs() {
        // A yaw angle alone gives ξ_lat = −ψ (V_lat_w = ẏ − Vψ).
        let xi = creepage(&Kinematics {
            psi: 1e-3,
            ..centred()
        });
        assert!((xi.lat + 1e-3).abs() < 1e-15);
        // A smaller rolling radius (wheel shifted right) makes the wheel roll faster than the rail.
        let xi = creepage(&Kinematics {
            rolling_radius: 0.4599,
            ..centred()
        });
        assert!(xi.long > 0.0);
    }

    #[test]
    fn creep_forces_oppose_creepage() {
        let c = KalkerCoefficients {
            c11: 4.0,
            c22: 3.5,
            c23: 1.5,
            c33: 1.0,
        };
        let xi = Creepage {
            long: 1e-3,
            lat: 1e-3,
            spin: 0.0,
            v_long: 0.02,
            v_lat: 0.02,
        };
        let f = creep_forces(0.77e11, 1.8e-3, 9.9e-3, &c, &xi);
        assert!(f.f_long < 0.0 && f.f_lat < 0.0);
        // Spin alone pushes the wheel laterally against it and twists it back.
        let spin = Creepage {
            spin: 0.1,
            ..Creepage::default()
        };
        let f = creep_forces(0.77e11, 1.8e-3, 9.9e-3, &c, &spin);
        assert!(f.f_long == 0.0 && f.f_lat < 0.0 && f.m_spin < 0.0);
        let gab = 0.77e11 * 1.8e-3 * 9.9e-3;
        assert!((f.f_lat + gab * (1.8e-3f64 * 9.9e-3).sqrt() * 1.5 * 0.1).abs() < 1e-9);
    }

    #[test]
    fn contact_forces_resolve_by_the_conicity() {
        let creep = CreepForces {
            f_long: -100.0,
            f_lat: -800.0,
            m_spin: -5.0,
        };
        let (s, c) = 0.05f64.sin_cos();
        let f = contact_forces(7848.0, &creep, s, c);
        assert!((f.vertical - (7848.0 * c + 800.0 * s)).abs() < 1e-9);
        assert!((f.lateral - (7848.0 * s - 800.0 * c)).abs() < 1e-9);
        assert!((f.yaw_moment + 5.0 * c).abs() < 1e-12);
        // Without creep and conicity the wheel only carries the normal force.
        let f = contact_forces(7848.0, &CreepForces::default(), 0.0, 1.0);
        assert_eq!((f.vertical, f.lateral, f.yaw_moment), (7848.0, 0.0, 0.0));
    }
}
