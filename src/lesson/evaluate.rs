//! Measuring a claim with the engine's own public functions: the nominal
//! run (`model::simulate`), its spectrum and peaks (`study::fft_report`, the
//! code of `wheelrail fft` and the page), the paper's study
//! (`study::analyse`) and the adaptive one (`study::adaptive_study`).
//!
//! A [`Checker`] keeps each run and study it made, by setting, so the claims
//! of one check that share a setting share its run. Natively the studies
//! run their points on all cores (rayon); in wasm the same code runs them
//! one after another, with the same numbers.

use super::claim::{Claim, ErrorMeasure, Quantity, Reduce, Relation, Span, Stat};
use super::error::{LessonError, LessonResult};
use super::expectation::{number, Expectation, Order};
use super::setting::Setting;
use super::study_report::StudyReport;
use crate::error::{Error, Result};
use crate::model::{simulate, Output, Trajectory};
use crate::study::{fft_report, FftConfig};
use serde::Serialize;
use std::collections::HashMap;
use std::rc::Rc;

/// A claim with its measured value and whether it holds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Checked {
    pub id: String,
    pub text: String,
    pub kind: &'static str,
    /// None when there is nothing to measure (no spectral peak in the band).
    pub value: Option<f64>,
    /// The expectation in words, e.g. `40 ± 0.5`.
    pub expected: String,
    pub unit: Option<String>,
    pub holds: bool,
    /// A `compare` by order: the value is 1 when the relation is true, else 0.
    #[serde(skip)]
    pub relation: bool,
}

impl Checked {
    /// `measured 40.02 Hz, expected 40 ± 0.5 Hz: holds`.
    pub fn summary(&self) -> String {
        let unit = self.unit.as_deref().map(|u| format!(" {u}")).unwrap_or_default();
        let measured = match (self.value, self.relation) {
            (None, _) => "nothing (no spectral peak in the band)".to_string(),
            (Some(v), true) => format!("{}", v == 1.0),
            (Some(v), false) => format!("{}{unit}", number(v)),
        };
        let expected = if self.relation {
            self.expected.clone()
        } else {
            format!("{}{unit}", self.expected)
        };
        let verdict = if self.holds { "holds" } else { "DOES NOT HOLD" };
        format!("measured {measured}, expected {expected}: {verdict}")
    }
}

/// The runs and studies made so far, by setting.
#[derive(Default)]
pub struct Checker {
    runs: HashMap<String, Rc<Trajectory>>,
    studies: HashMap<String, Rc<StudyReport>>,
}

impl Checker {
    pub fn new() -> Checker {
        Checker::default()
    }

    /// How many runs and studies are kept.
    pub fn cached(&self) -> usize {
        self.runs.len() + self.studies.len()
    }

    /// Measures `claim`; a run or a study the engine refuses is named with the claim's line.
    pub fn check(&mut self, claim: &Claim) -> LessonResult<Checked> {
        let value = self
            .measure(&claim.quantity)
            .map_err(|e| LessonError::at(claim.line, &format!("claim '{}'", claim.id), e))?;
        Ok(Checked {
            id: claim.id.clone(),
            text: claim.text.clone(),
            kind: claim.kind(),
            value,
            expected: claim.expectation.describe(),
            unit: claim.unit.clone(),
            holds: value.is_some_and(|v| claim.expectation.holds(v)),
            relation: matches!(claim.expectation, Expectation::Relation(_)),
        })
    }

    /// The quantity's value; `None` where a peak is asked in a band without one.
    pub fn measure(&mut self, q: &Quantity) -> Result<Option<f64>> {
        let v = match q {
            Quantity::Peak {
                setting,
                series,
                window,
                band,
                window_fn,
            } => return self.peak(setting, *series, *window, *band, window_fn),
            Quantity::Value {
                setting,
                series,
                span,
                stat,
            } => self.value(setting, *series, *span, *stat)?,
            Quantity::Sobol { setting, input, span } => {
                let study = self.study(setting)?;
                reduce(study.t(), &study.sobol_first(input)?, *span)?
            }
            Quantity::Error { setting, measure } => self.error_measure(setting, *measure)?,
            Quantity::Compare { a, b, relation } => {
                let (Some(a), Some(b)) = (self.measure(a)?, self.measure(b)?) else {
                    return Ok(None);
                };
                compare(a, b, *relation)?
            }
        };
        finite(v).map(Some)
    }

