//! The adaptive study's loop over ζ and responses (docs/adaptive.md): it
//! knows no model, only a function that runs a batch of points.
//!
//! 1. The first surrogate from the design: the paper's least squares at
//!    order p when the design has Q ≥ S points, else a sparse fit
//!    (`sparse`) over the order-p basis.
//!    Beside it, a sparse fit up to four orders higher on the same design.
//! 2. Rounds: a batch of fresh points (`fresh_points`, never used by the
//!    surrogate being checked) is run; at every time not yet within the
//!    target, the current surrogate's error bound is computed from the batch
//!    (`ks_bound::surrogate_error`), and the empirical distribution of all
//!    fresh runs so far has its own (`ks_bound::sampling_error`). Each time
//!    keeps the source with the smallest bound.
//! 3. Where some time still misses the target, a richer sparse surrogate
//!    (two orders higher per round) is fitted on every run so far, for those
//!    times only, and the next batch checks it; times where two surrogates
//!    in a row were hopeless (bound ≥ ½, or at least twice the direct runs'
//!    after the same batch) are left to sampling, and no surrogate is fitted
//!    or sampled for them again.
//!
//! It stops when every time is within the target or the budget is spent.
//! The batch that brings the direct runs to what the target needs by
//! themselves ([`sampling_runs`]) is cut to that many: it ends the loop.
//!
//! With one input (and [`RefineOptions::grid`]) the first batch is a level
//! of the nested grid of the input's quantiles instead ([`grid_plan`]): the
//! times its crossing count certifies (`grid_bound::nested_error`) show the
//! grid's runs; the others go on as above, the surrogates validated and
//! the direct runs' DKW counted on the Halton runs after the grid only
//! (the grid's are no random sample; docs/adaptive.md).

use super::basis::PceBasis;
use super::fit::Collocation;
use super::fresh_points::FreshPoints;
use super::grid_bound::nested_error;
use super::jacobi::Jacobi;
use super::ks_bound::{clopper_pearson_none, dkw, sampling_error, RISK};
use super::multi_index::basis_size;
use super::sparse::sparse_fit;
pub use super::surrogate::Surrogate;
use super::surrogate_error::{surrogate_errors, surrogate_sample_points};
pub use super::surrogate_error::{surrogate_samples, GRID_SAMPLES, MIN_SAMPLES};
use crate::error::{Error, Result};
use nalgebra::DMatrix;

/// The richest candidate basis a refinement fits sparsely.
pub const MAX_CANDIDATES: usize = 500;
/// Orders a refinement may add to the first surrogate's.
const MAX_EXTRA_ORDER: usize = 8;
/// A surrogate whose bound is at least this at a time is hopeless there ...
const HOPELESS: f64 = 0.5;
/// ... or at least this many times what the direct runs state after the
/// same batch. Refitting such times every round was most of `all`'s time
/// outside the runs (their bounds sit between 0.07 and ½ all along, never
/// near the target); on the twelve presets and `all` the rule moves at
/// most 18 of 2101 times between surrogate and direct runs, both ways
/// (docs/adaptive.md).
const HOPELESS_VS_SAMPLING: f64 = 2.0;
/// The largest share of the times a settled loop still validates by a
/// surrogate ([`Refiner::settled`]). Validated against looser runs, a
/// surrogate certifies fewer times: with no limit, the settled batches of
/// track_stiffness+track_damping left 199 more of its 2101 times to the
/// direct runs, lateral 28, track_stiffness 44, track_damping 56; with
/// this one only sleeper_distance's loosen (it validates one time after
/// its second round) and no preset's sources move (docs/adaptive.md).
pub const LIVE_SHARE: f64 = 0.01;

/// What the loop needs besides the design.
#[derive(Debug, Clone)]
pub struct RefineOptions {
    /// Every time's stated KS error should end at or below this, in (0, 1).
    pub target: f64,
    /// Fresh runs the loop may spend (the design's are already spent).
    pub budget: usize,
    /// Surrogate samples per time (raised by [`surrogate_samples`]).
    pub samples: usize,
    pub seed: u64,
    /// The first surrogate's total degree p.
    pub order: usize,
    /// With one input, whether the first batch is a level of the quantile
    /// grid ([`grid_plan`]).
    pub grid: bool,
}

