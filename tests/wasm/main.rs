//! The engine compiled to wasm, on node (`make web-test-wasm`, wasm-bindgen-test), and the same
//! tests natively (`cargo test`). One test binary of several modules, not one per file: each wasm
//! test binary is linked with the release profile's whole-program LTO, one at a time, so every
//! extra binary costs the build about as much as the engine's own compile.

mod adaptive;
mod boundary;
mod engine;
mod lesson;
mod memory;
