//! How far a reported distribution can be from the model's: conservative
//! bounds on the Kolmogorov–Smirnov distance, at about 95 % confidence, for
//! the two sources an adaptive study reports (docs/adaptive.md).
//!
//! **Sampling.** The empirical distribution F_n of n direct runs at
//! independent input points is within the DKW bound of the model's F with
//! probability ≥ 1 − a (Dvoretzky–Kiefer–Wolfowitz with Massart's constant):
//! `sup |F_n − F| ≤ sqrt(ln(2/a) / (2n))`, 0.05 at n ≈ 738 for a = 0.05.
//!
//! **Surrogate.** Let g be the surrogate, f the model, and the reported
//! distribution F̂_g the empirical one of N surrogate samples. From m fresh
//! validation runs (not used by the fit) take ε = max_i |f(ζ_i) − g(ζ_i)|.
//! With no exceedance among m, the Clopper–Pearson upper bound on the share
//! of inputs where |f − g| > ε is p = 1 − (a/2)^{1/m} (confidence 1 − a/2).
//! Outside that share, g ≤ x − ε ⇒ f ≤ x ⇒ g ≤ x + ε, so
//! `F_g(x − ε) − p ≤ F_f(x) ≤ F_g(x + ε) + p`. The sampled F̂_g is within
//! D = sqrt(ln(4/a) / (2N)) of F_g everywhere (DKW at 1 − a/2), hence
//!
//! `sup_x |F̂_g(x) − F_f(x)| ≤ W(ε) + p + D`,  W(ε) = sup_x [F̂_g(x + ε) − F̂_g(x)],
//!
//! the largest share of the N samples in any interval of width ε, and the
//! whole holds with probability ≥ 1 − a by the union bound. W is counted in
//! buckets of width ≤ ε/16 (an interval of width ε meets at most
//! ⌊ε/w⌋ + 2 of them), which only over-counts.
//!
//! **One input: a grid, not a sample.** With one uncertain input the N
//! surrogate samples are taken at the midpoints u_i = (i − ½)/N of its
//! probability scale, ζ_i = F_ζ⁻¹(u_i) ([`SurrogateSamples::MidpointGrid`]).
//! A surrogate of degree d crosses any level x at most d times, so
//! {u : g(F_ζ⁻¹(u)) ≤ x} is a union of intervals with at most d ends inside
//! (0, 1); the midpoints in an interval miscount its length by at most half
//! a point per inner end, so sup |F̂_g − F_g| ≤ d / (2N) with certainty
//! (at most 0.001 at d = 20 and the grid's N = 10 000, 3·10⁻⁴ for marr's
//! d ≤ 6, against the DKW D = 0.0066 of 50 000 random samples). The
//! validation then takes the whole risk a: p = 1 − a^{1/m} (0.0230 at
//! m = 129, against 0.0282). The 0.012 this frees is what a time where μ
//! turns steeply with ζ needs (docs/adaptive.md, "marr's one edge").
//!
//! Two honest caveats, checked by the tests on responses with a known
//! distribution: the fresh points are a randomised quasi-random sequence
//! (each uniform, not independent, but more evenly spread than independent
//! points, which makes both bounds pessimistic in practice), and a study that
//! keeps the smallest of several such bounds per time selects among them.
//! Values closer than [`resolution`] count as equal: far below the
//! integrator's tolerance, they are round-off, not a difference of
//! distributions.

/// One minus the confidence of every stated error.
pub const RISK: f64 = 0.05;

/// DKW bound on sup |F_n − F| at confidence 1 − `risk` for n independent samples.
pub fn dkw(n: usize, risk: f64) -> f64 {
    if n == 0 {
        return 1.0;
    }
    libm::sqrt(libm::log(2.0 / risk) / (2.0 * n as f64)).min(1.0)
}

/// Clopper–Pearson upper bound, confidence 1 − `risk`, on a probability of
/// which 0 of `m` trials were hits: 1 − risk^{1/m}.
pub fn clopper_pearson_none(m: usize, risk: f64) -> f64 {
    if m == 0 {
        return 1.0;
    }
    1.0 - libm::pow(risk, 1.0 / m as f64)
}

/// The error stated for a time reported from `n` direct runs.
pub fn sampling_error(n: usize) -> f64 {
    dkw(n, RISK)
}

/// How the N surrogate samples behind a stated error were placed, which
/// sets how far their empirical distribution can be from the surrogate's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SurrogateSamples {
    /// Independent random points: within the DKW bound at confidence 1 − a/2.
    Independent,
    /// One input at the midpoints of its probability scale, the surrogate of
    /// total degree ≤ `degree`: within degree / (2N), certainly.
    MidpointGrid { degree: usize },
}

