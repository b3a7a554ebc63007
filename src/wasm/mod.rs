//! The wasm-bindgen boundary for the web page: thin on purpose.
//!
//! JS config -> [`StudyConfig`] (serde-wasm-bindgen) -> [`StudyPlan`]. The
//! page's pool workers call [`Study::run_point`] and post the trajectories
//! back; the main thread's `Study` keeps only the chosen output of each for
//! the provisional heatmap ([`Study::note_point`]) and hands the whole
//! trajectory on, transferred, to the fit worker, whose `Study` collects
//! them, fits ([`study::analyse`], [`study::fft_report`]) and returns
//! [`Study::chart_data`]: the numbers the charts draw, one Float64Array plus
//! a small JSON `meta`. The main thread's [`Charts`] draws them
//! (`crate::charts`) into the page's canvases with plotters-canvas, which
//! needs the document, so drawing is the one thing left on the main thread.
//!
//! Every export returns `Result`: a refusal crosses as a JS `Error` whose
//! message is the crate error's `"{field}: {message}"`. Nothing here unwraps
//! on input; `console_error_panic_hook` reports any bug that still panics.

mod adaptive;
mod canvas;
pub mod charts;
mod config;
mod data;
mod fresh_run;
mod gallery;
pub mod lesson;
pub mod preview;
mod sobol_design;

use js_sys::Float64Array;
use plotters::prelude::*;
use serde::Serialize;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

use crate::error::Error;
use crate::model::{Output, Trajectory};
use crate::study::{self, chart_svg, StudyConfig, StudyPlan};
use crate::uq::pdf::PdfOverTime;

use canvas::Canvas;
use charts::{ChartData, McChart};
use data::{Fitted, McData, Provisional};

/// A crate error as a JS `Error` (message `"{field}: {message}"`).
fn js_err(e: Error) -> JsValue {
    js_sys::Error::new(&e.to_string()).into()
}

type JsResult<T> = Result<T, JsValue>;

fn to_js<T: Serialize + ?Sized>(v: &T) -> JsResult<JsValue> {
    let ser = serde_wasm_bindgen::Serializer::json_compatible();
    v.serialize(&ser)
        .map_err(|e| js_err(Error::new("result", e.to_string())))
}

#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

/// The parameter table, the uncertain quantities, the presets and the outputs
/// (what `wheelrail params` prints), for the page's controls.
#[wasm_bindgen]
pub fn describe() -> JsResult<JsValue> {
    to_js(&data::describe())
}

/// Checks a config without running anything; returns the normalised config
/// (all defaults filled in) or throws the Error naming the bad field.
#[wasm_bindgen(js_name = checkConfig)]
pub fn check_config(config: JsValue) -> JsResult<JsValue> {
    let cfg = config::config_from_js(config).map_err(js_err)?;
    // The plan refuses every setting, PDF and FFT ones included, before any run.
    plan_of(&cfg).map_err(js_err)?;
    to_js(&cfg)
}

/// The plan of a config: an adaptive study's first design is its own
/// (`study::adaptive_plan`: its integrator tolerance, its checks of
/// target_error and max_runs), so the page runs what the CLI runs.
/// Its runs keep every output if the fit worker can hold them in a
/// worker's memory budget, else only the study's output (`study::page_plan`,
/// the same in every worker); a plan that does not fit even so is refused
/// by name here, before any run (docs/MODEL.md §15), instead of trapping
/// with "unreachable" when an allocation fails.
fn plan_of(cfg: &StudyConfig) -> Result<StudyPlan, Error> {
    let plan = if cfg.adaptive {
        study::adaptive_plan(cfg)?
    } else {
        StudyPlan::new(cfg.clone())?
    };
    study::page_plan(plan, &study::MemoryBudget::wasm_worker())
}

/// One study: the plan (same in every worker, deterministic), the
/// trajectories received so far, and after `fit` the report and charts.
#[wasm_bindgen]
pub struct Study {
    plan: StudyPlan,
    config: StudyConfig,
    output: Output,
    deterministic: Option<Trajectory>,
    /// Run i once `arrived[i]` (before that, an empty trajectory): kept as
    /// one slice, so the fit borrows the runs instead of copying ~10 MB.
    points: Vec<Trajectory>,
    arrived: Vec<bool>,
    fitted: Option<Fitted>,
    /// A fit's statistics and spectra before its PDF (`prepareFit`), for
    /// `finishFit` of the same output.
    unfinished: Option<(Output, study::Unfinished, study::FftReport)>,
    mc: Option<McData>,
    /// The Monte Carlo ζ of `config.runs` samples (workers), computed once.
    mc_points: Option<Vec<Vec<f64>>>,
    /// The chosen output of the runs the main thread has seen (`note*`).
    provisional: Provisional,
    /// An adaptive study's loop under way (the fit worker, after the first fit).
    refining: Option<adaptive::Refining>,
    /// Its result: then the charts and exports show it.
    refined: Option<adaptive::Refined>,
}

