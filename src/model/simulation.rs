//! A deterministic run: integrate, sample, record every output
//! (docs/MODEL.md §10).

use nalgebra::SMatrix;

use super::contact::{evaluate, evaluate_under, Contact, Excitation, Normal};
use super::equations::{accelerations, derivatives, derivatives_under, jacobian_under};
use super::excitation_cache::ExcitationCache;
use super::friction::{coefficient_of_friction, CofInputs};
use super::integrator::{integrate_dopri5_with_events, Events, Failure, Method, SolverStats, Tolerances};
use super::outputs::{Output, Sample};
use super::rosenbrock::{integrate_rodas5p, Problem};
use super::select::larger;
use super::state::State;
use super::state::DIM;
use super::switching::negative_intervals;
use super::system::Model;
use crate::error::{Error, Result};

/// Solver settings of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverOptions {
    pub method: Method,
    pub rtol: f64,
    pub atol: f64,
}

impl SolverOptions {
    /// The default method at its default tolerances, chosen by
    /// measurement against Dormand–Prince at rtol 1e-10 (docs/integrator.md,
    /// "Tolerances"; `tests/integration/model_accuracy.rs` checks the criterion on a
    /// random draw of 200 settings). The displacements' atol is the one that
    /// matters: μ follows the approach h_o ~ 1e-5 m, so rtol and the
    /// velocities' atol (ten times the displacements',
    /// `Equations::ATOL_SCALE`) can be looser.
    pub const DEFAULT: SolverOptions = SolverOptions::RODAS5P;

    /// Rodas5P at its default tolerances (see [`DEFAULT`](Self::DEFAULT)).
    pub const RODAS5P: SolverOptions = SolverOptions {
        method: Method::Rodas5p,
        rtol: 1e-4,
        atol: 5e-7,
    };

    /// Dormand–Prince at the tolerances chosen for it by measurement
    /// (`tests/integration/model_paper.rs` checked them while it was the default):
    /// halving both changes μ_total by at most 1.0e-4 at any sample of the
    /// default run and of every paper quantity pushed to ±50 %, ten times
    /// inside the 1e-3 asked for. Looser settings save few steps (3e-4
    /// takes 14 400 steps against 17 400 here; 1e-3 sits on the explicit
    /// stability floor near 11 700) and have less margin (5e-4 already
    /// misses 1e-3 with the sleeper distance halved).
    pub const DOPRI5: SolverOptions = SolverOptions {
        method: Method::Dopri5,
        rtol: 1e-4,
        atol: 1e-7,
    };

    /// `method` at its default tolerances.
    pub fn for_method(method: Method) -> SolverOptions {
        match method {
            Method::Dopri5 => Self::DOPRI5,
            Method::Rodas5p => Self::RODAS5P,
        }
    }

    /// The method named `id` (`field` names the input in the error).
    pub fn parse_method(field: &str, id: &str) -> Result<Method> {
        Method::from_id(id).ok_or_else(|| {
            let names: Vec<&str> = Method::ALL.iter().map(|m| m.id()).collect();
            Error::new(field, format!("\"{id}\" is not one of {}", names.join(", ")))
        })
    }

    pub fn validate(&self) -> Result<()> {
        let check = |id: &str, v: f64| {
            if v.is_finite() && (1e-14..=1e-1).contains(&v) {
                Ok(())
            } else {
                Err(Error::new(
                    id,
                    format!("{v} is outside the allowed range [1e-14, 0.1]"),
                ))
            }
        };
        check("rtol", self.rtol)?;
        check("atol", self.atol)
    }
}

impl Default for SolverOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Every output at every sample time (the default: none yet).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trajectory {
    pub t: Vec<f64>,
    /// `series[o as usize][k]` is output `o` at `t[k]`.
    pub series: Vec<Vec<f64>>,
    pub stats: SolverStats,
    /// The intervals [t_from, t_to] without contact (h_o ≤ 0), located as
    /// events by the integrator (docs/MODEL.md §10); one still open at
    /// T_end ends at T_end.
    pub contact_lost: Vec<[f64; 2]>,
}

impl Trajectory {
    /// How many stats follow the series in [`to_flat`](Self::to_flat).
    pub const FLAT_STATS: usize = 6;

