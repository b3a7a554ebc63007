//! The page's view state: what its controls hold, what its URL carries,
//! what `wheelrail.getState()` returns and its "Whole result (JSON)"
//! download wraps. Implemented here to the letter of `www/state.js`
//! (`DEFAULTS`, `normalize`, `toQuery`, `fromQuery`, `toConfig`), so a
//! study moves between the page and the command line both ways: a state
//! file runs with `wheelrail pce --config`, and `wheelrail url` /
//! `wheelrail config --from-url` turn a state into a page link and back.
//!
//! Where state.js keeps a bad value for the engine to refuse later, this
//! refuses it at once, naming the field as the engine would.

use super::config::StudyConfig;
use super::fields::Fields;
use super::presets::preset as preset_ids;
use crate::error::{Error, Result};
use serde::Serialize;
use serde_json::{json, Map, Value};
use std::collections::BTreeMap;

/// An uncertain parameter of the view: the page draws α = β.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ViewInput {
    pub id: String,
    pub delta: f64,
    pub alpha: f64,
}

/// The spectrum controls of the view.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ViewFft {
    pub series: String,
    pub t0: f64,
    pub t1: f64,
    pub window: String,
}

/// The whole view state, field for field the object `getState()` returns
/// (and in its order, so the JSON reads the same).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ViewState {
    /// A preset's name, or empty for a hand-made selection (the label only:
    /// `uncertain` is what runs).
    pub preset: String,
    pub uncertain: Vec<ViewInput>,
    pub order: usize,
    pub points: Option<usize>,
    pub scheme: String,
    pub seed: u64,
    pub bins: usize,
    pub samples: usize,
    pub range: Option<[f64; 2]>,
    pub output: String,
    pub fft: ViewFft,
    pub set: BTreeMap<String, f64>,
    pub adaptive: bool,
    pub target_error: f64,
    pub max_runs: usize,
    /// The adaptive study's total Sobol indices from a pick-freeze design
    /// within `max_runs` (the page's box, the CLI's `--sobol-total`).
    pub sobol_total: bool,
    pub embed: bool,
}

/// δ and α of an uncertain parameter the view lists by id alone.
const INPUT_DELTA: f64 = 0.5;
const INPUT_ALPHA: f64 = 1.0;

impl Default for ViewState {
    /// state.js's `DEFAULTS`.
    fn default() -> Self {
        ViewState {
            preset: "marr".into(),
            uncertain: vec![ViewInput {
                id: "marr".into(),
                delta: INPUT_DELTA,
                alpha: INPUT_ALPHA,
            }],
            order: 4,
            points: None,
            scheme: "hammersley".into(),
            seed: 1,
            bins: 10,
            samples: 5000,
            range: None,
            output: "mu_total".into(),
            fft: ViewFft {
                series: "z_r".into(),
                t0: 1.7,
                t1: 4.0,
                window: "hann".into(),
            },
            set: BTreeMap::new(),
            // The adaptive study is the page's default: its picture states its error.
            adaptive: true,
            target_error: 0.05,
            max_runs: 1000,
            sobol_total: false,
            embed: false,
        }
    }
}

/// The URL's keys that carry a view (state.js's `fromQuery`); `embed` alone does not.
const VIEW_KEYS: [&str; 19] = [
    "preset",
    "u",
    "order",
    "points",
    "scheme",
    "seed",
    "bins",
    "samples",
    "range",
    "output",
    "fft",
    "t0",
    "t1",
    "window",
    "set",
    "adaptive",
    "target_error",
    "max_runs",
    "sobol_total",
];

impl ViewState {
    /// A (partial) state as JSON, its missing fields filled with the
    /// defaults (state.js's `normalize`); a page's "Whole result (JSON)"
    /// download `{state, config, summary, pce, fft}` gives its `state`.
    /// Unknown fields and values of the wrong kind are refused by name.
    pub fn from_json(value: Value) -> Result<ViewState> {
        match value {
            Value::Object(mut m) if matches!(m.get("state"), Some(Value::Object(_))) => {
                let state = m.remove("state").unwrap_or(Value::Null);
                let mut rest = Fields::new(Value::Object(m), "")?;
                for key in ["config", "summary", "pce", "fft"] {
                    rest.take(key);
                }
                rest.finish()?;
                Self::normalize(state)
            }
            v => Self::normalize(v),
        }
    }

