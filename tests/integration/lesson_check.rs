//! `wheelrail lesson check|list` end to end, and the claim kinds measured
//! by the library against independent truths: the closed-form frequencies
//! of the sleepers (V/d) and the roughness (V/λ), the samples of
//! `model::simulate`, recomputations over a window, a lone input's Sobol
//! index of 1, and `compare` against its two parts measured alone.

use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use wheelrail::lesson::{parse_lesson, reduce, Checker, Claim, Quantity, Reduce, Span};
use wheelrail::model::{simulate, ContactFactors, Model, Output as Series, Params, SolverOptions};

const FIXTURE: &str = "tests/lessons/all-kinds.md";

fn wheelrail(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wheelrail"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the binary runs")
}

fn fixture_text() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(FIXTURE)).unwrap()
}

/// `text` written to a fresh file `name` of this test's own folder.
fn lesson_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wheelrail-lesson-check-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// The 1-based line of the first line of `text` holding `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    text.lines()
        .position(|l| l.contains(needle))
        .expect("the needle is in the text")
        + 1
}

/// The line of the opening fence of the block whose id is `id`.
fn block_line(text: &str, id: &str) -> usize {
    line_of(text, &format!("\"id\": \"{id}\"")) - 1
}

/// The fixture with `from` replaced by `to` (which must occur once).
fn variant(from: &str, to: &str) -> String {
    let text = fixture_text();
    assert_eq!(
        text.matches(from).count(),
        1,
        "{from:?} occurs once in the fixture"
    );
    text.replace(from, to)
}

