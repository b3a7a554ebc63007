//! One input's direct runs on a nested grid of its quantiles, and the
//! certain bound on their empirical distribution's KS error from the level
//! crossings between neighbouring grid points (docs/adaptive.md, "One input:
//! the direct runs on a grid").
//!
//! **The grid.** Level j has n = 3^j equal-probability cells of the input's
//! probability scale u and a run at each cell's midpoint, u_i = (i − ½)/n,
//! ζ_i = F_ζ⁻¹(u_i). Tripling nests: the midpoints of 3n cells include those
//! of n (cell i's middle third is centred on its midpoint), so a refinement
//! keeps every run and adds 2n; halving would not (the midpoints of halved
//! cells are the quarter points). Fresh run k is the k-th point of the
//! sequence level 0, then level 1's new points, …: the first 3^j runs are
//! level j's grid, whatever k the caller asks for.
//!
//! **The bound.** With h(u) the response and A = {u : h(u) ≤ y}, split
//! (0, 1) into the gaps [u_i, u_{i+1}] (each 1/n long, halved by a cell
//! boundary) and the two end half-cells. Each piece's share of F̂(y) − F(y)
//! is its grid-counted length minus |A ∩ piece|:
//! - a gap whose ends lie on either side of y (an observed crossing) is
//!   counted half in, so its share is within ±1/(2n), whatever h does;
//! - a gap whose ends lie on one side is 0 unless h crosses y inside it
//!   (hidden), and within 1/n in any case;
//! - an end half-cell is within 1/(2n) in any case.
//!
//! The *resolution* assumption bounds the hidden part: every turn of h
//! (a change of direction) shows on the grid, i.e. h is monotone on a gap
//! where the grid moves one way over it and its two neighbours; next to a
//! turn of the grid, h overshoots the gap's ends by at most σ, the largest
//! of those three steps (at a smooth extremum between grid points the
//! overshoot is at most a quarter of the neighbouring step). So with c(y)
//! the count of weights (1 per observed crossing, 2 per gap whose widened
//! range reaches y beyond its ends, 1 per end),
//!
//! `sup_y |F̂(y) − F(y)| ≤ sup_y c(y) / (2n)`,
//!
//! certain under the assumption. It is checked by refining ([`resolved`]):
//! the finer grid's new points inside every gap of the coarser one must lie
//! within that gap's widened range.

/// Fresh run `k`'s position on the input's probability scale.
pub fn grid_u(k: usize) -> f64 {
    nested_u(1, k)
}

/// Run `k`'s position on the probability scale of the nested grid whose
/// level 0 is the `base` midpoints (i + ½)/base (runs 0..base, in i
/// order) and whose level j has base·3^j points: the first base·3^j runs.
/// `nested_u(1, k)` is [`grid_u`].
pub fn nested_u(base: usize, k: usize) -> f64 {
    let (level, i) = new_point(base, k);
    let n = base * 3usize.pow(level);
    (i as f64 + 0.5) / n as f64
}

/// Level `j` (the first base·3^j runs) and the index, in u order on its
/// grid, of the point that first appears at it.
fn new_point(base: usize, k: usize) -> (u32, usize) {
    if k < base {
        return (0, k);
    }
    let mut level = 1u32;
    while base * 3usize.pow(level) <= k {
        level += 1;
    }
    let p = k - base * 3usize.pow(level - 1);
    // the old points sit at positions 3i + 1; the new ones at 3i and 3i + 2
    (level, 3 * (p / 2) + if p % 2 == 0 { 0 } else { 2 })
}

/// The grid level whose points are the first `runs` runs, if they make one.
pub fn level_of(runs: usize) -> Option<u32> {
    (0..40u32).find(|&j| 3usize.checked_pow(j) == Some(runs))
}

/// The first 3^`level` runs' indices in u order.
pub fn grid_order(level: u32) -> Vec<usize> {
    nested_order(1, level)
}

