//! From finished collocation runs to statistics over time: one matrix
//! product for the coefficients of every sample time, then moments, Sobol
//! indices, leave-one-out error and the PDF heatmap (docs/MODEL.md §12).

use super::plan::{output_id, StudyPlan};
use crate::error::{Error, Result};
use crate::model::{Output, Trajectory};
use crate::uq::basis::PceBasis;
use crate::uq::pdf::{surrogate_pdf, surrogate_range, time_blocks, PdfOptions, PdfOverTime};
use crate::uq::statistics::{loo_error, mean, sobol_first, sobol_total, std};
use nalgebra::DMatrix;
use serde::Serialize;
use std::collections::BTreeMap;

/// 5 %, 50 % and 95 % quantiles per sample time.
#[derive(Debug, Clone, Serialize)]
pub struct Quantiles {
    pub p05: Vec<f64>,
    pub p50: Vec<f64>,
    pub p95: Vec<f64>,
}

/// The histogram of the output per sample time (the μ–t heatmap).
#[derive(Debug, Clone, Serialize)]
pub struct PdfReport {
    pub edges: Vec<f64>,
    /// One row per sample time, summing to 1 (0 where every sample was clipped).
    pub density: Vec<Vec<f64>>,
    /// Samples outside the range, over all times.
    pub clipped: usize,
    /// Samples drawn, over all times.
    pub samples: usize,
}

/// The design and how well it is conditioned.
#[derive(Debug, Clone, Serialize)]
pub struct CollocationReport {
    #[serde(rename = "S")]
    pub s: usize,
    #[serde(rename = "Q")]
    pub q: usize,
    pub cond: f64,
    pub order: usize,
    pub scheme: String,
    pub parameters: Vec<String>,
    pub points: Vec<Vec<f64>>,
}

/// `wheelrail pce` output (docs/MODEL.md §15). `S` is a Sobol index: a
/// number here; in the adaptive study's report (which shares these fields)
/// `Option<f64>`, null where none is available.
#[derive(Debug, Clone, Serialize)]
pub struct PceReport<S = f64> {
    pub t: Vec<f64>,
    pub output: String,
    pub unit: String,
    pub deterministic: Vec<f64>,
    pub mean: Vec<f64>,
    pub std: Vec<f64>,
    pub quantiles: Quantiles,
    pub sobol_first: BTreeMap<String, Vec<S>>,
    pub sobol_total: BTreeMap<String, Vec<S>>,
    /// Relative leave-one-out error per time (closed form from the hat matrix).
    pub loo_error: Vec<f64>,
    pub pdf: PdfReport,
    pub collocation: CollocationReport,
    /// The nominal run's intervals without contact, located as events
    /// (docs/MODEL.md §10).
    pub contact_lost: Vec<[f64; 2]>,
    /// The nominal run's stretches off the rail or nearly (F_n < 5 % of
    /// static): where the charts shade μ as not a friction level.
    pub off_rail: Vec<[f64; 2]>,
}

/// Relative LOO error above which the page and the CLI warn.
pub const LOO_WARNING: f64 = 0.05;

/// The Q × T matrix of one output over the runs (row i = point i).
pub fn response_matrix(runs: &[Trajectory], output: Output) -> Result<DMatrix<f64>> {
    let t_len = runs.first().map_or(0, |r| r.t.len());
    if runs.iter().any(|r| r.t.len() != t_len) {
        return Err(Error::new("runs", "trajectories of different lengths"));
    }
    if runs.iter().any(|r| !r.recorded(output)) {
        return Err(Error::new(
            "output",
            format!("the runs did not record {}: run the study for it", output.id()),
        ));
    }
    Ok(DMatrix::from_fn(runs.len(), t_len, |i, k| runs[i].get(output)[k]))
}

/// Fits the surrogate of `output` (or the plan's output) and reports its statistics.
pub fn analyse(
    plan: &StudyPlan,
    deterministic: &Trajectory,
    runs: &[Trajectory],
    output: Option<&str>,
) -> Result<PceReport> {
    report(plan, deterministic, runs, output, surrogate_pdf)
}

/// [`analyse`] with a PDF computed elsewhere: in parts, from [`pdf_inputs`]
/// and [`pdf_part`], joined ([`PdfOverTime::join`]). The page spreads the
/// parts over its workers; the result is the same as `analyse`'s.
pub fn analyse_with_pdf(
    plan: &StudyPlan,
    deterministic: &Trajectory,
    runs: &[Trajectory],
    output: Option<&str>,
    pdf: PdfOverTime,
) -> Result<PceReport> {
    check_pdf_times(deterministic.t.len(), &pdf)?;
    report(plan, deterministic, runs, output, |_, _, _| Ok(pdf))
}

/// A PDF joined from parts covers every time of the runs.
fn check_pdf_times(t_len: usize, pdf: &PdfOverTime) -> Result<()> {
    if pdf.density.len() != t_len || pdf.p50.len() != t_len {
        return Err(Error::new(
            "pdf",
            format!("{} times in the PDF, {t_len} in the runs", pdf.density.len()),
        ));
    }
    Ok(())
}

/// What the parts of the PDF of `output` need: the coefficients (S × T),
/// the value range and the blocks of times, `parts` of them at most.
pub struct PdfInputs {
    pub coef: DMatrix<f64>,
    pub range: (f64, f64),
    pub blocks: Vec<(usize, usize)>,
}

