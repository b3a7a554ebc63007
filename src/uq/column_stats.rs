//! Per-time statistics of the PDF over time, fast enough for ~2000 sample
//! times × thousands of samples, where every instruction per value counts:
//! the work per value is kept to one counting pass and one cheap gathering
//! pass.
//!
//! - [`ColumnStats`]: one time's histogram over [lo, hi] *and* its 5/50/95 %
//!   quantiles. Values are counted into fine sub-buckets nested in the
//!   histogram bins (plus "below" and "above"); bin counts are sums of
//!   sub-bucket counts, and each wanted order statistic is selected among
//!   the few values of the sub-bucket that holds its rank.
//! - [`Smallest`]: the k smallest of a stream, for the pooled tails that set
//!   the default range.
//!
//! A column already in order (most times of a 1-D surrogate, whose samples
//! come sorted by ζ) skips the counting: see `monotone`.
//!
//! Quantiles are exact: the same doubles a full sort gives.

mod monotone;

/// Sub-buckets across the histogram range (bins × per-bin, ≤ this).
const SUB_BUCKETS: usize = 1024;
/// Independent counter arrays: consecutive values that land in the same
/// sub-bucket would otherwise serialise on one counter's store-to-load latency.
const LANES: usize = 2; // the counting loop below is written for two
const NO_LIST: u8 = u8::MAX;
/// Columns up to this many values skip the sub-bucket counts: clearing and
/// summing the ~2000 counters would cost more than the values themselves
/// (the page's provisional heatmap has one value per run, Q + 1 of them),
/// so bins are counted directly from the slots and the quantiles read off
/// a sorted copy. Same slots, same order statistics: the same results.
const DIRECT_MAX: usize = 64;

pub(crate) struct ColumnStats {
    n: usize,
    lo: f64,
    hi: f64,
    bins: usize,
    per_bin: usize,
    /// Sub-buckets inside [lo, hi]; slots are 0 = below, 1..=subs, subs+1 = above.
    subs: usize,
    /// subs/(hi − lo): sub-bucket k covers [lo + k/scale, lo + (k+1)/scale),
    /// edges resolved to round-off; the last one also holds hi itself.
    scale: f64,
    /// Slot of "above", as f64.
    top: f64,
    /// Per quantile: lower order statistic's rank, interpolation fraction.
    lower: [(usize, f64); 3],
    /// Distinct ranks needed (each lower rank and its successor), ascending.
    ranks: Vec<usize>,
    counts: Vec<u32>,
    slots: Vec<u32>,
    /// Per slot: which gather list collects it. 2¹⁶ entries, indexed by a
    /// u16, so the gathering loop needs no bounds check (slots < 2¹⁶).
    list_of_slot: Box<[u8; 1 << 16]>,
    lists: Vec<Vec<f64>>,
    found: Vec<f64>,
    /// n ≤ DIRECT_MAX: bins from slots, quantiles from `sorted`.
    direct: bool,
    sorted: Vec<f64>,
    /// Columns the monotone path took (see `monotone`).
    pub(crate) monotone_columns: usize,
}

/// The slot of a value: 0 below lo, 1..=subs the sub-buckets of [lo, hi],
/// subs + 1 above hi. Monotone non-decreasing in x, so slot order is value
/// order; every path that counts uses this one function.
#[derive(Clone, Copy)]
struct SlotMap {
    lo: f64,
    hi: f64,
    scale: f64,
    subs: f64,
    top: f64,
}

