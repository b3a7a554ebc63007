//! Studies: the model, the uncertain inputs and the polynomial chaos put
//! together. This is the whole surface the CLI and the wasm boundary call:
//! a [`StudyConfig`] (from JSON or flags) becomes a [`StudyPlan`] whose
//! collocation points run one by one, in any order, anywhere (rayon
//! natively, web workers in the page); [`analyse`] turns the finished runs
//! into a [`PceReport`].

mod adaptive;
mod analysis;
pub mod chart_data;
pub mod chart_svg;
mod chart_text;
mod config;
mod fields;
mod memory;
mod monte_carlo;
mod plan;
mod presets;
mod progress;
mod sobol_design;
mod sobol_report;
mod spectrum;
mod table;
mod tables;
mod uncertain;
mod view_state;

pub use adaptive::{
    adaptive_plan, adaptive_report, adaptive_report_with, adaptive_study, adaptive_study_with,
    check_adaptive, fresh_atol, refine_options, run_fresh, run_fresh_at, sobol_design, AdaptiveReport,
    ADAPTIVE_ATOL, MAX_BUDGET, SAMPLING_ATOL,
};
pub use analysis::{
    analyse, analyse_before_pdf, analyse_with_pdf, pdf_inputs, pdf_part, response_matrix, PceReport,
    PdfInputs, Unfinished, LOO_WARNING,
};
pub use chart_text::ChartTexts;
pub use config::{FftConfig, StudyConfig, UncertainSpec};
pub use memory::{
    adaptive_estimate, mc_estimate, page_estimate, page_plan, parse_size, pce_estimate, run_estimate,
    simulate_estimate, size_text, MemoryBudget, MemoryEstimate, WASM_WORKER_BUDGET,
};
pub use monte_carlo::{
    compare_mc, mc_points, monte_carlo, monte_carlo_with, run_at, Comparison, McReport, MAX_RUNS,
};
pub use plan::{cancelled, run_all, run_all_with, StudyPlan};
pub use presets::{preset, ALL as PRESET_ALL, PRESETS};
pub use progress::{Progress, Silent};
pub use sobol_design::{design_point, run_design_point, SobolDesign};
pub use spectrum::{fft_report, plan_fft, FftReport};
pub use table::{describe, parameter_table, uncertain_table, Description, ParamRow, UncertainRow};
pub use tables::{
    adaptive_stats_csv, fft_csv, heatmap_csv, mc_stats_csv, pce_stats_csv, write_adaptive_stats_csv,
    write_fft_csv, write_heatmap_csv, write_mc_stats_csv, write_pce_stats_csv,
};
pub use uncertain::{UncertainInput, UNCERTAIN_QUANTITIES};
pub use view_state::{js_number, ViewFft, ViewInput, ViewState};
