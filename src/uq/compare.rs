//! Distances between two sample sets, to say how well a surrogate's
//! distribution matches Monte Carlo. Both work on the empirical CDFs of the
//! finite values (non-finite values are ignored).

/// Wasserstein-1 distance ∫|F_a(x) − F_b(x)| dx = ∫₀¹|Q_a(u) − Q_b(u)| du,
/// exact for the two empirical distributions (sizes may differ), in the
/// samples' unit. 0 if both sets are empty, +∞ if exactly one is.
pub fn wasserstein1(a: &[f64], b: &[f64]) -> f64 {
    let (a, b) = (sorted_finite(a), sorted_finite(b));
    match (a.is_empty(), b.is_empty()) {
        (true, true) => return 0.0,
        (true, false) | (false, true) => return f64::INFINITY,
        _ => {}
    }
    let mut area = 0.0;
    merge_cdfs(&a, &b, |x_prev, x, fa, fb| area += (fa - fb).abs() * (x - x_prev));
    area
}

/// Two-sample Kolmogorov–Smirnov statistic sup_x |F_a(x) − F_b(x)| ∈ [0, 1].
/// 0 if both sets are empty, 1 if exactly one is.
pub fn ks_statistic(a: &[f64], b: &[f64]) -> f64 {
    let (a, b) = (sorted_finite(a), sorted_finite(b));
    match (a.is_empty(), b.is_empty()) {
        (true, true) => return 0.0,
        (true, false) | (false, true) => return 1.0,
        _ => {}
    }
    let mut d: f64 = 0.0;
    // The sup is attained right after a jump, i.e. at the CDF values in
    // effect on [x_prev, x): check them at every step.
    merge_cdfs(&a, &b, |_, _, fa, fb| d = d.max((fa - fb).abs()));
    d
}

fn sorted_finite(v: &[f64]) -> Vec<f64> {
    let mut s: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    s.sort_unstable_by(f64::total_cmp);
    s
}

/// Walks the merged sorted values; for each interval [x_prev, x) between
/// consecutive distinct values calls f(x_prev, x, F_a, F_b) with the CDFs in
/// effect on it. Ties are consumed together, so tied values never produce a
/// spurious CDF difference.
fn merge_cdfs(a: &[f64], b: &[f64], mut f: impl FnMut(f64, f64, f64, f64)) {
    let (na, nb) = (a.len() as f64, b.len() as f64);
    let (mut i, mut j) = (0usize, 0usize);
    let mut x_prev = a[0].min(b[0]);
    while i < a.len() || j < b.len() {
        let x = match (a.get(i), b.get(j)) {
            (Some(&u), Some(&v)) => u.min(v),
            (Some(&u), None) => u,
            (None, Some(&v)) => v,
            (None, None) => break,
        };
        f(x_prev, x, i as f64 / na, j as f64 / nb);
        while i < a.len() && a[i] == x {
            i += 1;
        }
        while j < b.len() && b[j] == x {
            j += 1;
        }
        x_prev = x;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn by_hand() {
        let a = [3.0, 1.0, 2.0];
        let b = [2.5];
        // ∫|Q_a − 2.5| du = (1.5 + 0.5 + 0.5)/3
        assert!((wasserstein1(&a, &b) - 2.5 / 3.0).abs() < 1e-15);
        assert!((ks_statistic(&a, &b) - 2.0 / 3.0).abs() < 1e-15);
        assert_eq!(wasserstein1(&[0.0], &[1.0]), 1.0);
        assert_eq!(ks_statistic(&[0.0, 0.1], &[1.0, 2.0]), 1.0);
        assert_eq!(ks_statistic(&a, &a), 0.0);
        assert_eq!(wasserstein1(&a, &a), 0.0);
        // Ties across the sets do not count as a difference.
        assert_eq!(ks_statistic(&[1.0, 1.0, 2.0], &[1.0, 2.0, 2.0]), 1.0 / 3.0);
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn shift_and_symmetry() {
        let a: Vec<f64> = (0..500).map(|i| ((i * 37) % 101) as f64 / 7.0).collect();
        let b: Vec<f64> = a.iter().map(|x| x + 0.3).collect();
        assert!((wasserstein1(&a, &b) - 0.3).abs() < 1e-12);
        let c: Vec<f64> = (0..333).map(|i| (i as f64).sqrt()).collect();
        assert!((wasserstein1(&a, &c) - wasserstein1(&c, &a)).abs() < 1e-12);
        assert_eq!(ks_statistic(&a, &c), ks_statistic(&c, &a));
        // Quantile-function form for equal sizes: mean |a_(i) − b_(i)|.
        let d: Vec<f64> = (0..500).map(|i| ((i * 53) % 89) as f64 / 5.0).collect();
        let (mut sa, mut sd) = (a.clone(), d.clone());
        sa.sort_by(f64::total_cmp);
        sd.sort_by(f64::total_cmp);
        let q: f64 = sa.iter().zip(&sd).map(|(x, y)| (x - y).abs()).sum::<f64>() / 500.0;
        assert!((wasserstein1(&a, &d) - q).abs() < 1e-12);
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn empty_and_non_finite() {
        assert_eq!(wasserstein1(&[], &[]), 0.0);
        assert_eq!(wasserstein1(&[1.0], &[f64::NAN]), f64::INFINITY);
        assert_eq!(ks_statistic(&[], &[1.0]), 1.0);
        assert_eq!(wasserstein1(&[1.0, f64::INFINITY], &[1.0]), 0.0);
    }
}
