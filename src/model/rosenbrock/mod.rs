//! Rosenbrock (linearly implicit) methods; the default integrator of a run
//! is Rodas5P (Steinebach 2023): eight stages, order 5 with an embedded
//! order-4 estimate, L-stable and stiffly accurate, with a fourth-order
//! dense output, built to keep its order on Prothero–Robinson-type
//! problems, a stiff component driven in time, which the rail on its
//! Hertz spring under the roughness and the sleeper-periodic track is
//! (docs/MODEL.md §10; docs/integrator.md says how it was chosen against
//! Rodas4 and Rodas4P2). The coefficients are in `tableau.rs`, the stage
//! systems' LU and solves in `stage_matrix.rs`.
//!
//! Why an implicit method: the rail on its Hertz spring has an eigenvalue
//! near |λ| ≈ 1e4 s⁻¹, which holds an explicit method (Dormand–Prince, in
//! `integrator.rs`) at a step near 0.3 ms whatever the tolerance. A
//! Rosenbrock step costs one LU of the matrix I/(hγ) − J (for the model,
//! a second-order system, of its 5×5 velocity block: [`StageMatrix`]) and
//! one right-hand side and back-substitution per stage, no Newton
//! iteration.
//!
//! Why by hand: the crates that offer Rosenbrock methods (diffsol,
//! differential-equations) are built around heap vectors and their own
//! output grids; a run here must sample at fixed times through the dense
//! output, allocate nothing per step (the state and the matrices are
//! nalgebra's fixed-size types and plain arrays on the stack), count
//! every right-hand side, Jacobian and LU, be bit-identical natively and
//! in wasm (plain IEEE arithmetic: no `mul_add`, no platform functions,
//! in the LU too), and stop with a reason, never a hang, when a run
//! cannot go on.
//!
//! The Jacobian comes from the problem ([`Problem::jacobian`]), with
//! ∂f/∂t, at the start of every step: these are not W-methods, and with a
//! stale Jacobian their order and their error estimate degrade, and the
//! run takes many times the steps (docs/integrator.md). The
//! step-size control has RODAS's safety 0.9, the step at most six times
//! larger or five times smaller than the one before, and a PI controller
//! after an accepted step (see `SAFETY`). A step that crosses a
//! kink of f (contact lost or regained, [`Problem::switch`]) is an event:
//! the crossing is located on the step's dense output to
//! [`EVENT_RESOLUTION`] of the span and the step retried to end there
//! (`super::switching`): the error estimate does not see a kink inside a
//! step, and when contact returns μ jumps, so the time it returns decides
//! the samples after it.

use nalgebra::SMatrix;

use super::integrator::{start, Failure, Method, SolverStats, Start, Tolerances};
use super::switching::{dip, locate, EventRetry, Side};

mod stage_matrix;
mod tableau;

use super::select::{larger, smaller};
use super::twentieth_root::twentieth_root;
use stage_matrix::StageMatrix;
pub use tableau::{Tableau, RODAS5P};

/// What a Rosenbrock method needs of an ODE ẏ = f(t, y).
pub trait Problem<const N: usize> {
    /// dy = f(t, y).
    fn rhs(&mut self, t: f64, y: &[f64; N], dy: &mut [f64; N]);

    /// f(t, y) at the start of a step, where [`Problem::jacobian`] is
    /// taken next at the same (t, y) (a problem may keep what the two
    /// share). The default: [`Problem::rhs`].
    fn rhs_at_step_start(&mut self, t: f64, y: &[f64; N], dy: &mut [f64; N]) {
        self.rhs(t, y, dy);
    }

    /// True when the state is pairs (q_i, q̇_i): component 2i is a
    /// position whose derivative is exactly component 2i + 1 (f_{2i}(t, y)
    /// = y_{2i+1}, so row 2i of the Jacobian is that unit vector and only
    /// rows 2i + 1, the accelerations, are read from [`Problem::jacobian`]).
    /// The stage systems then reduce to N/2 unknowns ([`StageMatrix`]).
    const SECOND_ORDER: bool = false;

    /// Component n's absolute tolerance is atol × `ATOL_SCALE[n]` (for
    /// components of different units, e.g. positions and velocities).
    /// The default: atol for every component.
    const ATOL_SCALE: [f64; N] = [1.0; N];

    /// A switching function whose sign says which smooth piece of f holds
    /// at (t, y) (for the model: the approach h_o, > 0 in contact). A step
    /// that ends on the other sign is an event: the sign change is located
    /// on its dense output and the step retried to end there (the
    /// linearisation of one piece says nothing of the other, and the error
    /// estimate does not see a kink inside a step). The default: one piece.
    fn switch(&mut self, _t: f64, _y: &[f64; N]) -> f64 {
        1.0
    }

