//! The excitation: rail roughness and the sleeper-periodic track support
//! (SPEC.md section 3, Eq. 3.6–3.8).

/// Rail roughness r(t) = r_max·sin(ω_r t), positive for an asperity.
pub fn roughness(marr: f64, omega_r: f64, t: f64) -> f64 {
    marr * (omega_r * t).sin()
}

/// Track stiffness and damping under the wheel at time t.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrackSupport {
    pub stiffness: f64,
    pub damping: f64,
}

/// Maximum pad, sleeper and ballast properties, from which the support
/// under the moving wheel is formed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Track {
    pub k_pad: f64,
    pub k_sleeper: f64,
    pub k_ballast: f64,
    pub c_pad: f64,
    pub c_sleeper: f64,
    pub c_ballast: f64,
    /// Sleeper passing angular frequency ω_t = 2πV/dist.
    pub omega_t: f64,
}

impl Track {
    /// Pad and sleeper act fully over a sleeper and vanish midway between
    /// two (cosine in time); the ballast is always there. Springs and
    /// dampers act in parallel, so they add.
    pub fn support(&self, t: f64) -> TrackSupport {
        let over_sleeper = 0.5 * (1.0 + (self.omega_t * t).cos());
        TrackSupport {
            stiffness: over_sleeper * (self.k_pad + self.k_sleeper) + self.k_ballast,
            damping: over_sleeper * (self.c_pad + self.c_sleeper) + self.c_ballast,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn default_track() -> Track {
        Track {
            k_pad: 110e6, k_sleeper: 100e6, k_ballast: 200e6,
            c_pad: 98e3, c_sleeper: 98e3, c_ballast: 245e3,
            omega_t: 2.0 * PI * 20.0 / 0.6,
        }
    }

    #[test]
    fn support_is_full_over_a_sleeper_and_ballast_only_between() {
        let track = default_track();
        let at_sleeper = track.support(0.0);
        assert_eq!(at_sleeper.stiffness, 410e6);
        assert_eq!(at_sleeper.damping, 441e3);
        // Half a sleeper period later the wheel is midway between sleepers.
        let midway = track.support(0.5 * 0.6 / 20.0);
        assert!((midway.stiffness - 200e6).abs() < 1e-3);
        assert!((midway.damping - 245e3).abs() < 1e-6);
    }

    #[test]
    fn roughness_has_the_wavelength_period() {
        let omega_r = 2.0 * PI * 20.0 / 0.5; // 40 Hz
        assert!((roughness(20e-6, omega_r, 1.0 / 160.0) - 20e-6).abs() < 1e-18);
        assert!(roughness(20e-6, omega_r, 1.0 / 40.0).abs() < 1e-18);
    }
}
