//! Taper windows for the FFT.

use std::f64::consts::PI;
use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::error::Error;

/// The taper applied to the samples before the FFT.
///
/// Hann is the default: its side lobes fall off fast, so the weaker sleeper
/// and wheel lines stay visible next to the 40 Hz roughness line. Rect keeps
/// the exact amplitude of a sine on a bin and satisfies Parseval.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Window {
    #[default]
    Hann,
    Rect,
}

impl Window {
    /// The `n` window coefficients.
    ///
    /// Hann is the *periodic* form `0.5 (1 − cos(2π i / n))`: its DFT is
    /// exactly three bins wide, so a sine on a bin reads its true amplitude
    /// after the coherent-gain correction (the symmetric form, with `n − 1`,
    /// would be off by O(1/n)).
    pub fn coefficients(self, n: usize) -> Vec<f64> {
        match self {
            Window::Rect => vec![1.0; n],
            Window::Hann => (0..n)
                .map(|i| 0.5 * (1.0 - (2.0 * PI * i as f64 / n as f64).cos()))
                .collect(),
        }
    }

    /// The identifier used in configs and on the command line.
    pub fn id(self) -> &'static str {
        match self {
            Window::Hann => "hann",
            Window::Rect => "rect",
        }
    }
}

impl fmt::Display for Window {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.id())
    }
}

impl FromStr for Window {
    type Err = Error;

    fn from_str(s: &str) -> Result<Self, Error> {
        match s.trim().to_ascii_lowercase().as_str() {
            "hann" => Ok(Window::Hann),
            "rect" => Ok(Window::Rect),
            _ => Err(Error::new(
                "window",
                format!("{s:?} is not a window; use hann or rect"),
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_ids_and_refuses_others_naming_window() {
        assert_eq!("hann".parse::<Window>().unwrap(), Window::Hann);
        assert_eq!("Rect".parse::<Window>().unwrap(), Window::Rect);
        let err = "hamming".parse::<Window>().unwrap_err();
        assert_eq!(err.field, "window");
        assert!(err.to_string().contains("hann or rect"), "{err}");
    }

    #[test]
    fn serde_is_lowercase() {
        assert_eq!(serde_json::to_string(&Window::Hann).unwrap(), "\"hann\"");
        let w: Window = serde_json::from_str("\"rect\"").unwrap();
        assert_eq!(w, Window::Rect);
    }

    #[test]
    fn periodic_hann_has_coherent_gain_one_half() {
        let w = Window::Hann.coefficients(1208);
        let gain = w.iter().sum::<f64>() / w.len() as f64;
        assert!((gain - 0.5).abs() < 1e-12, "{gain}");
        assert_eq!(w[0], 0.0);
    }
}
