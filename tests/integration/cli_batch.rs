//! The binary for batch work: progress on stderr (only on a terminal),
//! Ctrl-C, CSV tables, study files shared with the page, completions.

use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_wheelrail");

fn wheelrail(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().expect("the binary runs")
}

fn ok(args: &[&str]) -> Output {
    let out = wheelrail(args);
    assert!(
        out.status.success(),
        "{args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn json_of(args: &[&str]) -> Value {
    serde_json::from_slice(&ok(args).stdout).unwrap_or_else(|e| panic!("{args:?}: not JSON ({e})"))
}

fn text_of(args: &[&str]) -> String {
    String::from_utf8(ok(args).stdout).unwrap()
}

/// A refusal: non-zero exit, one line on stderr naming `field`, nothing on stdout.
fn refused(args: &[&str], field: &str) -> String {
    let out = wheelrail(args);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!out.status.success(), "{args:?} should fail");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{args:?}: one line expected, got {err:?}"
    );
    assert!(err.contains(field), "{args:?}: {err:?} does not name {field}");
    assert!(out.stdout.is_empty(), "{args:?}: nothing on stdout");
    err
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wheelrail-batch-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Short runs (0.5 s, 263 samples) keep the end-to-end tests quick.
const SHORT: [&str; 2] = ["--set", "t_end=0.5"];

fn with<'a>(a: &[&'a str], b: &[&'a str]) -> Vec<&'a str> {
    a.iter().chain(b).copied().collect()
}

/// A CSV as its header and rows of numbers (an empty cell is NaN).
fn csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            let cells: Vec<f64> = l
                .split(',')
                .map(|c| {
                    if c.is_empty() {
                        f64::NAN
                    } else {
                        c.parse().unwrap_or_else(|_| panic!("{c:?} is not a number"))
                    }
                })
                .collect();
            assert_eq!(cells.len(), header.len(), "{l}");
            cells
        })
        .collect();
    (header, rows)
}

fn column(header: &[String], rows: &[Vec<f64>], name: &str) -> Vec<f64> {
    let j = header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"));
    rows.iter().map(|r| r[j]).collect()
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap_or(f64::NAN))
        .collect()
}

/// Equal as doubles, bit for bit (NaN where JSON has null).
fn assert_same(a: &[f64], b: &[f64], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()),
            "{what}[{k}]: {x} vs {y}"
        );
    }
}

// ------------------------------------------------------------------ progress

