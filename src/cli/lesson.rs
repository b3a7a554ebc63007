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

/// A lesson's claims as measured: `(line, claim)` each.
type Measured = Vec<(usize, Checked)>;

fn check(args: &LessonCheckArgs) -> i32 {
    let Some(lessons) = parse_all(&args.files) else {
        return MALFORMED;
    };
    let text = matches!(args.format, LessonFormat::Text);
    let mut checker = Checker::new();
    let mut code = 0;
    let results: Vec<Measured> = lessons
        .iter()
        .map(|(file, lesson)| measure(file, lesson, &mut checker, text, &mut code))
        .collect();
    let all: Vec<(&String, usize, &Checked)> = lessons
        .iter()
        .zip(&results)
        .flat_map(|((f, _), cs)| cs.iter().map(move |(l, c)| (f, *l, c)))
        .collect();
    if text {
        let held = all.iter().filter(|(_, _, c)| c.holds).count();
        let (n, files) = (all.len(), lessons.len());
        say(&format!(
            "{n} claims in {files} files: {held} hold, {} do not",
            n - held
        ));
    } else {
        say(&json_report(&lessons, &results));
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

/// Every claim of one lesson measured (printed at once as text); `code`
/// rises to 1 for a claim that does not hold, 2 for one the engine refuses.
fn measure(file: &str, lesson: &Lesson, checker: &mut Checker, text: bool, code: &mut i32) -> Measured {
    let mut measured = Vec::new();
    for claim in &lesson.claims {
        match checker.check(claim) {
            Ok(c) => {
                if text {
                    say(&format!("{file}:{}: {}: {}", claim.line, c.id, c.summary()));
                }
                *code = (*code).max(if c.holds { 0 } else { FAILED });
                measured.push((claim.line, c));
            }
            Err(e) => {
                eprintln!("error: {file}:{}: {}", e.line, e.message);
                *code = MALFORMED;
            }
        }
    }
    measured
}

fn json_report(lessons: &[(String, Lesson)], results: &[Measured]) -> String {
    let rows: Vec<LessonRow> = lessons
        .iter()
        .zip(results)
        .map(|((file, lesson), cs)| LessonRow {
            file,
            id: &lesson.meta.id,
            title: &lesson.meta.title,
            claims: cs
                .iter()
                .map(|(line, checked)| ClaimRow { line: *line, checked })
                .collect(),
        })
        .collect();
    serde_json::to_string(&rows).unwrap_or_default()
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