fn output_of(id: &str) -> Result<Output, Error> {
    Output::from_id(id).ok_or_else(|| {
        let all: Vec<&str> = Output::ALL.iter().map(|o| o.id()).collect();
        Error::new(
            "output",
            format!("{id:?} is not an output; one of {}", all.join(", ")),
        )
    })
}

/// A trajectory as one Float64Array for postMessage: `[T, t_0..t_{T-1}, to_flat()...]`,
/// whose series are those the run recorded (the plan's, known to every worker).
/// `[n, t…, to_flat…]`, written piece by piece into one Float64Array: no
/// copy of the whole run in wasm memory on its way out (~700 KB a run).
fn encode(tr: &Trajectory) -> Float64Array {
    let tail = tr.flat_tail();
    let n = tr.t.len() as f64;
    let pieces = [std::slice::from_ref(&n), &tr.t]
        .into_iter()
        .chain(tr.series.iter().map(Vec::as_slice))
        .chain([tail.as_slice()]);
    let len: usize = pieces.clone().map(<[f64]>::len).sum();
    let out = Float64Array::new_with_length(len as u32);
    let mut at = 0u32;
    for piece in pieces {
        let end = at + piece.len() as u32;
        out.subarray(at, end).copy_from(piece);
        at = end;
    }
    out
}

fn decode(field: &str, recorded: &[Output], flat: &[f64]) -> Result<Trajectory, Error> {
    let bad = || {
        Error::new(
            field,
            "not a trajectory from Study.runPoint (wrong length or header)",
        )
    };
    let n = *flat.first().ok_or_else(bad)?;
    if !(n.is_finite() && n >= 1.0 && n.fract() == 0.0 && (n as usize) < flat.len()) {
        return Err(bad());
    }
    let n = n as usize;
    let t = flat[1..=n].to_vec();
    Trajectory::from_flat_of(t, recorded, &flat[1 + n..]).map_err(|e| Error::new(field, e.to_string()))
}

/// The sample times and one output of an encoded trajectory (a Float64Array
/// from `Study.runPoint`), copied into wasm without the rest: the main
/// thread notes only these for the provisional picture, and copying the
/// whole run (41 outputs) into its memory would cost it time on every run.
fn output_row(
    field: &str,
    flat: &Float64Array,
    recorded: &[Output],
    output: Output,
) -> Result<(Vec<f64>, Vec<f64>), Error> {
    let len = flat.length() as usize;
    let value = |i: usize| (i < len).then(|| flat.get_index(i as u32));
    let (t, row) = output_span(field, &value, len, recorded, output)?;
    let copy = |r: std::ops::Range<usize>| flat.subarray(r.start as u32, r.end as u32).to_vec();
    Ok((copy(t), copy(row)))
}

/// Where the sample times and `output` lie in an encoded trajectory of
/// `len` values (`value(i)` the i-th), of a run that recorded `recorded`
/// (see [`encode`]): its length must be that of its header and counts.
fn output_span(
    field: &str,
    value: &dyn Fn(usize) -> Option<f64>,
    len: usize,
    recorded: &[Output],
    output: Output,
) -> Result<(std::ops::Range<usize>, std::ops::Range<usize>), Error> {
    let bad = || {
        Error::new(
            field,
            "not a trajectory from Study.runPoint (wrong length or header)",
        )
    };
    let whole = |x: f64| x.is_finite() && x >= 0.0 && x.fract() == 0.0 && x < len as f64;
    let n = value(0).filter(|&n| whole(n) && n >= 1.0).ok_or_else(bad)? as usize;
    let kept = Output::ALL.iter().filter(|o| recorded.contains(o)).count();
    // after the series and the stats, the count of intervals without contact and their ends
    let head = 1 + n * (1 + kept) + Trajectory::FLAT_STATS;
    let lost = value(head).filter(|&c| whole(c)).ok_or_else(bad)? as usize;
    if len != head + 1 + 2 * lost {
        return Err(bad());
    }
    let before = Output::ALL
        .iter()
        .take_while(|o| **o != output)
        .filter(|o| recorded.contains(o))
        .count();
    if !recorded.contains(&output) {
        return Err(Error::new(
            field,
            format!("the run did not record {}", output.id()),
        ));
    }
    let at = 1 + n + n * before;
    Ok((1..1 + n, at..at + n))
}

