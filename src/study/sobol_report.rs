//! The adaptive report's Sobol indices per time, each from the first
//! estimator that is valid there (docs/adaptive.md, "Total Sobol indices"):
//!
//! 1. `surrogate`: the surrogate the time's PDF comes from;
//! 2. `surrogate_q2`: else the latest surrogate fitted for that time whose
//!    validation runs (fresh runs it was not fitted on) give Q² ≥
//!    [`Q2_MIN`], even where its PDF failed the KS target;
//! 3. `pick_freeze`: else a pick-freeze design, if one was run (`--sobol-total`);
//! 4. `given_data`: else first-order indices from the direct runs, no total.
//!
//! With one input S1 = ST = 1 exactly (0 where the output is constant):
//! `one_input`. The intervals of 1–2 carry the residual (`uq::sobol_total`),
//! of 3–4 are bootstraps.

use crate::uq::pick_freeze::PickFreezeSobol;
use crate::uq::refine::{Refined, Source};
use crate::uq::sobol_sampling::GivenDataSobol;
use crate::uq::sobol_total::{surrogate_sobol, validate, MIN_VALIDATION, Q2_MIN};

/// Per input `[dim][t]`, and per time the estimator's name.
#[derive(Debug, Clone)]
pub struct SobolParts {
    pub first: Vec<Vec<Option<f64>>>,
    pub total: Vec<Vec<Option<f64>>>,
    pub first_ci: Vec<Vec<Option<[f64; 2]>>>,
    pub total_ci: Vec<Vec<Option<[f64; 2]>>>,
    pub source: Vec<&'static str>,
    /// The validation Q² of the surrogate the indices come from (1–2).
    pub q2: Vec<Option<f64>>,
    /// Pick-freeze estimates moved by the clipping.
    pub clipped: usize,
}

impl SobolParts {
    /// Nothing known yet at `t_len` times for `d` inputs.
    fn empty(d: usize, t_len: usize) -> SobolParts {
        SobolParts {
            first: vec![vec![None; t_len]; d],
            total: vec![vec![None; t_len]; d],
            first_ci: vec![vec![None; t_len]; d],
            total_ci: vec![vec![None; t_len]; d],
            source: vec!["none"; t_len],
            q2: vec![None; t_len],
            clipped: 0,
        }
    }

    /// The indices the loop's surrogates give (1–2 above), or with one
    /// input the exact ones; `q0` is the design's run count.
    pub fn from_surrogates(r: &Refined, q0: usize, d: usize) -> SobolParts {
        let t_len = r.source.len();
        let mut out = SobolParts::empty(d, t_len);
        if d == 1 {
            out.one_input(r);
            return out;
        }
        for (k, s) in r.surrogates.iter().enumerate() {
            let times: Vec<usize> = (0..t_len).filter(|&t| candidate(r, q0, t) == Some(k)).collect();
            if times.is_empty() {
                continue;
            }
            let from = s.fitted_on.saturating_sub(q0).min(r.fresh_points.len());
            let coef = s.coef.select_columns(&times);
            let valid = &r.fresh_points[from..];
            if valid.len() < 2 {
                // Not validated yet (a snapshot before any batch): the
                // indices of the surrogate shown, with no interval.
                out.shown_unvalidated(r, k, &times, &coef);
                continue;
            }
            let pred = s.basis.matrix(valid) * &coef;
            let y = r.fresh.rows(from, valid.len()).select_columns(&times);
            let v = validate(&y, &pred);
            let est = surrogate_sobol(&s.basis, &coef, &v.rho);
            for (c, &t) in times.iter().enumerate() {
                let shown = r.source[t] == Source::Surrogate(k);
                if !shown && v.q2[c] < Q2_MIN {
                    continue;
                }
                out.source[t] = if shown { "surrogate" } else { "surrogate_q2" };
                out.q2[t] = Some(v.q2[c]);
                for i in 0..d {
                    out.first[i][t] = Some(est.first[i][c]);
                    out.total[i][t] = Some(est.total[i][c]);
                    out.first_ci[i][t] = Some(est.first_ci[i][c]);
                    out.total_ci[i][t] = Some(est.total_ci[i][c]);
                }
            }
        }
        out
    }

    /// The indices of surrogate `k` at the `times` it is shown at, no interval.
    fn shown_unvalidated(&mut self, r: &Refined, k: usize, times: &[usize], coef: &nalgebra::DMatrix<f64>) {
        let (f, tt) = crate::uq::statistics::sobol_indices(&r.surrogates[k].basis, coef);
        for (c, &t) in times.iter().enumerate() {
            if r.source[t] != Source::Surrogate(k) {
                continue;
            }
            self.source[t] = "surrogate";
            for i in 0..f.len() {
                self.first[i][t] = Some(f[i][c]);
                self.total[i][t] = Some(tt[i][c]);
            }
        }
    }

