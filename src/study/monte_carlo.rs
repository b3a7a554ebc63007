//! The Monte Carlo check: direct simulations at seeded random ζ, their
//! statistics, and how far the surrogate is from them (docs/MODEL.md §12).

use super::analysis::{response_matrix, PdfReport, Quantiles};
use super::plan::{output_id, run_each, StudyPlan};
use super::progress::{Progress, Silent};
use crate::error::{Error, Result};
use crate::model::Trajectory;
use crate::uq::compare::{ks_statistic, wasserstein1};
use crate::uq::pdf::{empirical_pdf, PdfOptions};
use nalgebra::DMatrix;
use rand::{RngCore, SeedableRng};
use rand_pcg::Pcg64;
use serde::Serialize;

/// At most this many direct runs: a check, not a replacement for the PCE.
pub const MAX_RUNS: usize = 100_000;

/// How the surrogate compares with the direct runs, per sample time.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// Wasserstein-1 distance between surrogate and direct distributions.
    pub wasserstein: Vec<f64>,
    /// Two-sample Kolmogorov–Smirnov statistic.
    pub ks: Vec<f64>,
    /// RMS of surrogate minus direct value at the same ζ.
    pub rmse: Vec<f64>,
    pub pce_mean: Vec<f64>,
    pub pce_std: Vec<f64>,
}

/// `wheelrail mc` output.
#[derive(Debug, Clone, Serialize)]
pub struct McReport {
    pub t: Vec<f64>,
    pub output: String,
    pub runs: usize,
    pub mean: Vec<f64>,
    pub std: Vec<f64>,
    pub quantiles: Quantiles,
    pub pdf: PdfReport,
    pub comparison: Comparison,
    pub points: Vec<Vec<f64>>,
}

/// `n` seeded random ζ, each coordinate from its input's Beta law.
pub fn mc_points(plan: &StudyPlan, n: usize) -> Result<Vec<Vec<f64>>> {
    if !(2..=MAX_RUNS).contains(&n) {
        return Err(Error::new(
            "runs",
            format!("{n} is outside the allowed range [2, {MAX_RUNS}]"),
        ));
    }
    let dims = plan.basis().dims();
    // A stream of its own, so the MC points never repeat the design's.
    let mut rng = Pcg64::seed_from_u64(plan.config().seed ^ 0x6d63_5f63_6865_636b);
    Ok((0..n)
        .map(|_| {
            dims.iter()
                .map(|jacobi| {
                    // Strictly inside (0, 1): the inverse CDF is infinite-free there.
                    let u = ((rng.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
                    jacobi.inverse_cdf(u)
                })
                .collect()
        })
        .collect())
}

/// One direct run at ζ.
pub fn run_at(plan: &StudyPlan, zeta: &[f64]) -> Result<Trajectory> {
    plan.simulate(&plan.model_at(zeta)?, &plan.solver_options())
}

/// Compares direct runs at `points` with the surrogate fitted to `pce_runs`.
pub fn compare_mc(
    plan: &StudyPlan,
    pce_runs: &[Trajectory],
    points: &[Vec<f64>],
    mc_runs: &[Trajectory],
    output: Option<&str>,
    edges: Option<(f64, f64)>,
) -> Result<McReport> {
    let output = match output {
        Some(id) => output_id(id, "output")?,
        None => plan.output(),
    };
    if points.len() != mc_runs.len() || mc_runs.is_empty() {
        return Err(Error::new(
            "runs",
            "one direct run per Monte Carlo point is needed",
        ));
    }
    let coef = plan.collocation().fit(&response_matrix(pce_runs, output)?)?;
    let direct = response_matrix(mc_runs, output)?;
    let basis = plan.basis();
    let mut psi = DMatrix::zeros(points.len(), basis.size());
    let mut row = vec![0.0; basis.size()];
    for (i, z) in points.iter().enumerate() {
        basis.eval(z, &mut row)?;
        for (j, v) in row.iter().enumerate() {
            psi[(i, j)] = *v;
        }
    }
    let surrogate = &psi * &coef;
    let n = points.len() as f64;
    let columns = direct.ncols();
    let mut cmp = Comparison {
        wasserstein: Vec::with_capacity(columns),
        ks: Vec::with_capacity(columns),
        rmse: Vec::with_capacity(columns),
        pce_mean: Vec::new(),
        pce_std: Vec::new(),
    };
    for k in 0..columns {
        let (d, s): (Vec<f64>, Vec<f64>) = (
            direct.column(k).iter().copied().collect(),
            surrogate.column(k).iter().copied().collect(),
        );
        cmp.wasserstein.push(wasserstein1(&d, &s));
        cmp.ks.push(ks_statistic(&d, &s));
        cmp.rmse
            .push((d.iter().zip(&s).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / n).sqrt());
    }
    cmp.pce_mean = crate::uq::statistics::mean(&coef);
    cmp.pce_std = crate::uq::statistics::std(&coef);
    let c = plan.config().pdf_options();
    let pdf = empirical_pdf(
        &direct,
        &PdfOptions {
            samples: mc_runs.len(),
            range: edges.or(c.range),
            ..c
        },
    )?;
    let mean: Vec<f64> = (0..columns).map(|k| direct.column(k).mean()).collect();
    let std: Vec<f64> = (0..columns)
        .map(|k| {
            let m = mean[k];
            (direct.column(k).iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
        })
        .collect();
    Ok(McReport {
        t: mc_runs[0].t.clone(),
        output: output.id().into(),
        runs: mc_runs.len(),
        mean,
        std,
        quantiles: Quantiles {
            p05: pdf.p05.clone(),
            p50: pdf.p50.clone(),
            p95: pdf.p95.clone(),
        },
        pdf: PdfReport {
            edges: pdf.edges,
            density: pdf.density,
            clipped: pdf.clipped,
            samples: pdf.samples_total,
        },
        comparison: cmp,
        points: points.to_vec(),
    })
}

/// The whole check natively: `n` direct runs (in parallel) against the surrogate.
pub fn monte_carlo(
    plan: &StudyPlan,
    pce_runs: &[Trajectory],
    n: usize,
    edges: Option<(f64, f64)>,
) -> Result<McReport> {
    monte_carlo_with(plan, pce_runs, n, edges, &Silent)
}

/// [`monte_carlo`], telling `progress` of every finished direct run and
/// stopping on field `cancelled` once it asks to.
pub fn monte_carlo_with(
    plan: &StudyPlan,
    pce_runs: &[Trajectory],
    n: usize,
    edges: Option<(f64, f64)>,
    progress: &dyn Progress,
) -> Result<McReport> {
    let points = mc_points(plan, n)?;
    let runs = run_each(points.len(), progress, |k| run_at(plan, &points[k]))?;
    compare_mc(plan, pce_runs, &points, &runs, None, edges)
}
