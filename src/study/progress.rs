//! What a long study reports while it runs, and how it is told to stop.
//!
//! The engine knows no terminal and no browser: the CLI implements this
//! with a progress bar and Ctrl-C, the page with its workers' messages.
//! Studies that grow while they run (the adaptive study) report a `total`
//! that may rise between calls.

/// Receives the count of finished simulations and answers whether to stop.
/// `Sync` because natively the runs finish on several threads at once.
pub trait Progress: Sync {
    /// `done` of at most `total` simulations have finished.
    fn runs(&self, done: usize, total: usize);
    /// True once the user asked to stop; the study then returns an error on
    /// field `cancelled` and writes nothing half-done.
    fn cancelled(&self) -> bool {
        false
    }
}

/// Reports nothing and never stops: for tests, benchmarks and the page's
/// workers, which report through their own messages.
pub struct Silent;

impl Progress for Silent {
    fn runs(&self, _done: usize, _total: usize) {}
}
