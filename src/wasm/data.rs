//! What the boundary keeps between calls: the fitted reports, the chart data
//! derived from them, CSV exports, the provisional picture and the Monte
//! Carlo check. Plain Rust (no JS types) so it reads like the CLI's code.

use nalgebra::DMatrix;
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::Serialize;

use super::charts::{ChartData, McChart, McMeta};
use crate::charts;
use crate::error::{Error, Result};
use crate::model::{Output, Trajectory};
use crate::study::chart_data::output_label;
use crate::study::{self, FftReport, PceReport, StudyConfig, StudyPlan};
use crate::uq::pdf::{empirical_pdf, PdfOverTime};

// ------------------------------------------------------------------ describe

#[derive(Serialize)]
pub struct Describe {
    #[serde(flatten)]
    table: study::Description,
    defaults: StudyConfig,
    loo_warning: f64,
    max_mc_runs: usize,
}

/// The study's own table (what `wheelrail params` prints) plus the defaults.
pub fn describe() -> Describe {
    Describe {
        table: study::describe(),
        defaults: StudyConfig::default(),
        loo_warning: study::LOO_WARNING,
        max_mc_runs: study::MAX_RUNS,
    }
}

// ------------------------------------------------------------------ helpers

fn last(v: &[f64]) -> f64 {
    v.last().copied().unwrap_or(f64::NAN)
}

/// Finite numbers only in summaries (JSON has no NaN).
fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

// ------------------------------------------------------------------ fitted

#[derive(Serialize, Clone)]
pub struct Summary {
    #[serde(rename = "S")]
    s: usize,
    #[serde(rename = "Q")]
    q: usize,
    cond: f64,
    output: String,
    unit: String,
    mean_last: Option<f64>,
    std_last: Option<f64>,
    loo_max: Option<f64>,
    loo_max_t: Option<f64>,
    loo_warning: f64,
    clipped: usize,
    samples: usize,
    samples_total: usize,
    peaks_hz: Vec<f64>,
    parameters: Vec<String>,
    /// The nominal run's intervals without contact and their count, and
    /// its stretches off the rail or nearly (F_n < 5 % of static), which
    /// the charts shade (docs/MODEL.md §10).
    contact_lost: Vec<[f64; 2]>,
    contact_lost_count: usize,
    off_rail: Vec<[f64; 2]>,
}

pub struct Fitted {
    pub report: PceReport,
    pub fft: FftReport,
    pub summary: Summary,
    pub output: Output,
    /// What the charts draw (also what the fit worker ships to the main thread).
    pub charts: ChartData,
}

impl Fitted {
    /// The fit of `output`, with its PDF computed here, or given (joined
    /// from parts the pool's workers computed).
    pub fn new(
        plan: &StudyPlan,
        config: &StudyConfig,
        output: Output,
        det: &Trajectory,
        runs: &[Trajectory],
        pdf: Option<PdfOverTime>,
    ) -> Result<Fitted> {
        let report = match pdf {
            None => study::analyse(plan, det, runs, Some(output.id()))?,
            Some(pdf) => study::analyse_with_pdf(plan, det, runs, Some(output.id()), pdf)?,
        };
        let fft = study::plan_fft(plan, det, runs)?;
        Ok(Fitted::from_report(plan, config, output, report, fft))
    }

    /// The fit from its report and the runs' spectra (computed before, see
    /// [`Unfinished`]).
    pub fn from_report(
        plan: &StudyPlan,
        config: &StudyConfig,
        output: Output,
        report: PceReport,
        fft: FftReport,
    ) -> Fitted {
        let (loo_max, loo_max_t) = report
            .loo_error
            .iter()
            .zip(&report.t)
            .filter(|(e, _)| e.is_finite())
            .fold((f64::NAN, f64::NAN), |(m, mt), (&e, &t)| {
                if m.is_nan() || e > m {
                    (e, t)
                } else {
                    (m, mt)
                }
            });
        let summary = Summary {
            s: plan.basis_size(),
            q: plan.n_points(),
            cond: plan.cond(),
            output: output.id().to_string(),
            unit: output.unit().to_string(),
            mean_last: finite(last(&report.mean)),
            std_last: finite(last(&report.std)),
            loo_max: finite(loo_max),
            loo_max_t: finite(loo_max_t),
            loo_warning: study::LOO_WARNING,
            clipped: report.pdf.clipped,
            samples: config.samples,
            samples_total: report.pdf.samples,
            peaks_hz: fft.peaks.iter().map(|p| p.f).collect(),
            parameters: plan.parameter_ids(),
            contact_lost: report.contact_lost.clone(),
            contact_lost_count: report.contact_lost.len(),
            off_rail: report.off_rail.clone(),
        };
        let charts = ChartData::from_reports(output, &report, &fft);
        Fitted {
            report,
            fft,
            summary,
            output,
            charts,
        }
    }

