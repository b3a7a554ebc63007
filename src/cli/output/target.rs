//! What an output path leads to, decided before any run starts: a file to
//! replace whole, something to write through where it is, or a refusal
//! naming the flag, the path and why.

use std::fs;
use std::io::ErrorKind;
use std::os::fd::RawFd;
use std::os::unix::fs::FileTypeExt;
use std::path::{Component, Path, PathBuf};
use wheelrail::error::{Error, Result};

/// Links followed before giving up, as the kernel's own limit (ELOOP).
const MAX_LINKS: usize = 40;

/// Where the bytes of one output go.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Target {
    /// `-` or no path: standard output.
    Stdout,
    /// A regular file or a new name, the links leading to it followed:
    /// written beside it under a temporary name and renamed over it.
    File { path: PathBuf },
    /// A FIFO or a character device: opened for writing where it is, never
    /// truncated, created or replaced. `kind` names it in messages.
    InPlace { path: PathBuf, kind: &'static str },
    /// One of this process's own descriptors (`/dev/stdout`, `/dev/fd/N`,
    /// `/proc/self/fd/N`, a shell's process substitution): written at its
    /// offset, as a shell redirection would be.
    Descriptor { fd: RawFd },
}

/// Classifies `given` for the option `flag` (`out`, `pdf-csv`, …).
pub fn classify(flag: &str, given: &Path) -> Result<Target> {
    let refuse = |why: String| Error::new(flag, format!("'{}' {why}", given.display()));
    if given == Path::new("-") {
        return Ok(Target::Stdout);
    }
    if given.as_os_str().is_empty() {
        return Err(Error::new(flag, "the path is empty"));
    }
    let mut path = given.to_path_buf();
    for _ in 0..MAX_LINKS {
        if let Some(found) = descriptor(&path) {
            return open_descriptor(found, &path).map_err(refuse);
        }
        match fs::symlink_metadata(&path) {
            // Nothing there, or a file where a folder should be: the folder check says which.
            Err(e) if matches!(e.kind(), ErrorKind::NotFound | ErrorKind::NotADirectory) => {
                return new_file(given, path).map_err(refuse);
            }
            Err(e) => return Err(refuse(format!("cannot be looked at: {e}"))),
            Ok(m) if m.file_type().is_symlink() => path = next_link(&path).map_err(refuse)?,
            Ok(m) => return existing(given, path, m.file_type()).map_err(refuse),
        }
    }
    Err(refuse(format!(
        "leads through more than {MAX_LINKS} symbolic links (a loop?)"
    )))
}

/// The path a symbolic link points to, relative targets taken from the link's folder.
fn next_link(link: &Path) -> std::result::Result<PathBuf, String> {
    let to = fs::read_link(link).map_err(|e| format!("is a link that cannot be read: {e}"))?;
    Ok(match link.parent() {
        Some(folder) if to.is_relative() => folder.join(to),
        _ => to,
    })
}

/// What is already at `path` (not a link).
fn existing(given: &Path, path: PathBuf, kind: fs::FileType) -> std::result::Result<Target, String> {
    let via = via(given, &path);
    if kind.is_file() {
        // Replacing a file one may not write to would clobber what its owner protected.
        fs::OpenOptions::new()
            .write(true)
            .open(&path)
            .map_err(|e| format!("{via}cannot be written: {e}"))?;
        writable_folder(&path).map_err(|why| format!("{via}{why}"))?;
        Ok(Target::File { path })
    } else if kind.is_dir() {
        Err(format!("{via}is a folder: give a file name"))
    } else if kind.is_fifo() {
        Ok(Target::InPlace { path, kind: "FIFO" })
    } else if kind.is_char_device() {
        Ok(Target::InPlace {
            path,
            kind: "character device",
        })
    } else if kind.is_block_device() {
        Err(format!("{via}is a block device (a disk); refused"))
    } else {
        Err(format!("{via}is a socket: it cannot be opened as a file"))
    }
}

