//! One-sided amplitude spectrum of a uniformly sampled series over a window.

use rustfft::{num_complex::Complex, FftPlannerScalar};
use serde::{Deserialize, Serialize};

use super::Window;
use crate::error::{Error, Result};

/// Fewest samples a window may hold: below this the spectrum has only a
/// handful of bins and no peak can be told from its neighbours.
pub const MIN_WINDOW_SAMPLES: usize = 8;

/// Relative tolerance on the sampling step: the solver's output times are
/// `i / fs` in floating point, so steps differ by rounding only; anything
/// larger means the series was not resampled and the FFT would be wrong.
const STEP_TOLERANCE: f64 = 1e-6;

/// A one-sided amplitude spectrum: `amplitude[k]` at `freq[k] = k · fs / n`
/// for `k = 0 ..= n/2`, in the unit of the series (a sine of amplitude `A`
/// on a bin reads `A`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Spectrum {
    /// Frequencies in Hz, from 0 (DC) to the Nyquist frequency (or just below it for odd n).
    pub freq: Vec<f64>,
    /// One-sided amplitude in the unit of the series.
    pub amplitude: Vec<f64>,
}

/// The amplitude spectrum of `x(t)` over the samples with `t0 <= t <= t1`.
///
/// The mean of the window is removed first (so DC reads ~0 and does not
/// leak onto the low-frequency wheel line), then the taper is applied and
/// the result is divided by the window's coherent gain `Σw / n`, so a sine
/// of amplitude `A` at a bin frequency reads `A` for either window. Bins
/// strictly between DC and Nyquist are doubled (one-sided); DC and Nyquist
/// are not. No zero padding: the bin width is `fs / n`.
///
/// Refusals name `series` (length or non-finite values), `t` (too short,
/// not increasing, not uniformly sampled), `t0`/`t1` (not finite, not
/// ordered, outside the data) and `window` (fewer than
/// [`MIN_WINDOW_SAMPLES`] samples inside `[t0, t1]`).
pub fn amplitude_spectrum(t: &[f64], x: &[f64], t0: f64, t1: f64, window: Window) -> Result<Spectrum> {
    let (start, end) = select_window(t, x, t0, t1)?;
    let times = &t[start..end];
    let segment = &x[start..end];
    let n = segment.len();
    let step = sampling_step(times)?;

    let mean = segment.iter().sum::<f64>() / n as f64;
    let taper = window.coefficients(n);
    let coherent_gain = taper.iter().sum::<f64>() / n as f64;
    let mut buffer: Vec<Complex<f64>> = segment
        .iter()
        .zip(&taper)
        .map(|(&v, &w)| Complex::new((v - mean) * w, 0.0))
        .collect();

    // One plan per call: the windows of all collocation trajectories have
    // the same length, but planning is cheap next to simulating them. The
    // scalar planner: rustfft's default picks AVX/SSE code at run time, whose
    // other order of operations rounds differently from the wasm build's
    // scalar code, and the page and the CLI must agree bit for bit.
    FftPlannerScalar::new().plan_fft_forward(n).process(&mut buffer);

    let half = n / 2;
    let scale = 1.0 / (n as f64 * coherent_gain);
    let df = 1.0 / (n as f64 * step);
    let freq = (0..=half).map(|k| k as f64 * df).collect();
    let amplitude = buffer[..=half]
        .iter()
        .enumerate()
        .map(|(k, c)| {
            // DC and (for even n) Nyquist have no mirror bin to fold in.
            let one_sided = if k == 0 || (n % 2 == 0 && k == half) {
                1.0
            } else {
                2.0
            };
            one_sided * c.norm() * scale
        })
        .collect();
    Ok(Spectrum { freq, amplitude })
}

/// Checks the inputs and returns the index range `start..end` of the samples
/// inside `[t0, t1]`.
fn select_window(t: &[f64], x: &[f64], t0: f64, t1: f64) -> Result<(usize, usize)> {
    if t.len() != x.len() {
        return Err(Error::new(
            "series",
            format!("{} values but {} sample times", x.len(), t.len()),
        ));
    }
    if t.len() < 2 {
        return Err(Error::new(
            "t",
            format!("{} sample(s); an FFT needs a sampled series", t.len()),
        ));
    }
    if let Some(i) = t.iter().position(|v| !v.is_finite()) {
        return Err(Error::new("t", format!("sample time {i} is {}", t[i])));
    }
    if let Some(i) = t.windows(2).position(|w| w[1] <= w[0]) {
        return Err(Error::new(
            "t",
            format!(
                "sample times must increase; t[{}] = {} follows {}",
                i + 1,
                t[i + 1],
                t[i]
            ),
        ));
    }
    if !t0.is_finite() {
        return Err(Error::new("t0", format!("{t0} is not a finite time")));
    }
    if !t1.is_finite() {
        return Err(Error::new("t1", format!("{t1} is not a finite time")));
    }
    if t0 >= t1 {
        return Err(Error::new(
            "t1",
            format!("{t1} s must be greater than t0 = {t0} s"),
        ));
    }
    let (first, last) = (t[0], t[t.len() - 1]);
    // Window ends that fall on a sample up to rounding still take it.
    let slack = STEP_TOLERANCE * (last - first) / (t.len() - 1) as f64;
    if t0 < first - slack || t0 > last {
        return Err(Error::new(
            "t0",
            format!("{t0} s is outside the data, which spans {first} to {last} s"),
        ));
    }
    if t1 > last + slack {
        return Err(Error::new(
            "t1",
            format!("{t1} s is outside the data, which spans {first} to {last} s"),
        ));
    }
    let start = t.partition_point(|&v| v < t0 - slack);
    let end = t.partition_point(|&v| v <= t1 + slack);
    let n = end.saturating_sub(start);
    if n < MIN_WINDOW_SAMPLES {
        return Err(Error::new(
            "window",
            format!("[{t0}, {t1}] s holds {n} samples; need at least {MIN_WINDOW_SAMPLES} (widen t0..t1)"),
        ));
    }
    if let Some(i) = x[start..end].iter().position(|v| !v.is_finite()) {
        return Err(Error::new(
            "series",
            format!("value at t = {} s is {}", t[start + i], x[start + i]),
        ));
    }
    Ok((start, end))
}

