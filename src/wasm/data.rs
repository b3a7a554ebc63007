//! What the boundary keeps between calls: the fitted reports, the chart data
//! derived from them, CSV exports, the provisional picture and the Monte
//! Carlo check. Plain Rust (no JS types) so it reads like the CLI's code.

use nalgebra::DMatrix;
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::Serialize;

use crate::charts;
use crate::error::{Error, Result};
use crate::model::{sample_times, Output, Params, Trajectory};
use crate::study::{self, FftReport, PceReport, StudyConfig, StudyPlan};
use crate::uq::pdf::{empirical_pdf, surrogate_pdf, PdfOptions};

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
    Describe { table: study::describe(), defaults: StudyConfig::default(), loo_warning: study::LOO_WARNING, max_mc_runs: study::MAX_RUNS }
}

// ------------------------------------------------------------------ precheck

/// Refuses, before any simulation, the settings the study checks only when
/// it fits or transforms (bins, samples, range; the FFT's series, t0, t1,
/// window): in the page a bad value must not cost a whole run to find.
/// The checks are the study's own, run on stand-in data of the right shape.
pub fn precheck(plan: &StudyPlan) -> Result<()> {
    let c = plan.config();
    let opts = PdfOptions { bins: c.bins, samples: c.samples, range: c.range.map(|[a, b]| (a, b)), seed: c.seed };
    surrogate_pdf(plan.basis(), &DMatrix::zeros(plan.basis_size(), 1), &opts)?;
    let mut params = Params::default();
    for (id, &v) in &c.set {
        params.set(id, v)?;
    }
    let t = sample_times(params.get("t_end")?, params.get("sample_rate")?);
    let zeros = vec![0.0; t.len() * Output::ALL.len() + 3];
    let stand_in = Trajectory::from_flat(t, &zeros)?;
    study::fft_report(&c.fft, &stand_in, None)?;
    Ok(())
}

// ------------------------------------------------------------------ helpers

/// Upper end of the spectrum's axis: the paper's lines (6.9, 33.3, 40 Hz) lie below 50 Hz.
const F_MAX_HZ: f64 = 100.0;

fn style(dpr: f64) -> charts::Style {
    charts::Style { scale: dpr }
}

fn last(v: &[f64]) -> f64 {
    v.last().copied().unwrap_or(f64::NAN)
}

/// Finite numbers only in summaries (JSON has no NaN).
fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

fn output_label(o: Output) -> String {
    o.id().replace("mu_", "μ_")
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
}

pub struct Fitted {
    pub report: PceReport,
    pub fft: FftReport,
    pub summary: Summary,
    output: Output,
    names: Vec<String>,
    first: Vec<Vec<f64>>,
    total: Vec<Vec<f64>>,
}