/// Runs `command` (a shell line) with stdin, stdout and stderr on a
/// pseudo-terminal, through util-linux's `script`, and returns what the
/// terminal showed. `script` rather than a pty crate: it is on every Debian
/// system (and this project's CI), and a test needs nothing more.
fn on_terminal(command: &str) -> String {
    let out = Command::new("script")
        .args(["-q", "-e", "-c", command, "/dev/null"])
        .env("TERM", "xterm")
        .stdin(Stdio::null())
        .output()
        .expect("util-linux `script` runs (apt-get install bsdutils / util-linux)");
    assert!(
        out.status.success(),
        "{command}: {}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn progress_shows_on_a_terminal_only_and_stdout_stays_clean() {
    let dir = temp_dir("progress");
    for (command, args) in [
        (
            "pce",
            vec![
                "pce",
                "--preset",
                "marr",
                "--set",
                "t_end=0.5",
                "--samples",
                "500",
            ],
        ),
        (
            "mc",
            vec![
                "mc",
                "--preset",
                "marr",
                "--runs",
                "20",
                "--set",
                "t_end=0.5",
                "--samples",
                "500",
            ],
        ),
        (
            "fft",
            vec!["fft", "--preset", "marr", "--set", "t_end=0.5", "--format", "csv"],
        ),
    ] {
        // In a pipe: nothing on stderr, the result alone on stdout.
        let piped = ok(&args);
        assert!(
            piped.stderr.is_empty(),
            "{command}: {}",
            String::from_utf8_lossy(&piped.stderr)
        );
        let total = if command == "mc" { 35 } else { 15 };
        // On a terminal (stdout to a file, so what the terminal shows is stderr).
        let file = dir.join(format!("{command}.out"));
        let line = format!("{BIN} {} > {}", args.join(" "), s(&file));
        let shown = on_terminal(&line);
        assert!(
            shown.contains(&format!("/{total} runs")),
            "{command}: no bar in {shown:?}"
        );
        assert!(
            shown.contains("runs/s") && shown.contains(" left"),
            "{command}: {shown:?}"
        );
        assert_eq!(
            std::fs::read(&file).unwrap(),
            piped.stdout,
            "{command}: stdout is the same result"
        );
        // --quiet: nothing.
        let quiet = on_terminal(&format!("{BIN} --quiet {} > {}", args.join(" "), s(&file)));
        assert!(!quiet.contains("runs"), "{command} --quiet showed {quiet:?}");
        assert_eq!(std::fs::read(&file).unwrap(), piped.stdout);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn ctrl_c_stops_a_long_study_and_writes_nothing() {
    let dir = temp_dir("cancel");
    let file = dir.join("mc.json");
    // 20 000 direct runs take minutes; the test fails on its own deadline if Ctrl-C is not heard.
    let mut child = Command::new(BIN)
        .args(["mc", "--preset", "marr", "--runs", "20000", "--out", s(&file)])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1500));
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(60) {
            child.kill().unwrap();
            panic!("still running 60 s after Ctrl-C");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert_eq!(err.lines().count(), 1, "{err:?}");
    assert!(err.starts_with("error: cancelled: "), "{err:?}");
    assert!(err.contains("nothing written"), "{err:?}");
    assert!(out.stdout.is_empty());
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
    assert!(left.is_empty(), "no file, not even a partial one: {left:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

// ------------------------------------------------------------------ tables

#[test]
fn pce_csv_holds_the_json_statistics() {
    let args = with(&["pce", "--preset", "marr+lateral", "--samples", "1000"], &SHORT);
    let report = json_of(&args);
    let text = text_of(&with(&args, &["--format", "csv"]));
    let (header, rows) = csv(&text);
    assert_eq!(
        header.join(","),
        "t,deterministic,mean,std,p05,p50,p95,loo_error,sobol_first:lateral,sobol_first:marr,sobol_total:lateral,sobol_total:marr"
    );
    assert_eq!(rows.len(), 263);
    for (name, key) in [
        ("t", &report["t"]),
        ("deterministic", &report["deterministic"]),
        ("mean", &report["mean"]),
        ("std", &report["std"]),
        ("loo_error", &report["loo_error"]),
    ] {
        assert_same(&column(&header, &rows, name), &numbers(key), name);
    }
    for q in ["p05", "p50", "p95"] {
        assert_same(&column(&header, &rows, q), &numbers(&report["quantiles"][q]), q);
    }
    for kind in ["sobol_first", "sobol_total"] {
        for id in ["marr", "lateral"] {
            assert_same(
                &column(&header, &rows, &format!("{kind}:{id}")),
                &numbers(&report[kind][id]),
                kind,
            );
        }
    }
}

#[test]
fn the_pdf_table_is_the_json_heatmap_in_long_form() {
    let dir = temp_dir("pdf");
    let file = dir.join("pdf.csv");
    let args = with(
        &["pce", "--preset", "marr", "--samples", "1000", "--bins", "7"],
        &SHORT,
    );
    let report = json_of(&with(&args, &["--pdf-csv", s(&file)]));
    let (header, rows) = csv(&std::fs::read_to_string(&file).unwrap());
    assert_eq!(header, ["t", "bin_lo", "bin_hi", "density"]);
    assert_eq!(rows.len(), 263 * 7);
    let t = numbers(&report["t"]);
    let edges = numbers(&report["pdf"]["edges"]);
    for (i, row) in rows.iter().enumerate() {
        let (k, b) = (i / 7, i % 7);
        let density = report["pdf"]["density"][k][b].as_f64().unwrap();
        assert_same(row, &[t[k], edges[b], edges[b + 1], density], "row");
    }
    // The same table from mc, over its own histogram.
    let mc = json_of(&with(
        &[
            "mc",
            "--preset",
            "marr",
            "--runs",
            "30",
            "--bins",
            "5",
            "--pdf-csv",
            s(&file),
        ],
        &SHORT,
    ));
    let (_, rows) = csv(&std::fs::read_to_string(&file).unwrap());
    assert_eq!(rows.len(), 263 * 5);
    assert_eq!(rows[3][3], mc["pdf"]["density"][0][3].as_f64().unwrap());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn mc_and_fft_csv_hold_their_json() {
    let args = with(&["mc", "--preset", "marr", "--runs", "25"], &SHORT);
    let report = json_of(&args);
    let (header, rows) = csv(&text_of(&with(&args, &["--format", "csv"])));
    assert_eq!(
        header.join(","),
        "t,mean,std,p05,p50,p95,pce_mean,pce_std,wasserstein,ks,rmse"
    );
    assert_eq!(rows.len(), 263);
    assert_same(&column(&header, &rows, "mean"), &numbers(&report["mean"]), "mean");
    assert_same(
        &column(&header, &rows, "p95"),
        &numbers(&report["quantiles"]["p95"]),
        "p95",
    );
    assert_same(
        &column(&header, &rows, "ks"),
        &numbers(&report["comparison"]["ks"]),
        "ks",
    );

    let det = ["fft", "--series", "z_r"];
    let report = json_of(&det);
    let (header, rows) = csv(&text_of(&with(&det, &["--format", "csv"])));
    assert_eq!(header, ["freq", "amplitude"]);
    assert_same(
        &column(&header, &rows, "amplitude"),
        &numbers(&report["amplitude"]),
        "amplitude",
    );

    let stochastic = with(&["fft", "--series", "z_r", "--preset", "marr"], &SHORT);
    let report = json_of(&stochastic);
    let (header, rows) = csv(&text_of(&with(&stochastic, &["--format", "csv"])));
    assert_eq!(header, ["freq", "amplitude", "mean", "p05", "p95"]);
    assert_eq!(rows.len(), report["freq"].as_array().unwrap().len());
    assert_same(
        &column(&header, &rows, "p05"),
        &numbers(&report["stochastic"]["p05"]),
        "p05",
    );
    refused(&with(&stochastic, &["--pdf-csv", "x.csv"]), "pdf-csv");
}

/// The adaptive table's intervals, sources and Q² are the JSON's, the
/// total indices' intervals of a pick-freeze design (`--sobol-total`)
/// included; the estimator's name is the one text column.
#[test]
fn the_adaptive_csv_holds_the_total_indices_intervals_and_sources() {
    let args = [
        "pce",
        "--preset",
        "all",
        "--adaptive",
        "--set",
        "t_end=0.2",
        "--target-error",
        "0.13",
        "--max-runs",
        "1300",
        "--sobol-total",
        "--samples",
        "1000",
    ];
    let report = json_of(&args);
    let text = text_of(&with(&args, &["--format", "csv"]));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert!(rows.iter().all(|r| r.len() == header.len()));
    let cells = |name: &str| -> Vec<&str> {
        let j = header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name}"));
        rows.iter().map(|r| r[j]).collect()
    };
    let as_numbers = |c: Vec<&str>| -> Vec<f64> {
        c.iter()
            .map(|x| {
                if x.is_empty() {
                    f64::NAN
                } else {
                    x.parse().unwrap()
                }
            })
            .collect()
    };
    let ends = |key: &str, id: &str, e: usize| -> Vec<f64> {
        report[key][id]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x[e].as_f64().unwrap_or(f64::NAN))
            .collect()
    };
    let ids: Vec<&str> = report["collocation"]["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(ids.len(), 8);
    for id in ids {
        for (col, key, e) in [
            ("sobol_first_lo", "sobol_first_interval", 0),
            ("sobol_first_hi", "sobol_first_interval", 1),
            ("sobol_total_lo", "sobol_total_ci", 0),
            ("sobol_total_hi", "sobol_total_ci", 1),
        ] {
            let name = format!("{col}:{id}");
            assert_same(&as_numbers(cells(&name)), &ends(key, id, e), &name);
        }
        let total = as_numbers(cells(&format!("sobol_total:{id}")));
        assert_same(&total, &numbers(&report["sobol_total"][id]), "sobol_total");
    }
    let sources: Vec<&str> = report["sobol_source"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(cells("sobol_source"), sources);
    assert_same(
        &as_numbers(cells("sobol_q2")),
        &numbers(&report["sobol_q2"]),
        "sobol_q2",
    );
    // every time has its total index and interval here, some from the design
    assert!(sources.contains(&"pick_freeze"), "{sources:?}");
    assert!(cells("sobol_total_lo:marr").iter().all(|c| !c.is_empty()));
}

// ------------------------------------------------------------------ study files

/// What the page's `wheelrail.getState()` returns for its default view
/// with the adaptive study unticked (`?adaptive=0`): the paper's method,
/// the CLI's default, so the files below run what the flags run.
fn page_default_state() -> Value {
    json!({
        "preset": "marr", "uncertain": [{"id": "marr", "delta": 0.5, "alpha": 1}], "order": 4, "points": null,
        "scheme": "hammersley", "seed": 1, "bins": 10, "samples": 5000, "range": null, "output": "mu_total",
        "fft": {"series": "z_r", "t0": 1.7, "t1": 4, "window": "hann"}, "set": {}, "adaptive": false,
        "target_error": 0.05, "max_runs": 1000, "sobol_total": false, "embed": false
    })
}

/// The JSON trees are equal, numbers compared as doubles (the page writes 4, Rust 4.0).
fn same(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => x.as_f64() == y.as_f64(),
        (Value::Array(x), Value::Array(y)) => x.len() == y.len() && x.iter().zip(y).all(|(p, q)| same(p, q)),
        (Value::Object(x), Value::Object(y)) => {
            x.len() == y.len() && x.iter().all(|(k, v)| y.get(k).is_some_and(|w| same(v, w)))
        }
        _ => a == b,
    }
}

fn write_json(dir: &Path, name: &str, v: &Value) -> PathBuf {
    let file = dir.join(name);
    std::fs::write(&file, v.to_string()).unwrap();
    file
}

#[test]
fn a_page_state_runs_the_pages_study() {
    let dir = temp_dir("state");
    let state = write_json(&dir, "state.json", &page_default_state());
    let from_file = ok(&["pce", "--config", s(&state)]).stdout;
    // The page runs its selection (marr, δ = 0.5, Beta(2, 2)): the same as the preset.
    assert_eq!(
        from_file,
        ok(&["pce", "--preset", "marr"]).stdout,
        "identical numbers"
    );
    // The wasm tests hold the page's engine to this fixture (make web-fixtures).
    let fixture = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/web-fixtures/pce_marr.json");
    if let Ok(text) = std::fs::read_to_string(&fixture) {
        let (a, b): (Value, Value) = (
            serde_json::from_slice(&from_file).unwrap(),
            serde_json::from_str(&text).unwrap(),
        );
        for key in ["t", "mean", "std", "loo_error"] {
            assert_same(&numbers(&a[key]), &numbers(&b[key]), key);
        }
    } else {
        eprintln!(
            "no {} (make web-fixtures): compared with the flags' run only",
            fixture.display()
        );
    }
    // The "Whole result (JSON)" download runs its state.
    let whole = json!({"state": page_default_state(), "config": {"order": 4}, "summary": {"S": 5}, "pce": {}, "fft": {}});
    let whole = write_json(&dir, "whole.json", &whole);
    assert_eq!(ok(&["pce", "--config", s(&whole)]).stdout, from_file);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn flags_override_the_study_file() {
    let dir = temp_dir("override");
    let mut state = page_default_state();
    state["set"] = json!({"t_end": 0.5, "train_speed": 30});
    state["fft"] = json!({"series": "z_r", "t0": 0.2, "t1": 0.45, "window": "hann"});
    state["uncertain"] = json!([{"id": "marr", "delta": 0.3, "alpha": 2}]);
    let file = write_json(&dir, "state.json", &state);
    let flags = [
        "--seed",
        "3",
        "--samples",
        "800",
        "--set",
        "train_speed=25",
        "--delta",
        "0.2",
    ];
    assert_eq!(
        ok(&with(&["pce", "--config", s(&file)], &flags)).stdout,
        ok(&with(
            &[
                "pce",
                "--uncertain",
                "marr",
                "--alpha",
                "2",
                "--beta",
                "2",
                "--set",
                "t_end=0.5"
            ],
            &flags
        ))
        .stdout
    );
    // --preset replaces the file's selection; mc and fft read the file too.
    let mc = json_of(&[
        "mc",
        "--config",
        s(&file),
        "--runs",
        "12",
        "--preset",
        "marr+lateral",
    ]);
    assert_eq!(mc["points"][0].as_array().unwrap().len(), 2);
    let fft = json_of(&["fft", "--config", s(&file), "--t1", "0.4"]);
    assert_eq!(
        (fft["series"].as_str(), fft["t1"].as_f64()),
        (Some("z_r"), Some(0.4))
    );
    assert!(fft["stochastic"]["mean"].is_array());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_bad_study_file_is_refused_naming_the_field() {
    let dir = temp_dir("bad");
    for (name, change, field) in [
        ("unknown", json!({"colour": "red"}), "colour"),
        ("fft", json!({"fft": {"peaks": 3}}), "fft.peaks"),
        ("order", json!({"order": "four"}), "order"),
        (
            "delta",
            json!({"uncertain": [{"id": "marr", "delta": 2}]}),
            "delta",
        ),
        ("window", json!({"fft": {"window": "hamming"}}), "window"),
        ("set", json!({"set": {"m_wheel": -1}}), "m_wheel"),
        ("preset", json!({"preset": "nope"}), "preset"),
    ] {
        let mut state = page_default_state();
        for (k, v) in change.as_object().unwrap() {
            state[k] = v.clone();
        }
        let file = write_json(&dir, &format!("{name}.json"), &state);
        refused(&["pce", "--config", s(&file)], field);
        refused(&["url", s(&file)], field);
    }
    // The page's adaptive mode runs from its study file too (a short run keeps it quick).
    let mut state = page_default_state();
    state["adaptive"] = json!(true);
    state["set"] = json!({"t_end": 0.5});
    state["fft"] = json!({"series": "z_r", "t0": 0.2, "t1": 0.45, "window": "hann"});
    let file = write_json(&dir, "adaptive.json", &state);
    let out = wheelrail(&["pce", "--config", s(&file), "--quiet"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let report: Value = serde_json::from_slice(&out.stdout).unwrap();
    let t = report["t"].as_array().unwrap().len();
    assert!(report["runs"].as_u64().unwrap() > 0);
    assert_eq!(report["pdf_error"].as_array().unwrap().len(), t);
    assert_eq!(report["pdf_method"].as_array().unwrap().len(), t);
    state["target_error"] = json!(1.5);
    let file = write_json(&dir, "adaptive_bad.json", &state);
    refused(&["pce", "--config", s(&file)], "target_error");
    refused(&["pce", "--config", s(&dir.join("missing.json"))], "config");
    std::fs::write(dir.join("broken.json"), "{").unwrap();
    refused(&["pce", "--config", s(&dir.join("broken.json"))], "config");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn url_and_config_move_a_view_both_ways() {
    let dir = temp_dir("url");
    let mut state = page_default_state();
    state["preset"] = json!("a+b");
    state["uncertain"] =
        json!([{"id": "a", "delta": 0.25, "alpha": 1}, {"id": "b", "delta": 0.5, "alpha": 3}]);
    state["set"] = json!({"train_speed": 30, "marr": 4e-5});
    state["range"] = json!([0.1, 0.4]);
    let file = write_json(&dir, "state.json", &state);
    let url = text_of(&["url", s(&file)]);
    assert_eq!(
        url.trim(),
        "http://127.0.0.1:8080/?preset=a%2Bb&u=a:0.25:1,b:0.5:3&order=4&scheme=hammersley&seed=1&bins=10\
         &samples=5000&range=0.1,0.4&output=mu_total&fft=z_r&t0=1.7&t1=4&window=hann&set=marr:0.00004,train_speed:30\
         &adaptive=0"
    );
    let back: Value = serde_json::from_str(&text_of(&["config", "--from-url", url.trim()])).unwrap();
    assert!(same(&back, &state), "the link gives back the state: {back}");
    let again = write_json(&dir, "again.json", &back);
    assert_eq!(
        text_of(&["url", s(&again)]),
        url,
        "URL → config → URL is the identity"
    );
    let other = text_of(&[
        "url",
        s(&file),
        "--base",
        "https://example.org/wr/index.html?old=1#x",
    ]);
    assert!(
        other.starts_with("https://example.org/wr/index.html?preset=a%2Bb&"),
        "{other}"
    );
    refused(
        &["config", "--from-url", "http://127.0.0.1:8080/?order=x"],
        "order",
    );
    refused(&["config", "--from-url", "?u=nope:0.5:1"], "nope");
    let _ = std::fs::remove_dir_all(&dir);
}

// ------------------------------------------------------------------ shell niceties

#[test]
fn completions_cover_every_subcommand() {
    for shell in ["bash", "zsh", "fish"] {
        let script = text_of(&["completions", shell]);
        for sub in [
            "simulate",
            "pce",
            "mc",
            "fft",
            "bench",
            "url",
            "config",
            "completions",
        ] {
            assert!(script.contains(sub), "{shell}: {sub} missing");
        }
        assert!(
            script.contains("pdf-csv") && script.contains("quiet"),
            "{shell}: options missing"
        );
    }
    refused(&["completions", "cmd"], "cmd");
}

#[test]
fn every_subcommand_help_ends_with_examples() {
    for sub in [
        "params",
        "simulate",
        "pce",
        "mc",
        "fft",
        "bench",
        "url",
        "config",
        "completions",
    ] {
        let help = text_of(&[sub, "--help"]);
        assert!(help.contains("Examples:"), "{sub}: {help}");
        assert!(
            help.contains(&format!("wheelrail {sub}")),
            "{sub}: no example of itself"
        );
    }
}
