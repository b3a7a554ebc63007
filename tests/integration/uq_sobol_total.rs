//! Total (and first-order) Sobol indices with intervals, against closed
//! forms: Ishigami's function and Sobol's g-function. Both estimators
//! (`uq::pick_freeze`, `uq::sobol_total`) at the fixed seeds 1..=20: at
//! least 90 % of the intervals hold the closed form (each index's at ≥ 80 %
//! of the seeds), and the invariants 0 ≤ S ≤ 1, S1 ≤ ST, Σ S1 ≤ 1 hold at
//! every seed.

use nalgebra::DMatrix;
use wheelrail::uq::basis::PceBasis;
use wheelrail::uq::fit::Collocation;
use wheelrail::uq::jacobi::Jacobi;
use wheelrail::uq::pick_freeze::{
    ab_points, b_point, b_points, pick_freeze_indices, PickFreezeSobol, MIN_ROWS,
};
use wheelrail::uq::sobol_total::{surrogate_sobol, validate, Q2_MIN};

/// The fixed seeds every coverage is counted over.
fn seeds() -> std::ops::RangeInclusive<u64> {
    1..=20
}

/// Ishigami at ζ ∈ [−1, 1]³ (x = πζ), a = 7, b = 0.1.
fn ishigami(z: &[f64]) -> f64 {
    let x: Vec<f64> = z.iter().map(|v| std::f64::consts::PI * v).collect();
    x[0].sin() + 7.0 * x[1].sin().powi(2) + 0.1 * x[2].powi(4) * x[0].sin()
}

/// (S1, ST) in closed form (Sobol & Levitan 1999).
fn ishigami_truth() -> (Vec<f64>, Vec<f64>) {
    let (a, b, pi4) = (7.0f64, 0.1f64, std::f64::consts::PI.powi(4));
    let v1 = 0.5 * (1.0 + b * pi4 / 5.0).powi(2);
    let v2 = a * a / 8.0;
    let v13 = b * b * pi4 * pi4 * (1.0 / 18.0 - 1.0 / 50.0);
    let v = v1 + v2 + v13;
    (vec![v1 / v, v2 / v, 0.0], vec![(v1 + v13) / v, v2 / v, v13 / v])
}

const G_A: [f64; 4] = [0.0, 1.0, 4.5, 9.0];

/// Sobol's g-function at ζ ∈ [−1, 1]^4 (x = (ζ + 1)/2).
fn g_function(z: &[f64]) -> f64 {
    z.iter()
        .zip(G_A)
        .map(|(v, a)| ((2.0 * v).abs() + a) / (1.0 + a))
        .product()
}

/// V_i = 1/(3(1 + a_i)²), V = Π(1 + V_i) − 1, S1 = V_i/V, ST = V_i Π_{j≠i}(1 + V_j)/V.
fn g_truth() -> (Vec<f64>, Vec<f64>) {
    let vi: Vec<f64> = G_A.iter().map(|a| 1.0 / (3.0 * (1.0 + a) * (1.0 + a))).collect();
    let prod: f64 = vi.iter().map(|v| 1.0 + v).product();
    let v = prod - 1.0;
    let first = vi.iter().map(|x| x / v).collect();
    let total = vi.iter().map(|x| x * prod / (1.0 + x) / v).collect();
    (first, total)
}

fn uniform_points(d: usize, n: usize, seed: u64) -> Vec<Vec<f64>> {
    b_points(
        &vec![Jacobi::uniform(); d],
        n,
        seed.wrapping_mul(0x9e37_79b9) ^ 0x5eed,
    )
}

fn column(points: &[Vec<f64>], f: fn(&[f64]) -> f64) -> DMatrix<f64> {
    DMatrix::from_fn(points.len(), 1, |i, _| f(&points[i]))
}

fn pick_freeze(d: usize, n: usize, seed: u64, f: fn(&[f64]) -> f64) -> PickFreezeSobol {
    let a = uniform_points(d, n, seed);
    let b = b_points(&vec![Jacobi::uniform(); d], n, seed);
    let ab = ab_points(&a, &b);
    pick_freeze_indices(&column(&a, f), &column(&b, f), &column(&ab, f), seed).unwrap()
}

