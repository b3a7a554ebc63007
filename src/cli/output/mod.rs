//! The one writer of every file a command writes (`--out`, `--pdf-csv`,
//! `plot --out`) and of stdout.
//!
//! Each output path is checked before any run starts ([`Out::check`]), then
//! written by [`write_all`]:
//! - a regular file or a new name (links followed to their last target,
//!   the links kept): written under a temporary name beside it and renamed
//!   over it once every output of the command is complete, so each is whole
//!   or absent; a file that existed keeps its permissions;
//! - a FIFO, a character device or one of the process's own descriptors
//!   (`/dev/stdout`, `/dev/fd/N`, `>(…)`): written through, in place;
//! - `-` (or no path): stdout.
//!
//! A folder, a missing folder, a block device or a socket is refused by
//! name. Ctrl-C during a write removes the temporary files and exits
//! (`writing::abandon_writes`).

mod sink;
mod target;
mod writing;

use std::io::{self, Write};
use std::path::Path;
use target::Target;
use wheelrail::error::{Error, Result};
pub use writing::abandon_writes;

/// An output path checked for its option: where the bytes will go.
pub struct Out {
    flag: &'static str,
    shown: String,
    target: Target,
}

/// What writes one output's bytes.
pub type Body<'a> = &'a dyn Fn(&mut dyn Write) -> io::Result<()>;

impl Out {
    /// `path` of option `flag` classified (no path: stdout), or refused by name.
    pub fn check(flag: &'static str, path: Option<&Path>) -> Result<Out> {
        let target = match path {
            None => Target::Stdout,
            Some(p) => target::classify(flag, p)?,
        };
        Ok(Out {
            flag,
            shown: path.map_or("-".into(), |p| p.display().to_string()),
            target,
        })
    }

    /// Whether the bytes go to a file on disk (not a stream or a device).
    pub fn is_file(&self) -> bool {
        matches!(self.target, Target::File { .. })
    }

    /// Whether `other` leads to the same file as this (two outputs would clobber each other).
    pub fn same_file(&self, other: &Out) -> bool {
        match (&self.target, &other.target) {
            (Target::File { path: a }, Target::File { path: b }) => target::same_name(a, b),
            _ => false,
        }
    }

    pub fn shown(&self) -> &str {
        &self.shown
    }

    /// Writes this one output (see [`write_all`]).
    pub fn write(&self, body: Body<'_>) -> Result<()> {
        write_all(&[(self, body)])
    }

    fn failed(&self, e: io::Error) -> Error {
        Error::new(self.flag, format!("cannot write '{}': {e}", self.shown))
    }
}

/// Writes every output of a command: the files first, under their
/// temporary names, then the streams and devices, then the files are
/// renamed into place together. On failure no file is replaced.
pub fn write_all(outputs: &[(&Out, Body<'_>)]) -> Result<()> {
    let (files, through): (Vec<_>, Vec<_>) = outputs.iter().partition(|(o, _)| o.is_file());
    writing::begin();
    let mut done = Vec::new();
    for (out, body) in files.iter().chain(&through) {
        match write_one(out, *body) {
            Ok(Some(temp)) => done.push(temp),
            Ok(None) => {}
            Err(e) => {
                writing::abort();
                return Err(out.failed(e));
            }
        }
    }
    writing::commit(&done).map_err(|(k, e)| files[k].0.failed(e))
}

/// One output; a reader that stops early (`… | head`) is not an error.
fn write_one(out: &Out, body: Body<'_>) -> io::Result<Option<writing::Finished>> {
    let result =
        sink::Sink::open(&out.target, &out.shown).and_then(|mut s| body(&mut s).and_then(|_| s.finish()));
    match result {
        Err(e) if e.kind() == io::ErrorKind::BrokenPipe && !out.is_file() => Ok(None),
        r => r,
    }
}

/// Text on stdout (a closing newline added when it lacks one).
pub fn print(text: &str) -> Result<()> {
    Out::check("out", None)?.write(&|w| w.write_all(text.as_bytes()))
}

/// One line on stdout, without println!'s panic when the reader has gone.
pub fn say(line: &str) -> Result<()> {
    print(line)
}
