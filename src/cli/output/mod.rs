//! Writing results to stdout or `--out FILE`.

use std::io::Write;
use std::path::Path;
use wheelrail::error::Error;

pub fn write_out(out: Option<&Path>, text: &str) -> Result<(), Error> {
    let result = match out {
        Some(path) => write_whole(path, text),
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

/// Writes `path` whole or not at all: into a temporary file beside it,
/// renamed over it once complete, so an interrupted or failed write never
/// leaves half a file under the name asked for.
fn write_whole(path: &Path, text: &str) -> std::io::Result<()> {
    let name = path
        .file_name()
        .map_or("out".into(), |n| n.to_string_lossy().into_owned());
    let tmp = path.with_file_name(format!(".{name}.{}.part", std::process::id()));
    let result = std::fs::write(&tmp, text.as_bytes()).and_then(|_| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
