//! The adaptive study (docs/adaptive.md): the paper's design and surrogate
//! first, then fresh direct runs that validate the surrogate's distribution
//! at every time and, where it fails, either a richer sparse surrogate or
//! the direct runs' own distribution, until every time's stated KS error is
//! within `target_error` or `max_runs` simulations are spent.
//!
//! The loop itself is model-free (`uq::refine`); this file runs the model
//! (natively on all cores, as `run_all` does), reports progress, and turns
//! the result into the report, every time's statistics from the same source
//! as its PDF.

use super::analysis::{CollocationReport, PceReport, PdfReport, Quantiles};
use super::config::StudyConfig;
use super::plan::StudyPlan;
use super::presets::preset;
use super::progress::Progress;
use super::sobol_design::{run_design_point, SobolDesign};
use super::sobol_report::SobolParts;
use crate::error::{Error, Result};
use crate::model::{Output, SolverOptions, Trajectory};
use crate::uq::multi_index::basis_size;
use crate::uq::pdf::{empirical_pdf, surrogate_pdf, PdfOptions, PdfOverTime};
use crate::uq::refine::{fresh_sequence, refine, BatchInfo, RefineOptions, Refined, Source};
use crate::uq::sobol_sampling::{first_order_given_data, MIN_RUNS};
use crate::uq::statistics::loo_error;
use nalgebra::DMatrix;
use serde::Serialize;
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Largest accepted budget.
pub const MAX_BUDGET: usize = 100_000;
/// From this many uncertain inputs on, the first design is the paper's rule
/// for order 2 (2·C(n + 2, 2) runs) and the order-p surrogate is fitted
/// sparsely on it: fewer runs than basis terms (495 at n = 8, p = 4).
pub const SPARSE_FROM_DIMS: usize = 4;

/// `wheelrail pce --adaptive` output: the fields of `pce` (in the same
/// places of the JSON), then the adaptive ones.
#[derive(Debug, Clone, Serialize)]
pub struct AdaptiveReport {
    /// Sobol indices per time from the estimator `sobol_source` names
    /// (`study::sobol_report`): a validated surrogate's, a pick-freeze
    /// design's, or first-order only from the direct runs (total null);
    /// exactly 1 with one uncertain input. `loo_error` is the paper's
    /// surrogate's on the design (for the chart).
    #[serde(flatten)]
    pub pce: PceReport<Option<f64>>,
    /// Every simulation: nominal, design and fresh runs.
    pub runs: usize,
    /// The stated KS error of each time's PDF (≈ 95 % confidence).
    pub pdf_error: Vec<f64>,
    /// `surrogate` or `sampling`, per time.
    pub pdf_method: Vec<&'static str>,
    pub target_error: f64,
    pub max_runs: usize,
    /// Fresh runs per round of validation and refinement.
    pub rounds: Vec<usize>,
    /// The integrator's absolute tolerance of each round's runs: the
    /// design's ([`ADAPTIVE_ATOL`] unless set), [`SAMPLING_ATOL`] once the
    /// loop's runs are settled ([`fresh_atol`]).
    pub rounds_atol: Vec<f64>,
    /// The 95 % interval [lo, hi] of `sobol_first` where it is estimated
    /// from direct runs (`uq::sobol_sampling`); null where it comes from the
    /// surrogate, which states none.
    pub sobol_first_interval: BTreeMap<String, Vec<Option<[f64; 2]>>>,
    /// The 95 % intervals [lo, hi] of `sobol_first` and `sobol_total` at
    /// every time they have one (null where the index is null, or from a
    /// surrogate not yet validated).
    pub sobol_first_ci: BTreeMap<String, Vec<Option<[f64; 2]>>>,
    pub sobol_total_ci: BTreeMap<String, Vec<Option<[f64; 2]>>>,
    /// Per time, where the Sobol indices come from: `surrogate` (the PDF's),
    /// `surrogate_q2` (a surrogate with validation Q² ≥ 0.9), `pick_freeze`,
    /// `given_data` (first order only), `one_input`, `none`.
    pub sobol_source: Vec<&'static str>,
    /// Per time, the validation Q² of the surrogate the indices come from
    /// (null where they come from no surrogate).
    pub sobol_q2: Vec<Option<f64>>,
    /// Per time, why an index is null there (null where none is).
    pub sobol_note: Vec<Option<&'static str>>,
    /// The runs of the pick-freeze design (`--sobol-total`), counted in `runs`.
    pub sobol_runs: usize,
    /// Pick-freeze estimates clipped to [0, 1], to S1 ≤ ST or to ΣS1 ≤ 1.
    pub sobol_clipped: usize,
    /// What is shown, in words (the CLI prints them as warnings).
    pub notes: Vec<String>,
}

