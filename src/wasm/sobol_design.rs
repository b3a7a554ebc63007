//! The pick-freeze design of an adaptive study on the page (`sobol_total`,
//! the page's box; `study::sobol_design`): once the loop is over the fit
//! worker names the design (`sobolDesign`), the pool's workers run its
//! points by index (`runSobol(j, rows)`: any worker computes point j from
//! the seed), each run's output comes back here (`sobolAdd`), and
//! `refineFinish` places the indices, as the CLI's `pce --adaptive
//! --sobol-total` does. A design cut short (Cancel) is left out.

use js_sys::Float64Array;
use nalgebra::DMatrix;
use wasm_bindgen::prelude::*;

use super::fresh_run::decode_series;
use super::{js_err, JsResult, Study};
use crate::error::Error;
use crate::study;

/// The design's runs so far, by point index.
pub struct SobolRuns {
    runs: Vec<Option<Vec<f64>>>,
}

impl SobolRuns {
    /// Every run, as one matrix in point order, or `None` while any is missing.
    pub fn matrix(&self, t_len: usize) -> Option<DMatrix<f64>> {
        let rows: Vec<&Vec<f64>> = self.runs.iter().flatten().collect();
        if rows.len() < self.runs.len() || rows.iter().any(|r| r.len() != t_len) {
            return None;
        }
        Some(DMatrix::from_fn(rows.len(), t_len, |i, k| rows[i][k]))
    }
}

#[wasm_bindgen]
impl Study {
    /// The fit worker, once `refineNext` said the loop is over: the design
    /// `{rows, count}` (points 0..count for `runSobol(j, rows)`), or null
    /// when none is run (not asked for, every time covered by a surrogate,
    /// or the budget too short: the report's notes say which).
    #[wasm_bindgen(js_name = sobolDesign)]
    pub fn sobol_design(&mut self) -> JsResult<JsValue> {
        let r = self
            .refining
            .as_mut()
            .ok_or_else(|| js_err(Error::new("adaptive", "no refinement under way (refineBegin)")))?;
        let refined = r.refiner.snapshot();
        let design = study::sobol_design(&self.plan, &self.config, &refined);
        if design.runs() == 0 {
            r.sobol = None;
            return Ok(JsValue::NULL);
        }
        r.sobol = Some(SobolRuns {
            runs: vec![None; design.runs()],
        });
        let o = js_sys::Object::new();
        js_sys::Reflect::set(&o, &"rows".into(), &design.rows().into())?;
        js_sys::Reflect::set(&o, &"count".into(), &design.runs().into())?;
        Ok(o.into())
    }

    /// A pool worker: point `j` of a design of `rows` rows, the study's
    /// output only, `[T, t_0..t_{T-1}, y_0..y_{T-1}]` (as `runFresh`).
    #[wasm_bindgen(js_name = runSobol)]
    pub fn run_sobol(&self, j: usize, rows: usize) -> JsResult<Float64Array> {
        if !self.config.adaptive {
            return Err(js_err(Error::new("adaptive", "this study is not adaptive")));
        }
        let tr = study::run_design_point(&self.plan, rows, j).map_err(js_err)?;
        Ok(Float64Array::from(
            super::data::pack_output(&tr, self.output).as_slice(),
        ))
    }

    /// Run `j` of the design `sobolDesign` named, from `runSobol(j, rows)`.
    #[wasm_bindgen(js_name = sobolAdd)]
    pub fn sobol_add(&mut self, j: usize, flat: &[f64]) -> JsResult<()> {
        let s = self
            .refining
            .as_mut()
            .and_then(|r| r.sobol.as_mut())
            .ok_or_else(|| js_err(Error::new("runs", "no pick-freeze design is out (sobolDesign)")))?;
        let count = s.runs.len();
        let slot = s.runs.get_mut(j).ok_or_else(|| {
            js_err(Error::new(
                "point",
                format!("{j} is not a point of the pick-freeze design 0..{count}"),
            ))
        })?;
        *slot = Some(decode_series(flat).map_err(js_err)?);
        Ok(())
    }
}