    /// The statistics download: the same table as `wheelrail pce --format csv`.
    pub fn stats_csv(&self) -> String {
        study::pce_stats_csv(&self.report)
    }

    /// The heatmap download: the same long table as `wheelrail pce --pdf-csv`.
    pub fn heatmap_csv(&self) -> String {
        study::heatmap_csv(&self.report.t, &self.report.pdf)
    }
}

// ------------------------------------------------------------------ provisional

/// The chosen output of the runs received so far, for the provisional
/// heatmap on the main thread (the whole trajectories go on to the fit worker).
pub struct Provisional {
    config: StudyConfig,
    output: Output,
    t: Vec<f64>,
    deterministic: Option<Vec<f64>>,
    rows: Vec<Option<Vec<f64>>>,
}

impl Provisional {
    pub fn new(config: StudyConfig, output: Output, n_points: usize) -> Provisional {
        Provisional {
            config,
            output,
            t: Vec::new(),
            deterministic: None,
            rows: vec![None; n_points],
        }
    }

    pub fn output(&self) -> Output {
        self.output
    }

    pub fn set_deterministic(&mut self, t: &[f64], row: &[f64]) {
        self.t = t.to_vec();
        self.deterministic = Some(row.to_vec());
    }

    pub fn add(&mut self, i: usize, t: &[f64], row: &[f64]) -> Result<()> {
        let q = self.rows.len();
        let slot = self
            .rows
            .get_mut(i)
            .ok_or_else(|| Error::new("point", format!("{i} is out of range 0..{q}")))?;
        if self.t.is_empty() {
            self.t = t.to_vec();
        }
        *slot = Some(row.to_vec());
        Ok(())
    }

    pub fn received(&self) -> usize {
        self.rows.iter().flatten().count() + usize::from(self.deterministic.is_some())
    }

    /// The times and the row noted for run `i` (None: the deterministic run).
    pub fn noted(&self, i: Option<usize>) -> Option<(Vec<f64>, Vec<f64>)> {
        let row = match i {
            None => self.deterministic.as_ref(),
            Some(i) => self.rows.get(i)?.as_ref(),
        }?;
        Some((self.t.clone(), row.clone()))
    }

    /// The empirical histogram of the collocation runs received so far
    /// (labelled provisional): a first picture long before the fit. Returns
    /// the runs shown.
    pub fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, dpr: f64) -> Result<usize> {
        let got: Vec<&Vec<f64>> = self.rows.iter().flatten().collect();
        let rows: Vec<&Vec<f64>> = if got.is_empty() {
            self.deterministic.iter().collect()
        } else {
            got.clone()
        };
        let Some(first) = rows.first() else { return Ok(0) };
        let n_t = first.len();
        if rows.iter().any(|r| r.len() != n_t) || self.t.len() != n_t {
            return Err(Error::new("points", "trajectories of different lengths"));
        }
        let y = DMatrix::from_fn(rows.len(), n_t, |i, k| rows[i][k]);
        let pdf = empirical_pdf(&y, &self.config.pdf_options())?;
        let label = format!("{} (provisional: {} runs)", output_label(self.output), got.len());
        charts::heatmap::draw(
            area,
            &charts::heatmap::Heatmap {
                t: &self.t,
                edges: &pdf.edges,
                density: &pdf.density,
                deterministic: self.deterministic.as_deref(),
                clipped: pdf.clipped,
                samples: pdf.samples_total,
                label: &label,
                unit: self.output.unit(),
                style: charts::Style { scale: dpr },
                cells_as_image: true, // the page's Canvas blits in one call
                over_target: &[],
                off_rail: &[],
            },
        )
        .map_err(|m| Error::new("pdf-heatmap", m))?;
        Ok(got
            .len()
            .max(usize::from(self.deterministic.is_some() && got.is_empty())))
    }
}

