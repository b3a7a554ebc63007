//! Chart data: exactly what the page's charts draw, nothing more, in a form
//! that crosses between threads cheaply. Built from a study's reports by
//! [`ChartData::from_reports`]; the page draws it on canvases, the CLI's
//! `wheelrail plot` on SVG, with the same `draw_*` methods.
//!
//! The fit runs in a worker (www/fit-worker.js) but drawing must stay on the
//! main thread (plotters-canvas measures text through the document). So the
//! worker's `Study` turns its report into a [`ChartData`] / [`McChart`] and
//! ships it as `{meta, data}`: `meta` a small JSON string (labels, units,
//! names, counts), `data` one Float64Array holding every number, transferred
//! without a copy. The main thread's `Charts` reads it back and draws.
//!
//! The numbers are written and read in one fixed order by [`ChartData::pack`]
//! and [`ChartData::unpack`] below (each vector as its length, then its
//! values), so the two sides cannot disagree as long as they are the same
//! build, which the page guarantees (one `pkg/`).

use plotters::coord::Shift;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use super::{AdaptiveReport, FftReport, PceReport};
use crate::charts;
use crate::error::{Error, Result};
use crate::model::Output;

mod heatmap;

/// Upper end of the spectrum's axis: the paper's lines (6.9, 33.3, 40 Hz) lie below 50 Hz.
const F_MAX_HZ: f64 = 100.0;

fn style(dpr: f64) -> charts::Style {
    charts::Style { scale: dpr }
}

/// μ_total for mu_total: the label the charts print.
pub fn output_label(o: Output) -> String {
    o.id().replace("mu_", "μ_")
}

fn bad(what: &str) -> Error {
    Error::new(
        "charts",
        format!("not chart data from the same engine build ({what})"),
    )
}

struct Writer(Vec<f64>);

impl Writer {
    fn vec(&mut self, v: &[f64]) {
        self.0.push(v.len() as f64);
        self.0.extend_from_slice(v);
    }
    fn rows(&mut self, rows: &[Vec<f64>]) {
        self.0.push(rows.len() as f64);
        for r in rows {
            self.vec(r);
        }
    }
}

struct Reader<'a> {
    data: &'a [f64],
    at: usize,
}

impl Reader<'_> {
    fn len(&mut self) -> Result<usize> {
        let n = *self.data.get(self.at).ok_or_else(|| bad("too short"))?;
        if !(n.is_finite() && n >= 0.0 && n.fract() == 0.0 && (n as usize) <= self.data.len()) {
            return Err(bad("bad length"));
        }
        self.at += 1;
        Ok(n as usize)
    }
    fn vec(&mut self) -> Result<Vec<f64>> {
        let n = self.len()?;
        let v = self
            .data
            .get(self.at..self.at + n)
            .ok_or_else(|| bad("too short"))?
            .to_vec();
        self.at += n;
        Ok(v)
    }
    fn rows(&mut self) -> Result<Vec<Vec<f64>>> {
        let n = self.len()?;
        (0..n).map(|_| self.vec()).collect()
    }
    fn end(&self) -> Result<()> {
        if self.at == self.data.len() {
            Ok(())
        } else {
            Err(bad("trailing numbers"))
        }
    }
}

/// The strings and counts of [`ChartData`].
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct ChartMeta {
    /// The output's label (μ_total for mu_total) and unit.
    pub label: String,
    pub unit: String,
    pub clipped: usize,
    pub samples: usize,
    /// Uncertain parameter ids, in the order of `first` and `total`.
    pub names: Vec<String>,
    pub fft_label: String,
    pub fft_unit: String,
    pub peaks: Vec<(f64, f64)>,
    pub fft_stochastic: bool,
    /// An adaptive study's target for the stated errors (`pdf_error`).
    #[serde(default)]
    pub target_error: Option<f64>,
    /// Every simulation an adaptive study used.
    #[serde(default)]
    pub runs: Option<usize>,
    /// The nominal run's stretches off the rail or nearly (F_n < 5 % of
    /// static), shaded on the time series and the heatmap.
    #[serde(default)]
    pub off_rail: Vec<[f64; 2]>,
    /// Why the Sobol chart's shaded times have no total index (adaptive).
    #[serde(default)]
    pub sobol_note: Option<String>,
    /// Where an adaptive study's Sobol indices come from: each estimator
    /// (`sobol_source`) with its count of times, in the order of the times.
    #[serde(default)]
    pub sobol_sources: Vec<(String, usize)>,
}

