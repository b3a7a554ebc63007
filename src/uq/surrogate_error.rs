//! A surrogate's stated KS error at every time from a batch of fresh runs
//! it has not seen (docs/adaptive.md, "The error bound"): the N samples
//! behind it (one input's midpoint grid, else seeded random points), the
//! largest residual per time, and the band count of `ks_bound`, with the
//! shortcuts that spare the N × S product where the answer is known.

use super::basis::PceBasis;
use super::design::{collocation_points, midpoint_grid, Scheme};
use super::jacobi::Jacobi;
use super::ks_bound::{
    band_at_least, resolution, surrogate_error, surrogate_error_constant, surrogate_error_of_band,
    SurrogateSamples,
};
use super::surrogate::Surrogate;
use crate::error::Result;
use nalgebra::{DMatrix, DMatrixView, DMatrixViewMut};

/// Surrogate samples per time behind a surrogate's stated error: their DKW
/// term is then 0.0066, leaving room for the validation's share in 0.05.
pub const MIN_SAMPLES: usize = 50_000;
/// The same with one input, on the grid ([`surrogate_sample_points`]): its
/// certain d/(2N) is then at most 0.001 (d ≤ 20; 3e-4 for marr's d ≤ 6),
/// and every time's samples cost a fifth of [`MIN_SAMPLES`]'.
pub const GRID_SAMPLES: usize = 10_000;

/// Surrogate samples per time for `n_dims` inputs when `requested` were
/// asked for: at least [`GRID_SAMPLES`] on one input's grid, else
/// [`MIN_SAMPLES`].
pub fn surrogate_samples(n_dims: usize, requested: usize) -> usize {
    requested.max(if n_dims == 1 { GRID_SAMPLES } else { MIN_SAMPLES })
}

/// Times per block when sampling surrogates (N × 64 values at a time).
const TIME_BLOCK: usize = 64;

/// The N points behind every surrogate's stated error (and, through
/// `PdfOptions::grid`, its reported PDF and quantiles). With one input,
/// the midpoints of its probability scale: their distance
/// from the surrogate's distribution is then certain and, with a fifth of
/// the samples, still 7–20 times smaller than a random sample's, and the validation takes the whole risk
/// (`ks_bound`, "One input"). With more, seeded independent points, for
/// which no such count of level crossings holds.
pub(super) fn surrogate_sample_points(dims: &[Jacobi], samples: usize, seed: u64) -> Result<Vec<Vec<f64>>> {
    match dims {
        [dim] => Ok(midpoint_grid(dim, samples).into_iter().map(|z| vec![z]).collect()),
        _ => collocation_points(Scheme::Random, dims, samples, 0, seed),
    }
}

/// How [`surrogate_sample_points`] placed the samples of a surrogate on `basis`.
pub(super) fn samples_kind(basis: &PceBasis) -> SurrogateSamples {
    if basis.n_dims() == 1 {
        SurrogateSamples::MidpointGrid {
            degree: basis.degree(),
        }
    } else {
        SurrogateSamples::Independent
    }
}