// ------------------------------------------------------------------ Monte Carlo

/// Direct simulation `k` of a Monte Carlo check of `runs` samples (the
/// study's seeded points, so every worker computes the same ζ).
pub fn run_mc_sample(plan: &StudyPlan, points: &[Vec<f64>], k: usize) -> Result<Trajectory> {
    let zeta = points
        .get(k)
        .ok_or_else(|| Error::new("runs", format!("sample {k} is beyond the {} runs", points.len())))?;
    study::run_at(plan, zeta)
}

#[derive(Serialize)]
pub struct McComparison {
    runs: usize,
    /// Largest |MC mean − surrogate mean| over time, and relative to the largest surrogate std.
    mean_max_abs_diff: Option<f64>,
    mean_rel_diff: Option<f64>,
    std_max_abs_diff: Option<f64>,
    /// Largest Wasserstein-1 distance and KS statistic between direct and surrogate values over time.
    wasserstein_max: Option<f64>,
    ks_max: Option<f64>,
    rmse_max: Option<f64>,
}

pub struct McData {
    points: Vec<Vec<f64>>,
    /// The direct runs; only their `t` and the checked output are kept
    /// (the other series are empty), which is all `compare_mc` reads.
    runs: Vec<Option<Trajectory>>,
    report: Option<study::McReport>,
    chart: Option<McChart>,
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> Option<f64> {
    finite(a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max))
}

fn max_of(a: &[f64]) -> Option<f64> {
    finite(
        a.iter()
            .copied()
            .filter(|x| x.is_finite())
            .fold(f64::NEG_INFINITY, f64::max),
    )
}

/// One output of a run packed for the page as [n, t (n), output (n)]: what
/// a Monte Carlo or fresh run sends back (only the output the study needs).
pub fn pack_output(tr: &Trajectory, output: Output) -> Vec<f64> {
    let mut v = Vec::with_capacity(1 + 2 * tr.t.len());
    v.push(tr.t.len() as f64);
    v.extend_from_slice(&tr.t);
    v.extend_from_slice(tr.get(output));
    v
}

/// A trajectory that holds only `output` (the other series empty).
pub fn only(output: Output, tr: Trajectory) -> Trajectory {
    let mut series: Vec<Vec<f64>> = vec![Vec::new(); tr.series.len()];
    let mut tr = tr;
    series[output as usize] = std::mem::take(&mut tr.series[output as usize]);
    Trajectory {
        t: tr.t,
        series,
        stats: tr.stats,
        contact_lost: tr.contact_lost,
    }
}

impl McData {
    pub fn new(plan: &StudyPlan, n: usize) -> Result<McData> {
        let points = study::mc_points(plan, n)?;
        Ok(McData {
            runs: vec![None; points.len()],
            points,
            report: None,
            chart: None,
        })
    }

    pub fn add(&mut self, k: usize, tr: Trajectory) -> Result<()> {
        let n = self.runs.len();
        let slot = self
            .runs
            .get_mut(k)
            .ok_or_else(|| Error::new("runs", format!("sample {k} is beyond the {n} runs")))?;
        *slot = Some(tr);
        Ok(())
    }

