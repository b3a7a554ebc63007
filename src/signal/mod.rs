//! Signal processing: amplitude spectra and peaks (docs/MODEL.md §13).
//!
//! - [`amplitude_spectrum`]: one-sided amplitude spectrum of a uniformly
//!   sampled series over a time window, mean removed, windowed (Hann by
//!   default), in the series' own unit, frequency in Hz.
//! - [`find_peaks`]: the highest local maxima of a spectrum, with the peak
//!   frequency refined between bins.
//! - [`band`]: per-frequency mean and 5/95 % quantiles over many spectra
//!   (the stochastic spectrum of the collocation trajectories).

mod band;
mod fft;
mod peaks;
mod window;

pub use band::{band, SpectrumBand};
pub use fft::{amplitude_spectrum, Spectrum, MIN_WINDOW_SAMPLES};
pub use peaks::{find_peaks, Peak};
pub use window::Window;
