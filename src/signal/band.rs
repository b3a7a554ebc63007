//! The stochastic spectrum: statistics over the spectra of many trajectories.

use serde::{Deserialize, Serialize};

use super::Spectrum;
use crate::error::{Error, Result};

/// Per-frequency statistics over a set of spectra on one frequency grid
/// (that of the spectra passed to [`band`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpectrumBand {
    pub mean: Vec<f64>,
    /// 5 % quantile.
    pub p05: Vec<f64>,
    /// 95 % quantile.
    pub p95: Vec<f64>,
}

/// Relative tolerance when comparing frequency grids: spectra of windows of
/// one length on one sampling rate agree to rounding.
const GRID_TOLERANCE: f64 = 1e-9;

/// Mean and 5/95 % quantiles, frequency by frequency, over `spectra`.
///
/// Quantiles interpolate linearly between order statistics (position
/// `q (m − 1)` among `m` sorted values, as numpy's default), so one spectrum
/// gives a zero-width band on it. All spectra must share the frequency grid
/// (same window length and sampling); otherwise the refusal names `spectra`.
pub fn band(spectra: &[Spectrum]) -> Result<SpectrumBand> {
    let Some(first) = spectra.first() else {
        return Err(Error::new("spectra", "no spectra to summarise"));
    };
    let n = first.freq.len();
    for (i, s) in spectra.iter().enumerate() {
        if s.amplitude.len() != s.freq.len() {
            return Err(Error::new(
                "spectra",
                format!(
                    "spectrum {i} has {} amplitudes for {} frequencies",
                    s.amplitude.len(),
                    s.freq.len()
                ),
            ));
        }
        if s.freq.len() != n {
            return Err(Error::new(
                "spectra",
                format!(
                    "spectrum {i} has {} frequencies, spectrum 0 has {n}; use one window for all",
                    s.freq.len()
                ),
            ));
        }
        let scale = first.freq.last().map_or(0.0, |f| f.abs());
        if let Some(k) = (0..n).find(|&k| (s.freq[k] - first.freq[k]).abs() > GRID_TOLERANCE * scale) {
            return Err(Error::new(
                "spectra",
                format!(
                    "spectrum {i} has frequency {} Hz where spectrum 0 has {} Hz; use one sampling and window for all",
                    s.freq[k], first.freq[k]
                ),
            ));
        }
        if let Some(k) = s.amplitude.iter().position(|a| !a.is_finite()) {
            return Err(Error::new(
                "spectra",
                format!(
                    "spectrum {i} has amplitude {} at {} Hz",
                    s.amplitude[k], s.freq[k]
                ),
            ));
        }
    }

    let m = spectra.len();
    let mut column = vec![0.0; m];
    let mut out = SpectrumBand {
        mean: Vec::with_capacity(n),
        p05: Vec::with_capacity(n),
        p95: Vec::with_capacity(n),
    };
    for k in 0..n {
        for (c, s) in column.iter_mut().zip(spectra) {
            *c = s.amplitude[k];
        }
        column.sort_by(f64::total_cmp);
        out.mean.push(column.iter().sum::<f64>() / m as f64);
        out.p05.push(quantile_sorted(&column, 0.05));
        out.p95.push(quantile_sorted(&column, 0.95));
    }
    Ok(out)
}

/// Linear-interpolation quantile of an ascending, non-empty slice.
fn quantile_sorted(sorted: &[f64], q: f64) -> f64 {
    let pos = q * (sorted.len() - 1) as f64;
    let lo = pos.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    let frac = pos - lo as f64;
    sorted[lo] + frac * (sorted[hi] - sorted[lo])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spectrum(amplitude: Vec<f64>) -> Spectrum {
        Spectrum {
            freq: (0..amplitude.len()).map(|k| k as f64 * 0.5).collect(),
            amplitude,
        }
    }

    #[test]
    fn band_of_identical_spectra_is_that_spectrum() {
        let s = spectrum(vec![0.0, 1e-6, 3e-6, 2e-7]);
        let b = band(&vec![s.clone(); 7]).unwrap();
        for v in [&b.mean, &b.p05, &b.p95] {
            for (x, y) in v.iter().zip(&s.amplitude) {
                assert!((x - y).abs() <= 1e-15 * y.abs().max(1e-300), "{x} vs {y}");
            }
        }
        assert_eq!(band(std::slice::from_ref(&s)).unwrap().p95, s.amplitude);
    }

    #[test]
    fn quantiles_interpolate_between_order_statistics() {
        // 21 spectra whose single bin holds 0, 1, ..., 20 (shuffled).
        let spectra: Vec<Spectrum> = (0..21).map(|i| spectrum(vec![((i * 8) % 21) as f64])).collect();
        let b = band(&spectra).unwrap();
        assert!((b.mean[0] - 10.0).abs() < 1e-12);
        assert!((b.p05[0] - 1.0).abs() < 1e-12);
        assert!((b.p95[0] - 19.0).abs() < 1e-12);
    }

    #[test]
    fn refuses_mismatched_grids_and_empty_input() {
        assert_eq!(band(&[]).unwrap_err().field, "spectra");
        let a = spectrum(vec![1.0, 2.0, 3.0]);
        let b = spectrum(vec![1.0, 2.0]);
        assert_eq!(band(&[a.clone(), b]).unwrap_err().field, "spectra");
        let mut c = a.clone();
        c.freq[2] = 1.1;
        let err = band(&[a.clone(), c]).unwrap_err();
        assert!(err.message.contains("frequency"), "{err}");
        let broken = Spectrum {
            freq: a.freq.clone(),
            amplitude: vec![1.0],
        };
        assert_eq!(band(&[broken]).unwrap_err().field, "spectra");
    }
}