/// A name where nothing is yet: its folder must exist and take a new file.
fn new_file(given: &Path, path: PathBuf) -> std::result::Result<Target, String> {
    let via = via(given, &path);
    if path.as_os_str().to_string_lossy().ends_with('/') || path.file_name().is_none() {
        return Err(format!("{via}names a folder: give a file name"));
    }
    let folder = folder_of(&path);
    match fs::metadata(folder) {
        Err(e) if e.kind() == ErrorKind::NotFound => Err(format!(
            "{via}cannot be created: its folder '{}' does not exist",
            folder.display()
        )),
        Err(e) => Err(format!("{via}cannot be created in '{}': {e}", folder.display())),
        Ok(m) if !m.is_dir() => Err(format!(
            "{via}cannot be created: '{}' is not a folder",
            folder.display()
        )),
        Ok(_) => {
            writable_folder(&path).map_err(|why| format!("{via}{why}"))?;
            Ok(Target::File { path })
        }
    }
}

/// The folder a file name is in (`.` for a bare name).
pub fn folder_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Whether two file names name the same entry (their folders resolved).
pub fn same_name(a: &Path, b: &Path) -> bool {
    let entry = |p: &Path| {
        (
            fs::canonicalize(folder_of(p)).ok(),
            p.file_name().map(|n| n.to_owned()),
        )
    };
    entry(a) == entry(b)
}

/// Creates and removes a temporary file beside `path`, so an unwritable
/// folder is refused now rather than after the run.
fn writable_folder(path: &Path) -> std::result::Result<(), String> {
    match super::writing::probe(path) {
        Ok(()) => Ok(()),
        Err(e) => Err(format!(
            "cannot be written: no new file can be made in '{}': {e}",
            folder_of(path).display()
        )),
    }
}

/// "→ 'target' " when links led elsewhere, so a message names what was refused.
fn via(given: &Path, path: &Path) -> String {
    if given == path {
        String::new()
    } else {
        format!("(a link to '{}') ", path.display())
    }
}

/// An entry of a process's descriptor folder (`/proc/PID/fd/N`, also
/// reached as `/dev/fd/N`, `/proc/self/fd/N`, `/proc/thread-self/fd/N`).
#[derive(Debug, PartialEq, Eq)]
struct FdEntry {
    own: bool,
    fd: RawFd,
}

fn descriptor(path: &Path) -> Option<FdEntry> {
    let fd: RawFd = path.file_name()?.to_str()?.parse().ok()?;
    let folder = fs::canonicalize(path.parent()?).ok()?;
    let parts: Vec<&str> = folder
        .components()
        .filter_map(|c| match c {
            Component::Normal(s) => s.to_str(),
            _ => None,
        })
        .collect();
    let pid = match parts.as_slice() {
        ["proc", pid, "fd"] | ["proc", pid, "task", _, "fd"] => pid.parse::<u32>().ok()?,
        _ => return None,
    };
    Some(FdEntry {
        own: pid == std::process::id(),
        fd,
    })
}