/// Where a time's reported distribution comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// Surrogate `k` of [`Refined::surrogates`].
    Surrogate(usize),
    /// The empirical distribution of the fresh direct runs after the grid
    /// (the Halton points).
    Sampling,
    /// The empirical distribution of the one input's grid runs (the first
    /// [`Refined::grid`] fresh runs), certified by their crossing count.
    Grid,
}

/// The loop's result.
#[derive(Debug, Clone)]
pub struct Refined {
    pub surrogates: Vec<Surrogate>,
    pub source: Vec<Source>,
    /// The stated KS error per time.
    pub pdf_error: Vec<f64>,
    /// The fresh points, in the order run, and their responses (n × T).
    pub fresh_points: Vec<Vec<f64>>,
    pub fresh: DMatrix<f64>,
    /// The surrogate's sample points (N, the PDF's seeded points).
    pub sample_points: Vec<Vec<f64>>,
    /// Fresh runs per round.
    pub rounds: Vec<usize>,
    /// Whether the loop's runs were settled before each round's batch
    /// ([`Refiner::settled`]).
    pub settled: Vec<bool>,
    /// The first fresh runs that are the one input's grid (0: none).
    pub grid: usize,
    /// The grid's runs (its level's base·3^j, the design's among them where
    /// the design is its level 0) × T: what a [`Source::Grid`] time shows.
    pub grid_y: DMatrix<f64>,
}

impl Refined {
    /// The values whose distribution is reported at time `t`: the surrogate's
    /// N samples or the direct runs.
    pub fn reported_values(&self, t: usize) -> Vec<f64> {
        match self.source[t] {
            Source::Sampling => self.fresh.column(t).iter().skip(self.grid).copied().collect(),
            Source::Grid => self.grid_y.column(t).iter().copied().collect(),
            Source::Surrogate(k) => {
                let s = &self.surrogates[k];
                let psi = s.basis.matrix(&self.sample_points);
                (psi * s.coef.column(t)).iter().copied().collect()
            }
        }
    }

    pub fn fresh_runs(&self) -> usize {
        self.fresh_points.len()
    }

    /// The direct runs whose DKW bound a sampled time states: the fresh runs
    /// after the grid.
    pub fn direct_runs(&self) -> usize {
        self.fresh_points.len().saturating_sub(self.grid)
    }
}

/// The one input's grid ([`grid_plan`]): level 0 is `base` midpoints of
/// the probability scale, the first `in_design` of its runs are the
/// design's (0, or `base` where the design is that midpoint grid), and the
/// loop's first batch is the `runs` fresh runs that complete level `level`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GridPlan {
    pub base: usize,
    pub in_design: usize,
    pub level: u32,
    pub runs: usize,
}

/// The one input's first batch: the cheaper of two nested grids whose
/// bound for a monotone response, 3/(2n), is within the target: the
/// grid of 3^j runs (81 for 0.05, 243 for 0.01), or, where the design is
/// the midpoint grid of Q points (one input, Hammersley), the refinement
/// of the design to Q·3^j (30 fresh runs to 45 for 0.05 at Q = 15). None
/// with several inputs, without [`RefineOptions::grid`], or when the budget
/// is smaller. A function of the options and the design alone, so that
/// fresh point k is one point for every caller (the page's workers).
pub fn grid_plan(dims: &[Jacobi], design: &[Vec<f64>], opts: &RefineOptions) -> Option<GridPlan> {
    if dims.len() != 1 || !opts.grid {
        return None;
    }
    let level_for =
        |base: usize| (1..20u32).find(|&j| 3.0 / (2.0 * (base * 3usize.pow(j)) as f64) <= opts.target);
    let mut plans = Vec::new();
    if let Some(j) = level_for(1) {
        plans.push(GridPlan {
            base: 1,
            in_design: 0,
            level: j,
            runs: 3usize.pow(j),
        });
    }
    let q = design.len();
    let midpoints = q >= 2
        && design
            .iter()
            .enumerate()
            .all(|(i, z)| z[0] == dims[0].inverse_cdf((i as f64 + 0.5) / q as f64));
    if let (true, Some(j)) = (midpoints, level_for(q)) {
        plans.push(GridPlan {
            base: q,
            in_design: q,
            level: j,
            runs: q * 3usize.pow(j) - q,
        });
    }
    plans
        .into_iter()
        .filter(|g| g.runs <= opts.budget)
        .min_by_key(|g| g.runs)
}

