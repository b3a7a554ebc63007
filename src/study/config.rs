//! A study's configuration: the CLI's pce options as one object, also what
//! the page sends (docs/MODEL.md §15).

use super::fields::Fields;
use crate::error::{Error, Result};
use crate::signal::Window;
use crate::uq::pdf::PdfOptions;
use serde::Serialize;
use serde_json::Value;
use std::collections::BTreeMap;

/// An uncertain id with optional per-parameter δ, α, β (else the study's).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UncertainSpec {
    pub id: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub delta: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub beta: Option<f64>,
}

impl UncertainSpec {
    pub fn id(id: &str) -> Self {
        UncertainSpec {
            id: id.to_string(),
            delta: None,
            alpha: None,
            beta: None,
        }
    }
}

/// The spectrum settings (docs/MODEL.md §13; paper: rail displacement over 1.7–4 s).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FftConfig {
    pub series: String,
    /// Window start; `None` takes the paper's, see [`FftConfig::window`].
    pub t0: Option<f64>,
    /// Window end; `None` takes the paper's, see [`FftConfig::window`].
    pub t1: Option<f64>,
    pub window: String,
    pub peaks: usize,
}

impl Default for FftConfig {
    fn default() -> Self {
        FftConfig {
            series: "z_r".into(),
            t0: None,
            t1: None,
            window: "hann".into(),
            peaks: 5,
        }
    }
}

impl FftConfig {
    /// The taper named by `window`, refused by name when it is none of them.
    pub fn taper(&self) -> Result<Window> {
        self.window
            .parse()
            .map_err(|_| Error::new("window", format!("'{}' is not one of hann, rect", self.window)))
    }

    /// The window [t0, t1] for a run ending at `t_end`. Unset ends take the
    /// paper's 1.7–4 s; a run shorter than 4 s keeps the paper's proportion
    /// (the last 57.5 %, past the start-up transient), so a short run still
    /// has a default spectrum.
    pub fn window(&self, t_end: f64) -> (f64, f64) {
        let t1 = self.t1.unwrap_or(PAPER_WINDOW.1.min(t_end));
        let t0 = self.t0.unwrap_or(if t1 >= PAPER_WINDOW.1 {
            PAPER_WINDOW.0
        } else {
            t1 * PAPER_WINDOW.0 / PAPER_WINDOW.1
        });
        (t0, t1)
    }
}

/// The paper's FFT window (section 4.3), in s.
const PAPER_WINDOW: (f64, f64) = (1.7, 4.0);

/// Everything a study needs; field names are the CLI option names.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyConfig {
    pub preset: Option<String>,
    pub uncertain: Vec<UncertainSpec>,
    pub delta: f64,
    pub alpha: f64,
    pub beta: f64,
    pub order: usize,
    /// Q; `None` takes 3S for one parameter, 2S otherwise (the paper's 15/30/70).
    pub points: Option<usize>,
    pub scheme: String,
    pub seed: u64,
    pub output: String,
    pub bins: usize,
    pub samples: usize,
    pub range: Option<[f64; 2]>,
    /// Parameter values other than the defaults.
    pub set: BTreeMap<String, f64>,
    pub rtol: Option<f64>,
    pub atol: Option<f64>,
    pub fft: FftConfig,
    /// Direct simulations of the Monte Carlo check.
    pub runs: usize,
    /// The adaptive study (docs/adaptive.md): validate, refine, state each time's error.
    pub adaptive: bool,
    /// The KS error every time's PDF should reach, in (0, 1).
    pub target_error: f64,
    /// Budget of the adaptive study: every simulation, the design's included.
    pub max_runs: usize,
    /// The adaptive study's total Sobol indices from a pick-freeze design,
    /// within `max_runs`, where no surrogate gives them (`--sobol-total`,
    /// docs/adaptive.md "Total Sobol indices").
    pub sobol_total: bool,
}