/// Which intervals hold the truth (S1 of each input, then ST of each);
/// asserts the invariants.
fn check(
    name: &str,
    first: &[Vec<f64>],
    first_ci: &[Vec<[f64; 2]>],
    total: &[Vec<f64>],
    total_ci: &[Vec<[f64; 2]>],
    truth: &(Vec<f64>, Vec<f64>),
) -> Vec<bool> {
    let d = first.len();
    let mut held = vec![false; 2 * d];
    let (mut lo_sum, mut sum) = (0.0, 0.0);
    for k in 0..first.len() {
        let (s1, st) = (first[k][0], total[k][0]);
        let ([l1, h1], [lt, ht]) = (first_ci[k][0], total_ci[k][0]);
        assert!(
            0.0 <= l1 && l1 <= s1 && s1 <= h1 && h1 <= 1.0,
            "{name} S1_{k}: {l1} {s1} {h1}"
        );
        assert!(
            0.0 <= lt && lt <= st && st <= ht && ht <= 1.0,
            "{name} ST_{k}: {lt} {st} {ht}"
        );
        assert!(s1 <= st, "{name}: S1_{k} = {s1} > ST = {st}");
        held[k] = l1 <= truth.0[k] && truth.0[k] <= h1;
        held[d + k] = lt <= truth.1[k] && truth.1[k] <= ht;
        lo_sum += l1;
        sum += s1;
    }
    assert!(sum <= 1.0 + 1e-12, "{name}: Σ S1 = {sum} > 1");
    assert!(
        lo_sum <= 1.0,
        "{name}: Σ S1 above 1 beyond its intervals ({lo_sum})"
    );
    held
}

/// At least 90 % of all the intervals over the seeds hold the closed form,
/// and each index's at ≥ 80 % of the seeds: the bootstrap's intervals of a
/// small total index are narrower than its spread over the seeds
/// (docs/adaptive.md, "How it is checked").
fn coverage(name: &str, seeds_held: impl Iterator<Item = Vec<bool>>) {
    let runs: Vec<Vec<bool>> = seeds_held.collect();
    let (n, per) = (runs.len(), runs[0].len());
    let each: Vec<usize> = (0..per).map(|i| runs.iter().filter(|h| h[i]).count()).collect();
    let (held, all) = (each.iter().sum::<usize>(), n * per);
    eprintln!("{name}: {held} of {all} intervals hold the closed form; per index (S1…, ST…) {each:?} of {n}");
    assert!(
        held * 100 >= 90 * all,
        "{name}: {held} of {all} intervals hold the closed form"
    );
    for (i, &h) in each.iter().enumerate() {
        assert!(
            h * 10 >= 8 * n,
            "{name}: index {i}'s interval holds at {h} of {n} seeds"
        );
    }
}

#[test]
fn the_closed_forms_are_the_literatures() {
    let (s1, st) = ishigami_truth();
    for (got, want) in [(s1[0], 0.3139), (s1[1], 0.4424), (st[0], 0.5576), (st[2], 0.2437)] {
        assert!((got - want).abs() < 1e-4, "{got} vs {want}");
    }
    // The g-function's with a = (0, 1, 4.5, 9): S1 = 0.7165, 0.1791, 0.0237, 0.0072.
    let (s1, _) = g_truth();
    for (got, want) in s1.iter().zip([0.7165, 0.1791, 0.0237, 0.0072]) {
        assert!((got - want).abs() < 1e-4, "{got} vs {want}");
    }
}

#[test]
fn pick_freeze_intervals_cover_ishigami() {
    let truth = ishigami_truth();
    coverage(
        "ishigami",
        seeds().map(|seed| {
            let s = pick_freeze(3, 1000, seed, ishigami);
            check("ishigami", &s.first, &s.first_ci, &s.total, &s.total_ci, &truth)
        }),
    );
    // The fewest rows the study runs a design with.
    coverage(
        "ishigami, 100 rows",
        seeds().map(|seed| {
            let s = pick_freeze(3, MIN_ROWS, seed, ishigami);
            check("ishigami", &s.first, &s.first_ci, &s.total, &s.total_ci, &truth)
        }),
    );
}