    fn normalize(value: Value) -> Result<ViewState> {
        let d = ViewState::default();
        let given = |key: &str| value.get(key).is_some();
        // An explicit selection without a preset is a hand-made one.
        let (preset_given, uncertain_given) = (given("preset"), given("uncertain"));
        let mut f = Fields::new(value, "")?;
        let preset = match f.string("preset")? {
            Some(p) => p,
            None if preset_given || uncertain_given => String::new(),
            None => d.preset,
        };
        if !preset.is_empty() && preset_ids(&preset).is_none() {
            return Err(Error::new(
                "preset",
                format!("'{preset}' is not one of the paper's cases (e.g. marr, a+b, marr+track_stiffness+sleeper_distance)"),
            ));
        }
        let state = ViewState {
            uncertain: match f.take("uncertain") {
                // a preset named without its inputs studies the preset's inputs, not the default's
                None if preset_given && !preset.is_empty() => preset_inputs(&preset),
                None => d.uncertain,
                Some(Value::Array(items)) => items
                    .into_iter()
                    .enumerate()
                    .map(|(i, item)| view_input(i, item))
                    .collect::<Result<_>>()?,
                Some(v) => return Err(f.wrong("uncertain", "a list of ids or {id, delta, alpha}", &v)),
            },
            order: f.usize("order")?.unwrap_or(d.order),
            points: f.usize("points")?,
            scheme: f.string("scheme")?.unwrap_or(d.scheme),
            seed: f.u64("seed")?.unwrap_or(d.seed),
            bins: f.usize("bins")?.unwrap_or(d.bins),
            samples: f.usize("samples")?.unwrap_or(d.samples),
            range: range(&mut f)?,
            output: f.string("output")?.unwrap_or(d.output),
            fft: view_fft(f.take("fft"), d.fft)?,
            set: set_map(f.take("set"))?,
            adaptive: flag(&mut f, "adaptive")?.unwrap_or(d.adaptive),
            target_error: f.f64("target_error")?.unwrap_or(d.target_error),
            max_runs: f.usize("max_runs")?.unwrap_or(d.max_runs),
            sobol_total: flag(&mut f, "sobol_total")?.unwrap_or(d.sobol_total),
            embed: flag(&mut f, "embed")?.unwrap_or(d.embed),
            preset,
        };
        f.finish()?;
        Ok(state)
    }

    /// The URL query string, `?…`, exactly as state.js's `toQuery` writes it.
    pub fn to_query(&self) -> String {
        let mut q: Vec<(&str, String)> = Vec::new();
        if !self.preset.is_empty() {
            q.push(("preset", self.preset.clone()));
        }
        let u: Vec<String> = self
            .uncertain
            .iter()
            .map(|u| format!("{}:{}:{}", u.id, js_number(u.delta), js_number(u.alpha)))
            .collect();
        q.push(("u", u.join(",")));
        q.push(("order", self.order.to_string()));
        if let Some(p) = self.points {
            q.push(("points", p.to_string()));
        }
        q.push(("scheme", self.scheme.clone()));
        q.push(("seed", self.seed.to_string()));
        q.push(("bins", self.bins.to_string()));
        q.push(("samples", self.samples.to_string()));
        if let Some([lo, hi]) = self.range {
            q.push(("range", format!("{},{}", js_number(lo), js_number(hi))));
        }
        q.push(("output", self.output.clone()));
        q.push(("fft", self.fft.series.clone()));
        q.push(("t0", js_number(self.fft.t0)));
        q.push(("t1", js_number(self.fft.t1)));
        q.push(("window", self.fft.window.clone()));
        if !self.set.is_empty() {
            let set: Vec<String> = self
                .set
                .iter()
                .map(|(id, v)| format!("{id}:{}", js_number(*v)))
                .collect();
            q.push(("set", set.join(",")));
        }
        // The adaptive study is the default: `adaptive=0` asks for the paper's
        // method alone, and its settings are carried only where they differ
        // from their defaults, so a default link stays short.
        let d = ViewState::default();
        if self.adaptive {
            if self.target_error != d.target_error {
                q.push(("target_error", js_number(self.target_error)));
            }
            if self.max_runs != d.max_runs {
                q.push(("max_runs", self.max_runs.to_string()));
            }
            if self.sobol_total {
                q.push(("sobol_total", "1".into()));
            }
        } else {
            q.push(("adaptive", "0".into()));
        }
        if self.embed {
            q.push(("embed", "1".into()));
        }
        let pairs: Vec<String> = q
            .iter()
            .map(|(k, v)| format!("{}={}", form_encode(k), form_encode(v)))
            .collect();
        // state.js keeps the separators readable.
        format!("?{}", pairs.join("&"))
            .replace("%2C", ",")
            .replace("%3A", ":")
    }

