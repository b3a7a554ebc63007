//! The deterministic wheel–rail model (SPEC.md sections 1–10).
//!
//! Start at [`simulate`]; the physics is split by concept in the order of
//! the paper's algorithm: [`excitation`], [`geometry`], [`hertz`],
//! [`contact_ellipse`], [`kalker`], [`creep`], assembled per instant by
//! [`contact`], then [`friction`] (the CoF, which does not feed back),
//! [`equations`] of motion and the [`integrator`].

pub mod contact;
pub mod contact_ellipse;
pub mod creep;
pub mod equations;
pub mod excitation;
pub mod friction;
pub mod geometry;
pub mod hertz;
pub mod integrator;
pub mod kalker;
pub mod outputs;
pub mod parameters;
pub mod simulation;
pub mod state;
pub mod system;

pub use integrator::SolverStats;
pub use outputs::Output;
pub use parameters::{ParamSpec, Params};
pub use simulation::{sample_times, simulate, SolverOptions, Trajectory};
pub use system::{ContactFactors, Model};
