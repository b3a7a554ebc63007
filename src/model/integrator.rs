//! Adaptive Dormand–Prince 5(4) with dense output (docs/MODEL.md §10; what
//! the paper's ode45 is), `--method dopri5`, and the types every
//! integrator shares (tolerances, counts, failures, the method's name).
//! The default is Rodas5P (`rosenbrock/`): this method stays for the
//! paper's ode45 and as the reference the default is checked against.
//!
//! Written by hand rather than taken from a crate: the run must sample at
//! fixed times through the continuous extension without allocating, count
//! steps, rejections and right-hand-side evaluations exactly, keep going
//! on a stability-limited problem (the rail on its Hertz spring bounds the
//! step near 0.3 ms by design, which solvers with stiffness detection treat
//! as a failure), and fail with a clear reason when a solution blows up.
//! The coefficients and the step-size control (with Lund's PI
//! stabilisation) follow Hairer, Nørsett & Wanner's DOPRI5.

use serde::Serialize;

use super::select::{larger, smaller};
use super::switching::{locate, EventRetry, Side};

/// Relative and absolute error tolerances per step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    pub rtol: f64,
    pub atol: f64,
}

/// The integrators a run can use, by the name the CLI and JSON give them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Adaptive Dormand–Prince 5(4) (explicit; the paper's ode45).
    Dopri5,
    /// Rodas5P, linearly implicit and L-stable (the default).
    #[default]
    Rodas5p,
}

impl Method {
    pub const ALL: &'static [Method] = &[Method::Dopri5, Method::Rodas5p];

    pub fn id(self) -> &'static str {
        match self {
            Method::Dopri5 => "dopri5",
            Method::Rodas5p => "rodas5p",
        }
    }

    pub fn from_id(id: &str) -> Option<Method> {
        Method::ALL.iter().copied().find(|m| m.id() == id)
    }
}

/// What a run cost.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct SolverStats {
    pub method: Method,
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps.
    pub rejected: u64,
    /// Right-hand sides, those of the Jacobians included.
    pub rhs_evals: u64,
    /// Jacobians (0 for an explicit method).
    pub jacobians: u64,
    /// LU factorisations (0 for an explicit method).
    pub lu: u64,
}