    /// With one input all the variance is its own: 1, or 0 where the
    /// output is constant to round-off (the surrogate's coefficients where
    /// the PDF is the surrogate's, named `surrogate` as before; else the
    /// direct runs).
    fn one_input(&mut self, r: &Refined) {
        for (k, s) in r.surrogates.iter().enumerate() {
            let times: Vec<usize> = (0..r.source.len())
                .filter(|&t| r.source[t] == Source::Surrogate(k))
                .collect();
            if times.is_empty() {
                continue;
            }
            let (f, _) = crate::uq::statistics::sobol_indices(&s.basis, &s.coef.select_columns(&times));
            for (c, &t) in times.iter().enumerate() {
                self.exact(t, f[0][c], "surrogate");
            }
        }
        for t in (0..r.source.len()).filter(|&t| matches!(r.source[t], Source::Sampling | Source::Grid)) {
            let col = nalgebra::DVector::from_vec(r.reported_values(t));
            let (n, m) = (col.len() as f64, col.mean());
            let var = col.iter().map(|x| (x - m) * (x - m)).sum::<f64>();
            let s = if var <= 1e-24 * (m * m * n + var) {
                0.0
            } else {
                1.0
            };
            self.exact(t, s, "one_input");
        }
    }

    /// One input's exact index `s` at time `t`.
    fn exact(&mut self, t: usize, s: f64, source: &'static str) {
        self.first[0][t] = Some(s);
        self.total[0][t] = Some(s);
        self.first_ci[0][t] = Some([s, s]);
        self.total_ci[0][t] = Some([s, s]);
        self.source[t] = source;
    }

    /// The times no surrogate gives indices for.
    pub fn uncovered(&self) -> Vec<usize> {
        (0..self.source.len())
            .filter(|&t| self.source[t] == "none")
            .collect()
    }

    /// A pick-freeze design's estimates at `times` (its columns).
    pub fn place_pick_freeze(&mut self, times: &[usize], est: &PickFreezeSobol) {
        for (c, &t) in times.iter().enumerate() {
            for i in 0..self.first.len() {
                self.first[i][t] = Some(est.first[i][c]);
                self.total[i][t] = Some(est.total[i][c]);
                self.first_ci[i][t] = Some(est.first_ci[i][c]);
                self.total_ci[i][t] = Some(est.total_ci[i][c]);
            }
            self.source[t] = "pick_freeze";
        }
        self.clipped += est.clipped;
    }

    /// First-order indices from the direct runs at `times` (its columns); no total.
    pub fn place_given_data(&mut self, times: &[usize], est: &GivenDataSobol) {
        for (c, &t) in times.iter().enumerate() {
            for i in 0..self.first.len() {
                self.first[i][t] = Some(est.first[i][c]);
                self.first_ci[i][t] = Some([est.lo[i][c], est.hi[i][c]]);
            }
            self.source[t] = "given_data";
        }
    }

    /// The legacy `sobol_first_interval`: the interval, except where the
    /// indices come from the PDF's own surrogate (null there, as before).
    pub fn first_interval(&self) -> Vec<Vec<Option<[f64; 2]>>> {
        self.first_ci
            .iter()
            .map(|row| {
                row.iter()
                    .zip(&self.source)
                    .map(|(ci, &s)| if s == "surrogate" { None } else { *ci })
                    .collect()
            })
            .collect()
    }

    /// Per time, why an index is missing (null where none is): the chart's
    /// and the notes' words.
    pub fn missing_reason(&self) -> Vec<Option<&'static str>> {
        self.source
            .iter()
            .map(|&s| match s {
                "given_data" => Some(
                    "no total index: no surrogate has validation Q² ≥ 0.9 here and no pick-freeze design was run (--sobol-total)",
                ),
                "none" => Some("no index: too few direct runs for an estimate"),
                _ => None,
            })
            .collect()
    }
}

/// The surrogate whose indices time `t` is offered: the PDF's, else the
/// latest one fitted for `t` (a non-zero column) with at least
/// [`MIN_VALIDATION`] fresh runs it was not fitted on.
fn candidate(r: &Refined, q0: usize, t: usize) -> Option<usize> {
    if let Source::Surrogate(k) = r.source[t] {
        return Some(k);
    }
    let runs = r.fresh_points.len();
    r.surrogates.iter().enumerate().rev().find_map(|(k, s)| {
        let validated = runs.saturating_sub(s.fitted_on.saturating_sub(q0)) >= MIN_VALIDATION;
        let fitted = s.coef.column(t).iter().any(|&c| c != 0.0);
        (validated && fitted).then_some(k)
    })
}

/// The notes on the Sobol indices: where the total indices are missing and
/// why, where a pick-freeze design gave them, and what was clipped.
/// `span` names a set of times in words ("from 1.2 s to 4 s").
pub fn sobol_notes(
    span: &dyn Fn(&[usize]) -> String,
    source: &[&str],
    runs: usize,
    clipped: usize,
) -> Vec<String> {
    let at = |name: &str| -> Vec<usize> { (0..source.len()).filter(|&k| source[k] == name).collect() };
    let mut out = Vec::new();
    let mut say = |times: Vec<usize>, what: String| {
        if !times.is_empty() {
            out.push(format!("the Sobol indices {} {what}", span(&times)));
        }
    };
    say(
        at("given_data"),
        "are first-order only (from the direct runs): no surrogate explains ≥ 90 % of the variance there (validation Q²); --sobol-total runs a pick-freeze design for the total indices within --max-runs".into(),
    );
    say(at("none"), "are not available: too few direct runs".into());
    say(
        at("pick_freeze"),
        format!("come from a pick-freeze design of {runs} runs (bootstrap intervals; {clipped} estimates clipped to [0, 1], to S1 ≤ ST or to ΣS1 ≤ 1)"),
    );
    out
}
