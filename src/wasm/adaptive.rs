//! The adaptive study on the page (docs/adaptive.md): the loop of
//! `uq::refine` driven by messages instead of a function call. The fit
//! worker's `Study` holds the [`Refiner`] once the first picture (the
//! paper's design and surrogate, fitted as for any study) is in; the page
//! asks it for the next batch, has the pool's workers run those fresh points
//! (`runFresh(k)`: any worker computes point k from the seed), forwards each
//! run's output here, feeds the batch, and at the end (or on Cancel, with
//! the runs of the batch cut short that did arrive) assembles the same
//! report the CLI's `pce --adaptive` writes.

use js_sys::Float64Array;
use nalgebra::DMatrix;
use serde::Serialize;
use wasm_bindgen::prelude::*;

use super::charts::ChartData;
use super::fresh_run::decode_series;
use super::sobol_design::SobolRuns;
use super::{js_err, to_js, JsResult, Study};
use crate::error::Error;
use crate::model::Output;
use crate::study::{self, AdaptiveReport, StudyConfig};
use crate::uq::refine::Refiner;

/// The fit worker's side of a refinement.
pub struct Refining {
    pub(super) refiner: Refiner,
    output: Output,
    /// The design's runs of `output` (Q × T), the loop's first data.
    design_y: DMatrix<f64>,
    /// The batch out on the pool, `(first fresh index, count)`.
    batch: Option<(usize, usize)>,
    /// Its runs so far (the output's values), by position in the batch.
    rows: Vec<Option<Vec<f64>>>,
    /// The design's runs (Q), for the count of every simulation.
    design_runs: usize,
    /// The pick-freeze design's runs, once `sobolDesign` named one.
    pub(super) sobol: Option<SobolRuns>,
}

/// The finished (or stopped) refinement: the report and what its charts draw.
pub struct Refined {
    pub report: AdaptiveReport,
    pub charts: ChartData,
}

/// What the page shows while refining and after.
#[derive(Serialize)]
struct Progress {
    /// Every simulation so far (nominal, design, fresh).
    runs: usize,
    max_runs: usize,
    /// The largest stated error so far (1 before the first batch is in).
    error: f64,
    target_error: f64,
    /// Fresh runs per round so far.
    rounds: Vec<usize>,
    /// The integrator's atol of the next batch's runs (`runFreshAt`), null:
    /// the plan's (`runFresh`). Known once a batch is fed, so the pool can
    /// run the next batch's points ahead at it.
    next_atol: Option<f64>,
}

/// The adaptive summary, merged by the page into the first fit's.
#[derive(Serialize)]
struct AdaptiveSummary {
    adaptive: bool,
    runs: usize,
    max_runs: usize,
    target_error: f64,
    /// The largest stated error (`pdf_error` max).
    pdf_error_max: f64,
    /// The time of the largest stated error.
    pdf_error_max_t: f64,
    /// Times whose stated error exceeds the target.
    over_target: usize,
    /// Times shown from direct runs.
    sampled: usize,
    rounds: Vec<usize>,
    notes: Vec<String>,
    /// Whether the loop ended by itself (false: cancelled, the best so far).
    complete: bool,
    /// The pick-freeze design's runs (`sobol_total`), counted in `runs`.
    sobol_runs: usize,
    /// Its estimates clipped to [0, 1], to S1 ≤ ST or to ΣS1 ≤ 1.
    sobol_clipped: usize,
    /// Per estimator of the Sobol indices (`sobol_source`), its count of times.
    sobol_sources: std::collections::BTreeMap<&'static str, usize>,
    /// Times where some total index is null (the Sobol chart shades them).
    sobol_total_missing: usize,
}

impl Refining {
    fn progress(&self, config: &StudyConfig) -> Progress {
        Progress {
            runs: 1 + self.design_runs + self.refiner.fresh_runs(),
            max_runs: config.max_runs,
            error: self.refiner.max_error(),
            target_error: config.target_error,
            rounds: self.refiner.rounds().to_vec(),
            next_atol: study::fresh_atol(config, self.refiner.settled()),
        }
    }

