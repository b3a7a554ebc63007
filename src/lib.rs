//! Wheel–rail dynamics with a 3-D coefficient-of-friction model, and
//! polynomial-chaos propagation of its uncertain parameters.
//!
//! The engine (`model`, `uq`, `signal`, `study`) is pure Rust and knows
//! nothing of the browser; `charts` draws on any plotters backend; `lesson`
//! checks the lessons' claims with `study`; `wasm` is the thin boundary for
//! the web page. See ARCHITECTURE.md.

pub mod charts;
pub mod error;
pub mod lesson;
pub mod model;
pub mod signal;
pub mod study;
pub mod uq;

#[cfg(target_arch = "wasm32")]
pub mod wasm;