    /// The state a page URL (or its query string) shows, as state.js's
    /// `fromQuery` and `normalize` read it: a URL without view keys shows
    /// the defaults. A number that does not parse is refused by field.
    pub fn from_url(url: &str) -> Result<ViewState> {
        let url = url.split('#').next().unwrap_or("");
        let search = match url.split_once('?') {
            Some((_, q)) => q,
            None if url.contains("://") => "",
            None => url,
        };
        Self::from_json(Value::Object(partial_from_query(search)?))
    }

    /// The engine's config as JSON, exactly as state.js's `toConfig` builds it.
    pub fn to_config_json(&self) -> Value {
        let mut c = json!({
            "uncertain": self.uncertain.iter()
                .map(|u| json!({"id": u.id, "delta": u.delta, "alpha": u.alpha, "beta": u.alpha}))
                .collect::<Vec<_>>(),
            "order": self.order,
            "scheme": self.scheme,
            "seed": self.seed,
            "output": self.output,
            "bins": self.bins,
            "samples": self.samples,
            "fft": {"series": self.fft.series, "t0": self.fft.t0, "t1": self.fft.t1, "window": self.fft.window},
        });
        let m = c.as_object_mut().expect("an object literal");
        if let Some(p) = self.points {
            m.insert("points".into(), json!(p));
        }
        if let Some(r) = self.range {
            m.insert("range".into(), json!(r));
        }
        if !self.set.is_empty() {
            m.insert("set".into(), json!(self.set));
        }
        if self.adaptive {
            m.insert("adaptive".into(), json!(true));
            m.insert("target_error".into(), json!(self.target_error));
            m.insert("max_runs".into(), json!(self.max_runs));
            if self.sobol_total {
                m.insert("sobol_total".into(), json!(true));
            }
        }
        c
    }

    /// The study this view runs (what the page sends its workers).
    pub fn to_config(&self) -> Result<StudyConfig> {
        StudyConfig::from_json(self.to_config_json())
    }
}

/// A preset's inputs at the page's default spread and shape (a preset names ids only).
fn preset_inputs(preset: &str) -> Vec<ViewInput> {
    preset_ids(preset)
        .unwrap_or_default()
        .iter()
        .map(|id| ViewInput {
            id: (*id).to_string(),
            delta: INPUT_DELTA,
            alpha: INPUT_ALPHA,
        })
        .collect()
}

fn view_input(i: usize, item: Value) -> Result<ViewInput> {
    match item {
        Value::String(id) => Ok(ViewInput {
            id,
            delta: INPUT_DELTA,
            alpha: INPUT_ALPHA,
        }),
        Value::Object(_) => {
            let mut g = Fields::new(item, &format!("uncertain[{i}]."))?;
            let id = g
                .string("id")?
                .ok_or_else(|| Error::new(g.name("id"), "missing"))?;
            let delta = g.f64("delta")?.unwrap_or(INPUT_DELTA);
            let (alpha, beta) = (g.f64("alpha")?, g.f64("beta")?);
            if let (Some(a), Some(b)) = (alpha, beta) {
                if a != b {
                    return Err(Error::new(
                        g.name("beta"),
                        format!("{b} differs from alpha {a}; the page's view has α = β"),
                    ));
                }
            }
            g.finish()?;
            Ok(ViewInput {
                id,
                delta,
                alpha: alpha.or(beta).unwrap_or(INPUT_ALPHA),
            })
        }
        v => Err(Error::new(
            format!("uncertain[{i}]"),
            format!("expected an id or an object, got {v}"),
        )),
    }
}