fn canvas_area(canvas: HtmlCanvasElement) -> Result<DrawingArea<Canvas, plotters::coord::Shift>, Error> {
    if canvas.width() < 2 || canvas.height() < 2 {
        return Err(Error::new(
            "canvas",
            format!(
                "{}x{} pixels is too small to draw on",
                canvas.width(),
                canvas.height()
            ),
        ));
    }
    let backend = Canvas::new(canvas).ok_or_else(|| Error::new("canvas", "no 2d context"))?;
    Ok(backend.into_drawing_area())
}

#[wasm_bindgen]
impl Study {
    /// Plans a study from a JS config (the CLI's pce option names).
    #[wasm_bindgen(constructor)]
    pub fn new(config: JsValue) -> JsResult<Study> {
        let cfg = config::config_from_js(config).map_err(js_err)?;
        let output = output_of(&cfg.output).map_err(js_err)?;
        let plan = plan_of(&cfg).map_err(js_err)?;
        let q = plan.n_points();
        let provisional = Provisional::new(cfg.clone(), output, q);
        Ok(Study {
            plan,
            config: cfg,
            output,
            deterministic: None,
            points: vec![Trajectory::default(); q],
            arrived: vec![false; q],
            fitted: None,
            unfinished: None,
            mc: None,
            mc_points: None,
            provisional,
            refining: None,
            refined: None,
        })
    }

    #[wasm_bindgen(getter, js_name = nPoints)]
    pub fn n_points(&self) -> usize {
        self.plan.n_points()
    }
    #[wasm_bindgen(getter, js_name = basisSize)]
    pub fn basis_size(&self) -> usize {
        self.plan.basis_size()
    }
    #[wasm_bindgen(getter)]
    pub fn cond(&self) -> f64 {
        self.plan.cond()
    }
    /// Trajectories received so far (collocation points and the deterministic run).
    #[wasm_bindgen(getter)]
    pub fn received(&self) -> usize {
        self.arrived.iter().filter(|&&a| a).count() + usize::from(self.deterministic.is_some())
    }
    #[wasm_bindgen(js_name = parameterIds)]
    pub fn parameter_ids(&self) -> Vec<String> {
        self.plan.parameter_ids()
    }
    /// The collocation points ζ (Q rows of n).
    pub fn points(&self) -> JsResult<JsValue> {
        to_js(self.plan.points())
    }

    /// Runs collocation point `i` (0-based) and returns it for transfer.
    #[wasm_bindgen(js_name = runPoint)]
    pub fn run_point(&self, i: usize) -> JsResult<Float64Array> {
        if i >= self.plan.n_points() {
            return Err(js_err(Error::new(
                "point",
                format!("{i} is out of range 0..{}", self.plan.n_points()),
            )));
        }
        self.plan.run_point(i).map(|t| encode(&t)).map_err(js_err)
    }

    /// Runs the deterministic model (nominal parameters).
    #[wasm_bindgen(js_name = runDeterministic)]
    pub fn run_deterministic(&self) -> JsResult<Float64Array> {
        self.plan.run_deterministic().map(|t| encode(&t)).map_err(js_err)
    }

    #[wasm_bindgen(js_name = addDeterministic)]
    pub fn add_deterministic(&mut self, flat: &[f64]) -> JsResult<()> {
        let kept = self.plan.deterministic_recorded();
        self.deterministic = Some(decode("deterministic", &kept, flat).map_err(js_err)?);
        self.unfinished = None;
        Ok(())
    }

    #[wasm_bindgen(js_name = addPoint)]
    pub fn add_point(&mut self, i: usize, flat: &[f64]) -> JsResult<()> {
        let q = self.points.len();
        if i >= q {
            return Err(js_err(Error::new("point", format!("{i} is out of range 0..{q}"))));
        }
        self.points[i] = decode("point", self.plan.recorded(), flat).map_err(js_err)?;
        self.arrived[i] = true;
        self.unfinished = None;
        Ok(())
    }

    /// Keeps the chosen output of the deterministic run for the provisional
    /// heatmap (the main thread's `Study`; the fit worker gets the whole run).
    #[wasm_bindgen(js_name = noteDeterministic)]
    pub fn note_deterministic(&mut self, flat: &Float64Array) -> JsResult<()> {
        let kept = self.plan.deterministic_recorded();
        let (t, row) = output_row("deterministic", flat, &kept, self.provisional.output()).map_err(js_err)?;
        self.provisional.set_deterministic(&t, &row);
        Ok(())
    }

    /// Keeps the chosen output of collocation run `i` for the provisional heatmap.
    #[wasm_bindgen(js_name = notePoint)]
    pub fn note_point(&mut self, i: usize, flat: &Float64Array) -> JsResult<()> {
        let (t, row) =
            output_row("point", flat, self.plan.recorded(), self.provisional.output()).map_err(js_err)?;
        self.provisional.add(i, &t, &row).map_err(js_err)
    }