/// The stated error of surrogate `s` at each of `times`, from the batch
/// (points `pts`, responses `y`) it has not seen. Where it is surely at
/// least `decided` (∞: nowhere), a lower bound on it, itself at least
/// `decided`, may stand in its place: the caller needs no more there
/// ([`Scratch::errors`]).
pub(super) fn surrogate_errors(
    s: &Surrogate,
    sample_points: &[Vec<f64>],
    pts: &[Vec<f64>],
    y: &DMatrix<f64>,
    times: &[usize],
    decided: f64,
) -> Vec<f64> {
    let psi_b = s.basis.matrix(pts);
    let psi_s = s.basis.matrix(sample_points);
    let reach = sample_reach(&s.basis, &psi_s);
    let kind = samples_kind(&s.basis);
    let m = pts.len();
    let block = |scratch: &mut Scratch, chunk: &[usize]| -> Vec<f64> {
        let coef = s.coef.select_columns(chunk);
        let pred = product(&psi_b, &coef);
        let eps: Vec<f64> = chunk
            .iter()
            .enumerate()
            .map(|(c, &t)| {
                (0..m)
                    .map(|i| (y[(i, t)] - pred[(i, c)]).abs())
                    .fold(0.0, f64::max)
            })
            .collect();
        // Only the times whose samples can be narrower than ε need them; at
        // the others the band is all the samples and the error is 1.
        let counted: Vec<usize> = (0..chunk.len())
            .filter(|&c| eps[c].is_finite() && !reach.wider_than(coef.column(c).as_slice(), eps[c]))
            .collect();
        let mut errs = vec![1.0; chunk.len()];
        if !counted.is_empty() {
            let sub = coef.select_columns(&counted);
            let eps: Vec<f64> = counted.iter().map(|&c| eps[c]).collect();
            let scale: Vec<f64> = sub.column_iter().map(|c| reach.scale(c.as_slice())).collect();
            let found = scratch.errors(&psi_s, &sub, &eps, &scale, m, kind, decided);
            for (&c, e) in counted.iter().zip(found) {
                errs[c] = e;
            }
        }
        errs
    };
    // A column of zeros (a time the surrogate was not fitted for, see
    // `Surrogate`, or one fitted as exactly 0) has all its N samples 0: its
    // error follows from ε alone, without the N × S product that is most
    // of the work, and is the same number.
    let fitted: Vec<usize> = times
        .iter()
        .copied()
        .filter(|&t| s.coef.column(t).iter().any(|&c| c != 0.0))
        .collect();
    let n = sample_points.len();
    let constant = |t: usize| -> f64 {
        let eps = (0..m).map(|i| y[(i, t)].abs()).fold(0.0, f64::max);
        surrogate_error_constant(0.0, n, eps, m, kind)
    };
    let chunks: Vec<&[usize]> = fitted.chunks(TIME_BLOCK).collect();
    #[cfg(all(feature = "parallel", not(target_arch = "wasm32")))]
    let errs: Vec<f64> = {
        use rayon::prelude::*;
        chunks
            .par_iter()
            .map_init(Scratch::default, |scratch, c| block(scratch, c))
            .flatten_iter()
            .collect()
    };
    #[cfg(not(all(feature = "parallel", not(target_arch = "wasm32"))))]
    let errs: Vec<f64> = {
        let mut scratch = Scratch::default();
        chunks.iter().flat_map(|c| block(&mut scratch, c)).collect()
    };
    let mut errs = fitted.iter().zip(errs).peekable();
    times
        .iter()
        .map(|&t| match errs.next_if(|(&f, _)| f == t) {
            Some((_, e)) => e,
            None => constant(t),
        })
        .collect()
}

/// `psi` × `coef` over the terms `coef` uses. A sparse surrogate keeps the
/// union of every time's terms, but neighbouring times share one path
/// (`sparse::PATH_BLOCK`), so a block of them uses far fewer (for `all`
/// about 50 of 180). The terms left out are zero in every column, so the
/// product is the same sums without their zero terms.
fn product(psi: &DMatrix<f64>, coef: &DMatrix<f64>) -> DMatrix<f64> {
    let terms = used_terms(coef);
    if terms.len() == coef.nrows() {
        psi * coef
    } else {
        psi.select_columns(&terms) * coef.select_rows(&terms)
    }
}

/// A worker's memory for the N × S products of its blocks of times, kept
/// from one block to the next: the basis columns a block uses and the
/// block's values (tens of MB for 50 000 samples, which fresh allocations
/// would map and zero again for every block).
#[derive(Default)]
struct Scratch {
    terms: Vec<f64>,
    values: Vec<f64>,
    /// The first half's values while the second half is computed.
    first: Vec<f64>,
    column: Vec<f64>,
}