impl Fitted {
    pub fn new(plan: &StudyPlan, config: &StudyConfig, output: Output, det: &Trajectory, runs: &[Trajectory]) -> Result<Fitted> {
        let report = study::analyse(plan, det, runs, Some(output.id()))?;
        let fft = study::plan_fft(plan, det, runs)?;
        let names: Vec<String> = report.sobol_first.keys().cloned().collect();
        let first = names.iter().map(|n| report.sobol_first[n].clone()).collect();
        let total = names.iter().map(|n| report.sobol_total.get(n).cloned().unwrap_or_default()).collect();
        let (loo_max, loo_max_t) = report
            .loo_error
            .iter()
            .zip(&report.t)
            .filter(|(e, _)| e.is_finite())
            .fold((f64::NAN, f64::NAN), |(m, mt), (&e, &t)| if !(e <= m) { (e, t) } else { (m, mt) });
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
        };
        Ok(Fitted { report, fft, summary, output, names, first, total })
    }

    pub fn draw_heatmap<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, dpr: f64) -> Result<()> {
        let r = &self.report;
        let label = output_label(self.output);
        charts::heatmap::draw(
            area,
            &charts::heatmap::Heatmap {
                t: &r.t,
                edges: &r.pdf.edges,
                density: &r.pdf.density,
                deterministic: Some(&r.deterministic),
                clipped: r.pdf.clipped,
                samples: r.pdf.samples,
                label: &label,
                unit: &r.unit,
                style: style(dpr),
            },
        )
        .map_err(|m| Error::new("pdf-heatmap", m))
    }

    pub fn draw_series<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, dpr: f64) -> Result<()> {
        let r = &self.report;
        let label = output_label(self.output);
        charts::series::draw(
            area,
            &charts::series::SeriesChart {
                t: &r.t,
                deterministic: &r.deterministic,
                mean: Some(&r.mean),
                std: Some(&r.std),
                label: &label,
                unit: &r.unit,
                style: style(dpr),
            },
        )
        .map_err(|m| Error::new("time-series", m))
    }

    pub fn draw_fft<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, dpr: f64) -> Result<()> {
        let f = &self.fft;
        let peaks: Vec<(f64, f64)> = f.peaks.iter().map(|p| (p.f, p.amplitude)).collect();
        let st = f.stochastic.as_ref();
        charts::spectrum::draw(
            area,
            &charts::spectrum::SpectrumChart {
                freq: &f.freq,
                deterministic: &f.amplitude,
                mean: st.map(|s| s.mean.as_slice()),
                p05: st.map(|s| s.p05.as_slice()),
                p95: st.map(|s| s.p95.as_slice()),
                peaks: &peaks,
                label: &f.series,
                unit: &f.unit,
                f_max: Some(F_MAX_HZ),
                style: style(dpr),
            },
        )
        .map_err(|m| Error::new("fft-plot", m))
    }

    pub fn draw_sobol<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, dpr: f64) -> Result<()> {
        charts::sobol::draw(
            area,
            &charts::sobol::SobolChart { t: &self.report.t, names: &self.names, first: &self.first, total: &self.total, style: style(dpr) },
        )
        .map_err(|m| Error::new("sobol-plot", m))
    }

    pub fn draw_loo<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, dpr: f64, threshold: f64) -> Result<()> {
        let threshold = if threshold.is_finite() && threshold > 0.0 { threshold } else { study::LOO_WARNING };
        charts::loo::draw(
            area,
            &charts::loo::LooChart { t: &self.report.t, loo: &self.report.loo_error, threshold, style: style(dpr) },
        )
        .map_err(|m| Error::new("loo-plot", m))
    }

    pub fn stats_csv(&self) -> String {
        let r = &self.report;
        let mut s = String::from("t,deterministic,mean,std,p05,p50,p95,loo_error");
        for n in &self.names {
            s.push_str(&format!(",sobol_first_{n}"));
        }
        for n in &self.names {
            s.push_str(&format!(",sobol_total_{n}"));
        }
        s.push('\n');
        let at = |v: &[f64], k: usize| v.get(k).map_or(String::new(), |x| format!("{x}"));
        for k in 0..r.t.len() {
            let mut row = vec![
                at(&r.t, k),
                at(&r.deterministic, k),
                at(&r.mean, k),
                at(&r.std, k),
                at(&r.quantiles.p05, k),
                at(&r.quantiles.p50, k),
                at(&r.quantiles.p95, k),
                at(&r.loo_error, k),
            ];
            row.extend(self.first.iter().map(|v| at(v, k)));
            row.extend(self.total.iter().map(|v| at(v, k)));
            s.push_str(&row.join(","));
            s.push('\n');
        }
        s
    }

    pub fn heatmap_csv(&self) -> String {
        let r = &self.report;
        let e = &r.pdf.edges;
        let mut s = String::from("t");
        for b in 0..e.len().saturating_sub(1) {
            s.push_str(&format!(",[{}..{})", e[b], e[b + 1]));
        }
        s.push('\n');
        for (k, row) in r.pdf.density.iter().enumerate() {
            s.push_str(&format!("{}", r.t.get(k).copied().unwrap_or(f64::NAN)));
            for d in row {
                s.push_str(&format!(",{d}"));
            }
            s.push('\n');
        }
        s
    }
}