/// The first base·3^`level` runs' indices in u order ([`nested_u`]).
pub fn nested_order(base: usize, level: u32) -> Vec<usize> {
    let n = base * 3usize.pow(level);
    let mut order = vec![0; n];
    for k in 0..n {
        let (j, i) = new_point(base, k);
        let s = 3usize.pow(level - j);
        order[i * s + (s - 1) / 2] = k;
    }
    order
}

/// σ of gap i of `h` (u order): 0 where the grid moves one way over the
/// gap and its two neighbours (h is then monotone on it, by the
/// assumption), else the largest of those three steps (a turn of h lies
/// next to the gap, and overshoots its ends by at most σ).
fn widening(h: &[f64], i: usize) -> f64 {
    let lo = i.saturating_sub(1);
    let hi = (i + 2).min(h.len() - 1);
    let steps = (lo..hi).map(|j| h[j + 1] - h[j]);
    let (up, down) = steps
        .clone()
        .fold((false, false), |(u, d), s| (u || s > 0.0, d || s < 0.0));
    if up && down {
        steps.map(f64::abs).fold(0.0, f64::max)
    } else {
        0.0
    }
}

/// sup_y c(y) / (2n) of the responses `h` on a grid, in u order: the
/// bound on the KS distance of their empirical distribution from the
/// response's under the resolution assumption (module docs). 1 for
/// anything non-finite.
pub fn crossing_bound(h: &[f64]) -> f64 {
    let n = h.len();
    if n == 0 || h.iter().any(|v| !v.is_finite()) {
        return 1.0;
    }
    // weights over levels, as (level, change): 2 on [lo − σ, lo), 1 on
    // [lo, hi), 2 on [hi, hi + σ)
    let mut events: Vec<(f64, i32)> = Vec::with_capacity(4 * n);
    for i in 0..n - 1 {
        let (lo, hi) = (h[i].min(h[i + 1]), h[i].max(h[i + 1]));
        let s = widening(h, i);
        events.extend([(lo - s, 2), (lo, -1), (hi, 1), (hi + s, -2)]);
    }
    events.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (mut c, mut widest) = (0i32, 0i32);
    let mut k = 0;
    while k < events.len() {
        let x = events[k].0;
        while k < events.len() && events[k].0 == x {
            c += events[k].1;
            k += 1;
        }
        widest = widest.max(c);
    }
    ((widest + 2) as f64 / (2 * n) as f64).min(1.0)
}

/// Whether the grid `coarse` (n values, u order) resolves the response as
/// far as `fine` (its refinement, 3n values, u order) shows: the two new
/// points inside each of its gaps lie within the gap's widened range.
pub fn resolved(coarse: &[f64], fine: &[f64]) -> bool {
    let n = coarse.len();
    if fine.len() != 3 * n || fine.iter().any(|v| !v.is_finite()) {
        return false;
    }
    (0..n.saturating_sub(1)).all(|i| {
        let (lo, hi) = (coarse[i].min(coarse[i + 1]), coarse[i].max(coarse[i + 1]));
        let s = widening(coarse, i);
        fine[3 * i + 2..3 * i + 4]
            .iter()
            .all(|&v| v >= lo - s && v <= hi + s)
    })
}

/// The stated error of a time whose first 3^`level` runs (values `h` by run
/// index, at least that many) are its picture: the crossing bound if the
/// grid one level coarser is resolved by it, else 1 (not certified).
pub fn grid_error(h: &[f64], level: u32) -> f64 {
    nested_error(h, 1, level)
}

