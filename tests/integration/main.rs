//! The native integration tests as one binary: the engine against closed
//! forms and reference integrators, the studies, the CLI as a process, the
//! docs and the lessons. One crate links the library once instead of once a
//! file (ARCHITECTURE.md, "Testing").
//! Run one file's tests with its module's name, e.g.
//! `cargo test --test integration cli_batch::`.

mod accuracy_support;
mod architecture;
mod charts_render;
mod cli;
mod cli_batch;
mod cli_output;
mod cli_plot;
mod cli_view_state;
mod docs;
mod lesson_check;
mod model_accuracy;
mod model_bits;
mod model_integrator;
mod model_paper;
mod study_adaptive;
mod study_memory;
mod study_presets;
mod study_props;
mod study_sobol_check;
mod uq_adaptive;
mod uq_grid_bound;
mod uq_proptest;
mod uq_sobol_total;
mod uq_timing;
