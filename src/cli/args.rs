//! The command line of docs/MODEL.md §15, as clap derives it.

use super::examples;
use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "wheelrail",
    version,
    about = "Wheel–rail dynamics with a 3-D friction model and polynomial-chaos uncertainty (see README.md)"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
    /// No progress bar on stderr (it is shown only when stderr is a terminal).
    #[arg(long, global = true)]
    pub quiet: bool,
}

#[derive(Subcommand)]
pub enum Command {
    /// Every parameter: id, symbol, unit, default, range, meaning.
    #[command(after_help = examples::PARAMS)]
    Params(ParamsArgs),
    /// One deterministic run; every output at every sample.
    #[command(after_help = examples::SIMULATE)]
    Simulate(SimulateArgs),
    /// Polynomial chaos by collocation: statistics, Sobol indices, PDFs over time.
    #[command(after_help = examples::PCE)]
    Pce(StudyArgs),
    /// The same statistics by direct Monte Carlo, to judge the surrogate.
    #[command(after_help = examples::MC)]
    Mc(McArgs),
    /// Amplitude spectrum of an output (and its spread under uncertainty).
    #[command(after_help = examples::FFT)]
    Fft(FftArgs),
    /// Times the default run and a PCE study (median of repeated runs).
    #[command(after_help = examples::BENCH)]
    Bench(BenchArgs),
    /// The web page's link for a study file (the page's view state).
    #[command(after_help = examples::URL)]
    Url(UrlArgs),
    /// The study file (view state, JSON) of a web page link.
    #[command(after_help = examples::CONFIG)]
    Config(ConfigArgs),
    /// A shell completion script on stdout.
    #[command(after_help = examples::COMPLETIONS)]
    Completions(CompletionsArgs),
    /// One of the page's charts as SVG (the same drawing code as the page).
    #[command(after_help = examples::PLOT)]
    Plot(PlotArgs),
    /// Lessons (docs/lessons.md): check every claim against the model, or list them.
    #[command(after_help = examples::LESSON)]
    Lesson(LessonArgs),
}

#[derive(Clone, Copy, ValueEnum)]
pub enum TableFormat {
    Json,
    Text,
    /// The table of docs/MODEL.md §2.
    Markdown,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum SeriesFormat {
    Json,
    Csv,
}

/// How a study's report is written: the whole report, or its statistics as a table.
#[derive(Clone, Copy, ValueEnum)]
pub enum ReportFormat {
    Json,
    Csv,
}

#[derive(Args)]
pub struct ParamsArgs {
    #[arg(long, value_enum, default_value = "text")]
    pub format: TableFormat,
}

/// Model parameters and solver tolerances, shared by every subcommand that runs the model.
#[derive(Args, Clone)]
pub struct ModelArgs {
    /// Set a parameter, e.g. --set train_speed=30 (repeatable).
    #[arg(long = "set", value_name = "ID=VALUE")]
    pub set: Vec<String>,
    /// Relative tolerance of the integrator.
    #[arg(long)]
    pub rtol: Option<f64>,
    /// Absolute tolerance of the integrator.
    #[arg(long)]
    pub atol: Option<f64>,
}

#[derive(Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// The integrator: rodas5p (the default, L-stable) or dopri5 (Dormand–Prince 5(4), the paper's ode45).
    #[arg(long)]
    pub method: Option<String>,
    /// Comma-separated output ids (default: all).
    #[arg(long, value_delimiter = ',')]
    pub series: Vec<String>,
    #[arg(long, value_enum, default_value = "json")]
    pub format: SeriesFormat,
    /// Write to FILE instead of stdout, whole or not at all (a link's target is
    /// replaced, the link kept; a FIFO, a device or /dev/stdout is written in place; `-` is stdout).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The most memory the command may take, e.g. 2G or 500M (default: 3/4 of
    /// the memory available); a study estimated above it is refused before it runs.
    #[arg(long, value_name = "SIZE")]
    pub max_memory: Option<String>,
}

/// The uncertainty study options of `pce` (and of `mc` and `fft`).
#[derive(Args, Clone)]
pub struct UqArgs {
    /// A study file: the page's view state (`wheelrail.getState()`, or its
    /// "Whole result (JSON)" download), `-` for stdin; the flags given override it.
    /// As in the page, a file without `"adaptive": false` is the adaptive study.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// One of the paper's twelve cases, e.g. marr or marr+track_stiffness+sleeper_distance.
    #[arg(long, conflicts_with = "uncertain")]
    pub preset: Option<String>,
    /// Comma-separated uncertain ids (the paper's, or any scalar parameter id).
    #[arg(long, value_delimiter = ',')]
    pub uncertain: Vec<String>,
    /// Relative spread δ: p = p_nominal·(1 + δζ), ζ in [−1, 1].
    #[arg(long)]
    pub delta: Option<f64>,
    /// Jacobi α (Beta weight exponent on 1 − ζ).
    #[arg(long)]
    pub alpha: Option<f64>,
    /// Jacobi β (Beta weight exponent on 1 + ζ).
    #[arg(long)]
    pub beta: Option<f64>,
    /// Total polynomial order p.
    #[arg(long)]
    pub order: Option<usize>,
    /// Number of collocation points Q (default 3S for one parameter, else 2S).
    #[arg(long)]
    pub points: Option<usize>,
    #[arg(long)]
    pub scheme: Option<String>,
    #[arg(long)]
    pub seed: Option<u64>,
    /// The output whose distribution is studied (an id of `simulate --series`).
    #[arg(long)]
    pub output: Option<String>,
    /// Histogram bins of the PDF over time.
    #[arg(long)]
    pub bins: Option<usize>,
    /// Surrogate samples per time for the PDF and quantiles.
    #[arg(long)]
    pub samples: Option<usize>,
    /// PDF value range LO,HI (default: 0.5–99.5 % quantiles over all times).
    #[arg(long, value_delimiter = ',', num_args = 1)]
    pub range: Vec<f64>,
    /// The adaptive study (the page's default; without it, the paper's method):
    /// validate the surrogate's distribution with fresh runs and refine until
    /// every time's stated KS error is within the target.
    #[arg(long)]
    pub adaptive: bool,
    /// Adaptive: the KS error every time's PDF should reach, in (0, 1) (default 0.05).
    #[arg(long)]
    pub target_error: Option<f64>,
    /// Adaptive: the budget, every simulation counted (default 1000).
    #[arg(long)]
    pub max_runs: Option<usize>,
    /// Adaptive (pce and plot; mc and fft refuse it): where no validated
    /// surrogate gives the Sobol indices, run a pick-freeze design for
    /// first-order and total indices with the runs the budget (--max-runs)
    /// has left (a study file's "sobol_total", the page's box).
    #[arg(long)]
    pub sobol_total: bool,
}

