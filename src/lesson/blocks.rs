//! The `predict` and `setup` blocks: checked field by field, as claims are.

use super::error::{LessonError, LessonResult};
use super::fields::Fields;
use super::setting::{Adaptive, Setting};
use crate::study::ViewState;
use serde_json::Value;

/// A `predict` block's id and the claim whose value answers it, if any.
pub struct Predict {
    pub id: String,
    pub answer: Option<String>,
}

/// Checks a `predict` block: a question with `choices` (at least two
/// strings) or a `number` (`{ "unit": … }`), and an optional `answer`.
pub fn read_predict(value: Value, line: usize) -> LessonResult<Predict> {
    let mut f = Fields::new(value.clone(), line, &format!("predict '{}'", id_of(&value)))?;
    let id = f.required_string("id")?;
    f.required_string("question")?;
    match (f.take("choices"), f.take("number")) {
        (Some(Value::Array(c)), None) if c.len() >= 2 && c.iter().all(Value::is_string) => {}
        (Some(c), None) => return Err(f.error("choices", format!("expected at least two strings, got {c}"))),
        (None, Some(n)) => read_number(n, line, &id)?,
        (Some(_), Some(_)) => {
            return Err(f.error("number", "give either \"choices\" or \"number\", not both"))
        }
        (None, None) => return Err(f.error("choices", "missing: give \"choices\" or \"number\"")),
    }
    let answer = f.string("answer")?;
    f.finish()?;
    Ok(Predict { id, answer })
}

fn read_number(value: Value, line: usize, id: &str) -> LessonResult<()> {
    let mut n = Fields::new(value, line, &format!("predict '{id}': number"))?;
    n.string("unit")?;
    n.finish()
}

/// Checks a `setup` block (`id`, `label`, `state`) and returns its id. The
/// state is read as the page reads it (the adaptive study unless it says
/// `"adaptive": false`, the paper's spectrum window 1.7–4 s unless it gives
/// one), and every setting the view state or the parameters refuse is named.
pub fn read_setup(value: Value, line: usize) -> LessonResult<String> {
    let mut f = Fields::new(value.clone(), line, &format!("setup '{}'", id_of(&value)))?;
    let id = f.required_string("id")?;
    f.required_string("label")?;
    let state = f
        .take("state")
        .ok_or_else(|| f.error("state", "missing (a partial view state)"))?;
    let view = ViewState::from_json(state.clone()).map_err(|e| f.error("state", e))?;
    let setting = Setting::from_json(Some(&state), Adaptive::AsGiven).map_err(|e| f.error("state", e))?;
    let t_end = setting.params.t_end;
    let (t0, t1) = (view.fft.t0, view.fft.t1);
    if !(0.0 <= t0 && t0 < t1 && t1 <= t_end) {
        return Err(f.error(
            "state",
            format!("fft window [{t0}, {t1}] s is not within the run [0, {t_end}] s: give fft.t0 and fft.t1"),
        ));
    }
    f.finish()?;
    Ok(id)
}

/// The block's `id` for messages, before it is checked.
pub fn id_of(value: &Value) -> &str {
    value.get("id").and_then(Value::as_str).unwrap_or("")
}

/// Refuses an id used twice among blocks of one kind.
pub fn unique(seen: &mut Vec<String>, id: &str, kind: &str, line: usize) -> LessonResult<()> {
    if seen.iter().any(|s| s == id) {
        return Err(LessonError::new(
            line,
            format!("{kind} '{id}': the id is used twice in this file"),
        ));
    }
    seen.push(id.to_string());
    Ok(())
}