/// The loop's fresh points: the grid of [`grid_plan`], then the Halton
/// sequence continued past the design.
pub fn fresh_sequence(dims: &[Jacobi], design: &[Vec<f64>], opts: &RefineOptions) -> FreshPoints {
    sequence_after(dims, design, opts, grid_plan(dims, design, opts).as_ref())
}

/// [`fresh_sequence`] with its grid plan already made.
fn sequence_after(
    dims: &[Jacobi],
    design: &[Vec<f64>],
    opts: &RefineOptions,
    plan: Option<&GridPlan>,
) -> FreshPoints {
    let fresh = FreshPoints::new(dims, design.len(), opts.seed);
    match plan {
        Some(g) => fresh.with_grid(g.base, g.in_design, g.runs),
        None => fresh,
    }
}

/// What every loop starts from: the target checked, the surrogate's
/// samples drawn, and the first surrogates fitted on the design (the
/// paper's and, beside it, a richer sparse one from the same design,
/// checked by the same first batch: where the paper's misses a few times, a
/// sharp feature, it often holds without a second round).
fn first_surrogates(
    dims: &[Jacobi],
    design: &[Vec<f64>],
    design_y: &DMatrix<f64>,
    opts: &RefineOptions,
) -> Result<(Vec<Vec<f64>>, Vec<Surrogate>)> {
    if !(opts.target > 0.0 && opts.target < 1.0) {
        return Err(Error::new(
            "target_error",
            format!("{} is outside the allowed range (0, 1)", opts.target),
        ));
    }
    let samples = surrogate_samples(dims.len(), opts.samples);
    let sample_points = surrogate_sample_points(dims, samples, opts.seed)?;
    let mut surrogates = vec![first_surrogate(dims, opts.order, design, design_y)?];
    let richer = richer_order(dims.len(), opts.order, 2, design.len());
    if richer > opts.order {
        let all_times: Vec<usize> = (0..design_y.ncols()).collect();
        surrogates.push(sparse_surrogate(dims, richer, design, design_y, &all_times)?);
    }
    Ok((sample_points, surrogates))
}

/// Fresh runs per round: enough that the validation's share p takes 65 %
/// of what the sampling term D leaves of the target, the rest being the
/// surrogate's band (m = 129 for 0.05). Reckoned with independent samples
/// for any number of inputs: one input's grid leaves its band 0.012 more
/// room in the same batch, for the times where the response turns steeply.
pub fn batch_size(target: f64, samples: usize) -> usize {
    let room = 0.65 * (target - dkw(samples.max(MIN_SAMPLES), RISK / 2.0));
    if room <= 0.0 {
        return 1000;
    }
    (1..=100_000)
        .find(|&m| clopper_pearson_none(m, RISK / 2.0) <= room)
        .unwrap_or(100_000)
}

/// The error from which a round's surrogates count as hopeless at a time,
/// when the direct runs state `sampling` after the batch that checked them.
fn hopeless_from(sampling: f64) -> f64 {
    HOPELESS.min(HOPELESS_VS_SAMPLING * sampling)
}

/// The direct runs whose empirical distribution is within `target` at
/// every time (DKW, [`sampling_error`]): 738 for 0.05.
pub fn sampling_runs(target: f64) -> usize {
    // sampling_error(n) = sqrt(ln(2/a) / (2n)): start from the closed form's
    // n, then step to the exact integer through the same function.
    let guess = (libm::log(2.0 / RISK) / (2.0 * target * target)).floor().max(1.0) as usize;
    let mut n = guess.saturating_sub(2).max(1);
    while sampling_error(n) > target {
        n += 1;
    }
    n
}

