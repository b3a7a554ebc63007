//! Writing results to stdout or `--out FILE`.

use std::io::Write;
use std::path::Path;
use wheelrail::error::Error;

pub fn write_out(out: Option<&Path>, text: &str) -> Result<(), Error> {
    let result = match out {
        Some(path) => std::fs::write(path, text.as_bytes()),
        None => {
            let mut stdout = std::io::stdout().lock();
            stdout.write_all(text.as_bytes()).and_then(|_| {
                if text.ends_with('\n') {
                    Ok(())
                } else {
                    stdout.write_all(b"\n")
                }
            })
        }
    };
    match result {
        // A reader that stops early (`wheelrail … | head`) is not an error.
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe && out.is_none() => Ok(()),
        r => r.map_err(|e| {
            Error::new(
                "out",
                format!(
                    "cannot write {}: {e}",
                    out.map_or("stdout".into(), |p| p.display().to_string())
                ),
            )
        }),
    }
}

/// One line on stdout, without println!'s panic when the reader has gone.
pub fn say(line: &str) -> Result<(), Error> {
    write_out(None, line)
}
