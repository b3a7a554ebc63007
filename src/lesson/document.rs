//! A lesson file: its front matter, its level-2 sections in their order, and
//! its fenced `predict`, `setup` and `claim` blocks, each one JSON object
//! with the 1-based line of its opening fence.

use super::blocks::{read_predict, read_setup, unique};
use super::claim::Claim;
use super::error::{LessonError, LessonResult};
use super::front_matter::{self, Meta};
use serde::Serialize;
use serde_json::Value;

/// The level-2 headings of a lesson, in their order; each is required.
pub const SECTIONS: [&str; 7] = [
    "Predict",
    "Set up",
    "Notice",
    "Explain",
    "Check",
    "Try it yourself",
    "Teacher notes",
];

/// The info strings whose fenced blocks hold a lesson's JSON.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum BlockKind {
    Predict,
    Setup,
    Claim,
}

/// One fenced block: its kind, the line of its opening fence, its JSON.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Block {
    pub kind: BlockKind,
    pub line: usize,
    pub json: Value,
    /// The level-2 section it is in (empty in the introduction).
    #[serde(skip)]
    pub section: String,
}

/// A parsed and checked lesson (`lessonParse` gives `meta` and `blocks`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Lesson {
    pub meta: Meta,
    pub blocks: Vec<Block>,
    #[serde(skip)]
    pub claims: Vec<Claim>,
}

/// Parses and checks a whole lesson file; the first thing wrong is refused
/// with its line.
pub fn parse_lesson(text: &str) -> LessonResult<Lesson> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let lines: Vec<&str> = text.lines().collect();
    let (meta, body_start) = split_front_matter(&lines)?;
    let (sections, blocks) = scan_body(&lines, body_start)?;
    check_sections(&sections, lines.len())?;
    let claims = check_blocks(&blocks)?;
    Ok(Lesson { meta, blocks, claims })
}

/// The front matter between a first `---` line and the next; returns the
/// index of the body's first line.
fn split_front_matter(lines: &[&str]) -> LessonResult<(Meta, usize)> {
    if lines.first().map(|l| l.trim_end()) != Some("---") {
        return Err(LessonError::new(
            1,
            "a lesson starts with its front matter: a '---' line, 'key: value' lines, '---'",
        ));
    }
    let close = lines[1..]
        .iter()
        .position(|l| l.trim_end() == "---")
        .ok_or_else(|| LessonError::new(1, "the front matter is not closed by a '---' line"))?
        + 1;
    let meta = front_matter::parse(&lines[1..close], 2, close + 1)?;
    Ok((meta, close + 1))
}

/// A fenced code block's opening: its fence (``` or ~~~, any length ≥ 3) and info string.
fn fence_open(line: &str) -> Option<(String, String)> {
    let indent = line.len() - line.trim_start_matches(' ').len();
    let rest = &line[indent..];
    let c = rest.chars().next().filter(|c| *c == '`' || *c == '~')?;
    let n = rest.chars().take_while(|x| *x == c).count();
    (indent <= 3 && n >= 3).then(|| (rest[..n].to_string(), rest[n..].trim().to_string()))
}

fn fence_closes(line: &str, fence: &str) -> bool {
    let t = line.trim();
    let c = fence.chars().next().unwrap_or('`');
    t.len() >= fence.len() && t.chars().all(|x| x == c)
}

/// A level-2 heading's title and line.
type Heading = (String, usize);

/// The level-2 headings and the lesson's blocks.
fn scan_body(lines: &[&str], start: usize) -> LessonResult<(Vec<Heading>, Vec<Block>)> {
    let (mut sections, mut blocks) = (Vec::new(), Vec::new());
    let mut i = start;
    while i < lines.len() {
        let line = lines[i];
        if let Some((fence, info)) = fence_open(line) {
            let end = (i + 1..lines.len())
                .find(|&j| fence_closes(lines[j], &fence))
                .ok_or_else(|| {
                    LessonError::new(
                        i + 1,
                        format!("the code block opened here ({fence}{info}) is never closed"),
                    )
                })?;
            if let Some(kind) = block_kind(&info) {
                let section = sections
                    .last()
                    .map(|(s, _): &(String, usize)| s.clone())
                    .unwrap_or_default();
                blocks.push(block(kind, i + 1, &lines[i + 1..end], section)?);
            }
            i = end + 1;
            continue;
        }
        if let Some(title) = heading2(line) {
            sections.push((title, i + 1));
        }
        i += 1;
    }
    Ok((sections, blocks))
}

fn heading2(line: &str) -> Option<String> {
    let rest = line.strip_prefix("## ")?;
    Some(rest.trim().trim_end_matches('#').trim().to_string())
}

fn block_kind(info: &str) -> Option<BlockKind> {
    match info.split_whitespace().next()? {
        "predict" => Some(BlockKind::Predict),
        "setup" => Some(BlockKind::Setup),
        "claim" => Some(BlockKind::Claim),
        _ => None,
    }
}

