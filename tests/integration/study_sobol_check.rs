//! The adaptive study's pick-freeze total Sobol indices on the model itself,
//! cheaply (`examples/sobol_total_check.rs` is the slow version): the eight
//! inputs of `all` over 0.2 s, the study's design (`sobol_total`) against an
//! independent pick-freeze design of 300 random rows (3 000 runs): at the
//! times the design gave the indices, the two total indices agree within
//! 1.96 of their combined standard deviation (from the two intervals).
//!
//! They agree less often than the 95 % the intervals claim: the design's
//! times are the first instants, where no surrogate explains the variance
//! and μ_total is spiky, so a small design is ruled by its few largest
//! runs, which its bootstrap cannot see beyond. This test guards the share
//! measured (docs/adaptive.md, "Total Sobol indices", gives it and why)
//! from falling below 70 %.

use nalgebra::DMatrix;
use serde_json::json;
use wheelrail::study::{adaptive_plan, adaptive_study, Silent, StudyConfig};
use wheelrail::uq::pick_freeze::{ab_points, b_points, pick_freeze_indices};

#[test]
fn the_studys_total_indices_agree_with_an_independent_design() {
    let config = StudyConfig::from_json(json!({
        "preset": "all", "adaptive": true, "sobol_total": true, "set": {"t_end": 0.2},
        "target_error": 0.13, "max_runs": 1300,
    }))
    .unwrap();
    let r = adaptive_study(&config, &Silent).unwrap();
    let times: Vec<usize> = (0..r.t.len())
        .filter(|&k| r.sobol_source[k] == "pick_freeze")
        .collect();
    assert!(
        !times.is_empty() && r.sobol_runs > 0,
        "the case needs times from the design"
    );
    // the reference: its own random A and B, apart from the study's streams
    let plan = adaptive_plan(&config).unwrap().recording(&[]);
    let dims = plan.basis().dims();
    let (a, b) = (b_points(dims, 300, 1001), b_points(dims, 300, 2002));
    let ab = ab_points(&a, &b);
    let run = |pts: &[Vec<f64>]| -> DMatrix<f64> {
        use rayon::prelude::*;
        let rows: Vec<Vec<f64>> = pts
            .par_iter()
            .map(|p| {
                let tr = plan
                    .simulate(&plan.model_at(p).unwrap(), &plan.solver_options())
                    .unwrap();
                times.iter().map(|&k| tr.get(plan.output())[k]).collect()
            })
            .collect();
        DMatrix::from_fn(rows.len(), times.len(), |i, c| rows[i][c])
    };
    let reference = pick_freeze_indices(&run(&a), &run(&b), &run(&ab), 7).unwrap();
    let (mut agree, mut all, mut worst) = (0, 0, 0.0f64);
    for (d, id) in r.collocation.parameters.iter().enumerate() {
        for (c, &k) in times.iter().enumerate() {
            let st = r.sobol_total[id][k].unwrap();
            let [lo, hi] = r.sobol_total_ci[id][k].unwrap();
            let [rlo, rhi] = reference.total_ci[d][c];
            let sd = ((hi - lo) / 3.92).hypot((rhi - rlo) / 3.92).max(1e-12);
            let diff = (st - reference.total[d][c]).abs();
            agree += usize::from(diff <= 1.96 * sd);
            worst = worst.max(diff);
            all += 1;
        }
    }
    eprintln!("{agree} of {all} total indices agree with the reference; largest |ΔST| {worst:.3}");
    assert!(agree * 100 >= 70 * all, "{agree} of {all} agree");
}
