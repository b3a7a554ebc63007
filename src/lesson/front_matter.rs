//! A lesson's front matter: the block between the first two `---` lines.
//!
//! Written by hand rather than with a YAML crate: the format is a three-rule
//! subset (`key: value`, `key:` then `  - item` lines, `key: [a, b]`), no
//! YAML crate is in the dependency tree, and a general parser would accept
//! (and silently reinterpret) far more than a lesson may hold, while the
//! errors here name the line and the key a teacher typed.

use super::error::{LessonError, LessonResult};
use serde::Serialize;

/// The lesson's metadata, as `lessonParse` and `lesson list` give it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Meta {
    pub id: String,
    pub title: String,
    pub level: String,
    pub minutes: u32,
    pub goals: Vec<String>,
    pub prerequisites: Option<String>,
    pub model: Vec<String>,
}

/// The allowed levels, easiest first.
pub const LEVELS: [&str; 3] = ["introductory", "intermediate", "advanced"];
const KEYS: [&str; 7] = [
    "id",
    "title",
    "level",
    "minutes",
    "goals",
    "prerequisites",
    "model",
];
const MINUTES: (u32, u32) = (1, 240);

/// A key's raw value: a scalar or a list, and the line it starts on.
#[derive(Debug, Clone)]
enum Raw {
    Scalar(String),
    List(Vec<String>),
}

impl Raw {
    fn is_empty_scalar(&self) -> bool {
        matches!(self, Raw::Scalar(s) if s.is_empty())
    }
}

/// Parses the front-matter lines; `first` is the file line of `lines[0]`.
pub fn parse(lines: &[&str], first: usize, end_line: usize) -> LessonResult<Meta> {
    let entries = entries(lines, first)?;
    let get = |key: &str| entries.iter().find(|(k, _, _)| k == key);
    let scalar = |key: &str| -> LessonResult<Option<(String, usize)>> {
        match get(key) {
            None => Ok(None),
            Some((_, Raw::Scalar(s), line)) => Ok(Some((s.clone(), *line))),
            Some((_, Raw::List(_), line)) => Err(LessonError::new(
                *line,
                format!("{key}: expected one value, got a list"),
            )),
        }
    };
    let required = |key: &str| {
        scalar(key)?.ok_or_else(|| LessonError::new(end_line, format!("front matter: missing key '{key}'")))
    };
    let (id, id_line) = required("id")?;
    check_id(&id, id_line)?;
    let (title, _) = required("title")?;
    let (level, level_line) = required("level")?;
    if !LEVELS.contains(&level.as_str()) {
        return Err(LessonError::new(
            level_line,
            format!("level: '{level}' is not one of {}", LEVELS.join(", ")),
        ));
    }
    let (minutes, minutes_line) = required("minutes")?;
    Ok(Meta {
        id,
        title,
        level,
        minutes: minutes_of(&minutes, minutes_line)?,
        goals: goals(get("goals").map(|(_, r, l)| (r, *l)), end_line)?,
        prerequisites: scalar("prerequisites")?.map(|(s, _)| s),
        model: model_anchors(get("model").map(|(_, r, l)| (r, *l)))?,
    })
}

/// The `(key, value, line)` entries in order, each key once.
fn entries(lines: &[&str], first: usize) -> LessonResult<Vec<(String, Raw, usize)>> {
    let mut out: Vec<(String, Raw, usize)> = Vec::new();
    for (i, raw) in lines.iter().enumerate() {
        let line = first + i;
        let text = strip_comment(raw);
        if text.trim().is_empty() {
            continue;
        }
        let trimmed = text.trim_start();
        if let Some(item) = trimmed.strip_prefix("- ").or((trimmed == "-").then_some("")) {
            list_item(&mut out, item, line)?;
            continue;
        }
        if text.starts_with(char::is_whitespace) {
            return Err(LessonError::new(
                line,
                "front matter: an indented line that is not a '- item'",
            ));
        }
        let (key, value) = text.split_once(':').ok_or_else(|| {
            LessonError::new(
                line,
                format!("front matter: '{}' is not 'key: value'", text.trim()),
            )
        })?;
        let key = key.trim().to_string();
        if !KEYS.contains(&key.as_str()) {
            return Err(LessonError::new(
                line,
                format!("front matter: unknown key '{key}' (known: {})", KEYS.join(", ")),
            ));
        }
        if out.iter().any(|(k, _, _)| *k == key) {
            return Err(LessonError::new(
                line,
                format!("front matter: '{key}' is given twice"),
            ));
        }
        out.push((key, value_of(value.trim(), line)?, line));
    }
    Ok(out)
}

fn list_item(out: &mut [(String, Raw, usize)], item: &str, line: usize) -> LessonResult<()> {
    let value = unquote(item.trim(), line)?;
    match out.last_mut() {
        Some((_, Raw::List(items), _)) => items.push(value),
        Some((_, raw @ Raw::Scalar(_), _)) if raw.is_empty_scalar() => *raw = Raw::List(vec![value]),
        _ => {
            return Err(LessonError::new(
                line,
                "front matter: a '- item' without a 'key:' line above it",
            ))
        }
    }
    Ok(())
}

/// A value after `key:`: an inline list `[a, b]`, a quoted or a plain scalar
/// (empty when a `- item` list follows).
fn value_of(value: &str, line: usize) -> LessonResult<Raw> {
    if let Some(inner) = value.strip_prefix('[') {
        let inner = inner
            .strip_suffix(']')
            .ok_or_else(|| LessonError::new(line, "front matter: an inline list must end with ']'"))?;
        let items = inner
            .split(',')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(|s| unquote(s, line))
            .collect::<LessonResult<_>>()?;
        return Ok(Raw::List(items));
    }
    Ok(Raw::Scalar(unquote(value, line)?))
}

