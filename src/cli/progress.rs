//! Progress on stderr and Ctrl-C: the CLI's side of `study::Progress`.
//!
//! A bar (runs done, rate, time left) is drawn only when stderr is a
//! terminal and `--quiet` is not given, so a pipe or a log file gets nothing
//! and stdout carries only the result. Ctrl-C asks the study to stop: the
//! runs in flight finish, no new one starts, and the command fails with
//! `error: cancelled: …` before anything is written. A second Ctrl-C exits
//! at once, as does one during the writing of the results (which then
//! leaves every file as it was: `output::abandon_writes`).

use super::output::abandon_writes;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use wheelrail::error::{Error, Result};
use wheelrail::study::Progress;

static INTERRUPTED: AtomicBool = AtomicBool::new(false);
/// Whether the command checks for Ctrl-C (a study); others stop at once.
static CANCELLABLE: AtomicBool = AtomicBool::new(false);

/// Exit status of a command stopped by Ctrl-C (128 + SIGINT, the shells' convention).
pub const CANCELLED_EXIT: i32 = 130;

/// Installs the Ctrl-C handler (once, at start). During a write it
/// removes the temporary files and exits; before, a `cancellable` command
/// (a study) is asked to stop and any other exits at once.
pub fn catch_ctrl_c(cancellable: bool) {
    CANCELLABLE.store(cancellable, Ordering::SeqCst);
    // Without a handler (it cannot be installed) Ctrl-C ends the process
    // as usual, which also replaces no file (a temporary one may remain).
    let _ = ctrlc::set_handler(|| {
        if let Some(what) = abandon_writes() {
            eprintln!("\nerror: cancelled: {what}");
            std::process::exit(CANCELLED_EXIT);
        }
        if !CANCELLABLE.load(Ordering::SeqCst) {
            eprintln!("\nerror: cancelled: interrupted (Ctrl-C); nothing written");
            std::process::exit(CANCELLED_EXIT);
        }
        if INTERRUPTED.swap(true, Ordering::SeqCst) {
            eprintln!("\nerror: cancelled: interrupted twice; nothing written");
            std::process::exit(CANCELLED_EXIT);
        }
    });
}

/// Fails on field `cancelled` once Ctrl-C was pressed: called before any output is written.
pub fn check_interrupted() -> Result<()> {
    if INTERRUPTED.load(Ordering::SeqCst) {
        Err(Error::new("cancelled", "interrupted (Ctrl-C)"))
    } else {
        Ok(())
    }
}

/// Whether bars are drawn: the user's `--quiet`, and stderr a terminal.
#[derive(Clone, Copy)]
pub struct Ui {
    show: bool,
}

impl Ui {
    pub fn new(quiet: bool) -> Ui {
        Ui {
            show: !quiet && std::io::stderr().is_terminal(),
        }
    }

    /// A bar over `total` simulations, labelled `what`.
    pub fn bar(&self, what: &str, total: usize) -> Bar {
        let bar = if self.show {
            ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr())
        } else {
            ProgressBar::hidden()
        };
        bar.set_style(style());
        bar.set_message(what.to_string());
        Bar { bar }
    }
}

fn style() -> ProgressStyle {
    ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} runs, {rate}, {eta} left")
        .expect("a valid template")
        .with_key("rate", |s: &ProgressState, w: &mut dyn std::fmt::Write| {
            let _ = write!(w, "{:.1} runs/s", s.per_sec());
        })
        .progress_chars("=> ")
}

/// One bar for a whole command; [`Bar::stage`] reports a study's runs at
/// their place in it (the Monte Carlo runs after the collocation runs).
pub struct Bar {
    bar: ProgressBar,
}

impl Bar {
    /// The runs of a study that come after `before` runs and before `after` more.
    pub fn stage(&self, before: usize, after: usize) -> Stage<'_> {
        Stage {
            bar: self,
            before,
            after,
        }
    }

    /// One simulation done outside a study (the benchmark's single runs).
    pub fn inc(&self) {
        self.bar.inc(1);
    }

    /// Runs `f` (which writes to the terminal) with the bar out of the way.
    pub fn suspend<T>(&self, f: impl FnOnce() -> T) -> T {
        self.bar.suspend(f)
    }

    fn show(&self, done: usize, total: usize) {
        let (done, total) = (done as u64, total as u64);
        if self.bar.length() != Some(total) {
            self.bar.set_length(total);
        }
        // Runs finish on several threads; a late report never moves the bar back.
        if done > self.bar.position() {
            self.bar.set_position(done);
        }
    }
}

impl Drop for Bar {
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}

/// A study's runs at their place on a command's [`Bar`].
pub struct Stage<'a> {
    bar: &'a Bar,
    before: usize,
    after: usize,
}

impl Progress for Stage<'_> {
    fn runs(&self, done: usize, total: usize) {
        self.bar
            .show(self.before + done, self.before + total + self.after);
    }

    fn cancelled(&self) -> bool {
        INTERRUPTED.load(Ordering::SeqCst)
    }
}
