//! The outputs recorded at every sample (docs/MODEL.md §10), by id.

use super::contact::Contact;
use super::friction::Friction;
use super::state::State;

/// What is known at one sample instant; every output is read from it.
pub struct Sample<'a> {
    pub x: &'a State,
    pub contact: &'a Contact,
    pub friction: &'a Friction,
}

/// Declares the outputs once: enum, id, unit, meaning and how each is read.
macro_rules! outputs {
    ($($variant:ident = $id:literal, $unit:literal, $meaning:literal, |$s:ident| $value:expr;)*) => {
        /// A recorded output. The ids are the CLI's `--series` names (docs/MODEL.md §15).
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Output { $($variant,)* }

        impl Output {
            pub const ALL: &'static [Output] = &[$(Output::$variant,)*];

            pub fn id(self) -> &'static str {
                match self { $(Output::$variant => $id,)* }
            }

            pub fn unit(self) -> &'static str {
                match self { $(Output::$variant => $unit,)* }
            }

            pub fn meaning(self) -> &'static str {
                match self { $(Output::$variant => $meaning,)* }
            }

            pub fn from_id(id: &str) -> Option<Output> {
                match id { $($id => Some(Output::$variant),)* _ => None }
            }

            /// How many outputs there are.
            pub const COUNT: usize = [$(Output::$variant,)*].len();

            /// This output's value at a sample.
            pub fn read(self, sample: &Sample) -> f64 {
                match self { $(Output::$variant => { let $s = sample; $value },)* }
            }

            /// Every output's value at a sample, in [`Output::ALL`]'s order:
            /// what [`Output::read`] gives each, read in one pass (a run
            /// records all of them at every sample; a dispatch per output
            /// was a third of the recording's instructions).
            pub fn read_all(sample: &Sample) -> [f64; Output::COUNT] {
                [$({ let $s = sample; $value },)*]
            }
        }
    };
}

outputs! {
    ZB = "z_b", "m", "body vertical displacement (down +)", |s| s.x.z_b();
    DzB = "dz_b", "m/s", "body vertical velocity", |s| s.x.dz_b();
    ZW = "z_w", "m", "wheel vertical displacement (down +)", |s| s.x.z_w();
    DzW = "dz_w", "m/s", "wheel vertical velocity", |s| s.x.dz_w();
    ZR = "z_r", "m", "rail vertical displacement (down +)", |s| s.x.z_r();
    DzR = "dz_r", "m/s", "rail vertical velocity", |s| s.x.dz_r();
    Y = "y", "m", "wheel lateral displacement", |s| s.x.y();
    Dy = "dy", "m/s", "wheel lateral velocity", |s| s.x.dy();
    Psi = "psi", "rad", "wheel yaw angle", |s| s.x.psi();
    Dpsi = "dpsi", "rad/s", "wheel yaw rate", |s| s.x.dpsi();
    R = "r", "m", "rail roughness", |s| s.contact.roughness;
    HO = "h_o", "m", "relative wheel–rail approach (> 0 in contact)", |s| s.contact.h_o;
    KH = "K_H", "N/m^1.5", "Hertzian stiffness (0 while contact is lost)", |s| s.contact.k_h;
    FN = "F_n", "N", "normal contact force", |s| s.contact.f_n;
    RW = "R_w", "m", "wheel rolling radius at the contact", |s| s.contact.r_w;
    RR = "R_r", "m", "rail head radius of curvature at the contact", |s| s.contact.r_r;
    A = "a", "m", "longitudinal contact semi-axis", |s| s.contact.ellipse.a;
    B = "b", "m", "lateral contact semi-axis", |s| s.contact.ellipse.b;
    C11 = "C11", "", "Kalker coefficient C11", |s| s.contact.kalker.c11;
    C22 = "C22", "", "Kalker coefficient C22", |s| s.contact.kalker.c22;
    C23 = "C23", "", "Kalker coefficient C23", |s| s.contact.kalker.c23;
    C33 = "C33", "", "Kalker coefficient C33", |s| s.contact.kalker.c33;
    XiLong = "xi_long", "", "longitudinal creepage", |s| s.contact.creepage.long;
    XiLat = "xi_lat", "", "lateral creepage", |s| s.contact.creepage.lat;
    XiSpin = "xi_spin", "1/m", "spin creepage", |s| s.contact.creepage.spin;
    FLong = "F_long", "N", "longitudinal creep force", |s| s.contact.creep.f_long;
    FLat = "F_lat", "N", "lateral creep force", |s| s.contact.creep.f_lat;
    MSpin = "M_spin", "N·m", "spin creep moment", |s| s.contact.creep.m_spin;
    FV = "F_v", "N", "vertical contact force on the wheel", |s| s.contact.forces.vertical;
    FL = "F_l", "N", "lateral contact force on the wheel", |s| s.contact.forces.lateral;
    MZ = "M_z", "N·m", "contact yaw moment on the wheel", |s| s.contact.forces.yaw_moment;
    KTrack = "K_track", "N/m", "track stiffness under the wheel", |s| s.contact.support.stiffness;
    CTrack = "C_track", "N·s/m", "track damping under the wheel", |s| s.contact.support.damping;
    VTan = "V_tan", "m/s", "tangential sliding speed", |s| s.contact.creepage.v_tan();
    CLong = "c_long", "N·s/m", "longitudinal contact damping (Eq. 3.5)", |s| s.friction.c_long;
    CLat = "c_lat", "N·s/m", "lateral contact damping (Eq. 3.5)", |s| s.friction.c_lat;
    VStar = "V_star", "", "dimensionless velocity V*", |s| s.friction.v_star;
    RStar = "R_star", "", "dimensionless contact resistance R*", |s| s.friction.r_star;
    MuSlip = "mu_slip", "", "CoF, slip part", |s| s.friction.mu_slip;
    MuStick = "mu_stick", "", "CoF, stick part", |s| s.friction.mu_stick;
    MuTotal = "mu_total", "", "coefficient of friction μ = μ_slip + μ_stick", |s| s.friction.mu_total;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn read_all_is_read_of_every_output() {
        use crate::model::contact::{evaluate, Normal};
        use crate::model::friction::Friction;
        use crate::model::system::Model;
        let model = Model::paper_default();
        let mut x = model.params.initial_state();
        for (n, v) in x.iter_mut().enumerate() {
            *v += 1e-6 * (n as f64 + 1.0);
        }
        let state = State(x);
        let contact = evaluate(&model, 0.0123, &state, Normal::Dynamic);
        let friction = Friction {
            c_long: 1.0,
            c_lat: 2.0,
            v_star: 3.0,
            r_star: 4.0,
            mu_slip: 5.0,
            mu_stick: 6.0,
            mu_total: 11.0,
        };
        let sample = Sample {
            x: &state,
            contact: &contact,
            friction: &friction,
        };
        let all = Output::read_all(&sample);
        assert_eq!(all.len(), Output::ALL.len());
        for (&o, v) in Output::ALL.iter().zip(all) {
            assert_eq!(v.to_bits(), o.read(&sample).to_bits(), "{}", o.id());
        }
    }

    #[test]
    fn ids_round_trip_and_are_unique() {
        for &o in Output::ALL {
            assert_eq!(Output::from_id(o.id()), Some(o));
        }
        let mut ids: Vec<_> = Output::ALL.iter().map(|o| o.id()).collect();
        ids.sort();
        ids.dedup();
        assert_eq!(ids.len(), Output::ALL.len());
        assert_eq!(Output::from_id("nope"), None);
        assert_eq!(Output::ALL[Output::MuTotal as usize], Output::MuTotal);
    }
}
