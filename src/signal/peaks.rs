//! Peak picking on an amplitude spectrum.

use serde::{Deserialize, Serialize};

use super::Spectrum;

/// Half-width, in bins, of the neighbourhood a peak must dominate. Hann's
/// main lobe spans ±2 bins, so this keeps one peak per spectral line; the
/// rectangular window's narrower lobe loses nothing by it.
const NEIGHBOURHOOD: usize = 2;

/// Neighbours below this fraction of the peak bin mean the line sits on the bin.
const ON_BIN: f64 = 1e-6;

/// A spectral line: its frequency in Hz and amplitude in the series' unit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Peak {
    pub f: f64,
    pub amplitude: f64,
}

/// The `k` highest peaks of `spectrum`, highest first.
///
/// A peak is a bin `i >= 1` (DC is never a peak, and neither is the last
/// bin, which has no right neighbour) that is strictly higher than the
/// `NEIGHBOURHOOD` bins before it and at least as high as those after it, and
/// above zero. Hence two peaks are at least three bins apart, and a flat top
/// of equal bins counts once (at its lowest frequency).
///
/// Frequency and amplitude are refined by fitting a parabola through the
/// logarithms of the peak bin and its two neighbours (Gaussian
/// interpolation): the offset is `p = ½(α − γ)/(α − 2β + γ)` bins with
/// `α, β, γ = ln A[i−1], ln A[i], ln A[i+1]`, and the amplitude
/// `exp(β − ¼(α − γ)p)`. For Hann this puts an off-bin line within a few
/// hundredths of a bin and ~1 % of its amplitude, instead of up to half a
/// bin and 15 % (scalloping). If a neighbour is below `1e-6` of the peak
/// (a rect-window line on a bin, whose neighbours hold rounding noise only)
/// the bin itself is reported.
pub fn find_peaks(spectrum: &Spectrum, k: usize) -> Vec<Peak> {
    let a = &spectrum.amplitude;
    let n = a.len().min(spectrum.freq.len());
    if n < 3 || k == 0 {
        return Vec::new();
    }
    let mut candidates: Vec<usize> = (1..n - 1)
        .filter(|&i| {
            // DC is never a peak, but bin 1 must still rise above it.
            let before = i.saturating_sub(NEIGHBOURHOOD);
            let after = (i + NEIGHBOURHOOD).min(n - 1);
            a[i] > 0.0
                && a[i].is_finite()
                && a[before..i].iter().all(|&v| a[i] > v)
                && a[i + 1..=after].iter().all(|&v| a[i] >= v)
        })
        .collect();
    candidates.sort_by(|&i, &j| a[j].total_cmp(&a[i]).then(i.cmp(&j)));
    candidates.truncate(k);
    candidates.into_iter().map(|i| refine(spectrum, i)).collect()
}

