//! Writing the bytes of a command's outputs: files under a temporary name
//! renamed over theirs once every output is complete, everything else
//! written through; and what Ctrl-C does to a write in progress.

use super::target::{temp_path, Target};
use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::os::fd::BorrowedFd;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

/// Buffer of every output: large writes, so a big report costs few system calls.
const BUFFER: usize = 1 << 16;

/// The write in progress, for the Ctrl-C handler: the temporary files to
/// remove, and the outputs written through (a reader may have seen part).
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

/// One output being written: where its bytes go and, for a file, the
/// temporary name they go to first.
pub struct Sink {
    to: BufWriter<Box<dyn Write>>,
    temp: Option<(PathBuf, PathBuf)>,
    /// The last byte written (stdout gets a closing newline when it lacks one).
    last: Option<u8>,
    stdout: bool,
}

impl Sink {
    /// Opens `target`, registering it with the write in progress first.
    pub fn open(target: &Target, shown: &str) -> io::Result<Sink> {
        let (to, temp): (Box<dyn Write>, _) = match target {
            Target::Stdout => {
                writing().through.push("stdout".into());
                (Box::new(io::stdout().lock()) as Box<dyn Write>, None)
            }
            Target::File { path } => {
                let temp = temp_path(path);
                let file = {
                    let mut w = writing();
                    let file = File::options().write(true).create_new(true).open(&temp)?;
                    w.temps.push(temp.clone());
                    file
                };
                keep_permissions(path, &temp);
                (Box::new(file) as Box<dyn Write>, Some((temp, path.clone())))
            }
            Target::InPlace { path, kind } => {
                writing().through.push(format!("{kind} '{shown}'"));
                // A FIFO's open waits for its reader; a device is never truncated.
                (
                    Box::new(File::options().write(true).open(path)?) as Box<dyn Write>,
                    None,
                )
            }
            Target::Descriptor { fd } => {
                writing().through.push(format!("'{shown}'"));
                io::stdout().flush()?;
                // The descriptor was seen open when the path was checked and
                // nothing in this process closes it; the copy is ours to close.
                let own = unsafe { BorrowedFd::borrow_raw(*fd) }.try_clone_to_owned()?;
                (Box::new(File::from(own)) as Box<dyn Write>, None)
            }
        };
        Ok(Sink {
            to: BufWriter::with_capacity(BUFFER, to),
            temp,
            last: None,
            stdout: *target == Target::Stdout,
        })
    }

    /// Flushes; a file's temporary name stays until [`commit`].
    pub fn finish(mut self) -> io::Result<Option<Finished>> {
        if self.stdout && self.last.is_some_and(|b| b != b'\n') {
            self.to.write_all(b"\n")?;
        }
        self.to.flush()?;
        Ok(self.temp.take())
    }
}

impl Write for Sink {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let n = self.to.write(buf)?;
        if n > 0 {
            self.last = Some(buf[n - 1]);
        }
        Ok(n)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.to.flush()
    }
}

/// A file that existed keeps its permission bits (its owner and group
/// are those of whoever writes it, as with any new file).
fn keep_permissions(path: &Path, temp: &Path) {
    if let Ok(m) = fs::metadata(path) {
        let _ = fs::set_permissions(temp, m.permissions());
    }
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
