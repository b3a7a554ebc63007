//! Columns that arrive sorted: a 1-D surrogate's samples are taken in
//! ascending ζ (see `pdf::Surrogate`), so at most times the surrogate's
//! values run one way and the column is already in order. Then the order
//! statistics are read off by position and each bin edge is found by a
//! binary search on the slots: no pass over the values is left but the one test
//! that finds the column monotone. That test stops at the first value out
//! of line, so a column in no order (more inputs, or a time where the
//! polynomial turns) costs a few comparisons before the general path.
//!
//! Same slots and same order statistics as the counting path: the same
//! results, bit for bit (tested against it on shuffled copies).

use super::{is_finite_fast, quantile_between, ColumnResult, ColumnStats};

/// Values per block of the monotonicity test between two early-exit checks.
const BLOCK: usize = 64;

#[derive(Clone, Copy, PartialEq, Debug)]
enum Run {
    /// Every value ≥ the one before (a constant column too).
    Up,
    /// Every value ≤ the one before.
    Down,
}

/// Which way `col` runs, or `None` if it is in neither order or holds NaN
/// (a NaN fails every comparison).
fn direction(col: &[f64]) -> Option<Run> {
    let n = col.len();
    // the first strict change decides the direction
    let mut k = 1;
    while k < n && col[k] == col[k - 1] {
        k += 1;
    }
    if k >= n {
        return Some(Run::Up);
    }
    let run = if col[k] > col[k - 1] {
        Run::Up
    } else if col[k] < col[k - 1] {
        Run::Down
    } else {
        return None;
    };
    let rest = &col[k - 1..];
    let in_order = |w: &[f64]| match run {
        // `&` over the block, not `all`: no branch per value
        Run::Up => w.windows(2).fold(true, |ok, p| ok & (p[1] >= p[0])),
        Run::Down => w.windows(2).fold(true, |ok, p| ok & (p[1] <= p[0])),
    };
    // blocks overlap by one value so that every adjacent pair is tested
    let mut start = 0;
    while start + 1 < rest.len() {
        let end = (start + BLOCK + 1).min(rest.len());
        if !in_order(&rest[start..end]) {
            return None;
        }
        start = end - 1;
    }
    Some(run)
}