    /// `output` at every sample; empty if the run did not record it
    /// ([`simulate_recording`]).
    pub fn get(&self, output: Output) -> &[f64] {
        self.series.get(output as usize).map_or(&[], Vec::as_slice)
    }

    /// Whether the run recorded `output` (every sample of it).
    pub fn recorded(&self, output: Output) -> bool {
        self.get(output).len() == self.t.len()
    }

    /// All series back to back in `Output::ALL` order, then the stats:
    /// steps, rejected, rhs_evals, jacobians, lu and the method's index in
    /// `Method::ALL`, then the intervals without contact as their count and
    /// their ends: one buffer a web worker can transfer.
    pub fn to_flat(&self) -> Vec<f64> {
        let mut flat: Vec<f64> = self.series.iter().flatten().copied().collect();
        flat.extend(self.flat_tail());
        flat
    }

    /// What follows the series in [`to_flat`](Self::to_flat): the solver's
    /// stats, then the count of intervals without contact and their ends.
    pub fn flat_tail(&self) -> Vec<f64> {
        let s = &self.stats;
        let method = Method::ALL.iter().position(|&m| m == s.method).unwrap_or(0);
        let mut tail = vec![
            s.steps as f64,
            s.rejected as f64,
            s.rhs_evals as f64,
            s.jacobians as f64,
            s.lu as f64,
            method as f64,
        ];
        tail.push(self.contact_lost.len() as f64);
        tail.extend(self.contact_lost.iter().flatten());
        tail
    }

    /// The stretches of samples where the wheel is off the rail or nearly:
    /// F_n under [`LIGHT_CONTACT`] of the static force (F_n at t = 0),
    /// each [t_from, t_to] from its first such sample to the next sample
    /// (to T_end for one still open), so a chart's shade covers the
    /// segments drawn from them. Where μ is not a friction level
    /// (docs/MODEL.md §10, "Near loss of contact").
    pub fn off_rail(&self) -> Vec<[f64; 2]> {
        let f_n = self.get(Output::FN);
        let Some(&static_force) = f_n.first() else {
            return Vec::new();
        };
        let floor = LIGHT_CONTACT * static_force;
        let mut intervals = Vec::new();
        let mut from = None;
        for (k, (&t, &f)) in self.t.iter().zip(f_n).enumerate() {
            match (f < floor, from) {
                (true, None) => from = Some(k),
                (false, Some(start)) => {
                    intervals.push([self.t[start], t]);
                    from = None;
                }
                _ => {}
            }
        }
        if let (Some(start), Some(&end)) = (from, self.t.last()) {
            intervals.push([self.t[start], end]);
        }
        intervals
    }

    /// The inverse of [`to_flat`](Self::to_flat) for sample times `t`.
    pub fn from_flat(t: Vec<f64>, flat: &[f64]) -> Result<Trajectory> {
        Self::from_flat_of(t, Output::ALL, flat)
    }

    /// The inverse of [`to_flat`](Self::to_flat) of a run that recorded
    /// only `recorded` ([`simulate_recording`]); the other series stay empty.
    pub fn from_flat_of(t: Vec<f64>, recorded: &[Output], flat: &[f64]) -> Result<Trajectory> {
        let n = t.len();
        let kept: Vec<Output> = Output::ALL
            .iter()
            .copied()
            .filter(|o| recorded.contains(o))
            .collect();
        let head = n * kept.len() + Self::FLAT_STATS;
        let count = flat.get(head).copied().unwrap_or(f64::NAN);
        let expected = if count.is_finite() && count >= 0.0 && count.fract() == 0.0 {
            head + 1 + 2 * count as usize
        } else {
            head + 1
        };
        if flat.len() != expected || !count.is_finite() {
            return Err(Error::new(
                "trajectory",
                format!("{} values, expected {expected} for {n} samples", flat.len()),
            ));
        }
        let contact_lost = flat[head + 1..].chunks(2).map(|c| [c[0], c[1]]).collect();
        let mut series = vec![Vec::new(); Output::ALL.len()];
        for (o, row) in kept.iter().zip(flat[..n * kept.len()].chunks(n.max(1))) {
            series[*o as usize] = row.to_vec();
        }
        let s = &flat[n * kept.len()..head];
        let method = Method::ALL
            .get(s[5] as usize)
            .copied()
            .ok_or_else(|| Error::new("trajectory", format!("{} is not a method's index", s[5])))?;
        let stats = SolverStats {
            method,
            steps: s[0] as u64,
            rejected: s[1] as u64,
            rhs_evals: s[2] as u64,
            jacobians: s[3] as u64,
            lu: s[4] as u64,
        };
        Ok(Trajectory {
            t,
            series,
            stats,
            contact_lost,
        })
    }
}