    /// The batch's rows as one matrix: all of them, or (`prefix`) the
    /// leading ones that arrived (a batch cut short by Cancel).
    fn batch_rows(&self, prefix: bool) -> Result<Option<DMatrix<f64>>, Error> {
        let n = if prefix {
            self.rows.iter().take_while(|r| r.is_some()).count()
        } else {
            let missing = self.rows.iter().filter(|r| r.is_none()).count();
            if missing > 0 {
                return Err(Error::new(
                    "runs",
                    format!(
                        "{missing} of the batch's {} fresh runs have not arrived",
                        self.rows.len()
                    ),
                ));
            }
            self.rows.len()
        };
        if n == 0 {
            return Ok(None);
        }
        let t_len = self.design_y.ncols();
        let rows: Vec<&Vec<f64>> = self.rows[..n].iter().flatten().collect();
        if rows.iter().any(|r| r.len() != t_len) {
            return Err(Error::new(
                "runs",
                "a fresh run has another number of sample times",
            ));
        }
        Ok(Some(DMatrix::from_fn(n, t_len, |i, k| rows[i][k])))
    }
}

#[wasm_bindgen]
impl Study {
    /// Runs fresh point `k` of the adaptive loop (a pool worker) and returns
    /// the study's output only, `[T, t_0..t_{T-1}, y_0..y_{T-1}]`.
    #[wasm_bindgen(js_name = runFresh)]
    pub fn run_fresh(&self, k: usize) -> JsResult<Float64Array> {
        self.run_fresh_at(k, None)
    }

    /// [`runFresh`](Self::run_fresh) at the integrator's absolute tolerance
    /// `atol` (undefined: the plan's), the `atol` of the batch `refineNext`
    /// named: a run at another tolerance than its batch's must not be fed.
    #[wasm_bindgen(js_name = runFreshAt)]
    pub fn run_fresh_at(&self, k: usize, atol: Option<f64>) -> JsResult<Float64Array> {
        if !self.config.adaptive {
            return Err(js_err(Error::new("adaptive", "this study is not adaptive")));
        }
        if k >= study::MAX_BUDGET {
            return Err(js_err(Error::new(
                "point",
                format!("{k} is beyond the largest budget {}", study::MAX_BUDGET),
            )));
        }
        let tr = study::run_fresh_at(&self.plan, k, atol).map_err(js_err)?;
        Ok(Float64Array::from(
            super::data::pack_output(&tr, self.output).as_slice(),
        ))
    }

    /// Starts the refinement (the fit worker, once every design run is in):
    /// the first surrogates of the loop, fitted on the design's runs of the
    /// config's output. Returns the progress `{runs, max_runs, error,
    /// target_error, rounds}`.
    #[wasm_bindgen(js_name = refineBegin)]
    pub fn refine_begin(&mut self) -> JsResult<JsValue> {
        if !self.config.adaptive {
            return Err(js_err(Error::new("adaptive", "this study is not adaptive")));
        }
        let output = output_of_config(&self.config)?;
        let trajs = self.all_runs()?;
        let design_y = study::response_matrix(trajs, output).map_err(js_err)?;
        let opts = study::refine_options(&self.config, &self.plan);
        let dims = self.plan.basis().dims().to_vec();
        let refiner = Refiner::new(&dims, self.plan.points(), &design_y, &opts).map_err(js_err)?;
        let refining = Refining {
            refiner,
            output,
            design_y,
            batch: None,
            rows: Vec::new(),
            design_runs: self.plan.n_points(),
            sobol: None,
        };
        let progress = refining.progress(&self.config);
        self.refining = Some(refining);
        self.refined = None;
        to_js(&progress)
    }

    /// The next batch, `{start, count, atol}` (fresh points start..start+count
    /// for `runFreshAt(k, atol)`; atol null: the plan's), or null when the
    /// loop is over. May fit a richer surrogate first (the loop's
    /// refinement), which takes a while.
    #[wasm_bindgen(js_name = refineNext)]
    pub fn refine_next(&mut self) -> JsResult<JsValue> {
        let config = self.config.clone();
        let r = self.refining_mut()?;
        if let Some((start, count)) = r.batch {
            return Err(js_err(Error::new(
                "runs",
                format!(
                    "the batch of fresh runs {start}..{} is not fed yet",
                    start + count
                ),
            )));
        }
        match r.refiner.next_batch().map_err(js_err)? {
            None => Ok(JsValue::NULL),
            Some((start, count)) => {
                r.batch = Some((start, count));
                r.rows = vec![None; count];
                let atol = study::fresh_atol(&config, r.refiner.settled());
                let o = js_sys::Object::new();
                js_sys::Reflect::set(&o, &"start".into(), &start.into())?;
                js_sys::Reflect::set(&o, &"count".into(), &count.into())?;
                js_sys::Reflect::set(&o, &"atol".into(), &atol.map_or(JsValue::NULL, JsValue::from))?;
                Ok(o.into())
            }
        }
    }

