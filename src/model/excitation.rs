//! The excitation: rail roughness and the sleeper-periodic track support
//! (SPEC.md section 3, Eq. 3.6–3.8).

use std::f64::consts::TAU;

/// The phase 2π·f·t reduced to [−π, π] before the trigonometry: after 4 s
/// the raw argument is ~1000 rad, and libm's reduction of large arguments
/// was a tenth of the right-hand side's cost. Subtracting whole cycles is
/// exact, so this is sin(ωt) to the same rounding. (Ties to even, not
/// away: one instruction in wasm, where `round` is a library call.)
fn phase(frequency: f64, t: f64) -> f64 {
    let cycles = frequency * t;
    TAU * (cycles - cycles.round_ties_even())
}

/// Rail roughness r(t) = r_max·sin(ω_r t) with ω_r = 2π·`frequency`,
/// positive for an asperity.
pub fn roughness(marr: f64, frequency: f64, t: f64) -> f64 {
    marr * libm::sin(phase(frequency, t))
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
    /// Sleeper passing frequency V/dist in Hz (ω_t = 2πV/dist).
    pub sleeper_frequency: f64,
}

impl Track {
    /// Pad and sleeper act fully over a sleeper and vanish midway between
    /// two (cosine in time); the ballast is always there. Springs and
    /// dampers act in parallel, so they add.
    pub fn support(&self, t: f64) -> TrackSupport {
        let over_sleeper = 0.5 * (1.0 + libm::cos(phase(self.sleeper_frequency, t)));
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
            k_pad: 110e6,
            k_sleeper: 100e6,
            k_ballast: 200e6,
            c_pad: 98e3,
            c_sleeper: 98e3,
            c_ballast: 245e3,
            sleeper_frequency: 20.0 / 0.6,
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
        let f = 20.0 / 0.5; // 40 Hz
        assert!((roughness(20e-6, f, 1.0 / 160.0) - 20e-6).abs() < 1e-18);
        assert!(roughness(20e-6, f, 1.0 / 40.0).abs() < 1e-18);
        // Late in a run the reduced phase gives sin(ω_r t) to the rounding of
        // the direct argument ω_r·t (a few ulp of ~1e3–1e4 rad).
        for t in [3.999_123, 2.5e1, 59.87] {
            let arg = 2.0 * PI * f * t;
            let direct = arg.sin() * 20e-6;
            assert!(
                (roughness(20e-6, f, t) - direct).abs() < 20e-6 * 4.0 * arg * f64::EPSILON,
                "t = {t}"
            );
        }
    }
}