/// [`grid_error`] of the nested grid of [`nested_u`] with level 0 the
/// `base` midpoints.
pub fn nested_error(h: &[f64], base: usize, level: u32) -> f64 {
    if level == 0 || base == 0 || h.len() < base * 3usize.pow(level) {
        return 1.0;
    }
    let fine: Vec<f64> = nested_order(base, level).iter().map(|&k| h[k]).collect();
    let coarse: Vec<f64> = nested_order(base, level - 1).iter().map(|&k| h[k]).collect();
    if resolved(&coarse, &fine) {
        crossing_bound(&fine)
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::uq::jacobi::Jacobi;
    use crate::uq::test_support::ks_to;

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn the_grid_is_nested_and_its_levels_are_midpoints() {
        for level in 0..6u32 {
            let n = 3usize.pow(level);
            let order = grid_order(level);
            let mut seen = order.clone();
            seen.sort_unstable();
            assert_eq!(
                seen,
                (0..n).collect::<Vec<_>>(),
                "level {level}: the first n runs"
            );
            for (i, &k) in order.iter().enumerate() {
                let want = (i as f64 + 0.5) / n as f64;
                assert!((grid_u(k) - want).abs() < 1e-15, "level {level} point {i}");
            }
            if level > 0 {
                // the coarser grid's points sit at the middle of each triple
                let coarse = grid_order(level - 1);
                for (i, &k) in coarse.iter().enumerate() {
                    assert_eq!(order[3 * i + 1], k);
                }
            }
            assert_eq!(level_of(n), Some(level));
        }
        assert_eq!(level_of(10), None);
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn a_grid_on_fifteen_midpoints_nests_the_same_way() {
        for level in 0..4u32 {
            let n = 15 * 3usize.pow(level);
            let order = nested_order(15, level);
            for (i, &k) in order.iter().enumerate() {
                let want = (i as f64 + 0.5) / n as f64;
                assert!((nested_u(15, k) - want).abs() < 1e-15, "level {level} point {i}");
            }
            if level > 0 {
                let coarse = nested_order(15, level - 1);
                for (i, &k) in coarse.iter().enumerate() {
                    assert_eq!(order[3 * i + 1], k);
                }
            }
        }
        // level 0 is the midpoints in i order
        assert_eq!(nested_u(15, 4), 4.5 / 15.0);
        // ζ² under the uniform law: stated at least the true KS distance
        let uni = Jacobi::uniform();
        let h: Vec<f64> = (0..135)
            .map(|k| uni.inverse_cdf(nested_u(15, k)).powi(2))
            .collect();
        let fine: Vec<f64> = nested_order(15, 2).iter().map(|&k| h[k]).collect();
        let ks = ks_to(&fine, |x: f64| if x < 0.0 { 0.0 } else { x.sqrt().min(1.0) });
        let stated = nested_error(&h, 15, 2);
        assert!(stated < 1.0 && stated >= ks, "stated {stated}, true {ks}");
    }

    type Case = (
        &'static str,
        Jacobi,
        Box<dyn Fn(f64) -> f64>,
        Box<dyn Fn(f64) -> f64>,
    );

    /// Responses of ζ whose distribution is a closed form: y = ζ², monotone
    /// ζ³, and y = sin(kζ) (a level crossed up to 2k/π + 1 times) under the
    /// uniform law, whose F_y follows from the arcs where sin(kζ) ≤ y.
    fn cases() -> Vec<Case> {
        let uni = Jacobi::uniform();
        let beta = Jacobi::new(1.0, 1.0).unwrap();
        let b2 = Jacobi::new(2.0, 0.5).unwrap();
        let sq = |d: Jacobi| -> Box<dyn Fn(f64) -> f64> {
            Box::new(move |x: f64| {
                if x < 0.0 {
                    0.0
                } else {
                    d.cdf(x.sqrt()) - d.cdf(-x.sqrt())
                }
            })
        };
        let cube = |d: Jacobi| -> Box<dyn Fn(f64) -> f64> {
            Box::new(move |x: f64| d.cdf(x.cbrt().clamp(-1.0, 1.0)))
        };
        vec![
            ("ζ² uniform", uni, Box::new(|z| z * z), sq(uni)),
            ("ζ² Beta(2,2)", beta, Box::new(|z| z * z), sq(beta)),
            ("ζ³ Beta(1.5,3)", b2, Box::new(|z| z * z * z), cube(b2)),
            (
                "sin(7ζ) uniform",
                uni,
                Box::new(|z| (7.0 * z).sin()),
                Box::new(|x| sin_cdf(7.0, x)),
            ),
            (
                "sin(20ζ) uniform",
                uni,
                Box::new(|z| (20.0 * z).sin()),
                Box::new(|x| sin_cdf(20.0, x)),
            ),
        ]
    }

    /// P(sin(kζ) ≤ x) for ζ uniform on [−1, 1], i.e. θ = kζ uniform on
    /// [−k, k]: on [0, k] sin θ > x on the arcs (a, π − a) + 2πm, a = asin x,
    /// and [−k, 0] is [0, k] mirrored (sin θ ≤ x there ⟺ sin ≥ −x on [0, k]).
    fn sin_cdf(k: f64, x: f64) -> f64 {
        if x >= 1.0 {
            return 1.0;
        }
        if x <= -1.0 {
            return 0.0;
        }
        let tau = 2.0 * std::f64::consts::PI;
        // measure of {θ ∈ [0, k] : sin θ ≤ x}
        let below = |x: f64| -> f64 {
            let a = x.asin();
            let above: f64 = (-1..=(k / tau) as i64 + 1)
                .map(|m| {
                    let (l, r) = (a + tau * m as f64, std::f64::consts::PI - a + tau * m as f64);
                    (r.min(k) - l.max(0.0)).max(0.0)
                })
                .sum();
            k - above
        };
        ((below(x) + k - below(-x)) / (2.0 * k)).clamp(0.0, 1.0)
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn the_sine_cdf_is_that_of_a_fine_sample() {
        // the closed form above against a million midpoints, to 1e-5
        let n = 1_000_000;
        for k in [7.0, 20.0] {
            let v: Vec<f64> = (0..n)
                .map(|i| (k * (2.0 * (i as f64 + 0.5) / n as f64 - 1.0)).sin())
                .collect();
            for x in [-0.99, -0.5, -0.1, 0.0, 0.3, 0.8, 0.999] {
                let emp = v.iter().filter(|&&y| y <= x).count() as f64 / n as f64;
                assert!(
                    (emp - sin_cdf(k, x)).abs() < 1e-5,
                    "k {k} x {x}: {emp} vs {}",
                    sin_cdf(k, x)
                );
            }
        }
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn the_stated_bound_holds_against_closed_forms_and_shrinks_as_one_over_n() {
        for (name, dim, f, cdf) in cases() {
            let mut last = f64::INFINITY;
            for level in 3..9u32 {
                let n = 3usize.pow(level);
                let h: Vec<f64> = (0..n).map(|k| f(dim.inverse_cdf(grid_u(k)))).collect();
                let fine: Vec<f64> = grid_order(level).iter().map(|&k| h[k]).collect();
                let ks = ks_to(&fine, &cdf);
                let stated = grid_error(&h, level);
                assert!(stated >= ks, "{name} n {n}: stated {stated} below the true {ks}");
                if level >= 5 {
                    // resolved from 243 points on: then c is fixed and the
                    // bound falls by the factor of 3 of each refinement
                    assert!(stated < 1.0, "{name} n {n}: not resolved");
                    let ratio = last / stated;
                    assert!(ratio > 2.5 && ratio < 3.5, "{name} n {n}: {last} → {stated}");
                }
                last = stated;
            }
        }
    }

    #[cfg_attr(not(target_arch = "wasm32"), test)]
    fn an_unresolved_grid_states_nothing() {
        // sin(60ζ) has 19 periods: 9 points cannot see them, 27 alias them
        let f = |k: usize| (60.0 * (2.0 * grid_u(k) - 1.0)).sin();
        let h: Vec<f64> = (0..27).map(f).collect();
        assert_eq!(grid_error(&h, 3), 1.0);
        assert_eq!(crossing_bound(&[1.0, f64::NAN]), 1.0);
        // a constant: the two end half-cells only
        assert_eq!(crossing_bound(&[2.0; 9]), 2.0 / 18.0);
    }
}
