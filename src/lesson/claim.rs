//! A `claim` block: what it measures (its kind and fields), in which
//! setting, and what it expects. Everything is checked here, before any
//! run: ids of outputs and inputs, times within the run, the setting.

use super::error::{LessonError, LessonResult};
use super::expectation::{Expectation, Order};
use super::fields::Fields;
use super::setting::{Adaptive, Setting};
use crate::model::Output;
use serde_json::Value;

/// The claim kinds, as `"kind"` names them.
pub const KINDS: [&str; 5] = ["peak", "value", "compare", "sobol", "error"];

/// One claim of a lesson.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    pub id: String,
    pub text: String,
    pub line: usize,
    pub unit: Option<String>,
    /// A check question whose answer is the measured value.
    pub ask: Option<String>,
    pub quantity: Quantity,
    pub expectation: Expectation,
}

/// What a claim measures.
#[derive(Debug, Clone, PartialEq)]
pub enum Quantity {
    /// The frequency of the largest spectral peak of the nominal run.
    Peak {
        setting: Box<Setting>,
        series: Output,
        window: (f64, f64),
        band: Option<(f64, f64)>,
        window_fn: String,
    },
    /// An output's value (or a statistic of it) at a time or reduced over a window.
    Value {
        setting: Box<Setting>,
        series: Output,
        span: Span,
        stat: Stat,
    },
    /// The first-order Sobol index of one input.
    Sobol {
        setting: Box<Setting>,
        input: String,
        span: Span,
    },
    /// A number of the adaptive study.
    Error {
        setting: Box<Setting>,
        measure: ErrorMeasure,
    },
    /// Two quantities against each other.
    Compare {
        a: Box<Quantity>,
        b: Box<Quantity>,
        relation: Relation,
    },
}

/// A time, or a window reduced to one number.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Span {
    At(f64),
    Over(f64, f64, Reduce),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reduce {
    Max,
    Min,
    Mean,
    Range,
    Argmax,
    Argmin,
}

/// Which number of the output: the deterministic run's, or a study's statistic.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stat {
    Nominal,
    Mean,
    Std,
    Q05,
    Q50,
    Q95,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorMeasure {
    StatedMax,
    LooMax,
    Runs,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Relation {
    Order(Order),
    Ratio,
    Difference,
}

impl Claim {
    /// Reads the claim block that starts on `line`.
    pub fn from_json(value: Value, line: usize) -> LessonResult<Claim> {
        let id = value.get("id").and_then(Value::as_str).unwrap_or("").to_string();
        let mut f = Fields::new(value, line, &format!("claim '{id}'"))?;
        let id = f.required_string("id")?;
        let text = f.required_string("text")?;
        let kind = f.required_string("kind")?;
        let outer = f.take("setting");
        let quantity = Quantity::read(&kind, &mut f, outer.as_ref())?;
        let expectation = match &quantity {
            Quantity::Compare {
                relation: Relation::Order(o),
                ..
            } => Expectation::Relation(*o),
            _ => Expectation::read(&mut f)?,
        };
        let claim = Claim {
            id,
            text,
            line,
            unit: f.string("unit")?,
            ask: f.string("ask")?,
            quantity,
            expectation,
        };
        f.finish()?;
        Ok(claim)
    }

    pub fn kind(&self) -> &'static str {
        self.quantity.kind()
    }
}

impl Quantity {
    pub fn kind(&self) -> &'static str {
        match self {
            Quantity::Peak { .. } => "peak",
            Quantity::Value { .. } => "value",
            Quantity::Sobol { .. } => "sobol",
            Quantity::Error { .. } => "error",
            Quantity::Compare { .. } => "compare",
        }
    }

    /// The fields of a claim of `kind` (or of one part of a `compare`);
    /// a part without its own setting takes `outer`.
    fn read(kind: &str, f: &mut Fields, outer: Option<&Value>) -> LessonResult<Quantity> {
        let own = f.take("setting");
        let given = own.as_ref().or(outer);
        let (line, context) = (f.line(), format!("{}: setting", f.context()));
        let setting = |adaptive| {
            Setting::from_json(given, adaptive)
                .map(Box::new)
                .map_err(|e| LessonError::at(line, &context, e))
        };
        match kind {
            "peak" => read_peak(f, setting(Adaptive::AsGiven)?),
            "value" => read_value(f, setting(Adaptive::AsGiven)?),
            "sobol" => read_sobol(f, setting(Adaptive::AsGiven)?),
            "error" => read_error(f, setting(Adaptive::Forced)?),
            "compare" => read_compare(f, given),
            other => Err(f.error(
                "kind",
                format!("'{other}' is not a claim kind (one of {})", KINDS.join(", ")),
            )),
        }
    }
}