/// Fresh runs of the batch after `done` of them: a whole batch `m`, within
/// the budget, but no more than the direct runs need to reach `target` by
/// themselves ([`sampling_runs`]). That batch ends the loop either way
/// (every time is then within the target from its direct runs), so the
/// runs a whole batch would add past it buy nothing the target asks for.
fn batch_count(m: usize, done: usize, budget: usize, target: f64, grid: usize) -> usize {
    let count = m.min(budget - done);
    match sampling_runs(target).checked_sub(done - grid) {
        Some(left) if left > 0 => count.min(left),
        _ => count,
    }
}

/// What a batch's runner may want to know besides its points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BatchInfo {
    /// Fresh runs the loop now intends in all, this batch's included (it may grow).
    pub planned: usize,
    /// Whether the loop's runs were settled before the batch ([`Refiner::settled`]).
    pub settled: bool,
}

/// Runs a batch of points and returns their responses (len × T).
pub type RunBatch<'a> = dyn FnMut(&[Vec<f64>], BatchInfo) -> Result<DMatrix<f64>> + 'a;

/// Runs the adaptive loop. `run(points, info)` runs a batch and returns
/// its responses (len × T). The driver of [`Refiner`].
pub fn refine(
    dims: &[Jacobi],
    design: &[Vec<f64>],
    design_y: &DMatrix<f64>,
    opts: &RefineOptions,
    run: &mut RunBatch<'_>,
) -> Result<Refined> {
    let mut refiner = Refiner::new(dims, design, design_y, opts)?;
    while let Some((start, count)) = refiner.next_batch()? {
        let pts = refiner.points(start, count);
        let info = BatchInfo {
            planned: start + count,
            settled: refiner.settled(),
        };
        let y = run(&pts, info)?;
        refiner.feed(&y)?;
    }
    Ok(refiner.finish())
}

/// The loop as a state machine, so that a caller which runs its batches
/// elsewhere (the page: on its workers, between messages) can drive it, and
/// stop after any round with the best so far: `next_batch` says which fresh
/// points to run (or that the loop is over), `feed` takes their responses,
/// `snapshot` is the result so far.
#[derive(Debug, Clone)]
pub struct Refiner {
    dims: Vec<Jacobi>,
    design: Vec<Vec<f64>>,
    design_y: DMatrix<f64>,
    opts: RefineOptions,
    sample_points: Vec<Vec<f64>>,
    surrogates: Vec<Surrogate>,
    /// The surrogates the next batch checks.
    current: Vec<usize>,
    fresh_seq: FreshPoints,
    /// Fresh runs per batch.
    m: usize,
    best_err: Vec<f64>,
    source: Vec<Source>,
    hopeless: Vec<u8>,
    fresh_points: Vec<Vec<f64>>,
    fresh: DMatrix<f64>,
    rounds: Vec<usize>,
    settled: Vec<bool>,
    /// The first fresh runs that are the one input's grid (0: none).
    grid: usize,
    grid_plan: Option<GridPlan>,
    grid_y: DMatrix<f64>,
    /// Times not yet within the target.
    pending: Vec<usize>,
    /// A round was fed and the loop goes on: the next batch checks a richer surrogate.
    refit_due: bool,
}

