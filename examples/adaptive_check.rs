//! The adaptive study measured (not in CI: minutes of simulation; the
//! per-preset figures are `wheelrail bench --adaptive`).
//!
//! `cargo run --release --example adaptive_check -- ks PRESET [N]`: the
//! adaptive study against N (default 2000) direct runs at independent
//! random points, the PDF binned on the same 32 edges, binned KS per time
//! (t ≥ 1.5 s), and how often the stated error is below it. With `grid`
//! after N (one input) the reference is the quantile grid of the largest
//! 3^j ≤ N runs instead, whose own error is at most 3/(2·3^j) where the
//! response is monotone (marr), far below a random sample's.
//!
//! `cargo run --release --example adaptive_check -- tol PRESET [ATOL]`:
//! the study's direct sample (its fresh points up to the DKW count, 738
//! for 0.05) run at the design's tolerance and at ATOL (default the
//! settled batches', `SAMPLING_ATOL`): the two-sample KS distance per time
//! between them, and between the sample with its settled rounds' runs at
//! ATOL (what the study shows, at the default) and the one all at the
//! design's.
//!
//! `cargo run --release --example adaptive_check -- phases PRESET`: the
//! study's wall time split at its batches, from when each run ended: the
//! runs of each batch (its first run's end to its last's, plus the runs'
//! own start-up), the gaps between batches (the feeds and refits) and the
//! report after the last run.
//!
//! `cargo run --release --example adaptive_check -- grid PRESET [LEVEL]`
//! (one input): the model on the nested grid of the input's quantiles up to
//! 3^LEVEL runs (default 7, 2187), and per pair of levels how many times
//! the coarser is resolved by the finer (`uq::grid_bound::resolved`) and
//! the crossing bound stated there (docs/adaptive.md, "One input: the
//! direct runs on a grid").
use serde_json::json;
use std::time::Instant;
use wheelrail::study::{
    adaptive_plan, adaptive_study, mc_points, run_at, run_fresh_at, Silent, StudyConfig, SAMPLING_ATOL,
};
use wheelrail::uq::compare::ks_statistic;
use wheelrail::uq::pdf::{empirical_pdf, PdfOptions};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("ks") => ks(
            args.get(1).map_or("marr", String::as_str),
            args.get(2).and_then(|s| s.parse().ok()).unwrap_or(2000),
            args.get(3).is_some_and(|s| s == "grid"),
        ),
        Some("tol") => tol(
            args.get(1).map_or("sleeper_distance", String::as_str),
            args.get(2).and_then(|s| s.parse().ok()).unwrap_or(SAMPLING_ATOL),
        ),
        Some("grid") => grid(
            args.get(1).map_or("sleeper_distance", String::as_str),
            args.get(2).and_then(|s| s.parse().ok()).unwrap_or(7),
        ),
        Some("dump") => dump(
            args.get(1).map_or("sleeper_distance", String::as_str),
            args.get(2).and_then(|s| s.parse().ok()).unwrap_or(6),
            args.get(3).and_then(|s| s.parse().ok()),
            args.get(4).map_or("/tmp/grid.bin", String::as_str),
        ),
        Some("phases") => phases(args.get(1).map_or("all", String::as_str)),
        _ => eprintln!("usage: adaptive_check ks PRESET [N] | tol PRESET [ATOL] | grid PRESET [LEVEL] | dump PRESET LEVEL [ATOL] [FILE] | phases PRESET"),
    }
}

