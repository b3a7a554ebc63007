//! A study's plan: the validated inputs, the collocation design and its
//! pseudo-inverse, computed once; then any point can be run on request.

use super::config::StudyConfig;
use super::presets::preset;
use super::progress::{Progress, Silent};
use super::uncertain::UncertainInput;
use crate::error::{Error, Result};
use crate::model::{
    sample_times, simulate_recording, ContactFactors, Model, Output, Params, SolverOptions, Trajectory,
};
use crate::signal::amplitude_spectrum;
use crate::uq::basis::PceBasis;
use crate::uq::design::{collocation_points, default_points, Scheme};
use crate::uq::fit::Collocation;
use crate::uq::jacobi::Jacobi;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Largest basis a study may ask for: beyond it the design matrix and the
/// runs stop being an interactive study.
const MAX_BASIS: usize = 1000;
const MAX_POINTS: usize = 5000;

/// Everything needed to run and fit a study.
#[derive(Debug, Clone)]
pub struct StudyPlan {
    config: StudyConfig,
    base: Params,
    inputs: Vec<UncertainInput>,
    options: SolverOptions,
    output: Output,
    collocation: Collocation,
    /// The outputs every run keeps (all by default: the page switches
    /// between them without a run; the CLI keeps only what it reports).
    recorded: Vec<Output>,
}

impl StudyPlan {
    /// Validates the whole config (naming the field at fault) and builds the design.
    pub fn new(config: StudyConfig) -> Result<StudyPlan> {
        let base = base_params(&config)?;
        let options = solver_options(&config)?;
        let output = output_id(&config.output, "output")?;
        let inputs = uncertain_inputs(&config, &base)?;
        if inputs.is_empty() {
            return Err(Error::new(
                "uncertain",
                "no uncertain parameter: give a preset or at least one id",
            ));
        }
        let collocation = design(&config, &inputs)?;
        check_reporting(&config, &base)?;
        Ok(StudyPlan {
            config,
            base,
            inputs,
            options,
            output,
            collocation,
            recorded: Output::ALL.to_vec(),
        })
    }

    /// The same plan with runs that keep only `outputs` (and the plan's own
    /// output): **Decision (recorded outputs)**, docs/MODEL.md §15, a study
    /// holds only what it reports.
    pub fn recording(mut self, outputs: &[Output]) -> StudyPlan {
        let mut kept = vec![self.output];
        kept.extend(outputs.iter().filter(|o| **o != self.output));
        kept.sort();
        kept.dedup();
        self.recorded = kept;
        self
    }

    /// The outputs every run keeps.
    pub fn recorded(&self) -> &[Output] {
        &self.recorded
    }

    /// The parameters at every ζ = 0.
    pub fn base(&self) -> &Params {
        &self.base
    }

    /// Runs `model` keeping the plan's recorded outputs.
    pub fn simulate(&self, model: &Model, options: &SolverOptions) -> Result<Trajectory> {
        simulate_recording(model, options, &self.recorded)
    }

    pub fn config(&self) -> &StudyConfig {
        &self.config
    }
    pub fn output(&self) -> Output {
        self.output
    }
    pub fn inputs(&self) -> &[UncertainInput] {
        &self.inputs
    }
    pub fn parameter_ids(&self) -> Vec<String> {
        self.inputs.iter().map(|i| i.id.clone()).collect()
    }
    pub fn collocation(&self) -> &Collocation {
        &self.collocation
    }
    pub fn basis(&self) -> &PceBasis {
        self.collocation.basis()
    }
    pub fn basis_size(&self) -> usize {
        self.basis().size()
    }
    pub fn n_points(&self) -> usize {
        self.collocation.n_points()
    }
    pub fn cond(&self) -> f64 {
        self.collocation.cond()
    }
    pub fn points(&self) -> &[Vec<f64>] {
        self.collocation.points()
    }
    pub fn solver_options(&self) -> SolverOptions {
        self.options
    }