/// Why integration stopped early.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Failure {
    /// The step size fell below what the arithmetic can resolve at `t`.
    StepTooSmall { t: f64 },
    /// More than the step budget; the solution is likely exploding.
    TooManySteps { t: f64 },
    /// The observer refused the solution (e.g. it left the physical range).
    Rejected { t: f64 },
    /// The implicit method's matrix stayed singular or non-finite at `t`
    /// however small the step.
    Singular { t: f64 },
}

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Step-size controller constants (Hairer's defaults for DOPRI5).
const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 10.0;
const BETA: f64 = 0.04;
const MAX_STEPS: u64 = 20_000_000;

/// Integrates ẏ = f(t, y) from `t0` to the last of `samples` (sorted,
/// starting at or after `t0`), calling `observe(k, samples[k], y)` once per
/// sample in order. `observe` returns false to stop with
/// [`Failure::Rejected`].
pub fn integrate_dopri5<const N: usize>(
    f: impl FnMut(f64, &[f64; N], &mut [f64; N]),
    t0: f64,
    y0: [f64; N],
    samples: &[f64],
    tol: Tolerances,
    observe: impl FnMut(usize, f64, &[f64; N]) -> bool,
) -> Result<SolverStats, Failure> {
    let events = Events {
        switch: |_: f64, _: &[f64; N]| 1.0,
        switched: |_: f64, _: bool| {},
    };
    integrate_dopri5_with_events(f, events, t0, y0, samples, tol, observe)
}

/// The events of a run (`super::switching`): `switch(t, y)` a function
/// whose sign says which smooth piece of f holds (for the model: the
/// approach h_o), `switched(t, positive)` told the side the run leaves t0
/// on (once known) and then each event's time and the sign after it.
pub struct Events<G, S> {
    pub switch: G,
    pub switched: S,
}

/// An event is located to this fraction of the span.
const EVENT_RESOLUTION: f64 = 1e-12;

/// [`integrate_dopri5`] stepping to the events of `events`: a step that
/// ends on the other sign of the switch is retried to end where its dense
/// output crosses it (as Rodas5P does, `rosenbrock`).
#[allow(clippy::too_many_arguments)]
pub fn integrate_dopri5_with_events<const N: usize, G, S>(
    mut f: impl FnMut(f64, &[f64; N], &mut [f64; N]),
    mut events: Events<G, S>,
    t0: f64,
    y0: [f64; N],
    samples: &[f64],
    tol: Tolerances,
    mut observe: impl FnMut(usize, f64, &[f64; N]) -> bool,
) -> Result<SolverStats, Failure>
where
    G: FnMut(f64, &[f64; N]) -> f64,
    S: FnMut(f64, bool),
{
    let Some(Start {
        mut stats,
        t_end,
        mut next,
        f0: mut k1,
        mut h,
    }) = start(Method::Dopri5, &mut f, t0, &y0, samples, tol, &mut observe, |x| {
        libm::pow(x, 0.2)
    })?
    else {
        return Ok(SolverStats {
            method: Method::Dopri5,
            ..SolverStats::default()
        });
    };
    let (mut t, mut y) = (t0, y0);
    let mut stages = Stages::new();
    // ln of the previous accepted error, for the PI term (logs, not powf:
    // the controller runs every step and powf costs two of each).
    let mut ln_err_old = (1e-4f64).ln();
    let mut last_rejected = false;
    let mut side = Side::of((events.switch)(t, &y));
    if let Some(positive) = side.positive() {
        (events.switched)(t, positive);
    }
    let event_step = EVENT_RESOLUTION * (t_end - t0);
    let mut retry = EventRetry::new(t0);
    while next < samples.len() {
        if stats.steps + stats.rejected >= MAX_STEPS {
            return Err(Failure::TooManySteps { t });
        }
        h = smaller(h, t_end - t);
        if h <= 1e-14 * larger(t.abs(), 1.0) {
            return Err(Failure::StepTooSmall { t });
        }
        let err = stages.step(&mut f, t, &y, &k1, h, tol);
        stats.rhs_evals += 6;
        // err^(1/5 − 0.75β) with the previous error's β-weight (PI control).
        let ln_err = libm::log(larger(err, 1e-300));
        let fac11 = libm::exp((0.2 - BETA * 0.75) * ln_err);
        let t_trial = if h >= t_end - t { t_end } else { t + h };
        let g_end = if err <= 1.0 {
            (events.switch)(t_trial, &stages.y_new)
        } else {
            0.0
        };
        let crossed = side.crossed_by(g_end);
        let mut dense = None;
        if crossed && retry.may_retry() && t_trial - t > event_step {
            // An event inside the step: retry it to end just past the
            // crossing on the dense output (see `rosenbrock`).
            let span = t_trial - t;
            let d = stages.dense(&y, &k1, h);
            let g0 = (events.switch)(t, &y);
            let theta = locate(
                |th| (events.switch)(t + th * span, &d.at(th)),
                g0,
                g_end,
                event_step / span,
            );
            if theta < 1.0 {
                retry.retry(t_trial);
                stats.rejected += 1;
                h = theta * span;
                continue;
            }
            dense = Some(d);
        }
        if err <= 1.0 {
            stats.steps += 1;
            let at_event = retry.pending() || crossed;
            let t_new = t_trial;
            // The continuous extension only for a step that holds a sample
            // (about one step in eight at the default tolerances).
            if samples[next] <= t_new {
                let dense = dense.unwrap_or_else(|| stages.dense(&y, &k1, h));
                while next < samples.len() && samples[next] <= t_new {
                    let theta = ((samples[next] - t) / h).clamp(0.0, 1.0);
                    if !observe(next, samples[next], &dense.at(theta)) {
                        return Err(Failure::Rejected { t: samples[next] });
                    }
                    next += 1;
                }
            }
            t = t_new;
            y = stages.y_new;
            k1 = stages.k7;
            let fac = (fac11 / libm::exp(BETA * ln_err_old) / SAFETY).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
            let mut h_new = h / fac;
            if last_rejected {
                h_new = smaller(h_new, h);
            }
            if at_event {
                // The step ends at the event: the run is on the other piece,
                // and the next step is at least the rest of the one that
                // crossed it; the error history is the old piece's.
                side.flip();
                (events.switched)(t, side.positive().unwrap_or(true));
                h_new = larger(h_new, retry.crossing_end() - t);
                ln_err_old = (1e-4f64).ln();
            } else {
                if side.learn(g_end) {
                    (events.switched)(t0, g_end > 0.0);
                }
                ln_err_old = larger(ln_err, (1e-4f64).ln());
            }
            retry.done();
            last_rejected = false;
            h = h_new;
        } else {
            stats.rejected += 1;
            // A non-finite error (the trial state overflowed) shrinks hard.
            let shrink = if err.is_finite() {
                smaller(fac11 / SAFETY, 1.0 / FAC_MIN)
            } else {
                10.0
            };
            h /= shrink;
            last_rejected = true;
            retry.done();
        }
    }
    Ok(stats)
}

/// Where an integrator stands before its first step (see [`start`]).
pub(crate) struct Start<const N: usize> {
    pub stats: SolverStats,
    /// The last sample time.
    pub t_end: f64,
    /// The first sample after t0.
    pub next: usize,
    /// f(t0, y0).
    pub f0: [f64; N],
    /// The first step to try.
    pub h: f64,
}

/// What every integrator does before its first step: observes the
/// samples at t0 (or before), evaluates f(t0, y0) and picks the first step
/// ([`initial_step`], `root` the method's x^(1/(order + 1)) or the like).
/// None when there are no samples at all.
#[allow(clippy::too_many_arguments)]
pub(crate) fn start<const N: usize>(
    method: Method,
    f: &mut impl FnMut(f64, &[f64; N], &mut [f64; N]),
    t0: f64,
    y0: &[f64; N],
    samples: &[f64],
    tol: Tolerances,
    observe: &mut impl FnMut(usize, f64, &[f64; N]) -> bool,
    root: impl Fn(f64) -> f64,
) -> Result<Option<Start<N>>, Failure> {
    let mut stats = SolverStats {
        method,
        ..SolverStats::default()
    };
    let Some(&t_end) = samples.last() else {
        return Ok(None);
    };
    let mut next = 0;
    while next < samples.len() && samples[next] <= t0 {
        if !observe(next, samples[next], y0) {
            return Err(Failure::Rejected { t: t0 });
        }
        next += 1;
    }
    let mut f0 = [0.0; N];
    f(t0, y0, &mut f0);
    stats.rhs_evals += 1;
    let h = initial_step(f, t0, y0, &f0, t_end, tol, &mut stats, root);
    Ok(Some(Start {
        stats,
        t_end,
        next,
        f0,
        h,
    }))
}

/// Hairer's starting-step heuristic: a step whose explicit Euler error is
/// at the tolerance, checked with one extra evaluation; `root` turns the
/// estimate 0.01/‖f′‖ into a step (its (order + 1)-th root). A stiff
/// problem starts small and the controller grows the step.
#[allow(clippy::too_many_arguments)]
fn initial_step<const N: usize>(
    f: &mut impl FnMut(f64, &[f64; N], &mut [f64; N]),
    t: f64,
    y: &[f64; N],
    f0: &[f64; N],
    t_end: f64,
    tol: Tolerances,
    stats: &mut SolverStats,
    root: impl Fn(f64) -> f64,
) -> f64 {
    let scale = |i: usize| tol.atol + tol.rtol * y[i].abs();
    let norm = |v: &[f64; N]| {
        let sum: f64 = (0..N).map(|i| (v[i] / scale(i)) * (v[i] / scale(i))).sum();
        (sum / N as f64).sqrt()
    };
    let (dnf, dny) = (norm(f0), norm(y));
    let span = t_end - t;
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        0.01 * dny / dnf
    };
    h = smaller(h, span);
    let y1: [f64; N] = std::array::from_fn(|i| y[i] + h * f0[i]);
    let mut f1 = [0.0; N];
    f(t + h, &y1, &mut f1);
    stats.rhs_evals += 1;
    let diff: [f64; N] = std::array::from_fn(|i| f1[i] - f0[i]);
    let der = larger(dnf, norm(&diff) / h);
    let h1 = if der <= 1e-15 {
        larger(1e-6, h * 1e-3)
    } else {
        root(0.01 / der)
    };
    smaller(smaller(100.0 * h, h1), span)
}