// ------------------------------------------------------------------ provisional

/// The empirical histogram of the collocation runs received so far (labelled
/// provisional): a first picture long before the fit. Returns the runs shown.
pub fn draw_provisional<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    dpr: f64,
    config: &StudyConfig,
    output: Output,
    det: Option<&Trajectory>,
    points: &[Option<Trajectory>],
) -> Result<usize> {
    let got: Vec<&Trajectory> = points.iter().flatten().collect();
    let rows: Vec<&[f64]> = if got.is_empty() { det.into_iter().map(|d| d.get(output)).collect() } else { got.iter().map(|t| t.get(output)).collect() };
    let Some(first) = rows.first() else { return Ok(0) };
    let n_t = first.len();
    if rows.iter().any(|r| r.len() != n_t) {
        return Err(Error::new("points", "trajectories of different lengths"));
    }
    let y = DMatrix::from_fn(rows.len(), n_t, |i, k| rows[i][k]);
    let opts = PdfOptions { bins: config.bins, samples: config.samples, range: config.range.map(|[a, b]| (a, b)), seed: config.seed };
    let pdf = empirical_pdf(&y, &opts)?;
    let t: Vec<f64> = det.map(|d| d.t.clone()).or_else(|| got.first().map(|g| g.t.clone())).unwrap_or_default();
    let label = format!("{} (provisional: {} runs)", output_label(output), got.len());
    charts::heatmap::draw(
        area,
        &charts::heatmap::Heatmap {
            t: &t,
            edges: &pdf.edges,
            density: &pdf.density,
            deterministic: det.map(|d| d.get(output)),
            clipped: pdf.clipped,
            samples: pdf.samples_total,
            label: &label,
            unit: output.unit(),
            style: style(dpr),
        },
    )
    .map_err(|m| Error::new("pdf-heatmap", m))?;
    Ok(got.len().max(usize::from(det.is_some() && got.is_empty())))
}

// ------------------------------------------------------------------ Monte Carlo

/// Direct simulation `k` of a Monte Carlo check of `runs` samples (the
/// study's seeded points, so every worker computes the same ζ).
pub fn run_mc_sample(plan: &StudyPlan, points: &[Vec<f64>], k: usize) -> Result<Trajectory> {
    let zeta = points.get(k).ok_or_else(|| Error::new("runs", format!("sample {k} is beyond the {} runs", points.len())))?;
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
    runs: Vec<Option<Trajectory>>,
    report: Option<study::McReport>,
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> Option<f64> {
    finite(a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max))
}

fn max_of(a: &[f64]) -> Option<f64> {
    finite(a.iter().copied().filter(|x| x.is_finite()).fold(f64::NEG_INFINITY, f64::max))
}

impl McData {
    pub fn new(plan: &StudyPlan, n: usize) -> Result<McData> {
        let points = study::mc_points(plan, n)?;
        Ok(McData { runs: vec![None; points.len()], points, report: None })
    }

    pub fn add(&mut self, k: usize, tr: Trajectory) -> Result<()> {
        let n = self.runs.len();
        let slot = self.runs.get_mut(k).ok_or_else(|| Error::new("runs", format!("sample {k} is beyond the {n} runs")))?;
        *slot = Some(tr);
        Ok(())
    }

    pub fn finish(&mut self, plan: &StudyPlan, pce_runs: &[Trajectory], fitted: &Fitted) -> Result<McComparison> {
        let missing = self.runs.iter().filter(|r| r.is_none()).count();
        if missing > 0 {
            return Err(Error::new("runs", format!("{missing} of {} Monte Carlo runs have not arrived", self.runs.len())));
        }
        let runs: Vec<Trajectory> = self.runs.iter().flatten().cloned().collect();
        let edges = fitted.report.pdf.edges.first().zip(fitted.report.pdf.edges.last()).map(|(&a, &b)| (a, b));
        let rep = study::compare_mc(plan, pce_runs, &self.points, &runs, Some(fitted.output.id()), edges)?;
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
        self.report = Some(rep);
        Ok(cmp)
    }