    /// The model at ζ (one value per uncertain input).
    pub fn model_at(&self, zeta: &[f64]) -> Result<Model> {
        let mut params = self.base.clone();
        let mut factors = ContactFactors::default();
        for (input, &z) in self.inputs.iter().zip(zeta) {
            input.apply(z, &mut params, &mut factors)?;
        }
        Model::new(params, factors)
    }

    /// Runs collocation point `i`.
    pub fn run_point(&self, i: usize) -> Result<Trajectory> {
        let zeta = self.points().get(i).ok_or_else(|| {
            Error::new(
                "point",
                format!("{i} is beyond the {} collocation points", self.n_points()),
            )
        })?;
        self.simulate(&self.model_at(zeta)?, &self.options)
            .map_err(|e| at_point(e, i, zeta))
    }

    /// The outputs the nominal run keeps: the recorded ones and F_n, since
    /// the charts mark where it is off or nearly off the rail
    /// (`Trajectory::off_rail`, docs/MODEL.md §10).
    pub fn deterministic_recorded(&self) -> Vec<Output> {
        let mut kept = self.recorded.clone();
        if !kept.contains(&Output::FN) {
            kept.push(Output::FN);
            kept.sort();
        }
        kept
    }

    /// The nominal run (every ζ = 0), drawn against the distribution.
    pub fn run_deterministic(&self) -> Result<Trajectory> {
        simulate_recording(
            &Model::new(self.base.clone(), ContactFactors::default())?,
            &self.options,
            &self.deterministic_recorded(),
        )
    }
}

/// Runs every collocation point, in parallel natively.
pub fn run_all(plan: &StudyPlan) -> Result<Vec<Trajectory>> {
    run_all_with(plan, &Silent)
}

/// [`run_all`], telling `progress` of every finished run and stopping with
/// an error on field `cancelled` once it asks to (checked before each run,
/// so the runs in flight finish and no new one starts).
pub fn run_all_with(plan: &StudyPlan, progress: &dyn Progress) -> Result<Vec<Trajectory>> {
    run_each(plan.n_points(), progress, |i| plan.run_point(i))
}

/// Runs `run(0..n)` (in parallel natively), in index order in the result,
/// counting finished runs for `progress` and honouring its `cancelled`.
pub(crate) fn run_each<T: Send>(
    n: usize,
    progress: &dyn Progress,
    run: impl Fn(usize) -> Result<T> + Sync,
) -> Result<Vec<T>> {
    let done = AtomicUsize::new(0);
    let one = |i: usize| {
        if progress.cancelled() {
            return Err(cancelled(done.load(Ordering::Relaxed), n));
        }
        let value = run(i)?;
        progress.runs(done.fetch_add(1, Ordering::Relaxed) + 1, n);
        Ok(value)
    };
    progress.runs(0, n);
    #[cfg(all(feature = "parallel", not(target_arch = "wasm32")))]
    {
        use rayon::prelude::*;
        (0..n).into_par_iter().map(one).collect()
    }
    #[cfg(not(all(feature = "parallel", not(target_arch = "wasm32"))))]
    {
        (0..n).map(one).collect()
    }
}

/// The error a study stops with when its [`Progress`] asks it to.
pub fn cancelled(done: usize, total: usize) -> Error {
    Error::new(
        "cancelled",
        format!("stopped on request after {done} of {total} runs"),
    )
}

/// Refuses PDF and FFT settings before any simulation is spent on them.
/// The FFT window is checked by transforming a zero signal on the run's
/// own sample times: the same code decides as will later, on real data.
fn check_reporting(config: &StudyConfig, base: &Params) -> Result<()> {
    config.pdf_options().validate()?;
    let fft = &config.fft;
    output_id(&fft.series, "series")?;
    let t = sample_times(base.t_end, base.sample_rate);
    let (t0, t1) = fft.window(t.last().copied().unwrap_or(0.0));
    amplitude_spectrum(&t, &vec![0.0; t.len()], t0, t1, fft.taper()?)?;
    Ok(())
}