/// The shared fields read as the report's own (`report.t`, `report.mean`),
/// as they were before they were shared.
impl std::ops::Deref for AdaptiveReport {
    type Target = PceReport<Option<f64>>;

    fn deref(&self) -> &Self::Target {
        &self.pce
    }
}

/// Refuses a bad adaptive setting (naming the field) before any run.
pub fn check_adaptive(config: &StudyConfig) -> Result<()> {
    let t = config.target_error;
    if !(t > 0.0 && t < 1.0) {
        return Err(Error::new(
            "target_error",
            format!("{t} is outside the allowed range (0, 1)"),
        ));
    }
    if config.max_runs > MAX_BUDGET {
        return Err(Error::new(
            "max_runs",
            format!("{} is above the maximum {MAX_BUDGET}", config.max_runs),
        ));
    }
    if let Some(q) = config.points {
        let s = basis_size(uncertain_count(config), config.order);
        if q < s {
            return Err(Error::new(
                "points",
                format!(
                    "{q} is below the {s} basis terms; the adaptive study's first surrogate needs Q >= S"
                ),
            ));
        }
    }
    Ok(())
}

/// The integrator's absolute tolerance of an adaptive study's runs when the
/// user sets none (see [`adaptive_plan`]).
pub const ADAPTIVE_ATOL: f64 = 5e-8;

/// The integrator's absolute tolerance of a fresh batch once the loop's
/// runs are settled (`uq::refine::Refiner::settled`: some time is left to
/// sampling, so the loop runs on to the direct runs' count whatever the
/// validations say): the integrator's default. The stated error of a time
/// shown from direct runs is DKW on their count, the same whatever the
/// tolerance; what the looser runs change is the model's own integration
/// error in the picture, which no stated error includes, and the
/// validation of the few times still checked by a surrogate
/// (docs/adaptive.md, "The integrator's tolerance": both measured).
pub const SAMPLING_ATOL: f64 = crate::model::SolverOptions::DEFAULT.atol;

/// The atol of a fresh batch of `config`'s adaptive study, given whether
/// the loop's runs were settled before it (`uq::refine::Refiner::settled`):
/// [`SAMPLING_ATOL`] if so, unless the user set a tolerance (kept for every
/// run); else `None`, the plan's ([`adaptive_plan`]).
pub fn fresh_atol(config: &StudyConfig, settled: bool) -> Option<f64> {
    let user_set = config.atol.is_some() || config.rtol.is_some();
    (settled && !user_set).then_some(SAMPLING_ATOL)
}

/// The plan of the first design: the config's, except that from
/// [`SPARSE_FROM_DIMS`] inputs on (points not given) it is the paper's
/// design for order min(p, 2).
pub fn adaptive_plan(config: &StudyConfig) -> Result<StudyPlan> {
    check_adaptive(config)?;
    let mut design = config.clone();
    // The validation compares the surrogate with fresh runs, so the
    // integrator's own error enters its residuals and, through ε, every
    // stated error. A tighter atol costs each run more but certifies marr in
    // one round instead of two (docs/adaptive.md, "The integrator's
    // tolerance"): fewer runs, less work, a truer picture. A tolerance the
    // user sets is kept.
    if design.atol.is_none() && design.rtol.is_none() {
        design.atol = Some(ADAPTIVE_ATOL);
    }
    if uncertain_count(config) >= SPARSE_FROM_DIMS && config.points.is_none() {
        design.order = config.order.min(2);
    }
    let plan = StudyPlan::new(design)?;
    if config.max_runs < plan.n_points() + 1 {
        return Err(Error::new(
            "max_runs",
            format!(
                "{} is below the design's {} runs plus the nominal one",
                config.max_runs,
                plan.n_points()
            ),
        ));
    }
    Ok(plan)
}

/// The whole adaptive study of `config` (whose `adaptive` flag is not read),
/// with the pick-freeze design of `sobol_total` if it is set. Its runs keep
/// only the studied output.
pub fn adaptive_study(config: &StudyConfig, progress: &dyn Progress) -> Result<AdaptiveReport> {
    adaptive_study_with(config, progress, config.sobol_total)
}

