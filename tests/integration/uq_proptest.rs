//! Random (α, β, n, p, Q, scheme, seed, PDF options) configurations, valid
//! or not, through the whole uq pipeline: each must give finite statistics
//! or an Error naming a known field — never a panic, never a NaN.
//! Cases come from a fixed seed; set WHEELRAIL_FRESH_PROPTEST=1 for new ones.

use nalgebra::DMatrix;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use wheelrail::error::Error;
use wheelrail::uq::basis::PceBasis;
use wheelrail::uq::compare::{ks_statistic, wasserstein1};
use wheelrail::uq::design::{collocation_points, Scheme};
use wheelrail::uq::fit::Collocation;
use wheelrail::uq::jacobi::Jacobi;
use wheelrail::uq::pdf::{empirical_pdf, surrogate_pdf, PdfOptions};
use wheelrail::uq::statistics;

const FIELDS: [&str; 10] = [
    "alpha",
    "beta",
    "uncertain",
    "order",
    "points",
    "bins",
    "samples",
    "range",
    "coefficients",
    "output",
];

#[derive(Debug, Clone)]
struct Config {
    alpha: f64,
    beta: f64,
    n: usize,
    order: usize,
    q: usize,
    scheme: Scheme,
    seed: u64,
    t_len: usize,
    opts: PdfOptions,
}

fn exponent() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -0.99f64..6.0,
        1 => Just(0.0),
        1 => Just(1.0),
        1 => Just(-1.0),
        1 => Just(f64::NAN),
        1 => Just(2000.0),
        1 => -0.999_999f64..-0.99,
    ]
}

fn config() -> impl Strategy<Value = Config> {
    let scheme = prop_oneof![
        Just(Scheme::Hammersley),
        Just(Scheme::Halton),
        Just(Scheme::Random),
        Just(Scheme::Gauss)
    ];
    let range = prop_oneof![
        3 => Just(None),
        2 => (-2.0f64..2.0, 0.0f64..3.0).prop_map(|(lo, w)| Some((lo, lo + w))),
        1 => Just(Some((f64::NAN, 1.0))),
    ];
    (
        (
            exponent(),
            exponent(),
            prop_oneof![1 => Just(0usize), 6 => 1usize..4],
            0usize..6,
            0usize..90,
            scheme,
            any::<u64>(),
        ),
        (1usize..5, 0usize..30, 0usize..400, range, any::<u64>()),
    )
        .prop_map(
            |((alpha, beta, n, order, q, scheme, seed), (t_len, bins, samples, range, pdf_seed))| Config {
                alpha,
                beta,
                n,
                order,
                q,
                scheme,
                seed,
                t_len,
                opts: PdfOptions {
                    bins,
                    samples,
                    range,
                    seed: pdf_seed,
                    // the adaptive study's grid (one input) in half the cases
                    grid: pdf_seed % 2 == 0,
                },
            },
        )
}

/// A smooth model output over "time" for the collocation runs.
fn model(z: &[f64], t: usize) -> f64 {
    let s = 1.0 + t as f64;
    z.iter()
        .enumerate()
        .map(|(k, v)| (0.3 * s * v).exp() / (1.0 + k as f64))
        .sum::<f64>()
        + 0.1 * s
}

fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn run(c: &Config) -> Result<(), Error> {
    let dims = (0..c.n)
        .map(|k| Jacobi::new(c.alpha, c.beta + 0.5 * k as f64 * c.beta.abs().min(1.0)))
        .collect::<Result<Vec<_>, _>>()?;
    let basis = PceBasis::new(dims.clone(), c.order)?;
    let pts = collocation_points(c.scheme, &dims, c.q, c.order, c.seed)?;
    assert!(
        pts.iter().flatten().all(|z| z.abs() <= 1.0),
        "design points outside [-1, 1]"
    );
    let col = Collocation::new(basis.clone(), pts.clone())?;
    assert!(col.cond().is_finite() && col.cond() >= 1.0 - 1e-12);
    let y = DMatrix::from_fn(pts.len(), c.t_len, |i, t| model(&pts[i], t));
    let coef = col.fit(&y)?;
    let mean = statistics::mean(&coef);
    let std = statistics::std(&coef);
    let (s1, st) = statistics::sobol_indices(&basis, &coef);
    let loo = statistics::loo_error(&col, &y, &coef)?;
    assert!(all_finite(&mean) && all_finite(&std) && all_finite(&loo));
    assert!(loo.iter().all(|&v| v >= 0.0));
    for (f, t) in s1.iter().zip(&st) {
        assert!(
            f.iter().chain(t).all(|v| (0.0..=1.0).contains(v)),
            "Sobol indices outside [0, 1]"
        );
        assert!(
            f.iter().zip(t).all(|(a, b)| a <= &(b + 1e-12)),
            "first-order above total"
        );
    }
    let pdf = surrogate_pdf(&basis, &coef, &c.opts)?;
    assert_eq!(pdf.edges.len(), c.opts.bins + 1);
    assert!(all_finite(&pdf.edges) && pdf.edges.windows(2).all(|w| w[0] < w[1]));
    assert_eq!(pdf.samples_total, c.opts.samples * c.t_len);
    for (t, col) in pdf.density.iter().enumerate() {
        let sum: f64 = col.iter().sum();
        assert!(
            all_finite(col) && ((sum - 1.0).abs() < 1e-9 || sum == 0.0),
            "column {t} sums to {sum}"
        );
        assert!(pdf.p05[t] <= pdf.p50[t] && pdf.p50[t] <= pdf.p95[t]);
    }
    // The Monte Carlo path on the collocation runs themselves.
    let emp = empirical_pdf(&y, &c.opts)?;
    assert!(all_finite(&emp.p50));
    let a: Vec<f64> = y.column(0).iter().copied().collect();
    let w = wasserstein1(&a, &pdf.p50);
    let ks = ks_statistic(&a, &pdf.p50);
    assert!(w.is_finite() && (0.0..=1.0).contains(&ks));
    Ok(())
}

/// Cases from a fixed seed, so CI cannot flake; `WHEELRAIL_FRESH_PROPTEST=1`
/// draws new ones (proptest prints a failing case's seed to replay it).
fn seed() -> RngSeed {
    if std::env::var_os("WHEELRAIL_FRESH_PROPTEST").is_some() {
        RngSeed::Random
    } else {
        RngSeed::Fixed(20)
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, rng_seed: seed(), ..ProptestConfig::default() })]

    #[test]
    fn any_configuration_gives_finite_results_or_names_a_field(c in config()) {
        if let Err(e) = run(&c) {
            prop_assert!(FIELDS.contains(&e.field.as_str()), "unexpected field in {e} for {c:?}");
            prop_assert!(!e.message.is_empty());
        }
    }

    #[test]
    fn inverse_cdf_stays_inside_and_inverts(alpha in -0.9f64..50.0, beta in -0.9f64..50.0, u in 0.0f64..=1.0) {
        let j = Jacobi::new(alpha, beta).unwrap();
        let z = j.inverse_cdf(u);
        prop_assert!((-1.0..=1.0).contains(&z));
        // u must fall within the probability of the doubles around z: with an
        // exponent near −1 almost all mass sits within a few doubles of ±1
        // (β = −0.987 puts u = 0.13 at ζ + 1 ≈ 1e-70), so the CDF jumps there.
        let (below, above) = (j.cdf(z.next_down().max(-1.0)), j.cdf(z.next_up().min(1.0)));
        prop_assert!(below - 1e-6 <= u && u <= above + 1e-6,
            "α={alpha} β={beta} u={u} z={z}: cdf between {below} and {above}");
    }
}
