//! A study's memory (docs/MODEL.md §15, "Memory"): the estimate against the
//! peak the built binary reaches (GNU time's maximum resident set), heavy
//! settings refused by name before any run, and the longest run a budget
//! allows completing within it.

use serde_json::json;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use wheelrail::study::{mc_estimate, pce_estimate, MemoryBudget, StudyConfig, StudyPlan};

const BIN: &str = env!("CARGO_BIN_EXE_wheelrail");
const TIME: &str = "/usr/bin/time";

/// A temporary folder, removed when the test ends.
struct Scratch(PathBuf);

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

fn scratch(name: &str) -> Scratch {
    let dir = std::env::temp_dir().join(format!("wheelrail-memory-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    Scratch(dir)
}

/// Runs the binary under GNU time; returns its output and peak resident set (bytes).
fn run_measured(args: &[&str], dir: &Path) -> (Output, f64) {
    assert!(
        Path::new(TIME).exists(),
        "this test measures peaks with GNU time: apt-get install time"
    );
    let report = dir.join("peak.txt");
    let out = Command::new(TIME)
        .args(["-f", "%M", "-o"])
        .arg(&report)
        .arg(BIN)
        .args(["--quiet"])
        .args(args)
        .output()
        .expect("GNU time runs the binary");
    let text = std::fs::read_to_string(&report).expect("GNU time's report");
    let kib: f64 = text
        .lines()
        .rev()
        .find_map(|l| l.trim().parse().ok())
        .unwrap_or_else(|| panic!("no peak in {text:?}"));
    (out, kib * 1024.0)
}

fn marr_plan(t_end: f64, sample_rate: f64) -> StudyPlan {
    let c = StudyConfig::from_json(json!({
        "preset": "marr",
        "set": {"t_end": t_end, "sample_rate": sample_rate}
    }))
    .expect("config");
    StudyPlan::new(c).expect("plan").recording(&[])
}

fn set_args(t_end: f64, sample_rate: f64) -> Vec<String> {
    vec![
        "--set".into(),
        format!("t_end={t_end}"),
        "--set".into(),
        format!("sample_rate={sample_rate}"),
    ]
}

fn pce_args(t_end: f64, sample_rate: f64, out: &Path) -> Vec<String> {
    let mut a: Vec<String> = vec!["pce".into(), "--preset".into(), "marr".into()];
    a.extend(set_args(t_end, sample_rate));
    a.extend(["--out".into(), out.display().to_string()]);
    a
}

fn strs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

#[test]
fn the_estimate_is_within_a_factor_of_two_of_the_measured_peak() {
    let dir = scratch("estimate");
    let out = dir.join("r.json");
    let mut cases: Vec<(Vec<String>, f64)> = [(4.0, 5000.0), (4.0, 20000.0), (12.0, 20000.0)]
        .iter()
        .map(|&(t_end, rate)| {
            (
                pce_args(t_end, rate, &out),
                pce_estimate(&marr_plan(t_end, rate)).bytes,
            )
        })
        .collect();
    // Monte Carlo: its direct runs and their matrices on top of the PCE study.
    let mut mc: Vec<String> = vec![
        "mc".into(),
        "--preset".into(),
        "marr".into(),
        "--runs".into(),
        "100".into(),
    ];
    mc.extend(set_args(1.0, 10000.0));
    mc.extend(["--out".into(), out.display().to_string()]);
    cases.push((mc, mc_estimate(&marr_plan(1.0, 10000.0), 100).bytes));
    for (args, estimate) in cases {
        let (status, peak) = run_measured(&strs(&args), &dir);
        assert!(
            status.status.success(),
            "{}",
            String::from_utf8_lossy(&status.stderr)
        );
        let ratio = estimate / peak;
        eprintln!("{args:?}: estimate {estimate:.3e} B, peak {peak:.3e} B, ratio {ratio:.2}");
        assert!(
            (0.5..=2.0).contains(&ratio),
            "{args:?}: estimate {estimate:.3e} B against a peak of {peak:.3e} B"
        );
    }
}

/// The three-input case at the longest and finest setting (far beyond any
/// machine's memory): refused by name under a 2G budget, at
/// once: the process never grows past what a refusal needs.
#[test]
fn a_heavy_setting_is_refused_by_name_before_any_run() {
    let dir = scratch("heavy");
    let out_file = dir.join("r.json");
    let mut args: Vec<String> = vec![
        "pce".into(),
        "--preset".into(),
        "marr+track_stiffness+sleeper_distance".into(),
    ];
    args.extend(set_args(60.0, 20000.0));
    args.extend([
        "--max-memory".into(),
        "2G".into(),
        "--out".into(),
        out_file.display().to_string(),
    ]);
    let (out, peak) = run_measured(&strs(&args), &dir);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.starts_with(
            "error: sample_rate: t_end × sample_rate (1200001 times) × 71 runs × 1 output needs ~"
        ),
        "{err}"
    );
    assert!(
        err.contains("GiB; the limit here is 2.0 GiB (--max-memory): lower sample_rate or t_end"),
        "{err}"
    );
    assert!(!out_file.exists(), "nothing is written");
    assert!(
        peak < 64.0 * 1048576.0,
        "the refusal ran something: peak {peak:.3e} B"
    );
}

/// Beyond any machine: a million-sample Monte Carlo at 60 s and 20 kHz is
/// refused under the default budget, whatever the machine.
#[test]
fn a_heavy_monte_carlo_is_refused_under_the_default_budget() {
    let dir = scratch("mc");
    let mut args: Vec<String> = vec![
        "mc".into(),
        "--preset".into(),
        "marr".into(),
        "--runs".into(),
        "100000".into(),
    ];
    args.extend(set_args(60.0, 20000.0));
    let (out, peak) = run_measured(&strs(&args), &dir);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.starts_with("error: sample_rate: t_end × sample_rate (1200001 times) × 100016 runs"),
        "{err}"
    );
    assert!(
        err.contains("available): lower sample_rate, t_end or runs"),
        "{err}"
    );
    assert!(
        peak < 64.0 * 1048576.0,
        "the refusal ran something: peak {peak:.3e} B"
    );
    let plan = marr_plan(60.0, 20000.0);
    assert!(mc_estimate(&plan, 100_000).bytes > MemoryBudget::native_default().bytes as f64);
}

