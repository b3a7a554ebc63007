//! `wheelrail plot`: one of the page's charts as SVG (`study::chart_svg`, the
//! same function as the page's SVG downloads), with text as `<text>`
//! elements so a document can restyle or search it.

use super::args::PlotArgs;
use super::output::Out;
use super::progress::Ui;
use super::study::{config_from, plan_within, refuse_paper_sobol_total};
use wheelrail::error::{Error, Result};
use wheelrail::model::Output;
use wheelrail::study::chart_data::ChartData;
use wheelrail::study::chart_svg::{chart_name, default_height, size, svg, DEFAULT_WIDTH};
use wheelrail::study::{adaptive_study, analyse, plan_fft, run_all_with};

pub fn run(args: &PlotArgs, ui: Ui) -> Result<()> {
    let chart = chart_name(&args.chart)?;
    let width = size("width", f64::from(args.width.unwrap_or(DEFAULT_WIDTH)))?;
    let height = size(
        "height",
        f64::from(args.height.unwrap_or_else(|| default_height(chart, width))),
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
    refuse_paper_sobol_total(&config)?;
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
    // The adaptive study (`--adaptive`, or a study file without
    // `"adaptive": false`, as the page reads it): its charts as the page draws
    // them once refined (the spectrum stays the paper's design's, as there).
    let data = if plan.config().adaptive {
        let bar = ui.bar("plot --adaptive", plan.config().max_runs);
        let adaptive = adaptive_study(plan.config(), &bar.stage(0, 0))?;
        ChartData::from_adaptive(output, &adaptive, &fft)
    } else {
        ChartData::from_reports(output, &report, &fft)
    };
    let text = svg(&data, chart, (width, height))?;
    out.write(&|w| w.write_all(text.as_bytes()))
}
