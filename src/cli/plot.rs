//! `wheelrail plot`: one of the page's charts as SVG, drawn by the same code
//! the page draws on its canvases (`study::chart_data`), with text as
//! `<text>` elements so a document can restyle or search it.

use super::args::PlotArgs;
use super::output::Out;
use super::progress::Ui;
use super::study::{config_from, plan_within};
use plotters::prelude::*;
use wheelrail::error::{Error, Result};
use wheelrail::model::Output;
use wheelrail::study::chart_data::ChartData;
use wheelrail::study::{adaptive_study_with, analyse, plan_fft, run_all_with, LOO_WARNING};

/// The chart names of `--chart`, each with the title of the page's card.
const CHARTS: [(&str, &str); 5] = [
    ("pdf", "PDF over time"),
    ("series", "Time series"),
    ("fft", "Spectrum"),
    ("sobol", "Sobol indices"),
    ("loo", "Surrogate quality"),
];

/// Allowed SVG sizes in pixels: below 200 the axis labels overlap, above
/// 8000 the file is large for no visible gain.
const SIZE: (u32, u32) = (200, 8000);
/// The page's desktop proportions: the heatmap card is 21:9, the others 16:9.
const DEFAULT_WIDTH: u32 = 960;

pub fn run(args: &PlotArgs, ui: Ui) -> Result<()> {
    let chart = chart_name(&args.chart)?;
    let width = size("width", args.width.unwrap_or(DEFAULT_WIDTH))?;
    let ratio = if chart == "pdf" { 21.0 / 9.0 } else { 16.0 / 9.0 };
    let height = size(
        "height",
        args.height.unwrap_or((f64::from(width) / ratio).round() as u32),
    )?;
    // checked here rather than by clap, whose message would not name the option
    let out = args
        .out
        .as_deref()
        .ok_or_else(|| Error::new("out", "missing: give the SVG file to write, --out FILE.svg"))?;
    // A stream or a device has no name to check; a file's name says what it holds.
    let out = Out::check("out", Some(out))?;
    if out.is_file() && !out.shown().ends_with(".svg") {
        return Err(Error::new(
            "out",
            format!("'{}' must be a file name ending in .svg", out.shown()),
        ));
    }
    let mut config = config_from(&args.uq, &args.model)?;
    if config.preset.is_none() && config.uncertain.is_empty() {
        // The page's first picture: the paper's one-parameter case.
        config.preset = Some("marr".into());
    }
    let series = Output::from_id(&config.fft.series)
        .into_iter()
        .collect::<Vec<_>>();
    let plan = plan_within(config, &series, args.max_memory.as_deref())?;
    let id = &plan.config().output;
    let output =
        Output::from_id(id).ok_or_else(|| Error::new("output", format!("'{id}' is not an output id")))?;
    let bar = ui.bar("plot", plan.n_points());
    let det = plan.run_deterministic()?;
    let runs = run_all_with(&plan, &bar.stage(0, 0))?;
    drop(bar);
    let report = analyse(&plan, &det, &runs, None)?;
    let fft = plan_fft(&plan, &det, &runs)?;
    // `--adaptive` given: the adaptive study's charts as the page draws
    // them once refined (the spectrum stays the paper's design's, as there).
    let data = if args.uq.adaptive {
        let bar = ui.bar("plot --adaptive", plan.config().max_runs);
        let adaptive = adaptive_study_with(plan.config(), &bar.stage(0, 0), args.uq.sobol_total)?;
        ChartData::from_adaptive(output, &adaptive, &fft)
    } else {
        ChartData::from_reports(output, &report, &fft)
    };
    let text = svg(&data, chart, (width, height))?;
    out.write(&|w| w.write_all(text.as_bytes()))
}

fn chart_name(name: &str) -> Result<&'static str> {
    CHARTS
        .iter()
        .map(|(n, _)| *n)
        .find(|n| *n == name)
        .ok_or_else(|| {
            let names: Vec<&str> = CHARTS.iter().map(|(n, _)| *n).collect();
            Error::new(
                "chart",
                format!("'{name}' is not a chart; expected one of {}", names.join(", ")),
            )
        })
}

fn size(field: &str, v: u32) -> Result<u32> {
    if (SIZE.0..=SIZE.1).contains(&v) {
        Ok(v)
    } else {
        Err(Error::new(
            field,
            format!("{v} is outside the allowed range [{}, {}] pixels", SIZE.0, SIZE.1),
        ))
    }
}

/// The chart drawn into an SVG string.
pub fn svg(data: &ChartData, chart: &str, (w, h): (u32, u32)) -> Result<String> {
    let mut text = String::new();
    {
        let area = SVGBackend::with_string(&mut text, (w, h)).into_drawing_area();
        // dpr 1: one SVG unit per CSS pixel, as on a standard screen.
        match chart {
            "pdf" => data.draw_heatmap_cells(&area, 1.0, false)?,
            "series" => data.draw_series(&area, 1.0)?,
            "fft" => data.draw_fft(&area, 1.0)?,
            "sobol" => data.draw_sobol(&area, 1.0)?,
            _ => data.draw_loo(&area, 1.0, LOO_WARNING)?,
        }
        area.present()
            .map_err(|e| Error::new("out", format!("cannot draw the SVG: {e}")))?;
    }
    let texts = data.describe(LOO_WARNING);
    let desc = match chart {
        "pdf" => texts.heatmap,
        "series" => texts.series,
        "fft" => texts.fft,
        "sobol" => texts.sobol,
        _ => texts.loo,
    };
    let title = CHARTS.iter().find(|(n, _)| *n == chart).map_or("", |(_, t)| *t);
    Ok(with_text_alternative(&canvas_font_sizes(&text), title, &desc))
}

/// The chart's title and text alternative (the page's, `ChartData::describe`)
/// as the SVG's first children, `<title>` and `<desc>`, which screen readers
/// and search read.
fn with_text_alternative(svg: &str, title: &str, desc: &str) -> String {
    let esc = |s: &str| s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;");
    match svg
        .find("<svg")
        .and_then(|i| svg[i..].find('>').map(|j| i + j + 1))
    {
        Some(at) => format!(
            "{}\n<title>{}</title>\n<desc>{}</desc>{}",
            &svg[..at],
            esc(title),
            esc(desc),
            &svg[at..]
        ),
        None => svg.to_string(),
    }
}

/// plotters' SVG backend writes `font-size` as the size / 1.24 while its
/// canvas backend uses the size itself; the SVG gets the canvas' size, so
/// it shows the text as the page does.
fn canvas_font_sizes(svg: &str) -> String {
    let mut out = String::with_capacity(svg.len());
    let mut rest = svg;
    while let Some(i) = rest.find("font-size=\"") {
        let (head, tail) = rest.split_at(i + 11);
        out.push_str(head);
        let end = tail.find('"').unwrap_or(0);
        match tail[..end].parse::<f64>() {
            Ok(size) => out.push_str(&format!("{:.2}", size * 1.24)),
            Err(_) => out.push_str(&tail[..end]),
        }
        rest = &tail[end..];
    }
    out.push_str(rest);
    out
}
