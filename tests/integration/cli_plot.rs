//! `wheelrail plot`: each of the page's charts as SVG, a well-formed XML
//! document whose axis titles are text, and bad options refused by name.

use std::path::PathBuf;
use std::process::{Command, Output};

fn wheelrail(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wheelrail"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn out_path(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli_plot");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// Draws `chart` with `extra` options and returns the SVG's size and every
/// `<text>` element's content, parsed as XML.
fn plot(chart: &str, extra: &[&str]) -> ((f64, f64), Vec<String>) {
    let path = out_path(&format!("{chart}.svg"));
    let p = path.to_str().unwrap();
    let mut args = vec!["plot", "--chart", chart, "--out", p];
    args.extend_from_slice(extra);
    let out = wheelrail(&args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&path).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{chart}: not XML: {e}"));
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    let dim = |a: &str| root.attribute(a).and_then(|v| v.parse::<f64>().ok()).unwrap();
    let texts = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "text")
        .map(|n| {
            n.descendants()
                .filter(|d| d.is_text())
                .map(|d| d.text().unwrap_or(""))
                .collect::<String>()
                .trim()
                .to_string()
        })
        .collect();
    ((dim("width"), dim("height")), texts)
}

fn has(texts: &[String], start: &str) -> bool {
    texts.iter().any(|t| t.starts_with(start))
}

#[test]
fn pdf_heatmap_holds_its_axis_titles_as_text() {
    let (size, texts) = plot("pdf", &["--preset", "marr", "--samples", "1000"]);
    assert_eq!(size, (960.0, (960.0f64 * 9.0 / 21.0).round()));
    assert!(has(&texts, "time"), "{texts:?}");
    assert!(has(&texts, "μ_total"), "{texts:?}");
    assert!(has(&texts, "probability per bin"), "{texts:?}");
}

#[test]
fn series_fft_sobol_and_loo_hold_their_axis_titles_as_text() {
    let common = [
        "--preset",
        "marr+lateral",
        "--samples",
        "500",
        "--width",
        "800",
        "--height",
        "450",
    ];
    let (size, texts) = plot("series", &[&common[..], &["--output", "F_n"]].concat());
    assert_eq!(size, (800.0, 450.0));
    assert!(has(&texts, "time") && has(&texts, "F_n"), "{texts:?}");
    let (_, texts) = plot("fft", &common);
    assert!(has(&texts, "frequency") && has(&texts, "z_r"), "{texts:?}");
    let (_, texts) = plot("sobol", &common);
    assert!(has(&texts, "time") && has(&texts, "Sobol index"), "{texts:?}");
    // the legend names both uncertain parameters
    assert!(texts.iter().any(|t| t.contains("marr")), "{texts:?}");
    assert!(texts.iter().any(|t| t.contains("lateral")), "{texts:?}");
    let (_, texts) = plot("loo", &common);
    assert!(
        has(&texts, "time") && has(&texts, "relative LOO error"),
        "{texts:?}"
    );
}

/// A refusal: non-zero exit, one line on stderr naming `field`, no file.
fn refused(args: &[&str], field: &str) {
    let out = wheelrail(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} should fail");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err:?}");
    assert!(err.contains(field), "{args:?}: {err:?} does not name {field}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
}

#[test]
fn bad_plot_options_are_refused_by_name() {
    let p = out_path("refused.svg");
    let p = p.to_str().unwrap();
    let _ = std::fs::remove_file(p);
    refused(&["plot", "--chart", "pie", "--out", p], "chart");
    refused(&["plot", "--chart", "pdf", "--width", "50", "--out", p], "width");
    refused(
        &["plot", "--chart", "pdf", "--height", "9000", "--out", p],
        "height",
    );
    refused(
        &["plot", "--chart", "pdf", "--width", "wide", "--out", p],
        "--width",
    );
    refused(&["plot", "--chart", "pdf", "--out", "chart.png"], "out");
    refused(
        &["plot", "--chart", "pdf", "--out", p, "--preset", "nope"],
        "preset",
    );
    refused(
        &["plot", "--chart", "pdf", "--out", p, "--output", "nope"],
        "output",
    );
    refused(&["plot", "--chart", "pdf"], "--out");
    assert!(!std::path::Path::new(p).exists(), "a refused plot writes no file");
}

#[test]
fn each_svg_carries_its_text_alternative() {
    let path = out_path("desc.svg");
    let p = path.to_str().unwrap();
    let out = wheelrail(&[
        "plot",
        "--chart",
        "fft",
        "--preset",
        "marr",
        "--samples",
        "500",
        "--out",
        p,
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&path).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let child = |name: &str| {
        doc.root_element()
            .children()
            .find(|n| n.tag_name().name() == name)
            .and_then(|n| n.text())
            .unwrap_or_default()
            .to_string()
    };
    assert_eq!(child("title"), "Spectrum");
    let desc = child("desc");
    // the spectrum of z_r over 1.7–4 s: the roughness line at V/γ = 40 Hz is among its peaks
    assert!(desc.starts_with("Amplitude spectrum of z_r"), "{desc}");
    assert!(desc.contains(" 40 Hz") || desc.contains(" 39."), "{desc}");
}

#[test]
fn an_adaptive_study_file_is_drawn_as_the_adaptive_study_as_in_the_page() {
    let dir = out_path("adaptive");
    std::fs::create_dir_all(&dir).unwrap();
    let run = |name: &str, state: &str, flags: &[&str]| {
        let config = dir.join(format!("{name}.json"));
        let svg = dir.join(format!("{name}.svg"));
        std::fs::write(&config, state).unwrap();
        let mut args = vec![
            "plot",
            "--chart",
            "pdf",
            "--config",
            config.to_str().unwrap(),
            "--out",
            svg.to_str().unwrap(),
        ];
        args.extend_from_slice(flags);
        let out = wheelrail(&args);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        std::fs::read_to_string(&svg).unwrap()
    };
    let base = r#""preset": "marr", "samples": 500, "set": {"t_end": 1}, "fft": {"t0": 0.2, "t1": 1}"#;
    // the page's view state without "adaptive": false is the adaptive study
    let page = run("page", &format!("{{{base}}}"), &[]);
    let paper = run("paper", &format!(r#"{{{base}, "adaptive": false}}"#), &[]);
    let flagged = run(
        "flagged",
        &format!(r#"{{{base}, "adaptive": false}}"#),
        &["--adaptive"],
    );
    assert_ne!(page, paper, "the adaptive study's picture is not the paper's");
    assert_eq!(page, flagged, "a study file's adaptive study is --adaptive's");
}
