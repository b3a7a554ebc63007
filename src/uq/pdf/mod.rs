//! The PDF of an output over time (the paper's μ–t heatmaps, docs/MODEL.md §12): the
//! surrogate sampled at N seeded input points at every sample time,
//! histogrammed per time, plus per-time quantiles.
//!
//! Memory stays bounded whatever N and T are: the N × S basis matrix is
//! evaluated once, and the N × T sample values are only ever materialised a
//! chunk of times at a time (≈ 2 MB), each chunk one matrix product. The
//! default value range (pooled 0.5–99.5 % quantiles over all times) is exact:
//! a first pass keeps only the two tails, a second pass histograms. Per-time
//! work is one counting pass per value (see `column_stats`). Natively, with
//! the `parallel` feature, both passes spread the time chunks over all
//! cores; the results are the same either way (and in wasm).
//!
//! Bins are [edge_b, edge_{b+1}), the last one also holding hi; edges are
//! resolved to round-off of (x − lo)·bins/(hi − lo).

use super::basis::{BasisEvaluator, PceBasis};
use super::column_stats::{k_smallest, ColumnStats, Smallest, Tails};
use super::design::{midpoint_grid, random_zeta};
use crate::error::{Error, Result};
use nalgebra::{DMatrix, DMatrixViewMut};
use rand::SeedableRng;
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};

mod surrogate_columns;
pub use surrogate_columns::working_values;
use surrogate_columns::{surrogate_chunk_values, Surrogate};

pub const MAX_BINS: usize = 1000;
pub const MIN_SAMPLES: usize = 10;
pub const MAX_SAMPLES: usize = 1_000_000;
/// Pooled quantiles that bound the default range: robust to the instants
/// where μ spikes to c4 = 7 while its bulk lies below 1.
pub const RANGE_QUANTILES: (f64, f64) = (0.005, 0.995);

/// Sample values per time chunk (2 MB of doubles).
const CHUNK_VALUES: usize = 1 << 18;
/// Basis matrices up to this many entries (32 MB: N up to ~120 000 at
/// S = 35) are kept. Larger N·S are re-evaluated per chunk from the stored
/// ζ, in blocks: memory stays bounded, but the scalar basis evaluation then
/// costs several times the product (a million samples take tens of seconds).
const PHI_CACHE_ENTRIES: usize = 1 << 22;
const SAMPLE_BLOCK: usize = 1024;
/// At most this many pooled values decide the default range; beyond it only
/// the first ⌊POOL_VALUES / T⌋ samples (i.i.d., so an unbiased subset) count.
/// 2²⁰ is about 500 of the default 5000 samples at each of 2101 times: the
/// range is a display choice, and a million values pin its 0.5 % tails to
/// well under a bin, while the pass that finds them then costs a tenth of
/// the histogram pass instead of as much again.
const POOL_VALUES: usize = 1 << 20;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PdfOptions {
    /// Histogram bins, 1..=1000 (the paper uses 10).
    pub bins: usize,
    /// Surrogate samples N per time, 10..=1 000 000 (ignored by [`empirical_pdf`]).
    pub samples: usize,
    /// Value range (lo < hi, finite); `None` = the 0.5–99.5 % quantiles of
    /// all samples over all times, pooled (of at most 2²⁰ values: beyond
    /// that, of the first ⌊2²⁰/T⌋ samples), widened if they coincide.
    pub range: Option<(f64, f64)>,
    /// Seed of the input samples (ignored by [`empirical_pdf`]).
    pub seed: u64,
    /// With one input, the samples are `design::midpoint_grid` instead of
    /// seeded random points: the adaptive study's, whose stated errors are
    /// of that grid (docs/adaptive.md, "The error bound").
    #[serde(default)]
    pub grid: bool,
}

impl Default for PdfOptions {
    fn default() -> Self {
        PdfOptions {
            bins: 10,
            samples: 5000,
            range: None,
            seed: 1,
            grid: false,
        }
    }
}

/// Histograms and quantiles per sample time.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PdfOverTime {
    /// bins + 1 bin edges, ascending; the range is [edges[0], edges[bins]].
    pub edges: Vec<f64>,
    /// `[t][bin]`: the share of time t's in-range samples in each bin. A
    /// column sums to 1, except a column whose samples all lie outside the
    /// range: it is all 0 (nothing to show, and no division by zero).
    pub density: Vec<Vec<f64>>,
    /// Samples outside the range, over all times (the chart reports it).
    pub clipped: usize,
    /// Per-time 5 %, 50 %, 95 % quantiles of all samples, clipped or not
    /// (linear interpolation between order statistics, as numpy's default).
    pub p05: Vec<f64>,
    pub p50: Vec<f64>,
    pub p95: Vec<f64>,
    /// N × T, the number of values histogrammed.
    pub samples_total: usize,
}