    /// Fresh run `k` of the batch out, from `runFresh(k)`.
    #[wasm_bindgen(js_name = refineAdd)]
    pub fn refine_add(&mut self, k: usize, flat: &[f64]) -> JsResult<()> {
        let r = self.refining_mut()?;
        let (start, count) = r
            .batch
            .ok_or_else(|| js_err(Error::new("runs", "no batch of fresh runs is out (refineNext)")))?;
        if !(start..start + count).contains(&k) {
            return Err(js_err(Error::new(
                "point",
                format!("{k} is not in the batch {start}..{}", start + count),
            )));
        }
        r.rows[k - start] = Some(decode_series(flat).map_err(js_err)?);
        Ok(())
    }

    /// Feeds the batch, once all its runs are in; returns the progress.
    #[wasm_bindgen(js_name = refineFeed)]
    pub fn refine_feed(&mut self) -> JsResult<JsValue> {
        let config = self.config.clone();
        let r = self.refining_mut()?;
        let y = r.batch_rows(false).map_err(js_err)?;
        if let Some(y) = y {
            r.refiner.feed(&y).map_err(js_err)?;
        }
        r.batch = None;
        r.rows.clear();
        to_js(&r.progress(&config))
    }

    /// Ends the refinement: feeds what arrived of a batch cut short (its
    /// leading runs, in order), then assembles the report of the best so
    /// far, which `chartData`, `report` and the CSV exports then show.
    /// Returns the adaptive summary.
    #[wasm_bindgen(js_name = refineFinish)]
    pub fn refine_finish(&mut self) -> JsResult<JsValue> {
        let mut r = self
            .refining
            .take()
            .ok_or_else(|| js_err(Error::new("adaptive", "no refinement under way (refineBegin)")))?;
        let complete = r.batch.is_none();
        if let Some(y) = r.batch_rows(true).map_err(js_err)? {
            r.refiner.feed(&y).map_err(js_err)?;
        }
        let complete = complete && r.refiner.is_over();
        let det = self.deterministic.as_ref().ok_or_else(|| {
            js_err(Error::new(
                "deterministic",
                "the deterministic run has not arrived",
            ))
        })?;
        let refined = r.refiner.finish();
        let pick = r.sobol.as_ref().and_then(|s| s.matrix(r.design_y.ncols()));
        let report = study::adaptive_report_with(
            &self.plan,
            &self.config,
            det,
            &r.design_y,
            &refined,
            r.output,
            pick.as_ref(),
        )
        .map_err(js_err)?;
        let fitted = self.fitted()?;
        let charts = ChartData::from_adaptive(r.output, &report, &fitted.fft);
        let summary = summary(&report, complete);
        self.refined = Some(Refined { report, charts });
        to_js(&summary)
    }

    /// Whether the charts and exports show an adaptive study's result.
    #[wasm_bindgen(getter, js_name = isRefined)]
    pub fn is_refined(&self) -> bool {
        self.refined.is_some()
    }

    fn refining_mut(&mut self) -> JsResult<&mut Refining> {
        self.refining
            .as_mut()
            .ok_or_else(|| js_err(Error::new("adaptive", "no refinement under way (refineBegin)")))
    }
}

fn output_of_config(config: &crate::study::StudyConfig) -> JsResult<Output> {
    super::output_of(&config.output).map_err(js_err)
}

fn summary(r: &AdaptiveReport, complete: bool) -> AdaptiveSummary {
    let (max, at) = r.pdf_error.iter().enumerate().fold(
        (0.0f64, 0),
        |(m, at), (k, &e)| if e > m { (e, k) } else { (m, at) },
    );
    AdaptiveSummary {
        adaptive: true,
        runs: r.runs,
        max_runs: r.max_runs,
        target_error: r.target_error,
        pdf_error_max: max,
        pdf_error_max_t: r.t.get(at).copied().unwrap_or(0.0),
        over_target: r.pdf_error.iter().filter(|&&e| e > r.target_error).count(),
        sampled: r.pdf_method.iter().filter(|m| **m != "surrogate").count(),
        rounds: r.rounds.clone(),
        notes: r.notes.clone(),
        complete,
        sobol_runs: r.sobol_runs,
        sobol_clipped: r.sobol_clipped,
        sobol_sources: r.sobol_source.iter().fold(Default::default(), |mut m, &s| {
            *m.entry(s).or_default() += 1;
            m
        }),
        sobol_total_missing: (0..r.t.len())
            .filter(|&k| {
                r.sobol_total
                    .values()
                    .any(|v| v.get(k).copied().flatten().is_none())
            })
            .count(),
    }
}