    /// Runs noted so far (`noteDeterministic`, `notePoint`).
    #[wasm_bindgen(getter)]
    pub fn noted(&self) -> usize {
        self.provisional.received()
    }

    /// Draws the provisional heatmap: the empirical histogram of the
    /// collocation runs noted so far. Returns how many runs it shows.
    #[wasm_bindgen(js_name = drawProvisional)]
    pub fn draw_provisional(&self, canvas: HtmlCanvasElement, dpr: f64) -> JsResult<usize> {
        let area = canvas_area(canvas).map_err(js_err)?;
        self.provisional.draw(&area, dpr).map_err(js_err)
    }

    /// Fits the surrogate once every run has arrived; returns the summary
    /// `{S, Q, cond, output, mean_last, std_last, loo_max, loo_max_t, clipped, samples, samples_total}`.
    pub fn fit(&mut self) -> JsResult<JsValue> {
        let output = self.output;
        self.fit_with(output, None)
    }

    /// Fits again for another output of the same runs (no simulation).
    pub fn refit(&mut self, output: &str) -> JsResult<JsValue> {
        let output = self.output_or_chosen(Some(output)).map_err(js_err)?;
        self.fit_with(output, None)
    }

    /// The first step of a fit spread over workers: the coefficients of
    /// `output` (or the config's) and what each part of its PDF needs,
    /// `{rows, lo, hi, blocks: [[t0, tc], …], coef: Float64Array}` (coef
    /// column-major, S × T). `parts`: how many workers can take one.
    #[wasm_bindgen(js_name = pdfInputs)]
    pub fn pdf_inputs(&self, output: Option<String>, parts: usize) -> JsResult<JsValue> {
        let output = self.output_or_chosen(output.as_deref()).map_err(js_err)?;
        let trajs = self.all_runs()?;
        let inputs = study::pdf_inputs(&self.plan, trajs, Some(output.id()), parts).map_err(js_err)?;
        let o = js_sys::Object::new();
        js_sys::Reflect::set(&o, &"rows".into(), &inputs.coef.nrows().into())?;
        js_sys::Reflect::set(&o, &"lo".into(), &inputs.range.0.into())?;
        js_sys::Reflect::set(&o, &"hi".into(), &inputs.range.1.into())?;
        js_sys::Reflect::set(&o, &"blocks".into(), &to_js(&inputs.blocks)?)?;
        js_sys::Reflect::set(
            &o,
            &"coef".into(),
            &Float64Array::from(inputs.coef.as_slice()).into(),
        )?;
        Ok(o.into())
    }

    /// One part of the PDF (any worker with this config's Study): the times
    /// whose coefficients are `coef` (column-major, `rows` × tc), over
    /// [lo, hi] from `pdfInputs`. For `finishFit`.
    #[wasm_bindgen(js_name = pdfPart)]
    pub fn pdf_part(&self, coef: &[f64], rows: usize, lo: f64, hi: f64) -> JsResult<Float64Array> {
        if rows == 0 || coef.is_empty() || coef.len() % rows != 0 {
            return Err(js_err(Error::new(
                "coefficients",
                format!(
                    "{} values are not a whole number of columns of {rows}",
                    coef.len()
                ),
            )));
        }
        let c = nalgebra::DMatrix::from_column_slice(rows, coef.len() / rows, coef);
        let part = study::pdf_part(&self.plan, &c, (lo, hi)).map_err(js_err)?;
        Ok(Float64Array::from(data::pack_pdf_part(&part).as_slice()))
    }

    /// The fit of `output` but its PDF (the statistics, Sobol indices, LOO
    /// error and spectra), while the pool's workers compute the PDF's parts:
    /// `finishFit` of the same output then only adds the PDF.
    #[wasm_bindgen(js_name = prepareFit)]
    pub fn prepare_fit(&mut self, output: Option<String>) -> JsResult<()> {
        self.unfinished = None;
        let output = self.output_or_chosen(output.as_deref()).map_err(js_err)?;
        let det = self.nominal()?;
        let trajs = self.all_runs()?;
        let unfinished =
            study::analyse_before_pdf(&self.plan, det, trajs, Some(output.id())).map_err(js_err)?;
        let fft = study::plan_fft(&self.plan, det, trajs).map_err(js_err)?;
        self.unfinished = Some((output, unfinished, fft));
        Ok(())
    }

    /// The fit of `output` with its PDF from `pdfPart`s (back to back, in
    /// time order): the same summary as `fit`/`refit`, the same result.
    #[wasm_bindgen(js_name = finishFit)]
    pub fn finish_fit(&mut self, output: Option<String>, parts: &[f64]) -> JsResult<JsValue> {
        let output = self.output_or_chosen(output.as_deref()).map_err(js_err)?;
        let pdf = data::unpack_pdf_parts(parts).map_err(js_err)?;
        match self.unfinished.take() {
            Some((o, unfinished, fft)) if o == output => {
                let report = unfinished.finish(pdf).map_err(js_err)?;
                let fitted = Fitted::from_report(&self.plan, &self.config, output, report, fft);
                self.keep_fit(output, fitted)
            }
            _ => self.fit_with(output, Some(pdf)),
        }
    }