/// The surrogate's PDF over time from its coefficients (S × T).
///
/// The N input points are those of
/// `collocation_points(Scheme::Random, basis.dims(), N, _, seed)`, so a Monte
/// Carlo check can run the model at exactly the same points.
pub fn surrogate_pdf(basis: &PceBasis, coef: &DMatrix<f64>, opts: &PdfOptions) -> Result<PdfOverTime> {
    let src = checked_surrogate(basis, coef, opts, true)?;
    histogram_over_time(&src, range_or_pooled(&src, opts.range)?, opts.bins)
}

/// The value range [`surrogate_pdf`] uses: `opts.range`, or the pooled
/// quantiles of the surrogate's samples over all times of `coef`.
///
/// With it, the PDF can be computed in parts, one per block of
/// [`time_blocks`]: `surrogate_pdf` of `coef.columns(t0, tc)` with this
/// range, then [`PdfOverTime::join`]. The parts see the same input samples
/// (same seed) and the same matrix products, so the joined result is the
/// whole one, bit for bit; the page spreads the parts over its workers.
pub fn surrogate_range(basis: &PceBasis, coef: &DMatrix<f64>, opts: &PdfOptions) -> Result<(f64, f64)> {
    match opts.range {
        Some(r) => {
            opts.validate()?;
            Ok(r)
        }
        // the pooled range reads a prefix in draw order only: no sorted copy
        None => pooled_range(&checked_surrogate(basis, coef, opts, false)?),
    }
}

/// `parts` (≥ 1) blocks of consecutive times `(t0, tc)` covering 0..t_len,
/// as even as whole chunks of the histogram pass allow (a block boundary
/// inside a chunk would change the shape of that chunk's matrix product,
/// and with it the rounding). Fewer blocks when there are fewer chunks.
pub fn time_blocks(basis: &PceBasis, opts: &PdfOptions, t_len: usize, parts: usize) -> Vec<(usize, usize)> {
    let tc = (surrogate_chunk_values(opts.samples.max(1), basis.size()) / opts.samples.max(1))
        .clamp(1, t_len.max(1));
    let chunks = t_len.div_ceil(tc);
    let parts = parts.clamp(1, chunks.max(1));
    (0..parts)
        .map(|k| (k * chunks / parts * tc, (k + 1) * chunks / parts * tc))
        .map(|(a, b)| (a, b.min(t_len) - a))
        .filter(|&(_, tc)| tc > 0)
        .collect()
}

fn checked_surrogate<'a>(
    basis: &'a PceBasis,
    coef: &'a DMatrix<f64>,
    opts: &PdfOptions,
    by_zeta: bool,
) -> Result<Surrogate<'a>> {
    opts.validate()?;
    check_coefficients(basis, coef)?;
    Ok(Surrogate::new(basis, coef, opts, by_zeta))
}

impl PdfOverTime {
    /// Blocks of consecutive times, in time order, with the same edges, as
    /// one result.
    pub fn join(parts: Vec<PdfOverTime>) -> Result<PdfOverTime> {
        let mut parts = parts.into_iter();
        let mut out = parts
            .next()
            .ok_or_else(|| Error::new("pdf", "no parts to join"))?;
        for p in parts {
            if p.edges != out.edges {
                return Err(Error::new(
                    "pdf",
                    "parts with different bin edges cannot be joined",
                ));
            }
            out.density.extend(p.density);
            out.clipped += p.clipped;
            out.p05.extend(p.p05);
            out.p50.extend(p.p50);
            out.p95.extend(p.p95);
            out.samples_total += p.samples_total;
        }
        Ok(out)
    }
}

/// The same picture from given samples (N × T, row i = one run over time),
/// e.g. Monte Carlo runs. `opts.samples` and `opts.seed` are not used.
pub fn empirical_pdf(samples: &DMatrix<f64>, opts: &PdfOptions) -> Result<PdfOverTime> {
    check_bins_and_range(opts)?;
    if samples.nrows() == 0 || samples.ncols() == 0 {
        return Err(Error::new(
            "samples",
            format!(
                "the sample matrix is {}×{}; need at least one run and one time",
                samples.nrows(),
                samples.ncols()
            ),
        ));
    }
    if let Some(pos) = samples.iter().position(|v| !v.is_finite()) {
        let (i, t) = (pos % samples.nrows(), pos / samples.nrows());
        return Err(Error::new(
            "samples",
            format!("value of run {i} at time index {t} is not finite"),
        ));
    }
    let src = Empirical { samples };
    histogram_over_time(&src, range_or_pooled(&src, opts.range)?, opts.bins)
}

impl PdfOptions {
    /// Checks bins, samples and range, so a study can refuse them before
    /// it spends any simulation on them.
    pub fn validate(&self) -> Result<()> {
        check_bins_and_range(self)?;
        if !(MIN_SAMPLES..=MAX_SAMPLES).contains(&self.samples) {
            return Err(Error::new(
                "samples",
                format!(
                    "{} is outside the allowed range {MIN_SAMPLES}..={MAX_SAMPLES}",
                    self.samples
                ),
            ));
        }
        Ok(())
    }
}

