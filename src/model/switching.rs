//! Events: where a switching function g(t, y) changes sign inside a step
//! (for the model: the approach h_o, contact lost or regained,
//! docs/MODEL.md §10). Both integrators locate the sign change on the
//! step's dense output and retry the step to end there, so the event's
//! time follows the solution, not the step sizes around it.

use super::select::smaller;

/// Retries of a step that crossed an event, shared by both integrators: the
/// first crossing sets `EVENT_RETRIES` tries to end a step at the event
/// (a shorter step may still end past it) and remembers the end of the step
/// that crossed it, so the step after the event can take at least the rest.
pub(crate) struct EventRetry {
    /// Tries left to end the current step at an event (0: not at one).
    tries: u32,
    /// The end of the step that first crossed the event.
    crossing_end: f64,
}

/// Retries of an event step whose own end is already past the crossing.
const EVENT_RETRIES: u32 = 3;

impl EventRetry {
    pub(crate) fn new(t0: f64) -> EventRetry {
        EventRetry {
            tries: 0,
            crossing_end: t0,
        }
    }

    /// Whether a step may still be retried to end at an event: not on the
    /// last try, which is taken as it ends.
    pub(crate) fn may_retry(&self) -> bool {
        self.tries != 1
    }

    /// A step ending at `t_trial` is retried shorter to end at the event.
    pub(crate) fn retry(&mut self, t_trial: f64) {
        if self.tries == 0 {
            self.crossing_end = t_trial;
            self.tries = EVENT_RETRIES;
        } else {
            self.tries -= 1;
        }
    }

    /// Whether the current step was shortened to end at an event.
    pub(crate) fn pending(&self) -> bool {
        self.tries > 0
    }

    /// The end of the step that first crossed the event.
    pub(crate) fn crossing_end(&self) -> f64 {
        self.crossing_end
    }

    /// A step was accepted or rejected: the next one starts afresh.
    pub(crate) fn done(&mut self) {
        self.tries = 0;
    }
}

/// The side of g = 0 a run is on: `None` until g is nonzero (the model
/// starts at h_o = 0 exactly, and the first step says which side it leaves
/// on).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Side(Option<bool>);

impl Side {
    pub fn of(g: f64) -> Side {
        Side(if g == 0.0 { None } else { Some(g > 0.0) })
    }

    /// True when g (at a step's end) is on the other side of a known one.
    pub fn crossed_by(self, g: f64) -> bool {
        match self.0 {
            Some(positive) => g != 0.0 && (g > 0.0) != positive,
            None => false,
        }
    }

    /// Learns the side from g where it was not known yet; true when it did.
    pub fn learn(&mut self, g: f64) -> bool {
        if self.0.is_none() && g != 0.0 {
            self.0 = Some(g > 0.0);
            return true;
        }
        false
    }

    /// Crosses to the other side (after a step that ends at an event).
    pub fn flip(&mut self) {
        self.0 = self.0.map(|p| !p);
    }

    pub fn positive(self) -> Option<bool> {
        self.0
    }
}

/// Where inside a step g may dip across zero and back with both ends on
/// the same side: the extremum θ ∈ (0, 1) of the cubic Hermite through
/// g and its rate at the ends (`m0`, `m1`: the rates times the step) that
/// comes nearer zero than a quarter of the ends' nearer value. The caller
/// checks the dense output there (a brief loss of contact inside one
/// step of Rodas5P would otherwise go unseen).
pub(crate) fn dip(g0: f64, m0: f64, g1: f64, m1: f64) -> Option<f64> {
    if g0 == 0.0 || g1 == 0.0 || (g0 > 0.0) != (g1 > 0.0) {
        return None;
    }
    let sign = if g0 > 0.0 { 1.0 } else { -1.0 };
    let near = 0.25 * smaller(g0 * sign, g1 * sign);
    // p′(θ) = aθ² + bθ + c for the Hermite cubic p.
    let a = 6.0 * (g0 - g1) + 3.0 * (m0 + m1);
    let b = -6.0 * (g0 - g1) - 4.0 * m0 - 2.0 * m1;
    let c = m0;
    let p = |th: f64| {
        let (t2, t3) = (th * th, th * th * th);
        (2.0 * t3 - 3.0 * t2 + 1.0) * g0
            + (t3 - 2.0 * t2 + th) * m0
            + (-2.0 * t3 + 3.0 * t2) * g1
            + (t3 - t2) * m1
    };
    // The roots as q/a and c/q (no cancellation when a is tiny).
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return None;
    }
    let q = -0.5 * (b + if b < 0.0 { -disc.sqrt() } else { disc.sqrt() });
    let roots = [q / a, c / q];
    roots
        .into_iter()
        .filter(|th| *th > 0.0 && *th < 1.0)
        .map(|th| (th, p(th) * sign))
        .filter(|&(_, v)| v < near)
        .min_by(|x, y| x.1.total_cmp(&y.1))
        .map(|(th, _)| th)
}