impl Refiner {
    /// The first surrogates, fitted on the design; no run yet.
    pub fn new(
        dims: &[Jacobi],
        design: &[Vec<f64>],
        design_y: &DMatrix<f64>,
        opts: &RefineOptions,
    ) -> Result<Refiner> {
        let (sample_points, surrogates) = first_surrogates(dims, design, design_y, opts)?;
        let t_len = design_y.ncols();
        let samples = surrogate_samples(dims.len(), opts.samples);
        let plan = grid_plan(dims, design, opts);
        Ok(Refiner {
            dims: dims.to_vec(),
            design: design.to_vec(),
            design_y: design_y.clone(),
            opts: opts.clone(),
            sample_points,
            current: (0..surrogates.len()).collect(),
            surrogates,
            fresh_seq: sequence_after(dims, design, opts, plan.as_ref()),
            grid: plan.as_ref().map_or(0, |g| g.runs),
            grid_plan: plan,
            grid_y: DMatrix::zeros(0, t_len),
            m: batch_size(opts.target, samples),
            best_err: vec![f64::INFINITY; t_len],
            // what a time shows until a batch states an error for it
            source: vec![Source::Surrogate(0); t_len],
            hopeless: vec![0u8; t_len],
            fresh_points: Vec::new(),
            fresh: DMatrix::<f64>::zeros(0, t_len),
            rounds: Vec::new(),
            settled: Vec::new(),
            pending: (0..t_len).collect(),
            refit_due: false,
        })
    }

    /// The next batch, `(first fresh index, count)`, or `None` when every
    /// time is within the target or the budget is spent. Fits the richer
    /// surrogate the batch checks first, if one is due.
    pub fn next_batch(&mut self) -> Result<Option<(usize, usize)>> {
        let done = self.fresh_points.len();
        if self.pending.is_empty() || done >= self.opts.budget {
            return Ok(None);
        }
        if done < self.grid {
            return Ok(Some((done, self.grid - done)));
        }
        if self.refit_due {
            self.refit_due = false;
            self.refit()?;
        }
        Ok(Some((
            done,
            batch_count(self.m, done, self.opts.budget, self.opts.target, self.grid),
        )))
    }

    /// Fresh points `start..start + count` (any caller computes the same).
    pub fn points(&self, start: usize, count: usize) -> Vec<Vec<f64>> {
        self.fresh_seq.take(start, count)
    }

    /// Fresh runs so far.
    pub fn fresh_runs(&self) -> usize {
        self.fresh_points.len()
    }

    /// Fresh runs per round so far.
    pub fn rounds(&self) -> &[usize] {
        &self.rounds
    }

    /// Whether the loop's remaining runs are settled and serve the direct
    /// sample: some time not yet within the target was left to sampling
    /// (two hopeless surrogates in a row there; no surrogate is fitted or
    /// validated for it again), so the loop goes on until the direct runs
    /// alone reach the target ([`sampling_runs`]) or the budget ends,
    /// whatever any validation says; and at most [`LIVE_SHARE`] of the
    /// times are still validated by a surrogate. A batch's runs then serve
    /// the direct sample, whose stated error (DKW on their count) is the
    /// same whatever they are, and the validation of those few times, which
    /// decides only where their pictures come from, never the runs. The
    /// caller may then run them more cheaply (the study: at the
    /// integrator's default tolerance, docs/adaptive.md "The integrator's
    /// tolerance"). It stays so: the times left to sampling stay pending to
    /// the end, and the ones validated only get fewer.
    pub fn settled(&self) -> bool {
        let left = self.pending.iter().filter(|&&t| self.hopeless[t] >= 2).count();
        let live = self.pending.len() - left;
        left > 0 && live as f64 <= LIVE_SHARE * self.best_err.len() as f64
    }

    /// Whether the loop is over: every time within the target, or the budget spent.
    pub fn is_over(&self) -> bool {
        self.pending.is_empty() || self.fresh_points.len() >= self.opts.budget
    }

    /// The largest stated error so far (1 before any round).
    pub fn max_error(&self) -> f64 {
        self.best_err.iter().fold(0.0f64, |m, &e| m.max(e.min(1.0)))
    }