impl Default for StudyConfig {
    fn default() -> Self {
        StudyConfig {
            preset: None,
            uncertain: Vec::new(),
            // Paper defaults: δ = 50 %, α = β = 1 (Beta(2, 2)), p = 4, Hammersley.
            delta: 0.5,
            alpha: 1.0,
            beta: 1.0,
            order: 4,
            points: None,
            scheme: "hammersley".into(),
            seed: 1,
            output: "mu_total".into(),
            bins: 10,
            samples: 5000,
            range: None,
            set: BTreeMap::new(),
            rtol: None,
            atol: None,
            fft: FftConfig::default(),
            runs: 200,
            adaptive: false,
            target_error: 0.05,
            max_runs: 1000,
            sobol_total: false,
        }
    }
}

impl StudyConfig {
    /// The PDF settings: bins, samples, range (None = the default) and seed.
    pub fn pdf_options(&self) -> PdfOptions {
        PdfOptions {
            bins: self.bins,
            samples: self.samples,
            range: self.range.map(|[lo, hi]| (lo, hi)),
            seed: self.seed,
            grid: false,
        }
    }

    /// Reads a config from JSON; every missing field takes its default and
    /// every error names its field.
    pub fn from_json(value: Value) -> Result<StudyConfig> {
        let d = StudyConfig::default();
        let mut f = Fields::new(value, "")?;
        let config = StudyConfig {
            preset: f.string("preset")?,
            uncertain: uncertain_list(&mut f)?,
            delta: f.f64("delta")?.unwrap_or(d.delta),
            alpha: f.f64("alpha")?.unwrap_or(d.alpha),
            beta: f.f64("beta")?.unwrap_or(d.beta),
            order: f.usize("order")?.unwrap_or(d.order),
            points: f.usize("points")?,
            scheme: f.string("scheme")?.unwrap_or(d.scheme),
            seed: f.u64("seed")?.unwrap_or(d.seed),
            output: f.string("output")?.unwrap_or(d.output),
            bins: f.usize("bins")?.unwrap_or(d.bins),
            samples: f.usize("samples")?.unwrap_or(d.samples),
            range: range(&mut f)?,
            set: set_map(&mut f)?,
            rtol: f.f64("rtol")?,
            atol: f.f64("atol")?,
            fft: fft(&mut f)?,
            runs: f.usize("runs")?.unwrap_or(d.runs),
            adaptive: flag(&mut f, "adaptive")?.unwrap_or(d.adaptive),
            target_error: f.f64("target_error")?.unwrap_or(d.target_error),
            max_runs: f.usize("max_runs")?.unwrap_or(d.max_runs),
            sobol_total: flag(&mut f, "sobol_total")?.unwrap_or(d.sobol_total),
        };
        f.finish()?;
        Ok(config)
    }
}

fn flag(f: &mut Fields, key: &str) -> Result<Option<bool>> {
    match f.take(key) {
        None | Some(Value::Null) => Ok(None),
        Some(Value::Bool(b)) => Ok(Some(b)),
        Some(v) => Err(f.wrong(key, "true or false", &v)),
    }
}

fn uncertain_list(f: &mut Fields) -> Result<Vec<UncertainSpec>> {
    let items = match f.take("uncertain") {
        None => return Ok(Vec::new()),
        // "marr,lateral" as the CLI writes it.
        Some(Value::String(s)) => {
            return Ok(s
                .split(',')
                .map(str::trim)
                .filter(|s| !s.is_empty())
                .map(UncertainSpec::id)
                .collect())
        }
        Some(Value::Array(items)) => items,
        Some(v) => return Err(f.wrong("uncertain", "a list of ids or {id, delta, alpha, beta}", &v)),
    };
    items
        .into_iter()
        .enumerate()
        .map(|(i, item)| match item {
            Value::String(id) => Ok(UncertainSpec::id(&id)),
            Value::Object(_) => {
                let mut g = Fields::new(item, &format!("uncertain[{i}]."))?;
                let id = g
                    .string("id")?
                    .ok_or_else(|| Error::new(g.name("id"), "missing"))?;
                let spec = UncertainSpec {
                    id,
                    delta: g.f64("delta")?,
                    alpha: g.f64("alpha")?,
                    beta: g.f64("beta")?,
                };
                g.finish()?;
                Ok(spec)
            }
            v => Err(Error::new(
                format!("uncertain[{i}]"),
                format!("expected an id or an object, got {v}"),
            )),
        })
        .collect()
}