/// The step fraction θ ∈ (0, 1] where g(θ) first takes the sign of `g1`,
/// given g(0) = `g0` and g(1) = `g1` of opposite signs: the Illinois
/// variant of regula falsi, kept bracketing, until the bracket is below
/// `resolution` (in θ). It returns the bracket's end on `g1`'s side, so a
/// step retried to end there ends past the crossing, not before it.
pub(crate) fn locate(mut g: impl FnMut(f64) -> f64, g0: f64, g1: f64, resolution: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    let (mut g_lo, mut g_hi) = (g0, g1);
    // Which end was kept last (for the Illinois halving): -1 lo, 1 hi.
    let mut kept = 0;
    for _ in 0..100 {
        if hi - lo <= resolution {
            break;
        }
        let secant = hi - g_hi * (hi - lo) / (g_hi - g_lo);
        // A secant point too close to an end bisects instead.
        let margin = 0.01 * (hi - lo);
        let theta = if secant > lo + margin && secant < hi - margin {
            secant
        } else {
            0.5 * (lo + hi)
        };
        let value = g(theta);
        if value == 0.0 || (value > 0.0) == (g1 > 0.0) {
            hi = theta;
            g_hi = value;
            if kept == -1 {
                g_lo *= 0.5;
            }
            kept = -1;
        } else {
            lo = theta;
            g_lo = value;
            if kept == 1 {
                g_hi *= 0.5;
            }
            kept = 1;
        }
    }
    hi
}

/// The intervals [t_from, t_to] on g's negative side (for the model:
/// without contact), from the side at t0 and each event after it
/// (`switched`'s calls, in order); one still open at `t_end` ends there.
pub fn negative_intervals(switches: &[(f64, bool)], t_end: f64) -> Vec<[f64; 2]> {
    let mut intervals = Vec::new();
    let mut from = None;
    for &(t, positive) in switches {
        match (positive, from) {
            (false, None) => from = Some(t),
            (true, Some(start)) => {
                intervals.push([start, t]);
                from = None;
            }
            _ => {}
        }
    }
    if let Some(start) = from {
        intervals.push([start, t_end]);
    }
    intervals
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_dip_across_zero_inside_a_step_is_found_from_the_ends_rates() {
        // g(θ) = (θ − 0.4)² − 0.01: positive at both ends, negative near 0.4.
        let (g0, m0, g1, m1) = (0.15, -0.8, 0.35, 1.2);
        let theta = dip(g0, m0, g1, m1).expect("a dip");
        assert!((theta - 0.4).abs() < 1e-12, "{theta}");
        // Moving away from zero throughout: no dip.
        assert_eq!(dip(0.1, 0.2, 0.3, 0.2), None);
        // Ends on different sides: a plain crossing, not a dip.
        assert_eq!(dip(0.1, -1.0, -0.1, -1.0), None);
    }

    #[test]
    fn negative_intervals_close_at_each_return_and_at_the_end() {
        let switches = [(0.0, true), (0.1, false), (0.2, true), (0.5, false)];
        assert_eq!(negative_intervals(&switches, 1.0), [[0.1, 0.2], [0.5, 1.0]]);
        assert_eq!(negative_intervals(&[(0.0, false)], 2.0), [[0.0, 2.0]]);
        assert!(negative_intervals(&[(0.0, true)], 2.0).is_empty());
    }

    #[test]
    fn locates_a_root_to_the_resolution_on_the_far_side() {
        // g(θ) = cos(3θ) − 0.2 has one root in (0, 1) at acos(0.2)/3.
        let root = libm::acos(0.2) / 3.0;
        let g = |th: f64| libm::cos(3.0 * th) - 0.2;
        let theta = locate(g, g(0.0), g(1.0), 1e-12);
        assert!(theta >= root && theta - root <= 1e-12, "{theta} vs {root}");
        // A root at the very start or end of the step.
        let theta = locate(|th| th - 1e-9, -1e-9, 1.0 - 1e-9, 1e-13);
        assert!((theta - 1e-9).abs() <= 1e-13, "{theta}");
        let theta = locate(|th| 0.999_999 - th, 0.999_999, -1e-6, 1e-13);
        assert!((theta - 0.999_999).abs() <= 1e-13, "{theta}");
    }

    #[test]
    fn a_side_is_learnt_from_the_first_nonzero_value_and_crossed_by_the_other_sign() {
        let mut side = Side::of(0.0);
        assert!(!side.crossed_by(-1.0) && !side.crossed_by(1.0));
        assert!(side.learn(2.0) && !side.learn(-1.0));
        assert_eq!(side.positive(), Some(true));
        assert!(side.crossed_by(-1e-300) && !side.crossed_by(0.0) && !side.crossed_by(3.0));
        side.flip();
        assert_eq!(side.positive(), Some(false));
    }
}