impl SlotMap {
    #[inline(always)]
    fn slot(&self, x: f64) -> u32 {
        // Selects, not branches or f64::min/max: they vectorise. g + 1
        // shifts "below lo" to (−∞, 1) so that truncation after clamping to
        // [0, subs + 1] yields 0 = below, 1..=subs = sub-buckets, subs + 1 =
        // above. For x in [lo, hi], g ∈ [1, subs]; x = hi and round-up land
        // in the last sub-bucket; NaN ends at subs.
        let g = (x - self.lo) * self.scale + 1.0;
        let g = if g < self.subs { g } else { self.subs };
        let g = if x < self.lo { 0.0 } else { g };
        let g = if x > self.hi { self.top } else { g };
        // SAFETY: every path above leaves g in [0, subs + 1] and not NaN
        // (NaN x fails `g < subs`, ±∞ x are caught by the range tests),
        // and subs + 1 < 2³¹, so the truncation is representable in i32
        // (i32, not u32: SSE2 converts doubles to i32 in one instruction).
        unsafe { g.to_int_unchecked::<i32>() as u32 }
    }
}

pub(crate) struct ColumnResult {
    /// Values outside [lo, hi].
    pub(crate) outside: usize,
    /// False if a value is NaN or infinite (the other fields are then void).
    pub(crate) finite: bool,
    pub(crate) quantiles: [f64; 3],
}

impl ColumnStats {
    /// Columns of `n` ≥ 1 values, `bins` ≥ 1 bins over lo < hi (finite, with
    /// SUB_BUCKETS / (hi − lo) finite), quantiles `qs` (type 7).
    pub(crate) fn new(n: usize, lo: f64, hi: f64, bins: usize, qs: [f64; 3]) -> Self {
        assert!(n > 0 && bins > 0 && lo < hi, "checked by the callers");
        let lower = qs.map(|q| {
            let h = (n - 1) as f64 * q;
            let i = (h.floor() as usize).min(n - 1);
            (i, h - i as f64)
        });
        let mut ranks: Vec<usize> = lower.iter().flat_map(|&(i, _)| [i, (i + 1).min(n - 1)]).collect();
        ranks.sort_unstable();
        ranks.dedup();
        let per_bin = (SUB_BUCKETS / bins).max(1);
        let subs = bins * per_bin; // ≤ max(SUB_BUCKETS, MAX_BINS) < 2¹⁶ − 2
        ColumnStats {
            n,
            lo,
            hi,
            bins,
            per_bin,
            subs,
            scale: subs as f64 / (hi - lo),
            top: (subs + 1) as f64,
            lower,
            counts: vec![0; LANES * (subs + 2)],
            slots: vec![0; n],
            list_of_slot: Box::new([NO_LIST; 1 << 16]),
            lists: vec![Vec::new(); ranks.len()],
            found: vec![0.0; ranks.len()],
            ranks,
            direct: n <= DIRECT_MAX,
            sorted: Vec::with_capacity(n.min(DIRECT_MAX)),
            monotone_columns: 0,
        }
    }

    fn slot_map(&self) -> SlotMap {
        SlotMap {
            lo: self.lo,
            hi: self.hi,
            scale: self.scale,
            subs: self.subs as f64,
            top: self.top,
        }
    }

    /// Histogram shares of `col` (length n) into `density` (length bins,
    /// each the share of the in-range values; all 0 if none is in range),
    /// and its quantiles over all values.
    #[inline(never)] // one call per column; keeps profiles readable
    pub(crate) fn eval(&mut self, col: &[f64], density: &mut [f64]) -> ColumnResult {
        debug_assert_eq!(col.len(), self.n);
        debug_assert_eq!(density.len(), self.bins);
        if !self.direct {
            if let Some(r) = self.eval_monotone(col, density) {
                return r;
            }
        }
        let w = self.subs + 2;
        // Pass 1, vectorisable: every value's slot (see SlotMap).
        let map = self.slot_map();
        let mut finite = true;
        for (s, &x) in self.slots.iter_mut().zip(col) {
            finite &= is_finite_fast(x);
            *s = map.slot(x);
        }
        if !finite {
            return ColumnResult {
                outside: 0,
                finite,
                quantiles: [f64::NAN; 3],
            };
        }
        if self.direct {
            return self.eval_direct(col, density);
        }
        // Pass 2: counts, in LANES independent arrays.
        self.counts.fill(0);
        {
            let (c0, c1) = self.counts.split_at_mut(w);
            let mut pairs = self.slots.chunks_exact(LANES);
            for p in &mut pairs {
                c0[p[0] as usize] += 1;
                c1[p[1] as usize] += 1;
            }
            for &s in pairs.remainder() {
                c0[s as usize] += 1;
            }
        }
        let (total, lanes) = self.counts.split_at_mut(w);
        for lane in lanes.chunks_exact(w) {
            for (t, c) in total.iter_mut().zip(lane) {
                *t += c;
            }
        }
        let outside = (total[0] + total[w - 1]) as usize;
        let inside = self.n - outside;
        for (b, d) in density.iter_mut().enumerate() {
            let first = 1 + b * self.per_bin;
            let c: u32 = total[first..first + self.per_bin].iter().sum();
            // Division per bin, not a multiply by 1/inside: shares like 3/10
            // come out as exactly the doubles one expects.
            *d = if inside == 0 {
                0.0
            } else {
                c as f64 / inside as f64
            };
        }
        let quantiles = self.quantiles(col);
        ColumnResult {
            outside,
            finite,
            quantiles,
        }
    }