    /// The responses (rows × T) of the next fresh points, in order: a whole
    /// batch of `next_batch`, or fewer (a batch cut short keeps what ran).
    pub fn feed(&mut self, y: &DMatrix<f64>) -> Result<()> {
        let t_len = self.best_err.len();
        let start = self.fresh_points.len();
        let batch = y.nrows();
        if batch == 0 || start + batch > self.opts.budget || y.ncols() != t_len {
            return Err(Error::new(
                "runs",
                "a batch returned responses of the wrong shape",
            ));
        }
        let pts = self.points(start, batch);
        let settled = self.settled();
        if start < self.grid {
            return self.feed_grid(y, pts, settled);
        }
        let e_after = sampling_error(start + batch - self.grid);
        let hopeless = hopeless_from(e_after);
        // A surrogate's error of at least `hopeless` counts as hopeless and
        // loses to the direct runs' e_after after this batch whatever it
        // is, so there a lower bound serves as well.
        let decided = if hopeless > e_after {
            hopeless
        } else {
            f64::INFINITY
        };
        let mut round_best = vec![f64::INFINITY; t_len];
        for &k in &self.current {
            let errs = surrogate_errors(
                &self.surrogates[k],
                &self.sample_points,
                &pts,
                y,
                &self.pending,
                decided,
            );
            for (&t, e) in self.pending.iter().zip(errs) {
                if e < self.best_err[t] {
                    self.best_err[t] = e;
                    self.source[t] = Source::Surrogate(k);
                }
                round_best[t] = round_best[t].min(e);
            }
        }
        if !self.current.is_empty() {
            for &t in &self.pending {
                self.hopeless[t] = if round_best[t] >= hopeless {
                    self.hopeless[t] + 1
                } else {
                    0
                };
            }
        }
        self.record(y, pts, settled);
        let e_samp = sampling_error(self.fresh_points.len() - self.grid);
        for t in 0..t_len {
            if e_samp < self.best_err[t] {
                self.best_err[t] = e_samp;
                self.source[t] = Source::Sampling;
            }
        }
        self.retain_pending();
        self.refit_due = !self.pending.is_empty() && self.fresh_points.len() < self.opts.budget;
        Ok(())
    }

    /// A batch of the grid (the whole grid, or its first runs if the batch
    /// was cut short): once complete, every pending time it certifies shows
    /// it. It validates no surrogate (its points are no random sample), so
    /// the first batch of Halton points checks the first surrogates.
    fn feed_grid(&mut self, y: &DMatrix<f64>, pts: Vec<Vec<f64>>, settled: bool) -> Result<()> {
        self.record(y, pts, settled);
        let n = self.fresh_points.len();
        if n < self.grid {
            return Ok(());
        }
        let Some(g) = self.grid_plan else {
            return Ok(());
        };
        let design = self.design_y.rows(0, g.in_design);
        self.grid_y = stack(&design.into_owned(), &self.fresh.rows(0, g.runs).into_owned());
        for &t in &self.pending {
            let h: Vec<f64> = self.grid_y.column(t).iter().copied().collect();
            let e = nested_error(&h, g.base, g.level);
            // 1: the grid states nothing there (not resolved)
            if e < 1.0 && e < self.best_err[t] {
                self.best_err[t] = e;
                self.source[t] = Source::Grid;
            }
        }
        self.retain_pending();
        Ok(())
    }

    /// Keeps a fed batch's runs.
    fn record(&mut self, y: &DMatrix<f64>, pts: Vec<Vec<f64>>, settled: bool) {
        self.settled.push(settled);
        self.fresh = stack(&self.fresh, y);
        self.rounds.push(pts.len());
        self.fresh_points.extend(pts);
    }

    fn retain_pending(&mut self) {
        let target = self.opts.target;
        let best = &self.best_err;
        self.pending.retain(|&t| best[t] > target);
    }

    /// Where some time still misses the target: a richer sparse surrogate
    /// on every run so far, for the times not yet hopeless.
    fn refit(&mut self) -> Result<()> {
        let refit: Vec<usize> = self
            .pending
            .iter()
            .copied()
            .filter(|&t| self.hopeless[t] < 2)
            .collect();
        self.current = if refit.is_empty() {
            Vec::new()
        } else {
            let mut train = self.design.clone();
            train.extend(self.fresh_points.iter().cloned());
            let y_train = stack(&self.design_y, &self.fresh);
            let order = richer_order(
                self.dims.len(),
                self.opts.order,
                self.rounds.len() + 1,
                train.len(),
            );
            self.surrogates
                .push(sparse_surrogate(&self.dims, order, &train, &y_train, &refit)?);
            vec![self.surrogates.len() - 1]
        };
        Ok(())
    }

