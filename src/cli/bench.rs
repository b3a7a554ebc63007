//! `wheelrail bench`: median wall times of the default run with each
//! integrator (alternating, so both see the same machine) and of a PCE
//! study end to end, with the integrators' counts: the figures the README
//! and closing notes quote.

use super::args::BenchArgs;
use super::output::say;
use super::progress::{check_interrupted, Ui};
use super::simulate::model_for;
use std::time::Instant;
use wheelrail::error::Result;
use wheelrail::model::{simulate, Method, SolverOptions, SolverStats};
use wheelrail::study::{analyse, run_all_with, StudyConfig, StudyPlan};

pub fn bench(args: &BenchArgs, ui: Ui) -> Result<()> {
    if args.adaptive {
        return super::bench_adaptive::bench_adaptive(args, ui);
    }
    let repeat = args.repeat.max(1);
    let mut runs = Vec::new();
    for &method in Method::ALL {
        runs.push((
            method,
            model_for(method, &args.model)?,
            Vec::new(),
            SolverStats::default(),
        ));
    }
    let studies = repeat.min(5);
    let q = StudyPlan::new(study_config(args))?.n_points();
    let bar = ui.bar("bench", repeat * runs.len() + studies * q);
    for _ in 0..repeat {
        for (_, (model, options), times, stats) in &mut runs {
            let (ms, traj) = time_ms(|| simulate(model, options))?;
            times.push(ms);
            *stats = traj.stats;
            bar.inc();
            check_interrupted()?;
        }
    }
    let singles = repeat * runs.len();
    for (method, (model, options), times, s) in runs {
        let ms = median_ms(times);
        let default = if method == SolverOptions::DEFAULT.method {
            ", the default"
        } else {
            ""
        };
        bar.suspend(|| say(&format!(
            "default run, {} ({} samples, rtol {:e}, atol {:e}{default}): median {ms:.2} ms over {repeat} runs; \
             {} steps, {} rejected, {} rhs evals, {} Jacobians, {} LUs ({:.0} ns per step, {:.0} ns per rhs)",
            method.id(),
            model.params.t_end * model.params.sample_rate + 1.0,
            options.rtol,
            options.atol,
            s.steps,
            s.rejected,
            s.rhs_evals,
            s.jacobians,
            s.lu,
            ms * 1e6 / (s.steps + s.rejected) as f64,
            ms * 1e6 / s.rhs_evals as f64,
        )))?;
    }
    let config = study_config(args);
    let (mut total, mut runs_t, mut fit_t) = (Vec::new(), Vec::new(), Vec::new());
    let mut shape = (0, 0);
    let mut fit_only = Vec::new();
    for k in 0..studies {
        let stage = bar.stage(singles + k * q, (studies - k - 1) * q);
        let (ms_total, (ms_runs, ms_fit)) = time_ms(|| {
            let plan = StudyPlan::new(config.clone())?;
            shape = (plan.basis_size(), plan.n_points());
            let (ms_runs, (det, runs)) =
                time_ms(|| Ok((plan.run_deterministic()?, run_all_with(&plan, &stage)?)))?;
            let (ms_fit, _) = time_ms(|| analyse(&plan, &det, &runs, None))?;
            let (ms_coef, _) = time_ms(|| fit_and_moments(&plan, &runs))?;
            fit_only.push(ms_coef);
            Ok((ms_runs, ms_fit))
        })?;
        total.push(ms_total);
        runs_t.push(ms_runs);
        fit_t.push(ms_fit);
    }
    drop(bar);
    say(&format!("pce --preset {} (S = {}, Q = {}, {} threads, {}): median {:.1} ms end to end; runs {:.1} ms, fit + statistics + PDF {:.1} ms (of which fit + moments + Sobol + LOO {:.1} ms)",
        args.preset, shape.0, shape.1, threads(), SolverOptions::DEFAULT.method.id(), median_ms(total), median_ms(runs_t), median_ms(fit_t), median_ms(fit_only)))
}

/// The PCE study the benchmark times end to end.
fn study_config(args: &BenchArgs) -> StudyConfig {
    StudyConfig {
        preset: Some(args.preset.clone()),
        rtol: args.model.rtol,
        atol: args.model.atol,
        ..StudyConfig::default()
    }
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
