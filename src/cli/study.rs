//! `wheelrail pce`, `mc` and `fft`: flags become a StudyConfig, the
//! library does the rest.

use super::args::{FftArgs, McArgs, ModelArgs, ReportFormat, StudyArgs, UqArgs};
use super::budget::budget;
use super::output::{write_all, Body, Out};
use super::parse_assignment;
use super::progress::{check_interrupted, Ui};
use super::simulate::model_from;
use super::view::read_view_state;
use std::io::{self, Write};
use wheelrail::error::{Error, Result};
use wheelrail::model::simulate_recording;
use wheelrail::model::Output;
use wheelrail::study::{
    adaptive_estimate, adaptive_plan, adaptive_study, analyse, fft_report, mc_estimate, monte_carlo_with,
    pce_estimate, run_all_with, run_estimate, write_adaptive_stats_csv, write_fft_csv, write_heatmap_csv,
    write_mc_stats_csv, write_pce_stats_csv, FftConfig, StudyConfig, StudyPlan, UncertainSpec, LOO_WARNING,
};

/// The plan of `config`, its runs keeping the output and `also` only,
/// refused by name if its estimate exceeds the budget.
pub fn plan_within(config: StudyConfig, also: &[Output], max_memory: Option<&str>) -> Result<StudyPlan> {
    let budget = budget(max_memory)?;
    let plan = StudyPlan::new(config)?.recording(also);
    budget.check(&pce_estimate(&plan))?;
    Ok(plan)
}

/// The study config: the `--config` file's (or the defaults), then every
/// flag that was given on top of it.
pub fn config_from(uq: &UqArgs, model: &ModelArgs) -> Result<StudyConfig> {
    let base = match &uq.config {
        Some(path) => read_view_state(path)?.to_config()?,
        None => StudyConfig::default(),
    };
    with_flags(base, uq, model)
}

fn with_flags(mut c: StudyConfig, uq: &UqArgs, model: &ModelArgs) -> Result<StudyConfig> {
    if let Some(p) = &uq.preset {
        c.preset = Some(p.clone());
        c.uncertain.clear();
    }
    if !uq.uncertain.is_empty() {
        c.preset = None;
        c.uncertain = uq.uncertain.iter().map(|s| UncertainSpec::id(s.trim())).collect();
    }
    // A spread given on the command line holds for every input, over the file's own.
    if let Some(d) = uq.delta {
        c.delta = d;
        c.uncertain.iter_mut().for_each(|u| u.delta = None);
    }
    if let Some(a) = uq.alpha {
        c.alpha = a;
        c.uncertain.iter_mut().for_each(|u| u.alpha = None);
    }
    if let Some(b) = uq.beta {
        c.beta = b;
        c.uncertain.iter_mut().for_each(|u| u.beta = None);
    }
    c.order = uq.order.unwrap_or(c.order);
    c.points = uq.points.or(c.points);
    c.scheme = uq.scheme.clone().unwrap_or(c.scheme);
    c.seed = uq.seed.unwrap_or(c.seed);
    c.output = uq.output.clone().unwrap_or(c.output);
    c.bins = uq.bins.unwrap_or(c.bins);
    c.samples = uq.samples.unwrap_or(c.samples);
    match uq.range.as_slice() {
        [] => {}
        [lo, hi] => c.range = Some([*lo, *hi]),
        other => {
            return Err(Error::new(
                "range",
                format!("expected LO,HI, got {} values", other.len()),
            ))
        }
    }
    for a in &model.set {
        let (id, v) = parse_assignment(a)?;
        c.set.insert(id, v);
    }
    c.rtol = model.rtol.or(c.rtol);
    c.atol = model.atol.or(c.atol);
    c.adaptive |= uq.adaptive;
    c.target_error = uq.target_error.unwrap_or(c.target_error);
    c.max_runs = uq.max_runs.unwrap_or(c.max_runs);
    c.sobol_total |= uq.sobol_total;
    Ok(c)
}