/// A malformed lesson: exit 2, `FILE:LINE:` on stderr with `what`, nothing run.
fn malformed(name: &str, text: &str, line: usize, what: &str) {
    let path = lesson_file(name, text);
    let out = wheelrail(&["lesson", "check", path.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{name}: {err}");
    assert!(
        err.contains(&format!("{}:{line}:", path.display())),
        "{name}: line {line} expected: {err}"
    );
    assert!(err.contains(what), "{name}: {what:?} expected: {err}");
    assert!(!err.contains("panicked"), "{name}: {err}");
    assert!(out.stdout.is_empty(), "{name}: nothing measured");
}

#[test]
fn the_fixture_holds_and_prints_every_claim_with_its_line() {
    let out = wheelrail(&["lesson", "check", FIXTURE]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = fixture_text();
    let ids = [
        "sleepers-20",
        "roughness-30",
        "mu-at-half",
        "faster-moves-sleepers",
        "marr-explains-all",
        "adaptive-runs",
    ];
    for id in ids {
        let line = block_line(&text, id);
        let prefix = format!("{FIXTURE}:{line}: {id}: measured ");
        assert!(
            stdout
                .lines()
                .any(|l| l.starts_with(&prefix) && l.ends_with(": holds")),
            "{prefix} in {stdout}"
        );
    }
    assert!(
        stdout.contains("12 claims in 1 files: 12 hold, 0 do not"),
        "{stdout}"
    );
}

#[test]
fn a_false_claim_exits_1_and_is_named() {
    let text = variant("\"expect\": 40, \"tol\": 0.2", "\"expect\": 41, \"tol\": 0.2");
    let path = lesson_file("false-peak.md", &text);
    let out = wheelrail(&["lesson", "check", path.to_str().unwrap()]);
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert_eq!(out.status.code(), Some(1), "{stdout}{stderr}");
    let line = block_line(&text, "roughness-20");
    assert!(
        stdout.contains(&format!(
            ":{line}: roughness-20: measured 39.99 Hz, expected 41 ± 0.2 Hz: DOES NOT HOLD"
        )),
        "{stdout}"
    );
    assert!(stderr.contains("claim 'roughness-20' does not hold"), "{stderr}");
    assert_eq!(
        stderr.lines().count(),
        1,
        "only the false claim is named: {stderr}"
    );
    assert!(stdout.contains("11 hold, 1 do not"), "{stdout}");
}

#[test]
fn a_false_relation_exits_1() {
    let text = variant(
        "\"kind\": \"compare\", \"relation\": \"a>b\"",
        "\"kind\": \"compare\", \"relation\": \"a<b\"",
    );
    let out = wheelrail(&[
        "lesson",
        "check",
        lesson_file("false-relation.md", &text).to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("claim 'faster-moves-sleepers' does not hold: measured false"),
        "{stderr}"
    );
}

#[test]
fn malformed_files_exit_2_naming_the_line() {
    let text = fixture_text();
    let claim = block_line(&text, "mu-at-half");
    let cases: [(&str, &str, &str, usize, &str); 10] = [
        ("bad-json.md", "\"series\": \"mu_total\", \"at\": 0.5,", "\"series\": \"mu_total\" \"at\": 0.5,", claim + 3, "invalid JSON"),
        ("no-minutes.md", "minutes: 10\n", "", 10, "missing key 'minutes'"),
        ("bad-kind.md", "\"kind\": \"value\", \"setting\": { \"set\": { \"t_end\": 1 } },\n  \"series\": \"mu_total\", \"at\"", "\"kind\": \"valeu\", \"setting\": { \"set\": { \"t_end\": 1 } },\n  \"series\": \"mu_total\", \"at\"", claim, "'valeu' is not a claim kind"),
        ("bad-series.md", "\"series\": \"mu_total\", \"at\": 0.5", "\"series\": \"mu_totl\", \"at\": 0.5", claim, "'mu_totl' is not an output id"),
        ("bad-input.md", "\"input\": \"marr\"", "\"input\": \"wavelength\"", block_line(&text, "marr-explains-all"), "'wavelength' is not an uncertain input"),
        ("bad-setting.md", "\"setting\": { \"set\": { \"t_end\": 1 } },\n  \"series\": \"mu_total\", \"at\"", "\"setting\": { \"set\": { \"t_end\": 100 } },\n  \"series\": \"mu_total\", \"at\"", claim, "t_end"),
        ("twice.md", "\"id\": \"mu-late-max\"", "\"id\": \"mu-at-half\"", block_line(&text, "mu-late-max"), "used twice"),
        ("no-notice.md", "## Notice\n", "## Noticed\n", line_of(&text, "## Explain"), "missing section '## Notice'"),
        ("setup-window.md", ", \"t0\": 0.4, \"t1\": 1 } } }", " } } }", line_of(&text, "```setup"), "fft window [1.7, 4] s is not within the run [0, 1] s"),
        ("no-expectation.md", ", \"between\": [0, 1] }", " }", claim, "expect: missing"),
    ];
    for (name, from, to, line, what) in cases {
        malformed(name, &variant(from, to), line, what);
    }
}

#[test]
fn a_file_named_for_another_id_is_refused() {
    let path = lesson_file("01-wiggles.md", &fixture_text());
    let out = wheelrail(&["lesson", "check", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("the file name says id 'wiggles'"));
}

#[test]
fn json_format_gives_every_claim_with_its_numbers() {
    let out = wheelrail(&["lesson", "check", FIXTURE, "--format", "json"]);
    assert_eq!(out.status.code(), Some(0));
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let lesson = &v[0];
    assert_eq!(
        (lesson["file"].as_str(), lesson["id"].as_str()),
        (Some(FIXTURE), Some("all-kinds"))
    );
    assert_eq!(lesson["title"], "Every claim kind, on short runs");
    let claims = lesson["claims"].as_array().unwrap();
    assert_eq!(claims.len(), 12);
    let c = claims.iter().find(|c| c["id"] == "sleepers-30").unwrap();
    for key in ["id", "line", "text", "kind", "value", "expected", "unit", "holds"] {
        assert!(c.get(key).is_some(), "{key} in {c}");
    }
    assert_eq!(
        (c["kind"].as_str(), c["unit"].as_str(), c["holds"].as_bool()),
        (Some("peak"), Some("Hz"), Some(true))
    );
    assert_eq!(c["expected"], "50 ± 0.3");
    assert!((c["value"].as_f64().unwrap() - 50.0).abs() < 0.3);
}

#[test]
fn list_gives_the_front_matter_of_each_file() {
    let out = wheelrail(&["lesson", "list", FIXTURE]);
    assert_eq!(out.status.code(), Some(0));
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(
        v,
        json!([{ "id": "all-kinds", "title": "Every claim kind, on short runs",
                 "goals": ["Check every claim kind against the model.", "Keep each run short: t_end = 1 s."],
                 "level": "introductory", "minutes": 10, "file": FIXTURE }])
    );
}

#[test]
fn every_lesson_of_the_repository_holds() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("lessons");
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .map(|d| d.filter_map(|e| e.ok()).map(|e| e.path()).collect::<Vec<_>>())
        .unwrap_or_default()
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .map(|p| format!("lessons/{}", p.file_name().unwrap().to_string_lossy()))
        .collect();
    files.sort();
    assert!(
        files.len() >= 8,
        "lessons/ must hold the eight lessons, found {files:?}"
    );
    let mut args = vec!["lesson", "check"];
    args.extend(files.iter().map(String::as_str));
    let out = wheelrail(&args);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The claim of `json` (a claim block's object), parsed alone.
fn claim(json: Value) -> Claim {
    Claim::from_json(json, 1).unwrap_or_else(|e| panic!("{e}"))
}

fn measure(checker: &mut Checker, json: Value) -> f64 {
    checker.measure(&claim(json).quantity).unwrap().expect("a value")
}

/// The nominal run at `train_speed`, 1 s long, by `model::simulate` directly.
fn run_at(speed: f64) -> wheelrail::model::Trajectory {
    let mut p = Params::default();
    p.set("t_end", 1.0).unwrap();
    p.set("train_speed", speed).unwrap();
    simulate(
        &Model::new(p, ContactFactors::default()).unwrap(),
        &SolverOptions::default(),
    )
    .unwrap()
}

#[test]
fn peaks_sit_at_the_sleeper_and_roughness_frequencies_at_two_speeds() {
    let (d, wavelength) = (
        Params::default().get("sleeper_distance").unwrap(),
        Params::default().get("wavelength").unwrap(),
    );
    let mut checker = Checker::new();
    for speed in [20.0, 30.0] {
        for f in [speed / d, speed / wavelength] {
            let peak = json!({ "id": "p", "text": "", "kind": "peak", "series": "z_r", "window": [0.4, 1],
                "setting": { "set": { "t_end": 1, "train_speed": speed } }, "near": f, "band": 3, "at_least": 0 });
            let measured = measure(&mut checker, peak);
            assert!(
                (measured - f).abs() < 0.05,
                "{speed} m/s: {measured} Hz vs {f} Hz"
            );
        }
    }
}

#[test]
fn values_are_simulates_samples_and_windows_recompute_from_them() {
    let run = run_at(20.0);
    let mu = run.get(Series::from_id("mu_total").unwrap());
    let mut checker = Checker::new();
    let value = |span: Value| {
        let mut c = json!({ "id": "v", "text": "", "kind": "value", "series": "mu_total",
                            "setting": { "set": { "t_end": 1 } }, "at_least": -1e9 });
        c.as_object_mut()
            .unwrap()
            .extend(span.as_object().unwrap().clone());
        c
    };
    for k in [0, 1, 262, 525] {
        let at = measure(&mut checker, value(json!({ "at": run.t[k] })));
        assert_eq!(at.to_bits(), mu[k].to_bits(), "t = {}", run.t[k]);
    }
    let window: Vec<usize> = (0..run.t.len())
        .filter(|&k| run.t[k] >= 0.5 && run.t[k] <= 1.0)
        .collect();
    let max = window.iter().map(|&k| mu[k]).fold(f64::NEG_INFINITY, f64::max);
    let min = window.iter().map(|&k| mu[k]).fold(f64::INFINITY, f64::min);
    let mean = window.iter().map(|&k| mu[k]).sum::<f64>() / window.len() as f64;
    let argmax = run.t[*window.iter().find(|&&k| mu[k] == max).unwrap()];
    let expected = [
        ("max", max),
        ("min", min),
        ("mean", mean),
        ("range", max - min),
        ("argmax", argmax),
    ];
    for (how, truth) in expected {
        let got = measure(&mut checker, value(json!({ "over": [0.5, 1], "reduce": how })));
        assert!(
            (got - truth).abs() <= 1e-12 * truth.abs().max(1.0),
            "{how}: {got} vs {truth}"
        );
    }
    assert_eq!(checker.cached(), 1, "one run serves every claim of one setting");
}

#[test]
fn reduce_reads_the_window_inclusively() {
    let t = [0.0, 0.5, 1.0, 1.5];
    let y = [3.0, 1.0, 2.0, 5.0];
    let over = |how| reduce(&t, &y, Span::Over(0.5, 1.0, how)).unwrap();
    assert_eq!(
        (over(Reduce::Max), over(Reduce::Min), over(Reduce::Mean)),
        (2.0, 1.0, 1.5)
    );
    assert_eq!(
        (over(Reduce::Argmax), over(Reduce::Argmin), over(Reduce::Range)),
        (1.0, 0.5, 1.0)
    );
    assert_eq!(reduce(&t, &y, Span::At(1.4)).unwrap(), 5.0);
    assert!(reduce(&t, &y, Span::Over(0.6, 0.9, Reduce::Max)).is_err());
}

#[test]
fn compare_is_its_two_parts_measured_alone() {
    let part = |speed: f64| {
        json!({ "kind": "value", "series": "F_n", "over": [0.5, 1], "reduce": "mean",
                                   "setting": { "set": { "t_end": 1, "train_speed": speed } } })
    };
    let alone = |speed: f64| {
        let mut p = part(speed);
        p.as_object_mut().unwrap().extend([
            ("id".into(), json!("x")),
            ("text".into(), json!("")),
            ("at_least".into(), json!(0)),
        ]);
        p
    };
    let mut checker = Checker::new();
    let (a, b) = (
        measure(&mut checker, alone(30.0)),
        measure(&mut checker, alone(20.0)),
    );
    let compare = |relation: &str, expectation: Value| {
        let mut c = json!({ "id": "c", "text": "", "kind": "compare", "relation": relation, "a": part(30.0), "b": part(20.0) });
        if let Value::Object(e) = expectation {
            c.as_object_mut().unwrap().extend(e);
        }
        c
    };
    assert_eq!(
        measure(&mut checker, compare("ratio", json!({ "at_least": 0 }))),
        a / b
    );
    assert_eq!(
        measure(&mut checker, compare("difference", json!({ "at_least": -1e9 }))),
        a - b
    );
    assert_eq!(
        measure(&mut checker, compare("a>b", Value::Null)),
        f64::from(u8::from(a > b))
    );
    assert_eq!(
        measure(&mut checker, compare("a<b", Value::Null)),
        f64::from(u8::from(a < b))
    );
    let direct = |speed| {
        let run = run_at(speed);
        let fn_ = run.get(Series::from_id("F_n").unwrap());
        let ks: Vec<usize> = (0..run.t.len()).filter(|&k| run.t[k] >= 0.5).collect();
        ks.iter().map(|&k| fn_[k]).sum::<f64>() / ks.len() as f64
    };
    assert_eq!((a, b), (direct(30.0), direct(20.0)));
}

#[test]
fn the_only_uncertain_inputs_sobol_index_is_one() {
    let mut checker = Checker::new();
    let sobol = json!({ "id": "s", "text": "", "kind": "sobol", "input": "wavelength", "at": 0.8, "at_least": 0,
                        "setting": { "uncertain": [{ "id": "wavelength", "delta": 0.1, "alpha": 1 }], "set": { "t_end": 1 }, "samples": 200 } });
    let s = measure(&mut checker, sobol);
    assert!((s - 1.0).abs() < 1e-9, "{s}");
}

#[test]
fn a_claims_setting_is_the_papers_method_unless_it_says_adaptive() {
    let c = claim(
        json!({ "id": "v", "text": "", "kind": "value", "series": "mu_total", "at": 0.5, "stat": "mean",
                          "setting": { "preset": "marr", "set": { "t_end": 1 } }, "at_least": 0 }),
    );
    let Quantity::Value { setting, .. } = &c.quantity else {
        panic!("a value claim")
    };
    assert!(!setting.config.adaptive);
    let e = claim(json!({ "id": "e", "text": "", "kind": "error", "measure": "runs",
                          "setting": { "preset": "marr", "adaptive": false }, "at_least": 0 }));
    let Quantity::Error { setting, .. } = &e.quantity else {
        panic!("an error claim")
    };
    assert!(
        setting.config.adaptive,
        "the error kind forces the adaptive study"
    );
}

#[test]
fn parse_gives_the_meta_and_every_block_with_its_line() {
    let text = fixture_text();
    let lesson = parse_lesson(&text).unwrap();
    let v = serde_json::to_value(&lesson).unwrap();
    assert_eq!(v["meta"]["model"], json!(["s3", "s13"]));
    assert_eq!(v["meta"]["prerequisites"], "None.");
    let blocks = v["blocks"].as_array().unwrap();
    let kinds: Vec<&str> = blocks.iter().map(|b| b["kind"].as_str().unwrap()).collect();
    assert_eq!(kinds.iter().filter(|k| **k == "claim").count(), 12);
    assert_eq!(&kinds[..3], ["predict", "predict", "setup"]);
    assert_eq!(blocks[2]["line"], line_of(&text, "```setup"));
    assert_eq!(blocks[2]["json"]["state"]["set"]["train_speed"], 30);
    assert_eq!(v.as_object().unwrap().len(), 2, "meta and blocks only: {v}");
}

fn proptest_config(cases: u32) -> proptest::test_runner::Config {
    use proptest::test_runner::RngSeed;
    let fresh = std::env::var_os("WHEELRAIL_FRESH_PROPTEST").is_some();
    proptest::test_runner::Config {
        cases,
        rng_seed: if fresh {
            RngSeed::Random
        } else {
            RngSeed::Fixed(22)
        },
        failure_persistence: None,
        ..Default::default()
    }
}

proptest::proptest! {
    #![proptest_config(proptest_config(256))]

    /// Any line of the fixture replaced by junk (fences, quotes, colons,
    /// brackets, headings) is parsed or refused on a line of the file, never a panic.
    #[test]
    fn a_damaged_lesson_is_refused_on_one_of_its_lines(
        at in 0usize..130,
        junk in "[-`~#:\\[\\]{}\",' a-z0-9μ]{0,24}",
    ) {
        let text = fixture_text();
        let mut lines: Vec<&str> = text.lines().collect();
        let at = at % lines.len();
        lines[at] = &junk;
        let damaged = lines.join("\n");
        if let Err(e) = parse_lesson(&damaged) {
            proptest::prop_assert!(e.line >= 1 && e.line <= lines.len() + 1, "line {} of {}: {e}", e.line, lines.len());
            proptest::prop_assert!(!e.message.is_empty());
        }
    }
}

#[test]
fn the_lesson_commands_help_ends_with_examples() {
    for args in [
        &["lesson", "--help"][..],
        &["lesson", "check", "--help"],
        &["lesson", "list", "--help"],
    ] {
        let out = wheelrail(args);
        let help = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success() && help.contains("Examples:"),
            "{args:?}: {help}"
        );
        assert!(
            help.contains(&format!("wheelrail {}", args[..args.len() - 1].join(" "))),
            "{args:?}: {help}"
        );
    }
}