    fn output_or_chosen(&self, id: Option<&str>) -> Result<Output, Error> {
        self.kept(id.map_or(Ok(self.output), output_of)?)
    }

    /// `output`, if the runs kept it: a study too big for the page with
    /// every output kept only its own (`study::page_plan`).
    fn kept(&self, output: Output) -> Result<Output, Error> {
        if self.plan.recorded().contains(&output) {
            return Ok(output);
        }
        let kept: Vec<&str> = self.plan.recorded().iter().map(|o| o.id()).collect();
        Err(Error::new(
            "output",
            format!(
                "this study kept only {} to fit in the page's memory; run it again for {}",
                kept.join(" and "),
                output.id()
            ),
        ))
    }

    /// Every run, once all have arrived.
    fn all_runs(&self) -> JsResult<&[Trajectory]> {
        let missing = self.arrived.iter().filter(|a| !**a).count();
        if missing > 0 {
            return Err(js_err(Error::new(
                "points",
                format!("{missing} of {} runs have not arrived", self.points.len()),
            )));
        }
        Ok(&self.points)
    }

    fn nominal(&self) -> JsResult<&Trajectory> {
        self.deterministic.as_ref().ok_or_else(|| {
            js_err(Error::new(
                "deterministic",
                "the deterministic run has not arrived",
            ))
        })
    }

    fn fit_with(&mut self, output: Output, pdf: Option<PdfOverTime>) -> JsResult<JsValue> {
        let det = self.nominal()?;
        let trajs = self.all_runs()?;
        let fitted = Fitted::new(&self.plan, &self.config, output, det, trajs, pdf).map_err(js_err)?;
        self.keep_fit(output, fitted)
    }

    /// `fitted` becomes the study's fit (charts, exports); returns its summary.
    fn keep_fit(&mut self, output: Output, fitted: Fitted) -> JsResult<JsValue> {
        self.unfinished = None;
        let summary = fitted.summary.clone();
        self.output = output;
        self.config.output = output.id().to_string();
        self.fitted = Some(fitted);
        // a Monte Carlo check compares one output: it does not carry over
        self.mc = None;
        // nor does an adaptive study's refinement (it refined one output)
        self.refining = None;
        self.refined = None;
        to_js(&summary)
    }

    fn fitted(&self) -> JsResult<&Fitted> {
        self.fitted.as_ref().ok_or_else(|| {
            js_err(Error::new(
                "fit",
                "no fit yet: call fit() after every run has arrived",
            ))
        })
    }

    #[wasm_bindgen(js_name = drawHeatmap)]
    pub fn draw_heatmap(&self, canvas: HtmlCanvasElement, dpr: f64) -> JsResult<()> {
        let area = canvas_area(canvas).map_err(js_err)?;
        self.fitted()?.charts.draw_heatmap(&area, dpr).map_err(js_err)
    }
    #[wasm_bindgen(js_name = drawSeries)]
    pub fn draw_series(&self, canvas: HtmlCanvasElement, dpr: f64) -> JsResult<()> {
        let area = canvas_area(canvas).map_err(js_err)?;
        self.fitted()?.charts.draw_series(&area, dpr).map_err(js_err)
    }
    #[wasm_bindgen(js_name = drawFft)]
    pub fn draw_fft(&self, canvas: HtmlCanvasElement, dpr: f64) -> JsResult<()> {
        let area = canvas_area(canvas).map_err(js_err)?;
        self.fitted()?.charts.draw_fft(&area, dpr).map_err(js_err)
    }
    #[wasm_bindgen(js_name = drawSobol)]
    pub fn draw_sobol(&self, canvas: HtmlCanvasElement, dpr: f64) -> JsResult<()> {
        let area = canvas_area(canvas).map_err(js_err)?;
        self.fitted()?.charts.draw_sobol(&area, dpr).map_err(js_err)
    }
    #[wasm_bindgen(js_name = drawLoo)]
    pub fn draw_loo(&self, canvas: HtmlCanvasElement, dpr: f64, threshold: f64) -> JsResult<()> {
        let area = canvas_area(canvas).map_err(js_err)?;
        self.fitted()?
            .charts
            .draw_loo(&area, dpr, threshold)
            .map_err(js_err)
    }