    /// A short column (see DIRECT_MAX), after pass 1 set its slots.
    fn eval_direct(&mut self, col: &[f64], density: &mut [f64]) -> ColumnResult {
        let top = self.subs as u32 + 1;
        density.fill(0.0);
        let mut outside = 0;
        for &s in &self.slots {
            if s == 0 || s == top {
                outside += 1;
            } else {
                density[(s as usize - 1) / self.per_bin] += 1.0;
            }
        }
        let inside = self.n - outside;
        for d in density.iter_mut() {
            // as in eval: count / inside, a division per bin
            *d = if inside == 0 { 0.0 } else { *d / inside as f64 };
        }
        self.sorted.clear();
        self.sorted.extend_from_slice(col);
        self.sorted.sort_unstable_by(f64::total_cmp);
        let sorted = &self.sorted;
        let quantiles = self.lower.map(|(i, f)| interpolate(sorted, i, f));
        ColumnResult {
            outside,
            finite: true,
            quantiles,
        }
    }

    /// Needs `counts[..w]` (merged) and `slots` of the column just counted.
    #[inline(never)]
    fn quantiles(&mut self, col: &[f64]) -> [f64; 3] {
        let w = self.subs + 2;
        // Each wanted rank's slot and its rank inside that slot.
        let mut at = [(0usize, 0usize); 6];
        let (mut cum, mut r) = (0usize, 0usize);
        for (s, &c) in self.counts[..w].iter().enumerate() {
            let c = c as usize;
            while r < self.ranks.len() && self.ranks[r] < cum + c {
                at[r] = (s, self.ranks[r] - cum);
                r += 1;
            }
            if r == self.ranks.len() {
                break;
            }
            cum += c;
        }
        let wanted = &at[..self.ranks.len()];
        let mut n_lists = 0usize;
        for &(s, _) in wanted {
            if self.list_of_slot[s] == NO_LIST {
                self.list_of_slot[s] = n_lists as u8;
                self.lists[n_lists].clear();
                n_lists += 1;
            }
        }
        for (x, &s) in col.iter().zip(&self.slots) {
            let l = self.list_of_slot[s as u16 as usize];
            if l != NO_LIST {
                self.lists[l as usize].push(*x);
            }
        }
        for (r, &(s, within)) in wanted.iter().enumerate() {
            let list = &mut self.lists[self.list_of_slot[s] as usize];
            let (_, v, _) = list.select_nth_unstable_by(within, f64::total_cmp);
            self.found[r] = *v;
        }
        for &(s, _) in wanted {
            self.list_of_slot[s] = NO_LIST;
        }
        let value = |rank: usize| self.found[self.ranks.iter().position(|&x| x == rank).unwrap_or(0)];
        self.lower
            .map(|(i, f)| quantile_between(value(i), || value(i + 1), f, i + 1 < self.n))
    }
}

