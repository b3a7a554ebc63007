//! The adaptive study's pick-freeze total Sobol indices on the model itself
//! (docs/adaptive.md, "Total Sobol indices"), against a larger Monte Carlo
//! pick-freeze design of independent random points: at every time the
//! study's design gave the indices, does its 95 % interval agree with the
//! reference (|ST − ST_ref| within 1.96 of the two estimates' combined
//! standard deviation)? Slow; `tests/integration/study_sobol_check.rs` is its cheap
//! version in CI.
//!
//! `cargo run --release --example sobol_total_check -- [T_END] [MAX_RUNS] [N_REF] [TARGET]`
//! (defaults 1, 3000, 1000, 0.05: preset `all`).

use nalgebra::DMatrix;
use serde_json::json;
use wheelrail::study::{adaptive_plan, adaptive_study, Silent, StudyConfig, StudyPlan};
use wheelrail::uq::pick_freeze::{ab_points, b_points, pick_freeze_indices};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let arg = |i: usize, d: f64| std::env::args().nth(i).and_then(|a| a.parse().ok()).unwrap_or(d);
    let (t_end, max_runs, n_ref) = (arg(1, 1.0), arg(2, 3000.0) as usize, arg(3, 1000.0) as usize);
    let target = arg(4, 0.05);
    let config = StudyConfig::from_json(json!({
        "preset": "all", "adaptive": true, "sobol_total": true,
        "set": {"t_end": t_end}, "max_runs": max_runs, "target_error": target,
    }))?;
    let t0 = std::time::Instant::now();
    let r = adaptive_study(&config, &Silent)?;
    let times: Vec<usize> = (0..r.t.len())
        .filter(|&k| r.sobol_source[k] == "pick_freeze")
        .collect();
    println!(
        "study: {} runs ({} of the design) in {:.1} s; {} of {} times from the design",
        r.runs,
        r.sobol_runs,
        t0.elapsed().as_secs_f64(),
        times.len(),
        r.t.len()
    );
    if times.is_empty() {
        return Ok(());
    }
    let plan = adaptive_plan(&config)?.recording(&[]);
    let t1 = std::time::Instant::now();
    let reference = reference(&plan, n_ref, &times)?;
    println!(
        "reference: {} runs in {:.1} s",
        n_ref * 10,
        t1.elapsed().as_secs_f64()
    );
    let (mut agree, mut all) = (0, 0);
    for (d, id) in r.collocation.parameters.iter().enumerate() {
        let mut worst: (f64, usize) = (0.0, 0);
        for (c, &k) in times.iter().enumerate() {
            let st = r.sobol_total[id][k].unwrap_or(f64::NAN);
            let [lo, hi] = r.sobol_total_ci[id][k].unwrap_or([f64::NAN; 2]);
            let [rlo, rhi] = reference.total_ci[d][c];
            let sd = ((hi - lo) / 3.92).hypot((rhi - rlo) / 3.92);
            let z = (st - reference.total[d][c]).abs() / sd.max(1e-12);
            agree += usize::from(z <= 1.96);
            all += 1;
            if z > worst.0 {
                worst = (z, k);
            }
        }
        println!(
            "{id:>18}: worst |ΔST|/sd {:.2} at t = {} s",
            worst.0, r.t[worst.1]
        );
    }
    println!(
        "agree within 1.96 sd: {agree} of {all} ({:.1} %)",
        100.0 * agree as f64 / all as f64
    );
    Ok(())
}

/// Pick-freeze with `n` rows of independent random A and B (their own
/// seeds, apart from the study's), at the `times`.
fn reference(
    plan: &StudyPlan,
    n: usize,
    times: &[usize],
) -> Result<wheelrail::uq::pick_freeze::PickFreezeSobol, Box<dyn std::error::Error>> {
    let dims = plan.basis().dims();
    let a = b_points(dims, n, 1001);
    let b = b_points(dims, n, 2002);
    let ab = ab_points(&a, &b);
    let run = |pts: &[Vec<f64>]| -> Result<DMatrix<f64>, Box<dyn std::error::Error>> {
        use rayon::prelude::*;
        let rows: Vec<Vec<f64>> = pts
            .par_iter()
            .map(|p| {
                let tr = plan.simulate(&plan.model_at(p)?, &plan.solver_options())?;
                Ok(times.iter().map(|&k| tr.get(plan.output())[k]).collect())
            })
            .collect::<Result<_, wheelrail::error::Error>>()?;
        Ok(DMatrix::from_fn(rows.len(), times.len(), |i, c| rows[i][c]))
    };
    Ok(pick_freeze_indices(&run(&a)?, &run(&b)?, &run(&ab)?, 7)?)
}
