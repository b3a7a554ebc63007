//! The project's own documentation against the code: the parameter table of
//! docs/MODEL.md §2 is the one `wheelrail params --format markdown` prints,
//! and no tracked file points outside the repository for the model.

use std::process::Command;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn read(path: &str) -> String {
    std::fs::read_to_string(format!("{ROOT}/{path}")).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The lines between the `<!-- params:begin …-->` and `<!-- params:end -->` markers.
fn doc_table(doc: &str) -> String {
    let begin = doc
        .find("<!-- params:begin")
        .expect("docs/MODEL.md has a `<!-- params:begin` marker");
    let after = begin + doc[begin..].find('\n').expect("a line after the marker") + 1;
    let end = after
        + doc[after..]
            .find("<!-- params:end -->")
            .expect("docs/MODEL.md has a `<!-- params:end -->` marker");
    doc[after..end].to_string()
}

#[test]
fn model_doc_parameter_table_is_the_codes() {
    let out = Command::new(env!("CARGO_BIN_EXE_wheelrail"))
        .args(["params", "--format", "markdown"])
        .output()
        .expect("the binary runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let code = String::from_utf8(out.stdout).unwrap();
    let doc = doc_table(&read("docs/MODEL.md"));
    assert_eq!(
        doc, code,
        "docs/MODEL.md §2 differs from the code's table: paste `wheelrail params --format markdown` between the markers"
    );
    // and it is a real table of every parameter, not an empty one
    assert!(code.lines().count() > 40, "{code}");
    assert!(code.contains("| `m_rail` | M_r | kg | derived |"), "{code}");
}

#[test]
fn model_doc_numbers_its_sections_like_the_code_cites_them() {
    let doc = read("docs/MODEL.md");
    let titles = [
        "1. State and equations of motion",
        "2. Parameters",
        "3. Excitation",
        "4. Contact geometry",
        "5. Normal contact",
        "6. Contact ellipse",
        "7. Kalker coefficients",
        "8. Creepage",
        "9. The 3-D dry coefficient of friction",
        "10. Time integration",
        "11. Uncertain parameters",
        "12. Polynomial chaos by collocation",
        "13. Spectra",
        "14. What the paper reports",
        "15. Interfaces",
        "16. The paper's figures",
    ];
    for t in titles {
        assert!(
            doc.lines().any(|l| l.starts_with(&format!("## {t}"))),
            "docs/MODEL.md has no section `## {t}…`"
        );
    }
}

/// What no tracked file may contain: pointers to the model specification
/// kept outside the repository. Built from pieces so that this file does
/// not match itself.
fn outside_pointers() -> Vec<String> {
    let spec = "SPEC";
    vec![
        format!("{spec}.md"),
        format!("..{}shared", '/'),
        format!("{spec} §"),
        format!("{spec} section"),
    ]
}

#[test]
fn no_tracked_file_refers_outside_the_repository() {
    let out = Command::new("git")
        .args(["ls-files", "-z"])
        .current_dir(ROOT)
        .output()
        .expect("git runs (the test reads the tracked files)");
    assert!(
        out.status.success(),
        "git ls-files: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let files: Vec<&str> = std::str::from_utf8(&out.stdout)
        .unwrap()
        .split('\0')
        .filter(|f| !f.is_empty())
        .collect();
    assert!(files.len() > 50, "only {} tracked files?", files.len());
    let patterns = outside_pointers();
    let mut hits = Vec::new();
    for f in &files {
        let Ok(bytes) = std::fs::read(format!("{ROOT}/{f}")) else {
            continue; // deleted in the work tree, not yet committed
        };
        let text = String::from_utf8_lossy(&bytes);
        for (n, line) in text.lines().enumerate() {
            for p in &patterns {
                if line.contains(p.as_str()) {
                    hits.push(format!("{f}:{}: {p}", n + 1));
                }
            }
        }
    }
    assert!(
        hits.is_empty(),
        "{} references outside the repository (cite docs/MODEL.md §N instead):\n{}",
        hits.len(),
        hits.join("\n")
    );
}

/// The rows of docs/lessons.md's kinds table, between its markers: the kinds it documents.
fn documented_kinds(doc: &str) -> Vec<String> {
    let begin = doc
        .find("<!-- kinds:begin -->")
        .expect("docs/lessons.md has a `<!-- kinds:begin -->` marker");
    let end = doc
        .find("<!-- kinds:end -->")
        .expect("docs/lessons.md has a `<!-- kinds:end -->` marker");
    doc[begin..end]
        .lines()
        .filter_map(|l| l.strip_prefix("| `"))
        .filter_map(|l| l.split_once('`').map(|(kind, _)| kind.to_string()))
        .collect()
}

#[test]
fn lessons_doc_lists_exactly_the_engines_claim_kinds() {
    let doc = read("docs/lessons.md");
    let mut documented = documented_kinds(&doc);
    documented.sort();
    let mut known: Vec<String> = wheelrail::lesson::KINDS.iter().map(|k| k.to_string()).collect();
    known.sort();
    assert_eq!(
        documented, known,
        "docs/lessons.md's kinds table and the engine's kinds differ"
    );
}

#[test]
fn lessons_doc_examples_are_claims_the_engine_accepts() {
    let doc = read("docs/lessons.md");
    let mut kinds = std::collections::BTreeSet::new();
    for block in doc.split("```claim\n").skip(1) {
        let json = block.split("\n```").next().unwrap();
        let value: serde_json::Value = serde_json::from_str(json).unwrap_or_else(|e| panic!("{e}: {json}"));
        let claim = wheelrail::lesson::Claim::from_json(value, 1).unwrap_or_else(|e| panic!("{e}: {json}"));
        kinds.insert(claim.kind());
    }
    let all: std::collections::BTreeSet<&str> = wheelrail::lesson::KINDS.into_iter().collect();
    assert_eq!(kinds, all, "docs/lessons.md has an example of every kind");
}
