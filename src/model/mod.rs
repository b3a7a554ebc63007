//! The deterministic wheel–rail model (docs/MODEL.md §1–10).
//!
//! Start at [`simulate`]; the physics is split by concept in the order of
//! the paper's algorithm: [`excitation`], [`geometry`], [`hertz`],
//! [`contact_ellipse`], [`kalker`], [`creep`], assembled per instant by
//! [`contact`], then [`friction`] (the CoF, which does not feed back),
//! [`equations`] of motion and the integrators: [`rosenbrock`] (Rodas5P, the
//! default) and [`integrator`] (Dormand–Prince).
//!
//! Every transcendental function here is the `libm` crate's, not the
//! platform's (`f64::sin` is glibc's natively and Rust's port in wasm):
//! with one implementation everywhere, the same parameters give the same
//! trajectory, bit for bit, natively and in the browser. sqrt is exact
//! under IEEE 754 and stays the inherent method. The exceptions are the
//! cube root ([`cube_root`]), Hertz's m and n ([`hertz_polynomial`]) and
//! the twentieth root of their closed forms ([`twentieth_root`]), for
//! speed, with the same guarantee.

pub mod contact;
pub mod contact_ellipse;
pub mod creep;
pub mod cube_root;
pub mod equations;
pub mod excitation;
mod excitation_cache;
pub mod friction;
pub mod geometry;
pub mod hertz;
pub mod hertz_polynomial;
pub mod integrator;
pub mod kalker;
pub mod outputs;
pub mod parameters;
pub mod rosenbrock;
pub mod select;
pub mod simulation;
pub mod state;
pub mod switching;
pub mod system;
pub mod twentieth_root;

pub use integrator::{Method, SolverStats};
pub use outputs::Output;
pub use parameters::{ParamSpec, Params};
pub use simulation::{sample_times, simulate, simulate_recording, SolverOptions, Trajectory};
pub use system::{ContactFactors, Model};
