//! `wheelrail bench --adaptive`: the adaptive study at its defaults (target
//! 0.05, budget 1000, seed 1) for the paper's twelve presets and `all`, one
//! study each, as a markdown table: runs, rounds, wall seconds, the largest
//! stated error, how many times are shown from direct runs (and of those
//! from the one input's grid of quantiles), and from which
//! round on the runs only added to the direct sample, at the integrator's
//! default tolerance (the figures of docs/adaptive.md).

use super::args::BenchArgs;
use super::output::say;
use super::progress::{check_interrupted, Ui};
use std::time::Instant;
use wheelrail::error::Result;
use wheelrail::study::{adaptive_study, StudyConfig, PRESETS};

pub fn bench_adaptive(args: &BenchArgs, ui: Ui) -> Result<()> {
    say("| preset | runs | rounds | seconds | largest stated error | times from direct runs | of them from the grid | sampling only from round |")?;
    say("|---|---|---|---|---|---|---|---|")?;
    let names = PRESETS.iter().map(|(name, _)| *name).chain(["all"]);
    for name in names {
        let config = StudyConfig {
            preset: Some(name.to_string()),
            adaptive: true,
            rtol: args.model.rtol,
            atol: args.model.atol,
            ..StudyConfig::default()
        };
        let bar = ui.bar(&format!("bench --adaptive {name}"), config.max_runs);
        let start = Instant::now();
        let r = adaptive_study(&config, &bar.stage(0, 0))?;
        let secs = start.elapsed().as_secs_f64();
        drop(bar);
        check_interrupted()?;
        let worst = r.pdf_error.iter().copied().fold(0.0, f64::max);
        let sampled = r.pdf_method.iter().filter(|m| **m != "surrogate").count();
        let gridded = r.pdf_method.iter().filter(|m| **m == "grid").count();
        let rounds: Vec<String> = r.rounds.iter().map(usize::to_string).collect();
        let loose = r
            .rounds_atol
            .iter()
            .position(|&a| a != r.rounds_atol[0])
            .map_or("–".to_string(), |k| (k + 1).to_string());
        say(&format!(
            "| {name} | {} | {} ({}) | {secs:.1} | {worst:.4} | {sampled} / {} | {gridded} | {loose} |",
            r.runs,
            r.rounds.len(),
            rounds.join(" + "),
            r.t.len()
        ))?;
    }
    Ok(())
}
