//! Release-mode timing of the paper's largest case (n = 3, p = 4: S = 35,
//! Q = 70, T = 2101, N = 5000). Prints, asserts nothing about time:
//! `cargo test --release --test integration uq_timing:: -- --ignored --nocapture`.
//! Reports the best wall time and, on Linux, the mean CPU time of this
//! thread per repetition (robust when other builds share the cores).

use nalgebra::DMatrix;
use std::time::{Duration, Instant};
use wheelrail::uq::design::{collocation_points, default_points, Scheme};
use wheelrail::uq::fit::Collocation;
use wheelrail::uq::jacobi::Jacobi;
use wheelrail::uq::pdf::{surrogate_pdf, PdfOptions};
use wheelrail::uq::{basis::PceBasis, statistics};

/// utime + stime of the calling thread (clock ticks of 10 ms), if readable.
fn thread_cpu() -> Option<Duration> {
    let stat = std::fs::read_to_string("/proc/thread-self/stat").ok()?;
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: u64 = f.get(11)?.parse::<u64>().ok()? + f.get(12)?.parse::<u64>().ok()?;
    Some(Duration::from_millis(ticks * 10))
}

struct Timing {
    best_wall: Duration,
    mean_cpu: Option<Duration>,
}

impl std::fmt::Display for Timing {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "wall(best) {:>10.3?}", self.best_wall)?;
        if let Some(c) = self.mean_cpu {
            write!(f, "   cpu(mean) {c:>10.3?}")?;
        }
        Ok(())
    }
}

fn time<T>(reps: u32, mut f: impl FnMut() -> T) -> (Timing, T) {
    let mut best = Duration::MAX;
    let mut last = None;
    let cpu0 = thread_cpu();
    for _ in 0..reps {
        let t0 = Instant::now();
        let v = f();
        best = best.min(t0.elapsed());
        last = Some(v);
    }
    let mean_cpu = match (cpu0, thread_cpu()) {
        (Some(a), Some(b)) => Some((b - a) / reps),
        _ => None,
    };
    (
        Timing {
            best_wall: best,
            mean_cpu,
        },
        last.expect("reps > 0"),
    )
}

#[test]
#[ignore]
fn paper_case_fit_stats_pdf() {
    let dims = vec![Jacobi::new(1.0, 1.0).unwrap(); 3];
    let basis = PceBasis::new(dims.clone(), 4).unwrap();
    let q = default_points(3, basis.size());
    let pts = collocation_points(Scheme::Hammersley, &dims, q, 4, 1).unwrap();
    let t_len = 2101;
    // μ-like: smooth in ζ, oscillating in time, with rare spikes.
    let y = DMatrix::from_fn(q, t_len, |i, k| {
        let (z, t) = (&pts[i], k as f64 / 525.0);
        let base = 0.3 + 0.05 * z[0] + 0.02 * (z[1] * 40.0 * t).sin() + 0.01 * z[2] * z[0];
        if k % 400 == 7 {
            7.0
        } else {
            base
        }
    });
    let (t_colloc, col) = time(20, || Collocation::new(basis.clone(), pts.clone()).unwrap());
    let (t_fit, coef) = time(50, || col.fit(&y).unwrap());
    let (t_stats, loo) = time(50, || {
        let m = statistics::mean(&coef);
        let s = statistics::std(&coef);
        let (s1, st) = statistics::sobol_indices(&basis, &coef);
        std::hint::black_box((m, s, s1, st));
        statistics::loo_error(&col, &y, &coef).unwrap()
    });
    let (t_pdf, pdf) = time(20, || {
        surrogate_pdf(&basis, &coef, &PdfOptions::default()).unwrap()
    });
    let (t_pdf_range, _) = time(20, || {
        let o = PdfOptions {
            range: Some((0.2, 0.45)),
            ..PdfOptions::default()
        };
        surrogate_pdf(&basis, &coef, &o).unwrap()
    });
    eprintln!(
        "S={} Q={q} T={t_len} N=5000 cond(A)={:.2}",
        basis.size(),
        col.cond()
    );
    eprintln!("  Collocation::new (SVD, once)  {t_colloc}");
    eprintln!("  fit                           {t_fit}");
    eprintln!("  mean+std+sobol+loo            {t_stats}");
    eprintln!("  surrogate_pdf, default range  {t_pdf}");
    eprintln!("  surrogate_pdf, given range    {t_pdf_range}");
    eprintln!(
        "  fit+stats+pdf (best walls)    {:.3?}",
        t_fit.best_wall + t_stats.best_wall + t_pdf.best_wall
    );
    eprintln!(
        "  range [{:.4}, {:.4}], clipped {}, max LOO {:.2e}",
        pdf.edges[0],
        pdf.edges[pdf.edges.len() - 1],
        pdf.clipped,
        loo.iter().cloned().fold(0.0, f64::max)
    );
}

/// Only the PDF, for `perf stat` / `perf record`:
/// `perf stat -e cycles:u,instructions:u target/release/deps/uq_timing-* pdf_only --ignored`.
#[test]
#[ignore]
fn pdf_only() {
    let dims = vec![Jacobi::new(1.0, 1.0).unwrap(); 3];
    let basis = PceBasis::new(dims, 4).unwrap();
    let coef = DMatrix::from_fn(35, 2101, |j, t| {
        let k = t as f64 / 525.0;
        if j == 0 {
            0.3
        } else {
            0.02 / (1.0 + j as f64) * (40.0 * k + j as f64).sin()
        }
    });
    let given = std::env::var("UQ_RANGE").is_ok();
    let opts = PdfOptions {
        range: if given { Some((0.2, 0.4)) } else { None },
        ..PdfOptions::default()
    };
    let reps = std::env::var("UQ_REPS")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(20);
    let (t, p) = time(reps, || surrogate_pdf(&basis, &coef, &opts).unwrap());
    eprintln!("surrogate_pdf (given range: {given}) {t}, clipped {}", p.clipped);
}
