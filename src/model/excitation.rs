//! The excitation: rail roughness and the sleeper-periodic track support
//! (docs/MODEL.md §3, Eq. 3.6–3.8).

use std::f64::consts::TAU;

/// The phase 2π·f·t as a quarter turn q (mod 4) and a rest x ∈ [−π/4, π/4]:
/// 2π·f·t = 2π·k + q·π/2 + x for a whole k. After 4 s the raw argument is
/// ~1000 rad, and libm's reduction of large arguments was a tenth of the
/// right-hand side's cost; even of arguments up to π it is a few per cent,
/// while for |x| ≤ π/4 libm goes straight to its kernel. The fractional
/// cycle u = f·t − round(f·t) ∈ [−½, ½] and its split u = q/4 + r are exact
/// (Sterbenz), so x = 2π·r has one rounding: sin(ωt) to the same accuracy.
/// (Ties to even, not away: one instruction in wasm, where `round` is a
/// library call.)
fn quarter_turns(frequency: f64, t: f64) -> (i32, f64) {
    let cycles = frequency * t;
    let u = cycles - nearest(cycles);
    let q = nearest(4.0 * u);
    (q as i32, TAU * (u - 0.25 * q))
}

/// `x.round_ties_even()`, bit for bit. In wasm that is one instruction
/// (f64.nearest); natively, x86-64's baseline (SSE2) has no rounding
/// instruction and it is a call of libc's `rint`, four per excitation
/// (2 % of a run's time, perf). Adding and taking off 2^52 rounds
/// |x| < 2^52 to a whole number in the current rounding mode, which is
/// to nearest, ties to even (Rust never changes it); beyond, every
/// double is whole already. The sign is put back, so −0.3 gives −0.
fn nearest(x: f64) -> f64 {
    if cfg!(target_arch = "wasm32") {
        return x.round_ties_even();
    }
    const TWO_52: f64 = 4_503_599_627_370_496.0;
    let a = x.abs();
    if a < TWO_52 {
        ((a + TWO_52) - TWO_52).copysign(x)
    } else {
        x
    }
}

/// sin(q·π/2 + x).
fn sin_quarters(q: i32, x: f64) -> f64 {
    match q & 3 {
        0 => libm::sin(x),
        1 => libm::cos(x),
        2 => -libm::sin(x),
        _ => -libm::cos(x),
    }
}

/// sin(2π·f·t).
fn sin_turns(frequency: f64, t: f64) -> f64 {
    let (q, x) = quarter_turns(frequency, t);
    sin_quarters(q, x)
}

/// cos(2π·f·t) = sin(2π·f·t + π/2): one quarter turn on.
fn cos_turns(frequency: f64, t: f64) -> f64 {
    let (q, x) = quarter_turns(frequency, t);
    sin_quarters(q + 1, x)
}

/// Rail roughness r(t) = r_max·sin(ω_r t) with ω_r = 2π·`frequency`,
/// positive for an asperity.
pub fn roughness(marr: f64, frequency: f64, t: f64) -> f64 {
    marr * sin_turns(frequency, t)
}

/// dr/dt = r_max·ω_r·cos(ω_r t), for the Jacobian's ∂f/∂t.
pub fn roughness_rate(marr: f64, frequency: f64, t: f64) -> f64 {
    marr * TAU * frequency * cos_turns(frequency, t)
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
        let over_sleeper = 0.5 * (1.0 + cos_turns(self.sleeper_frequency, t));
        TrackSupport {
            stiffness: over_sleeper * (self.k_pad + self.k_sleeper) + self.k_ballast,
            damping: over_sleeper * (self.c_pad + self.c_sleeper) + self.c_ballast,
        }
    }

    /// d/dt of [`Track::support`]: dK_track/dt and dC_track/dt, for the
    /// Jacobian's ∂f/∂t.
    pub fn support_rate(&self, t: f64) -> TrackSupport {
        let f = self.sleeper_frequency;
        let d_over_sleeper = -0.5 * TAU * f * sin_turns(f, t);
        TrackSupport {
            stiffness: d_over_sleeper * (self.k_pad + self.k_sleeper),
            damping: d_over_sleeper * (self.c_pad + self.c_sleeper),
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
    fn nearest_is_round_ties_even_bit_for_bit() {
        let two_52 = 2f64.powi(52);
        let mut cases = vec![0.0, -0.0, 0.5, -0.5, 1.5, -1.5, 2.5, -2.5, 0.49999999999999994];
        cases.extend([two_52 - 0.5, two_52 - 1.5, two_52, -two_52, 2.0 * two_52 + 2.0]);
        cases.extend([
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
        ]);
        // Quarters and halves around small whole numbers, and a spread of
        // magnitudes, both signs.
        for k in -40..=40 {
            for frac in [0.0, 0.25, 0.5, 0.75] {
                cases.push(k as f64 + frac);
            }
        }
        for k in 0..2000 {
            let x = libm::sin(k as f64 * 0.731) * 10f64.powi(k % 19 - 3);
            cases.extend([x, -x, libm::nextafter(x, 0.0)]);
        }
        for x in cases {
            assert_eq!(nearest(x).to_bits(), x.round_ties_even().to_bits(), "{x:e}");
        }
        assert!(nearest(f64::NAN).is_nan());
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
    fn quarter_turns_give_sin_and_cos_of_the_whole_phase() {
        // Against libm on the direct argument, over many cycles and on every
        // quarter-turn boundary (where q changes), to a few ulp of the argument.
        let f = 40.0;
        let mut ts: Vec<f64> = (0..20_000).map(|i| i as f64 * 1.37e-4).collect();
        ts.extend((0..64).map(|k| k as f64 / (4.0 * f))); // u = k/4 exactly
        ts.extend((0..64).map(|k| (k as f64 + 0.5) / (4.0 * f))); // x = ±π/4
        for t in ts {
            let arg = TAU * f * t;
            let tol = 4.0 * arg.abs().max(1.0) * f64::EPSILON;
            assert!((sin_turns(f, t) - libm::sin(arg)).abs() <= tol, "sin at t = {t}");
            assert!((cos_turns(f, t) - libm::cos(arg)).abs() <= tol, "cos at t = {t}");
        }
        // Exact at the quarter turns themselves.
        assert_eq!(sin_turns(f, 1.0 / (4.0 * f)), 1.0);
        assert_eq!(cos_turns(f, 1.0 / (2.0 * f)), -1.0);
        assert_eq!(sin_turns(f, 3.0 / (4.0 * f)), -1.0);
        assert_eq!(cos_turns(f, 0.0), 1.0);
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