/// [`adaptive_study`], and with `sobol_total` a pick-freeze design within
/// the budget left for the times where no surrogate gives the indices
/// (docs/adaptive.md, "Total Sobol indices"; `study::sobol_design`).
pub fn adaptive_study_with(
    config: &StudyConfig,
    progress: &dyn Progress,
    sobol_total: bool,
) -> Result<AdaptiveReport> {
    let config = &StudyConfig {
        sobol_total,
        ..config.clone()
    };
    let plan = adaptive_plan(config)?.recording(&[]);
    let output = plan.output();
    let q0 = plan.n_points();
    let done = AtomicUsize::new(0);
    let det = plan.run_deterministic()?;
    progress.runs(done.fetch_add(1, Ordering::Relaxed) + 1, q0 + 1);
    let design_runs = run_parallel(q0, progress, &done, q0 + 1, |i| plan.run_point(i))?;
    let design_y = rows_of(&design_runs, output);
    drop(design_runs);
    let opts = refine_options(config, &plan);
    let dims = plan.basis().dims().to_vec();
    let mut run_batch = |pts: &[Vec<f64>], info: BatchInfo| -> Result<DMatrix<f64>> {
        let total = q0 + 1 + info.planned;
        let solver = batch_solver(&plan, fresh_atol(config, info.settled))?;
        let trajs = run_parallel(pts.len(), progress, &done, total, |i| {
            plan.simulate(&plan.model_at(&pts[i])?, &solver)
        })?;
        Ok(rows_of(&trajs, output))
    };
    let refined = refine(&dims, plan.points(), &design_y, &opts, &mut run_batch)?;
    let design = sobol_design(&plan, config, &refined);
    let rows = design.rows();
    let y = match design.runs() {
        0 => None,
        n => {
            let total = 1 + q0 + refined.fresh_runs() + n;
            let trajs = run_parallel(n, progress, &done, total, |j| run_design_point(&plan, rows, j))?;
            Some(rows_of(&trajs, output))
        }
    };
    adaptive_report_with(&plan, config, &det, &design_y, &refined, output, y.as_ref())
}

/// The pick-freeze design `config` asks for after the loop's `refined`
/// result (`SobolDesign::Off` unless `sobol_total`).
pub fn sobol_design(plan: &StudyPlan, config: &StudyConfig, refined: &Refined) -> SobolDesign {
    if !config.sobol_total {
        return SobolDesign::Off;
    }
    let sobol = SobolParts::from_surrogates(refined, plan.n_points(), plan.basis().n_dims());
    SobolDesign::new(config, plan.n_points(), refined, &sobol)
}

/// What the loop needs of `config`, whose first design is `plan`'s
/// ([`adaptive_plan`]): the budget left after the nominal run and the design.
pub fn refine_options(config: &StudyConfig, plan: &StudyPlan) -> RefineOptions {
    RefineOptions {
        target: config.target_error,
        budget: config.max_runs.saturating_sub(plan.n_points() + 1),
        samples: config.samples,
        seed: config.seed,
        order: config.order,
        grid: true,
    }
}

/// Runs fresh point `k` of the loop (with one input the quantile grid
/// first, then the Halton sequence continued past the design,
/// `uq::refine::fresh_sequence`): any worker computes the same point from
/// the config, so a batch can be shared out by index.
pub fn run_fresh(plan: &StudyPlan, k: usize) -> Result<Trajectory> {
    run_fresh_at(plan, k, None)
}

/// [`run_fresh`] at the integrator's absolute tolerance `atol` (`None`:
/// the plan's), the one [`fresh_atol`] gives the batch of point `k`.
pub fn run_fresh_at(plan: &StudyPlan, k: usize, atol: Option<f64>) -> Result<Trajectory> {
    let dims = plan.basis().dims();
    let opts = refine_options(plan.config(), plan);
    let point = fresh_sequence(dims, plan.points(), &opts)
        .take(k, 1)
        .pop()
        .unwrap_or_default();
    plan.simulate(&plan.model_at(&point)?, &batch_solver(plan, atol)?)
}

/// The plan's integrator settings with `atol` (if given) in place of its own.
fn batch_solver(plan: &StudyPlan, atol: Option<f64>) -> Result<SolverOptions> {
    let mut solver = plan.solver_options();
    if let Some(atol) = atol {
        solver.atol = atol;
        solver.validate()?;
    }
    Ok(solver)
}

