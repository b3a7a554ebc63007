//! The excitation of the instants a Rosenbrock step asks for, kept so
//! that each instant's roughness and track support (a sine and a cosine
//! each, docs/MODEL.md §3) are computed once.
//!
//! A step evaluates f at t + c_i·h; its last three stages, its end's
//! switch, the next step's first f and its Jacobian are all at t + h, and
//! the step's event test reads the switch and its rate at the step's start
//! t again after the stages. So two instants are kept: the step's start
//! (pinned by [`ExcitationCache::start_step_at`]) and the latest other
//! one. The roughness rate dr/dt (the switch's rate and the Jacobian's
//! ∂f/∂t) is kept with its instant once asked for. The same values as
//! computing them afresh, bit for bit.

use super::contact::Excitation;
use super::excitation::roughness_rate;
use super::system::Model;

/// One instant's excitation and, once asked for, its roughness rate.
#[derive(Debug, Clone, Copy)]
struct Instant {
    /// The instant's bits (NaN's at first: no instant).
    bits: u64,
    excitation: Excitation,
    roughness_rate: Option<f64>,
}

impl Instant {
    fn none(model: &Model) -> Instant {
        Instant {
            bits: f64::NAN.to_bits(),
            excitation: Excitation::at(model, f64::NAN),
            roughness_rate: None,
        }
    }
}

/// The step's start and the latest other instant asked for.
pub(super) struct ExcitationCache<'a> {
    model: &'a Model,
    step_start: Instant,
    latest: Instant,
}

impl<'a> ExcitationCache<'a> {
    pub(super) fn new(model: &'a Model) -> Self {
        ExcitationCache {
            model,
            step_start: Instant::none(model),
            latest: Instant::none(model),
        }
    }

    /// The excitation at t.
    pub(super) fn at(&mut self, t: f64) -> Excitation {
        self.instant(t).excitation
    }

    /// dr/dt at t.
    pub(super) fn roughness_rate(&mut self, t: f64) -> f64 {
        let model = self.model;
        let instant = self.instant(t);
        *instant
            .roughness_rate
            .get_or_insert_with(|| roughness_rate(model.params.marr, model.derived.roughness_frequency, t))
    }

    /// A step starts at t: keep t's instant while the step's stages ask
    /// for others (after a rejection the next attempt starts there too).
    pub(super) fn start_step_at(&mut self, t: f64) {
        let instant = *self.instant(t);
        self.step_start = instant;
    }

    fn instant(&mut self, t: f64) -> &mut Instant {
        let bits = t.to_bits();
        if self.step_start.bits == bits {
            return &mut self.step_start;
        }
        if self.latest.bits != bits {
            self.latest = Instant {
                bits,
                excitation: Excitation::at(self.model, t),
                roughness_rate: None,
            };
        }
        &mut self.latest
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::excitation::roughness_rate;

    #[test]
    fn kept_instants_give_the_values_computed_afresh() {
        let model = Model::paper_default();
        let mut cache = ExcitationCache::new(&model);
        let fresh_rate = |t: f64| roughness_rate(model.params.marr, model.derived.roughness_frequency, t);
        cache.start_step_at(0.25);
        for (k, t) in [0.3, 0.25, 0.31, 0.3, 0.25, 1e-3, 0.31, 0.25]
            .into_iter()
            .enumerate()
        {
            assert_eq!(cache.at(t), Excitation::at(&model, t), "#{k}, t = {t}");
            assert_eq!(cache.roughness_rate(t).to_bits(), fresh_rate(t).to_bits(), "#{k}");
            assert_eq!(cache.at(t), Excitation::at(&model, t), "#{k} again");
        }
        cache.start_step_at(0.31);
        assert_eq!(cache.step_start.bits, 0.31f64.to_bits());
        assert_eq!(cache.at(0.25), Excitation::at(&model, 0.25));
        assert_eq!(cache.roughness_rate(0.31).to_bits(), fresh_rate(0.31).to_bits());
    }
}