pub fn pdf_inputs(
    plan: &StudyPlan,
    runs: &[Trajectory],
    output: Option<&str>,
    parts: usize,
) -> Result<PdfInputs> {
    let (_, _, coef) = fit(plan, runs, output)?;
    let opts = plan.config().pdf_options();
    Ok(PdfInputs {
        range: surrogate_range(plan.basis(), &coef, &opts)?,
        blocks: time_blocks(plan.basis(), &opts, coef.ncols(), parts),
        coef,
    })
}

/// One part of the PDF: the times whose coefficients are `coef` (S × tc),
/// over `range` from [`pdf_inputs`].
pub fn pdf_part(plan: &StudyPlan, coef: &DMatrix<f64>, range: (f64, f64)) -> Result<PdfOverTime> {
    let opts = PdfOptions {
        range: Some(range),
        ..plan.config().pdf_options()
    };
    surrogate_pdf(plan.basis(), coef, &opts)
}

/// The output, its response matrix over the runs and its coefficients.
fn fit(
    plan: &StudyPlan,
    runs: &[Trajectory],
    output: Option<&str>,
) -> Result<(Output, DMatrix<f64>, DMatrix<f64>)> {
    let output = match output {
        Some(id) => output_id(id, "output")?,
        None => plan.output(),
    };
    if runs.len() != plan.n_points() {
        return Err(Error::new(
            "runs",
            format!("{} runs for {} collocation points", runs.len(), plan.n_points()),
        ));
    }
    let y = response_matrix(runs, output)?;
    let coef = plan.collocation().fit(&y)?;
    Ok((output, y, coef))
}

fn report(
    plan: &StudyPlan,
    deterministic: &Trajectory,
    runs: &[Trajectory],
    output: Option<&str>,
    pdf: impl FnOnce(&PceBasis, &DMatrix<f64>, &PdfOptions) -> Result<PdfOverTime>,
) -> Result<PceReport> {
    let (output, y, coef) = fit(plan, runs, output)?;
    let pdf = pdf(plan.basis(), &coef, &plan.config().pdf_options())?;
    Ok(statistics(plan, deterministic, output, &y, &coef)?.with_pdf(pdf))
}

/// A fit's report before its PDF: every statistic but the PDF and its
/// quantiles, which [`Unfinished::finish`] adds. The page computes it
/// while the pool's workers compute the PDF's parts.
#[derive(Debug, Clone)]
pub struct Unfinished(PceReport);

/// [`analyse_with_pdf`] in two steps: this one before the PDF is known.
pub fn analyse_before_pdf(
    plan: &StudyPlan,
    deterministic: &Trajectory,
    runs: &[Trajectory],
    output: Option<&str>,
) -> Result<Unfinished> {
    let (output, y, coef) = fit(plan, runs, output)?;
    statistics(plan, deterministic, output, &y, &coef)
}

impl Unfinished {
    /// The whole report, with the PDF over time (from the parts, joined);
    /// the same as [`analyse_with_pdf`]'s.
    pub fn finish(self, pdf: PdfOverTime) -> Result<PceReport> {
        check_pdf_times(self.0.t.len(), &pdf)?;
        Ok(self.with_pdf(pdf))
    }

    fn with_pdf(self, pdf: PdfOverTime) -> PceReport {
        let PdfOverTime {
            edges,
            density,
            clipped,
            p05,
            p50,
            p95,
            samples_total,
        } = pdf;
        PceReport {
            quantiles: Quantiles { p05, p50, p95 },
            pdf: PdfReport {
                edges,
                density,
                clipped,
                samples: samples_total,
            },
            ..self.0
        }
    }
}

/// Moments, Sobol indices and the LOO error of a fit (its PDF left empty).
fn statistics(
    plan: &StudyPlan,
    deterministic: &Trajectory,
    output: Output,
    y: &DMatrix<f64>,
    coef: &DMatrix<f64>,
) -> Result<Unfinished> {
    let colloc = plan.collocation();
    let basis = plan.basis();
    let ids = plan.parameter_ids();
    let per_param = |rows: Vec<Vec<f64>>| ids.iter().cloned().zip(rows).collect::<BTreeMap<_, _>>();
    let c = plan.config();
    if !deterministic.recorded(output) {
        return Err(Error::new(
            "output",
            format!("the nominal run did not record {}", output.id()),
        ));
    }
    Ok(Unfinished(PceReport {
        contact_lost: deterministic.contact_lost.clone(),
        off_rail: deterministic.off_rail(),
        t: deterministic.t.clone(),
        output: output.id().into(),
        unit: output.unit().into(),
        deterministic: deterministic.get(output).to_vec(),
        mean: mean(coef),
        std: std(coef),
        quantiles: Quantiles {
            p05: Vec::new(),
            p50: Vec::new(),
            p95: Vec::new(),
        },
        sobol_first: per_param(sobol_first(basis, coef)),
        sobol_total: per_param(sobol_total(basis, coef)),
        loo_error: loo_error(colloc, y, coef)?,
        pdf: PdfReport {
            edges: Vec::new(),
            density: Vec::new(),
            clipped: 0,
            samples: 0,
        },
        collocation: CollocationReport {
            s: plan.basis_size(),
            q: plan.n_points(),
            cond: plan.cond(),
            order: c.order,
            scheme: c.scheme.clone(),
            parameters: ids.clone(),
            points: plan.points().to_vec(),
        },
    }))
}