/// The stage buffers of one step, reused from step to step.
struct Stages<const N: usize> {
    k2: [f64; N],
    k3: [f64; N],
    k4: [f64; N],
    k5: [f64; N],
    k6: [f64; N],
    k7: [f64; N],
    y_new: [f64; N],
}

/// The continuous extension over one accepted step.
struct Dense<const N: usize> {
    r: [[f64; N]; 5],
}

impl<const N: usize> Dense<N> {
    fn at(&self, theta: f64) -> [f64; N] {
        let theta1 = 1.0 - theta;
        let r = &self.r;
        std::array::from_fn(|i| {
            r[0][i] + theta * (r[1][i] + theta1 * (r[2][i] + theta * (r[3][i] + theta1 * r[4][i])))
        })
    }
}

impl<const N: usize> Stages<N> {
    fn new() -> Self {
        Stages {
            k2: [0.0; N],
            k3: [0.0; N],
            k4: [0.0; N],
            k5: [0.0; N],
            k6: [0.0; N],
            k7: [0.0; N],
            y_new: [0.0; N],
        }
    }

    /// One trial step of size h; returns the scaled error norm (≤ 1 accepts).
    fn step(
        &mut self,
        f: &mut impl FnMut(f64, &[f64; N], &mut [f64; N]),
        t: f64,
        y: &[f64; N],
        k1: &[f64; N],
        h: f64,
        tol: Tolerances,
    ) -> f64 {
        let mut s = [0.0; N];
        for i in 0..N {
            s[i] = y[i] + h * A21 * k1[i];
        }
        f(t + C2 * h, &s, &mut self.k2);
        for i in 0..N {
            s[i] = y[i] + h * (A31 * k1[i] + A32 * self.k2[i]);
        }
        f(t + C3 * h, &s, &mut self.k3);
        for i in 0..N {
            s[i] = y[i] + h * (A41 * k1[i] + A42 * self.k2[i] + A43 * self.k3[i]);
        }
        f(t + C4 * h, &s, &mut self.k4);
        for i in 0..N {
            s[i] = y[i] + h * (A51 * k1[i] + A52 * self.k2[i] + A53 * self.k3[i] + A54 * self.k4[i]);
        }
        f(t + C5 * h, &s, &mut self.k5);
        for i in 0..N {
            s[i] = y[i]
                + h * (A61 * k1[i]
                    + A62 * self.k2[i]
                    + A63 * self.k3[i]
                    + A64 * self.k4[i]
                    + A65 * self.k5[i]);
        }
        f(t + h, &s, &mut self.k6);
        for i in 0..N {
            self.y_new[i] = y[i]
                + h * (A71 * k1[i]
                    + A73 * self.k3[i]
                    + A74 * self.k4[i]
                    + A75 * self.k5[i]
                    + A76 * self.k6[i]);
        }
        f(t + h, &self.y_new, &mut self.k7);
        let mut sum = 0.0;
        for i in 0..N {
            let e = h
                * (E1 * k1[i]
                    + E3 * self.k3[i]
                    + E4 * self.k4[i]
                    + E5 * self.k5[i]
                    + E6 * self.k6[i]
                    + E7 * self.k7[i]);
            let sc = tol.atol + tol.rtol * larger(y[i].abs(), self.y_new[i].abs());
            sum += (e / sc).powi(2);
        }
        let err = (sum / N as f64).sqrt();
        // NaN (an overflowed trial) must count as a failed step.
        if err.is_nan() {
            f64::INFINITY
        } else {
            err
        }
    }