fn check_coefficients(basis: &PceBasis, coef: &DMatrix<f64>) -> Result<()> {
    if coef.nrows() != basis.size() || coef.ncols() == 0 {
        return Err(Error::new(
            "coefficients",
            format!(
                "coefficients are {}×{} but the basis has {} terms (and at least one time is needed)",
                coef.nrows(),
                coef.ncols(),
                basis.size()
            ),
        ));
    }
    if coef.iter().any(|c| !c.is_finite()) {
        return Err(Error::new("coefficients", "a coefficient is not finite"));
    }
    Ok(())
}

fn check_bins_and_range(opts: &PdfOptions) -> Result<()> {
    if !(1..=MAX_BINS).contains(&opts.bins) {
        return Err(Error::new(
            "bins",
            format!("{} is outside the allowed range 1..={MAX_BINS}", opts.bins),
        ));
    }
    if let Some((lo, hi)) = opts.range {
        let width = hi - lo;
        // The sub-bucket scale (≤ 4096 / width) must be finite too.
        if !(lo.is_finite() && hi.is_finite() && lo < hi && width.is_finite() && (4096.0 / width).is_finite())
        {
            return Err(Error::new(
                "range",
                format!("[{lo}, {hi}] must be finite with lo < hi"),
            ));
        }
    }
    Ok(())
}

/// Where sample values come from, a chunk of times at a time. Shared by
/// worker threads, so filling needs only `&self` plus per-worker scratch.
trait ColumnSource: Sync {
    type Scratch: Send;
    fn scratch(&self) -> Self::Scratch;
    fn n_samples(&self) -> usize;
    fn n_times(&self) -> usize;
    /// Values of the first `rows` samples at times t0..t0+tc into `out`,
    /// column-major rows × tc (one contiguous column per time). With rows =
    /// n_samples, all samples in an order of the source's choosing.
    fn fill(&self, t0: usize, tc: usize, rows: usize, out: &mut [f64], scratch: &mut Self::Scratch);
    /// Values per chunk buffer.
    fn chunk_values(&self) -> usize {
        CHUNK_VALUES
    }
}

struct Empirical<'a> {
    samples: &'a DMatrix<f64>,
}

impl ColumnSource for Empirical<'_> {
    type Scratch = ();

    fn scratch(&self) {}

    fn n_samples(&self) -> usize {
        self.samples.nrows()
    }

    fn n_times(&self) -> usize {
        self.samples.ncols()
    }

    fn fill(&self, t0: usize, tc: usize, rows: usize, out: &mut [f64], _: &mut ()) {
        let n = self.samples.nrows();
        let all = self.samples.as_slice(); // column-major
        for (k, col) in out.chunks_exact_mut(rows).take(tc).enumerate() {
            let t = t0 + k;
            col.copy_from_slice(&all[t * n..t * n + rows]);
        }
    }
}

/// Runs `f` on every time chunk (given by its first time) and returns, per
/// worker, its state and its results in chunk order. Natively with the
/// `parallel` feature the chunks are cut into one contiguous piece per core
/// (so at most that many buffers exist); otherwise (wasm) one piece. The
/// results do not depend on the split.
#[cfg(all(feature = "parallel", not(target_arch = "wasm32")))]
fn run_pieces<W: Send, T: Send>(
    starts: &[usize],
    init: impl Fn() -> W + Sync,
    f: impl Fn(&mut W, usize) -> Result<T> + Sync,
) -> Result<Vec<(W, Vec<T>)>> {
    use rayon::prelude::*;
    let per = starts.len().div_ceil(rayon::current_num_threads()).max(1);
    starts
        .par_chunks(per)
        .map(|piece| run_piece(piece, &init, &f))
        .collect()
}

#[cfg(not(all(feature = "parallel", not(target_arch = "wasm32"))))]
fn run_pieces<W, T>(
    starts: &[usize],
    init: impl Fn() -> W,
    f: impl Fn(&mut W, usize) -> Result<T>,
) -> Result<Vec<(W, Vec<T>)>> {
    Ok(vec![run_piece(starts, &init, &f)?])
}

fn run_piece<W, T>(
    piece: &[usize],
    init: &impl Fn() -> W,
    f: &impl Fn(&mut W, usize) -> Result<T>,
) -> Result<(W, Vec<T>)> {
    let mut w = init();
    let results = piece
        .iter()
        .map(|&t0| f(&mut w, t0))
        .collect::<Result<Vec<T>>>()?;
    Ok((w, results))
}

/// The per-time results of one chunk of times.
struct ChunkStats {
    density: Vec<Vec<f64>>,
    quantiles: Vec<[f64; 3]>,
    clipped: usize,
}