fn range(f: &mut Fields) -> Result<Option<[f64; 2]>> {
    match f.take("range") {
        None => Ok(None),
        Some(Value::Array(v)) if v.len() == 2 => match (v[0].as_f64(), v[1].as_f64()) {
            (Some(lo), Some(hi)) => Ok(Some([lo, hi])),
            _ => Err(Error::new("range", "expected two numbers [lo, hi]")),
        },
        Some(v) => Err(f.wrong("range", "two numbers [lo, hi]", &v)),
    }
}

fn set_map(f: &mut Fields) -> Result<BTreeMap<String, f64>> {
    match f.take("set") {
        None => Ok(BTreeMap::new()),
        Some(Value::Object(m)) => m
            .into_iter()
            .map(|(k, v)| {
                v.as_f64()
                    .map(|x| (k.clone(), x))
                    .ok_or_else(|| Error::new(k, format!("expected a number, got {v}")))
            })
            .collect(),
        Some(v) => Err(f.wrong("set", "an object {id: value}", &v)),
    }
}

fn fft(f: &mut Fields) -> Result<FftConfig> {
    let d = FftConfig::default();
    let Some(v) = f.take("fft") else { return Ok(d) };
    let mut g = Fields::new(v, "fft.")?;
    let config = FftConfig {
        series: g.string("series")?.unwrap_or(d.series),
        t0: g.f64("t0")?,
        t1: g.f64("t1")?,
        window: g.string("window")?.unwrap_or(d.window),
        peaks: g.usize("peaks")?.unwrap_or(d.peaks),
    };
    g.finish()?;
    Ok(config)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn the_default_fft_window_is_the_papers_or_its_proportion() {
        let d = FftConfig::default();
        assert_eq!(d.window(4.0), (1.7, 4.0));
        assert_eq!(d.window(10.0), (1.7, 4.0));
        let (t0, t1) = d.window(2.0);
        assert!((t0 - 0.85).abs() < 1e-15 && t1 == 2.0);
        let set = FftConfig {
            t0: Some(0.5),
            t1: Some(1.5),
            ..d
        };
        assert_eq!(set.window(4.0), (0.5, 1.5));
    }

    #[test]
    fn defaults_and_fields_named_in_errors() {
        assert_eq!(StudyConfig::from_json(json!({})).unwrap(), StudyConfig::default());
        let c = StudyConfig::from_json(json!({"preset": "marr", "order": 3.0, "uncertain": "a,b"})).unwrap();
        assert_eq!(c.order, 3);
        assert_eq!(c.uncertain.len(), 2);
        assert_eq!(
            StudyConfig::from_json(json!({"order": "four"}))
                .unwrap_err()
                .field,
            "order"
        );
        assert_eq!(
            StudyConfig::from_json(json!({"bins": -3})).unwrap_err().field,
            "bins"
        );
        let a =
            StudyConfig::from_json(json!({"adaptive": true, "target_error": 0.1, "max_runs": 300})).unwrap();
        assert!(a.adaptive && a.target_error == 0.1 && a.max_runs == 300 && !a.sobol_total);
        assert!(
            StudyConfig::from_json(json!({"sobol_total": true}))
                .unwrap()
                .sobol_total
        );
        for (k, v) in [
            ("adaptive", json!("yes")),
            ("sobol_total", json!(1)),
            ("target_error", json!("x")),
            ("max_runs", json!(-1)),
        ] {
            assert_eq!(StudyConfig::from_json(json!({ k: v })).unwrap_err().field, k);
        }
        assert_eq!(
            StudyConfig::from_json(json!({"colour": 1})).unwrap_err().field,
            "colour"
        );
        assert_eq!(
            StudyConfig::from_json(json!({"fft": {"t0": "x"}}))
                .unwrap_err()
                .field,
            "fft.t0"
        );
        let e = StudyConfig::from_json(json!({"uncertain": [{"id": "marr", "delta": "big"}]})).unwrap_err();
        assert_eq!(e.field, "uncertain[0].delta");
        assert_eq!(
            StudyConfig::from_json(json!({"set": {"marr": "x"}}))
                .unwrap_err()
                .field,
            "marr"
        );
    }
}