/// The report of a loop driven elsewhere (the page's): `det` the nominal
/// run, `design_y` the design's runs of `output` (rows in the plan's order).
pub fn adaptive_report(
    plan: &StudyPlan,
    config: &StudyConfig,
    det: &Trajectory,
    design_y: &DMatrix<f64>,
    refined: &Refined,
    output: Output,
) -> Result<AdaptiveReport> {
    adaptive_report_with(plan, config, det, design_y, refined, output, None)
}

/// [`adaptive_report`] with the runs of the pick-freeze design
/// [`sobol_design`] names (`pick`: `design.runs()` × T, in
/// `sobol_design::design_point` order), if they were made.
pub fn adaptive_report_with(
    plan: &StudyPlan,
    config: &StudyConfig,
    det: &Trajectory,
    design_y: &DMatrix<f64>,
    refined: &Refined,
    output: Output,
    pick: Option<&DMatrix<f64>>,
) -> Result<AdaptiveReport> {
    let mut sobol = SobolParts::from_surrogates(refined, plan.n_points(), plan.basis().n_dims());
    let design = SobolDesign::new(config, plan.n_points(), refined, &sobol);
    let mut sobol_runs = 0;
    if let Some(y) = pick.filter(|_| design.runs() > 0) {
        design.place(refined, y, config.seed, &mut sobol)?;
        sobol_runs = design.runs();
    }
    let mut report = assemble(plan, config, det, design_y, refined, output, sobol)?;
    report.runs += sobol_runs;
    report.sobol_runs = sobol_runs;
    report.notes = notes(
        &report,
        refined.direct_runs(),
        refined.grid_y.nrows(),
        plan.solver_options().atol,
    );
    report.notes.extend(design.short_note());
    if design.runs() > 0 && sobol_runs == 0 {
        report.notes.push(format!(
            "the pick-freeze design of {} runs for the total Sobol indices was stopped before its runs were in",
            design.runs()
        ));
    }
    Ok(report)
}

/// Runs `count` simulations (natively in parallel), counting each in `done`.
fn run_parallel(
    count: usize,
    progress: &dyn Progress,
    done: &AtomicUsize,
    total: usize,
    run: impl Fn(usize) -> Result<Trajectory> + Sync,
) -> Result<Vec<Trajectory>> {
    let one = |i: usize| {
        if progress.cancelled() {
            return Err(Error::new("cancelled", "the study was cancelled"));
        }
        let r = run(i)?;
        progress.runs(done.fetch_add(1, Ordering::Relaxed) + 1, total);
        Ok(r)
    };
    #[cfg(all(feature = "parallel", not(target_arch = "wasm32")))]
    {
        use rayon::prelude::*;
        (0..count).into_par_iter().map(one).collect()
    }
    #[cfg(not(all(feature = "parallel", not(target_arch = "wasm32"))))]
    {
        (0..count).map(one).collect()
    }
}

/// The runs × T matrix of one output.
fn rows_of(runs: &[Trajectory], output: Output) -> DMatrix<f64> {
    let t_len = runs.first().map_or(0, |r| r.t.len());
    DMatrix::from_fn(runs.len(), t_len, |i, k| runs[i].get(output)[k])
}

fn uncertain_count(config: &StudyConfig) -> usize {
    match (&config.preset, config.uncertain.len()) {
        (Some(name), 0) => preset(name).map_or(0, |ids| ids.len()),
        (_, n) => n,
    }
}