    pub fn report(&self) -> Option<&study::McReport> {
        self.report.as_ref()
    }

    /// The surrogate's mean and 5–95 % band against the Monte Carlo mean and 5–95 % band.
    pub fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, dpr: f64, fitted: &Fitted) -> Result<()> {
        let rep = self.report.as_ref().ok_or_else(|| Error::new("runs", "the Monte Carlo check has not finished"))?;
        draw_mc(area, dpr, fitted, rep).map_err(|m| Error::new("mc-plot", m))
    }
}

fn draw_mc<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, dpr: f64, fitted: &Fitted, mc: &study::McReport) -> std::result::Result<(), String> {
    let k = if dpr.is_finite() && dpr > 0.0 { dpr.clamp(0.25, 8.0) } else { 1.0 };
    let px = |x: f64| (x * k).round().max(1.0) as u32;
    let r = &fitted.report;
    let t = &r.t;
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    area.fill(&WHITE).map_err(e)?;
    if t.len() < 2 || mc.mean.len() != t.len() {
        return Ok(());
    }
    let all = r.quantiles.p05.iter().chain(&r.quantiles.p95).chain(&mc.quantiles.p05).chain(&mc.quantiles.p95).copied().filter(|x| x.is_finite());
    let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    let (lo, hi) = if lo < hi { (lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo)) } else if lo.is_finite() { (lo - 1.0, lo + 1.0) } else { (0.0, 1.0) };
    let unit = if r.unit.is_empty() || r.unit == "-" { String::new() } else { format!(" [{}]", r.unit) };
    let mut chart = ChartBuilder::on(area)
        .margin(px(10.0))
        .x_label_area_size(px(40.0))
        .y_label_area_size(px(70.0))
        .caption(format!("{}: surrogate vs {} direct runs", output_label(fitted.output), mc.runs), ("sans-serif", px(15.0)))
        .build_cartesian_2d(t[0]..t[t.len() - 1], lo..hi)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("t [s]")
        .y_desc(format!("{}{unit}", output_label(fitted.output)))
        .label_style(("sans-serif", px(12.0)))
        .axis_desc_style(("sans-serif", px(13.0)))
        .x_labels(9)
        .y_labels(6)
        .light_line_style(TRANSPARENT)
        .bold_line_style(charts::style::GRID)
        .draw()
        .map_err(e)?;
    let pce = charts::style::STOCHASTIC;
    let direct = charts::style::DETERMINISTIC;
    let w = px(1.6);
    let band: Vec<(f64, f64)> =
        t.iter().zip(&r.quantiles.p95).map(|(&a, &b)| (a, b)).chain(t.iter().zip(&r.quantiles.p05).rev().map(|(&a, &b)| (a, b))).collect();
    chart.draw_series(std::iter::once(Polygon::new(band, pce.mix(0.2)))).map_err(e)?;
    chart
        .draw_series(LineSeries::new(t.iter().zip(&r.mean).map(|(&a, &b)| (a, b)), pce.stroke_width(w)))
        .map_err(e)?
        .label("surrogate: mean, 5–95 % band")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], pce.stroke_width(w)));
    for q in [&mc.quantiles.p05, &mc.quantiles.p95] {
        chart.draw_series(LineSeries::new(t.iter().zip(q.iter()).map(|(&a, &b)| (a, b)), direct.stroke_width(px(1.0)))).map_err(e)?;
    }
    chart
        .draw_series(LineSeries::new(t.iter().zip(&mc.mean).map(|(&a, &b)| (a, b)), direct.stroke_width(w)))
        .map_err(e)?
        .label("direct runs: mean, 5 % and 95 %")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], direct.stroke_width(w)));
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(charts::style::GRID)
        .label_font(("sans-serif", px(12.0)))
        .position(SeriesLabelPosition::LowerRight)
        .draw()
        .map_err(e)?;
    area.present().map_err(e)?;
    Ok(())
}