fn histogram_over_time<S: ColumnSource>(src: &S, (lo, hi): (f64, f64), bins: usize) -> Result<PdfOverTime> {
    let (n, t_len) = (src.n_samples(), src.n_times());
    let tc_max = (src.chunk_values() / n).clamp(1, t_len);
    let starts: Vec<usize> = (0..t_len).step_by(tc_max).collect();
    let init = || {
        let stats = ColumnStats::new(n, lo, hi, bins, [0.05, 0.5, 0.95]);
        (vec![0.0; n * tc_max], src.scratch(), stats)
    };
    let pieces = run_pieces(&starts, init, |(buf, scratch, stats), t0| -> Result<ChunkStats> {
        let tc = tc_max.min(t_len - t0);
        let chunk = &mut buf[..n * tc];
        src.fill(t0, tc, n, chunk, scratch);
        let mut out = ChunkStats {
            density: Vec::with_capacity(tc),
            quantiles: Vec::with_capacity(tc),
            clipped: 0,
        };
        for col in chunk.chunks_exact(n) {
            let mut density = vec![0.0; bins];
            let r = stats.eval(col, &mut density);
            if !r.finite {
                return Err(non_finite_samples());
            }
            out.clipped += r.outside;
            out.density.push(density);
            out.quantiles.push(r.quantiles);
        }
        Ok(out)
    })?;
    let mut out = PdfOverTime {
        edges: (0..=bins)
            .map(|b| {
                if b == bins {
                    hi
                } else {
                    lo + (hi - lo) * b as f64 / bins as f64
                }
            })
            .collect(),
        density: Vec::with_capacity(t_len),
        clipped: 0,
        p05: Vec::with_capacity(t_len),
        p50: Vec::with_capacity(t_len),
        p95: Vec::with_capacity(t_len),
        samples_total: n * t_len,
    };
    for chunk in pieces.into_iter().flat_map(|(_, chunks)| chunks) {
        out.clipped += chunk.clipped;
        out.density.extend(chunk.density);
        for [q05, q50, q95] in chunk.quantiles {
            out.p05.push(q05);
            out.p50.push(q50);
            out.p95.push(q95);
        }
    }
    Ok(out)
}

fn non_finite_samples() -> Error {
    Error::new(
        "coefficients",
        "the surrogate overflowed: a sampled value is not finite",
    )
}

/// The given range, or else the pooled one.
fn range_or_pooled<S: ColumnSource>(src: &S, range: Option<(f64, f64)>) -> Result<(f64, f64)> {
    match range {
        Some(r) => Ok(r),
        None => pooled_range(src),
    }
}

/// The pooled RANGE_QUANTILES over all times, exact, widened if degenerate.
fn pooled_range<S: ColumnSource>(src: &S) -> Result<(f64, f64)> {
    let (n, t_len) = (src.n_samples(), src.n_times());
    let rows = n.min((POOL_VALUES / t_len).max(1));
    let m = rows * t_len;
    let pos = |q: f64| {
        let h = (m - 1) as f64 * q;
        let i = (h.floor() as usize).min(m - 1);
        (i, h - i as f64)
    };
    let (i_lo, f_lo) = pos(RANGE_QUANTILES.0);
    let (i_hi, f_hi) = pos(RANGE_QUANTILES.1);
    // Order statistics i_lo, i_lo+1 from the bottom; i_hi, i_hi+1 from the
    // top (kept negated, as the smallest of −x).
    let (k_lo, k_hi) = ((i_lo + 2).min(m), m - i_hi);
    let tc_max = (src.chunk_values() / rows).clamp(1, t_len);
    let (low, high) = scan_tails(src, tc_max, rows, (k_lo, k_hi))?;
    let order_stat = |i: usize| if i < low.len() { low[i] } else { -high[m - 1 - i] };
    let interp = |i: usize, f: f64| {
        let a = order_stat(i);
        if i + 1 < m && f > 0.0 {
            a + f * (order_stat(i + 1) - a)
        } else {
            a
        }
    };
    let (lo, hi) = (interp(i_lo, f_lo), interp(i_hi, f_hi));
    // Pass 1 does not test every value (pass 2 does); an infinite tail
    // shows here.
    if !(lo.is_finite() && hi.is_finite() && (hi - lo).is_finite()) {
        return Err(non_finite_samples());
    }
    Ok(widen_if_degenerate(lo, hi))
}

