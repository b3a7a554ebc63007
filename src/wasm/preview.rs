//! The page's live preview (docs/MODEL.md §10): one deterministic run with
//! the slider values, `set` = {parameter id: value}, of which only the
//! chosen output and μ_total cross back, and their chart, drawn over a
//! pinned run in grey.
//!
//! A run packs as `[n, t (n), output (n), μ_total (n), steps]`: the preview
//! worker posts it (transferred), the main thread keeps the latest and the
//! pinned one and draws them ([`draw_preview`]).

use js_sys::Float64Array;
use plotters::coord::Shift;
use plotters::prelude::*;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

use super::{canvas_area, js_err, output_of, JsResult};
use crate::charts::{self, series};
use crate::error::{Error, Result};
use crate::model::{simulate_recording, ContactFactors, Model, Output, Params, SolverOptions};
use crate::study::{run_estimate, MemoryBudget};

/// The model's parameters with `set` applied; a value that is not a finite
/// number, or is outside its range, is refused naming the id.
fn params_with(set: &JsValue) -> Result<Params> {
    let mut params = Params::default();
    if set.is_undefined() || set.is_null() {
        return Ok(params);
    }
    if !set.is_object() || js_sys::Array::is_array(set) {
        return Err(Error::new("set", "expected an object {parameter id: value}"));
    }
    let entries = js_sys::Object::entries(&js_sys::Object::from(set.clone()));
    for kv in entries.iter() {
        let kv = js_sys::Array::from(&kv);
        let id = kv.get(0).as_string().unwrap_or_default();
        let v = kv
            .get(1)
            .as_f64()
            .ok_or_else(|| Error::new(id.as_str(), "is not a number"))?;
        if !v.is_finite() {
            return Err(Error::new(id.as_str(), format!("{v} is not a finite number")));
        }
        params.set(&id, v)?;
    }
    Ok(params)
}

/// One preview run's numbers, in the packed order.
#[derive(Debug, Clone, PartialEq)]
pub struct PreviewRun {
    pub t: Vec<f64>,
    pub output: Vec<f64>,
    pub mu_total: Vec<f64>,
    pub steps: u64,
}

impl PreviewRun {
    pub fn pack(&self) -> Vec<f64> {
        let n = self.t.len();
        let mut v = Vec::with_capacity(2 + 3 * n);
        v.push(n as f64);
        v.extend_from_slice(&self.t);
        v.extend_from_slice(&self.output);
        v.extend_from_slice(&self.mu_total);
        v.push(self.steps as f64);
        v
    }

    pub fn unpack(field: &str, flat: &[f64]) -> Result<PreviewRun> {
        let bad = || Error::new(field, "not a run from runPreview (wrong length or header)");
        let n = *flat.first().ok_or_else(bad)?;
        if !(n.is_finite() && n >= 1.0 && n.fract() == 0.0 && flat.len() == 2 + 3 * n as usize) {
            return Err(bad());
        }
        let n = n as usize;
        Ok(PreviewRun {
            t: flat[1..=n].to_vec(),
            output: flat[1 + n..1 + 2 * n].to_vec(),
            mu_total: flat[1 + 2 * n..1 + 3 * n].to_vec(),
            steps: flat[1 + 3 * n] as u64,
        })
    }
}

/// Runs the deterministic model with `set` ({id: value}) and returns the
/// packed `output` and μ_total (for transfer). Refuses a bad id or value by name.
#[wasm_bindgen(js_name = runPreview)]
pub fn run_preview(set: JsValue, output: &str) -> JsResult<Float64Array> {
    let out = output_of(output).map_err(js_err)?;
    let params = params_with(&set).map_err(js_err)?;
    let model = Model::new(params, ContactFactors::default()).map_err(js_err)?;
    let recorded = [out, Output::MuTotal];
    MemoryBudget::wasm_worker()
        .check(&run_estimate(&model.params, recorded.len()))
        .map_err(js_err)?;
    let tr = simulate_recording(&model, &SolverOptions::default(), &recorded).map_err(js_err)?;
    let run = PreviewRun {
        output: tr.get(out).to_vec(),
        mu_total: tr.get(Output::MuTotal).to_vec(),
        steps: tr.stats.steps,
        t: tr.t,
    };
    Ok(Float64Array::from(run.pack().as_slice()))
}

fn label(o: Output) -> String {
    o.id().replace("mu_", "μ_")
}

/// The chart of a preview run: the chosen output above μ_total (one panel
/// when the output is μ_total), each over the pinned run in grey if given.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    dpr: f64,
    output: Output,
    run: &PreviewRun,
    pinned: Option<&PreviewRun>,
) -> Result<()> {
    let style = charts::Style { scale: dpr };
    let panel = |area: &DrawingArea<DB, Shift>, o: Output, values: &[f64], reference: Option<&[f64]>| {
        series::draw(
            area,
            &series::SeriesChart {
                t: &run.t,
                deterministic: values,
                mean: None,
                std: None,
                label: &label(o),
                unit: o.unit(),
                reference: pinned.zip(reference).map(|(p, r)| (p.t.as_slice(), r)),
                off_rail: &[],
                style,
            },
        )
        .map_err(|m| Error::new("time-series", m))
    };
    if output == Output::MuTotal {
        return panel(area, output, &run.mu_total, pinned.map(|p| p.mu_total.as_slice()));
    }
    let (top, bottom) = area.split_vertically(area.dim_in_pixel().1 / 2);
    panel(&top, output, &run.output, pinned.map(|p| p.output.as_slice()))?;
    panel(
        &bottom,
        Output::MuTotal,
        &run.mu_total,
        pinned.map(|p| p.mu_total.as_slice()),
    )
}

/// Draws a preview run (`runPreview`'s array) of `output` into the canvas,
/// over `pinned` (another such array, or null) in grey.
#[wasm_bindgen(js_name = drawPreview)]
pub fn draw_preview(
    canvas: HtmlCanvasElement,
    dpr: f64,
    output: &str,
    run: &[f64],
    pinned: Option<Vec<f64>>,
) -> JsResult<()> {
    let out = output_of(output).map_err(js_err)?;
    let run = PreviewRun::unpack("run", run).map_err(js_err)?;
    let pinned = pinned
        .map(|p| PreviewRun::unpack("pinned", &p))
        .transpose()
        .map_err(js_err)?;
    let area = canvas_area(canvas).map_err(js_err)?;
    draw(&area, dpr, out, &run, pinned.as_ref()).map_err(js_err)
}