fn read_peak(f: &mut Fields, setting: Box<Setting>) -> LessonResult<Quantity> {
    let series = output(f, "series", None)?;
    let window = f
        .interval("window")?
        .ok_or_else(|| f.error("window", "missing ([t0, t1] in s)"))?;
    within_run(f, "window", &setting, window.0)?;
    within_run(f, "window", &setting, window.1)?;
    let band = match (f.f64("near")?, f.f64("band")?) {
        (None, None) => None,
        (Some(near), Some(band)) if band > 0.0 => Some((near - band, near + band)),
        (Some(_), Some(band)) => return Err(f.error("band", format!("{band} must be above 0"))),
        (Some(_), None) => return Err(f.error("band", "missing (\"near\" needs a half-width)")),
        (None, Some(_)) => return Err(f.error("near", "missing (\"band\" needs a centre)")),
    };
    let window_fn = f.string("window_fn")?.unwrap_or_else(|| "hann".into());
    if window_fn.parse::<crate::signal::Window>().is_err() {
        return Err(f.error("window_fn", format!("'{window_fn}' is not one of hann, rect")));
    }
    Ok(Quantity::Peak {
        setting,
        series,
        window,
        band,
        window_fn,
    })
}

fn read_value(f: &mut Fields, setting: Box<Setting>) -> LessonResult<Quantity> {
    let series = output(f, "series", None)?;
    let stat = match f.string("stat")?.as_deref() {
        None | Some("nominal") => Stat::Nominal,
        Some("mean") => Stat::Mean,
        Some("std") => Stat::Std,
        Some("q05") => Stat::Q05,
        Some("q50") => Stat::Q50,
        Some("q95") => Stat::Q95,
        Some(other) => {
            return Err(f.error(
                "stat",
                format!("'{other}' is not one of nominal, mean, std, q05, q50, q95"),
            ))
        }
    };
    let mut setting = setting;
    if stat != Stat::Nominal {
        needs_uncertain(f, &setting)?;
        // The study is of the claim's series.
        setting.config.output = series.id().to_string();
    }
    let reduces: &[&str] = &["max", "min", "mean", "range", "argmax", "argmin"];
    let span = read_span(f, &setting, reduces)?;
    Ok(Quantity::Value {
        setting,
        series,
        span,
        stat,
    })
}

fn read_sobol(f: &mut Fields, mut setting: Box<Setting>) -> LessonResult<Quantity> {
    needs_uncertain(f, &setting)?;
    let input = f.required_string("input")?;
    let ids = setting.uncertain_ids();
    if !ids.contains(&input.as_str()) {
        return Err(f.error(
            "input",
            format!(
                "'{input}' is not an uncertain input of the setting ({})",
                ids.join(", ")
            ),
        ));
    }
    let studied = output(f, "output", Some(&setting.config.output))?;
    setting.config.output = studied.id().to_string();
    let span = read_span(f, &setting, &["mean", "min", "max"])?;
    Ok(Quantity::Sobol { setting, input, span })
}

fn read_error(f: &mut Fields, setting: Box<Setting>) -> LessonResult<Quantity> {
    needs_uncertain(f, &setting)?;
    let measure = match f.required_string("measure")?.as_str() {
        "stated_max" => ErrorMeasure::StatedMax,
        "loo_max" => ErrorMeasure::LooMax,
        "runs" => ErrorMeasure::Runs,
        other => {
            return Err(f.error(
                "measure",
                format!("'{other}' is not one of stated_max, loo_max, runs"),
            ))
        }
    };
    Ok(Quantity::Error { setting, measure })
}