/// A scalar with its quotes removed: `"…"` (with `\"` and `\\`) or `'…'` (with `''`).
fn unquote(s: &str, line: usize) -> LessonResult<String> {
    let unclosed = || LessonError::new(line, format!("front matter: unclosed quote in {s}"));
    if let Some(rest) = s.strip_prefix('"') {
        let inner = rest.strip_suffix('"').ok_or_else(unclosed)?;
        return Ok(inner.replace("\\\"", "\"").replace("\\\\", "\\"));
    }
    if let Some(rest) = s.strip_prefix('\'') {
        let inner = rest.strip_suffix('\'').ok_or_else(unclosed)?;
        return Ok(inner.replace("''", "'"));
    }
    Ok(s.to_string())
}

/// The line without a ` # comment` (YAML's rule: `#` after a space, outside quotes).
fn strip_comment(line: &str) -> &str {
    let mut quote: Option<char> = None;
    let mut prev = ' ';
    for (i, c) in line.char_indices() {
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => {}
            None if (c == '"' || c == '\'')
                && (prev == ' ' || prev == ':' || prev == '-' || prev == '[' || prev == ',') =>
            {
                quote = Some(c)
            }
            None if c == '#' && prev.is_whitespace() => return line[..i].trim_end(),
            None => {}
        }
        prev = c;
    }
    line.trim_end()
}

fn check_id(id: &str, line: usize) -> LessonResult<()> {
    let ok = !id.is_empty()
        && id
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-')
        && !id.starts_with('-');
    if ok {
        Ok(())
    } else {
        Err(LessonError::new(
            line,
            format!("id: '{id}' must be lowercase letters, digits and '-'"),
        ))
    }
}

fn minutes_of(text: &str, line: usize) -> LessonResult<u32> {
    let (lo, hi) = MINUTES;
    match text.parse::<u32>() {
        Ok(m) if (lo..=hi).contains(&m) => Ok(m),
        _ => Err(LessonError::new(
            line,
            format!("minutes: '{text}' is not a whole number in the allowed range [{lo}, {hi}]"),
        )),
    }
}

fn goals(raw: Option<(&Raw, usize)>, end_line: usize) -> LessonResult<Vec<String>> {
    match raw {
        None => Err(LessonError::new(end_line, "front matter: missing key 'goals'")),
        Some((Raw::List(items), _)) if !items.is_empty() => Ok(items.clone()),
        Some((_, line)) => Err(LessonError::new(
            line,
            "goals: expected a list of at least one goal ('  - …' lines)",
        )),
    }
}

/// `model: [s3, s13]`: docs/MODEL.md section anchors.
fn model_anchors(raw: Option<(&Raw, usize)>) -> LessonResult<Vec<String>> {
    let (items, line) = match raw {
        None => return Ok(Vec::new()),
        Some((Raw::List(items), line)) => (items, line),
        Some((Raw::Scalar(s), line)) if s.is_empty() => {
            return Err(LessonError::new(line, "model: expected a list such as [s3, s13]"))
        }
        Some((Raw::Scalar(s), line)) => (&vec![s.clone()], line),
    };
    for a in items {
        let digits = a.strip_prefix('s').unwrap_or("");
        if digits.is_empty() || !digits.chars().all(|c| c.is_ascii_digit()) {
            return Err(LessonError::new(
                line,
                format!("model: '{a}' is not a section anchor such as s3"),
            ));
        }
    }
    Ok(items.clone())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn meta(text: &str) -> LessonResult<Meta> {
        let lines: Vec<&str> = text.lines().collect();
        parse(&lines, 2, lines.len() + 2)
    }

    #[test]
    fn the_three_forms_and_comments() {
        let m = meta(
            "id: wiggles\ntitle: \"Where: the # wiggles\"\nlevel: introductory   # a comment\nminutes: 25\ngoals:\n  - One.\n  - Two: 'x'.\nmodel: [s3, s13]",
        )
        .unwrap();
        assert_eq!(m.id, "wiggles");
        assert_eq!(m.title, "Where: the # wiggles");
        assert_eq!(m.level, "introductory");
        assert_eq!(m.minutes, 25);
        assert_eq!(m.goals, ["One.", "Two: 'x'."]);
        assert_eq!(m.model, ["s3", "s13"]);
        assert_eq!(m.prerequisites, None);
    }

    #[test]
    fn errors_name_the_line_and_the_key() {
        let base = "id: a\ntitle: T\nlevel: introductory\nminutes: 5\ngoals:\n  - g";
        let e = meta(&base.replace("minutes: 5", "minutes: 500")).unwrap_err();
        assert_eq!(e.line, 5);
        assert!(e.message.contains("minutes"), "{e}");
        let e = meta(&base.replace("level: introductory", "level: easy")).unwrap_err();
        assert_eq!((e.line, e.message.contains("level")), (4, true), "{e}");
        let e = meta(&base.replace("id: a", "id: Wiggles")).unwrap_err();
        assert_eq!(e.line, 2);
        let e = meta(&base.replace("title: T\n", "")).unwrap_err();
        assert!(e.message.contains("missing key 'title'"), "{e}");
        let e = meta(&format!("{base}\ncolour: red")).unwrap_err();
        assert!(e.message.contains("unknown key 'colour'"), "{e}");
        let e = meta(&base.replace("goals:\n  - g", "goals: []")).unwrap_err();
        assert!(e.message.contains("goals"), "{e}");
    }
}