#[derive(Args)]
pub struct StudyArgs {
    #[command(flatten)]
    pub uq: UqArgs,
    #[command(flatten)]
    pub model: ModelArgs,
    /// json: the whole report; csv: the statistics over time (or the spectrum), one row per time.
    #[arg(long, value_enum, default_value = "json")]
    pub format: ReportFormat,
    /// Write to FILE instead of stdout, only once the study is complete (as simulate's --out).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Also write the PDF over time as a long table t,bin_lo,bin_hi,density (pce and mc).
    #[arg(long, value_name = "FILE")]
    pub pdf_csv: Option<PathBuf>,
    /// The most memory the command may take, e.g. 2G or 500M (default: 3/4 of
    /// the memory available); a study estimated above it is refused before it runs.
    #[arg(long, value_name = "SIZE")]
    pub max_memory: Option<String>,
}

#[derive(Args)]
pub struct McArgs {
    #[command(flatten)]
    pub study: StudyArgs,
    /// Number of direct simulations.
    #[arg(long)]
    pub runs: Option<usize>,
}

#[derive(Args)]
pub struct FftArgs {
    /// The output to transform, e.g. z_r (default: the study file's, else z_r).
    #[arg(long)]
    pub series: Option<String>,
    /// Window start (s).
    #[arg(long)]
    pub t0: Option<f64>,
    /// Window end (s).
    #[arg(long)]
    pub t1: Option<f64>,
    #[arg(long)]
    pub window: Option<String>,
    /// How many peaks to report.
    #[arg(long)]
    pub peaks: Option<usize>,
    #[command(flatten)]
    pub study: StudyArgs,
}

#[derive(Args)]
pub struct BenchArgs {
    /// Repetitions of each measurement (the median is reported).
    #[arg(long, default_value_t = 20)]
    pub repeat: usize,
    /// The PCE preset to time end to end.
    #[arg(long, default_value = "marr+track_stiffness+sleeper_distance")]
    pub preset: String,
    /// Instead: the adaptive study of every paper preset and `all`, once each (minutes).
    #[arg(long)]
    pub adaptive: bool,
    #[command(flatten)]
    pub model: ModelArgs,
}

#[derive(Args)]
pub struct UrlArgs {
    /// The study file (view state JSON, or the page's whole-result download); `-` for stdin.
    pub file: PathBuf,
    /// The page's address.
    #[arg(long, default_value = "http://127.0.0.1:8080/")]
    pub base: String,
}

#[derive(Args)]
pub struct ConfigArgs {
    /// A page link (or its query string) to turn into a study file.
    #[arg(long = "from-url", value_name = "URL")]
    pub from_url: String,
}

#[derive(Args)]
pub struct CompletionsArgs {
    pub shell: clap_complete::Shell,
}

#[derive(Args)]
pub struct PlotArgs {
    /// Which chart: pdf, series, fft, sobol or loo.
    #[arg(long)]
    pub chart: String,
    /// Width of the SVG in pixels.
    #[arg(long)]
    pub width: Option<u32>,
    /// Height of the SVG in pixels.
    #[arg(long)]
    pub height: Option<u32>,
    /// The SVG file to write (a file's name must end in .svg; `-` is stdout; required).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The most memory the command may take, e.g. 2G or 500M (default: 3/4 of
    /// the memory available); a study estimated above it is refused before it runs.
    #[arg(long, value_name = "SIZE")]
    pub max_memory: Option<String>,
    #[command(flatten)]
    pub uq: UqArgs,
    #[command(flatten)]
    pub model: ModelArgs,
}

#[derive(Args)]
pub struct LessonArgs {
    #[command(subcommand)]
    pub command: LessonCommand,
}

#[derive(Subcommand)]
pub enum LessonCommand {
    /// Measures every claim of the files; exit 1 if one does not hold, 2 if a file is malformed.
    #[command(after_help = examples::LESSON_CHECK)]
    Check(LessonCheckArgs),
    /// The lessons' id, title, goals, level, minutes and file, as JSON.
    #[command(after_help = examples::LESSON_LIST)]
    List(LessonListArgs),
}

#[derive(Clone, Copy, ValueEnum)]
pub enum LessonFormat {
    /// One line per claim, then a count.
    Text,
    Json,
}

#[derive(Args)]
pub struct LessonCheckArgs {
    /// Lesson files (Markdown), e.g. lessons/*.md.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    #[arg(long, value_enum, default_value = "text")]
    pub format: LessonFormat,
}

#[derive(Args)]
pub struct LessonListArgs {
    /// Lesson files (Markdown), e.g. lessons/*.md.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
}