impl Scratch {
    /// The stated errors of the columns of `coef` (residuals `eps`, sample
    /// scales `scale` as [`SampleReach::scale`]) from their N samples
    /// `psi` × `coef`. With `decided` ≤ 1, the samples' first half comes
    /// first: where the band of that half alone ([`band_at_least`]) makes
    /// the error at least `decided`, that lower bound is the answer and the
    /// second half is not computed. The rest get the whole computation, and
    /// every value is the sum [`product`] gives (the same terms in the same
    /// order, and at least [`SPLIT_COLUMNS`] columns in each product, as
    /// in one product of all of them), so their errors are the same bits.
    #[allow(clippy::too_many_arguments)]
    fn errors(
        &mut self,
        psi: &DMatrix<f64>,
        coef: &DMatrix<f64>,
        eps: &[f64],
        scale: &[f64],
        m: usize,
        kind: SurrogateSamples,
        decided: f64,
    ) -> Vec<f64> {
        let (n, b) = (psi.nrows(), coef.ncols());
        let terms = used_terms(coef);
        let coef = coef.select_rows(&terms);
        let all_terms = terms.len() == psi.ncols();
        if decided.is_nan() || decided > 1.0 || b <= SPLIT_COLUMNS || n < SPLIT_SAMPLES {
            self.product(psi, &coef, &terms, all_terms, 0, n);
            return (0..b)
                .map(|k| surrogate_error(&self.values[k * n..(k + 1) * n], eps[k], m, kind))
                .collect();
        }
        let half = n / 2;
        self.product(psi, &coef, &terms, all_terms, 0, half);
        let mut errs = vec![1.0; b];
        let mut open = Vec::new();
        for k in 0..b {
            let band = band_at_least(&self.values[k * half..(k + 1) * half], eps[k], n, scale[k]);
            let e = surrogate_error_of_band(band, n, m, kind);
            if e >= decided {
                errs[k] = e;
            } else {
                open.push(k);
            }
        }
        if open.is_empty() {
            return errs;
        }
        // the open columns, and decided ones up to SPLIT_COLUMNS
        let mut cols = open.clone();
        cols.extend(
            (0..b)
                .filter(|k| !open.contains(k))
                .take((SPLIT_COLUMNS + 1).saturating_sub(open.len())),
        );
        cols.sort_unstable();
        std::mem::swap(&mut self.first, &mut self.values);
        self.product(psi, &coef.select_columns(&cols), &terms, all_terms, half, n);
        let rest = n - half;
        grow(&mut self.column, n);
        for (c, &k) in cols.iter().enumerate() {
            if !open.contains(&k) {
                continue;
            }
            self.column[..half].copy_from_slice(&self.first[k * half..(k + 1) * half]);
            self.column[half..n].copy_from_slice(&self.values[c * rest..(c + 1) * rest]);
            errs[k] = surrogate_error(&self.column[..n], eps[k], m, kind);
        }
        errs
    }

    /// Rows `from..to` of `psi` at `terms` (`all_terms`: every column of
    /// `psi`, in order) × `coef` (one row per term) into `values`, column by
    /// column: [`product`]'s sums, row for row.
    fn product(
        &mut self,
        psi: &DMatrix<f64>,
        coef: &DMatrix<f64>,
        terms: &[usize],
        all_terms: bool,
        from: usize,
        to: usize,
    ) {
        let (n, rows, b, k) = (psi.nrows(), to - from, coef.ncols(), terms.len());
        grow(&mut self.values, rows * b);
        let mut out = DMatrixViewMut::from_slice(&mut self.values[..rows * b], rows, b);
        if all_terms {
            out.gemm(1.0, &psi.rows(from, rows), coef, 0.0);
        } else {
            grow(&mut self.terms, rows * k);
            for (c, &j) in terms.iter().enumerate() {
                self.terms[c * rows..(c + 1) * rows]
                    .copy_from_slice(&psi.as_slice()[j * n + from..j * n + to]);
            }
            let a = DMatrixView::from_slice(&self.terms[..rows * k], rows, k);
            out.gemm(1.0, &a, coef, 0.0);
        }
    }
}

/// Columns a split product keeps at least (nalgebra multiplies through
/// matrixmultiply above 5 of them, term by term otherwise: other roundings).
const SPLIT_COLUMNS: usize = 8;
/// Samples from which [`Scratch::errors`] looks at the first half first.
const SPLIT_SAMPLES: usize = 2048;