    /// The result so far. Before any round nothing is validated: every time
    /// shows the first surrogate with the stated error 1 (no statement).
    pub fn snapshot(&self) -> Refined {
        let unchecked = self.rounds.is_empty();
        Refined {
            surrogates: self.surrogates.clone(),
            source: if unchecked {
                vec![Source::Surrogate(0); self.source.len()]
            } else {
                self.source.clone()
            },
            pdf_error: self.best_err.iter().map(|e| e.min(1.0)).collect(),
            fresh_points: self.fresh_points.clone(),
            fresh: self.fresh.clone(),
            sample_points: self.sample_points.clone(),
            rounds: self.rounds.clone(),
            settled: self.settled.clone(),
            grid: self.grid,
            grid_y: self.grid_y.clone(),
        }
    }

    /// The result, once `next_batch` says the loop is over (or to stop it).
    pub fn finish(self) -> Refined {
        if self.rounds.is_empty() {
            return self.snapshot();
        }
        Refined {
            pdf_error: self.best_err.iter().map(|e| e.min(1.0)).collect(),
            surrogates: self.surrogates,
            source: self.source,
            fresh_points: self.fresh_points,
            fresh: self.fresh,
            sample_points: self.sample_points,
            rounds: self.rounds,
            settled: self.settled,
            grid: self.grid,
            grid_y: self.grid_y,
        }
    }
}

/// The paper's least squares when the design allows it, else sparse.
fn first_surrogate(
    dims: &[Jacobi],
    order: usize,
    design: &[Vec<f64>],
    y: &DMatrix<f64>,
) -> Result<Surrogate> {
    let basis = PceBasis::new(dims.to_vec(), order)?;
    if design.len() >= basis.size() {
        let colloc = Collocation::new(basis.clone(), design.to_vec())?;
        return Ok(Surrogate {
            coef: colloc.fit(y)?,
            basis,
            fitted_on: design.len(),
        });
    }
    let all: Vec<usize> = (0..y.ncols()).collect();
    sparse_surrogate(dims, order, design, y, &all)
}

/// Round r's candidate order: p + 2r, at most p + 8, while the candidate
/// basis stays within [`MAX_CANDIDATES`] and three times the runs.
fn richer_order(n: usize, p: usize, round: usize, runs: usize) -> usize {
    let cap = MAX_CANDIDATES.min(3 * runs).max(basis_size(n, p));
    let mut order = p;
    for o in p + 1..=(p + 2 * round).min(p + MAX_EXTRA_ORDER) {
        if basis_size(n, o) > cap {
            break;
        }
        order = o;
    }
    order
}

/// A sparse fit of `times` on the order-`order` basis, kept on the union of
/// the terms any of them chose (the constant first).
fn sparse_surrogate(
    dims: &[Jacobi],
    order: usize,
    points: &[Vec<f64>],
    y: &DMatrix<f64>,
    times: &[usize],
) -> Result<Surrogate> {
    let full = PceBasis::new(dims.to_vec(), order)?;
    let a = full.matrix(points);
    let fit = sparse_fit(&a, &y.select_columns(times))?;
    let keep: Vec<usize> = (0..full.size())
        .filter(|&j| j == 0 || fit.coef.row(j).iter().any(|&c| c != 0.0))
        .collect();
    let basis = PceBasis::subset(&full, &keep)?;
    let mut coef = DMatrix::zeros(keep.len(), y.ncols());
    for (c, &t) in times.iter().enumerate() {
        for (r, &j) in keep.iter().enumerate() {
            coef[(r, t)] = fit.coef[(j, c)];
        }
    }
    Ok(Surrogate {
        basis,
        coef,
        fitted_on: points.len(),
    })
}

fn stack(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(a.nrows() + b.nrows(), b.ncols());
    out.rows_mut(0, a.nrows()).copy_from(a);
    out.rows_mut(a.nrows(), b.nrows()).copy_from(b);
    out
}

#[cfg(test)]
mod tests;
