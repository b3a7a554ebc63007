//! What the gallery draws beyond a study's charts (docs/MODEL.md §10, §13):
//! one output of a deterministic run over a time window, and its amplitude
//! spectrum with the peaks labelled.

use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

use super::{canvas_area, js_err, output_of, JsResult};
use crate::charts::{self, series, spectrum};
use crate::error::Error;
use crate::signal::{amplitude_spectrum, find_peaks, Window};

/// Upper end of the spectrum's axis, as on the simulator: the paper's lines lie below 50 Hz.
const F_MAX_HZ: f64 = 100.0;
/// Peaks labelled on a spectrum.
const PEAKS: usize = 5;

fn check(t: &[f64], values: &[f64]) -> Result<(), Error> {
    if t.len() != values.len() {
        return Err(Error::new(
            "values",
            format!("{} values for {} times", values.len(), t.len()),
        ));
    }
    Ok(())
}

/// Draws `values` of `output` over `t` (a deterministic run, any window of it).
#[wasm_bindgen(js_name = drawOutput)]
pub fn draw_output(
    canvas: HtmlCanvasElement,
    dpr: f64,
    output: &str,
    t: &[f64],
    values: &[f64],
) -> JsResult<()> {
    let o = output_of(output).map_err(js_err)?;
    check(t, values).map_err(js_err)?;
    let area = canvas_area(canvas).map_err(js_err)?;
    let label = o.id().replace("mu_", "μ_");
    series::draw(
        &area,
        &series::SeriesChart {
            t,
            deterministic: values,
            mean: None,
            std: None,
            label: &label,
            unit: o.unit(),
            reference: None,
            off_rail: &[],
            style: charts::Style { scale: dpr },
        },
    )
    .map_err(|m| js_err(Error::new("series", m)))
}

/// Draws the amplitude spectrum of `values` of `output` over [t0, t1]
/// (Hann window) and returns its peaks `[[f, amplitude], …]`.
#[wasm_bindgen(js_name = drawOutputSpectrum)]
pub fn draw_output_spectrum(
    canvas: HtmlCanvasElement,
    dpr: f64,
    output: &str,
    t: &[f64],
    values: &[f64],
    t0: f64,
    t1: f64,
) -> JsResult<JsValue> {
    let o = output_of(output).map_err(js_err)?;
    check(t, values).map_err(js_err)?;
    let s = amplitude_spectrum(t, values, t0, t1, Window::Hann).map_err(js_err)?;
    let peaks: Vec<(f64, f64)> = find_peaks(&s, PEAKS).iter().map(|p| (p.f, p.amplitude)).collect();
    let area = canvas_area(canvas).map_err(js_err)?;
    let label = o.id().replace("mu_", "μ_");
    spectrum::draw(
        &area,
        &spectrum::SpectrumChart {
            freq: &s.freq,
            deterministic: &s.amplitude,
            mean: None,
            p05: None,
            p95: None,
            peaks: &peaks,
            label: &label,
            unit: o.unit(),
            f_max: Some(F_MAX_HZ),
            style: charts::Style { scale: dpr },
        },
    )
    .map_err(|m| js_err(Error::new("spectrum", m)))?;
    super::to_js(&peaks)
}
