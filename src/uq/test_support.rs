//! Reference helpers shared by the uq unit tests.

/// numpy-style (linear) quantile by a full sort: the reference the
/// selection-based quantiles are checked against.
pub(crate) fn quantile_sorted(v: &[f64], q: f64) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let h = (s.len() - 1) as f64 * q;
    let i = h.floor() as usize;
    if i + 1 < s.len() {
        s[i] + (h - i as f64) * (s[i + 1] - s[i])
    } else {
        s[i]
    }
}

/// `n` reproducible values in [0, 1) from a 64-bit LCG (Knuth's constants),
/// independent of the generators under test.
pub(crate) fn lcg(n: usize, seed: u64) -> Vec<f64> {
    let mut x = seed;
    (0..n)
        .map(|_| {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (x >> 11) as f64 / (1u64 << 53) as f64
        })
        .collect()
}

/// sup |F̂ − F| of `values` (equal weights) against the closed-form CDF `cdf`.
pub(crate) fn ks_to(values: &[f64], cdf: impl Fn(f64) -> f64) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len() as f64;
    v.iter()
        .enumerate()
        .map(|(i, &x)| {
            let f = cdf(x);
            ((i + 1) as f64 / n - f).max(f - i as f64 / n)
        })
        .fold(0.0, f64::max)
}