    /// Told the side of [`Problem::switch`] the run leaves t0 on (once it
    /// is known), then each event: its time and the sign after it.
    fn switched(&mut self, _t: f64, _positive: bool) {}

    /// dg/dt along the solution at (t, y), which tells a dip of g across
    /// zero and back inside a step (`super::switching::dip`). The
    /// default: 0 (no dips looked for).
    fn switch_rate(&mut self, _t: f64, _y: &[f64; N]) -> f64 {
        0.0
    }

    /// The error allowed in the switch's value g at a step's end, which
    /// the step's error norm then holds like a component's (for the
    /// model: the approach, which μ follows near loss of contact). The
    /// default: infinite, no such term.
    fn switch_scale(&self, _g: f64) -> f64 {
        f64::INFINITY
    }

    /// Fills `jac` with ∂f/∂y and `f_t` with ∂f/∂t at (t, y), where `f0`
    /// is f(t, y); returns how many right-hand sides (or their equivalent
    /// in work) it spent. The default is forward differences on every
    /// column and on t: N + 1 right-hand sides.
    fn jacobian(
        &mut self,
        t: f64,
        y: &[f64; N],
        f0: &[f64; N],
        jac: &mut SMatrix<f64, N, N>,
        f_t: &mut [f64; N],
    ) -> u64 {
        finite_difference_jacobian(|t, y, dy| self.rhs(t, y, dy), t, y, f0, jac, f_t)
    }
}

/// Forward differences of `f` around (t, y) with Hairer's increments
/// √(u·max(1e-5, |y_j|)) (u the unit roundoff), each taken as the
/// difference the rounding actually made; returns N + 1, the evaluations.
pub fn finite_difference_jacobian<const N: usize>(
    mut f: impl FnMut(f64, &[f64; N], &mut [f64; N]),
    t: f64,
    y: &[f64; N],
    f0: &[f64; N],
    jac: &mut SMatrix<f64, N, N>,
    f_t: &mut [f64; N],
) -> u64 {
    let mut shifted = *y;
    let mut df = [0.0; N];
    for j in 0..N {
        shifted[j] = y[j] + increment(y[j]);
        let delta = shifted[j] - y[j];
        f(t, &shifted, &mut df);
        for i in 0..N {
            jac[(i, j)] = (df[i] - f0[i]) / delta;
        }
        shifted[j] = y[j];
    }
    let later = t + increment(t);
    f(later, y, &mut df);
    let dt = later - t;
    for i in 0..N {
        f_t[i] = (df[i] - f0[i]) / dt;
    }
    N as u64 + 1
}

/// Hairer's finite-difference increment for a variable of value `v`.
pub fn increment(v: f64) -> f64 {
    (f64::EPSILON * larger(1e-5, v.abs())).sqrt()
}

/// Step-size controller: RODAS's safety factor and bounds, and after an
/// accepted step a PI controller (Gustafsson 1991; Hairer & Wanner II,
/// §IV.8): h_new = h·SAFETY·err^{−1/k}·err_acc^{1/(2k)} with err_acc the
/// previous accepted step's error (at least 1e-2) and k the order. The
/// error estimate is erratic in h (docs/integrator.md, "Rejected
/// steps"); the integral part damps the growth after a small error that
/// the next step does not repeat. Against RODAS's own control it halves
/// the rejected steps for a few more accepted ones (docs/integrator.md,
/// "Figures behind the code's choices").
const SAFETY: f64 = 0.9;
/// The step shrinks at most by this factor …
const FAC_SHRINK: f64 = 5.0;
/// … and grows at most by this one.
const FAC_GROW: f64 = 6.0;
const MAX_STEPS: u64 = 2_000_000;
/// An event is located to this fraction of the span (see [`Problem::switch`]).
pub const EVENT_RESOLUTION: f64 = 1e-12;
/// LU failures in a row (each halves the step) before the run is given up.
const MAX_SINGULAR: u32 = 60;

/// Integrates ẏ = f(t, y) from `t0` to the last of `samples` (sorted,
/// starting at or after `t0`) with Rodas5P, calling `observe(k, samples[k],
/// y)` once per sample in order, from the dense output. `observe` returns
/// false to stop with [`Failure::Rejected`].
pub fn integrate_rodas5p<const N: usize>(
    problem: &mut impl Problem<N>,
    t0: f64,
    y0: [f64; N],
    samples: &[f64],
    tol: Tolerances,
    observe: impl FnMut(usize, f64, &[f64; N]) -> bool,
) -> Result<SolverStats, Failure> {
    integrate_rosenbrock(&DEFAULT_TABLEAU, problem, t0, y0, samples, tol, observe)
}