/// Everything the heatmap, time series, spectrum, Sobol and LOO charts draw.
#[derive(Clone, Debug, PartialEq)]
pub struct ChartData {
    pub meta: ChartMeta,
    pub t: Vec<f64>,
    pub deterministic: Vec<f64>,
    pub mean: Vec<f64>,
    pub std: Vec<f64>,
    pub loo: Vec<f64>,
    pub edges: Vec<f64>,
    /// `[t][bin]`.
    pub density: Vec<Vec<f64>>,
    pub first: Vec<Vec<f64>>,
    pub total: Vec<Vec<f64>>,
    pub freq: Vec<f64>,
    pub amplitude: Vec<f64>,
    /// The stochastic spectrum's mean, 5 % and 95 % (empty without uncertainty).
    pub fft_mean: Vec<f64>,
    pub fft_p05: Vec<f64>,
    pub fft_p95: Vec<f64>,
    /// An adaptive study's stated KS error per time (empty otherwise).
    pub pdf_error: Vec<f64>,
    /// An adaptive study's 95 % intervals of the Sobol indices,
    /// `[parameter][time]`, NaN where none (empty otherwise).
    pub first_lo: Vec<Vec<f64>>,
    pub first_hi: Vec<Vec<f64>>,
    pub total_lo: Vec<Vec<f64>>,
    pub total_hi: Vec<Vec<f64>>,
    /// Per time 1 where the total index is not available (adaptive; empty otherwise).
    pub total_missing: Vec<f64>,
}

impl ChartData {
    /// The numbers the five charts draw, taken from a study's reports.
    pub fn from_reports(output: Output, r: &PceReport, f: &FftReport) -> ChartData {
        let names: Vec<String> = r.sobol_first.keys().cloned().collect();
        let first = names.iter().map(|n| r.sobol_first[n].clone()).collect();
        let total = names
            .iter()
            .map(|n| r.sobol_total.get(n).cloned().unwrap_or_default())
            .collect();
        let st = f.stochastic.as_ref();
        ChartData {
            meta: ChartMeta {
                label: output_label(output),
                unit: r.unit.clone(),
                clipped: r.pdf.clipped,
                samples: r.pdf.samples,
                names,
                fft_label: f.series.clone(),
                fft_unit: f.unit.clone(),
                peaks: f.peaks.iter().map(|p| (p.f, p.amplitude)).collect(),
                fft_stochastic: st.is_some(),
                target_error: None,
                runs: None,
                off_rail: r.off_rail.clone(),
                sobol_note: None,
                sobol_sources: Vec::new(),
            },
            t: r.t.clone(),
            deterministic: r.deterministic.clone(),
            mean: r.mean.clone(),
            std: r.std.clone(),
            loo: r.loo_error.clone(),
            edges: r.pdf.edges.clone(),
            density: r.pdf.density.clone(),
            first,
            total,
            freq: f.freq.clone(),
            amplitude: f.amplitude.clone(),
            fft_mean: st.map(|s| s.mean.clone()).unwrap_or_default(),
            fft_p05: st.map(|s| s.p05.clone()).unwrap_or_default(),
            fft_p95: st.map(|s| s.p95.clone()).unwrap_or_default(),
            pdf_error: Vec::new(),
            first_lo: Vec::new(),
            first_hi: Vec::new(),
            total_lo: Vec::new(),
            total_hi: Vec::new(),
            total_missing: Vec::new(),
        }
    }