fn range(f: &mut Fields) -> Result<Option<[f64; 2]>> {
    match f.take("range") {
        None => Ok(None),
        Some(Value::Array(v)) if v.len() == 2 => match (v[0].as_f64(), v[1].as_f64()) {
            (Some(lo), Some(hi)) if lo.is_finite() && hi.is_finite() => Ok(Some([lo, hi])),
            _ => Err(Error::new("range", "expected two numbers [lo, hi]")),
        },
        Some(v) => Err(f.wrong("range", "two numbers [lo, hi] or null", &v)),
    }
}

fn view_fft(value: Option<Value>, d: ViewFft) -> Result<ViewFft> {
    let Some(v) = value else { return Ok(d) };
    let mut g = Fields::new(v, "fft.")?;
    let fft = ViewFft {
        series: g.string("series")?.unwrap_or(d.series),
        t0: g.f64("t0")?.unwrap_or(d.t0),
        t1: g.f64("t1")?.unwrap_or(d.t1),
        window: g.string("window")?.unwrap_or(d.window),
    };
    g.finish()?;
    Ok(fft)
}

/// `{id: value}`; a value that is not a number is refused naming the id, as the engine does.
fn set_map(value: Option<Value>) -> Result<BTreeMap<String, f64>> {
    match value {
        None => Ok(BTreeMap::new()),
        Some(Value::Object(m)) => m
            .into_iter()
            .map(|(k, v)| match v.as_f64().filter(|x| x.is_finite()) {
                Some(x) => Ok((k, x)),
                None => Err(Error::new(k, format!("expected a number, got {v}"))),
            })
            .collect(),
        Some(v) => Err(Error::new(
            "set",
            format!("expected an object {{id: value}}, got {v}"),
        )),
    }
}

fn flag(f: &mut Fields, key: &str) -> Result<Option<bool>> {
    match f.take(key) {
        None => Ok(None),
        Some(Value::Bool(b)) => Ok(Some(b)),
        Some(v) => Err(f.wrong(key, "true or false", &v)),
    }
}

// ------------------------------------------------------------------ the URL

