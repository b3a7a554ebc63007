//! The pick-freeze design an adaptive study runs on request for its total
//! Sobol indices (`sobol_total`, `--sobol-total`, the page's box;
//! docs/adaptive.md "Total Sobol indices"): where no surrogate gives the
//! indices, N rows within the runs the budget has left. A is the loop's
//! first N direct runs (fresh points 0..N, already made); the design runs
//! B (N seeded points) and the AB_k (A with input k from B), point `j` in
//! that order, so that the CLI's threads and the page's workers run the
//! same points by index and the fit worker joins them in order.

use super::config::StudyConfig;
use super::plan::StudyPlan;
use super::sobol_report::SobolParts;
use crate::error::{Error, Result};
use crate::model::Trajectory;
use crate::uq::fresh_points::FreshPoints;
use crate::uq::pick_freeze::{b_point, pick_freeze_indices, rows_for_budget, MIN_ROWS};
use crate::uq::refine::Refined;
use nalgebra::DMatrix;

/// What a study does about the pick-freeze design.
#[derive(Debug, Clone, PartialEq)]
pub enum SobolDesign {
    /// Not asked for, one input, or every time has its indices already.
    Off,
    /// Asked for, but the budget leaves `left` runs: fewer than
    /// [`MIN_ROWS`] rows of `d + 1` runs.
    Short { left: usize, d: usize },
    /// `rows` rows for the `times` no surrogate covers: `rows·(d + 1)` runs.
    Run {
        rows: usize,
        times: Vec<usize>,
        d: usize,
    },
}

impl SobolDesign {
    /// The design `config` asks for after the loop's `refined` result, whose
    /// surrogates give `sobol` (`uncovered` names the times they do not);
    /// `q0` is the first design's run count.
    pub fn new(config: &StudyConfig, q0: usize, refined: &Refined, sobol: &SobolParts) -> SobolDesign {
        let d = sobol.first.len();
        let times = sobol.uncovered();
        if !config.sobol_total || d < 2 || times.is_empty() {
            return SobolDesign::Off;
        }
        let left = config.max_runs.saturating_sub(1 + q0 + refined.fresh_runs());
        let rows = rows_for_budget(left, d).min(refined.fresh_runs());
        if rows < MIN_ROWS {
            return SobolDesign::Short { left, d };
        }
        SobolDesign::Run { rows, times, d }
    }

    /// The runs the design makes (B and the AB_k).
    pub fn runs(&self) -> usize {
        match self {
            SobolDesign::Run { rows, d, .. } => rows * (d + 1),
            _ => 0,
        }
    }

    /// The rows N (0 unless run).
    pub fn rows(&self) -> usize {
        match self {
            SobolDesign::Run { rows, .. } => *rows,
            _ => 0,
        }
    }

    /// The indices from the design's runs `y` (in [`design_point`] order,
    /// `runs()` × T) and A's (the loop's first N direct runs), placed at the
    /// times they are for.
    pub fn place(
        &self,
        refined: &Refined,
        y: &DMatrix<f64>,
        seed: u64,
        sobol: &mut SobolParts,
    ) -> Result<()> {
        let SobolDesign::Run { rows, times, d } = self else {
            return Ok(());
        };
        if y.nrows() != self.runs() {
            return Err(Error::new(
                "runs",
                format!(
                    "the pick-freeze design has {} runs, {} came back",
                    self.runs(),
                    y.nrows()
                ),
            ));
        }
        let pick = |m: &DMatrix<f64>, from: usize, n: usize| m.rows(from, n).select_columns(times);
        let est = pick_freeze_indices(
            &pick(&refined.fresh, 0, *rows),
            &pick(y, 0, *rows),
            &pick(y, *rows, rows * d),
            seed,
        )?;
        sobol.place_pick_freeze(times, &est);
        Ok(())
    }

    /// The note when the budget is too short for a design.
    pub fn short_note(&self) -> Option<String> {
        let SobolDesign::Short { left, d } = self else {
            return None;
        };
        Some(format!(
            "--sobol-total: the budget leaves {left} runs, a pick-freeze design needs at least {} ({MIN_ROWS} rows of {} runs): raise --max-runs",
            MIN_ROWS * (d + 1),
            d + 1
        ))
    }
}

/// Point `j` of a design of `rows` rows for `plan`'s adaptive study: B_j for
/// j < N, else row i of block k of the AB_k (j = N + k·N + i), A_i being
/// fresh point i of the loop (`uq::fresh_points`, as `run_fresh` runs it).
pub fn design_point(plan: &StudyPlan, rows: usize, j: usize) -> Result<Vec<f64>> {
    let dims = plan.basis().dims();
    let seed = plan.config().seed;
    if rows == 0 || j >= rows * (dims.len() + 1) {
        return Err(Error::new(
            "point",
            format!(
                "{j} is not a point of a pick-freeze design of {rows} rows and {} inputs",
                dims.len()
            ),
        ));
    }
    if j < rows {
        return Ok(b_point(dims, j, seed));
    }
    let (k, i) = ((j - rows) / rows, (j - rows) % rows);
    let fresh = FreshPoints::new(dims, plan.n_points(), seed);
    let mut p = fresh.take(i, 1).pop().unwrap_or_default();
    p[k] = b_point(dims, i, seed)[k];
    Ok(p)
}

/// Runs point `j` of the design at the plan's tolerance (the first design's,
/// as the CLI has always run it).
pub fn run_design_point(plan: &StudyPlan, rows: usize, j: usize) -> Result<Trajectory> {
    let p = design_point(plan, rows, j)?;
    plan.simulate(&plan.model_at(&p)?, &plan.solver_options())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::uq::pick_freeze::{ab_points, b_points};
    use serde_json::json;

    /// Point by point, the design is B then the AB_k of the loop's first
    /// fresh points, as `pick_freeze`'s whole-design functions give them.
    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn a_point_by_index_is_the_whole_designs() {
        let config = StudyConfig::from_json(json!({"preset": "a+b+lateral", "adaptive": true})).unwrap();
        let plan = crate::study::adaptive_plan(&config).unwrap();
        let dims = plan.basis().dims();
        let rows = 7;
        let a = FreshPoints::new(dims, plan.n_points(), config.seed).take(0, rows);
        let mut want = b_points(dims, rows, config.seed);
        want.extend(ab_points(&a, &want.clone()));
        let got: Vec<Vec<f64>> = (0..rows * 4)
            .map(|j| design_point(&plan, rows, j).unwrap())
            .collect();
        assert_eq!(got, want);
        assert_eq!(design_point(&plan, rows, rows * 4).unwrap_err().field, "point");
        assert_eq!(design_point(&plan, 0, 0).unwrap_err().field, "point");
    }
}
