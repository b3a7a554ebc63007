//! The wasm-bindgen boundary for the web page (thin: JS config -> study -> charts).
use wasm_bindgen::prelude::*;

#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}
