//! Writing the bytes of one output: a file under its temporary name (renamed
//! by `writing::commit` once every output is complete), anything else
//! written through where it is.

use super::target::Target;
use super::writing::{self, Finished};
use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::os::fd::BorrowedFd;
use std::path::Path;

/// Buffer of every output: large writes, so a big report costs few system calls.
const BUFFER: usize = 1 << 16;

/// One output being written: where its bytes go and, for a file, the
/// temporary name they go to first.
pub struct Sink {
    to: BufWriter<Box<dyn Write>>,
    temp: Option<Finished>,
    /// The last byte written (stdout gets a closing newline when it lacks one).
    last: Option<u8>,
    stdout: bool,
}

impl Sink {
    /// Opens `target`, registering it with the write in progress first.
    pub fn open(target: &Target, shown: &str) -> io::Result<Sink> {
        let (to, temp): (Box<dyn Write>, _) = match target {
            Target::Stdout => {
                writing::through("stdout".into());
                (Box::new(io::stdout().lock()) as Box<dyn Write>, None)
            }
            Target::File { path } => {
                let (file, temp) = writing::create_temp(path)?;
                keep_permissions(path, &temp);
                (Box::new(file) as Box<dyn Write>, Some((temp, path.clone())))
            }
            Target::InPlace { path, kind } => {
                writing::through(format!("{kind} '{shown}'"));
                // A FIFO's open waits for its reader; a device is never truncated.
                (
                    Box::new(File::options().write(true).open(path)?) as Box<dyn Write>,
                    None,
                )
            }
            Target::Descriptor { fd } => {
                writing::through(format!("'{shown}'"));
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

    /// Flushes; a file's temporary name stays until `writing::commit`.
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
