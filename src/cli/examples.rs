//! The examples each subcommand's `--help` ends with.

pub const PARAMS: &str = "\
Examples:
  wheelrail params
  wheelrail params --format json";

pub const SIMULATE: &str = "\
Examples:
  wheelrail simulate --series mu_total,F_n --format csv --out run.csv
  wheelrail simulate --set train_speed=30 --set marr=40e-6";

pub const PCE: &str = "\
Examples:
  wheelrail pce --preset marr                          # the paper's one-parameter case: S = 5, Q = 15
  wheelrail pce --preset marr+lateral --output F_n --format csv > stats.csv
  wheelrail pce --uncertain marr,train_speed --delta 0.2 --alpha 0 --beta 0 --pdf-csv pdf.csv
  wheelrail pce --preset sleeper_distance --adaptive  # refine until each time's PDF states its error
  wheelrail pce --config study.json --seed 7          # the page's view state; flags override it

The flags alone run the paper's method (its surrogate, no stated error of the PDF); --adaptive
runs the adaptive study, which the page runs by default: it validates the surrogate with fresh
runs and states each time's KS error (--target-error, --max-runs). A study file or page link
means what it means in the page: without \"adaptive\": false (adaptive=0 in a link) it is adaptive.

Progress goes to stderr when it is a terminal (--quiet hides it); Ctrl-C stops and writes nothing.";

pub const MC: &str = "\
Examples:
  wheelrail mc --preset marr --runs 500
  wheelrail mc --preset sleeper_distance --runs 2000 --format csv --out mc.csv

Progress goes to stderr when it is a terminal (--quiet hides it); Ctrl-C stops and writes nothing.";

pub const FFT: &str = "\
Examples:
  wheelrail fft --series z_r --t0 1.7 --t1 4           # roughness 40 Hz, sleepers 33.3 Hz
  wheelrail fft --series z_r --preset sleeper_distance --format csv > spectrum.csv
  wheelrail fft --config study.json                    # the page's FFT settings and uncertain inputs";

pub const BENCH: &str = "\
Examples:
  wheelrail bench
  wheelrail bench --repeat 5 --preset marr
  wheelrail bench --adaptive                   # every paper preset and all, adaptive (minutes)";

pub const URL: &str = "\
Examples:
  wheelrail url study.json                             # http://127.0.0.1:8080/?preset=marr&u=marr:0.5:1&…
  wheelrail url result.json --base https://example.org/wheelrail/";

pub const CONFIG: &str = "\
Examples:
  wheelrail config --from-url 'http://127.0.0.1:8080/?preset=a%2Bb&u=a:0.5:1,b:0.5:1' > study.json
  wheelrail pce --config study.json

A link without adaptive=0 is the page's default, the adaptive study, and so is the file it gives.";

pub const COMPLETIONS: &str = "\
Examples:
  wheelrail completions bash > ~/.local/share/bash-completion/completions/wheelrail
  wheelrail completions zsh > ~/.zfunc/_wheelrail
  wheelrail completions fish > ~/.config/fish/completions/wheelrail.fish";

pub const PLOT: &str = "\
Examples:
  wheelrail plot --chart pdf --preset marr --out marr-pdf.svg
  wheelrail plot --chart sobol --preset marr+lateral --width 1200 --height 600 --out sobol.svg
  wheelrail plot --chart series --config study.json --out series.svg   # the page's study file";

pub const LESSON: &str = "\
Examples:
  wheelrail lesson check lessons/*.md                  # every claim measured; exit 1 names a false one
  wheelrail lesson list lessons/*.md";

pub const LESSON_CHECK: &str = "\
Examples:
  wheelrail lesson check lessons/*.md
  wheelrail lesson check lessons/02-wiggles.md --format json

Each claim prints as FILE:LINE: ID: measured VALUE, expected EXPECTATION: holds.
Exit 0: every claim holds; 1: some claim does not (each is named on stderr);
2: a file is malformed, named as FILE:LINE: what is wrong (see docs/lessons.md).";

pub const LESSON_LIST: &str = "\
Examples:
  wheelrail lesson list lessons/*.md                   # [{id, title, goals, level, minutes, file}]";
