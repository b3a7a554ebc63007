//! A claim's study: the paper's (`study::analyse`) or the adaptive one
//! (`study::adaptive_study`), as the CLI's `pce` runs them, and the series
//! a claim reads from either.

use super::claim::Stat;
use crate::error::{Error, Result};
use crate::study::{
    adaptive_estimate, adaptive_plan, adaptive_study, analyse, pce_estimate, run_all, AdaptiveReport,
    MemoryBudget, PceReport, Silent, StudyConfig, StudyPlan,
};

/// The report of a finished study.
pub enum StudyReport {
    Pce(Box<PceReport>),
    Adaptive(Box<AdaptiveReport>),
}

impl StudyReport {
    /// Runs the study of `config`, refused by name before any run if it
    /// would not fit the memory budget (the worker's in wasm).
    pub fn run(config: &StudyConfig) -> Result<StudyReport> {
        let budget = budget();
        if config.adaptive {
            budget.check(&adaptive_estimate(&adaptive_plan(config)?.recording(&[])))?;
            return Ok(StudyReport::Adaptive(Box::new(adaptive_study(config, &Silent)?)));
        }
        let plan = StudyPlan::new(config.clone())?.recording(&[]);
        budget.check(&pce_estimate(&plan))?;
        let deterministic = plan.run_deterministic()?;
        let runs = run_all(&plan)?;
        Ok(StudyReport::Pce(Box::new(analyse(
            &plan,
            &deterministic,
            &runs,
            None,
        )?)))
    }

    pub fn t(&self) -> &[f64] {
        match self {
            StudyReport::Pce(r) => &r.t,
            StudyReport::Adaptive(r) => &r.t,
        }
    }

    /// A statistic of the studied output over time (`Stat::Nominal`: its deterministic run).
    pub fn statistic(&self, stat: Stat) -> &[f64] {
        let (det, mean, std, q) = match self {
            StudyReport::Pce(r) => (&r.deterministic, &r.mean, &r.std, &r.quantiles),
            StudyReport::Adaptive(r) => (&r.deterministic, &r.mean, &r.std, &r.quantiles),
        };
        match stat {
            Stat::Nominal => det,
            Stat::Mean => mean,
            Stat::Std => std,
            Stat::Q05 => &q.p05,
            Stat::Q50 => &q.p50,
            Stat::Q95 => &q.p95,
        }
    }

    /// The first-order Sobol index of `input` over time.
    pub fn sobol_first(&self, input: &str) -> Result<Vec<f64>> {
        let missing = || Error::new("input", format!("the study has no Sobol index of '{input}'"));
        match self {
            StudyReport::Pce(r) => r.sobol_first.get(input).cloned().ok_or_else(missing),
            StudyReport::Adaptive(r) => {
                let s = r.sobol_first.get(input).ok_or_else(missing)?;
                s.iter()
                    .zip(&r.t)
                    .map(|(v, t)| {
                        v.ok_or_else(|| {
                            Error::new(
                                "input",
                                format!("the adaptive study states no Sobol index of '{input}' at t = {t} s"),
                            )
                        })
                    })
                    .collect()
            }
        }
    }

    /// The adaptive study's report (an `error` claim's).
    pub fn adaptive(&self) -> Result<&AdaptiveReport> {
        match self {
            StudyReport::Adaptive(r) => Ok(r),
            StudyReport::Pce(_) => Err(Error::new("kind", "this measure needs the adaptive study")),
        }
    }
}

#[cfg(not(target_arch = "wasm32"))]
fn budget() -> MemoryBudget {
    MemoryBudget::native_default()
}

#[cfg(target_arch = "wasm32")]
fn budget() -> MemoryBudget {
    MemoryBudget::wasm_worker()
}