    pub fn finish(
        &mut self,
        plan: &StudyPlan,
        pce_runs: &[Trajectory],
        fitted: &Fitted,
    ) -> Result<McComparison> {
        let missing = self.runs.iter().filter(|r| r.is_none()).count();
        if missing > 0 {
            return Err(Error::new(
                "runs",
                format!(
                    "{missing} of {} Monte Carlo runs have not arrived",
                    self.runs.len()
                ),
            ));
        }
        let runs: Vec<Trajectory> = self.runs.iter().flatten().cloned().collect();
        let edges = fitted
            .report
            .pdf
            .edges
            .first()
            .zip(fitted.report.pdf.edges.last())
            .map(|(&a, &b)| (a, b));
        let rep = study::compare_mc(
            plan,
            pce_runs,
            &self.points,
            &runs,
            Some(fitted.output.id()),
            edges,
        )?;
        let r = &fitted.report;
        let spread = r.std.iter().copied().fold(0.0, f64::max);
        let mean_diff = max_abs_diff(&rep.mean, &r.mean);
        let cmp = McComparison {
            runs: rep.runs,
            mean_max_abs_diff: mean_diff,
            mean_rel_diff: mean_diff.and_then(|d| finite(d / spread)),
            std_max_abs_diff: max_abs_diff(&rep.std, &r.std),
            wasserstein_max: max_of(&rep.comparison.wasserstein),
            ks_max: max_of(&rep.comparison.ks),
            rmse_max: max_of(&rep.comparison.rmse),
        };
        self.chart = Some(McChart {
            meta: McMeta {
                label: output_label(fitted.output),
                unit: r.unit.clone(),
                runs: rep.runs,
            },
            t: r.t.clone(),
            mean: r.mean.clone(),
            p05: r.quantiles.p05.clone(),
            p95: r.quantiles.p95.clone(),
            mc_mean: rep.mean.clone(),
            mc_p05: rep.quantiles.p05.clone(),
            mc_p95: rep.quantiles.p95.clone(),
        });
        self.report = Some(rep);
        Ok(cmp)
    }

    pub fn report(&self) -> Option<&study::McReport> {
        self.report.as_ref()
    }

    pub fn chart(&self) -> Result<&McChart> {
        self.chart
            .as_ref()
            .ok_or_else(|| Error::new("runs", "the Monte Carlo check has not finished"))
    }
}

/// A part of the PDF as one Float64Array for postMessage:
/// `[bins, tc, clipped, samples_total, edges (bins + 1), density (tc × bins),
/// p05 (tc), p50 (tc), p95 (tc)]`. Parts go back to back into
/// [`unpack_pdf_parts`].
pub fn pack_pdf_part(p: &PdfOverTime) -> Vec<f64> {
    let (bins, tc) = (p.edges.len() - 1, p.density.len());
    let mut v = Vec::with_capacity(4 + bins + 1 + tc * (bins + 3));
    v.extend([bins as f64, tc as f64, p.clipped as f64, p.samples_total as f64]);
    v.extend(&p.edges);
    v.extend(p.density.iter().flatten());
    v.extend(p.p05.iter().chain(&p.p50).chain(&p.p95));
    v
}

/// Parts from [`pack_pdf_part`], back to back in time order, joined.
pub fn unpack_pdf_parts(flat: &[f64]) -> Result<PdfOverTime> {
    let bad = || Error::new("pdf", "not PDF parts from Study.pdfPart (wrong length or header)");
    let count = |x: f64| (x.is_finite() && x >= 0.0 && x.fract() == 0.0).then_some(x as usize);
    let mut parts = Vec::new();
    let mut rest = flat;
    while !rest.is_empty() {
        let [bins, tc, clipped, total] = match rest.get(..4) {
            Some(h) => [h[0], h[1], h[2], h[3]].map(count),
            None => return Err(bad()),
        };
        let (Some(bins), Some(tc), Some(clipped), Some(total)) = (bins, tc, clipped, total) else {
            return Err(bad());
        };
        let len = 4 + bins + 1 + tc * (bins + 3);
        if bins == 0 || rest.len() < len {
            return Err(bad());
        }
        let body = &rest[4..len];
        let (edges, body) = body.split_at(bins + 1);
        let (density, q) = body.split_at(tc * bins);
        parts.push(PdfOverTime {
            edges: edges.to_vec(),
            density: density.chunks(bins).map(<[f64]>::to_vec).collect(),
            clipped,
            p05: q[..tc].to_vec(),
            p50: q[tc..2 * tc].to_vec(),
            p95: q[2 * tc..].to_vec(),
            samples_total: total,
        });
        rest = &rest[len..];
    }
    PdfOverTime::join(parts)
}
