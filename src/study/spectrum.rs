//! The spectra of a study (docs/MODEL.md §13): the deterministic one with
//! its peaks, and the spread of the collocation trajectories' spectra.

use super::plan::{output_id, StudyPlan};
use crate::error::Result;
use crate::model::Trajectory;
use crate::signal::{amplitude_spectrum, band, find_peaks, Peak, Spectrum, Window};
use crate::study::config::FftConfig;
use serde::Serialize;

#[derive(Debug, Clone, Serialize)]
pub struct PeakReport {
    pub f: f64,
    pub amplitude: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct StochasticSpectrum {
    pub mean: Vec<f64>,
    pub p05: Vec<f64>,
    pub p95: Vec<f64>,
}

/// `wheelrail fft` output (docs/MODEL.md §15).
#[derive(Debug, Clone, Serialize)]
pub struct FftReport {
    pub series: String,
    pub unit: String,
    pub t0: f64,
    pub t1: f64,
    pub window: String,
    pub freq: Vec<f64>,
    pub amplitude: Vec<f64>,
    pub peaks: Vec<PeakReport>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stochastic: Option<StochasticSpectrum>,
}

fn spectrum_of(traj: &Trajectory, fft: &FftConfig) -> Result<Spectrum> {
    let output = output_id(&fft.series, "series")?;
    let window: Window = fft.taper()?;
    let (t0, t1) = fft.window(traj.t.last().copied().unwrap_or(0.0));
    amplitude_spectrum(&traj.t, traj.get(output), t0, t1, window)
}

/// The spectrum of the deterministic run and, given runs, their band.
pub fn fft_report(
    fft: &FftConfig,
    deterministic: &Trajectory,
    runs: Option<&[Trajectory]>,
) -> Result<FftReport> {
    let det = spectrum_of(deterministic, fft)?;
    let peaks = find_peaks(&det, fft.peaks)
        .into_iter()
        .map(|Peak { f, amplitude }| PeakReport { f, amplitude })
        .collect();
    let stochastic = match runs {
        Some(runs) if !runs.is_empty() => {
            let spectra = runs
                .iter()
                .map(|r| spectrum_of(r, fft))
                .collect::<Result<Vec<_>>>()?;
            let b = band(&spectra)?;
            Some(StochasticSpectrum {
                mean: b.mean,
                p05: b.p05,
                p95: b.p95,
            })
        }
        _ => None,
    };
    let unit = output_id(&fft.series, "series")?.unit().to_string();
    let (t0, t1) = fft.window(deterministic.t.last().copied().unwrap_or(0.0));
    Ok(FftReport {
        series: fft.series.clone(),
        unit,
        t0,
        t1,
        window: fft.window.clone(),
        freq: det.freq,
        amplitude: det.amplitude,
        peaks,
        stochastic,
    })
}

/// The plan's FFT settings applied to its runs.
pub fn plan_fft(plan: &StudyPlan, deterministic: &Trajectory, runs: &[Trajectory]) -> Result<FftReport> {
    fft_report(&plan.config().fft, deterministic, Some(runs))
}