impl SurrogateSamples {
    /// (p, D): the validation's share after `m` clean fresh runs and the
    /// samples' distance from the surrogate's distribution, with the risk a
    /// split between them only where both are random.
    fn terms(self, m: usize, n_samples: usize) -> (f64, f64) {
        match self {
            SurrogateSamples::Independent => {
                (clopper_pearson_none(m, RISK / 2.0), dkw(n_samples, RISK / 2.0))
            }
            SurrogateSamples::MidpointGrid { degree } => {
                let d = if n_samples == 0 {
                    1.0
                } else {
                    (degree as f64 / (2.0 * n_samples as f64)).min(1.0)
                };
                (clopper_pearson_none(m, RISK), d)
            }
        }
    }
}

/// The error stated for a time reported from the surrogate's `samples`
/// (its N values there, any order, placed as `kind` says) when the largest
/// validation residual among `m` fresh runs is `eps`.
pub fn surrogate_error(samples: &[f64], eps: f64, m: usize, kind: SurrogateSamples) -> f64 {
    surrogate_error_of_band(widest_band(samples, eps), samples.len(), m, kind)
}

/// [`surrogate_error`] from the band W(ε) of `n_samples` samples (or a
/// lower bound on it, which gives a lower bound on the error).
pub fn surrogate_error_of_band(band: f64, n_samples: usize, m: usize, kind: SurrogateSamples) -> f64 {
    let (p, d) = kind.terms(m, n_samples);
    (band + p + d).min(1.0)
}

/// [`surrogate_error`] of a surrogate that is `value` at each of its
/// `n_samples` samples, the same number without them.
pub fn surrogate_error_constant(
    value: f64,
    n_samples: usize,
    eps: f64,
    m: usize,
    kind: SurrogateSamples,
) -> f64 {
    let (p, d) = kind.terms(m, n_samples);
    let band = if n_samples == 0 {
        1.0
    } else {
        band_without_counting(value, value, eps).unwrap_or(1.0)
    };
    (band + p + d).min(1.0)
}

/// Differences below this (relative 1e-9 of the values' size) are round-off.
pub fn resolution(scale: f64) -> f64 {
    1e-9 * (1.0 + scale.abs())
}

/// W(ε) = sup_x share of `samples` in [x, x + ε], counted conservatively
/// (an upper bound, exact to within two buckets of width ≤ ε/16).
pub fn widest_band(samples: &[f64], eps: f64) -> f64 {
    let n = samples.len();
    if n == 0 {
        return 1.0;
    }
    // Written as comparisons (which skip NaN, as f64::min/max do) so that
    // the loop vectorises: it reads every sample, like the counting below.
    let (lo, hi) = samples
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (if v < l { v } else { l }, if v > h { v } else { h })
        });
    if let Some(band) = band_without_counting(lo, hi, eps) {
        return band;
    }
    let eps = eps.max(resolution(lo.abs().max(hi.abs())));
    const PER_EPS: f64 = 16.0;
    const MAX_BUCKETS: usize = 1 << 16;
    let buckets = (((hi - lo) / eps * PER_EPS).ceil() as usize).clamp(1, MAX_BUCKETS);
    let w = (hi - lo) / buckets as f64;
    let counts = bucket_counts(samples, lo, w, buckets);
    let span = ((eps / w).floor() as usize + 2).min(buckets);
    let mut window: u64 = counts[..span].iter().map(|&c| u64::from(c)).sum();
    let mut widest = window;
    for i in span..buckets {
        window = window + u64::from(counts[i]) - u64::from(counts[i - span]);
        widest = widest.max(window);
    }
    widest as f64 / n as f64
}

/// A lower bound on [`widest_band`] of any `n` samples among which are
/// `part` (all finite values of their spread bounded by `resolution(scale)`
/// counting as one, as there): the largest number of `part` in 15 buckets
/// of width ε/16, an interval shorter than ε even with the buckets'
/// rounding, over n. 0 where it cannot tell (`part` within round-off of
/// one value, or too many buckets).
pub fn band_at_least(part: &[f64], eps: f64, n: usize, scale: f64) -> f64 {
    let (lo, hi) = part
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (if v < l { v } else { l }, if v > h { v } else { h })
        });
    // where every sample may be one value to round-off, W may be 0
    let round_off = resolution(scale.abs() * (1.0 + 1e-12));
    if n == 0 || !(lo.is_finite() && hi.is_finite() && eps > 0.0 && eps.is_finite()) || hi - lo <= round_off {
        return 0.0;
    }
    const RUN: usize = 15;
    let w = eps / 16.0;
    let span = (hi - lo) / w;
    if span.is_nan() || span >= (1 << 16) as f64 {
        return 0.0;
    }
    let buckets = span as usize + 1;
    let mut counts = vec![0u32; buckets];
    for &v in part {
        let q = (v - lo) / w;
        if q >= 0.0 {
            counts[(q as usize).min(buckets - 1)] += 1;
        }
    }
    let mut window: u64 = counts.iter().take(RUN).map(|&c| u64::from(c)).sum();
    let mut widest = window;
    for i in RUN..buckets {
        window = window + u64::from(counts[i]) - u64::from(counts[i - RUN]);
        widest = widest.max(window);
    }
    widest as f64 / n as f64
}