/// Sample times 0, 1/f_s, …, up to T_end (2101 for the default 4 s at 525 Hz).
pub fn sample_times(t_end: f64, sample_rate: f64) -> Vec<f64> {
    let intervals = (t_end * sample_rate + 1e-9).floor() as usize;
    (0..=intervals).map(|k| k as f64 / sample_rate).collect()
}

/// Beyond these the model has left its physical meaning (the wheel would
/// be a metre off the rail): stop with an error rather than record garbage.
const MAX_DISPLACEMENT: f64 = 1.0;
const MAX_YAW: f64 = 1.0;

/// Runs the model over [0, T_end], recording every output.
pub fn simulate(model: &Model, options: &SolverOptions) -> Result<Trajectory> {
    simulate_recording(model, options, Output::ALL)
}

/// [`simulate`] keeping only the series of `recorded` (the others stay
/// empty): a study holds only what it reports (docs/MODEL.md §15). Every
/// output is still computed and checked at every sample, so the run, and
/// where it stops, are those of [`simulate`].
pub fn simulate_recording(model: &Model, options: &SolverOptions, recorded: &[Output]) -> Result<Trajectory> {
    options.validate()?;
    let p = &model.params;
    let t = sample_times(p.t_end, p.sample_rate);
    let mut series: Vec<Vec<f64>> = Output::ALL
        .iter()
        .map(|o| {
            if recorded.contains(o) {
                vec![0.0; t.len()]
            } else {
                Vec::new()
            }
        })
        .collect();
    let tol = Tolerances {
        rtol: options.rtol,
        atol: options.atol,
    };
    let mut bad_output = None;
    let observe = |k: usize, time: f64, x: &[f64; DIM]| {
        let state = State(*x);
        if !physical(&state) {
            return false;
        }
        let normal = if k == 0 { Normal::Static } else { Normal::Dynamic };
        match record(model, time, &state, normal, &mut series, k) {
            Ok(()) => true,
            Err(output) => {
                bad_output = Some(output);
                false
            }
        }
    };
    let x0 = p.initial_state();
    let mut switches = Vec::new();
    let outcome = match options.method {
        Method::Dopri5 => {
            let events = Events {
                switch: |time: f64, x: &[f64; DIM]| {
                    approach(&State(*x), Excitation::at(model, time).roughness)
                },
                switched: |time: f64, in_contact: bool| switches.push((time, in_contact)),
            };
            integrate_dopri5_with_events(
                |time, x, dx| derivatives(model, time, &State(*x), dx),
                events,
                0.0,
                x0,
                &t,
                tol,
                observe,
            )
        }
        Method::Rodas5p => {
            let mut equations = Equations::new(model);
            let outcome = integrate_rodas5p(&mut equations, 0.0, x0, &t, tol, observe);
            switches = equations.switches;
            outcome
        }
    };
    match outcome {
        Ok(stats) => Ok(Trajectory {
            contact_lost: negative_intervals(&switches, *t.last().unwrap_or(&0.0)),
            t,
            series,
            stats,
        }),
        Err(failure) => Err(diverged(failure, bad_output)),
    }
}

/// The approach h_o = z_w − z_r + r (docs/MODEL.md §5): > 0 in contact;
/// the switching function of contact loss and regain.
fn approach(x: &State, roughness: f64) -> f64 {
    x.z_w() - x.z_r() + roughness
}