/// One block's JSON, a syntax error named at its own line of the file.
fn block(kind: BlockKind, line: usize, body: &[&str], section: String) -> LessonResult<Block> {
    let name = kind_name(kind);
    let json: Value = serde_json::from_str(&body.join("\n")).map_err(|e| {
        let text = e.to_string();
        let what = text.rsplit_once(" at line ").map_or(text.as_str(), |(w, _)| w);
        LessonError::new(
            line + e.line().max(1),
            format!("{name} block: invalid JSON at column {}: {what}", e.column()),
        )
    })?;
    if !json.is_object() {
        return Err(LessonError::new(
            line,
            format!("{name} block: expected one JSON object, got {json}"),
        ));
    }
    Ok(Block {
        kind,
        line,
        json,
        section,
    })
}

fn kind_name(kind: BlockKind) -> &'static str {
    match kind {
        BlockKind::Predict => "predict",
        BlockKind::Setup => "setup",
        BlockKind::Claim => "claim",
    }
}

/// Every section of [`SECTIONS`] once, in order (other headings may come between).
fn check_sections(found: &[Heading], n_lines: usize) -> LessonResult<()> {
    let mut last: Option<(usize, usize)> = None;
    for (title, line) in found {
        let Some(k) = SECTIONS.iter().position(|s| s == title) else {
            continue;
        };
        match last {
            Some((prev, _)) if prev == k => {
                return Err(LessonError::new(*line, format!("'## {title}' is given twice")))
            }
            Some((prev, _)) if prev > k => {
                return Err(LessonError::new(
                    *line,
                    format!(
                        "'## {title}' comes after '## {}'; the sections are, in order: {}",
                        SECTIONS[prev],
                        SECTIONS.join(", ")
                    ),
                ))
            }
            _ => {}
        }
        let expected = last.map_or(0, |(p, _)| p + 1);
        if k > expected {
            return Err(missing(expected, *line));
        }
        last = Some((k, *line));
    }
    match last {
        Some((k, _)) if k + 1 == SECTIONS.len() => Ok(()),
        Some((k, _)) => Err(missing(k + 1, n_lines)),
        None => Err(missing(0, n_lines)),
    }
}

fn missing(k: usize, line: usize) -> LessonError {
    LessonError::new(
        line,
        format!(
            "missing section '## {}' (the sections are, in order: {})",
            SECTIONS[k],
            SECTIONS.join(", ")
        ),
    )
}

/// Checks every block, the ids, the answers and what each section must hold.
fn check_blocks(blocks: &[Block]) -> LessonResult<Vec<Claim>> {
    let (mut claims, mut answers) = (Vec::<Claim>::new(), Vec::new());
    let (mut claim_ids, mut predict_ids, mut setup_ids) = (Vec::new(), Vec::new(), Vec::new());
    for b in blocks {
        match b.kind {
            BlockKind::Predict => {
                if b.section != "Predict" {
                    return Err(LessonError::new(
                        b.line,
                        "a predict block belongs under '## Predict'",
                    ));
                }
                let p = read_predict(b.json.clone(), b.line)?;
                unique(&mut predict_ids, &p.id, "predict", b.line)?;
                answers.extend(p.answer.map(|a| (a, p.id, b.line)));
            }
            BlockKind::Setup => unique(
                &mut setup_ids,
                &read_setup(b.json.clone(), b.line)?,
                "setup",
                b.line,
            )?,
            BlockKind::Claim => {
                let c = Claim::from_json(b.json.clone(), b.line)?;
                unique(&mut claim_ids, &c.id, "claim", b.line)?;
                claims.push(c);
            }
        }
    }
    for (answer, predict, line) in answers {
        if !claim_ids.contains(&answer) {
            return Err(LessonError::new(
                line,
                format!("predict '{predict}': answer: '{answer}' is not a claim id of this file"),
            ));
        }
    }
    required_blocks(blocks, &claims)?;
    Ok(claims)
}

/// Predict holds a predict block, Set up a setup block, Check a claim with an `ask`.
fn required_blocks(blocks: &[Block], claims: &[Claim]) -> LessonResult<()> {
    let in_section =
        |kind: BlockKind, section: &str| blocks.iter().any(|b| b.kind == kind && b.section == section);
    let end = blocks.last().map_or(1, |b| b.line);
    if !in_section(BlockKind::Predict, "Predict") {
        return Err(LessonError::new(end, "'## Predict' holds no predict block"));
    }
    if !in_section(BlockKind::Setup, "Set up") {
        return Err(LessonError::new(end, "'## Set up' holds no setup block"));
    }
    let asked = blocks
        .iter()
        .filter(|b| b.kind == BlockKind::Claim && b.section == "Check")
        .any(|b| claims.iter().any(|c| c.line == b.line && c.ask.is_some()));
    if !asked {
        return Err(LessonError::new(
            end,
            "'## Check' holds no claim with an \"ask\" (a check question)",
        ));
    }
    Ok(())
}