/// How many of `samples` fall in each of `buckets` buckets of width `w`
/// from `lo` (a value's bucket ⌊(v − lo)/w⌋, the last one from there on,
/// the first for NaN). The buckets are computed a run of samples at a time
/// and counted after, so that the divisions are not held up by the counts.
fn bucket_counts(samples: &[f64], lo: f64, w: f64, buckets: usize) -> Vec<u32> {
    const RUN: usize = 256;
    let last = buckets - 1;
    let last_f = last as f64;
    let mut counts = vec![0u32; buckets];
    let mut bucket = [0u32; RUN];
    for run in samples.chunks(RUN) {
        for (b, &v) in bucket.iter_mut().zip(run) {
            let q = (v - lo) / w;
            // `q as u32` is ⌊q⌋ for 0 ≤ q < 2^16 and 0 for NaN
            *b = if q >= last_f { last as u32 } else { q as u32 };
        }
        for &b in &bucket[..run.len()] {
            counts[b as usize] += 1;
        }
    }
    counts
}

/// W(ε) of samples spanning [lo, hi] where it needs no counting: 0 for one
/// value and a residual both within round-off, 1 for ε at least the span
/// (or anything non-finite); `None` otherwise.
fn band_without_counting(lo: f64, hi: f64, eps: f64) -> Option<f64> {
    if !(lo.is_finite() && hi.is_finite() && eps.is_finite()) {
        return Some(1.0);
    }
    let res = resolution(lo.abs().max(hi.abs()));
    if eps <= res && hi - lo <= res {
        return Some(0.0); // one value to round-off, in the model as in the surrogate
    }
    (eps.max(res) >= hi - lo).then_some(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::uq::test_support::lcg;

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn dkw_and_clopper_pearson_closed_forms() {
        // 738 runs for 0.05 at 95 %, the figure the README quotes.
        assert!(dkw(738, 0.05) <= 0.05 && dkw(737, 0.05) > 0.05);
        // 0 hits of 59: the rule of three's neighbour, 1 − 0.05^(1/59) ≈ 0.0495.
        assert!((clopper_pearson_none(59, 0.05) - 0.0495).abs() < 2e-4);
        assert_eq!(clopper_pearson_none(0, 0.05), 1.0);
        assert_eq!(dkw(0, 0.05), 1.0);
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn the_band_bounds_the_exact_widest_interval_from_above_and_closely() {
        let v: Vec<f64> = lcg(5000, 3).into_iter().map(|u| u * u).collect();
        let mut s = v.clone();
        s.sort_by(f64::total_cmp);
        for eps in [1e-4, 1e-3, 0.01, 0.1, 0.5] {
            // exact: max over i of #{j: s_i ≤ s_j ≤ s_i + eps}
            let mut exact = 0;
            let mut j = 0;
            for i in 0..s.len() {
                while j < s.len() && s[j] <= s[i] + eps {
                    j += 1;
                }
                exact = exact.max(j - i);
            }
            let exact = exact as f64 / s.len() as f64;
            let band = widest_band(&v, eps);
            assert!(
                band >= exact && band <= exact * 1.2 + 2e-3,
                "eps {eps}: {band} vs {exact}"
            );
        }
        assert_eq!(widest_band(&[1.0; 10], 0.0), 0.0);
        // A constant surrogate's error without its samples is the one with them.
        for (value, eps) in [
            (0.0, 0.0),
            (0.0, 1e-10),
            (0.0, 0.3),
            (2.5, 1e-9),
            (2.5, 1.0),
            (0.0, f64::NAN),
        ] {
            for kind in [
                SurrogateSamples::Independent,
                SurrogateSamples::MidpointGrid { degree: 0 },
            ] {
                assert_eq!(
                    surrogate_error_constant(value, 500, eps, 129, kind),
                    surrogate_error(&[value; 500], eps, 129, kind),
                    "{value} {eps} {kind:?}"
                );
            }
        }
        assert_eq!(widest_band(&v, 2.0), 1.0);
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn the_buckets_are_the_floor_of_the_scaled_distance_capped_at_the_last() {
        // The plain formula, one sample at a time, against the counting by
        // runs: the same counts, with a NaN (bucket 0), values at the top
        // edge (the last bucket) and runs not a multiple of the run length.
        let mut v: Vec<f64> = lcg(1000, 5).into_iter().map(|u| (3.0 * u).exp()).collect();
        v[17] = f64::NAN;
        v[400] = 1.0;
        v[401] = 3f64.exp();
        for buckets in [1, 7, 16, 1000, 1 << 16] {
            for len in [0, 1, 255, 256, 257, 1000] {
                let (lo, hi) = (1.0, 3f64.exp());
                let w = (hi - lo) / buckets as f64;
                let mut want = vec![0u32; buckets];
                for &x in &v[..len] {
                    want[(((x - lo) / w) as usize).min(buckets - 1)] += 1;
                }
                assert_eq!(bucket_counts(&v[..len], lo, w, buckets), want, "{buckets} {len}");
            }
        }
    }
}