#[test]
fn pick_freeze_intervals_cover_the_g_function() {
    let truth = g_truth();
    coverage(
        "g",
        seeds().map(|seed| {
            let s = pick_freeze(4, 1000, seed, g_function);
            check("g", &s.first, &s.first_ci, &s.total, &s.total_ci, &truth)
        }),
    );
    coverage(
        "g, 100 rows",
        seeds().map(|seed| {
            let s = pick_freeze(4, MIN_ROWS, seed, g_function);
            check("g", &s.first, &s.first_ci, &s.total, &s.total_ci, &truth)
        }),
    );
}

/// Any worker computes B point i alone, as the whole B gives it.
#[test]
fn one_b_point_is_the_whole_designs() {
    let dims = vec![
        Jacobi::uniform(),
        Jacobi::new(2.0, 0.5).unwrap(),
        Jacobi::uniform(),
    ];
    let all = b_points(&dims, 50, 7);
    for i in [0, 1, 17, 49] {
        assert_eq!(b_point(&dims, i, 7), all[i]);
    }
}

#[test]
fn pick_freeze_refuses_mismatched_runs_and_is_deterministic() {
    let y = DMatrix::from_element(MIN_ROWS, 2, 1.0);
    let e = pick_freeze_indices(&y, &y.rows(0, MIN_ROWS - 1).into_owned(), &y, 1).unwrap_err();
    assert_eq!(e.field, "runs");
    let mut bad = y.clone();
    bad[(3, 1)] = f64::NAN;
    assert_eq!(pick_freeze_indices(&y, &y, &bad, 1).unwrap_err().field, "output");
    // Constant responses: no variance to share, every index 0.
    let s = pick_freeze_indices(&y, &y, &y, 1).unwrap();
    assert!(s.first.iter().chain(&s.total).flatten().all(|&v| v == 0.0));
    assert_eq!(pick_freeze(3, 200, 5, ishigami), pick_freeze(3, 200, 5, ishigami));
}

/// A least-squares PCE of order `order` fitted on `n` random points,
/// validated at 200 others; the indices and intervals where Q² passes.
fn surrogate_case(
    d: usize,
    order: usize,
    n: usize,
    seed: u64,
    f: fn(&[f64]) -> f64,
) -> Option<(f64, wheelrail::uq::sobol_total::SurrogateSobol)> {
    let dims = vec![Jacobi::uniform(); d];
    let basis = PceBasis::new(dims, order).unwrap();
    let train = uniform_points(d, n, seed);
    let coef = Collocation::new(basis.clone(), train.clone())
        .unwrap()
        .fit(&column(&train, f))
        .unwrap();
    let valid = uniform_points(d, 200, seed + 1000);
    let mut psi = vec![0.0; basis.size()];
    let pred = DMatrix::from_fn(valid.len(), 1, |i, _| {
        basis.eval(&valid[i], &mut psi).unwrap();
        psi.iter().zip(coef.column(0).iter()).map(|(a, b)| a * b).sum()
    });
    let v = validate(&column(&valid, f), &pred);
    (v.q2[0] >= Q2_MIN).then(|| (v.q2[0], surrogate_sobol(&basis, &coef, &v.rho)))
}

#[test]
fn surrogate_intervals_cover_ishigami() {
    let truth = ishigami_truth();
    coverage(
        "ishigami surrogate",
        seeds().map(|seed| {
            let (_, s) = surrogate_case(3, 7, 400, seed, ishigami).expect("Q² passes at order 7");
            check(
                "ishigami surrogate",
                &s.first,
                &s.first_ci,
                &s.total,
                &s.total_ci,
                &truth,
            )
        }),
    );
}

#[test]
fn surrogate_intervals_cover_the_g_function() {
    let truth = g_truth();
    coverage(
        "g surrogate",
        seeds().map(|seed| {
            let (_, s) = surrogate_case(4, 4, 400, seed, g_function).expect("Q² passes at order 4");
            check(
                "g surrogate",
                &s.first,
                &s.first_ci,
                &s.total,
                &s.total_ci,
                &truth,
            )
        }),
    );
}

/// A surrogate that does not explain the variance is refused: Ishigami at
/// order 2 (its sin² and x³⁴ parts are missed).
#[test]
fn a_poor_surrogate_is_refused() {
    assert!(seeds().all(|seed| surrogate_case(3, 2, 100, seed, ishigami).is_none()));
}
