//! `wheelrail pce`, `mc` and `fft`: flags become a StudyConfig, the
//! library does the rest.

use super::args::{FftArgs, McArgs, ModelArgs, StudyArgs, UqArgs};
use super::output::write_out;
use super::parse_assignment;
use super::simulate::model_from;
use wheelrail::error::{Error, Result};
use wheelrail::model::simulate;
use wheelrail::study::{
    analyse, fft_report, monte_carlo, run_all, FftConfig, StudyConfig, StudyPlan, UncertainSpec, LOO_WARNING,
};

/// The study config the flags describe (defaults where a flag is absent).
fn config_from(uq: &UqArgs, model: &ModelArgs) -> Result<StudyConfig> {
    let d = StudyConfig::default();
    let range = match uq.range.as_slice() {
        [] => None,
        [lo, hi] => Some([*lo, *hi]),
        other => {
            return Err(Error::new(
                "range",
                format!("expected LO,HI, got {} values", other.len()),
            ))
        }
    };
    let mut set = std::collections::BTreeMap::new();
    for a in &model.set {
        let (id, v) = parse_assignment(a)?;
        set.insert(id, v);
    }
    Ok(StudyConfig {
        preset: uq.preset.clone(),
        uncertain: uq.uncertain.iter().map(|s| UncertainSpec::id(s.trim())).collect(),
        delta: uq.delta.unwrap_or(d.delta),
        alpha: uq.alpha.unwrap_or(d.alpha),
        beta: uq.beta.unwrap_or(d.beta),
        order: uq.order.unwrap_or(d.order),
        points: uq.points,
        scheme: uq.scheme.clone().unwrap_or(d.scheme),
        seed: uq.seed.unwrap_or(d.seed),
        output: uq.output.clone().unwrap_or(d.output),
        bins: uq.bins.unwrap_or(d.bins),
        samples: uq.samples.unwrap_or(d.samples),
        range,
        set,
        rtol: model.rtol,
        atol: model.atol,
        ..d
    })
}

fn json<T: serde::Serialize>(value: &T) -> String {
    serde_json::to_string(value).expect("reports are plain data")
}

/// Warns on stderr where the surrogate is poor (stdout stays pure JSON).
fn warn_loo(loo: &[f64]) {
    let worst = loo.iter().copied().fold(0.0, f64::max);
    if worst > LOO_WARNING {
        eprintln!("warning: the leave-one-out error reaches {worst:.3} (> {LOO_WARNING}); the surrogate is poor late in the run: raise --order/--points or check with `wheelrail mc`");
    }
}

pub fn pce(args: &StudyArgs) -> Result<()> {
    let plan = StudyPlan::new(config_from(&args.uq, &args.model)?)?;
    let det = plan.run_deterministic()?;
    let runs = run_all(&plan)?;
    let report = analyse(&plan, &det, &runs, None)?;
    warn_loo(&report.loo_error);
    write_out(args.out.as_deref(), &json(&report))
}

pub fn mc(args: &McArgs) -> Result<()> {
    let mut config = config_from(&args.study.uq, &args.study.model)?;
    config.runs = args.runs.unwrap_or(config.runs);
    let plan = StudyPlan::new(config)?;
    let det = plan.run_deterministic()?;
    let runs = run_all(&plan)?;
    // The MC histogram uses the PCE's range, so the two heatmaps compare bin by bin.
    let pce = analyse(&plan, &det, &runs, None)?;
    let edges = (pce.pdf.edges[0], *pce.pdf.edges.last().expect("bins ≥ 1"));
    let report = monte_carlo(&plan, &runs, plan.config().runs, Some(edges))?;
    write_out(args.study.out.as_deref(), &json(&report))
}

pub fn fft(args: &FftArgs) -> Result<()> {
    let d = FftConfig::default();
    let fft = FftConfig {
        series: args.series.clone(),
        t0: args.t0,
        t1: args.t1,
        window: args.window.clone().unwrap_or(d.window),
        peaks: args.peaks.unwrap_or(d.peaks),
    };
    let uq = &args.study.uq;
    let report = if uq.preset.is_none() && uq.uncertain.is_empty() {
        let (model, options) = model_from(&args.study.model)?;
        fft_report(&fft, &simulate(&model, &options)?, None)?
    } else {
        let mut config = config_from(uq, &args.study.model)?;
        config.fft = fft.clone();
        let plan = StudyPlan::new(config)?;
        let det = plan.run_deterministic()?;
        fft_report(&fft, &det, Some(&run_all(&plan)?))?
    };
    write_out(args.study.out.as_deref(), &json(&report))
}