/// The equations of motion as Rodas5P sees them: the right-hand side and
/// its Jacobian (`equations::jacobian`), with the excitation of the
/// instants a step asks for kept (`ExcitationCache`: 5 excitations per
/// step attempt, each a sine and a cosine, the same values). The contact
/// of a step's f0 is kept too: the step's Jacobian is at the same (t, x)
/// and takes it from there, one contact evaluation of the nine per step
/// fewer, the same values (only there: kept on every right-hand side, the
/// copies cost more than the evaluation saved).
struct Equations<'a> {
    model: &'a Model,
    excitation: ExcitationCache<'a>,
    /// The instant (its bits) and the state of `contact`, f0's.
    contact_at: (u64, [f64; DIM]),
    contact: Contact,
    /// The side at t = 0 and each contact event: (t, in contact after).
    switches: Vec<(f64, bool)>,
    /// The approach at which F_n is [`LIGHT_CONTACT`] of the static force.
    light_approach: f64,
}

/// A normal force under this fraction of the static one is light contact
/// (docs/MODEL.md §10, "Near loss of contact").
pub const LIGHT_CONTACT: f64 = 0.05;

/// **Decision (approach tolerance)**, docs/MODEL.md §10: Rodas5P's error
/// norm also holds the approach h_o to this fraction of itself (of its
/// value at light contact, where smaller): μ ~ F_n^(−½) follows h_o, and
/// near loss of contact the displacements' atol is larger than h_o.
const APPROACH_RTOL: f64 = 3e-4;

impl<'a> Equations<'a> {
    fn new(model: &'a Model) -> Self {
        Equations {
            model,
            excitation: ExcitationCache::new(model),
            contact_at: (f64::NAN.to_bits(), [f64::NAN; DIM]),
            contact: Contact::default(),
            switches: Vec::new(),
            light_approach: light_approach(model),
        }
    }

    /// True when `contact` is at these bits of (t, x).
    fn kept_contact_is_at(&self, t: f64, x: &[f64; DIM]) -> bool {
        let (instant, state) = &self.contact_at;
        *instant == t.to_bits() && state.iter().zip(x).all(|(a, b)| a.to_bits() == b.to_bits())
    }
}

impl Problem<DIM> for Equations<'_> {
    /// x = [z_b, ż_b, z_w, ż_w, z_r, ż_r, y, ẏ, ψ, ψ̇] (docs/MODEL.md §1):
    /// every position's derivative is its velocity, so Rodas5P solves its
    /// stages for the 5 velocity increments alone.
    const SECOND_ORDER: bool = true;

    /// **Decision (velocity tolerance)**, docs/MODEL.md §10: atol holds for
    /// the displacements (m, rad), ten times atol for the velocities (m/s,
    /// rad/s): a velocity error of 10·atol held for 0.1 s moves a
    /// displacement by atol. μ follows the approach h_o ~ 1e-5 m, so the
    /// displacements' atol is what the accuracy criterion needs, and the
    /// scaled velocities save steps at the same accuracy
    /// (`examples/tolerance_sweep.rs`, docs/integrator.md).
    const ATOL_SCALE: [f64; DIM] = [1.0, 10.0, 1.0, 10.0, 1.0, 10.0, 1.0, 10.0, 1.0, 10.0];

    fn rhs(&mut self, t: f64, y: &[f64; DIM], dy: &mut [f64; DIM]) {
        let excitation = self.excitation.at(t);
        derivatives_under(self.model, &excitation, &State(*y), dy);
    }

    fn rhs_at_step_start(&mut self, t: f64, y: &[f64; DIM], dy: &mut [f64; DIM]) {
        let excitation = self.excitation.at(t);
        self.contact = evaluate_under(self.model, &excitation, &State(*y), Normal::Dynamic);
        self.contact_at = (t.to_bits(), *y);
        accelerations(self.model, &State(*y), &self.contact, dy);
    }

    /// The approach h_o: in contact when > 0; Hertz's force has a kink at 0.
    fn switch(&mut self, t: f64, y: &[f64; DIM]) -> f64 {
        approach(&State(*y), self.excitation.at(t).roughness)
    }

    /// dh_o/dt = ż_w − ż_r + ṙ.
    fn switch_rate(&mut self, t: f64, y: &[f64; DIM]) -> f64 {
        let x = State(*y);
        x.dz_w() - x.dz_r() + self.excitation.roughness_rate(t)
    }

    fn switched(&mut self, t: f64, in_contact: bool) {
        self.switches.push((t, in_contact));
    }

    fn switch_scale(&self, h_o: f64) -> f64 {
        APPROACH_RTOL * larger(h_o.abs(), self.light_approach)
    }

    fn jacobian(
        &mut self,
        t: f64,
        y: &[f64; DIM],
        f0: &[f64; DIM],
        jac: &mut SMatrix<f64, DIM, DIM>,
        f_t: &mut [f64; DIM],
    ) -> u64 {
        // Every step starts with its Jacobian: keep t's excitation.
        self.excitation.start_step_at(t);
        let excitation = self.excitation.at(t);
        let dr = self.excitation.roughness_rate(t);
        if !self.kept_contact_is_at(t, y) {
            self.contact = evaluate_under(self.model, &excitation, &State(*y), Normal::Dynamic);
            self.contact_at = (t.to_bits(), *y);
        }
        let contact = self.contact;
        jacobian_under(
            self.model,
            (&excitation, dr),
            &contact,
            t,
            &State(*y),
            f0,
            jac,
            f_t,
        )
    }
}