    fn dense(&self, y: &[f64; N], k1: &[f64; N], h: f64) -> Dense<N> {
        let mut r = [[0.0; N]; 5];
        for i in 0..N {
            let diff = self.y_new[i] - y[i];
            let bspl = h * k1[i] - diff;
            r[0][i] = y[i];
            r[1][i] = diff;
            r[2][i] = bspl;
            r[3][i] = diff - h * self.k7[i] - bspl;
            r[4][i] = h
                * (D1 * k1[i]
                    + D3 * self.k3[i]
                    + D4 * self.k4[i]
                    + D5 * self.k5[i]
                    + D6 * self.k6[i]
                    + D7 * self.k7[i]);
        }
        Dense { r }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TIGHT: Tolerances = Tolerances {
        rtol: 1e-10,
        atol: 1e-12,
    };

    #[test]
    fn exponential_decay_is_exact_to_the_tolerance() {
        let samples: Vec<f64> = (0..=20).map(|k| k as f64 * 0.1).collect();
        let mut worst: f64 = 0.0;
        let stats = integrate_dopri5(
            |_, y: &[f64; 1], dy| dy[0] = -y[0],
            0.0,
            [1.0],
            &samples,
            TIGHT,
            |_, t, y| {
                worst = worst.max((y[0] - (-t).exp()).abs());
                true
            },
        )
        .unwrap();
        assert!(worst < 1e-9, "max error {worst:e}");
        assert_eq!(stats.rhs_evals, 2 + 6 * (stats.steps + stats.rejected));
    }

    #[test]
    fn dense_output_of_an_oscillator_between_steps() {
        // y'' = −ω²y with big steps: the samples fall inside steps.
        let w = 3.0;
        let samples: Vec<f64> = (0..=1000).map(|k| k as f64 * 0.01).collect();
        let mut worst: f64 = 0.0;
        let tol = Tolerances {
            rtol: 1e-8,
            atol: 1e-10,
        };
        let stats = integrate_dopri5(
            |_, y: &[f64; 2], dy| {
                dy[0] = y[1];
                dy[1] = -w * w * y[0];
            },
            0.0,
            [1.0, 0.0],
            &samples,
            tol,
            |_, t, y| {
                worst = worst.max((y[0] - (w * t).cos()).abs());
                true
            },
        )
        .unwrap();
        assert!(
            stats.steps < 1000,
            "steps should be larger than the sample spacing"
        );
        assert!(worst < 1e-6, "max error {worst:e}");
    }

    #[test]
    fn fifth_order_convergence() {
        // Halving the tolerance by 32 should cut the error by roughly the same order.
        let run = |rtol: f64| {
            let mut end = 0.0;
            integrate_dopri5(
                |t, y: &[f64; 1], dy| dy[0] = y[0] * t.cos(),
                0.0,
                [1.0],
                &[0.0, 5.0],
                Tolerances {
                    rtol,
                    atol: rtol * 1e-2,
                },
                |_, _, y| {
                    end = y[0];
                    true
                },
            )
            .unwrap();
            (end - 5f64.sin().exp()).abs()
        };
        let (coarse, fine) = (run(1e-5), run(1e-8));
        assert!(fine < coarse / 50.0, "coarse {coarse:e}, fine {fine:e}");
    }

    #[test]
    fn a_blow_up_fails_instead_of_returning_garbage() {
        // y' = y² from y = 1 explodes at t = 1.
        let r = integrate_dopri5(
            |_, y: &[f64; 1], dy| dy[0] = y[0] * y[0],
            0.0,
            [1.0],
            &[0.0, 2.0],
            TIGHT,
            |_, _, _| true,
        );
        assert!(
            matches!(r, Err(Failure::StepTooSmall { t }) if (t - 1.0).abs() < 1e-3),
            "{r:?}"
        );
    }

    #[test]
    fn observer_can_stop_the_run() {
        let samples = [0.0, 0.5, 1.0];
        let r = integrate_dopri5(
            |_, _: &[f64; 1], dy| dy[0] = 1.0,
            0.0,
            [0.0],
            &samples,
            TIGHT,
            |_, _, y| y[0] < 0.7,
        );
        assert!(matches!(r, Err(Failure::Rejected { t }) if t == 1.0));
    }
}