fn ks(name: &str, n: usize, on_grid: bool) {
    let config = StudyConfig::from_json(json!({"preset": name, "adaptive": true, "bins": 32})).unwrap();
    let start = Instant::now();
    let r = adaptive_study(&config, &Silent).unwrap();
    println!(
        "{name}: {} runs in {:.1} s",
        r.runs,
        start.elapsed().as_secs_f64()
    );
    let plan = adaptive_plan(&config).unwrap();
    let (n, points) = if on_grid {
        use wheelrail::uq::grid_bound::{grid_order, grid_u};
        let level = (1..20u32).take_while(|&j| 3usize.pow(j) <= n).last().unwrap_or(1);
        let dim = plan.basis().dims()[0];
        let pts: Vec<Vec<f64>> = grid_order(level)
            .iter()
            .map(|&k| vec![dim.inverse_cdf(grid_u(k))])
            .collect();
        (pts.len(), pts)
    } else {
        (n, mc_points(&plan, n).unwrap())
    };
    let output = plan.output();
    use rayon::prelude::*;
    let runs: Vec<Vec<f64>> = points
        .par_iter()
        .map(|z| run_at(&plan, z).unwrap().get(output).to_vec())
        .collect();
    let t_len = r.t.len();
    let direct = nalgebra::DMatrix::from_fn(n, t_len, |i, k| runs[i][k]);
    let edges = &r.pdf.edges;
    let mc = empirical_pdf(
        &direct,
        &PdfOptions {
            bins: edges.len() - 1,
            samples: n,
            range: Some((edges[0], edges[edges.len() - 1])),
            seed: 0,
            grid: false,
        },
    )
    .unwrap();
    let mut ks = Vec::new();
    let mut below = 0;
    for k in (0..t_len).filter(|&k| r.t[k] >= 1.5) {
        let (mut a, mut b, mut d) = (0.0, 0.0, 0.0f64);
        for (x, y) in r.pdf.density[k].iter().zip(&mc.density[k]) {
            a += x;
            b += y;
            d = d.max((a - b).abs());
        }
        ks.push(d);
        if r.pdf_error[k] < d {
            below += 1;
        }
    }
    let mut sorted = ks.clone();
    sorted.sort_by(f64::total_cmp);
    println!(
        "binned KS vs {n} direct runs, t >= 1.5 s: median {:.4}, 95 % {:.4}, max {:.4}; stated error below it at {below} of {} times (the direct sample's own DKW is {:.3})",
        sorted[sorted.len() / 2],
        sorted[sorted.len() * 95 / 100],
        sorted[sorted.len() - 1],
        sorted.len(),
        wheelrail::uq::ks_bound::dkw(n, 0.05)
    );
}

fn tol(name: &str, other: f64) {
    use rayon::prelude::*;
    let config = StudyConfig::from_json(json!({"preset": name, "adaptive": true})).unwrap();
    let r = adaptive_study(&config, &Silent).unwrap();
    let plan = adaptive_plan(&config).unwrap();
    let output = plan.output();
    let n = r.runs - 1 - plan.n_points();
    // the runs of the rounds before the settled ones, at the design's tolerance
    let tight_rounds = r
        .rounds_atol
        .iter()
        .take_while(|&&a| a == r.rounds_atol[0])
        .count();
    let tight: usize = r.rounds[..tight_rounds].iter().sum();
    let run = |atol: Option<f64>| -> Vec<Vec<f64>> {
        (0..n)
            .into_par_iter()
            .map(|k| run_fresh_at(&plan, k, atol).unwrap().get(output).to_vec())
            .collect()
    };
    let a = run(None);
    let b = run(Some(other));
    let t_len = r.t.len();
    let col = |runs: &[Vec<f64>], t: usize| -> Vec<f64> { runs.iter().map(|x| x[t]).collect() };
    let (mut both, mut shown, mut dv) = (Vec::new(), Vec::new(), 0.0f64);
    for t in 0..t_len {
        let (ca, cb) = (col(&a, t), col(&b, t));
        both.push(ks_statistic(&ca, &cb));
        let mixed: Vec<f64> = ca[..tight].iter().chain(&cb[tight..]).copied().collect();
        shown.push(ks_statistic(&mixed, &ca));
        dv = ca.iter().zip(&cb).fold(dv, |m, (x, y)| m.max((x - y).abs()));
    }
    let stats = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        (v[v.len() / 2], v[v.len() * 95 / 100], v[v.len() - 1])
    };
    let worst = (0..t_len)
        .max_by(|&i, &j| both[i].total_cmp(&both[j]))
        .unwrap_or(0);
    println!("largest KS between the tolerances at t = {} s", r.t[worst]);
    let (m1, q1, x1) = stats(&mut both);
    let (m2, q2, x2) = stats(&mut shown);
    println!(
        "{name}: {n} fresh points, rounds {:?} at atol {:?}; largest |Δ| of one run at one time {dv:.3e}",
        r.rounds, r.rounds_atol
    );
    println!("KS(all at the design's atol, all at {other:e}) over {t_len} times: median {m1:.4}, 95 % {q1:.4}, max {x1:.4}");
    println!("KS({tight} at the design's atol, the rest at {other:e}; all at the design's): median {m2:.4}, 95 % {q2:.4}, max {x2:.4}");
}