    /// The charts of an adaptive study (docs/adaptive.md): each time's PDF,
    /// statistics and Sobol indices from its own source (no Sobol index
    /// where it comes from direct runs: drawn as a gap), the paper's
    /// surrogate's LOO, the spectrum of the design's runs `f`, and the
    /// stated errors for the heatmap's marks.
    pub fn from_adaptive(output: Output, r: &AdaptiveReport, f: &FftReport) -> ChartData {
        let gaps = |v: &Vec<Option<f64>>| v.iter().map(|x| x.unwrap_or(f64::NAN)).collect();
        let pce = PceReport {
            t: r.t.clone(),
            output: r.output.clone(),
            unit: r.unit.clone(),
            deterministic: r.deterministic.clone(),
            mean: r.mean.clone(),
            std: r.std.clone(),
            quantiles: r.quantiles.clone(),
            sobol_first: r.sobol_first.iter().map(|(k, v)| (k.clone(), gaps(v))).collect(),
            sobol_total: r.sobol_total.iter().map(|(k, v)| (k.clone(), gaps(v))).collect(),
            loo_error: r.loo_error.clone(),
            pdf: r.pdf.clone(),
            collocation: r.collocation.clone(),
            contact_lost: r.contact_lost.clone(),
            off_rail: r.off_rail.clone(),
        };
        let mut c = ChartData::from_reports(output, &pce, f);
        c.meta.target_error = Some(r.target_error);
        c.meta.runs = Some(r.runs);
        c.pdf_error = r.pdf_error.clone();
        let end =
            |by_id: &std::collections::BTreeMap<String, Vec<Option<[f64; 2]>>>, e: usize| -> Vec<Vec<f64>> {
                c.meta
                    .names
                    .iter()
                    .map(|n| {
                        let row = by_id.get(n).map(Vec::as_slice).unwrap_or_default();
                        (0..r.t.len())
                            .map(|k| row.get(k).copied().flatten().map_or(f64::NAN, |i| i[e]))
                            .collect()
                    })
                    .collect()
            };
        c.first_lo = end(&r.sobol_first_ci, 0);
        c.first_hi = end(&r.sobol_first_ci, 1);
        c.total_lo = end(&r.sobol_total_ci, 0);
        c.total_hi = end(&r.sobol_total_ci, 1);
        c.total_missing = (0..r.t.len())
            .map(|k| f64::from(u8::from(r.sobol_note.get(k).copied().flatten().is_some())))
            .collect();
        if !c.total_missing.contains(&1.0) {
            c.total_missing.clear();
        }
        // every distinct reason, in the order of the times (one legend entry)
        let mut notes: Vec<&str> = Vec::new();
        for &n in r.sobol_note.iter().flatten() {
            if !notes.contains(&n) {
                notes.push(n);
            }
        }
        c.meta.sobol_note = (!notes.is_empty()).then(|| notes.join("; "));
        c.meta.sobol_sources = count_in_order(&r.sobol_source);
        c
    }

    /// The times whose stated error exceeds the target (empty when not adaptive).
    pub fn over_target(&self) -> Vec<bool> {
        match self.meta.target_error {
            Some(target) if self.pdf_error.len() == self.t.len() => {
                self.pdf_error.iter().map(|&e| e > target).collect()
            }
            _ => Vec::new(),
        }
    }

    /// `(meta JSON, numbers)`.
    pub fn pack(&self) -> (String, Vec<f64>) {
        let size = 16 * self.t.len() + self.density.iter().map(|r| r.len() + 1).sum::<usize>() + 64;
        let mut w = Writer(Vec::with_capacity(size));
        for v in [
            &self.t,
            &self.deterministic,
            &self.mean,
            &self.std,
            &self.loo,
            &self.edges,
        ] {
            w.vec(v);
        }
        w.rows(&self.density);
        w.rows(&self.first);
        w.rows(&self.total);
        for v in [
            &self.freq,
            &self.amplitude,
            &self.fft_mean,
            &self.fft_p05,
            &self.fft_p95,
            &self.pdf_error,
        ] {
            w.vec(v);
        }
        for rows in [&self.first_lo, &self.first_hi, &self.total_lo, &self.total_hi] {
            w.rows(rows);
        }
        w.vec(&self.total_missing);
        (serde_json::to_string(&self.meta).unwrap_or_default(), w.0)
    }