    /// What the charts draw, `{meta, data}` (a JSON string and a Float64Array
    /// to transfer) for [`Charts`] on the main thread.
    #[wasm_bindgen(js_name = chartData)]
    pub fn chart_data(&self) -> JsResult<JsValue> {
        let (meta, data) = match &self.refined {
            Some(r) => r.charts.pack(),
            None => self.fitted()?.charts.pack(),
        };
        packed(&meta, &data)
    }

    /// The Monte Carlo chart's numbers, `{meta, data}`, after `finishMonteCarlo`.
    #[wasm_bindgen(js_name = mcChartData)]
    pub fn mc_chart_data(&self) -> JsResult<JsValue> {
        let mc = self
            .mc
            .as_ref()
            .ok_or_else(|| js_err(Error::new("runs", "no Monte Carlo run yet")))?;
        let (meta, data) = mc.chart().map_err(js_err)?.pack();
        packed(&meta, &data)
    }

    /// The whole PCE report (docs/MODEL.md §15 JSON) as a JS object.
    /// An adaptive study's report (`pce --adaptive` JSON) once refined.
    pub fn report(&self) -> JsResult<JsValue> {
        if let Some(r) = &self.refined {
            return to_js(&r.report);
        }
        to_js(&self.fitted()?.report)
    }
    /// The Monte Carlo report (the CLI's `mc` JSON) of the last check, or null.
    #[wasm_bindgen(js_name = mcReport)]
    pub fn mc_report(&self) -> JsResult<JsValue> {
        match self.mc.as_ref().and_then(|m| m.report()) {
            Some(r) => to_js(r),
            None => Ok(JsValue::NULL),
        }
    }
    /// The FFT report (docs/MODEL.md §15 JSON) as a JS object.
    #[wasm_bindgen(js_name = fftReport)]
    pub fn fft_report(&self) -> JsResult<JsValue> {
        to_js(&self.fitted()?.fft)
    }
    /// Statistics over time as CSV (t, deterministic, mean, std, quantiles, LOO, Sobol).
    #[wasm_bindgen(js_name = statsCsv)]
    pub fn stats_csv(&self) -> JsResult<String> {
        if let Some(r) = &self.refined {
            return Ok(study::adaptive_stats_csv(&r.report));
        }
        Ok(self.fitted()?.stats_csv())
    }
    /// The heatmap as CSV: one row per time, one column per bin.
    #[wasm_bindgen(js_name = heatmapCsv)]
    pub fn heatmap_csv(&self) -> JsResult<String> {
        if let Some(r) = &self.refined {
            return Ok(study::heatmap_csv(&r.report.t, &r.report.pdf));
        }
        Ok(self.fitted()?.heatmap_csv())
    }

    // ---- Monte Carlo check: N direct simulations at random ζ (seeded) ----

    /// Runs Monte Carlo sample `k` of the config's `runs` (seeded, so every worker agrees).
    #[wasm_bindgen(js_name = runMonteCarlo)]
    pub fn run_monte_carlo(&mut self, k: usize) -> JsResult<Float64Array> {
        if self.mc_points.is_none() {
            let pts = study::mc_points(&self.plan, self.config.runs).map_err(js_err)?;
            self.mc_points = Some(pts);
        }
        let pts = self.mc_points.as_deref().unwrap_or_default();
        data::run_mc_sample(&self.plan, pts, k)
            .map(|t| encode(&t))
            .map_err(js_err)
    }

