//! The write in progress, for the Ctrl-C handler: the temporary files it
//! must remove and the outputs written through (whose readers may have
//! received part). Every change to it and every rename of a finished file
//! happen under one lock, so Ctrl-C finds either no rename or all of them.

use std::fs::{self, File};
use std::io;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

/// What a Ctrl-C now would have to undo or report.
struct Writing {
    active: bool,
    temps: Vec<PathBuf>,
    through: Vec<String>,
}

static WRITING: Mutex<Writing> = Mutex::new(Writing {
    active: false,
    temps: Vec::new(),
    through: Vec::new(),
});

fn writing() -> MutexGuard<'static, Writing> {
    WRITING.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Called by the Ctrl-C handler: when a write is in progress, removes its
/// temporary files and says what was left where; `None` when none is.
/// The lock is held until the process exits, so no rename follows.
pub fn abandon_writes() -> Option<String> {
    let mut w = writing();
    if !w.active {
        return None;
    }
    for temp in w.temps.drain(..) {
        let _ = fs::remove_file(temp);
    }
    let mut what = String::from("interrupted (Ctrl-C) while writing; no file was replaced or created");
    if !w.through.is_empty() {
        what += &format!("; {} may have received part of the output", w.through.join(", "));
    }
    std::mem::forget(w);
    Some(what)
}

/// The temporary name beside `path` that a file is written under.
pub fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map_or("out".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".{name}.{}.part", std::process::id()))
}

/// Creates the temporary file of `path`, registered before Ctrl-C can see it.
pub fn create_temp(path: &Path) -> io::Result<(File, PathBuf)> {
    let temp = temp_path(path);
    let mut w = writing();
    let file = File::options().write(true).create_new(true).open(&temp)?;
    w.temps.push(temp.clone());
    Ok((file, temp))
}

/// Whether a new file can be made beside `path`: the temporary file is
/// created and removed at once (under the lock, so Ctrl-C never leaves it).
pub fn probe(path: &Path) -> io::Result<()> {
    let temp = temp_path(path);
    let _w = writing();
    File::options().write(true).create_new(true).open(&temp)?;
    fs::remove_file(&temp)
}

/// An output written through (`what` names it in the Ctrl-C message).
pub fn through(what: String) {
    writing().through.push(what);
}

/// Starts a write: Ctrl-C from now on abandons it.
pub fn begin() {
    let mut w = writing();
    w.active = true;
    w.temps.clear();
    w.through.clear();
}

/// A finished file: its temporary name and the name it is renamed to.
pub type Finished = (PathBuf, PathBuf);

/// Renames every finished temporary file over its name, and ends the
/// write; on failure, the index of the file that could not be renamed.
pub fn commit(done: &[Finished]) -> Result<(), (usize, io::Error)> {
    let mut w = writing();
    let mut result = Ok(());
    for (k, (temp, path)) in done.iter().enumerate() {
        if result.is_ok() {
            result = fs::rename(temp, path).map_err(|e| (k, e));
        }
        if result.is_err() {
            let _ = fs::remove_file(temp);
        }
    }
    w.active = false;
    w.temps.clear();
    w.through.clear();
    result
}

/// Ends a failed write: its temporary files are removed.
pub fn abort() {
    let mut w = writing();
    for temp in w.temps.drain(..) {
        let _ = fs::remove_file(temp);
    }
    w.active = false;
    w.through.clear();
}