/// A descriptor entry that leads to something writable; another process's
/// descriptor is opened through its entry, in place.
fn open_descriptor(found: FdEntry, path: &Path) -> std::result::Result<Target, String> {
    let what = fs::metadata(path).map_err(|e| format!("is not an open descriptor: {e}"))?;
    if what.is_dir() {
        return Err("is a descriptor of a folder: give a file name".into());
    }
    Ok(if found.own {
        Target::Descriptor { fd: found.fd }
    } else {
        Target::InPlace {
            path: path.to_path_buf(),
            kind: "descriptor",
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::os::unix::fs::symlink;

    /// A fresh folder under the system's temporary folder, removed at drop.
    struct Scratch(PathBuf);

    impl Scratch {
        fn new(name: &str) -> Scratch {
            let dir = std::env::temp_dir().join(format!("wheelrail-target-{name}-{}", std::process::id()));
            let _ = fs::remove_dir_all(&dir);
            fs::create_dir_all(&dir).unwrap();
            Scratch(dir)
        }
        fn at(&self, name: &str) -> PathBuf {
            self.0.join(name)
        }
    }

    impl Drop for Scratch {
        fn drop(&mut self) {
            let _ = fs::remove_dir_all(&self.0);
        }
    }

    fn file(path: &Path) -> Target {
        Target::File {
            path: path.to_path_buf(),
        }
    }

    fn refusal(path: &Path) -> String {
        classify("out", path).unwrap_err().to_string()
    }

    #[test]
    fn a_dash_is_stdout_and_an_empty_path_is_refused() {
        assert_eq!(classify("out", Path::new("-")), Ok(Target::Stdout));
        assert!(refusal(Path::new("")).starts_with("out: "));
    }

    #[test]
    fn new_and_existing_regular_files_are_files_and_no_probe_stays() {
        let s = Scratch::new("files");
        let old = s.at("old.json");
        fs::write(&old, "old").unwrap();
        assert_eq!(classify("out", &old), Ok(file(&old)));
        assert_eq!(classify("out", &s.at("new.json")), Ok(file(&s.at("new.json"))));
        assert_eq!(fs::read_dir(&s.0).unwrap().count(), 1, "only old.json is there");
        assert_eq!(fs::read_to_string(&old).unwrap(), "old");
    }

    #[test]
    fn links_and_chains_of_links_lead_to_their_last_target() {
        let s = Scratch::new("links");
        let data = s.at("data.json");
        fs::write(&data, "x").unwrap();
        symlink("data.json", s.at("one")).unwrap();
        symlink(s.at("one"), s.at("two")).unwrap();
        assert_eq!(classify("out", &s.at("one")), Ok(file(&data)));
        assert_eq!(classify("out", &s.at("two")), Ok(file(&data)));
        // A dangling link: its target is created, in the link's folder.
        symlink("later.json", s.at("dangling")).unwrap();
        assert_eq!(classify("out", &s.at("dangling")), Ok(file(&s.at("later.json"))));
    }

    #[test]
    fn a_loop_of_links_is_refused_by_name() {
        let s = Scratch::new("loop");
        symlink("b", s.at("a")).unwrap();
        symlink("a", s.at("b")).unwrap();
        assert!(refusal(&s.at("a")).contains("symbolic links"));
    }

    #[test]
    fn folders_and_missing_folders_are_refused_naming_flag_path_and_why() {
        let s = Scratch::new("folders");
        let e = classify("pdf-csv", &s.0).unwrap_err().to_string();
        assert!(
            e.starts_with("pdf-csv: ") && e.contains(&*s.0.to_string_lossy()) && e.contains("is a folder"),
            "{e}"
        );
        let missing = s.at("nope/run.json");
        let e = refusal(&missing);
        assert!(e.contains("nope") && e.contains("does not exist"), "{e}");
        symlink("nope/run.json", s.at("dangling")).unwrap();
        let e = refusal(&s.at("dangling"));
        assert!(e.contains("a link to") && e.contains("does not exist"), "{e}");
        assert!(refusal(&s.at("new/")).contains("names a folder"));
        fs::write(s.at("plain"), "").unwrap();
        assert!(refusal(&s.at("plain/run.json")).contains("is not a folder"));
    }

    #[test]
    fn a_fifo_is_written_in_place() {
        let s = Scratch::new("fifo");
        let fifo = s.at("pipe");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status().unwrap();
        assert!(made.success());
        assert_eq!(
            classify("out", &fifo),
            Ok(Target::InPlace {
                path: fifo.clone(),
                kind: "FIFO"
            })
        );
        symlink(&fifo, s.at("to-pipe")).unwrap();
        assert!(matches!(
            classify("out", &s.at("to-pipe")),
            Ok(Target::InPlace { kind: "FIFO", .. })
        ));
    }

    #[test]
    fn own_descriptors_are_written_through_whatever_they_are() {
        // fd 2 is open in every test process; /dev/fd is a link to /proc/self/fd.
        for p in [
            "/dev/stderr",
            "/dev/fd/2",
            "/proc/self/fd/2",
            "/proc/thread-self/fd/2",
        ] {
            assert_eq!(
                classify("out", Path::new(p)),
                Ok(Target::Descriptor { fd: 2 }),
                "{p}"
            );
        }
        let e = refusal(Path::new("/proc/self/fd/987654"));
        assert!(e.contains("not an open descriptor"), "{e}");
    }

    #[test]
    fn a_character_device_is_written_in_place() {
        // The machine's /dev/null is only looked at, never written here.
        assert!(matches!(
            classify("out", Path::new("/dev/null")),
            Ok(Target::InPlace {
                kind: "character device",
                ..
            })
        ));
    }
}