#[test]
fn every_study_command_refuses_a_heavy_setting_and_a_bad_size_by_name() {
    let dir = scratch("commands");
    let svg = dir.join("c.svg").display().to_string();
    let heavy = set_args(60.0, 20000.0);
    let commands: Vec<Vec<String>> = vec![
        vec!["pce".into(), "--preset".into(), "marr".into()],
        vec![
            "pce".into(),
            "--preset".into(),
            "marr".into(),
            "--adaptive".into(),
        ],
        vec!["mc".into(), "--preset".into(), "marr".into()],
        vec!["fft".into(), "--preset".into(), "marr".into()],
        vec!["fft".into()],
        vec!["simulate".into()],
        vec!["plot".into(), "--chart".into(), "pdf".into(), "--out".into(), svg],
    ];
    for command in commands {
        let mut args = command.clone();
        args.extend(heavy.iter().cloned());
        args.extend(["--max-memory".into(), "20M".into()]);
        let out = Command::new(BIN)
            .arg("--quiet")
            .args(&args)
            .output()
            .expect("runs");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{command:?}: {err}");
        assert!(
            err.starts_with("error: sample_rate: t_end × sample_rate (1200001 times)"),
            "{command:?}: {err}"
        );
        assert!(
            err.contains("the limit here is 20 MiB (--max-memory): lower sample_rate"),
            "{command:?}: {err}"
        );

        let mut bad = command.clone();
        bad.extend(["--max-memory".into(), "2X".into()]);
        let out = Command::new(BIN)
            .arg("--quiet")
            .args(&bad)
            .output()
            .expect("runs");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{command:?}: {err}");
        assert!(
            err.starts_with("error: max-memory: '2X' is not a size"),
            "{command:?}: {err}"
        );
    }
}

/// The finest sample rate and the longest t_end (to 0.01 s) whose estimate
/// fits a 160M budget: the study completes, within the budget, and a
/// little longer is refused.
#[test]
fn the_longest_run_the_budget_allows_completes_within_it() {
    let budget = 160.0 * 1048576.0;
    let rate = 20000.0;
    let fits = |t_end: f64| pce_estimate(&marr_plan(t_end, rate)).bytes <= budget;
    let (mut lo, mut hi) = (1u32, 6000u32); // hundredths of a second
    assert!(fits(f64::from(lo) / 100.0) && !fits(f64::from(hi) / 100.0));
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if fits(f64::from(mid) / 100.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let longest = f64::from(lo) / 100.0;
    let dir = scratch("longest");
    let mut args = pce_args(longest, rate, &dir.join("r.json"));
    args.extend(["--max-memory".into(), "160M".into()]);
    let (out, peak) = run_measured(&strs(&args), &dir);
    assert!(
        out.status.success(),
        "t_end {longest}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        peak <= budget,
        "t_end {longest}: peak {peak:.3e} B over the budget"
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("r.json")).expect("report")).expect("JSON");
    assert_eq!(
        report["t"].as_array().map(Vec::len),
        Some((longest * rate).round() as usize + 1)
    );

    let mut longer = pce_args(f64::from(hi) / 100.0, rate, &dir.join("s.json"));
    longer.extend(["--max-memory".into(), "160M".into()]);
    let out = Command::new(BIN)
        .arg("--quiet")
        .args(&longer)
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("the limit here is 160 MiB"));
}

/// Recording only the reported output changes no number: the report of a
/// plan keeping one output is the one keeping all of them, bit for bit.
#[test]
fn recording_one_output_gives_the_same_report_as_recording_all() {
    use wheelrail::study::{analyse, run_all};
    let c = StudyConfig::from_json(json!({"preset": "a+b", "set": {"t_end": 0.5}})).expect("config");
    let all = StudyPlan::new(c.clone()).expect("plan");
    let one = StudyPlan::new(c).expect("plan").recording(&[]);
    assert_eq!(one.recorded().len(), 1);
    let report = |plan: &StudyPlan| {
        let det = plan.run_deterministic().expect("nominal");
        let runs = run_all(plan).expect("runs");
        serde_json::to_string(&analyse(plan, &det, &runs, None).expect("report")).expect("JSON")
    };
    assert_eq!(report(&all), report(&one));
    let runs = run_all(&one).expect("runs");
    let det = one.run_deterministic().expect("nominal");
    let other = analyse(&one, &det, &runs, Some("F_n")).expect_err("F_n was not recorded");
    assert_eq!(other.field, "output");
}