    pub fn unpack(meta: &str, data: &[f64]) -> Result<ChartData> {
        let meta: ChartMeta = serde_json::from_str(meta).map_err(|e| bad(&e.to_string()))?;
        let mut r = Reader { data, at: 0 };
        let c = ChartData {
            meta,
            t: r.vec()?,
            deterministic: r.vec()?,
            mean: r.vec()?,
            std: r.vec()?,
            loo: r.vec()?,
            edges: r.vec()?,
            density: r.rows()?,
            first: r.rows()?,
            total: r.rows()?,
            freq: r.vec()?,
            amplitude: r.vec()?,
            fft_mean: r.vec()?,
            fft_p05: r.vec()?,
            fft_p95: r.vec()?,
            pdf_error: r.vec()?,
            first_lo: r.rows()?,
            first_hi: r.rows()?,
            total_lo: r.rows()?,
            total_hi: r.rows()?,
            total_missing: r.vec()?,
        };
        r.end()?;
        let n = c.t.len();
        if [&c.deterministic, &c.mean, &c.std, &c.loo]
            .iter()
            .any(|v| v.len() != n)
            || c.density.len() != n
            || c.first.len() != c.meta.names.len()
            || c.total.len() != c.meta.names.len()
            || !(c.pdf_error.is_empty() || c.pdf_error.len() == n)
        {
            return Err(bad("inconsistent lengths"));
        }
        Ok(c)
    }

    /// The heatmap as the page's canvas draws it (cells blitted as one image).
    /// The time-indexed parts over the samples with t0 <= t <= t1 (the
    /// spectrum stays whole): a zoomed heatmap or series.
    pub fn window(&self, t0: f64, t1: f64) -> Result<ChartData> {
        let start = self.t.partition_point(|&t| t < t0);
        let end = self.t.partition_point(|&t| t <= t1);
        if !(t0.is_finite() && t1.is_finite()) || end <= start {
            return Err(Error::new(
                "window",
                format!("[{t0}, {t1}] s holds no sample time"),
            ));
        }
        let cut = |v: &[f64]| {
            if v.len() == self.t.len() {
                v[start..end].to_vec()
            } else {
                v.to_vec()
            }
        };
        Ok(ChartData {
            meta: self.meta.clone(),
            t: cut(&self.t),
            deterministic: cut(&self.deterministic),
            mean: cut(&self.mean),
            std: cut(&self.std),
            loo: cut(&self.loo),
            edges: self.edges.clone(),
            density: self.density[start..end].to_vec(),
            first: self.first.iter().map(|r| cut(r)).collect(),
            total: self.total.iter().map(|r| cut(r)).collect(),
            pdf_error: cut(&self.pdf_error),
            first_lo: self.first_lo.iter().map(|r| cut(r)).collect(),
            first_hi: self.first_hi.iter().map(|r| cut(r)).collect(),
            total_lo: self.total_lo.iter().map(|r| cut(r)).collect(),
            total_hi: self.total_hi.iter().map(|r| cut(r)).collect(),
            total_missing: cut(&self.total_missing),
            ..self.clone()
        })
    }