/// The k_lo smallest and the k_hi largest (negated) values of the first
/// `rows` samples over all times, each ascending.
fn scan_tails<S: ColumnSource>(
    src: &S,
    tc_max: usize,
    rows: usize,
    (k_lo, k_hi): (usize, usize),
) -> Result<(Vec<f64>, Vec<f64>)> {
    let t_len = src.n_times();
    // Chunks in a scrambled order (a golden-ratio stride): a keeper's
    // cutoff then sees the whole run early and tightens to the pooled tail
    // after a few chunks, whatever the output does over time (a drift would
    // otherwise make every new chunk a candidate). Exactness does not
    // depend on the order.
    let chunks = t_len.div_ceil(tc_max);
    let step = coprime_stride(chunks);
    let starts: Vec<usize> = (0..chunks).map(|j| (j * step % chunks) * tc_max).collect();
    // One keeper pair per worker; partial tails merge exactly (the k
    // smallest of a union are among the k smallest of each part).
    let init = || {
        (
            vec![0.0; rows * tc_max],
            src.scratch(),
            Tails {
                low: Smallest::new(k_lo),
                high: Smallest::new(k_hi),
            },
        )
    };
    let pieces = run_pieces(&starts, init, |(buf, scratch, tails), t0| -> Result<()> {
        let tc = tc_max.min(t_len - t0);
        let chunk = &mut buf[..rows * tc];
        src.fill(t0, tc, rows, chunk, scratch);
        tails.offer(chunk);
        Ok(())
    })?;
    let (mut low, mut high) = (Vec::new(), Vec::new());
    for ((_, _, tails), _) in pieces {
        low.extend(tails.low.into_candidates());
        high.extend(tails.high.into_candidates());
    }
    match (k_smallest(low, k_lo), k_smallest(high, k_hi)) {
        (Some(l), Some(h)) => Ok((l, h)),
        // Only if k exceeds the number of values, which the ranks exclude.
        _ => Err(Error::new("samples", "too few values for the default range")),
    }
}

/// A stride near n/φ that is coprime to n, so j·stride mod n visits every
/// chunk once.
fn coprime_stride(n: usize) -> usize {
    fn gcd(a: usize, b: usize) -> usize {
        if b == 0 {
            a
        } else {
            gcd(b, a % b)
        }
    }
    let mut s = ((n as f64 * 0.618_033_988_75) as usize).max(1);
    while gcd(s, n) != 1 {
        s += 1;
    }
    s
}