    /// The largest peak (in `band`, if given) of the nominal run's spectrum,
    /// as `wheelrail fft` finds it.
    fn peak(
        &mut self,
        setting: &Setting,
        series: Output,
        window: (f64, f64),
        band: Option<(f64, f64)>,
        window_fn: &str,
    ) -> Result<Option<f64>> {
        let fft = FftConfig {
            series: series.id().to_string(),
            t0: Some(window.0),
            t1: Some(window.1),
            window: window_fn.to_string(),
            // Every peak: the band's largest may be far down the list.
            peaks: usize::MAX,
        };
        let report = fft_report(&fft, &*self.nominal(setting)?, None)?;
        let in_band = |f: f64| band.is_none_or(|(lo, hi)| (lo..=hi).contains(&f));
        Ok(report.peaks.iter().map(|p| p.f).find(|&f| in_band(f)))
    }

    /// The nominal run's series, or a statistic of the setting's study.
    fn value(&mut self, setting: &Setting, series: Output, span: Span, stat: Stat) -> Result<f64> {
        if stat == Stat::Nominal {
            let run = self.nominal(setting)?;
            return reduce(&run.t, run.get(series), span);
        }
        let study = self.study(setting)?;
        reduce(study.t(), study.statistic(stat), span)
    }

    fn error_measure(&mut self, setting: &Setting, measure: ErrorMeasure) -> Result<f64> {
        let report = self.study(setting)?;
        let adaptive = report.adaptive()?;
        let max = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Ok(match measure {
            ErrorMeasure::StatedMax => max(&adaptive.pdf_error),
            ErrorMeasure::LooMax => max(&adaptive.loo_error),
            ErrorMeasure::Runs => adaptive.runs as f64,
        })
    }

    /// The nominal run of `setting`, made once per distinct model and tolerances.
    fn nominal(&mut self, setting: &Setting) -> Result<Rc<Trajectory>> {
        let key = setting.nominal_key();
        if let Some(run) = self.runs.get(&key) {
            return Ok(run.clone());
        }
        let (model, options) = setting.nominal_model()?;
        let run = Rc::new(simulate(&model, &options)?);
        self.runs.insert(key, run.clone());
        Ok(run)
    }

    /// The study of `setting` (the paper's, or the adaptive one), made once per config.
    fn study(&mut self, setting: &Setting) -> Result<Rc<StudyReport>> {
        let key = setting.study_key();
        if let Some(s) = self.studies.get(&key) {
            return Ok(s.clone());
        }
        let study = Rc::new(StudyReport::run(&setting.config)?);
        self.studies.insert(key, study.clone());
        Ok(study)
    }
}

fn compare(a: f64, b: f64, relation: Relation) -> Result<f64> {
    Ok(match relation {
        Relation::Order(Order::Greater) => f64::from(u8::from(a > b)),
        Relation::Order(Order::Less) => f64::from(u8::from(a < b)),
        Relation::Difference => a - b,
        Relation::Ratio if b == 0.0 => {
            return Err(Error::new("relation", format!("ratio: b is 0 (a = {a})")));
        }
        Relation::Ratio => a / b,
    })
}

fn finite(v: f64) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::new(
            "value",
            format!(
                "the measured value is {v}, not a number (e.g. a Sobol index where the output does not vary)"
            ),
        ))
    }
}

/// The sample of `y` nearest to a time, or `y` over a window reduced to one number.
pub fn reduce(t: &[f64], y: &[f64], span: Span) -> Result<f64> {
    match span {
        Span::At(at) => {
            let k = nearest(t, at).ok_or_else(|| Error::new("at", "the run has no samples"))?;
            Ok(y[k])
        }
        Span::Over(t0, t1, how) => {
            let ks: Vec<usize> = (0..t.len().min(y.len()))
                .filter(|&k| t[k] >= t0 && t[k] <= t1)
                .collect();
            if ks.is_empty() {
                return Err(Error::new("over", format!("no sample time in [{t0}, {t1}] s")));
            }
            Ok(reduce_window(t, y, &ks, how))
        }
    }
}

fn nearest(t: &[f64], at: f64) -> Option<usize> {
    (0..t.len()).min_by(|&i, &j| (t[i] - at).abs().total_cmp(&(t[j] - at).abs()))
}

fn reduce_window(t: &[f64], y: &[f64], ks: &[usize], how: Reduce) -> f64 {
    // The first of equal extremes, as a reader scanning the chart would name it.
    let arg = |better: fn(f64, f64) -> bool| {
        ks.iter()
            .copied()
            .fold(ks[0], |best, k| if better(y[k], y[best]) { k } else { best })
    };
    let (kmax, kmin) = (arg(|a, b| a > b), arg(|a, b| a < b));
    match how {
        Reduce::Max => y[kmax],
        Reduce::Min => y[kmin],
        Reduce::Range => y[kmax] - y[kmin],
        Reduce::Argmax => t[kmax],
        Reduce::Argmin => t[kmin],
        Reduce::Mean => ks.iter().map(|&k| y[k]).sum::<f64>() / ks.len() as f64,
    }
}