    pub fn draw_heatmap<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, dpr: f64) -> Result<()> {
        self.draw_heatmap_cells(area, dpr, true)
    }

    /// The heatmap, its cells as one image (`cells_as_image`, for a backend
    /// whose blit is one call) or as rectangles (SVG).
    pub fn draw_heatmap_cells<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        dpr: f64,
        cells_as_image: bool,
    ) -> Result<()> {
        charts::heatmap::draw(
            area,
            &charts::heatmap::Heatmap {
                t: &self.t,
                edges: &self.edges,
                density: &self.density,
                deterministic: Some(&self.deterministic),
                clipped: self.meta.clipped,
                samples: self.meta.samples,
                label: &self.meta.label,
                unit: &self.meta.unit,
                style: style(dpr),
                cells_as_image,
                over_target: &self.over_target(),
                off_rail: &self.meta.off_rail,
            },
        )
        .map_err(|m| Error::new("pdf-heatmap", m))
    }

    pub fn draw_series<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, dpr: f64) -> Result<()> {
        charts::series::draw(
            area,
            &charts::series::SeriesChart {
                t: &self.t,
                deterministic: &self.deterministic,
                mean: Some(&self.mean),
                std: Some(&self.std),
                label: &self.meta.label,
                unit: &self.meta.unit,
                reference: None,
                off_rail: &self.meta.off_rail,
                style: style(dpr),
            },
        )
        .map_err(|m| Error::new("time-series", m))
    }

    pub fn draw_fft<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, dpr: f64) -> Result<()> {
        let st = self.meta.fft_stochastic;
        charts::spectrum::draw(
            area,
            &charts::spectrum::SpectrumChart {
                freq: &self.freq,
                deterministic: &self.amplitude,
                mean: st.then_some(self.fft_mean.as_slice()),
                p05: st.then_some(self.fft_p05.as_slice()),
                p95: st.then_some(self.fft_p95.as_slice()),
                peaks: &self.meta.peaks,
                label: &self.meta.fft_label,
                unit: &self.meta.fft_unit,
                f_max: Some(F_MAX_HZ),
                style: style(dpr),
            },
        )
        .map_err(|m| Error::new("fft-plot", m))
    }

    pub fn draw_sobol<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, dpr: f64) -> Result<()> {
        let missing: Vec<bool> = self.total_missing.iter().map(|&m| m > 0.0).collect();
        charts::sobol::draw_with(
            area,
            &charts::sobol::SobolChart {
                t: &self.t,
                names: &self.meta.names,
                first: &self.first,
                total: &self.total,
                style: style(dpr),
            },
            &charts::sobol::SobolIntervals {
                first_lo: &self.first_lo,
                first_hi: &self.first_hi,
                total_lo: &self.total_lo,
                total_hi: &self.total_hi,
                missing_total: &missing,
                missing_note: self.meta.sobol_note.as_deref(),
            },
        )
        .map_err(|m| Error::new("sobol-plot", m))
    }

    pub fn draw_loo<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        dpr: f64,
        threshold: f64,
    ) -> Result<()> {
        let threshold = if threshold.is_finite() && threshold > 0.0 {
            threshold
        } else {
            crate::study::LOO_WARNING
        };
        charts::loo::draw(
            area,
            &charts::loo::LooChart {
                t: &self.t,
                loo: &self.loo,
                threshold,
                style: style(dpr),
            },
        )
        .map_err(|m| Error::new("loo-plot", m))
    }
}

/// What the Monte Carlo chart draws: the surrogate's mean and 5–95 % band
/// against the direct runs' mean, 5 % and 95 %.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct McMeta {
    pub label: String,
    pub unit: String,
    pub runs: usize,
}

#[derive(Clone, Debug, PartialEq)]
pub struct McChart {
    pub meta: McMeta,
    pub t: Vec<f64>,
    pub mean: Vec<f64>,
    pub p05: Vec<f64>,
    pub p95: Vec<f64>,
    pub mc_mean: Vec<f64>,
    pub mc_p05: Vec<f64>,
    pub mc_p95: Vec<f64>,
}

impl McChart {
    pub fn pack(&self) -> (String, Vec<f64>) {
        let mut w = Writer(Vec::with_capacity(7 * (self.t.len() + 1)));
        for v in [
            &self.t,
            &self.mean,
            &self.p05,
            &self.p95,
            &self.mc_mean,
            &self.mc_p05,
            &self.mc_p95,
        ] {
            w.vec(v);
        }
        (serde_json::to_string(&self.meta).unwrap_or_default(), w.0)
    }