fn read_compare(f: &mut Fields, outer: Option<&Value>) -> LessonResult<Quantity> {
    let relation = match f.required_string("relation")?.as_str() {
        "a>b" => Relation::Order(Order::Greater),
        "a<b" => Relation::Order(Order::Less),
        "ratio" => Relation::Ratio,
        "difference" => Relation::Difference,
        other => {
            return Err(f.error(
                "relation",
                format!("'{other}' is not one of a>b, a<b, ratio, difference"),
            ))
        }
    };
    let a = read_part(f, "a", outer)?;
    let b = read_part(f, "b", outer)?;
    Ok(Quantity::Compare {
        a: Box::new(a),
        b: Box::new(b),
        relation,
    })
}

/// One side of a `compare`: `{ setting, kind, …that kind's fields }`.
fn read_part(f: &mut Fields, key: &str, outer: Option<&Value>) -> LessonResult<Quantity> {
    let value = f.take(key).ok_or_else(|| f.error(key, "missing"))?;
    let context = format!("{} {key}", f.context());
    let mut part = Fields::new(value, f.line(), &context)?;
    let kind = part.required_string("kind")?;
    if kind == "compare" {
        return Err(part.error("kind", "a compare's part cannot be a compare"));
    }
    let q = Quantity::read(&kind, &mut part, outer)?;
    part.finish()?;
    Ok(q)
}

/// `at` (a time) or `over` [t0, t1] with `reduce` (one of `reduces`).
fn read_span(f: &mut Fields, setting: &Setting, reduces: &[&str]) -> LessonResult<Span> {
    match (f.f64("at")?, f.interval("over")?) {
        (Some(t), None) => {
            within_run(f, "at", setting, t)?;
            Ok(Span::At(t))
        }
        (None, Some((t0, t1))) => {
            within_run(f, "over", setting, t0)?;
            within_run(f, "over", setting, t1)?;
            let reduce = f.required_string("reduce")?;
            if !reduces.contains(&reduce.as_str()) {
                return Err(f.error(
                    "reduce",
                    format!("'{reduce}' is not one of {}", reduces.join(", ")),
                ));
            }
            Ok(Span::Over(t0, t1, reduce_of(&reduce)))
        }
        (Some(_), Some(_)) => Err(f.error("over", "give either \"at\" or \"over\", not both")),
        (None, None) => Err(f.error(
            "at",
            "missing: give \"at\" (a time) or \"over\" [t0, t1] with \"reduce\"",
        )),
    }
}

fn reduce_of(id: &str) -> Reduce {
    match id {
        "max" => Reduce::Max,
        "min" => Reduce::Min,
        "range" => Reduce::Range,
        "argmax" => Reduce::Argmax,
        "argmin" => Reduce::Argmin,
        _ => Reduce::Mean,
    }
}

/// The output `key` names (or `default`), refused unless it is an output id.
fn output(f: &mut Fields, key: &str, default: Option<&str>) -> LessonResult<Output> {
    let id = match (f.string(key)?, default) {
        (Some(id), _) => id,
        (None, Some(d)) => d.to_string(),
        (None, None) => return Err(f.error(key, "missing (an output id, e.g. mu_total, F_n, z_r)")),
    };
    Output::from_id(&id).ok_or_else(|| {
        f.error(
            key,
            format!("'{id}' is not an output id (e.g. mu_total, F_n, z_r)"),
        )
    })
}

fn within_run(f: &Fields, key: &str, setting: &Setting, t: f64) -> LessonResult<()> {
    let t_end = setting.params.t_end;
    if (0.0..=t_end).contains(&t) {
        Ok(())
    } else {
        Err(f.error(key, format!("{t} s is outside the run [0, {t_end}] s")))
    }
}

fn needs_uncertain(f: &Fields, setting: &Setting) -> LessonResult<()> {
    if setting.config.uncertain.is_empty() {
        Err(f.error(
            "setting",
            "this kind needs at least one uncertain input (\"uncertain\": [\"marr\"])",
        ))
    } else {
        Ok(())
    }
}