/// Per-time statistics from each time's own source.
fn assemble(
    plan: &StudyPlan,
    config: &StudyConfig,
    det: &Trajectory,
    design_y: &DMatrix<f64>,
    r: &Refined,
    output: Output,
    mut sobol: SobolParts,
) -> Result<AdaptiveReport> {
    let t_len = design_y.ncols();
    let ids = plan.parameter_ids();
    let base = config.pdf_options();
    // The value range: given, or the pooled quantiles of every model run.
    let range = match base.range {
        Some(range) => range,
        None => {
            let all = stack(design_y, &r.fresh);
            let e = empirical_pdf(&all, &PdfOptions { range: None, ..base })?.edges;
            (e[0], e[e.len() - 1])
        }
    };
    // the surrogate's samples are those its stated errors are of (with one
    // input the grid, `uq::refine`)
    let opts = PdfOptions {
        samples: r.sample_points.len(),
        range: Some(range),
        grid: true,
        ..base
    };
    let mut mean = vec![0.0; t_len];
    let mut std = vec![0.0; t_len];
    let mut density = vec![Vec::new(); t_len];
    let (mut p05, mut p50, mut p95) = (vec![0.0; t_len], vec![0.0; t_len], vec![0.0; t_len]);
    let (mut clipped, mut samples) = (0, 0);
    let mut pdf_edges = Vec::new();
    let mut place = |times: &[usize], pdf: PdfOverTime| {
        pdf_edges = pdf.edges;
        for (c, &t) in times.iter().enumerate() {
            density[t] = pdf.density[c].clone();
            p05[t] = pdf.p05[c];
            p50[t] = pdf.p50[c];
            p95[t] = pdf.p95[c];
        }
        clipped += pdf.clipped;
        samples += pdf.samples_total;
    };
    for (k, s) in r.surrogates.iter().enumerate() {
        let times: Vec<usize> = (0..t_len)
            .filter(|&t| r.source[t] == Source::Surrogate(k))
            .collect();
        if times.is_empty() {
            continue;
        }
        let coef = s.coef.select_columns(&times);
        place(&times, surrogate_pdf(&s.basis, &coef, &opts)?);
        moments(&coef, &times, &mut mean, &mut std);
    }
    // the direct runs: the grid's where it certifies, else those after it
    // (a grid batch cut short leaves fewer runs than the grid's)
    let from = r.grid.min(r.fresh.nrows());
    let halton = r.fresh.rows(from, r.fresh.nrows() - from).into_owned();
    for (source, runs) in [(Source::Sampling, &halton), (Source::Grid, &r.grid_y)] {
        let times: Vec<usize> = (0..t_len).filter(|&t| r.source[t] == source).collect();
        if times.is_empty() {
            continue;
        }
        let direct = runs.select_columns(&times);
        place(&times, empirical_pdf(&direct, &opts)?);
        let n = direct.nrows() as f64;
        for (c, &t) in times.iter().enumerate() {
            let col = direct.column(c);
            let m = col.mean();
            mean[t] = m;
            std[t] = (col.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0).max(1.0)).sqrt();
        }
    }
    // First-order indices from the direct runs where nothing else gives any.
    let bare = sobol.uncovered();
    if !bare.is_empty() && r.fresh_points.len() >= MIN_RUNS {
        let est = first_order_given_data(&r.fresh_points, &r.fresh.select_columns(&bare), config.seed)?;
        sobol.place_given_data(&bare, &est);
    }
    let paper_coef = plan.collocation().fit(design_y)?;
    let pdf_method: Vec<&'static str> = r
        .source
        .iter()
        .map(|s| match s {
            Source::Sampling => "sampling",
            Source::Grid => "grid",
            Source::Surrogate(_) => "surrogate",
        })
        .collect();
    let runs = 1 + plan.n_points() + r.fresh_runs();
    let mut report = AdaptiveReport {
        pce: PceReport {
            contact_lost: det.contact_lost.clone(),
            off_rail: det.off_rail(),
            t: det.t.clone(),
            output: output.id().into(),
            unit: output.unit().into(),
            deterministic: det.get(output).to_vec(),
            mean,
            std,
            quantiles: Quantiles { p05, p50, p95 },
            sobol_first: ids.iter().cloned().zip(sobol.first.clone()).collect(),
            sobol_total: ids.iter().cloned().zip(sobol.total.clone()).collect(),
            loo_error: loo_error(plan.collocation(), design_y, &paper_coef)?,
            pdf: PdfReport {
                edges: pdf_edges,
                density,
                clipped,
                samples,
            },
            collocation: CollocationReport {
                s: plan.basis_size(),
                q: plan.n_points(),
                cond: plan.cond(),
                order: plan.config().order,
                scheme: plan.config().scheme.clone(),
                parameters: ids,
                points: plan.points().to_vec(),
            },
        },
        runs,
        pdf_error: r.pdf_error.clone(),
        pdf_method,
        target_error: config.target_error,
        max_runs: config.max_runs,
        rounds: r.rounds.clone(),
        rounds_atol: r
            .settled
            .iter()
            .map(|&c| fresh_atol(config, c).unwrap_or(plan.solver_options().atol))
            .collect(),
        sobol_first_interval: plan
            .parameter_ids()
            .into_iter()
            .zip(sobol.first_interval())
            .collect(),
        sobol_first_ci: plan
            .parameter_ids()
            .into_iter()
            .zip(sobol.first_ci.clone())
            .collect(),
        sobol_total_ci: plan
            .parameter_ids()
            .into_iter()
            .zip(sobol.total_ci.clone())
            .collect(),
        sobol_note: sobol.missing_reason(),
        sobol_q2: sobol.q2.clone(),
        sobol_source: std::mem::take(&mut sobol.source),
        sobol_runs: 0,
        sobol_clipped: sobol.clipped,
        notes: Vec::new(),
    };
    report.notes = notes(
        &report,
        r.direct_runs(),
        r.grid_y.nrows(),
        plan.solver_options().atol,
    );
    Ok(report)
}