    pub fn unpack(meta: &str, data: &[f64]) -> Result<McChart> {
        let meta: McMeta = serde_json::from_str(meta).map_err(|e| bad(&e.to_string()))?;
        let mut r = Reader { data, at: 0 };
        let c = McChart {
            meta,
            t: r.vec()?,
            mean: r.vec()?,
            p05: r.vec()?,
            p95: r.vec()?,
            mc_mean: r.vec()?,
            mc_p05: r.vec()?,
            mc_p95: r.vec()?,
        };
        r.end()?;
        Ok(c)
    }

    pub fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, dpr: f64) -> Result<()> {
        draw_mc(area, dpr, self).map_err(|m| Error::new("mc-plot", m))
    }
}

fn draw_mc<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    dpr: f64,
    c: &McChart,
) -> std::result::Result<(), String> {
    let k = if dpr.is_finite() && dpr > 0.0 {
        dpr.clamp(0.25, 8.0)
    } else {
        1.0
    };
    let px = |x: f64| (x * k).round().max(1.0) as u32;
    let t = &c.t;
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    area.fill(&WHITE).map_err(e)?;
    if t.len() < 2
        || [&c.mean, &c.p05, &c.p95, &c.mc_mean, &c.mc_p05, &c.mc_p95]
            .iter()
            .any(|v| v.len() != t.len())
    {
        return Ok(());
    }
    let all = c
        .p05
        .iter()
        .chain(&c.p95)
        .chain(&c.mc_p05)
        .chain(&c.mc_p95)
        .copied()
        .filter(|x| x.is_finite());
    let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    let (lo, hi) = if lo < hi {
        (lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo))
    } else if lo.is_finite() {
        (lo - 1.0, lo + 1.0)
    } else {
        (0.0, 1.0)
    };
    let unit = if c.meta.unit.is_empty() || c.meta.unit == "-" {
        String::new()
    } else {
        format!(" [{}]", c.meta.unit)
    };
    let mut chart = ChartBuilder::on(area)
        .margin(px(10.0))
        .x_label_area_size(px(40.0))
        .y_label_area_size(px(70.0))
        .caption(
            format!("{}: surrogate vs {} direct runs", c.meta.label, c.meta.runs),
            ("sans-serif", px(15.0)),
        )
        .build_cartesian_2d(t[0]..t[t.len() - 1], lo..hi)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("t [s]")
        .y_desc(format!("{}{unit}", c.meta.label))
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
    let band: Vec<(f64, f64)> = t
        .iter()
        .zip(&c.p95)
        .map(|(&a, &b)| (a, b))
        .chain(t.iter().zip(&c.p05).rev().map(|(&a, &b)| (a, b)))
        .collect();
    chart
        .draw_series(std::iter::once(Polygon::new(band, pce.mix(0.2))))
        .map_err(e)?;
    chart
        .draw_series(LineSeries::new(
            t.iter().zip(&c.mean).map(|(&a, &b)| (a, b)),
            pce.stroke_width(w),
        ))
        .map_err(e)?
        .label("surrogate: mean, 5–95 % band")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], pce.stroke_width(w)));
    for q in [&c.mc_p05, &c.mc_p95] {
        chart
            .draw_series(LineSeries::new(
                t.iter().zip(q.iter()).map(|(&a, &b)| (a, b)),
                direct.stroke_width(px(1.0)),
            ))
            .map_err(e)?;
    }
    chart
        .draw_series(LineSeries::new(
            t.iter().zip(&c.mc_mean).map(|(&a, &b)| (a, b)),
            direct.stroke_width(w),
        ))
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

/// Each distinct value with its count, in the order of first appearance.
fn count_in_order(values: &[&str]) -> Vec<(String, usize)> {
    let mut out: Vec<(String, usize)> = Vec::new();
    for &v in values {
        match out.iter_mut().find(|(k, _)| k == v) {
            Some((_, n)) => *n += 1,
            None => out.push((v.to_string(), 1)),
        }
    }
    out
}
