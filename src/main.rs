//! `wheelrail`: the native command line over the engine (docs/MODEL.md §15).
//! A thin binary: it parses, calls the library and writes; nothing else.

#[cfg(not(target_arch = "wasm32"))]
mod cli;

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    // No panic message ever reaches the user as a backtrace: one line, exit 101.
    std::panic::set_hook(Box::new(|info| {
        eprintln!("internal error: {info} (please report this)");
    }));
    std::process::exit(cli::run());
}

#[cfg(target_arch = "wasm32")]
fn main() {}