/// Type 7: the lower order statistic a, moved a fraction f towards the next
/// one when there is one.
fn quantile_between(a: f64, next: impl Fn() -> f64, f: f64, has_next: bool) -> f64 {
    if f > 0.0 && has_next {
        a + f * (next() - a)
    } else {
        a
    }
}

fn interpolate(sorted: &[f64], i: usize, f: f64) -> f64 {
    quantile_between(sorted[i], || sorted[i + 1], f, i + 1 < sorted.len())
}

/// x is neither NaN nor ±∞, as one multiplication and one comparison that
/// vectorise (x·0 is ±0 for finite x, NaN otherwise).
#[inline(always)]
pub(crate) fn is_finite_fast(x: f64) -> bool {
    x * 0.0 == 0.0
}

/// Keeps the k smallest values offered (through [`Tails::offer`]), in
/// amortised O(1) per value: a buffer of up to 2k + slack candidates, cut
/// back to the k smallest by selection whenever full; afterwards only values
/// below the current k-th are taken.
pub(crate) struct Smallest {
    k: usize,
    /// Fixed size 2k + 1024 + STRETCH; candidates are buf[..len].
    buf: Vec<f64>,
    len: usize,
    cutoff: f64,
}

/// Values offered between two compaction checks.
const STRETCH: usize = 4096;

impl Smallest {
    pub(crate) fn new(k: usize) -> Self {
        Smallest {
            k,
            buf: vec![0.0; 2 * k + 1024 + STRETCH],
            len: 0,
            cutoff: f64::INFINITY,
        }
    }

    fn compact(&mut self) {
        if self.k > 0 && self.len > self.k {
            self.buf[..self.len].select_nth_unstable_by(self.k - 1, f64::total_cmp);
            self.len = self.k;
            self.cutoff = self.buf[self.k - 1];
        }
    }

    /// The candidates left; they include the k smallest values offered.
    pub(crate) fn into_candidates(mut self) -> Vec<f64> {
        self.compact();
        self.buf.truncate(self.len);
        self.buf
    }
}

/// Both tails at once: one pass over the values feeds the k_lo smallest
/// and the k_hi largest (kept negated as the smallest of −x).
pub(crate) struct Tails {
    pub(crate) low: Smallest,
    pub(crate) high: Smallest,
}

impl Tails {
    #[inline(never)]
    pub(crate) fn offer(&mut self, xs: &[f64]) {
        let (lo_limit, hi_limit) = (2 * self.low.k + 1024, 2 * self.high.k + 1024);
        for stretch in xs.chunks(STRETCH) {
            // Plain branches: after the first few chunks candidates are rare
            // (the cutoffs sit near the pooled 0.5 % tails), so they predict
            // well, and unlike branch-free "write always, advance if kept"
            // they chain no latency from one value to the next. Each buffer
            // has room for a whole stretch beyond its limit, and len < limit
            // on entry: no reallocation in here.
            let (c_lo, c_hi) = (self.low.cutoff, -self.high.cutoff);
            let (mut n_lo, mut n_hi) = (self.low.len, self.high.len);
            let mut keep = |x: f64| {
                if x < c_lo {
                    self.low.buf[n_lo] = x;
                    n_lo += 1;
                }
                if x > c_hi {
                    self.high.buf[n_hi] = -x;
                    n_hi += 1;
                }
            };
            // Once the cutoffs have tightened nearly every group of four
            // holds no candidate; one combined test (which vectorises) says so.
            let mut quads = stretch.chunks_exact(4);
            for q in &mut quads {
                let below = (q[0] < c_lo) | (q[1] < c_lo) | (q[2] < c_lo) | (q[3] < c_lo);
                let above = (q[0] > c_hi) | (q[1] > c_hi) | (q[2] > c_hi) | (q[3] > c_hi);
                if below | above {
                    q.iter().for_each(|&x| keep(x));
                }
            }
            quads.remainder().iter().for_each(|&x| keep(x));
            self.low.len = n_lo;
            self.high.len = n_hi;
            if n_lo >= lo_limit {
                self.low.compact();
            }
            if n_hi >= hi_limit {
                self.high.compact();
            }
        }
    }
}

