//! The page's view state in Rust (`study::ViewState`) against the page's
//! own `www/state.js`: random states give the same URL in both, the same
//! engine config, and come back unchanged from their URL.
//!
//! Cases come from a fixed seed; set WHEELRAIL_FRESH_PROPTEST=1 for new ones.

use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, RngSeed, TestRunner};
use serde_json::Value;
use std::collections::BTreeMap;
use std::process::Command;
use wheelrail::study::{ViewFft, ViewInput, ViewState, PRESETS};

fn seed() -> RngSeed {
    if std::env::var_os("WHEELRAIL_FRESH_PROPTEST").is_some() {
        RngSeed::Random
    } else {
        RngSeed::Fixed(14)
    }
}

fn config(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: seed(),
        failure_persistence: None,
        ..Config::default()
    }
}

/// Numbers of every layout JavaScript writes: plain, tiny, huge, integral, negative.
fn number() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -1e3f64..1e3,
        1 => 1e-9f64..1e-5,
        1 => 1e19f64..1e24,
        1 => (0i32..100).prop_map(f64::from),
        1 => Just(0.5),
        2 => any::<f64>().prop_filter("finite", |x| x.is_finite()),
    ]
}

/// Text the page could hold, with characters the URL must escape (no `,`
/// or `:`, which separate the URL's lists in the page too).
fn text() -> impl Strategy<Value = String> {
    "[a-zA-Z0-9_+ .%=&?#/é-]{0,8}"
}

fn input() -> impl Strategy<Value = ViewInput> {
    ("[a-z_+ é%=&]{1,8}", number(), number()).prop_map(|(id, delta, alpha)| ViewInput { id, delta, alpha })
}

fn state() -> impl Strategy<Value = ViewState> {
    let preset = prop_oneof![
        Just(String::new()),
        proptest::sample::select(PRESETS.iter().map(|(n, _)| n.to_string()).collect::<Vec<_>>()),
    ];
    let study = (
        preset,
        proptest::collection::vec(input(), 0..4),
        0usize..30,
        proptest::option::of(0usize..10_000),
        text(),
        0u64..(1 << 53),
        0usize..1000,
        0usize..1_000_000,
        proptest::option::of((number(), number()).prop_map(|(a, b)| [a, b])),
    );
    let view = (
        text(),
        (text(), number(), number(), text()),
        proptest::collection::btree_map("[a-z_é+ ]{1,8}", number(), 0..4),
        any::<bool>(),
        number(),
        0usize..100_000,
        any::<bool>(),
        any::<bool>(),
    );
    (study, view).prop_map(
        |(
            (preset, uncertain, order, points, scheme, seed, bins, samples, range),
            (output, (series, t0, t1, window), set, adaptive, target_error, max_runs, sobol_total, embed),
        )| ViewState {
            preset,
            uncertain,
            order,
            points,
            scheme,
            seed,
            bins,
            samples,
            range,
            output,
            fft: ViewFft {
                series,
                t0,
                t1,
                window,
            },
            set: set.into_iter().collect::<BTreeMap<_, _>>(),
            adaptive,
            target_error,
            max_runs,
            sobol_total,
            embed,
        },
    )
}

/// A view whose adaptive fields are off keeps only their defaults: the URL
/// carries them only when adaptive is on (as state.js's toQuery).
fn as_carried(mut s: ViewState) -> ViewState {
    if !s.adaptive {
        let d = ViewState::default();
        s.target_error = d.target_error;
        s.max_runs = d.max_runs;
        s.sobol_total = d.sobol_total;
    }
    s
}

proptest! {
    #![proptest_config(config(512))]

    #[test]
    fn url_to_state_to_url_is_the_identity(s in state()) {
        let url = format!("http://127.0.0.1:8080/{}", s.to_query());
        let back = ViewState::from_url(&url).unwrap();
        prop_assert_eq!(&back, &as_carried(s.clone()));
        prop_assert_eq!(format!("http://127.0.0.1:8080/{}", back.to_query()), url);
    }

    #[test]
    fn the_state_as_json_reads_back_unchanged(s in state()) {
        let json = serde_json::to_value(&s).unwrap();
        prop_assert_eq!(ViewState::from_json(json).unwrap(), s);
    }
}

/// The JSON trees are equal, numbers compared as doubles (JavaScript writes 1, Rust 1.0).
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

#[test]
fn rust_and_state_js_write_the_same_url_and_config() {
    let mut runner = TestRunner::new(config(1));
    let strategy = state();
    let mut states: Vec<ViewState> = (0..300)
        .map(|_| strategy.new_tree(&mut runner).unwrap().current())
        .collect();
    states.push(ViewState::default());
    same_in_state_js(&states);
}

/// A fresh case's counterexample: t1 = −1140181886979128.25 lies halfway
/// between two shortest texts, which Rust wrote as …128.3 and the page as
/// …128.2 (ECMAScript takes the even one).
#[test]
#[allow(clippy::excessive_precision)] // the exact halfway values are the point
fn a_number_halfway_between_two_shortest_texts_is_written_as_the_page_writes_it() {
    let mut s = ViewState::default();
    s.fft.t0 = 70956655107661.125;
    s.fft.t1 = -1140181886979128.3;
    s.uncertain[0].delta = 858248380479635.25;
    assert!(
        s.to_query().contains("t1=-1140181886979128.2&"),
        "{}",
        s.to_query()
    );
    same_in_state_js(&[s]);
}