/// `--sobol-total` where it would do nothing (`mc`, `fft`): refused by name
/// rather than ignored.
fn refuse_sobol_total(uq: &UqArgs, command: &str) -> Result<()> {
    if uq.sobol_total {
        return Err(Error::new(
            "sobol_total",
            format!("--sobol-total does nothing in `{command}`: it is for `pce --adaptive` (and `plot --adaptive`)"),
        ));
    }
    Ok(())
}

/// `--sobol-total` without `--adaptive`: the paper's method gives the total
/// indices from its surrogate, and runs no design for them.
pub fn refuse_paper_sobol_total(config: &StudyConfig) -> Result<()> {
    if config.sobol_total && !config.adaptive {
        return Err(Error::new(
            "sobol_total",
            "--sobol-total needs --adaptive (the paper's method gives total indices from its surrogate)",
        ));
    }
    Ok(())
}

/// Streams a report as JSON into `w`.
fn write_json<T: serde::Serialize>(value: &T, w: &mut dyn Write) -> io::Result<()> {
    serde_json::to_writer(w, value).map_err(io::Error::from)
}

/// A study's output paths (`--out`, `--pdf-csv`), checked before any run.
struct StudyOuts {
    report: Out,
    pdf_csv: Option<Out>,
}

impl StudyOuts {
    fn check(args: &StudyArgs) -> Result<StudyOuts> {
        let report = Out::check("out", args.out.as_deref())?;
        let pdf_csv = match args.pdf_csv.as_deref() {
            None => None,
            Some(p) => Some(Out::check("pdf-csv", Some(p))?),
        };
        if let Some(pdf) = pdf_csv.as_ref().filter(|pdf| pdf.same_file(&report)) {
            return Err(Error::new(
                "pdf-csv",
                format!("'{}' is the file of --out too: give each its own", pdf.shown()),
            ));
        }
        Ok(StudyOuts { report, pdf_csv })
    }
}

/// Warns on stderr where the surrogate is poor (stdout stays pure JSON).
fn warn_loo(loo: &[f64]) {
    let worst = loo.iter().copied().fold(0.0, f64::max);
    if worst > LOO_WARNING {
        eprintln!("warning: the leave-one-out error reaches {worst:.3} (> {LOO_WARNING}); the surrogate is poor late in the run: raise --order/--points or check with `wheelrail mc`");
    }
}

/// Writes the report (and the PDF table: `pce`, `mc`) once the study is
/// complete, and nothing if it was interrupted.
fn write_report(outs: &StudyOuts, report: Body<'_>, pdf: Option<Body<'_>>) -> Result<()> {
    check_interrupted()?;
    match (&outs.pdf_csv, pdf) {
        (Some(out), Some(table)) => write_all(&[(&outs.report, report), (out, table)]),
        _ => outs.report.write(report),
    }
}

pub fn pce(args: &StudyArgs, ui: Ui) -> Result<()> {
    let config = config_from(&args.uq, &args.model)?;
    let outs = StudyOuts::check(args)?;
    if config.adaptive {
        return pce_adaptive(&config, args, &outs, ui);
    }
    refuse_paper_sobol_total(&config)?;
    let plan = plan_within(config, &[], args.max_memory.as_deref())?;
    let bar = ui.bar("pce", plan.n_points());
    let det = plan.run_deterministic()?;
    let runs = run_all_with(&plan, &bar.stage(0, 0))?;
    drop(bar);
    let report = analyse(&plan, &det, &runs, None)?;
    warn_loo(&report.loo_error);
    let body = |w: &mut dyn Write| match args.format {
        ReportFormat::Json => write_json(&report, w),
        ReportFormat::Csv => write_pce_stats_csv(&report, w),
    };
    write_report(
        &outs,
        &body,
        Some(&|w| write_heatmap_csv(&report.t, &report.pdf, w)),
    )
}

