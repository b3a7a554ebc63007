//! The accuracy criterion on a random draw of settings, with its worst
//! cases (docs/integrator.md, "The accuracy criterion"):
//! `cargo run --release --example accuracy_draw -- [SEED] [SETTINGS] [WORST]`
//! (defaults: the test's seed 20, 200 settings, the 12 worst printed).

#[path = "../tests/integration/accuracy_support.rs"]
mod accuracy_support;

use accuracy_support::{draw, judge_all, line, CRITERION};

fn main() {
    let args: Vec<u64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("a number"))
        .collect();
    let seed = args.first().copied().unwrap_or(20);
    let n = args.get(1).copied().unwrap_or(200) as usize;
    let shown = args.get(2).copied().unwrap_or(12) as usize;
    let started = std::time::Instant::now();
    let outcomes = judge_all(&draw(seed, n));
    let mut order: Vec<usize> = (0..n).collect();
    let key = |i: &usize| {
        let o = &outcomes[*i];
        if o.passes() {
            o.worst
        } else {
            f64::INFINITY
        }
    };
    order.sort_by(|a, b| {
        key(b)
            .total_cmp(&key(a))
            .then(outcomes[*b].worst.total_cmp(&outcomes[*a].worst))
    });
    let failed = outcomes.iter().filter(|o| !o.passes()).count();
    println!(
        "seed {seed}: {n} settings, {failed} miss the criterion ({CRITERION:e} where F_n ≥ 5 % of static; intervals within a sample), {:.1} s",
        started.elapsed().as_secs_f64()
    );
    for &i in order.iter().take(shown) {
        let mark = if outcomes[i].passes() { " " } else { "✗" };
        println!("{mark} {}", line(i, &outcomes[i]));
    }
    let with_loss = outcomes.iter().filter(|o| o.intervals > 0).count();
    let worst_anywhere = outcomes.iter().map(|o| o.worst_anywhere).fold(0.0, f64::max);
    println!(
        "{with_loss} settings lose contact; worst |Δμ| over every sample (no floor): {worst_anywhere:.2e}"
    );
}