/// state.js's `fromQuery`: the partial state a query string carries.
fn partial_from_query(search: &str) -> Result<Map<String, Value>> {
    let q = QueryPairs::parse(search);
    let mut p = Map::new();
    if let Some(e) = q.get("embed") {
        p.insert("embed".into(), json!(e != "0"));
    }
    if !VIEW_KEYS.iter().any(|k| q.get(k).is_some()) {
        return Ok(p);
    }
    let mut text = |state_key: &str, url_key: &str| {
        if let Some(v) = q.get(url_key) {
            p.insert(state_key.into(), json!(v));
        }
    };
    text("preset", "preset");
    text("scheme", "scheme");
    text("output", "output");
    if let Some(u) = q.get("u") {
        let items = u
            .split(',')
            .filter(|t| !t.is_empty())
            .enumerate()
            .map(|(i, tok)| {
                let mut parts = tok.split(':');
                let id = parts.next().unwrap_or("");
                let field = |name: &str| format!("uncertain[{i}].{name}");
                let delta = url_number(parts.next(), &field("delta"))?;
                let alpha = url_number(parts.next(), &field("alpha"))?;
                Ok(json!({"id": id, "delta": delta.unwrap_or(INPUT_DELTA), "alpha": alpha.unwrap_or(INPUT_ALPHA)}))
            })
            .collect::<Result<Vec<_>>>()?;
        p.insert("uncertain".into(), Value::Array(items));
    }
    for k in ["order", "points", "seed", "bins", "samples", "max_runs"] {
        if let Some(v) = q.get(k) {
            // A whole number stays one: through a double, a seed from 9e15 up
            // would no longer read as a count.
            let value = match v.trim().parse::<u64>() {
                Ok(n) => json!(n),
                Err(_) => number_or_null(url_number(Some(v), k)?),
            };
            p.insert(k.into(), value);
        }
    }
    if let Some(v) = q.get("target_error") {
        p.insert(
            "target_error".into(),
            number_or_null(url_number(Some(v), "target_error")?),
        );
    }
    if let Some(r) = q.get("range") {
        let parts: Vec<&str> = r.split(',').collect();
        let range = if parts.len() == 2 {
            let lo = number_or_null(url_number(Some(parts[0]), "range")?);
            let hi = number_or_null(url_number(Some(parts[1]), "range")?);
            json!([lo, hi])
        } else {
            Value::Null
        };
        p.insert("range".into(), range);
    }
    let mut fft = Map::new();
    for (state_key, url_key) in [("series", "fft"), ("window", "window")] {
        if let Some(v) = q.get(url_key) {
            fft.insert(state_key.into(), json!(v));
        }
    }
    for k in ["t0", "t1"] {
        if let Some(v) = q.get(k) {
            fft.insert(
                k.into(),
                number_or_null(url_number(Some(v), &format!("fft.{k}"))?),
            );
        }
    }
    if !fft.is_empty() {
        p.insert("fft".into(), Value::Object(fft));
    }
    if let Some(s) = q.get("set") {
        let mut set = Map::new();
        for tok in s.split(',').filter(|t| !t.is_empty()) {
            match tok.rsplit_once(':') {
                None => set.insert(tok.into(), Value::Null),
                Some((id, v)) => set.insert(id.into(), number_or_null(url_number(Some(v), id)?)),
            };
        }
        p.insert("set".into(), Value::Object(set));
    }
    if let Some(a) = q.get("adaptive") {
        p.insert("adaptive".into(), json!(a != "0"));
    }
    if let Some(a) = q.get("sobol_total") {
        p.insert("sobol_total".into(), json!(a != "0"));
    }
    Ok(p)
}

/// state.js's `num`: empty or absent is no number; anything else must be one.
fn url_number(text: Option<&str>, field: &str) -> Result<Option<f64>> {
    match text.map(str::trim) {
        None | Some("") => Ok(None),
        Some(t) => t
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .map(Some)
            .ok_or_else(|| Error::new(field, format!("'{t}' in the URL is not a number"))),
    }
}

fn number_or_null(x: Option<f64>) -> Value {
    x.map_or(Value::Null, |x| json!(x))
}

/// A query string's pairs as `URLSearchParams` reads them
/// (application/x-www-form-urlencoded); `get` is the first of a key.
struct QueryPairs(Vec<(String, String)>);

impl QueryPairs {
    fn parse(search: &str) -> Self {
        let search = search.strip_prefix('?').unwrap_or(search);
        QueryPairs(
            search
                .split('&')
                .filter(|s| !s.is_empty())
                .map(|pair| {
                    let (k, v) = pair.split_once('=').unwrap_or((pair, ""));
                    (form_decode(k), form_decode(v))
                })
                .collect(),
        )
    }

    fn get(&self, key: &str) -> Option<&str> {
        self.0.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }
}

/// The form-urlencoded serializer of the URL standard, which
/// `URLSearchParams.toString` uses: `*-._` and alphanumerics stay, a space
/// is `+`, every other byte of the UTF-8 is `%XX`. Hand-written because it
/// is ten lines and must match the browser's byte for byte.
fn form_encode(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for b in s.bytes() {
        match b {
            b'a'..=b'z' | b'A'..=b'Z' | b'0'..=b'9' | b'*' | b'-' | b'.' | b'_' => out.push(b as char),
            b' ' => out.push('+'),
            _ => out.push_str(&format!("%{b:02X}")),
        }
    }
    out
}

