//! One input's grid bound (`uq::grid_bound`) on random smooth responses of
//! random Beta laws: wherever it states less than 1, it is at least the
//! grid's KS distance from the response's distribution, here that of a
//! grid 3^4 times finer (itself within its own bound, subtracted); the
//! same for the grid nested on a design's 15 midpoints, which the loop
//! refines to 45 for the target 0.05.
//! Cases come from a fixed seed; set WHEELRAIL_FRESH_PROPTEST=1 for new ones.

use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use wheelrail::uq::grid_bound::{
    crossing_bound, grid_error, grid_order, grid_u, nested_error, nested_order, nested_u,
};
use wheelrail::uq::jacobi::Jacobi;

fn seed() -> RngSeed {
    if std::env::var_os("WHEELRAIL_FRESH_PROPTEST").is_some() {
        RngSeed::Random
    } else {
        RngSeed::Fixed(24)
    }
}

/// Two equal-weight samples' largest CDF difference.
fn ks(a: &[f64], b: &[f64]) -> f64 {
    let (mut a, mut b) = (a.to_vec(), b.to_vec());
    a.sort_by(f64::total_cmp);
    b.sort_by(f64::total_cmp);
    let (mut i, mut j, mut d) = (0, 0, 0.0f64);
    while i < a.len() && j < b.len() {
        let x = a[i].min(b[j]);
        while i < a.len() && a[i] <= x {
            i += 1;
        }
        while j < b.len() && b[j] <= x {
            j += 1;
        }
        d = d.max((i as f64 / a.len() as f64 - j as f64 / b.len() as f64).abs());
    }
    d
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, rng_seed: seed(), ..ProptestConfig::default() })]

    #[test]
    fn the_stated_bound_is_never_below_the_true_distance(
        alpha in -0.5f64..3.0, beta in -0.5f64..3.0,
        k in 0.5f64..12.0, phase in 0.0f64..6.3, slope in -3.0f64..3.0, level in 3u32..6,
    ) {
        let dim = Jacobi::new(alpha, beta).unwrap();
        let f = |z: f64| (k * z + phase).sin() + slope * z;
        let fine_level = level + 4;
        let values = |lv: u32| -> Vec<f64> {
            grid_order(lv).iter().map(|&i| f(dim.inverse_cdf(grid_u(i)))).collect()
        };
        let truth = values(fine_level);
        let n = 3usize.pow(level);
        let h: Vec<f64> = (0..n).map(|i| f(dim.inverse_cdf(grid_u(i)))).collect();
        let stated = grid_error(&h, level);
        let shown: Vec<f64> = grid_order(level).iter().map(|&i| h[i]).collect();
        let d = ks(&shown, &truth) - crossing_bound(&truth);
        prop_assert!(stated >= d, "α={alpha} β={beta} k={k}: stated {stated} below {d} at n {n}");
    }

    #[test]
    fn the_bound_on_a_design_of_fifteen_midpoints_is_never_below_the_true_distance(
        alpha in -0.5f64..3.0, beta in -0.5f64..3.0,
        k in 0.5f64..12.0, phase in 0.0f64..6.3, slope in -3.0f64..3.0, level in 1u32..4,
    ) {
        let dim = Jacobi::new(alpha, beta).unwrap();
        let f = |z: f64| (k * z + phase).sin() + slope * z;
        let truth: Vec<f64> = nested_order(15, level + 4)
            .iter()
            .map(|&i| f(dim.inverse_cdf(nested_u(15, i))))
            .collect();
        let n = 15 * 3usize.pow(level);
        let h: Vec<f64> = (0..n).map(|i| f(dim.inverse_cdf(nested_u(15, i)))).collect();
        let stated = nested_error(&h, 15, level);
        let shown: Vec<f64> = nested_order(15, level).iter().map(|&i| h[i]).collect();
        let d = ks(&shown, &truth) - crossing_bound(&truth);
        prop_assert!(stated >= d, "α={alpha} β={beta} k={k}: stated {stated} below {d} at n {n}");
    }
}