/// The k smallest of the union of several keepers' candidates, ascending
/// (exact: the k smallest of a union are among the k smallest of each
/// part), or `None` if fewer than k values were offered at all.
pub(crate) fn k_smallest(mut candidates: Vec<f64>, k: usize) -> Option<Vec<f64>> {
    if candidates.len() < k {
        return None;
    }
    if k > 0 && candidates.len() > k {
        candidates.select_nth_unstable_by(k - 1, f64::total_cmp);
        candidates.truncate(k);
    }
    candidates.sort_unstable_by(f64::total_cmp);
    Some(candidates)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::uq::test_support::{lcg, quantile_sorted};

    /// Histogram by direct bin arithmetic and quantiles by sorting, against
    /// ColumnStats, for one column and one range.
    fn check(v: &[f64], lo: f64, hi: f64, bins: usize) {
        let mut cs = ColumnStats::new(v.len(), lo, hi, bins, [0.05, 0.5, 0.95]);
        let mut d = vec![0.0; bins];
        let r = cs.eval(v, &mut d);
        assert!(r.finite);
        for (g, q) in r.quantiles.iter().zip([0.05, 0.5, 0.95]) {
            assert_eq!(*g, quantile_sorted(v, q), "n={} q={q}", v.len());
        }
        let inside: Vec<f64> = v.iter().copied().filter(|x| (lo..=hi).contains(x)).collect();
        assert_eq!(r.outside, v.len() - inside.len());
        let mut want = vec![0usize; bins];
        for x in &inside {
            // Away from edges (the test data avoid them) any rounding agrees.
            want[(((x - lo) / (hi - lo) * bins as f64) as usize).min(bins - 1)] += 1;
        }
        for (got, c) in d.iter().zip(&want) {
            let share = if inside.is_empty() {
                0.0
            } else {
                *c as f64 / inside.len() as f64
            };
            assert_eq!(
                *got,
                share,
                "n={} lo={lo} hi={hi} bins={bins} d={d:?} want={want:?}",
                v.len()
            );
        }
        // Reusing the scratch must not leak state between columns.
        let mut d2 = vec![0.0; bins];
        let r2 = cs.eval(v, &mut d2);
        assert_eq!((r.quantiles, r.outside, d), (r2.quantiles, r2.outside, d2));
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn column_stats_equal_direct_histogram_and_full_sort() {
        for n in [1usize, 2, 3, 7, 10, 11, 101, 1000, 5000] {
            let v = lcg(n, n as u64);
            check(&v, 0.0, 1.0, 10);
            check(&v, 0.2, 0.7, 7);
            check(&v, 0.2, 0.7, 1000);
            check(&v, 5.0, 6.0, 3); // everything below
                                    // Heavy tail and clusters: most values in one sub-bucket.
            let w: Vec<f64> = v
                .iter()
                .map(|x| if *x < 0.9 { 0.3 + x * 1e-9 } else { 7.0 * x })
                .collect();
            check(&w, 0.0, 1.0, 10);
            // Ties and sorted input.
            let mut t: Vec<f64> = v.iter().map(|x| (x * 5.0).floor() + 0.25).collect();
            check(&t, 0.0, 5.0, 10);
            t.sort_by(f64::total_cmp);
            check(&t, 0.0, 5.0, 10);
            check(&vec![0.25; n], 0.0, 1.0, 10);
        }
        check(&[-f64::MAX, f64::MAX, 0.1, 1.1], 0.0, 1.0, 10);
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn short_columns_counted_directly_agree_with_the_sub_buckets() {
        // values on and next to every sub-bucket edge, where rounding decides
        let (lo, hi, bins) = (0.1, 0.9, 10);
        let mut edge_values = Vec::new();
        for k in 0..=SUB_BUCKETS {
            let e = lo + (hi - lo) * k as f64 / SUB_BUCKETS as f64;
            // e > 0: the neighbouring doubles are one unit of the bits away
            edge_values.extend([
                f64::from_bits(e.to_bits() - 1),
                e,
                f64::from_bits(e.to_bits() + 1),
            ]);
        }
        edge_values.extend([lo - 1.0, hi + 1.0, lo, hi]);
        // in no order, so that without `direct` the sub-bucket counting (not
        // the monotone path) gives the other side
        let keys = lcg(edge_values.len(), 11);
        let mut order: Vec<usize> = (0..edge_values.len()).collect();
        order.sort_by(|&a, &b| keys[a].total_cmp(&keys[b]));
        let edge_values: Vec<f64> = order.iter().map(|&i| edge_values[i]).collect();
        for (c, col) in edge_values.chunks(DIRECT_MAX).enumerate() {
            let eval = |direct: bool| {
                let mut cs = ColumnStats::new(col.len(), lo, hi, bins, [0.05, 0.5, 0.95]);
                assert!(cs.direct);
                cs.direct = direct;
                let mut d = vec![0.0; bins];
                let r = cs.eval(col, &mut d);
                assert_eq!(cs.monotone_columns, 0, "chunk {c} is in order");
                (d, r.outside, r.quantiles)
            };
            assert_eq!(eval(true), eval(false), "chunk {c}");
        }
        assert!(!ColumnStats::new(DIRECT_MAX + 1, lo, hi, bins, [0.5; 3]).direct);
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn non_finite_values_are_reported() {
        let mut cs = ColumnStats::new(4, 0.0, 1.0, 2, [0.05, 0.5, 0.95]);
        let mut d = vec![0.0; 2];
        assert!(!cs.eval(&[0.1, f64::NAN, 0.3, 0.4], &mut d).finite);
        assert!(!cs.eval(&[0.1, 0.2, f64::INFINITY, 0.4], &mut d).finite);
        assert!(cs.eval(&[0.1, 0.2, 0.3, 0.4], &mut d).finite);
    }

    fn tails(k: usize, parts: &[&[f64]]) -> (Option<Vec<f64>>, Option<Vec<f64>>) {
        let (mut low, mut high) = (Vec::new(), Vec::new());
        for part in parts {
            let mut t = Tails {
                low: Smallest::new(k),
                high: Smallest::new(k),
            };
            part.chunks(777).for_each(|c| t.offer(c));
            low.extend(t.low.into_candidates());
            high.extend(t.high.into_candidates());
        }
        (k_smallest(low, k), k_smallest(high, k))
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn tails_keep_the_extremes_exactly() {
        let v = lcg(50_000, 9);
        let mut sorted = v.clone();
        sorted.sort_by(f64::total_cmp);
        let n = v.len();
        // A drift: every later value is a candidate for the upper tail.
        let drift: Vec<f64> = v.iter().enumerate().map(|(i, x)| x + i as f64 * 1e-4).collect();
        let mut drift_sorted = drift.clone();
        drift_sorted.sort_by(f64::total_cmp);
        for (v, sorted) in [(&v, &sorted), (&drift, &drift_sorted)] {
            for k in [1usize, 2, 300, 5000, 20_000] {
                let want_low = sorted[..k].to_vec();
                let want_high: Vec<f64> = sorted[n - k..].iter().rev().map(|x| -x).collect();
                let thirds: Vec<&[f64]> = v.chunks(n / 3 + 1).collect();
                for parts in [vec![&v[..]], thirds] {
                    let (l, h) = tails(k, &parts);
                    assert_eq!(l.unwrap(), want_low, "k={k}");
                    assert_eq!(h.unwrap(), want_high, "k={k}");
                }
            }
        }
        let (l, h) = tails(10, &[&v[..5]]);
        assert!(l.is_none() && h.is_none());
    }
}