/// The common step of `times`, or a refusal if the steps differ by more
/// than rounding (the FFT assumes uniform sampling).
fn sampling_step(times: &[f64]) -> Result<f64> {
    let n = times.len();
    let step = (times[n - 1] - times[0]) / (n - 1) as f64;
    for w in times.windows(2) {
        let d = w[1] - w[0];
        if (d - step).abs() > STEP_TOLERANCE * step {
            return Err(Error::new(
                "t",
                format!(
                    "not uniformly sampled: step {d} s at t = {} s differs from the mean step {step} s; resample first",
                    w[0]
                ),
            ));
        }
    }
    Ok(step)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    const FS: f64 = 525.0;

    /// The default run's time grid: 0, 1/525, ..., 4 s.
    fn paper_times() -> Vec<f64> {
        (0..=2100).map(|i| i as f64 / FS).collect()
    }

    fn sines(t: &[f64], lines: &[(f64, f64)], offset: f64) -> Vec<f64> {
        t.iter()
            .map(|&t| {
                offset
                    + lines
                        .iter()
                        .map(|&(f, a)| a * (2.0 * PI * f * t).sin())
                        .sum::<f64>()
            })
            .collect()
    }

    fn bin_of(s: &Spectrum, f: f64) -> usize {
        let df = s.freq[1];
        (f / df).round() as usize
    }

    #[test]
    fn grid_is_one_sided_in_hz() {
        let t = paper_times();
        let x = sines(&t, &[(40.0, 1.0)], 0.0);
        let s = amplitude_spectrum(&t, &x, 1.7, 4.0, Window::Hann).unwrap();
        // 1.7 s is not on the 1/525 grid: the first sample is 893/525.
        let n = 2101 - 893;
        assert_eq!(s.freq.len(), n / 2 + 1);
        assert_eq!(s.amplitude.len(), s.freq.len());
        assert!((s.freq[1] - FS / n as f64).abs() < 1e-9);
        assert!((s.freq.last().unwrap() - FS / 2.0).abs() < 1e-9);
    }

    #[test]
    fn rect_reads_exact_amplitude_of_a_sine_on_a_bin() {
        // 512 samples at 512 Hz: bin k is exactly k Hz.
        let t: Vec<f64> = (0..512).map(|i| i as f64 / 512.0).collect();
        let x = sines(&t, &[(40.0, 2e-6)], 3.0);
        let s = amplitude_spectrum(&t, &x, 0.0, t[511], Window::Rect).unwrap();
        assert!((s.amplitude[40] - 2e-6).abs() < 1e-15, "{}", s.amplitude[40]);
        assert!(s.amplitude[0] < 1e-14, "mean removed: DC = {}", s.amplitude[0]);
        let leak: f64 = s
            .amplitude
            .iter()
            .enumerate()
            .filter(|&(k, _)| k != 40)
            .map(|(_, &a)| a)
            .fold(0.0, f64::max);
        assert!(leak < 1e-14, "no leakage on a bin: {leak}");
    }

    #[test]
    fn hann_reads_exact_amplitude_on_a_bin_with_coherent_gain() {
        let t: Vec<f64> = (0..512).map(|i| i as f64 / 512.0).collect();
        let x = sines(&t, &[(40.0, 2e-6), (100.0, 5e-7)], 0.0);
        let s = amplitude_spectrum(&t, &x, 0.0, t[511], Window::Hann).unwrap();
        assert!((s.amplitude[40] / 2e-6 - 1.0).abs() < 1e-9, "{}", s.amplitude[40]);
        assert!(
            (s.amplitude[100] / 5e-7 - 1.0).abs() < 1e-9,
            "{}",
            s.amplitude[100]
        );
    }

    #[test]
    fn paper_window_recovers_the_three_lines() {
        let t = paper_times();
        let lines = [(40.0, 2e-6), (100.0 / 3.0, 1e-6), (6.9, 5e-7)];
        let x = sines(&t, &lines, -5.6e-7);
        let s = amplitude_spectrum(&t, &x, 1.7, 4.0, Window::Hann).unwrap();
        for &(f, a) in &lines {
            let k = bin_of(&s, f);
            // The line's largest bin is the nearest one (off-bin lines lose
            // at most Hann's 1.42 dB scalloping, ~15 %).
            let best = (k - 1..=k + 1)
                .max_by(|&i, &j| s.amplitude[i].total_cmp(&s.amplitude[j]))
                .unwrap();
            assert!(
                (s.freq[best] - f).abs() <= s.freq[1],
                "line {f} Hz peaks at {} Hz",
                s.freq[best]
            );
            assert!(
                s.amplitude[best] > 0.84 * a && s.amplitude[best] < 1.01 * a,
                "{f} Hz: {} vs {a}",
                s.amplitude[best]
            );
        }
    }

    #[test]
    fn rect_satisfies_parseval() {
        // Deterministic pseudo-noise (an LCG) so the test is reproducible.
        let mut state: u64 = 12345;
        let mut noise = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for n in [1000usize, 1001] {
            let t: Vec<f64> = (0..n).map(|i| i as f64 * 0.002).collect();
            let x: Vec<f64> = (0..n).map(|_| 2.0 + noise()).collect();
            let mean = x.iter().sum::<f64>() / n as f64;
            let variance = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64;
            let s = amplitude_spectrum(&t, &x, 0.0, t[n - 1], Window::Rect).unwrap();
            let half = n / 2;
            // A bin's sine of amplitude A carries A²/2; DC and Nyquist carry A².
            let power: f64 = s
                .amplitude
                .iter()
                .enumerate()
                .map(|(k, a)| {
                    if k == 0 || (n % 2 == 0 && k == half) {
                        a * a
                    } else {
                        a * a / 2.0
                    }
                })
                .sum();
            assert!(
                (power / variance - 1.0).abs() < 1e-10,
                "n = {n}: {power} vs {variance}"
            );
        }
    }

    #[test]
    fn refusals_name_the_field() {
        let t = paper_times();
        let x = sines(&t, &[(40.0, 1.0)], 0.0);
        let field = |t0: f64, t1: f64| {
            amplitude_spectrum(&t, &x, t0, t1, Window::Hann)
                .unwrap_err()
                .field
        };
        assert_eq!(field(f64::NAN, 4.0), "t0");
        assert_eq!(field(1.0, f64::INFINITY), "t1");
        assert_eq!(field(3.0, 2.0), "t1");
        assert_eq!(field(2.0, 2.0), "t1");
        assert_eq!(field(-1.0, 2.0), "t0");
        assert_eq!(field(5.0, 6.0), "t0");
        assert_eq!(field(1.0, 4.5), "t1");
        assert_eq!(field(1.0, 1.01), "window");
        let err = amplitude_spectrum(&t, &x, 1.0, 1.01, Window::Hann).unwrap_err();
        assert!(err.message.contains("at least 8"), "{err}");
    }

    #[test]
    fn window_ends_on_samples_up_to_rounding_are_accepted() {
        let t = paper_times();
        let x = sines(&t, &[(40.0, 1.0)], 0.0);
        let s = amplitude_spectrum(&t, &x, 0.0, 4.0 + 1e-12, Window::Rect).unwrap();
        assert_eq!(s.freq.len(), 2101 / 2 + 1);
    }

    #[test]
    fn refuses_bad_series() {
        let t = paper_times();
        let mut x = sines(&t, &[(40.0, 1.0)], 0.0);
        assert_eq!(
            amplitude_spectrum(&t, &x[..10], 0.0, 1.0, Window::Hann)
                .unwrap_err()
                .field,
            "series"
        );
        x[1000] = f64::NAN;
        assert_eq!(
            amplitude_spectrum(&t, &x, 1.0, 3.0, Window::Hann)
                .unwrap_err()
                .field,
            "series"
        );
        // Outside the window a bad value does not matter.
        assert!(amplitude_spectrum(&t, &x, 2.0, 3.0, Window::Hann).is_ok());
    }

    #[test]
    fn refuses_non_uniform_sampling() {
        let mut t = paper_times();
        let x = sines(&t, &[(40.0, 1.0)], 0.0);
        t[1500] += 0.3 / FS;
        let err = amplitude_spectrum(&t, &x, 1.7, 4.0, Window::Hann).unwrap_err();
        assert_eq!(err.field, "t");
        assert!(err.message.contains("uniformly"), "{err}");
        t[1500] = t[1499];
        assert_eq!(
            amplitude_spectrum(&t, &x, 1.7, 4.0, Window::Hann)
                .unwrap_err()
                .field,
            "t"
        );
        assert_eq!(
            amplitude_spectrum(&[0.0], &[1.0], 0.0, 1.0, Window::Hann)
                .unwrap_err()
                .field,
            "t"
        );
    }
}