    /// Like `runMonteCarlo`, but returns only the study's output,
    /// `[T, t_0..t_{T-1}, y_0..y_{T-1}]`: 1/41 of the data to post, and all
    /// the check reads (`addMonteCarlo` takes either form).
    #[wasm_bindgen(js_name = runMonteCarloSeries)]
    pub fn run_monte_carlo_series(&mut self, k: usize) -> JsResult<Float64Array> {
        if self.mc_points.is_none() {
            let pts = study::mc_points(&self.plan, self.config.runs).map_err(js_err)?;
            self.mc_points = Some(pts);
        }
        let pts = self.mc_points.as_deref().unwrap_or_default();
        let tr = data::run_mc_sample(&self.plan, pts, k).map_err(js_err)?;
        Ok(Float64Array::from(data::pack_output(&tr, self.output).as_slice()))
    }
    #[wasm_bindgen(js_name = startMonteCarlo)]
    pub fn start_monte_carlo(&mut self, runs: f64) -> JsResult<()> {
        if !(runs.is_finite() && runs.fract() == 0.0 && (2.0..=100_000.0).contains(&runs)) {
            return Err(js_err(Error::new(
                "runs",
                format!("{runs} is not a whole number of runs in 2..=100000"),
            )));
        }
        self.fitted()?;
        self.mc = Some(McData::new(&self.plan, runs as usize).map_err(js_err)?);
        Ok(())
    }
    #[wasm_bindgen(js_name = addMonteCarlo)]
    pub fn add_monte_carlo(&mut self, k: usize, flat: &[f64]) -> JsResult<()> {
        let tr = decode_mc(self.output, self.plan.recorded(), flat).map_err(js_err)?;
        let mc = self
            .mc
            .as_mut()
            .ok_or_else(|| js_err(Error::new("runs", "call startMonteCarlo first")))?;
        mc.add(k, data::only(self.output, tr)).map_err(js_err)
    }
    /// Compares the Monte Carlo statistics with the surrogate's; returns the figures.
    #[wasm_bindgen(js_name = finishMonteCarlo)]
    pub fn finish_monte_carlo(&mut self) -> JsResult<JsValue> {
        let fitted = self
            .fitted
            .as_ref()
            .ok_or_else(|| js_err(Error::new("fit", "no fit yet")))?;
        let mc = self
            .mc
            .as_mut()
            .ok_or_else(|| js_err(Error::new("runs", "call startMonteCarlo first")))?;
        let cmp = mc.finish(&self.plan, &self.points, fitted).map_err(js_err)?;
        to_js(&cmp)
    }
    #[wasm_bindgen(js_name = drawMonteCarlo)]
    pub fn draw_monte_carlo(&self, canvas: HtmlCanvasElement, dpr: f64) -> JsResult<()> {
        let area = canvas_area(canvas).map_err(js_err)?;
        let mc = self
            .mc
            .as_ref()
            .ok_or_else(|| js_err(Error::new("runs", "no Monte Carlo run yet")))?;
        mc.chart().and_then(|c| c.draw(&area, dpr)).map_err(js_err)
    }
}

impl Study {
    /// The sample times and chosen output noted for the provisional picture
    /// of run `i` (None: the deterministic run), if noted. For tests.
    pub fn noted_output(&self, i: Option<usize>) -> Option<(Vec<f64>, Vec<f64>)> {
        self.provisional.noted(i)
    }
}

fn packed(meta: &str, data: &[f64]) -> JsResult<JsValue> {
    let o = js_sys::Object::new();
    js_sys::Reflect::set(&o, &"meta".into(), &JsValue::from_str(meta))?;
    js_sys::Reflect::set(&o, &"data".into(), &Float64Array::from(data).into())?;
    Ok(o.into())
}

/// A direct run from `runMonteCarlo` (whole) or `runMonteCarloSeries` (`output` only).
fn decode_mc(output: Output, recorded: &[Output], flat: &[f64]) -> Result<Trajectory, Error> {
    let n = flat.first().copied().unwrap_or(0.0);
    if n.is_finite() && n >= 1.0 && n.fract() == 0.0 && flat.len() == 1 + 2 * n as usize {
        let n = n as usize;
        let mut series = vec![Vec::new(); Output::ALL.len()];
        series[output as usize] = flat[1 + n..].to_vec();
        return Ok(Trajectory {
            t: flat[1..=n].to_vec(),
            series,
            stats: Default::default(),
            contact_lost: Vec::new(),
        });
    }
    decode("runs", recorded, flat)
}

/// The main thread's charts, drawn from the numbers a fit worker's
/// `Study.chartData()` / `mcChartData()` returned.
#[wasm_bindgen]
pub struct Charts {
    data: ChartData,
    mc: Option<McChart>,
    /// Built from the heatmap's numbers alone (`fromHeatmap`): only the
    /// heatmap draws.
    heatmap_only: bool,
}