/// A constant output (lo = hi up to round-off) still needs an interval to
/// draw: ±0.1 % of its value, or ±1e-9 around 0.
fn widen_if_degenerate(lo: f64, hi: f64) -> (f64, f64) {
    if hi - lo > 1e-12 * lo.abs().max(hi.abs()) {
        return (lo, hi);
    }
    let c = 0.5 * (lo + hi);
    let half = (1e-3 * c.abs()).max(1e-9);
    (c - half, c + half)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::uq::compare::wasserstein1;
    use crate::uq::design::{collocation_points, Scheme};
    use crate::uq::fit::Collocation;
    use crate::uq::jacobi::Jacobi;
    use crate::uq::test_support::{lcg, quantile_sorted};

    /// Skewed test values: LCG uniforms shifted and cubed.
    fn lcg_values(n: usize, seed: u64) -> Vec<f64> {
        lcg(n, seed).into_iter().map(|u| (u - 0.3).powi(3)).collect()
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn one_input_sorted_by_zeta_gives_the_results_of_the_draw_order() {
        // Polynomials that at some times run one way and at others turn
        // inside [−1, 1] (c2 large against c1), so both paths are taken.
        let basis = PceBasis::new(vec![Jacobi::new(1.0, 1.0).unwrap()], 4).unwrap();
        let t_len = 60;
        let coef = DMatrix::from_fn(5, t_len, |j, t| {
            let t = t as f64;
            [
                0.3 + 0.01 * t,
                (0.3 * t).cos(),
                0.3 * (0.2 * t).sin(),
                0.05,
                -0.02,
            ][j]
        });
        let opts = PdfOptions {
            samples: 3000,
            ..PdfOptions::default()
        };
        let got = surrogate_pdf(&basis, &coef, &opts).unwrap();
        // the same values in draw order (no column monotone), through the counting path
        let src = Surrogate::new(&basis, &coef, &opts, true);
        let mut drawn = DMatrix::zeros(opts.samples, t_len);
        drawn.gemm(1.0, src.phi.as_ref().unwrap(), &coef, 0.0);
        let want = empirical_pdf(&drawn, &opts).unwrap();
        assert_eq!(got, want);
        // and the sorted order did make some columns, not all, monotone
        let mut sorted = DMatrix::zeros(opts.samples, t_len);
        sorted.gemm(1.0, src.phi_by_zeta.as_ref().unwrap(), &coef, 0.0);
        let (lo, hi) = (got.edges[0], got.edges[opts.bins]);
        let mut stats = ColumnStats::new(opts.samples, lo, hi, opts.bins, [0.05, 0.5, 0.95]);
        let mut d = vec![0.0; opts.bins];
        for col in sorted.column_iter() {
            stats.eval(col.as_slice(), &mut d);
        }
        assert!(
            (10..t_len - 10).contains(&stats.monotone_columns),
            "{} of {t_len} columns monotone",
            stats.monotone_columns
        );
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn with_grid_one_inputs_pdf_is_that_of_the_midpoint_grid() {
        // The adaptive study states its errors of the grid's distribution
        // (uq::refine), so its PDF and quantiles must be the grid's.
        let dim = Jacobi::new(1.0, 1.0).unwrap();
        let basis = PceBasis::new(vec![dim], 3).unwrap();
        let coef = DMatrix::from_fn(4, 7, |j, t| [0.4, 0.1 * (t as f64 + 1.0), 0.03, -0.02][j]);
        let opts = PdfOptions {
            samples: 4000,
            bins: 12,
            range: Some((0.0, 0.9)),
            grid: true,
            ..PdfOptions::default()
        };
        let got = surrogate_pdf(&basis, &coef, &opts).unwrap();
        let grid: Vec<Vec<f64>> = midpoint_grid(&dim, opts.samples)
            .into_iter()
            .map(|z| vec![z])
            .collect();
        let values = basis.matrix(&grid) * &coef;
        assert_eq!(got, empirical_pdf(&values, &opts).unwrap());
        // and not the seeded random points' (which the default still uses)
        let random = surrogate_pdf(&basis, &coef, &PdfOptions { grid: false, ..opts }).unwrap();
        assert_ne!(got.density, random.density);
        // several inputs: the flag changes nothing
        let two = PceBasis::new(vec![dim, dim], 1).unwrap();
        let c2 = DMatrix::from_fn(3, 2, |j, _| [0.4, 0.1, 0.05][j]);
        assert_eq!(
            surrogate_pdf(&two, &c2, &opts).unwrap(),
            surrogate_pdf(&two, &c2, &PdfOptions { grid: false, ..opts }).unwrap()
        );
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn empirical_histogram_by_hand() {
        // 10 runs, 2 times; range [0, 1] in 4 bins.
        let s = DMatrix::from_fn(10, 2, |i, t| if t == 0 { i as f64 / 9.0 } else { 5.0 + i as f64 });
        let opts = PdfOptions {
            bins: 4,
            range: Some((0.0, 1.0)),
            ..PdfOptions::default()
        };
        let p = empirical_pdf(&s, &opts).unwrap();
        assert_eq!(p.edges, vec![0.0, 0.25, 0.5, 0.75, 1.0]);
        // 0, 1/9, 2/9 | 3/9, 4/9 | 5/9, 6/9 | 7/9, 8/9, 1
        assert_eq!(p.density[0], vec![0.3, 0.2, 0.2, 0.3]);
        // Time 1 entirely outside: all zero, 10 clipped.
        assert_eq!(p.density[1], vec![0.0; 4]);
        assert_eq!(p.clipped, 10);
        assert_eq!(p.samples_total, 20);
        assert!((p.p50[0] - 0.5).abs() < 1e-15);
        assert!((p.p50[1] - 9.5).abs() < 1e-15);
        assert!((p.p05[1] - 5.45).abs() < 1e-12);
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn default_range_is_the_pooled_quantiles() {
        // 400 runs × 900 times (more than one chunk), spiky like μ.
        let (n, t) = (400, 900);
        let v = lcg_values(n * t, 5);
        let s = DMatrix::from_fn(n, t, |i, k| {
            v[k * n + i] + if (i + k) % 300 == 0 { 7.0 } else { 0.0 }
        });
        let p = empirical_pdf(&s, &PdfOptions::default()).unwrap();
        let all: Vec<f64> = s.iter().copied().collect();
        assert_eq!(p.edges[0], quantile_sorted(&all, 0.005));
        assert_eq!(p.edges[10], quantile_sorted(&all, 0.995));
        assert!(p.edges[10] < 1.0, "the spikes must not set the range");
        let outside = all.iter().filter(|&&x| x < p.edges[0] || x > p.edges[10]).count();
        assert_eq!(p.clipped, outside);
        for col in &p.density {
            let sum: f64 = col.iter().sum();
            assert!((sum - 1.0).abs() < 1e-12);
        }
        // Constant output: a small interval around it, everything inside.
        let c = DMatrix::from_element(20, 3, 0.25);
        let p = empirical_pdf(&c, &PdfOptions::default()).unwrap();
        assert!(p.edges[0] < 0.25 && p.edges[10] > 0.25 && p.clipped == 0);
        assert!((p.edges[0] + p.edges[10] - 0.5).abs() < 1e-15);
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn refusals_name_the_field() {
        let s = DMatrix::from_element(20, 3, 1.0);
        let bad = |o: PdfOptions| empirical_pdf(&s, &o).unwrap_err().field;
        let d = PdfOptions::default();
        assert_eq!(bad(PdfOptions { bins: 0, ..d }), "bins");
        assert_eq!(bad(PdfOptions { bins: 1001, ..d }), "bins");
        assert_eq!(
            bad(PdfOptions {
                range: Some((1.0, 1.0)),
                ..d
            }),
            "range"
        );
        assert_eq!(
            bad(PdfOptions {
                range: Some((0.0, f64::INFINITY)),
                ..d
            }),
            "range"
        );
        assert_eq!(
            bad(PdfOptions {
                range: Some((f64::NAN, 1.0)),
                ..d
            }),
            "range"
        );
        assert_eq!(
            bad(PdfOptions {
                range: Some((-f64::MAX, f64::MAX)),
                ..d
            }),
            "range"
        );
        let mut s2 = s.clone();
        s2[(3, 1)] = f64::NAN;
        assert_eq!(empirical_pdf(&s2, &d).unwrap_err().field, "samples");
        let basis = PceBasis::new(vec![Jacobi::uniform()], 2).unwrap();
        let c = DMatrix::from_element(3, 4, 0.1);
        let e = |o: PdfOptions| surrogate_pdf(&basis, &c, &o).unwrap_err().field;
        assert_eq!(e(PdfOptions { samples: 9, ..d }), "samples");
        assert_eq!(
            e(PdfOptions {
                samples: 1_000_001,
                ..d
            }),
            "samples"
        );
        assert_eq!(
            surrogate_pdf(&basis, &DMatrix::zeros(2, 4), &d)
                .unwrap_err()
                .field,
            "coefficients"
        );
    }

    /// A cheap analytic model: the surrogate's PDF against a direct Monte
    /// Carlo histogram at independent points.
    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn surrogate_pdf_agrees_with_direct_monte_carlo() {
        let dims = vec![Jacobi::new(1.0, 1.0).unwrap(), Jacobi::new(2.0, 0.5).unwrap()];
        let model = |z: &[f64], t: usize| {
            let s = t as f64 / 20.0;
            (0.4 * z[0] * (1.0 + s)).exp() + s * z[1] * z[1] - 0.3 * z[0] * z[1]
        };
        let t_len = 21;
        let basis = PceBasis::new(dims.clone(), 5).unwrap();
        let pts = collocation_points(Scheme::Hammersley, &dims, 42, 5, 0).unwrap();
        let y = DMatrix::from_fn(pts.len(), t_len, |i, t| model(&pts[i], t));
        let coef = Collocation::new(basis.clone(), pts).unwrap().fit(&y).unwrap();
        let opts = PdfOptions {
            samples: 20_000,
            seed: 11,
            ..PdfOptions::default()
        };
        let sur = surrogate_pdf(&basis, &coef, &opts).unwrap();
        let mc_pts = collocation_points(Scheme::Random, &dims, 20_000, 0, 99).unwrap();
        let mc = DMatrix::from_fn(mc_pts.len(), t_len, |i, t| model(&mc_pts[i], t));
        let emp = empirical_pdf(
            &mc,
            &PdfOptions {
                range: Some((sur.edges[0], sur.edges[10])),
                ..opts
            },
        )
        .unwrap();
        for t in 0..t_len {
            let l1: f64 = sur.density[t]
                .iter()
                .zip(&emp.density[t])
                .map(|(a, b)| (a - b).abs())
                .sum();
            assert!(l1 < 0.05, "t={t}: L1 distance of histograms {l1}");
            assert!((sur.p50[t] - emp.p50[t]).abs() < 0.02);
        }
        // W1 of the surrogate's own samples (same points as Random with the
        // same seed) against the Monte Carlo values, relative to the spread.
        let sur_pts = collocation_points(Scheme::Random, &dims, 20_000, 0, 11).unwrap();
        let mut psi = vec![0.0; basis.size()];
        for t in [0, 10, 20] {
            let a: Vec<f64> = sur_pts
                .iter()
                .map(|z| {
                    basis.eval(z, &mut psi).unwrap();
                    psi.iter().zip(coef.column(t).iter()).map(|(p, c)| p * c).sum()
                })
                .collect();
            let b: Vec<f64> = (0..mc.nrows()).map(|i| mc[(i, t)]).collect();
            let spread = emp.p95[t] - emp.p05[t];
            assert!(wasserstein1(&a, &b) < 0.02 * spread, "t={t}");
            // And surrogate_pdf used exactly those samples.
            assert!((sur.p50[t] - quantile_sorted(&a, 0.5)).abs() < 1e-12);
        }
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn default_range_of_many_values_pools_the_first_samples() {
        // 3000 samples × 700 times is above POOL_VALUES: the range is the
        // pooled quantiles of the first ⌊2²⁰/700⌋ = 1497 samples, exactly.
        let dims = vec![Jacobi::uniform()];
        let basis = PceBasis::new(dims.clone(), 3).unwrap();
        let (n, t_len) = (3000, 700);
        let coef = DMatrix::from_fn(4, t_len, |j, t| ((j + 1) as f64 * (t as f64 * 0.01 + 1.0)).sin());
        let opts = PdfOptions {
            samples: n,
            seed: 5,
            ..PdfOptions::default()
        };
        let sur = surrogate_pdf(&basis, &coef, &opts).unwrap();
        let pts = collocation_points(Scheme::Random, &dims, n, 0, 5).unwrap();
        let vals = basis.matrix(&pts) * &coef;
        let rows = POOL_VALUES / t_len;
        assert!(rows < n);
        let pooled: Vec<f64> = (0..t_len)
            .flat_map(|t| (0..rows).map(move |i| (i, t)))
            .map(|(i, t)| vals[(i, t)])
            .collect();
        assert_eq!(sur.edges[0], quantile_sorted(&pooled, RANGE_QUANTILES.0));
        assert_eq!(sur.edges[10], quantile_sorted(&pooled, RANGE_QUANTILES.1));
        // The histograms still count every sample.
        let outside = vals
            .iter()
            .filter(|&&x| x < sur.edges[0] || x > sur.edges[10])
            .count();
        assert_eq!(sur.clipped, outside);
        assert_eq!(sur.samples_total, n * t_len);
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn parts_over_blocks_of_times_join_to_the_whole() {
        let dims = vec![Jacobi::new(1.0, 1.0).unwrap(), Jacobi::uniform()];
        let basis = PceBasis::new(dims, 3).unwrap();
        let t_len = 700;
        let coef = DMatrix::from_fn(basis.size(), t_len, |j, t| {
            ((j * 7 + t) as f64 * 0.013).cos() / (1 + j) as f64
        });
        let opts = PdfOptions {
            samples: 2000,
            seed: 9,
            ..PdfOptions::default()
        };
        let whole = surrogate_pdf(&basis, &coef, &opts).unwrap();
        let range = surrogate_range(&basis, &coef, &opts).unwrap();
        assert_eq!(range, (whole.edges[0], whole.edges[10]));
        let with_range = PdfOptions {
            range: Some(range),
            ..opts
        };
        // 2000 samples: chunks of 131 times, 6 of them (the last one 45).
        assert_eq!(time_blocks(&basis, &opts, t_len, 2), [(0, 393), (393, 307)]);
        assert_eq!(
            time_blocks(&basis, &opts, t_len, 4),
            [(0, 131), (131, 262), (393, 131), (524, 176)]
        );
        assert_eq!(time_blocks(&basis, &opts, t_len, 9).len(), 6);
        assert_eq!(time_blocks(&basis, &opts, 3, 2), [(0, 3)]);
        for parts in [1, 2, 3, 6] {
            let blocks = time_blocks(&basis, &opts, t_len, parts);
            let pdfs = blocks
                .iter()
                .map(|&(t0, tc)| {
                    surrogate_pdf(&basis, &coef.columns(t0, tc).into_owned(), &with_range).unwrap()
                })
                .collect();
            assert_eq!(PdfOverTime::join(pdfs).unwrap(), whole, "{parts} parts");
        }
        // Parts over different ranges do not join.
        let other = PdfOptions {
            range: Some((range.0, range.1 * 2.0)),
            ..opts
        };
        let a = surrogate_pdf(&basis, &coef.columns(0, 5).into_owned(), &with_range).unwrap();
        let b = surrogate_pdf(&basis, &coef.columns(5, 5).into_owned(), &other).unwrap();
        assert_eq!(PdfOverTime::join(vec![a, b]).unwrap_err().field, "pdf");
        assert_eq!(PdfOverTime::join(vec![]).unwrap_err().field, "pdf");
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn uncached_basis_path_matches_cached() {
        // N·S above the cache limit forces the blockwise path; compare with
        // the same samples pushed through empirical_pdf.
        let dims = vec![Jacobi::uniform(); 3];
        let basis = PceBasis::new(dims.clone(), 8).unwrap(); // S = 165
        let n = PHI_CACHE_ENTRIES / 165 + 7;
        let coef = DMatrix::from_fn(165, 3, |j, t| 1.0 / (1.0 + j as f64 + t as f64));
        let opts = PdfOptions {
            samples: n,
            seed: 3,
            ..PdfOptions::default()
        };
        let sur = surrogate_pdf(&basis, &coef, &opts).unwrap();
        let pts = collocation_points(Scheme::Random, &dims, n, 0, 3).unwrap();
        let phi = basis.matrix(&pts);
        let vals = &phi * &coef;
        let emp = empirical_pdf(&vals, &opts).unwrap();
        assert_eq!(sur.clipped, emp.clipped);
        for t in 0..3 {
            assert!((sur.p50[t] - emp.p50[t]).abs() < 1e-12);
            assert_eq!(sur.density[t].len(), 10);
        }
        assert!((sur.edges[0] - emp.edges[0]).abs() < 1e-12);
    }
}