/// The approach where F_n = [`LIGHT_CONTACT`]·M_w·g on the initial radii
/// (F_n ∝ h_o^{3/2}).
fn light_approach(model: &Model) -> f64 {
    let x0 = State(model.params.initial_state());
    let h_static = evaluate(model, 0.0, &x0, Normal::Static).h_o;
    h_static * libm::pow(LIGHT_CONTACT, 2.0 / 3.0)
}

fn physical(x: &State) -> bool {
    let s = &x.0;
    s.iter().all(|v| v.is_finite())
        && [x.z_b(), x.z_w(), x.z_r(), x.y()]
            .iter()
            .all(|v| v.abs() <= MAX_DISPLACEMENT)
        && x.psi().abs() <= MAX_YAW
}

/// Records every output of sample `k`; returns the first non-finite one.
fn record(
    model: &Model,
    t: f64,
    x: &State,
    normal: Normal,
    series: &mut [Vec<f64>],
    k: usize,
) -> std::result::Result<(), Output> {
    let contact = evaluate(model, t, x, normal);
    let friction = coefficient_of_friction(
        &model.derived.cof,
        &CofInputs {
            young: model.params.young,
            poisson: model.params.poisson,
            speed: model.params.train_speed,
            a: contact.ellipse.a,
            b: contact.ellipse.b,
            a_over_b: if contact.ellipse.b > 0.0 {
                contact.ellipse.a / contact.ellipse.b * model.factors.a_over_b
            } else {
                0.0
            },
            c11: contact.kalker.c11,
            c22: contact.kalker.c22,
            v_tan: contact.creepage.v_tan(),
            f_n: contact.f_n,
            h_o: contact.h_o,
            sigma_tan: model.derived.sigma_tan,
        },
    );
    let sample = Sample {
        x,
        contact: &contact,
        friction: &friction,
    };
    let values = Output::read_all(&sample);
    if let Some(bad) = values.iter().position(|v| !v.is_finite()) {
        return Err(Output::ALL[bad]);
    }
    for (column, v) in series.iter_mut().zip(values) {
        if let Some(slot) = column.get_mut(k) {
            *slot = v;
        }
    }
    Ok(())
}

fn diverged(failure: Failure, bad_output: Option<Output>) -> Error {
    let why = match (failure, bad_output) {
        (Failure::Rejected { t }, Some(o)) => {
            format!("the output {} became non-finite at t = {t:.4} s", o.id())
        }
        (Failure::Rejected { t }, None) => {
            format!("the solution left the physical range at t = {t:.4} s (a displacement beyond 1 m or a yaw beyond 1 rad)")
        }
        (Failure::StepTooSmall { t }, _) => {
            format!("the step size collapsed at t = {t:.4} s (the solution is blowing up)")
        }
        (Failure::TooManySteps { t }, _) => {
            format!("the step budget ran out at t = {t:.4} s (the solution is blowing up)")
        }
        (Failure::Singular { t }, _) => {
            format!(
                "the implicit method's matrix became singular at t = {t:.4} s (the solution is not finite)"
            )
        }
    };
    Error::new(
        "simulation",
        format!("{why}; these parameters make the model unstable"),
    )
}