#[wasm_bindgen]
impl Charts {
    #[wasm_bindgen(constructor)]
    pub fn new(meta: &str, data: &[f64]) -> JsResult<Charts> {
        Ok(Charts {
            data: ChartData::unpack(meta, data).map_err(js_err)?,
            mc: None,
            heatmap_only: false,
        })
    }
    /// Charts of the heatmap alone, from `heatmapData()`'s numbers (the
    /// page's build-time first picture): only `drawHeatmap` draws them.
    #[wasm_bindgen(js_name = fromHeatmap)]
    pub fn from_heatmap(meta: &str, data: &[f64]) -> JsResult<Charts> {
        Ok(Charts {
            data: ChartData::unpack_heatmap(meta, data).map_err(js_err)?,
            mc: None,
            heatmap_only: true,
        })
    }
    /// The heatmap's numbers, `{meta, data}`: two studies' are equal, bit
    /// for bit, exactly when their heatmaps draw the same.
    #[wasm_bindgen(js_name = heatmapData)]
    pub fn heatmap_data(&self) -> JsResult<JsValue> {
        let (meta, data) = self.data.pack_heatmap();
        packed(&meta, &data)
    }
    #[wasm_bindgen(getter, js_name = heatmapOnly)]
    pub fn is_heatmap_only(&self) -> bool {
        self.heatmap_only
    }
    /// The whole chart data, or the refusal of a heatmap-only `Charts`.
    fn whole(&self, chart: &str) -> JsResult<&ChartData> {
        if self.heatmap_only {
            return Err(js_err(Error::new(
                chart,
                "these charts hold the heatmap's numbers alone",
            )));
        }
        Ok(&self.data)
    }
    /// The Monte Carlo chart's numbers (`mcChartData()`), or clears them with null/undefined.
    #[wasm_bindgen(js_name = setMonteCarlo)]
    pub fn set_monte_carlo(&mut self, meta: Option<String>, data: Option<Vec<f64>>) -> JsResult<()> {
        self.mc = match (meta, data) {
            (Some(m), Some(d)) => Some(McChart::unpack(&m, &d).map_err(js_err)?),
            _ => None,
        };
        Ok(())
    }
    #[wasm_bindgen(getter, js_name = hasMonteCarlo)]
    pub fn has_monte_carlo(&self) -> bool {
        self.mc.is_some()
    }
    #[wasm_bindgen(js_name = drawHeatmap)]
    pub fn draw_heatmap(&self, canvas: HtmlCanvasElement, dpr: f64) -> JsResult<()> {
        self.data
            .draw_heatmap(&canvas_area(canvas).map_err(js_err)?, dpr)
            .map_err(js_err)
    }
    /// The heatmap over [t0, t1] only (the gallery's zoom windows).
    #[wasm_bindgen(js_name = drawHeatmapWindow)]
    pub fn draw_heatmap_window(&self, canvas: HtmlCanvasElement, dpr: f64, t0: f64, t1: f64) -> JsResult<()> {
        self.data
            .window(t0, t1)
            .map_err(js_err)?
            .draw_heatmap(&canvas_area(canvas).map_err(js_err)?, dpr)
            .map_err(js_err)
    }
    #[wasm_bindgen(js_name = drawSeries)]
    pub fn draw_series(&self, canvas: HtmlCanvasElement, dpr: f64) -> JsResult<()> {
        self.whole("time-series")?
            .draw_series(&canvas_area(canvas).map_err(js_err)?, dpr)
            .map_err(js_err)
    }
    #[wasm_bindgen(js_name = drawFft)]
    pub fn draw_fft(&self, canvas: HtmlCanvasElement, dpr: f64) -> JsResult<()> {
        self.whole("fft-plot")?
            .draw_fft(&canvas_area(canvas).map_err(js_err)?, dpr)
            .map_err(js_err)
    }
    #[wasm_bindgen(js_name = drawSobol)]
    pub fn draw_sobol(&self, canvas: HtmlCanvasElement, dpr: f64) -> JsResult<()> {
        self.whole("sobol-plot")?
            .draw_sobol(&canvas_area(canvas).map_err(js_err)?, dpr)
            .map_err(js_err)
    }
    #[wasm_bindgen(js_name = drawLoo)]
    pub fn draw_loo(&self, canvas: HtmlCanvasElement, dpr: f64, threshold: f64) -> JsResult<()> {
        self.whole("loo-plot")?
            .draw_loo(&canvas_area(canvas).map_err(js_err)?, dpr, threshold)
            .map_err(js_err)
    }
    /// One chart as an SVG document of `width` × `height` CSS pixels
    /// (`chart`: the page's canvas id or `wheelrail plot --chart`'s name):
    /// `study::chart_svg::svg`, so the same bytes `wheelrail plot` writes.
    pub fn svg(&self, chart: &str, width: f64, height: f64) -> JsResult<String> {
        let size = (
            chart_svg::size("width", width).map_err(js_err)?,
            chart_svg::size("height", height).map_err(js_err)?,
        );
        chart_svg::svg(self.whole("svg")?, chart, size).map_err(js_err)
    }
    /// Each chart's text alternative (what it shows and its key numbers),
    /// `{"pdf-heatmap": "…", "time-series": "…", …}`, written from the same
    /// numbers the charts draw; `loo_threshold` is the LOO chart's line.
    pub fn describe(&self, loo_threshold: f64) -> JsResult<JsValue> {
        let threshold = if loo_threshold.is_finite() && loo_threshold > 0.0 {
            loo_threshold
        } else {
            study::LOO_WARNING
        };
        to_js(&self.data.describe(threshold))
    }
    #[wasm_bindgen(js_name = drawMonteCarlo)]
    pub fn draw_monte_carlo(&self, canvas: HtmlCanvasElement, dpr: f64) -> JsResult<()> {
        let mc = self
            .mc
            .as_ref()
            .ok_or_else(|| js_err(Error::new("runs", "no Monte Carlo run yet")))?;
        mc.draw(&canvas_area(canvas).map_err(js_err)?, dpr)
            .map_err(js_err)
    }
}