fn at_point(e: Error, i: usize, zeta: &[f64]) -> Error {
    Error::new(
        e.field,
        format!("{} (collocation point {i}, ζ = {zeta:.3?})", e.message),
    )
}

fn base_params(config: &StudyConfig) -> Result<Params> {
    let mut params = Params::default();
    for (id, &v) in &config.set {
        params.set(id, v)?;
    }
    Ok(params)
}

fn solver_options(config: &StudyConfig) -> Result<SolverOptions> {
    let d = SolverOptions::default();
    let o = SolverOptions {
        rtol: config.rtol.unwrap_or(d.rtol),
        atol: config.atol.unwrap_or(d.atol),
        ..d
    };
    o.validate()?;
    Ok(o)
}

pub(super) fn output_id(id: &str, field: &str) -> Result<Output> {
    Output::from_id(id).ok_or_else(|| {
        Error::new(
            field,
            format!("'{id}' is not an output id (e.g. mu_total, F_n, z_r)"),
        )
    })
}

fn uncertain_inputs(config: &StudyConfig, base: &Params) -> Result<Vec<UncertainInput>> {
    let mut specs = config.uncertain.clone();
    if let Some(name) = &config.preset {
        let ids = preset(name).ok_or_else(|| {
            Error::new("preset", format!("'{name}' is not one of the paper's cases (e.g. marr, a+b, marr+track_stiffness+sleeper_distance)"))
        })?;
        if !specs.is_empty() && specs.iter().map(|s| s.id.as_str()).ne(ids.iter().copied()) {
            return Err(Error::new(
                "preset",
                "give either a preset or uncertain ids, not both",
            ));
        }
        if specs.is_empty() {
            specs = ids
                .iter()
                .map(|id| super::config::UncertainSpec::id(id))
                .collect();
        }
    }
    let mut inputs: Vec<UncertainInput> = Vec::with_capacity(specs.len());
    for s in &specs {
        if inputs.iter().any(|i| i.id == s.id) {
            return Err(Error::new("uncertain", format!("'{}' is listed twice", s.id)));
        }
        let input = UncertainInput::new(
            &s.id,
            s.delta.unwrap_or(config.delta),
            s.alpha.unwrap_or(config.alpha),
            s.beta.unwrap_or(config.beta),
            base,
        )?;
        inputs.push(input);
    }
    Ok(inputs)
}

fn design(config: &StudyConfig, inputs: &[UncertainInput]) -> Result<Collocation> {
    let scheme: Scheme = config.scheme.parse().map_err(|_| {
        Error::new(
            "scheme",
            format!(
                "'{}' is not one of hammersley, halton, random, gauss",
                config.scheme
            ),
        )
    })?;
    let dims = inputs
        .iter()
        .map(|i| Jacobi::new(i.alpha, i.beta))
        .collect::<Result<Vec<_>>>()?;
    if config.order > 20 {
        return Err(Error::new(
            "order",
            format!("{} is outside the allowed range [0, 20]", config.order),
        ));
    }
    let basis = PceBasis::new(dims.clone(), config.order)?;
    if basis.size() > MAX_BASIS {
        return Err(Error::new(
            "order",
            format!(
                "order {} with {} parameters needs {} basis terms; at most {MAX_BASIS}",
                config.order,
                inputs.len(),
                basis.size()
            ),
        ));
    }
    let q = config
        .points
        .unwrap_or_else(|| default_points(inputs.len(), basis.size()));
    if q > MAX_POINTS {
        return Err(Error::new(
            "points",
            format!("{q} is outside the allowed range [S, {MAX_POINTS}]"),
        ));
    }
    let points = collocation_points(scheme, &dims, q, config.order, config.seed)?;
    if points.len() > MAX_POINTS {
        return Err(Error::new(
            "points",
            format!(
                "the {scheme:?} design has {} points; at most {MAX_POINTS}",
                points.len()
            ),
        ));
    }
    Collocation::new(basis, points)
}