/// `pce --adaptive`: warnings say what the picture is made of; the LOO
/// stays in the report (its chart), not in the warnings. The bar's total
/// grows as the study adds runs.
fn pce_adaptive(config: &StudyConfig, args: &StudyArgs, outs: &StudyOuts, ui: Ui) -> Result<()> {
    let plan = adaptive_plan(config)?.recording(&[]);
    budget(args.max_memory.as_deref())?.check(&adaptive_estimate(&plan))?;
    let bar = ui.bar("pce --adaptive", config.max_runs);
    let report = adaptive_study(config, &bar.stage(0, 0))?;
    drop(bar);
    for note in &report.notes {
        eprintln!("warning: {note}");
    }
    let body = |w: &mut dyn Write| match args.format {
        ReportFormat::Json => write_json(&report, w),
        ReportFormat::Csv => write_adaptive_stats_csv(&report, w),
    };
    write_report(
        outs,
        &body,
        Some(&|w| write_heatmap_csv(&report.t, &report.pdf, w)),
    )
}

pub fn mc(args: &McArgs, ui: Ui) -> Result<()> {
    refuse_sobol_total(&args.study.uq, "mc")?;
    let mut config = config_from(&args.study.uq, &args.study.model)?;
    config.runs = args.runs.unwrap_or(config.runs);
    let outs = StudyOuts::check(&args.study)?;
    let budget = budget(args.study.max_memory.as_deref())?;
    let plan = StudyPlan::new(config)?.recording(&[]);
    let n = plan.config().runs;
    budget.check(&mc_estimate(&plan, n))?;
    let bar = ui.bar("mc", plan.n_points() + n);
    let det = plan.run_deterministic()?;
    let runs = run_all_with(&plan, &bar.stage(0, n))?;
    // The MC histogram uses the PCE's range, so the two heatmaps compare bin by bin.
    let pce = analyse(&plan, &det, &runs, None)?;
    let edges = (pce.pdf.edges[0], *pce.pdf.edges.last().expect("bins ≥ 1"));
    let report = monte_carlo_with(&plan, &runs, n, Some(edges), &bar.stage(plan.n_points(), 0))?;
    drop(bar);
    let body = |w: &mut dyn Write| match args.study.format {
        ReportFormat::Json => write_json(&report, w),
        ReportFormat::Csv => write_mc_stats_csv(&report, w),
    };
    write_report(
        &outs,
        &body,
        Some(&|w| write_heatmap_csv(&report.t, &report.pdf, w)),
    )
}

pub fn fft(args: &FftArgs, ui: Ui) -> Result<()> {
    refuse_sobol_total(&args.study.uq, "fft")?;
    if args.study.pdf_csv.is_some() {
        return Err(Error::new(
            "pdf-csv",
            "a spectrum has no PDF: give it to pce or mc",
        ));
    }
    let outs = StudyOuts::check(&args.study)?;
    let uq = &args.study.uq;
    let stochastic = uq.config.is_some() || uq.preset.is_some() || !uq.uncertain.is_empty();
    let mut config = config_from(uq, &args.study.model)?;
    let f = &mut config.fft;
    f.series = args.series.clone().unwrap_or(f.series.clone());
    f.t0 = args.t0.or(f.t0);
    f.t1 = args.t1.or(f.t1);
    f.window = args.window.clone().unwrap_or(f.window.clone());
    f.peaks = args.peaks.unwrap_or(f.peaks);
    let fft: FftConfig = config.fft.clone();
    let max_memory = args.study.max_memory.as_deref();
    let series = Output::from_id(&fft.series).into_iter().collect::<Vec<_>>();
    let report = if !stochastic {
        let (model, options) = model_from(&args.study.model)?;
        budget(max_memory)?.check(&run_estimate(&model.params, series.len()))?;
        fft_report(&fft, &simulate_recording(&model, &options, &series)?, None)?
    } else {
        let plan = plan_within(config, &series, max_memory)?;
        let bar = ui.bar("fft", plan.n_points());
        let det = plan.run_deterministic()?;
        let runs = run_all_with(&plan, &bar.stage(0, 0))?;
        fft_report(&fft, &det, Some(&runs))?
    };
    let body = |w: &mut dyn Write| match args.study.format {
        ReportFormat::Json => write_json(&report, w),
        ReportFormat::Csv => write_fft_csv(&report, w),
    };
    write_report(&outs, &body, None)
}