/// Mean and std of the times `times` from a surrogate's coefficients (their columns).
fn moments(coef: &DMatrix<f64>, times: &[usize], mean: &mut [f64], std: &mut [f64]) {
    let m = crate::uq::statistics::mean(coef);
    let s = crate::uq::statistics::std(coef);
    for (c, &t) in times.iter().enumerate() {
        mean[t] = m[c];
        std[t] = s[c];
    }
}

fn stack(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(a.nrows() + b.nrows(), a.ncols());
    out.rows_mut(0, a.nrows()).copy_from(a);
    out.rows_mut(a.nrows(), b.nrows()).copy_from(b);
    out
}

/// What is shown, in words: which times come from direct runs (and how
/// many of those ran at another tolerance than the design's, `design_atol`),
/// and which miss the target.
pub fn notes(report: &AdaptiveReport, fresh_runs: usize, grid_runs: usize, design_atol: f64) -> Vec<String> {
    let t = &report.t;
    let mut out = Vec::new();
    let sampled: Vec<usize> = (0..t.len())
        .filter(|&k| report.pdf_method[k] == "sampling")
        .collect();
    if let (Some(&a), Some(&b)) = (sampled.first(), sampled.last()) {
        let worst = sampled.iter().map(|&k| report.pdf_error[k]).fold(0.0, f64::max);
        let other: Vec<(usize, f64)> = report
            .rounds
            .iter()
            .zip(&report.rounds_atol)
            .filter(|(_, &atol)| atol != design_atol)
            .map(|(&n, &atol)| (n, atol))
            .collect();
        let looser = match other.first() {
            Some(&(_, atol)) => format!(
                "; {} of them at atol {atol:e}, the design's {design_atol:e}",
                other.iter().map(|(n, _)| n).sum::<usize>()
            ),
            None => String::new(),
        };
        out.push(format!(
            "the PDF {} comes from {fresh_runs} direct runs (error ≤ {worst:.3}{looser})",
            span(t, &sampled, a, b)
        ));
    }
    let gridded: Vec<usize> = (0..t.len()).filter(|&k| report.pdf_method[k] == "grid").collect();
    if let (Some(&a), Some(&b)) = (gridded.first(), gridded.last()) {
        let worst = gridded.iter().map(|&k| report.pdf_error[k]).fold(0.0, f64::max);
        out.push(format!(
            "the PDF {} comes from {grid_runs} direct runs on a grid of the input's quantiles (error ≤ {worst:.3}, certain where the grid resolves the response)",
            span(t, &gridded, a, b),
        ));
    }
    let span_of = |times: &[usize]| span(t, times, times[0], times[times.len() - 1]);
    out.extend(super::sobol_report::sobol_notes(
        &span_of,
        &report.sobol_source,
        report.sobol_runs,
        report.sobol_clipped,
    ));
    let missed: Vec<usize> = (0..t.len())
        .filter(|&k| report.pdf_error[k] > report.target_error)
        .collect();
    if let (Some(&a), Some(&b)) = (missed.first(), missed.last()) {
        let worst = missed.iter().map(|&k| report.pdf_error[k]).fold(0.0, f64::max);
        out.push(format!(
            "the PDF {} misses the target {} (error up to {worst:.3}) after {} runs: raise --max-runs",
            span(t, &missed, a, b),
            report.target_error,
            report.runs
        ));
    }
    out
}

/// "from 1.2 s to 4 s", or "at 40 of the times from 1.2 s to 4 s" when not all in between.
fn span(t: &[f64], times: &[usize], a: usize, b: usize) -> String {
    if times.len() == b - a + 1 {
        format!("from {} s to {} s", round(t[a]), round(t[b]))
    } else {
        format!(
            "at {} of the times from {} s to {} s",
            times.len(),
            round(t[a]),
            round(t[b])
        )
    }
}

fn round(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}
