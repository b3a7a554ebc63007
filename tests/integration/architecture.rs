//! ARCHITECTURE.md's invariant that dependencies between the files of
//! `src/` run one way: no two files (modules) import each other, directly
//! or through others. A `mod.rs` only declares and re-exports its children,
//! so edges into it are not counted: an import through it is read as an
//! import of the file it names.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Every `.rs` file under `dir`, with its module path (`["uq", "refine"]`).
fn rust_files(dir: &Path, out: &mut Vec<(Vec<String>, PathBuf)>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            let rel = path.strip_prefix("src").unwrap().with_extension("");
            let mut module: Vec<String> = rel.iter().map(|s| s.to_string_lossy().into_owned()).collect();
            if module.last().is_some_and(|m| m == "mod") || module == ["lib"] || module == ["main"] {
                module.pop();
            }
            out.push((module, path));
        }
    }
}

/// The paths `crate::…`, `super::…` and `self::…` a file names, comments removed.
fn named_paths(source: &str) -> Vec<Vec<String>> {
    let code: String = source
        .lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n");
    let mut paths = Vec::new();
    let bytes = code.as_bytes();
    for start in ["crate::", "super::", "self::"] {
        let mut from = 0;
        while let Some(at) = code[from..].find(start) {
            let begin = from + at;
            from = begin + start.len();
            if begin > 0 && (bytes[begin - 1].is_ascii_alphanumeric() || bytes[begin - 1] == b'_') {
                continue;
            }
            let end = code[begin..]
                .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
                .map_or(code.len(), |e| begin + e);
            let segs: Vec<String> = code[begin..end]
                .split("::")
                .filter(|s| !s.is_empty())
                .map(String::from)
                .collect();
            paths.push(segs);
        }
    }
    paths
}

/// The file a path resolves to from `module`: its longest prefix that is a file.
fn resolve<'a>(
    module: &[String],
    path: &[String],
    files: &'a BTreeMap<Vec<String>, PathBuf>,
) -> Option<&'a PathBuf> {
    let (mut base, mut rest): (Vec<String>, &[String]) = match path[0].as_str() {
        "crate" => (Vec::new(), &path[1..]),
        "self" => (module.to_vec(), &path[1..]),
        _ => (module.to_vec(), path),
    };
    while rest.first().is_some_and(|s| s == "super") {
        base.pop();
        rest = &rest[1..];
    }
    (0..=rest.len()).rev().find_map(|i| {
        let mut key = base.clone();
        key.extend_from_slice(&rest[..i]);
        files.get(&key)
    })
}

fn is_hub(path: &Path) -> bool {
    path.ends_with("mod.rs") || path.ends_with("lib.rs")
}

/// The file-level import graph of `src/`, hubs left out.
fn import_graph() -> BTreeMap<PathBuf, BTreeSet<PathBuf>> {
    let mut list = Vec::new();
    rust_files(Path::new("src"), &mut list);
    let files: BTreeMap<Vec<String>, PathBuf> = list.into_iter().collect();
    let mut graph = BTreeMap::new();
    for (module, path) in &files {
        if is_hub(path) {
            continue;
        }
        let source = std::fs::read_to_string(path).unwrap();
        let deps: BTreeSet<PathBuf> = named_paths(&source)
            .iter()
            .filter_map(|p| resolve(module, p, &files))
            .filter(|d| *d != path && !is_hub(d))
            .cloned()
            .collect();
        graph.insert(path.clone(), deps);
    }
    graph
}

/// A cycle through `from`, if there is one (depth-first search).
fn cycle_from(graph: &BTreeMap<PathBuf, BTreeSet<PathBuf>>, from: &PathBuf) -> Option<Vec<PathBuf>> {
    let mut stack = vec![(from.clone(), vec![from.clone()])];
    let mut seen = BTreeSet::new();
    while let Some((node, trail)) = stack.pop() {
        for next in graph.get(&node).into_iter().flatten() {
            if next == from {
                return Some(trail.clone());
            }
            if seen.insert(next.clone()) {
                let mut t = trail.clone();
                t.push(next.clone());
                stack.push((next.clone(), t));
            }
        }
    }
    None
}

#[test]
fn no_file_in_src_imports_itself_through_others() {
    let graph = import_graph();
    assert!(graph.len() > 50, "the walk found only {} files", graph.len());
    let circles: Vec<String> = graph
        .keys()
        .filter_map(|f| cycle_from(&graph, f))
        .map(|c| {
            c.iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(" → ")
        })
        .collect();
    assert!(circles.is_empty(), "import circles:\n{}", circles.join("\n"));
}

#[test]
fn the_walk_sees_an_import_circle_when_there_is_one() {
    let mut graph = import_graph();
    let a = PathBuf::from("src/study/plan.rs");
    let b = PathBuf::from("src/study/spectrum.rs");
    assert!(graph[&b].contains(&a), "spectrum.rs should import plan.rs");
    graph.get_mut(&a).unwrap().insert(b.clone());
    assert!(cycle_from(&graph, &a).is_some());
}