/// Gaussian (log-parabolic) interpolation around bin `i`.
fn refine(spectrum: &Spectrum, i: usize) -> Peak {
    let a = &spectrum.amplitude;
    let f = &spectrum.freq;
    let at_bin = Peak {
        f: f[i],
        amplitude: a[i],
    };
    let (left, mid, right) = (a[i - 1], a[i], a[i + 1]);
    // Rounding-noise neighbours would move the peak by noise; the line is on the bin.
    if left <= ON_BIN * mid || right <= ON_BIN * mid {
        return at_bin;
    }
    let (alpha, beta, gamma) = (left.ln(), mid.ln(), right.ln());
    let curvature = alpha - 2.0 * beta + gamma;
    if curvature >= 0.0 || !curvature.is_finite() {
        return at_bin;
    }
    // |p| <= 1/2 for a strict maximum; clamp guards the ties the rule allows.
    let p = (0.5 * (alpha - gamma) / curvature).clamp(-0.5, 0.5);
    let df = f[i + 1] - f[i];
    Peak {
        f: f[i] + p * df,
        amplitude: (beta - 0.25 * (alpha - gamma) * p).exp(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::signal::{amplitude_spectrum, Window};
    use std::f64::consts::PI;

    fn paper_case() -> (Vec<f64>, Vec<f64>) {
        let t: Vec<f64> = (0..=2100).map(|i| i as f64 / 525.0).collect();
        let x = t
            .iter()
            .map(|&t| {
                2e-6 * (2.0 * PI * 40.0 * t).sin()
                    + 1e-6 * (2.0 * PI * 100.0 / 3.0 * t + 0.4).sin()
                    + 5e-7 * (2.0 * PI * 6.9 * t + 1.1).sin()
                    - 5.6e-7
            })
            .collect();
        (t, x)
    }

    #[test]
    fn hann_peaks_recover_frequency_and_amplitude_of_the_paper_lines() {
        let (t, x) = paper_case();
        let s = amplitude_spectrum(&t, &x, 1.7, 4.0, Window::Hann).unwrap();
        let df = s.freq[1];
        let peaks = find_peaks(&s, 3);
        assert_eq!(peaks.len(), 3);
        let expected = [(40.0, 2e-6), (100.0 / 3.0, 1e-6), (6.9, 5e-7)];
        for (p, &(f, a)) in peaks.iter().zip(&expected) {
            // Interpolation does far better than the one-bin (0.43 Hz) grid.
            assert!((p.f - f).abs() < 0.1 * df, "{} Hz vs {f} Hz (bin {df})", p.f);
            assert!(
                (p.amplitude / a - 1.0).abs() < 0.03,
                "{f} Hz: {} vs {a}",
                p.amplitude
            );
        }
    }

    #[test]
    fn rect_line_on_a_bin_is_reported_on_the_bin() {
        let t: Vec<f64> = (0..512).map(|i| i as f64 / 512.0).collect();
        let x: Vec<f64> = t.iter().map(|&t| 3.0 * (2.0 * PI * 40.0 * t).cos()).collect();
        let s = amplitude_spectrum(&t, &x, 0.0, t[511], Window::Rect).unwrap();
        let peaks = find_peaks(&s, 5);
        assert!((peaks[0].f - 40.0).abs() < 1e-12);
        assert!((peaks[0].amplitude - 3.0).abs() < 1e-12);
    }

    #[test]
    fn one_peak_per_line_and_highest_first() {
        // A Hann main lobe: bins 9, 10, 11 raised, 10 highest; a second line at 30.
        let mut amplitude = vec![0.01; 50];
        amplitude[9] = 0.5;
        amplitude[10] = 1.0;
        amplitude[11] = 0.6;
        amplitude[29] = 1.0;
        amplitude[30] = 2.0;
        amplitude[31] = 2.0; // flat top: counted once
        amplitude[32] = 1.0;
        amplitude[0] = 10.0; // DC is never a peak
        let s = Spectrum {
            freq: (0..50).map(f64::from).collect(),
            amplitude,
        };
        let peaks = find_peaks(&s, 10);
        assert_eq!(peaks.len(), 2, "{peaks:?}");
        assert!(
            peaks[0].amplitude >= 2.0 && (peaks[0].f - 30.5).abs() < 1e-12,
            "{peaks:?}"
        );
        assert!((peaks[1].f - 10.0).abs() < 0.5, "{peaks:?}");
        assert_eq!(find_peaks(&s, 1).len(), 1);
        assert!(find_peaks(&s, 0).is_empty());
    }

    #[test]
    fn degenerate_spectra_have_no_peaks() {
        let flat = Spectrum {
            freq: vec![0.0, 1.0, 2.0, 3.0],
            amplitude: vec![1.0; 4],
        };
        assert!(find_peaks(&flat, 3).is_empty());
        let zero = Spectrum {
            freq: vec![0.0, 1.0, 2.0],
            amplitude: vec![0.0; 3],
        };
        assert!(find_peaks(&zero, 3).is_empty());
        let empty = Spectrum {
            freq: vec![],
            amplitude: vec![],
        };
        assert!(find_peaks(&empty, 3).is_empty());
    }
}
