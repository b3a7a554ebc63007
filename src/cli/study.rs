//! `wheelrail pce`, `mc`, `fft` and `bench`: flags become a StudyConfig, the
//! library does the rest.

use super::args::{BenchArgs, FftArgs, McArgs, ModelArgs, StudyArgs, UqArgs};
use super::output::{say, write_out};
use super::parse_assignment;
use super::simulate::model_from;
use std::time::Instant;
use wheelrail::error::{Error, Result};
use wheelrail::model::simulate;
use wheelrail::study::{
    adaptive_study, analyse, fft_report, monte_carlo, run_all, FftConfig, Silent, StudyConfig, StudyPlan,
    UncertainSpec, LOO_WARNING,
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
        adaptive: uq.adaptive,
        target_error: uq.target_error.unwrap_or(d.target_error),
        max_runs: uq.max_runs.unwrap_or(d.max_runs),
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
    let config = config_from(&args.uq, &args.model)?;
    if config.adaptive {
        return pce_adaptive(&config, args);
    }
    let plan = StudyPlan::new(config)?;
    let det = plan.run_deterministic()?;
    let runs = run_all(&plan)?;
    let report = analyse(&plan, &det, &runs, None)?;
    warn_loo(&report.loo_error);
    write_out(args.out.as_deref(), &json(&report))
}

/// `pce --adaptive`: warnings say what the picture is made of; the LOO
/// stays in the report (its chart), not in the warnings.
fn pce_adaptive(config: &StudyConfig, args: &StudyArgs) -> Result<()> {
    let report = adaptive_study(config, &Silent)?;
    for note in &report.notes {
        eprintln!("warning: {note}");
    }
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

fn median_ms(mut times: Vec<f64>) -> f64 {
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

fn time_ms<T>(f: impl FnOnce() -> Result<T>) -> Result<(f64, T)> {
    let start = Instant::now();
    let v = f()?;
    Ok((start.elapsed().as_secs_f64() * 1e3, v))
}

/// Median wall times of the default run and of a PCE study, with the
/// integrator's counts: the figures the README and closing notes quote.
pub fn bench(args: &BenchArgs) -> Result<()> {
    let repeat = args.repeat.max(1);
    let (model, options) = model_from(&args.model)?;
    let mut times = Vec::new();
    let mut stats = None;
    for _ in 0..repeat {
        let (ms, traj) = time_ms(|| simulate(&model, &options))?;
        times.push(ms);
        stats = Some(traj.stats);
    }
    let stats = stats.expect("repeat ≥ 1");
    say(&format!("default run ({} samples): median {:.2} ms over {repeat} runs; {} steps, {} rejected, {} rhs evals ({:.0} ns per rhs)",
        model.params.t_end * model.params.sample_rate + 1.0, median_ms(times.clone()), stats.steps, stats.rejected, stats.rhs_evals,
        median_ms(times) * 1e6 / stats.rhs_evals as f64))?;
    let config = StudyConfig {
        preset: Some(args.preset.clone()),
        rtol: args.model.rtol,
        atol: args.model.atol,
        ..StudyConfig::default()
    };
    let (mut total, mut runs_t, mut fit_t) = (Vec::new(), Vec::new(), Vec::new());
    let mut shape = (0, 0);
    let mut fit_only = Vec::new();
    for _ in 0..repeat.min(5) {
        let (ms_total, (ms_runs, ms_fit)) = time_ms(|| {
            let plan = StudyPlan::new(config.clone())?;
            shape = (plan.basis_size(), plan.n_points());
            let (ms_runs, (det, runs)) = time_ms(|| Ok((plan.run_deterministic()?, run_all(&plan)?)))?;
            let (ms_fit, _) = time_ms(|| analyse(&plan, &det, &runs, None))?;
            let (ms_coef, _) = time_ms(|| fit_and_moments(&plan, &runs))?;
            fit_only.push(ms_coef);
            Ok((ms_runs, ms_fit))
        })?;
        total.push(ms_total);
        runs_t.push(ms_runs);
        fit_t.push(ms_fit);
    }
    say(&format!("pce --preset {} (S = {}, Q = {}, {} threads): median {:.1} ms end to end; runs {:.1} ms, fit + statistics + PDF {:.1} ms (of which fit + moments + Sobol + LOO {:.1} ms)",
        args.preset, shape.0, shape.1, threads(), median_ms(total), median_ms(runs_t), median_ms(fit_t), median_ms(fit_only)))
}

/// The coefficients and what follows from them alone, without the PDF sampling.
fn fit_and_moments(plan: &StudyPlan, runs: &[wheelrail::model::Trajectory]) -> Result<()> {
    use wheelrail::uq::statistics::{loo_error, mean, sobol_first, sobol_total, std};
    let y = wheelrail::study::response_matrix(runs, plan.output())?;
    let coef = plan.collocation().fit(&y)?;
    std::hint::black_box((
        mean(&coef),
        std(&coef),
        sobol_first(plan.basis(), &coef),
        sobol_total(plan.basis(), &coef),
        loo_error(plan.collocation(), &y, &coef)?,
    ));
    Ok(())
}

fn threads() -> usize {
    #[cfg(feature = "parallel")]
    {
        rayon::current_num_threads()
    }
    #[cfg(not(feature = "parallel"))]
    {
        1
    }
}