fn grid(name: &str, top: u32) {
    use rayon::prelude::*;
    use wheelrail::uq::grid_bound::{crossing_bound, grid_order, grid_u, resolved};
    let config = StudyConfig::from_json(json!({"preset": name, "adaptive": true})).unwrap();
    let plan = adaptive_plan(&config).unwrap();
    let dims = plan.basis().dims().to_vec();
    assert_eq!(dims.len(), 1, "grid: a preset with one uncertain input");
    let output = plan.output();
    let n = 3usize.pow(top);
    // run k of the grid's sequence; level j is the first 3^j
    let runs: Vec<Vec<f64>> = (0..n)
        .into_par_iter()
        .map(|k| {
            run_at(&plan, &[dims[0].inverse_cdf(grid_u(k))])
                .unwrap()
                .get(output)
                .to_vec()
        })
        .collect();
    let t_len = runs[0].len();
    let level = |j: u32, t: usize| -> Vec<f64> { grid_order(j).iter().map(|&k| runs[k][t]).collect() };
    for j in 2..top {
        let mut bounds = Vec::new();
        let mut turns = Vec::new();
        for t in 0..t_len {
            let (c, f) = (level(j, t), level(j + 1, t));
            turns.push(
                f.windows(3)
                    .filter(|w| (w[1] - w[0]) * (w[2] - w[1]) < 0.0)
                    .count(),
            );
            if resolved(&c, &f) {
                bounds.push(crossing_bound(&f));
            }
        }
        bounds.sort_by(f64::total_cmp);
        turns.sort_unstable();
        let q = |p: f64| {
            bounds
                .get(((bounds.len().max(1) - 1) as f64 * p) as usize)
                .copied()
                .unwrap_or(f64::NAN)
        };
        println!(
            "{name}: {} → {} runs: resolved at {} of {t_len} times, bound there median {:.4} max {:.4}; turns of the finer grid median {} max {}",
            3usize.pow(j),
            3usize.pow(j + 1),
            bounds.len(),
            q(0.5),
            q(1.0),
            turns[turns.len() / 2],
            turns[turns.len() - 1]
        );
    }
}

/// The model on the grid of 3^`top` runs, in u order, at `atol` (the
/// study's by default), written to `file` as little-endian f64: n, T, the
/// times, ζ per run, then the output run by run.
fn dump(name: &str, top: u32, atol: Option<f64>, file: &str) {
    use rayon::prelude::*;
    use wheelrail::uq::grid_bound::{grid_order, grid_u};
    let mut cfg = json!({"preset": name, "adaptive": true});
    if let Some(a) = atol {
        cfg["atol"] = json!(a);
    }
    let config = StudyConfig::from_json(cfg).unwrap();
    let plan = adaptive_plan(&config).unwrap();
    let dims = plan.basis().dims().to_vec();
    let output = plan.output();
    let order = grid_order(top);
    let zeta: Vec<f64> = order.iter().map(|&k| dims[0].inverse_cdf(grid_u(k))).collect();
    let runs: Vec<Vec<f64>> = zeta
        .par_iter()
        .map(|&z| run_at(&plan, &[z]).unwrap().get(output).to_vec())
        .collect();
    let t = run_at(&plan, &[zeta[0]]).unwrap().t;
    let mut out: Vec<f64> = vec![runs.len() as f64, t.len() as f64];
    out.extend(&t);
    out.extend(&zeta);
    for r in &runs {
        out.extend(r);
    }
    let bytes: Vec<u8> = out.iter().flat_map(|v| v.to_le_bytes()).collect();
    std::fs::write(file, bytes).unwrap();
    println!("{name}: {} runs × {} times to {file}", runs.len(), t.len());
}

/// A progress that notes when each run ended and the batch's planned total.
struct Clock(std::sync::Mutex<Vec<(f64, usize)>>, Instant);

impl wheelrail::study::Progress for Clock {
    fn runs(&self, _done: usize, total: usize) {
        let t = self.1.elapsed().as_secs_f64();
        self.0.lock().unwrap().push((t, total));
    }
}

fn phases(name: &str) {
    let config = StudyConfig::from_json(json!({"preset": name, "adaptive": true})).unwrap();
    let clock = Clock(std::sync::Mutex::new(Vec::new()), Instant::now());
    let r = adaptive_study(&config, &clock).unwrap();
    let end = clock.1.elapsed().as_secs_f64();
    let marks = clock.0.into_inner().unwrap();
    let (mut runs, mut gaps) = (marks[0].0, Vec::new());
    for w in marks.windows(2) {
        if w[1].1 != w[0].1 {
            gaps.push(w[1].0 - w[0].0);
        } else {
            runs += w[1].0 - w[0].0;
        }
    }
    let report = end - marks[marks.len() - 1].0;
    println!(
        "{name}: {} runs, {end:.2} s wall: runs {runs:.2} s, between batches {:.2} s ({}), after the last run {report:.2} s",
        r.runs,
        gaps.iter().sum::<f64>(),
        gaps.iter().map(|g| format!("{g:.2}")).collect::<Vec<_>>().join(" + ")
    );
}