impl ColumnStats {
    /// The column's results if it is monotone, finite, and none of the
    /// wanted order statistics is a zero (whose sign a sort by total order
    /// decides: −0 before +0, which position alone does not tell).
    pub(super) fn eval_monotone(&mut self, col: &[f64], density: &mut [f64]) -> Option<ColumnResult> {
        let run = direction(col)?;
        let n = col.len();
        // the k-th smallest value
        let at = |k: usize| match run {
            Run::Up => col[k],
            Run::Down => col[n - 1 - k],
        };
        // a monotone column holds no NaN; an infinity would be at one end
        if !(is_finite_fast(at(0)) && is_finite_fast(at(n - 1))) {
            return None;
        }
        if self.ranks.iter().any(|&r| at(r) == 0.0) {
            return None;
        }
        let quantiles = self
            .lower
            .map(|(i, f)| quantile_between(at(i), || at(i + 1), f, i + 1 < n));
        // values whose slot is below s (slots follow the values' order)
        let map = self.slot_map();
        let count_below = |s: u32| match run {
            Run::Up => col.partition_point(|&x| map.slot(x) < s),
            Run::Down => n - col.partition_point(|&x| map.slot(x) >= s),
        };
        let top = self.subs as u32 + 1;
        let outside = count_below(1) + (n - count_below(top));
        let inside = n - outside;
        let mut edge = count_below(1);
        for (b, d) in density.iter_mut().enumerate() {
            let next = count_below((1 + (b + 1) * self.per_bin) as u32);
            // as in eval: count / inside, a division per bin
            *d = if inside == 0 {
                0.0
            } else {
                (next - edge) as f64 / inside as f64
            };
            edge = next;
        }
        self.monotone_columns += 1;
        Some(ColumnResult {
            outside,
            finite: true,
            quantiles,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::uq::test_support::{lcg, quantile_sorted};

    /// The column's results, and whether the monotone path gave them.
    fn eval(col: &[f64], lo: f64, hi: f64, bins: usize) -> ((Vec<f64>, usize, [f64; 3]), bool) {
        let mut cs = ColumnStats::new(col.len(), lo, hi, bins, [0.05, 0.5, 0.95]);
        let mut d = vec![0.0; bins];
        let r = cs.eval(col, &mut d);
        assert!(r.finite);
        ((d, r.outside, r.quantiles), cs.monotone_columns == 1)
    }

    /// A copy in no order (a fixed permutation), which the general path takes.
    fn shuffled(col: &[f64]) -> Vec<f64> {
        let keys = lcg(col.len(), 77);
        let mut idx: Vec<usize> = (0..col.len()).collect();
        idx.sort_by(|&a, &b| keys[a].total_cmp(&keys[b]));
        idx.iter().map(|&i| col[i]).collect()
    }

    fn agrees(col: &[f64], lo: f64, hi: f64, bins: usize) {
        let (fast, took) = eval(col, lo, hi, bins);
        assert!(took, "a monotone column should take the monotone path");
        let mixed = shuffled(col);
        let (general, took) = eval(&mixed, lo, hi, bins);
        assert!(!took, "a shuffled column should take the general path");
        assert_eq!(fast, general, "n={} lo={lo} hi={hi} bins={bins}", col.len());
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn monotone_columns_agree_with_the_counting_path() {
        let (lo, hi) = (0.1, 0.9);
        for n in [65usize, 100, 1001, 5000] {
            let mut up = lcg(n, n as u64);
            up.sort_by(f64::total_cmp);
            let down: Vec<f64> = up.iter().rev().copied().collect();
            // values on and next to every sub-bucket edge, where rounding decides
            let mut edges: Vec<f64> = (0..n)
                .map(|k| {
                    let e = lo + (hi - lo) * (k % 1025) as f64 / 1024.0;
                    f64::from_bits(e.to_bits() - 1 + (k as u64 / 1025) % 3)
                })
                .collect();
            edges.sort_by(f64::total_cmp);
            // ties, and most values in one place with a tail
            let ties: Vec<f64> = up.iter().map(|x| (x * 5.0).floor() * 0.2 + 0.05).collect();
            let tail: Vec<f64> = up
                .iter()
                .map(|x| if *x < 0.9 { 0.3 + x * 1e-9 } else { 7.0 * x })
                .collect();
            for col in [&up, &down, &edges, &ties, &tail] {
                agrees(col, lo, hi, 10);
                agrees(col, lo, hi, 1000);
                agrees(col, 5.0, 6.0, 3); // everything below
                agrees(col, -2.0, -1.0, 3); // everything above
            }
            // (a constant column is monotone in any order: the parent's
            // tests check it against a sort and direct bin arithmetic)
        }
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn columns_out_of_order_or_unsafe_take_the_general_path() {
        let mut v = lcg(1000, 3);
        v.sort_by(f64::total_cmp);
        // one pair out of order, in the last block
        let mut late = v.clone();
        late.swap(997, 998);
        assert_eq!(direction(&late), None);
        // a NaN anywhere, an infinity at an end
        let mut nan = v.clone();
        nan[500] = f64::NAN;
        assert_eq!(direction(&nan), None);
        let mut inf = v.clone();
        inf[999] = f64::INFINITY;
        let mut cs = ColumnStats::new(1000, 0.0, 1.0, 10, [0.05, 0.5, 0.95]);
        let mut d = vec![0.0; 10];
        assert!(!cs.eval(&inf, &mut d).finite);
        assert_eq!(cs.monotone_columns, 0);
        // a zero order statistic: −0 and +0 tie, and the sort puts −0 first
        let zeros: Vec<f64> = (0..1000).map(|k| if k < 500 { 0.0 } else { -0.0 }).collect();
        assert_eq!(direction(&zeros), Some(Run::Up));
        let r = cs.eval(&zeros, &mut d);
        assert_eq!(cs.monotone_columns, 0);
        for (q, p) in r.quantiles.iter().zip([0.05, 0.5, 0.95]) {
            assert_eq!(q.to_bits(), quantile_sorted(&zeros, p).to_bits(), "q={p}");
        }
        assert_eq!(direction(&[1.0, 1.0, 0.5, 0.5, 0.0]), Some(Run::Down));
    }
}
