//! `wheelrail lesson check|list FILE…`: the lessons parsed and their claims
//! measured by the library (`wheelrail::lesson`); this file only reads the
//! files and prints. Exit codes: 0 every claim holds, 1 some claim does
//! not, 2 a file is malformed (or a claim's run is refused).

use super::args::{LessonArgs, LessonCheckArgs, LessonCommand, LessonFormat, LessonListArgs};

use serde::Serialize;
use std::path::{Path, PathBuf};
use wheelrail::lesson::{parse_lesson, Checked, Checker, Lesson, Meta};

/// Exit code of a claim that does not hold.
const FAILED: i32 = 1;
/// Exit code of a malformed file.
const MALFORMED: i32 = 2;

pub fn run(args: &LessonArgs) -> i32 {
    match &args.command {
        LessonCommand::Check(a) => check(a),
        LessonCommand::List(a) => list(a),
    }
}

/// Every file parsed, or each malformed one named on stderr.
fn parse_all(files: &[PathBuf]) -> Option<Vec<(String, Lesson)>> {
    let mut lessons = Vec::new();
    let mut ok = true;
    for path in files {
        match read_lesson(path) {
            Ok(l) => lessons.push((path.display().to_string(), l)),
            Err(e) => {
                eprintln!("error: {e}");
                ok = false;
            }
        }
    }
    ok.then_some(lessons)
}

/// One file, its errors as `FILE:LINE: message`; a name `NN-id.md` must carry the lesson's id.
fn read_lesson(path: &Path) -> Result<Lesson, String> {
    let shown = path.display();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{shown}: cannot read: {e}"))?;
    let lesson = parse_lesson(&text).map_err(|e| format!("{shown}:{}: {}", e.line, e.message))?;
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let numbered =
        stem.len() > 3 && stem.as_bytes()[..2].iter().all(u8::is_ascii_digit) && stem.as_bytes()[2] == b'-';
    if numbered && stem[3..] != lesson.meta.id {
        return Err(format!(
            "{shown}:2: the file name says id '{}', the front matter '{}' (name lessons NN-ID.md)",
            &stem[3..],
            lesson.meta.id
        ));
    }
    Ok(lesson)
}

#[derive(Serialize)]
struct ClaimRow<'a> {
    line: usize,
    #[serde(flatten)]
    checked: &'a Checked,
}

#[derive(Serialize)]
struct LessonRow<'a> {
    file: &'a str,
    id: &'a str,
    title: &'a str,
    claims: Vec<ClaimRow<'a>>,
}

fn check(args: &LessonCheckArgs) -> i32 {
    let Some(lessons) = parse_all(&args.files) else {
        return MALFORMED;
    };
    let text = matches!(args.format, LessonFormat::Text);
    let mut checker = Checker::new();
    let (mut results, mut code) = (Vec::new(), 0);
    for (file, lesson) in &lessons {
        let mut checked = Vec::new();
        for claim in &lesson.claims {
            match checker.check(claim) {
                Ok(c) => {
                    if text {
                        say(&format!("{file}:{}: {}: {}", claim.line, c.id, c.summary()));
                    }
                    code = code.max(if c.holds { 0 } else { FAILED });
                    checked.push((claim.line, c));
                }
                Err(e) => {
                    eprintln!("error: {file}:{}: {}", e.line, e.message);
                    code = MALFORMED;
                }
            }
        }
        results.push((file, lesson, checked));
    }
    let all: Vec<(&String, usize, &Checked)> = results
        .iter()
        .flat_map(|(f, _, cs)| cs.iter().map(move |(l, c)| (*f, *l, c)))
        .collect();
    if text {
        let held = all.iter().filter(|(_, _, c)| c.holds).count();
        say(&format!(
            "{} claims in {} files: {held} hold, {} do not",
            all.len(),
            lessons.len(),
            all.len() - held
        ));
    } else {
        let rows: Vec<LessonRow> = results
            .iter()
            .map(|(file, lesson, cs)| LessonRow {
                file,
                id: &lesson.meta.id,
                title: &lesson.meta.title,
                claims: cs
                    .iter()
                    .map(|(line, checked)| ClaimRow { line: *line, checked })
                    .collect(),
            })
            .collect();
        say(&serde_json::to_string(&rows).unwrap_or_default());
    }
    for (file, line, c) in all.iter().filter(|(_, _, c)| !c.holds) {
        eprintln!(
            "error: {file}:{line}: claim '{}' does not hold: {}",
            c.id,
            c.summary()
        );
    }
    code
}

#[derive(Serialize)]
struct ListRow<'a> {
    id: &'a str,
    title: &'a str,
    goals: &'a [String],
    level: &'a str,
    minutes: u32,
    file: &'a str,
}

fn list(args: &LessonListArgs) -> i32 {
    let Some(lessons) = parse_all(&args.files) else {
        return MALFORMED;
    };
    let rows: Vec<ListRow> = lessons
        .iter()
        .map(|(file, l)| {
            let Meta {
                id,
                title,
                goals,
                level,
                minutes,
                ..
            } = &l.meta;
            ListRow {
                id,
                title,
                goals,
                level,
                minutes: *minutes,
                file,
            }
        })
        .collect();
    say(&serde_json::to_string(&rows).unwrap_or_default());
    0
}

/// One line on stdout; a closed stdout is not worth a panic.
fn say(line: &str) {
    let _ = super::output::say(line);
}
