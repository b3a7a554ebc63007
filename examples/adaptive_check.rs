//! The adaptive study measured (not in CI: minutes of simulation; the
//! per-preset figures are `wheelrail bench --adaptive`).
//!
//! `cargo run --release --example adaptive_check -- ks PRESET [N]`: the
//! adaptive study against N (default 2000) direct runs at independent
//! random points, the PDF binned on the same 32 edges, binned KS per time
//! (t ≥ 1.5 s), and how often the stated error is below it.
use serde_json::json;
use std::time::Instant;
use wheelrail::study::{adaptive_plan, adaptive_study, mc_points, run_at, Silent, StudyConfig};
use wheelrail::uq::pdf::{empirical_pdf, PdfOptions};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("ks") => ks(
            args.get(1).map_or("marr", String::as_str),
            args.get(2).and_then(|s| s.parse().ok()).unwrap_or(2000),
        ),
        _ => eprintln!("usage: adaptive_check ks PRESET [N]"),
    }
}

fn ks(name: &str, n: usize) {
    let config = StudyConfig::from_json(json!({"preset": name, "adaptive": true, "bins": 32})).unwrap();
    let start = Instant::now();
    let r = adaptive_study(&config, &Silent).unwrap();
    println!(
        "{name}: {} runs in {:.1} s",
        r.runs,
        start.elapsed().as_secs_f64()
    );
    let plan = adaptive_plan(&config).unwrap();
    let points = mc_points(&plan, n).unwrap();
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
