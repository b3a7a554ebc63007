//! Writing results to stdout or `--out FILE`.

use std::io::Write;
use std::path::Path;
use wheelrail::error::Error;

pub fn write_out(out: Option<&Path>, text: &str) -> Result<(), Error> {
    let result = match out {
        Some(path) => std::fs::write(path, text.as_bytes()),
        None => {
            let mut stdout = std::io::stdout().lock();
            stdout.write_all(text.as_bytes()).and_then(|_| if text.ends_with('\n') { Ok(()) } else { stdout.write_all(b"\n") })
        }
    };
    result.map_err(|e| Error::new("out", format!("cannot write {}: {e}", out.map_or("stdout".into(), |p| p.display().to_string()))))
}