/// `states` give the same URL and config in Rust and in www/state.js, and
/// state.js reads each URL back as the state it carries.
fn same_in_state_js(states: &[ViewState]) {
    if Command::new("node").arg("--version").output().is_err() {
        eprintln!("no node on PATH: state.js not compared");
        return;
    }
    // one directory a call: the tests of this file run in parallel
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("wheelrail-view-state-{}-{call}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("states.json");
    std::fs::write(&file, serde_json::to_string(&states).unwrap()).unwrap();
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/view_state_js.mjs");
    let out = Command::new("node").arg(script).arg(&file).output().unwrap();
    assert!(
        out.status.success(),
        "node: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let js: Vec<Value> = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(js.len(), states.len());
    for (s, j) in states.iter().zip(&js) {
        assert_eq!(s.to_query(), j["query"].as_str().unwrap(), "{s:?}");
        assert!(
            same(&s.to_config_json(), &j["config"]),
            "{s:?}\nrust {}\njs   {}",
            s.to_config_json(),
            j["config"]
        );
        let back = ViewState::from_json(j["back"].clone()).unwrap();
        assert_eq!(
            back,
            as_carried(s.clone()),
            "state.js read its URL back as {}",
            j["back"]
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The page's default is the adaptive study, and a link or study file read by the
/// CLI means what it means in the page: without `adaptive=0` it is adaptive, while
/// the CLI's own flags keep the paper's method (`pce --help` says how to ask).
#[test]
fn a_link_without_adaptive_0_is_adaptive_in_the_cli_too() {
    let cli = |args: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_wheelrail"))
            .args(args)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8(out.stdout).unwrap()
    };
    let state = |url: &str| -> Value { serde_json::from_str(&cli(&["config", "--from-url", url])).unwrap() };
    assert_eq!(
        state("http://127.0.0.1:8080/?preset=marr")["adaptive"],
        Value::Bool(true)
    );
    assert_eq!(state("http://127.0.0.1:8080/")["adaptive"], Value::Bool(true));
    assert_eq!(
        state("http://127.0.0.1:8080/?preset=marr&adaptive=0")["adaptive"],
        Value::Bool(false)
    );
    // the page's default link is the default state's, short; the paper's method adds adaptive=0
    let default = ViewState::default();
    assert!(!default.to_query().contains("adaptive"), "{}", default.to_query());
    let paper = ViewState {
        adaptive: false,
        ..ViewState::default()
    };
    assert!(paper.to_query().ends_with("&adaptive=0"));
    let help = cli(&["pce", "--help"]);
    assert!(
        help.contains("--adaptive") && help.contains("paper's method"),
        "{help}"
    );
    assert!(
        help.contains("adaptive=0"),
        "pce --help says what a link means: {help}"
    );
}

/// A state or link naming a preset without its inputs (`{"preset": "sleeper_distance"}`,
/// `?preset=sleeper_distance`) studies the preset's inputs in Rust and in state.js alike;
/// it once studied the default marr under the preset's name.
#[test]
fn a_preset_named_without_its_inputs_studies_the_presets_inputs() {
    use wheelrail::study::{preset, PRESETS, PRESET_ALL as ALL};
    let names: Vec<&str> = PRESETS.iter().map(|(n, _)| *n).chain([ALL.0]).collect();
    for name in &names {
        let s = ViewState::from_json(serde_json::json!({ "preset": name })).unwrap();
        let ids: Vec<&str> = s.uncertain.iter().map(|u| u.id.as_str()).collect();
        assert_eq!(ids, preset(name).unwrap(), "{name}");
        let link = ViewState::from_url(&format!("http://h/?preset={}", name.replace('+', "%2B"))).unwrap();
        assert_eq!(link, s, "{name} as a link");
    }
    if Command::new("node").arg("--version").output().is_err() {
        return;
    }
    let script = format!(
        "import {{ normalize, fromQuery }} from '{}/www/state.js';
         const names = {};
         console.log(JSON.stringify(names.map((p) => [normalize({{ preset: p }}).uncertain.map((u) => u.id),
           normalize(fromQuery('?preset=' + encodeURIComponent(p)).partial).uncertain.map((u) => u.id)])));",
        env!("CARGO_MANIFEST_DIR"),
        serde_json::to_string(&names).unwrap()
    );
    let out = Command::new("node")
        .args(["--input-type=module", "-e", &script])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "node: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let js: Vec<(Vec<String>, Vec<String>)> = serde_json::from_slice(&out.stdout).unwrap();
    for (name, (from_state, from_link)) in names.iter().zip(js) {
        assert_eq!(from_state, preset(name).unwrap(), "state.js, {name}");
        assert_eq!(from_link, preset(name).unwrap(), "state.js link, {name}");
    }
}