/// The tableau of [`Method::Rodas5p`] (see docs/integrator.md for the measurements).
pub const DEFAULT_TABLEAU: Tableau = RODAS5P;

/// [`integrate_rodas5p`] with any of the tableaux here (to measure them).
pub fn integrate_rosenbrock<const N: usize, P: Problem<N>>(
    tableau: &Tableau,
    problem: &mut P,
    t0: f64,
    y0: [f64; N],
    samples: &[f64],
    tol: Tolerances,
    mut observe: impl FnMut(usize, f64, &[f64; N]) -> bool,
) -> Result<SolverStats, Failure> {
    let mut rhs = |t: f64, y: &[f64; N], dy: &mut [f64; N]| problem.rhs(t, y, dy);
    // The fourth root: Hairer's starting step for an order-4 method.
    let fourth_root = |x: f64| libm::sqrt(libm::sqrt(x));
    let Some(Start {
        mut stats,
        t_end,
        mut next,
        mut f0,
        mut h,
    }) = start(
        Method::Rodas5p,
        &mut rhs,
        t0,
        &y0,
        samples,
        tol,
        &mut observe,
        fourth_root,
    )?
    else {
        return Ok(SolverStats {
            method: Method::Rodas5p,
            ..SolverStats::default()
        });
    };
    let (mut t, mut y) = (t0, y0);
    let mut jac = SMatrix::<f64, N, N>::zeros();
    let mut f_t = [0.0; N];
    let mut stages = Stages::new();
    let mut matrix = StageMatrix::new(P::SECOND_ORDER);
    let mut fresh_jacobian = false;
    // The PI controller remembers the last accepted error's root.
    let mut root_acc = root_of(1e-2, tableau.order);
    let mut last_rejected = false;
    let mut singular = 0;
    let mut side = Side::of(problem.switch(t, &y));
    if let Some(positive) = side.positive() {
        problem.switched(t, positive);
    }
    let event_step = EVENT_RESOLUTION * (t_end - t0);
    let mut retry = EventRetry::new(t0);
    while next < samples.len() {
        if stats.steps + stats.rejected >= MAX_STEPS {
            return Err(Failure::TooManySteps { t });
        }
        h = smaller(h, t_end - t);
        if h.is_nan() || h <= 1e-14 * larger(t.abs(), 1.0) {
            return Err(Failure::StepTooSmall { t });
        }
        if !fresh_jacobian {
            stats.rhs_evals += problem.jacobian(t, &y, &f0, &mut jac, &mut f_t);
            stats.jacobians += 1;
            fresh_jacobian = true;
        }
        stats.lu += 1;
        if !matrix.factorise(&jac, h * tableau.gamma) {
            // I/(hγ) − J is regular for a small enough h unless J is not
            // finite: halve and retry a bounded number of times.
            singular += 1;
            if singular >= MAX_SINGULAR {
                return Err(Failure::Singular { t });
            }
            stats.rejected += 1;
            h *= 0.5;
            last_rejected = true;
            continue;
        }
        singular = 0;
        let err = stages.step(tableau, problem, &matrix, t, &y, &f0, &f_t, h, tol);
        stats.rhs_evals += tableau.stages as u64 - 1;
        let root = root_of(err, tableau.order);
        let mut fac = (root / SAFETY).clamp(1.0 / FAC_GROW, FAC_SHRINK);
        let t_trial = if h >= t_end - t { t_end } else { t + h };
        let g_end = if err <= 1.0 {
            problem.switch(t_trial, &stages.y_new)
        } else {
            0.0
        };
        let crossed = side.crossed_by(g_end);
        let mut dense = None;
        if err <= 1.0 && retry.may_retry() && t_trial - t > event_step && side.positive().is_some() {
            // An event inside the step (its end on the other side, or a dip
            // across and back that the ends' rates foretell): locate it on
            // the dense output and retry the step to end just past it
            // (again, a bounded number of times, `EventRetry`, if the
            // shorter step is past it already).
            let span = t_trial - t;
            let g0 = problem.switch(t, &y);
            let dipped = if crossed {
                None
            } else {
                let m0 = problem.switch_rate(t, &y) * span;
                dip(g0, m0, g_end, problem.switch_rate(t_trial, &stages.y_new) * span)
            };
            let theta = if crossed || dipped.is_some() {
                let d = stages.dense(tableau, &y);
                let mut g = |th: f64| problem.switch(t + th * span, &d.at(th));
                let theta = match dipped {
                    None => locate(&mut g, g0, g_end, event_step / span),
                    Some(deepest) => {
                        let g_deep = g(deepest);
                        if side.crossed_by(g_deep) {
                            let resolution = event_step / (span * deepest);
                            deepest * locate(|s| g(s * deepest), g0, g_deep, resolution)
                        } else {
                            1.0
                        }
                    }
                };
                dense = Some(d);
                theta
            } else {
                1.0
            };
            if theta < 1.0 {
                retry.retry(t_trial);
                stats.rejected += 1;
                h = theta * span;
                continue;
            }
        }
        if err <= 1.0 {
            stats.steps += 1;
            let at_event = retry.pending() || crossed;
            if at_event {
                // A kink: the error history says nothing of the next piece.
                root_acc = root_of(1e-2, tableau.order);
            } else if stats.steps > 1 {
                // The PI controller: h·(SAFETY/err^{1/k})·err_acc^{1/(2k)}
                // (β1 = 1/k, β2 = 1/(2k), k = the order).
                let pi = root / libm::sqrt(root_acc) / SAFETY;
                fac = pi.clamp(1.0 / FAC_GROW, FAC_SHRINK);
            }
            if !at_event {
                root_acc = root_of(larger(1e-2, err), tableau.order);
            }
            let t_new = t_trial;
            if samples[next] <= t_new {
                let dense = dense.unwrap_or_else(|| stages.dense(tableau, &y));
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
            if at_event {
                // The step ends at the event (on either side of g = 0 by
                // the located resolution): the run is on the other piece.
                side.flip();
                problem.switched(t, side.positive().unwrap_or(true));
            } else if side.learn(g_end) {
                problem.switched(t0, g_end > 0.0);
            }
            retry.done();
            problem.rhs_at_step_start(t, &y, &mut f0);
            stats.rhs_evals += 1;
            fresh_jacobian = false;
            let mut h_new = h / fac;
            if last_rejected {
                h_new = smaller(h_new, h);
            }
            if at_event {
                // At least the rest of the step that crossed the event (its
                // error was accepted); an event near a step's start would
                // leave a step too short to grow back from in a few.
                h_new = larger(h_new, retry.crossing_end() - t);
            }
            last_rejected = false;
            h = h_new;
        } else {
            stats.rejected += 1;
            // A non-finite error (the trial state overflowed) shrinks hard.
            h = if err.is_finite() { h / fac } else { h * 0.1 };
            last_rejected = true;
            retry.done();
        }
    }
    Ok(stats)
}

/// x^(1/order) (for the step-size control, twice a step); two square
/// roots for order 4, and for order 5 the square of the square of the
/// model's table-driven x^(1/20) (within a few ulp): pow was 2.6 % of a
/// run's instructions, these a tenth of that.
fn root_of(x: f64, order: u32) -> f64 {
    match order {
        4 => libm::sqrt(libm::sqrt(x)),
        5 => {
            let w = twentieth_root(x);
            let w2 = w * w;
            w2 * w2
        }
        _ => libm::pow(x, 1.0 / order as f64),
    }
}

/// The stage vectors of one step, reused from step to step.
struct Stages<const N: usize> {
    k: [[f64; N]; 8],
    y_new: [f64; N],
}

/// The dense output over one accepted step (see [`Tableau`]).
struct Dense<const N: usize> {
    y0: [f64; N],
    y1: [f64; N],
    r: [[f64; N]; 3],
}

impl<const N: usize> Dense<N> {
    fn at(&self, theta: f64) -> [f64; N] {
        let theta1 = 1.0 - theta;
        let r = &self.r;
        std::array::from_fn(|i| {
            theta1 * self.y0[i]
                + theta * (self.y1[i] + theta1 * (r[0][i] + theta * (r[1][i] + theta * r[2][i])))
        })
    }
}

impl<const N: usize> Stages<N> {
    fn new() -> Self {
        Stages {
            k: [[0.0; N]; 8],
            y_new: [0.0; N],
        }
    }

    /// One trial step of size h from (t, y) with f0 = f(t, y); returns the
    /// scaled error norm (≤ 1 accepts). stages − 1 right-hand sides.
    #[allow(clippy::too_many_arguments)]
    fn step<P: Problem<N>>(
        &mut self,
        tab: &Tableau,
        problem: &mut P,
        matrix: &StageMatrix<N>,
        t: f64,
        y: &[f64; N],
        f0: &[f64; N],
        f_t: &[f64; N],
        h: f64,
        tol: Tolerances,
    ) -> f64 {
        let inv_h = 1.0 / h;
        let mut stage = *y;
        let mut f = *f0;
        // Sums over the earlier stages j in the outer loop, over the
        // components in the inner one (the same order of additions per
        // component as the formula's, so the same bits, but loops of
        // fixed length that the compiler unrolls and vectorises).
        for i in 0..tab.stages {
            if i > 0 {
                if tab.extends_previous(i) {
                    // The same sums as the previous stage's, then 1·k_{i−1}:
                    // the same additions in the same order, so the same bits.
                    for (s, k) in stage.iter_mut().zip(&self.k[i - 1]) {
                        *s += k;
                    }
                } else {
                    stage = *y;
                    for j in 0..i {
                        let a = tab.a[i][j];
                        for (s, k) in stage.iter_mut().zip(&self.k[j]) {
                            *s += a * k;
                        }
                    }
                }
                problem.rhs(t + tab.c[i] * h, &stage, &mut f);
            }
            let mut rhs = f;
            if tab.d[i] != 0.0 {
                // (Rodas5P's last three stages are at c = 1 with d = 0.)
                let hd = h * tab.d[i];
                for (r, f_t) in rhs.iter_mut().zip(f_t) {
                    *r += hd * f_t;
                }
            }
            for j in 0..i {
                let c = tab.cc[i][j] * inv_h;
                for (r, k) in rhs.iter_mut().zip(&self.k[j]) {
                    *r += c * k;
                }
            }
            matrix.solve_mut(&mut rhs);
            self.k[i] = rhs;
        }
        // The solution: the last stage's point plus its k, which is the error.
        let last = &self.k[tab.stages - 1];
        let mut sum = 0.0;
        for n in 0..N {
            self.y_new[n] = stage[n] + last[n];
            let sc = tol.atol * P::ATOL_SCALE[n] + tol.rtol * larger(y[n].abs(), self.y_new[n].abs());
            let e = last[n] / sc;
            sum += e * e;
        }
        // The switch's own error, against the problem's scale for it.
        let t_new = t + h;
        let g = problem.switch(t_new, &self.y_new);
        let scale = problem.switch_scale(g);
        if scale.is_finite() {
            let before: [f64; N] = std::array::from_fn(|n| self.y_new[n] - last[n]);
            let e = (g - problem.switch(t_new, &before)) / scale;
            sum += e * e;
        }
        let err = (sum / N as f64).sqrt();
        if err.is_nan() {
            f64::INFINITY
        } else {
            err
        }
    }

    fn dense(&self, tab: &Tableau, y: &[f64; N]) -> Dense<N> {
        // r_m = Σ_j H[m][j]·k_j, summed in j's order as in `step`.
        let mut r = [[0.0; N]; 3];
        for (r_m, h_m) in r.iter_mut().zip(&tab.h) {
            for (h, k) in h_m.iter().zip(&self.k).take(tab.stages) {
                for (r, k) in r_m.iter_mut().zip(k) {
                    *r += h * k;
                }
            }
        }
        Dense {
            y0: *y,
            y1: self.y_new,
            r,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y' = λ(y − cos t) − sin t, y(0) = 1: the solution is cos t for any λ.
    struct Prothero {
        lambda: f64,
    }

    impl Problem<1> for Prothero {
        fn rhs(&mut self, t: f64, y: &[f64; 1], dy: &mut [f64; 1]) {
            dy[0] = self.lambda * (y[0] - t.cos()) - t.sin();
        }

        fn jacobian(
            &mut self,
            t: f64,
            _: &[f64; 1],
            _: &[f64; 1],
            jac: &mut SMatrix<f64, 1, 1>,
            f_t: &mut [f64; 1],
        ) -> u64 {
            jac[(0, 0)] = self.lambda;
            f_t[0] = self.lambda * t.sin() - t.cos();
            0
        }
    }

    fn tol(rtol: f64) -> Tolerances {
        Tolerances {
            rtol,
            atol: rtol * 1e-2,
        }
    }

    fn worst_error(lambda: f64, rtol: f64, samples: &[f64]) -> (f64, SolverStats) {
        let mut worst: f64 = 0.0;
        let stats = integrate_rodas5p(
            &mut Prothero { lambda },
            0.0,
            [1.0],
            samples,
            tol(rtol),
            |_, t, y| {
                worst = worst.max((y[0] - t.cos()).abs());
                true
            },
        )
        .unwrap();
        (worst, stats)
    }

    #[test]
    fn a_stiff_linear_problem_is_solved_to_the_tolerance_in_few_steps() {
        let samples: Vec<f64> = (0..=100).map(|k| k as f64 * 0.1).collect();
        let (err, stats) = worst_error(-1e6, 1e-8, &samples);
        // The samples come from the dense output, which loses an order or
        // two at λh ~ −1e5 (measured 6.7e-5; the step ends are at 1e-9).
        assert!(err < 1e-4, "max error {err:e}");
        // An explicit method would need ~ 10 / (3.3e-6) steps; L-stable steps are set by cos t.
        assert!(stats.steps < 2000, "{stats:?}");
        // The Jacobian once per accepted point (here analytic: no rhs), an
        // LU per attempt, 7 stages and the next point's f per step.
        assert_eq!(stats.jacobians, stats.steps);
        assert_eq!(stats.lu, stats.steps + stats.rejected);
        assert_eq!(stats.rhs_evals, 2 + 7 * stats.lu + stats.steps);
    }

    /// Fixed steps through the public loop: tolerances so loose that every
    /// step is accepted, the step capped by the sample spacing.
    fn fixed_step_error(lambda: f64, h: f64) -> f64 {
        let samples: Vec<f64> = (0..=(1.0 / h).round() as usize).map(|k| k as f64 * h).collect();
        let mut p = Prothero { lambda };
        let mut worst: f64 = 0.0;
        let mut y = [1.0];
        let mut jac = SMatrix::<f64, 1, 1>::zeros();
        let mut f_t = [0.0];
        let mut stages = Stages::new();
        let loose = tol(1e10);
        for w in samples.windows(2) {
            let t = w[0];
            let mut f0 = [0.0];
            p.rhs(t, &y, &mut f0);
            p.jacobian(t, &y, &f0, &mut jac, &mut f_t);
            let mut lu = StageMatrix::new(false);
            assert!(lu.factorise(&jac, h * RODAS5P.gamma));
            stages.step(&RODAS5P, &mut p, &lu, t, &y, &f0, &f_t, h, loose);
            y = stages.y_new;
            worst = worst.max((y[0] - (t + h).cos()).abs());
        }
        worst
    }

    #[test]
    fn fifth_order_convergence_and_third_where_the_problem_is_stiff() {
        // Halving h should cut the error by about 2^5 = 32 where λh is
        // small; on the stiff Prothero–Robinson problem (λh = −1000) the
        // order falls, but to 3 (measured 3.07), not to the 1 or 2 of
        // classical Rosenbrock methods.
        for (lambda, h, orders) in [(-10.0, 0.1, 4.4..5.8), (-1e4, 0.1, 2.8..4.5)] {
            let (e1, e2) = (fixed_step_error(lambda, h), fixed_step_error(lambda, h / 2.0));
            let order = (e1 / e2).log2();
            assert!(
                orders.contains(&order),
                "λ = {lambda}: order {order}: {e1:e} -> {e2:e}"
            );
        }
    }

    #[test]
    fn the_stiff_limit_is_exact_for_a_stiffly_accurate_method() {
        // L-stable and stiffly accurate: at λh = −1e8 the error stays tiny
        // (it is of the size of the smooth solution's derivatives / λ).
        let e = fixed_step_error(-1e8, 0.05);
        assert!(e < 1e-7, "error {e:e}");
    }

    #[test]
    fn the_dense_output_is_fourth_order_between_steps() {
        // Error of the dense output inside one step of size h, starting on
        // the exact solution: it should fall like h^5 (the local error of
        // a fourth-order interpolant) where λh is small.
        let mid_error = |h: f64, lambda: f64| {
            let mut p = Prothero { lambda };
            let (t, y) = (0.3, [0.3f64.cos()]);
            let mut f0 = [0.0];
            p.rhs(t, &y, &mut f0);
            let mut jac = SMatrix::<f64, 1, 1>::zeros();
            let mut f_t = [0.0];
            p.jacobian(t, &y, &f0, &mut jac, &mut f_t);
            let mut lu = StageMatrix::new(false);
            assert!(lu.factorise(&jac, h * RODAS5P.gamma));
            let mut stages = Stages::new();
            stages.step(&RODAS5P, &mut p, &lu, t, &y, &f0, &f_t, h, tol(1e10));
            let dense = stages.dense(&RODAS5P, &y);
            [0.25, 0.5, 0.75]
                .iter()
                .map(|&th| (dense.at(th)[0] - (t + th * h).cos()).abs())
                .fold(0.0, f64::max)
        };
        // Stiff (λh = −1000): one order less (measured 3.97).
        for (lambda, least) in [(-10.0, 4.4), (-1e4, 3.5)] {
            let (e1, e2) = (mid_error(0.2, lambda), mid_error(0.1, lambda));
            let order = (e1 / e2).log2();
            assert!(
                order > least,
                "λ = {lambda}: local order {order}: {e1:e} -> {e2:e}"
            );
        }
        // And the ends are the step's end points exactly.
        let mut p = Prothero { lambda: -10.0 };
        let y = [1.0];
        let mut f0 = [0.0];
        p.rhs(0.0, &y, &mut f0);
        let mut jac = SMatrix::<f64, 1, 1>::zeros();
        let mut f_t = [0.0];
        p.jacobian(0.0, &y, &f0, &mut jac, &mut f_t);
        let mut lu = StageMatrix::new(false);
        assert!(lu.factorise(&jac, 0.1 * RODAS5P.gamma));
        let mut stages = Stages::new();
        stages.step(&RODAS5P, &mut p, &lu, 0.0, &y, &f0, &f_t, 0.1, tol(1e10));
        let dense = stages.dense(&RODAS5P, &y);
        assert_eq!(dense.at(0.0)[0], 1.0);
        assert_eq!(dense.at(1.0)[0], stages.y_new[0]);
    }

    #[test]
    fn sample_times_inside_steps_come_from_the_dense_output() {
        let samples: Vec<f64> = (0..=1000).map(|k| k as f64 * 0.01).collect();
        let (err, stats) = worst_error(-1e4, 1e-7, &samples);
        assert!(stats.steps < 500, "steps {}", stats.steps);
        assert!(err < 5e-6, "max error {err:e}");
    }

    /// A problem whose right-hand side turns non-finite past t = 0.5.
    struct Poisoned;

    impl Problem<1> for Poisoned {
        fn rhs(&mut self, t: f64, y: &[f64; 1], dy: &mut [f64; 1]) {
            dy[0] = if t > 0.5 { f64::NAN } else { -y[0] };
        }
    }

    #[test]
    fn a_run_that_cannot_go_on_stops_at_the_time_it_fails() {
        let r = integrate_rodas5p(&mut Poisoned, 0.0, [1.0], &[0.0, 1.0], tol(1e-6), |_, _, _| true);
        match r {
            Err(Failure::StepTooSmall { t }) | Err(Failure::Singular { t }) => {
                assert!((t - 0.5).abs() < 1e-6, "stopped at {t}")
            }
            other => panic!("{other:?}"),
        }
        // y' = y² from y = 1 blows up at t = 1.
        struct Blowup;
        impl Problem<1> for Blowup {
            fn rhs(&mut self, _: f64, y: &[f64; 1], dy: &mut [f64; 1]) {
                dy[0] = y[0] * y[0];
            }
        }
        let r = integrate_rodas5p(&mut Blowup, 0.0, [1.0], &[0.0, 2.0], tol(1e-8), |_, _, _| true);
        assert!(
            matches!(r, Err(Failure::StepTooSmall { t }) | Err(Failure::Singular { t }) if (t - 1.0).abs() < 1e-2),
            "{r:?}"
        );
    }

    #[test]
    fn observer_can_stop_the_run() {
        let r = integrate_rodas5p(
            &mut Prothero { lambda: -1.0 },
            0.0,
            [1.0],
            &[0.0, 0.5, 1.0],
            tol(1e-8),
            |_, t, _| t < 0.7,
        );
        assert!(matches!(r, Err(Failure::Rejected { t }) if t == 1.0));
    }

    /// Two masses on a stiff nonlinear spring and a damper between them
    /// (overdamped: eigenvalues near −1.2e4 s⁻¹) and soft ones to the
    /// ground, a varying damper on the first: x = [q1, q̇1, q2, q̇2].
    /// The flag says whether the integrator may use the pairs.
    struct TwoMasses<const PAIRS: bool>;

    impl<const PAIRS: bool> Problem<4> for TwoMasses<PAIRS> {
        const SECOND_ORDER: bool = PAIRS;

        fn rhs(&mut self, t: f64, y: &[f64; 4], dy: &mut [f64; 4]) {
            let stretch = y[2] - y[0];
            let spring = 1e6 * stretch * (1.0 + 1e3 * stretch * stretch) + 1e4 * (y[3] - y[1]);
            dy[0] = y[1];
            dy[1] = spring - 10.0 * y[0] - (50.0 + 20.0 * t.sin()) * y[1];
            dy[2] = y[3];
            dy[3] = (-spring - 40.0 * y[2] - 3.0 * y[3]) / 4.0 + t.cos();
        }
    }

    /// A matrix with the second-order structure: rows 2i the unit vector
    /// of component 2i + 1, the rest spread over several decades.
    fn second_order_jacobian<const N: usize>() -> SMatrix<f64, N, N> {
        SMatrix::from_fn(|i, j| {
            if i % 2 == 0 {
                f64::from(u8::from(j == i + 1))
            } else {
                let u = libm::sin(1.3 * (i * N + j) as f64 + 0.7);
                u * 10f64.powi(((i + 3 * j) % 7) as i32)
            }
        })
    }

    #[test]
    #[allow(clippy::needless_range_loop)]
    fn rodas5p_s_last_two_stages_start_from_the_one_before_bit_for_bit() {
        let tab = &RODAS5P;
        let extending: Vec<usize> = (0..tab.stages).filter(|&i| tab.extends_previous(i)).collect();
        assert_eq!(extending, [6, 7]);
        // The full sum y + Σ_j a_ij·k_j equals stage i − 1's plus k_{i−1}
        // to the bit, for k's over many decades.
        let k: [[f64; 8]; 8] = std::array::from_fn(|j| {
            std::array::from_fn(|n| libm::sin((8 * j + n) as f64 + 0.3) * 10f64.powi(n as i32 - 4))
        });
        let y: [f64; 8] = std::array::from_fn(|n| libm::cos(n as f64) * 10f64.powi(3 - n as i32));
        let full = |i: usize| -> [f64; 8] {
            let mut s = y;
            for j in 0..i {
                for n in 0..8 {
                    s[n] += tab.a[i][j] * k[j][n];
                }
            }
            s
        };
        for &i in &extending {
            let mut extended = full(i - 1);
            for n in 0..8 {
                extended[n] += k[i - 1][n];
            }
            assert_eq!(extended.map(f64::to_bits), full(i).map(f64::to_bits), "stage {i}");
        }
    }

    #[test]
    fn the_second_order_form_solves_the_same_stage_systems() {
        let jac = second_order_jacobian::<10>();
        for h_gamma in [1e-6, 2e-4, 1e-2, 1.0] {
            let (mut full, mut reduced) = (StageMatrix::new(false), StageMatrix::new(true));
            assert!(full.factorise(&jac, h_gamma) && reduced.factorise(&jac, h_gamma));
            for k in 0..5 {
                let r: [f64; 10] = std::array::from_fn(|n| libm::cos((7 * k + n) as f64));
                let (mut a, mut b) = (r, r);
                full.solve_mut(&mut a);
                reduced.solve_mut(&mut b);
                // Both solve (I/(hγ) − J)·x = r: check b by its residual,
                // and against a, to rounding.
                let inv = 1.0 / h_gamma;
                for i in 0..10 {
                    let mut row = inv * b[i];
                    let mut size = (inv * b[i]).abs() + r[i].abs();
                    for j in 0..10 {
                        row -= jac[(i, j)] * b[j];
                        size += (jac[(i, j)] * b[j]).abs();
                    }
                    assert!((row - r[i]).abs() <= 1e-12 * size, "hγ = {h_gamma}, row {i}");
                    let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                    assert!((a[i] - b[i]).abs() <= 1e-9 * scale, "hγ = {h_gamma}: {a:?} {b:?}");
                }
            }
        }
        // A singular reduced matrix is reported as such: C = I/(hγ), K = 0.
        let mut jac = SMatrix::<f64, 2, 2>::zeros();
        jac[(0, 1)] = 1.0;
        jac[(1, 1)] = 4.0;
        assert!(!StageMatrix::new(true).factorise(&jac, 0.25));
        assert!(!StageMatrix::new(false).factorise(&jac, 0.25));
    }

    #[test]
    fn a_second_order_problem_gives_the_same_run_in_either_form() {
        let samples: Vec<f64> = (0..=200).map(|k| k as f64 * 0.01).collect();
        let run = |pairs: bool| {
            let mut out = Vec::new();
            let y0 = [1e-3, 0.0, 0.0, 0.1];
            let observe = |_: usize, _: f64, y: &[f64; 4]| {
                out.push(*y);
                true
            };
            let stats = if pairs {
                integrate_rodas5p(&mut TwoMasses::<true>, 0.0, y0, &samples, tol(1e-8), observe)
            } else {
                integrate_rodas5p(&mut TwoMasses::<false>, 0.0, y0, &samples, tol(1e-8), observe)
            }
            .unwrap();
            (out, stats)
        };
        let ((a, sa), (b, sb)) = (run(false), run(true));
        // The stiff coupling is stepped over: an L-stable method's steps
        // follow the slow motion.
        assert!(sa.steps < 300, "{sa:?}");
        // Same steps; the states differ by rounding only.
        assert!(sa.steps.abs_diff(sb.steps) <= sa.steps / 100, "{sa:?} {sb:?}");
        for (p, q) in a.iter().zip(&b) {
            for n in 0..4 {
                let scale = [1e-3, 1e-1, 1e-3, 1e-1][n];
                assert!((p[n] - q[n]).abs() <= 1e-9 * scale, "{p:?} {q:?}");
            }
        }
    }
}