fn grow(buf: &mut Vec<f64>, len: usize) {
    if buf.len() < len {
        buf.resize(len, 0.0);
    }
}

/// The rows of `coef` not zero in every column.
fn used_terms(coef: &DMatrix<f64>) -> Vec<usize> {
    (0..coef.nrows())
        .filter(|&j| coef.row(j).iter().any(|&c| c != 0.0))
        .collect()
}

/// How far each basis term reaches over the surrogate's samples: max |ψ_j|
/// there, and which terms are the constant.
struct SampleReach {
    reach: Vec<f64>,
    constant: Vec<bool>,
}

fn sample_reach(basis: &PceBasis, psi: &DMatrix<f64>) -> SampleReach {
    SampleReach {
        reach: psi
            .column_iter()
            .map(|c| c.iter().fold(0.0f64, |m, v| m.max(v.abs())))
            .collect(),
        constant: basis
            .indices()
            .iter()
            .map(|a| a.iter().all(|&d| d == 0))
            .collect(),
    }
}

impl SampleReach {
    /// A bound on |value| of every sample of the surrogate with coefficients `coef`.
    fn scale(&self, coef: &[f64]) -> f64 {
        coef.iter().zip(&self.reach).map(|(c, r)| (c * r).abs()).sum()
    }

    /// Whether a residual `eps` is surely at least the span of the samples
    /// of the surrogate with coefficients `coef`, so that their widest band
    /// of width ε holds them all (`ks_bound::widest_band` = 1) and the
    /// stated error is 1, without the samples. Any two samples differ by at
    /// most 2 Σ |c_j| max|ψ_j| over the non-constant terms; the margins
    /// cover the products' rounding (relative S·2⁻⁵³, S ≤ 500) and the
    /// round-off below which `widest_band` counts values as equal.
    fn wider_than(&self, coef: &[f64], eps: f64) -> bool {
        let (mut moving, mut fixed) = (0.0, 0.0);
        for ((c, r), &k) in coef.iter().zip(&self.reach).zip(&self.constant) {
            if k {
                fixed += (c * r).abs();
            } else {
                moving += (c * r).abs();
            }
        }
        let scale = fixed + moving;
        scale.is_finite() && eps > 2.0 * moving + 1e-12 * scale && eps > resolution(scale * (1.0 + 1e-12))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::uq::surrogate::Surrogate;
    use crate::uq::test_support::ks_to;

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn one_input_samples_are_within_degree_over_2n_of_the_surrogates_distribution() {
        // Closed-form distributions of polynomials in ζ: the grid's stated
        // distance d/(2N) must hold, and be near tight (a random sample of
        // the same size would be ~1/√N = 0.03 away, and fail it).
        let n = 1000;
        let uni = Jacobi::uniform();
        let beta = Jacobi::new(1.0, 1.0).unwrap();
        type Case = (Jacobi, usize, fn(f64) -> f64, Box<dyn Fn(f64) -> f64>);
        let cases: Vec<Case> = vec![
            // g = ζ, monotone: one crossing of every level.
            (uni, 1, |z| z, Box::new(move |x: f64| uni.cdf(x))),
            (beta, 1, |z| z, Box::new(move |x: f64| beta.cdf(x))),
            // g = ζ²: two crossings, P(ζ² ≤ x) = F(√x) − F(−√x).
            (
                uni,
                2,
                |z| z * z,
                Box::new(move |x: f64| uni.cdf(x.sqrt()) - uni.cdf(-x.sqrt())),
            ),
            (
                beta,
                2,
                |z| z * z,
                Box::new(move |x: f64| beta.cdf(x.sqrt()) - beta.cdf(-x.sqrt())),
            ),
        ];
        for (k, (dim, degree, g, cdf)) in cases.into_iter().enumerate() {
            let pts = surrogate_sample_points(&[dim], n, 7).unwrap();
            let values: Vec<f64> = pts.iter().map(|p| g(p[0])).collect();
            let ks = ks_to(&values, cdf);
            let stated = degree as f64 / (2 * n) as f64;
            assert!(ks <= stated + 1e-12, "case {k}: {ks} above {stated}");
            assert!(ks >= 0.4 * stated, "case {k}: {ks}, not the midpoints?");
        }
        let basis = PceBasis::new(vec![beta], 6).unwrap();
        let kind = samples_kind(&PceBasis::subset(&basis, &[0, 1, 3]).unwrap());
        assert_eq!(kind, SurrogateSamples::MidpointGrid { degree: 3 });
        let two = PceBasis::new(vec![beta, uni], 2).unwrap();
        assert_eq!(samples_kind(&two), SurrogateSamples::Independent);
    }

    #[test]
    fn the_stated_errors_are_those_of_every_sample_where_the_shortcut_applies() {
        use crate::uq::ks_bound::widest_band;
        use crate::uq::test_support::lcg;
        // Two inputs, order 3 (10 terms); 130 times, two blocks of 64 and one
        // of 2; some terms unused in a whole block, residuals from tiny to
        // far wider than the surrogate's spread.
        let dims = vec![Jacobi::new(1.0, 1.0).unwrap(), Jacobi::new(2.0, 0.5).unwrap()];
        let basis = PceBasis::new(dims.clone(), 3).unwrap();
        let t_len = 130;
        let u = lcg(10 * t_len + 40 * t_len, 11);
        let coef = DMatrix::from_fn(10, t_len, |j, t| {
            let spread = [1e-3, 0.1, 1.0, 30.0][t % 4];
            let unused = t < 64 && (j == 4 || j == 7);
            if unused {
                0.0
            } else if j == 0 {
                5.0
            } else {
                spread * (u[j * t_len + t] - 0.5)
            }
        });
        let s = Surrogate {
            basis: basis.clone(),
            coef,
            fitted_on: 0,
        };
        let samples = collocation_points(Scheme::Random, &dims, 5000, 0, 4).unwrap();
        let pts = collocation_points(Scheme::Random, &dims, 40, 0, 9).unwrap();
        let psi_b = basis.matrix(&pts);
        let psi_s = basis.matrix(&samples);
        let y = DMatrix::from_fn(40, t_len, |i, t| {
            let g: f64 = (0..10).map(|j| psi_b[(i, j)] * s.coef[(j, t)]).sum();
            g + [1e-6, 0.05, 3.0, 100.0][(t / 4) % 4] * (u[10 * t_len + i * t_len + t] - 0.5)
        });
        let times: Vec<usize> = (0..t_len).collect();
        let got = surrogate_errors(&s, &samples, &pts, &y, &times, f64::INFINITY);
        let reach = sample_reach(&basis, &psi_s);
        let (mut short, mut counted) = (0, 0);
        for t in 0..t_len {
            let c = s.coef.column(t).into_owned();
            let pred = &psi_b * &c;
            let vals = &psi_s * &c;
            let eps = (0..40).map(|i| (y[(i, t)] - pred[i]).abs()).fold(0.0, f64::max);
            let want = surrogate_error(vals.as_slice(), eps, 40, samples_kind(&basis));
            assert_eq!(got[t], want, "time {t}");
            if reach.wider_than(c.as_slice(), eps) {
                assert_eq!(widest_band(vals.as_slice(), eps), 1.0, "time {t}");
                short += 1;
            } else {
                counted += 1;
            }
        }
        assert!(short > 10 && counted > 10, "{short} shortcut, {counted} counted");
        // Above a threshold a lower bound may stand in: never above the
        // error, never below the threshold; below it the same bits.
        let decided = 0.3;
        let fast = surrogate_errors(&s, &samples, &pts, &y, &times, decided);
        let mut bounded = 0;
        for t in 0..t_len {
            if fast[t] != got[t] {
                assert!(
                    fast[t] >= decided && fast[t] < got[t],
                    "time {t}: {} vs {}",
                    fast[t],
                    got[t]
                );
                bounded += 1;
            }
        }
        let below = got.iter().filter(|&&e| e < decided).count();
        assert!(
            bounded > 5 && below > 5,
            "{bounded} bounded, {below} below the threshold"
        );
    }
}
