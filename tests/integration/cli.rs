//! The `wheelrail` binary end to end: the contract of docs/MODEL.md §15.

use serde_json::Value;
use std::process::{Command, Output};

fn wheelrail(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wheelrail"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn json_of(args: &[&str]) -> Value {
    let out = wheelrail(args);
    assert!(
        out.status.success(),
        "{args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("{args:?}: not JSON ({e})"))
}

/// A refusal: non-zero exit, one line on stderr naming `field`, no panic.
fn refused(args: &[&str], field: &str) {
    let out = wheelrail(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} should fail");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{args:?}: one line expected, got {err:?}"
    );
    assert!(err.contains(field), "{args:?}: {err:?} does not name {field}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    assert!(out.stdout.is_empty(), "{args:?}: nothing on stdout");
}

#[test]
fn params_lists_every_parameter_with_unit_default_and_range() {
    let table = json_of(&["params", "--format", "json"]);
    let rows = table.as_array().unwrap();
    let ids: Vec<&str> = rows.iter().map(|r| r["id"].as_str().unwrap()).collect();
    for id in [
        "m_body",
        "m_wheel",
        "marr",
        "sleeper_distance",
        "conicity",
        "c5",
        "t_end",
        "sample_rate",
        "m_rail",
        "sigma_long",
    ] {
        assert!(ids.contains(&id), "{id} missing");
    }
    let m_rail = rows.iter().find(|r| r["id"] == "m_rail").unwrap();
    assert!(m_rail["default"].is_null(), "m_rail is derived");
    assert!((m_rail["value"].as_f64().unwrap() - 39.564).abs() < 1e-3);
    let text = wheelrail(&["params"]);
    assert!(String::from_utf8_lossy(&text.stdout).contains("half wheelset mass"));
}

#[test]
fn simulate_writes_the_contract_json() {
    let v = json_of(&["simulate", "--series", "mu_total,F_n,z_r"]);
    assert_eq!(v["t"].as_array().unwrap().len(), 2101);
    let series = v["series"].as_object().unwrap();
    assert_eq!(series.len(), 3);
    assert_eq!(series["F_n"][0].as_f64().unwrap(), 800.0 * 9.81);
    for key in ["steps", "rejected", "rhs_evals"] {
        assert!(v["stats"][key].as_u64().unwrap() > 0 || key == "rejected");
    }
    let all = json_of(&["simulate", "--set", "t_end=0.5"]);
    assert_eq!(all["t"].as_array().unwrap().len(), 263);
    assert!(
        all["series"].as_object().unwrap().len() >= 35,
        "every output of docs/MODEL.md §10 by default"
    );
}

#[test]
fn simulate_csv_and_out_file() {
    let dir = std::env::temp_dir().join(format!("wheelrail-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("run.csv");
    let out = wheelrail(&[
        "simulate",
        "--set",
        "t_end=0.1",
        "--series",
        "mu_total,a",
        "--format",
        "csv",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let text = std::fs::read_to_string(&file).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,mu_total,a"));
    assert_eq!(lines.count(), 53);
}

#[test]
fn bad_arguments_name_the_parameter() {
    refused(&["simulate", "--set", "m_wheel=-1"], "m_wheel");
    refused(&["simulate", "--set", "train_speed=nan"], "train_speed");
    refused(&["simulate", "--set", "no_such_parameter=1"], "no_such_parameter");
    refused(&["simulate", "--set", "marr=abc"], "marr");
    refused(&["simulate", "--set", "marr"], "set");
    refused(&["simulate", "--series", "mu_total,nope"], "nope");
    refused(&["simulate", "--rtol", "0"], "rtol");
    refused(&["simulate", "--no-such-flag"], "--no-such-flag");
    refused(&["simulate", "--format", "xml"], "xml");
}

#[test]
fn pce_writes_the_contract_json() {
    let v = json_of(&["pce", "--preset", "marr", "--samples", "2000"]);
    for key in [
        "t",
        "output",
        "deterministic",
        "mean",
        "std",
        "quantiles",
        "sobol_first",
        "sobol_total",
        "loo_error",
        "pdf",
        "collocation",
    ] {
        assert!(!v[key].is_null(), "{key} missing");
    }
    assert_eq!(v["output"], "mu_total");
    assert_eq!(v["collocation"]["S"], 5);
    assert_eq!(v["collocation"]["Q"], 15);
    assert_eq!(v["collocation"]["points"].as_array().unwrap().len(), 15);
    let density = v["pdf"]["density"].as_array().unwrap();
    assert_eq!(density.len(), 2101);
    for row in density {
        let sum: f64 = row.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).sum();
        assert!(
            (sum - 1.0).abs() < 1e-9 || sum == 0.0,
            "a time column sums to {sum}"
        );
    }
    assert_eq!(v["pdf"]["edges"].as_array().unwrap().len(), 11);
    assert!(v["sobol_first"]["marr"].is_array());
}

#[test]
fn pce_refusals_name_the_field() {
    refused(&["pce", "--preset", "nope"], "preset");
    refused(&["pce", "--preset", "marr", "--points", "3"], "points");
    refused(&["pce", "--preset", "marr", "--scheme", "sobol"], "scheme");
    refused(&["pce", "--preset", "marr", "--delta", "1.5"], "delta");
    refused(&["pce", "--preset", "marr", "--output", "nope"], "output");
    refused(&["pce", "--preset", "marr", "--bins", "0"], "bins");
    refused(&["pce", "--preset", "marr", "--range", "1,0"], "range");
    refused(&["pce", "--uncertain", "no_such_thing"], "uncertain");
    refused(&["pce"], "uncertain");
}

#[test]
fn fft_finds_the_roughness_and_sleeper_lines() {
    let v = json_of(&["fft", "--series", "z_r", "--peaks", "4"]);
    let peaks: Vec<f64> = v["peaks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["f"].as_f64().unwrap())
        .collect();
    assert!(
        peaks.iter().any(|f| (f - 40.0).abs() < 1.0),
        "roughness line at V/γ = 40 Hz in {peaks:?}"
    );
    assert!(
        v["stochastic"].is_null(),
        "no stochastic part without uncertain parameters"
    );
    let s = json_of(&["fft", "--series", "z_r", "--preset", "marr"]);
    assert_eq!(
        s["stochastic"]["mean"].as_array().unwrap().len(),
        s["freq"].as_array().unwrap().len()
    );
    refused(&["fft", "--series", "z_r", "--t0", "3", "--t1", "2"], "t0");
    refused(&["fft", "--series", "z_r", "--window", "kaiser"], "window");
}

#[test]
fn mc_compares_with_the_surrogate() {
    let v = json_of(&["mc", "--preset", "marr", "--runs", "30", "--samples", "500"]);
    assert_eq!(v["runs"], 30);
    let w = v["comparison"]["wasserstein"].as_array().unwrap();
    assert_eq!(w.len(), 2101);
    assert!(w.iter().all(|x| x.as_f64().unwrap().is_finite()));
    refused(&["mc", "--preset", "marr", "--runs", "1"], "runs");
}

#[test]
fn a_reader_that_stops_early_is_not_an_error() {
    use std::io::Read;
    use std::process::Stdio;
    let mut child = Command::new(env!("CARGO_BIN_EXE_wheelrail"))
        .args(["simulate"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 16];
    child.stdout.take().unwrap().read_exact(&mut first).unwrap(); // then drop the pipe, like `| head`
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success() && err.is_empty(),
        "exit {:?}, stderr {err:?}",
        out.status
    );
}

/// `--sobol-total` is for the adaptive study (`pce`, `plot`); where it would
/// do nothing it is refused by name rather than ignored.
#[test]
fn sobol_total_is_refused_where_it_does_nothing() {
    for args in [
        &["mc", "--preset", "marr", "--sobol-total"][..],
        &["fft", "--preset", "marr", "--sobol-total"],
        &["fft", "--sobol-total"],
        &["pce", "--preset", "marr", "--sobol-total"],
        &[
            "plot",
            "--chart",
            "sobol",
            "--preset",
            "marr",
            "--sobol-total",
            "--out",
            "/tmp/sobol-total-refused.svg",
        ],
    ] {
        refused(args, "sobol_total");
    }
}