/// The URL standard's form-urlencoded parser: `+` is a space, `%XX` a byte
/// (a `%` not followed by two hex digits stays as it is).
fn form_decode(s: &str) -> String {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = |j: usize| bytes.get(j).and_then(|&c| (c as char).to_digit(16));
        match bytes[i] {
            b'+' => out.push(b' '),
            b'%' => match (hex(i + 1), hex(i + 2)) {
                (Some(h), Some(l)) => {
                    out.push((h * 16 + l) as u8);
                    i += 2;
                }
                _ => out.push(b'%'),
            },
            c => out.push(c),
        }
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// A number as JavaScript's `String(x)` writes it (ECMAScript
/// Number::toString): the shortest digits that read back as `x`, in plain
/// notation for decimal exponents from −6 to 20 and as `d.ddde±n` outside.
/// Rust's `{:e}` gives the same shortest digits but for ties, which
/// [`even_on_tie`] settles as ECMAScript does; the layout is written here.
pub fn js_number(x: f64) -> String {
    if x == 0.0 {
        return "0".into(); // also −0
    }
    if !x.is_finite() {
        return if x.is_nan() {
            "NaN".into()
        } else if x > 0.0 {
            "Infinity".into()
        } else {
            "-Infinity".into()
        };
    }
    let sign = if x < 0.0 { "-" } else { "" };
    let sci = format!("{:e}", x.abs());
    let (mantissa, exp) = sci.split_once('e').expect("{:e} writes an exponent");
    let digits: String = mantissa.chars().filter(|c| *c != '.').collect();
    let exp = exp.parse::<i32>().expect("{:e}'s exponent is an integer");
    let digits = even_on_tie(digits, exp, x.abs());
    let k = digits.len() as i32;
    // x = 0.d1…dk × 10^n
    let n = exp + 1;
    let body = if k <= n && n <= 21 {
        format!("{digits}{}", "0".repeat((n - k) as usize))
    } else if 0 < n && n <= 21 {
        format!("{}.{}", &digits[..n as usize], &digits[n as usize..])
    } else if -6 < n && n <= 0 {
        format!("0.{}{digits}", "0".repeat((-n) as usize))
    } else {
        let e = n - 1;
        let sign = if e >= 0 { '+' } else { '-' };
        let rest = if k > 1 {
            format!(".{}", &digits[1..])
        } else {
            String::new()
        };
        format!("{}{rest}e{sign}{}", &digits[..1], e.abs())
    };
    format!("{sign}{body}")
}

/// The shortest `digits` (d1…dk, x ≈ d1.d2…dk × 10^exp, x > 0) as
/// ECMAScript chooses them where two k-digit strings read back as x and
/// are equally close to it (x exactly halfway, e.g. 1140181886979128.25):
/// the one whose last digit is even. Rust's shortest formatting may take
/// the other (it gave …128.3, the page …128.2). A tie means x's exact
/// decimal expansion (at most 767 significant digits, so `{:.800e}` is
/// exact) is those k digits and a 5.
fn even_on_tie(digits: String, exp: i32, x: f64) -> String {
    let k = digits.len();
    let odd = |d: &str| (d.as_bytes()[d.len() - 1] - b'0') % 2 == 1;
    if !odd(&digits) {
        return digits;
    }
    let exact = format!("{x:.800e}");
    let (mantissa, e) = exact.split_once('e').expect("{:e} writes an exponent");
    let all: String = mantissa.chars().filter(|c| *c != '.').collect();
    let all = all.trim_end_matches('0');
    if e.parse::<i32>() != Ok(exp) || all.len() != k + 1 || !all.ends_with('5') {
        return digits;
    }
    let low = &all[..k];
    let other = if digits == low {
        // the tie's upper neighbour: the odd last digit + 1, never a carry
        let mut up = low.as_bytes().to_vec();
        up[k - 1] += 1;
        String::from_utf8(up).expect("ASCII digits")
    } else {
        low.to_string()
    };
    let reads_back = format!("{other}e{}", exp - k as i32 + 1).parse::<f64>() == Ok(x);
    if other.len() == k && reads_back {
        other
    } else {
        digits
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(clippy::excessive_precision)] // the exact halfway values are the point
    fn numbers_are_written_as_javascript_writes_them() {
        // Values and texts from ECMAScript's Number::toString (checked in node).
        for (x, text) in [
            (0.5, "0.5"),
            (1.0, "1"),
            (4.0, "4"),
            (1.7, "1.7"),
            (-0.0, "0"),
            (4e-5, "0.00004"),
            (1e-6, "0.000001"),
            (1e-7, "1e-7"),
            (1.5e-7, "1.5e-7"),
            (123456789.0, "123456789"),
            (1e21, "1e+21"),
            (1e20, "100000000000000000000"),
            (1.2345e22, "1.2345e+22"),
            (0.1 + 0.2, "0.30000000000000004"),
            (-2.5, "-2.5"),
            (5e-324, "5e-324"),
            // Halfway between two shortest strings (…128.25): the even one.
            (-1140181886979128.3, "-1140181886979128.2"),
            (1140181886979128.25, "1140181886979128.2"),
            (70956655107661.125, "70956655107661.12"),
            (858248380479635.25, "858248380479635.2"),
        ] {
            assert_eq!(js_number(x), text, "{x:e}");
        }
    }

    #[test]
    fn the_default_state_has_the_pages_default_url() {
        let s = ViewState::default();
        assert_eq!(
            s.to_query(),
            "?preset=marr&u=marr:0.5:1&order=4&scheme=hammersley&seed=1&bins=10&samples=5000\
             &output=mu_total&fft=z_r&t0=1.7&t1=4&window=hann"
        );
        assert_eq!(ViewState::from_url(&s.to_query()).unwrap(), s);
        assert_eq!(ViewState::from_url("http://127.0.0.1:8080/").unwrap(), s);
        assert_eq!(ViewState::from_json(json!({})).unwrap(), s);
    }

    #[test]
    fn a_selection_without_a_preset_is_hand_made() {
        let s = ViewState::from_json(json!({"uncertain": ["lateral"]})).unwrap();
        assert_eq!(s.preset, "");
        assert_eq!(s.uncertain[0].delta, 0.5);
        assert!(!s.to_query().contains("preset="));
        let s = ViewState::from_json(json!({"preset": null})).unwrap();
        assert_eq!((s.preset.as_str(), s.uncertain.len()), ("", 1));
    }

    #[test]
    fn encoding_keeps_separators_and_escapes_the_rest() {
        let s = ViewState {
            preset: "marr+lateral".into(),
            ..ViewState::default()
        };
        assert!(s.to_query().starts_with("?preset=marr%2Blateral&u=marr:0.5:1&"));
        assert_eq!(form_decode("a+b%2Bc%zz%4"), "a b+c%zz%4");
        assert_eq!(form_encode("é ~"), "%C3%A9+%7E");
    }

    #[test]
    fn bad_fields_are_refused_by_name() {
        let field = |v: Value| ViewState::from_json(v).unwrap_err().field;
        assert_eq!(field(json!({"colour": 1})), "colour");
        assert_eq!(field(json!({"fft": {"peaks": 3}})), "fft.peaks");
        assert_eq!(field(json!({"order": "four"})), "order");
        assert_eq!(field(json!({"preset": "nope"})), "preset");
        assert_eq!(field(json!({"adaptive": "yes"})), "adaptive");
        assert_eq!(
            field(json!({"uncertain": [{"id": "marr", "delta": "x"}]})),
            "uncertain[0].delta"
        );
        assert_eq!(
            field(json!({"uncertain": [{"id": "marr", "gamma": 1}]})),
            "uncertain[0].gamma"
        );
        assert_eq!(field(json!({"set": {"marr": "x"}})), "marr");
        assert_eq!(field(json!({"state": {}, "extra": 1})), "extra");
        assert_eq!(ViewState::from_url("?order=x").unwrap_err().field, "order");
        assert_eq!(
            ViewState::from_url("?u=marr:big:1").unwrap_err().field,
            "uncertain[0].delta"
        );
        assert_eq!(
            ViewState::from_url("?set=marr:4e-5,train_speed")
                .unwrap_err()
                .field,
            "train_speed"
        );
    }

    #[test]
    fn a_seed_near_2_pow_53_survives_the_url() {
        // Found by tests/integration/cli_view_state.rs: read as a double it was refused as a count.
        let s = ViewState {
            seed: 9_000_266_212_780_385,
            ..ViewState::default()
        };
        assert_eq!(ViewState::from_url(&s.to_query()).unwrap(), s);
    }

    #[test]
    fn the_whole_result_download_gives_its_state() {
        let whole = json!({"state": {"preset": "a+b", "uncertain": ["a", "b"]}, "config": {}, "summary": {}, "pce": {}, "fft": {}});
        let s = ViewState::from_json(whole).unwrap();
        assert_eq!((s.preset.as_str(), s.uncertain.len()), ("a+b", 2));
    }

    #[test]
    fn the_default_view_is_the_adaptive_study_and_adaptive_0_the_papers_method() {
        let s = ViewState::default();
        let c = s.to_config().unwrap();
        assert!(c.adaptive);
        assert_eq!((c.target_error, c.max_runs), (0.05, 1000));
        let paper = ViewState {
            adaptive: false,
            ..ViewState::default()
        };
        assert!(paper.to_query().ends_with("&window=hann&adaptive=0"));
        assert_eq!(ViewState::from_url("?adaptive=0").unwrap(), paper);
        assert!(!paper.to_config().unwrap().adaptive);
        // Settings away from their defaults are carried, and only those.
        let tight = ViewState {
            target_error: 0.02,
            ..ViewState::default()
        };
        assert!(tight.to_query().ends_with("&window=hann&target_error=0.02"));
        assert_eq!(ViewState::from_url(&tight.to_query()).unwrap(), tight);
        // A link written before the default changed reads as it did.
        let old = ViewState::from_url("?preset=marr&adaptive=1&target_error=0.05&max_runs=1000").unwrap();
        assert_eq!(old, ViewState::default());
        assert!(
            ViewState::from_url("?preset=marr&adaptive=1&max_runs=2000")
                .unwrap()
                .adaptive
        );
        // A study file without the field is adaptive, as in the page.
        assert!(ViewState::from_json(json!({"preset": "marr"})).unwrap().adaptive);
        assert!(ViewState::from_json(json!({"adaptive": null})).unwrap().adaptive);
    }

    #[test]
    fn the_sobol_total_box_is_carried_with_the_adaptive_study_only() {
        let boxed = ViewState {
            sobol_total: true,
            ..ViewState::default()
        };
        assert!(boxed.to_query().ends_with("&window=hann&sobol_total=1"));
        assert_eq!(ViewState::from_url(&boxed.to_query()).unwrap(), boxed);
        assert!(boxed.to_config().unwrap().sobol_total);
        // old links (no key) leave it off; the paper's method carries none
        assert!(!ViewState::from_url("?preset=marr").unwrap().sobol_total);
        assert!(
            !ViewState::from_url("?preset=marr&sobol_total=0")
                .unwrap()
                .sobol_total
        );
        let paper = ViewState {
            adaptive: false,
            ..boxed
        };
        assert!(!paper.to_query().contains("sobol_total"));
        assert!(!paper.to_config().unwrap().sobol_total);
        assert_eq!(
            ViewState::from_json(json!({"sobol_total": "yes"}))
                .unwrap_err()
                .field,
            "sobol_total"
        );
    }

    #[test]
    fn the_config_is_the_pages() {
        let mut s = ViewState::default();
        s.set.insert("train_speed".into(), 30.0);
        s.points = Some(20);
        let c = s.to_config().unwrap();
        assert_eq!(c.uncertain[0].beta, Some(1.0));
        assert_eq!(
            (c.points, c.set["train_speed"], c.fft.t0),
            (Some(20), 30.0, Some(1.7))
        );
        assert_eq!(
            c.preset, None,
            "the page runs its selection, not the preset's name"
        );
    }
}
