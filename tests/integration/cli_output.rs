//! What `--out`, `--pdf-csv` and `plot --out` do with the path they are
//! given: a file (or a link to one) is replaced whole, a FIFO, a device or
//! a descriptor is written through where it is, `-` is stdout, a folder or
//! a missing folder is refused by name before any run; and Ctrl-C during a
//! write to each leaves no file half-written and no temporary file.
//!
//! Every path is in a fresh folder of the system's temporary folder; the
//! machine's own devices are never written.

use std::fs;
use std::io::Read;
use std::os::unix::fs::{FileTypeExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_wheelrail");

/// A short run: 263 samples, about 150 kB of JSON.
const RUN: [&str; 3] = ["simulate", "--set", "t_end=0.5"];

/// A short study whose PDF table (263 times × 30 bins, about 600 kB) is
/// far more than a pipe holds, so its writer blocks until it is read.
const STUDY: [&str; 7] = [
    "pce",
    "--preset",
    "marr",
    "--set",
    "t_end=0.5",
    "--samples",
    "500",
];

struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Scratch {
        let dir = std::env::temp_dir().join(format!("wheelrail-output-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }

    fn at(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }

    /// The names in the folder, sorted (a temporary file would show here).
    fn names(&self) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(&self.0)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn with(base: &[&str], more: &[&str]) -> Vec<String> {
    base.iter().chain(more).map(|a| a.to_string()).collect()
}

fn run(args: &[String]) -> Output {
    Command::new(BIN).args(args).output().expect("the binary runs")
}

fn ok(args: &[String]) -> Output {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// The bytes a command writes to a file: its stdout without the closing
/// newline that stdout gets.
fn file_bytes(args: &[&str]) -> Vec<u8> {
    let mut bytes = ok(&with(args, &[])).stdout;
    if bytes.last() == Some(&b'\n') && !args.contains(&"csv") {
        bytes.pop();
    }
    bytes
}

fn mkfifo(path: &Path) {
    let made = Command::new("mkfifo").arg(path).status().expect("mkfifo runs");
    assert!(made.success(), "mkfifo {path:?}");
}

fn is_fifo(path: &Path) -> bool {
    fs::symlink_metadata(path).unwrap().file_type().is_fifo()
}

/// A refusal: exit 2, one line on stderr naming the flag, the path and `why`.
fn refused(args: &[String], flag: &str, path: &Path, why: &str) {
    let out = run(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err:?}");
    assert!(err.starts_with(&format!("error: {flag}: ")), "{args:?}: {err:?}");
    assert!(err.contains(s(path)), "{args:?}: {err:?} does not name {path:?}");
    assert!(err.contains(why), "{args:?}: {err:?} does not say {why:?}");
    assert!(out.stdout.is_empty(), "{args:?}");
}

// ------------------------------------------------------------ files and links

#[test]
fn a_regular_file_is_replaced_whole_and_keeps_its_permissions() {
    let dir = Scratch::new("file");
    let file = dir.at("run.json");
    fs::write(&file, "old").unwrap();
    fs::set_permissions(&file, fs::Permissions::from_mode(0o640)).unwrap();
    ok(&with(&RUN, &["--out", s(&file)]));
    assert_eq!(fs::read(&file).unwrap(), file_bytes(&RUN));
    let mode = fs::metadata(&file).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o640);
    assert_eq!(dir.names(), ["run.json"], "no temporary file left");
}

#[test]
fn a_symlink_to_a_file_stays_and_its_target_gets_the_output() {
    let dir = Scratch::new("link");
    fs::create_dir(dir.at("data")).unwrap();
    let target = dir.at("data/run.csv");
    fs::write(&target, "old").unwrap();
    std::os::unix::fs::symlink("data/run.csv", dir.at("latest.csv")).unwrap();
    let args = ["simulate", "--set", "t_end=0.5", "--format", "csv"];
    ok(&with(&args, &["--out", s(&dir.at("latest.csv"))]));
    let link = fs::symlink_metadata(dir.at("latest.csv")).unwrap();
    assert!(link.file_type().is_symlink(), "the link is still a link");
    assert_eq!(
        fs::read_link(dir.at("latest.csv")).unwrap(),
        Path::new("data/run.csv")
    );
    assert_eq!(fs::read(&target).unwrap(), file_bytes(&args));
    assert_eq!(dir.names(), ["data", "latest.csv"]);
    assert_eq!(fs::read_dir(dir.at("data")).unwrap().count(), 1);
}

#[test]
fn a_chain_of_links_writes_its_last_target_and_a_dangling_link_creates_it() {
    let dir = Scratch::new("chain");
    fs::write(dir.at("real.json"), "old").unwrap();
    std::os::unix::fs::symlink("real.json", dir.at("one")).unwrap();
    std::os::unix::fs::symlink(dir.at("one"), dir.at("two")).unwrap();
    std::os::unix::fs::symlink("two", dir.at("three")).unwrap();
    ok(&with(&RUN, &["--out", s(&dir.at("three"))]));
    assert_eq!(fs::read(dir.at("real.json")).unwrap(), file_bytes(&RUN));
    for link in ["one", "two", "three"] {
        assert!(fs::symlink_metadata(dir.at(link))
            .unwrap()
            .file_type()
            .is_symlink());
    }
    std::os::unix::fs::symlink("later.json", dir.at("dangling")).unwrap();
    ok(&with(&RUN, &["--out", s(&dir.at("dangling"))]));
    assert_eq!(fs::read(dir.at("later.json")).unwrap(), file_bytes(&RUN));
    assert!(fs::symlink_metadata(dir.at("dangling"))
        .unwrap()
        .file_type()
        .is_symlink());
}

// ------------------------------------------------------- streams and devices

#[test]
fn a_fifo_read_by_a_thread_gets_the_whole_output_and_stays_a_fifo() {
    let dir = Scratch::new("fifo");
    let fifo = dir.at("pipe");
    mkfifo(&fifo);
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || fs::read(fifo).unwrap())
    };
    ok(&with(&RUN, &["--out", s(&fifo)]));
    assert_eq!(reader.join().unwrap(), file_bytes(&RUN));
    assert!(is_fifo(&fifo), "the FIFO is still a FIFO");
    assert_eq!(dir.names(), ["pipe"]);
}

#[test]
fn both_outputs_of_a_study_can_be_fifos() {
    let dir = Scratch::new("fifos");
    let (report, pdf) = (dir.at("report"), dir.at("pdf"));
    mkfifo(&report);
    mkfifo(&pdf);
    let readers: Vec<_> = [report.clone(), pdf.clone()]
        .into_iter()
        .map(|p| std::thread::spawn(move || fs::read(p).unwrap()))
        .collect();
    ok(&with(&STUDY, &["--out", s(&report), "--pdf-csv", s(&pdf)]));
    let got: Vec<Vec<u8>> = readers.into_iter().map(|r| r.join().unwrap()).collect();
    assert_eq!(got[0], file_bytes(&STUDY));
    assert!(got[1].starts_with(b"t,bin_lo,bin_hi,density\n"));
    assert!(is_fifo(&report) && is_fifo(&pdf));
}

#[test]
fn a_character_device_made_with_mknod_is_written_in_place() {
    // SAFETY: geteuid has no preconditions.
    if unsafe { libc::geteuid() } != 0 {
        eprintln!("skipped: mknod needs root; the device case is covered by the pty test");
        return;
    }
    let dir = Scratch::new("mknod");
    let null = dir.at("null");
    let made = Command::new("mknod")
        .args([s(&null), "c", "1", "3"])
        .status()
        .unwrap();
    assert!(made.success(), "mknod");
    ok(&with(&RUN, &["--out", s(&null)]));
    let kind = fs::symlink_metadata(&null).unwrap().file_type();
    assert!(kind.is_char_device(), "still the device, not a file");
    assert_eq!(dir.names(), ["null"]);
}

/// A pseudo-terminal: its controller (kept by the test) and the path of its
/// terminal side, a character device anyone may open.
fn pty() -> (fs::File, PathBuf) {
    use std::os::fd::FromRawFd;
    // SAFETY: plain libc calls on a descriptor this function owns; ptsname_r
    // writes at most `name.len()` bytes.
    unsafe {
        let fd = libc::posix_openpt(libc::O_RDWR | libc::O_NOCTTY);
        assert!(fd >= 0, "posix_openpt");
        assert_eq!(libc::grantpt(fd), 0);
        assert_eq!(libc::unlockpt(fd), 0);
        let mut name = [0 as libc::c_char; 128];
        assert_eq!(libc::ptsname_r(fd, name.as_mut_ptr(), name.len()), 0);
        let path = std::ffi::CStr::from_ptr(name.as_ptr())
            .to_str()
            .unwrap()
            .to_string();
        (fs::File::from_raw_fd(fd), PathBuf::from(path))
    }
}

#[test]
fn a_terminal_device_is_written_through() {
    let (mut controller, terminal) = pty();
    assert!(fs::metadata(&terminal).unwrap().file_type().is_char_device());
    let reader = std::thread::spawn(move || {
        let mut got = Vec::new();
        let mut buf = [0u8; 4096];
        // The terminal turns "\n" into "\r\n"; a JSON run has no newline, so
        // the bytes arrive as written; the run's size says when all came.
        while got.len() < file_bytes(&RUN).len() {
            let n = controller.read(&mut buf).unwrap();
            got.extend_from_slice(&buf[..n]);
        }
        got
    });
    ok(&with(&RUN, &["--out", s(&terminal)]));
    assert_eq!(reader.join().unwrap(), file_bytes(&RUN));
}

#[test]
fn a_dash_is_stdout_and_creates_no_file() {
    let dir = Scratch::new("dash");
    let out = Command::new(BIN)
        .args(with(&RUN, &["--out", "-"]))
        .current_dir(&dir.0)
        .output()
        .unwrap();
    assert!(out.status.success());
    assert_eq!(out.stdout, ok(&with(&RUN, &[])).stdout);
    assert!(dir.names().is_empty(), "no file named '-'");
}

#[test]
fn dev_stdout_and_the_descriptor_paths_write_through_to_what_stdout_is() {
    let dir = Scratch::new("stdout");
    for path in ["/dev/stdout", "/dev/fd/1", "/proc/self/fd/1"] {
        // stdout a pipe
        let out = ok(&with(&RUN, &["--out", path]));
        assert_eq!(out.stdout, file_bytes(&RUN), "{path} to a pipe");
        // stdout a file the shell opened: written there, the path untouched
        let file = dir.at("redirected.json");
        let status = Command::new(BIN)
            .args(with(&RUN, &["--out", path]))
            .stdout(fs::File::create(&file).unwrap())
            .status()
            .unwrap();
        assert!(status.success());
        assert_eq!(fs::read(&file).unwrap(), file_bytes(&RUN), "{path} to a file");
    }
    assert!(fs::symlink_metadata("/dev/stdout")
        .unwrap()
        .file_type()
        .is_symlink());
}

#[test]
fn a_process_substitution_is_written_through() {
    let dir = Scratch::new("subst");
    let file = dir.at("copy.json");
    let line = format!("{BIN} {} --out >(cat > {}); wait $!", RUN.join(" "), s(&file));
    let status = Command::new("bash")
        .args(["-c", &line])
        .status()
        .expect("bash runs");
    assert!(status.success(), "{line}");
    assert_eq!(fs::read(&file).unwrap(), file_bytes(&RUN));
    assert_eq!(dir.names(), ["copy.json"]);
}

#[test]
fn plot_writes_an_svg_to_stdout_without_an_svg_name() {
    let out = ok(&with(
        &[
            "plot",
            "--chart",
            "sobol",
            "--set",
            "t_end=0.5",
            "--samples",
            "500",
        ],
        &["--out", "-"],
    ));
    assert!(out.stdout.starts_with(b"<svg"), "{:?}", &out.stdout[..20]);
}

// ------------------------------------------------------------------ refusals

#[test]
fn a_folder_is_refused_by_name_for_every_output_option() {
    let dir = Scratch::new("folder");
    let folder = dir.at("results");
    fs::create_dir(&folder).unwrap();
    refused(&with(&RUN, &["--out", s(&folder)]), "out", &folder, "is a folder");
    refused(
        &with(&STUDY, &["--out", s(&folder)]),
        "out",
        &folder,
        "is a folder",
    );
    refused(
        &with(&STUDY, &["--pdf-csv", s(&folder)]),
        "pdf-csv",
        &folder,
        "is a folder",
    );
    refused(
        &with(
            &["mc", "--preset", "marr", "--runs", "5"],
            &["--pdf-csv", s(&folder)],
        ),
        "pdf-csv",
        &folder,
        "is a folder",
    );
    refused(
        &with(&["plot", "--chart", "pdf"], &["--out", s(&folder)]),
        "out",
        &folder,
        "is a folder",
    );
    std::os::unix::fs::symlink(&folder, dir.at("to-folder")).unwrap();
    refused(
        &with(&RUN, &["--out", s(&dir.at("to-folder"))]),
        "out",
        &dir.at("to-folder"),
        "is a folder",
    );
    assert_eq!(dir.names(), ["results", "to-folder"]);
    assert!(fs::read_dir(&folder).unwrap().next().is_none());
}

#[test]
fn a_missing_folder_is_refused_by_name_also_behind_a_dangling_link() {
    let dir = Scratch::new("missing");
    let missing = dir.at("nope/run.json");
    refused(
        &with(&RUN, &["--out", s(&missing)]),
        "out",
        &missing,
        "does not exist",
    );
    refused(
        &with(&STUDY, &["--pdf-csv", s(&missing)]),
        "pdf-csv",
        &missing,
        "does not exist",
    );
    refused(
        &with(&["fft", "--set", "t_end=0.5"], &["--out", s(&missing)]),
        "out",
        &missing,
        "does not exist",
    );
    let link = dir.at("dangling.json");
    std::os::unix::fs::symlink("nope/run.json", &link).unwrap();
    refused(&with(&RUN, &["--out", s(&link)]), "out", &link, "does not exist");
    assert_eq!(dir.names(), ["dangling.json"]);
}

#[test]
fn the_refusal_comes_before_the_study_runs() {
    let dir = Scratch::new("before");
    let missing = dir.at("nope/report.json");
    // The sleeper-distance case warns on stderr once its study is analysed;
    // the refusal alone on stderr shows that nothing ran before it.
    let study = ["pce", "--preset", "sleeper_distance", "--set", "t_end=0.5"];
    let warned = ok(&with(&study, &[]));
    assert!(String::from_utf8_lossy(&warned.stderr).contains("warning"));
    refused(
        &with(&study, &["--out", s(&missing)]),
        "out",
        &missing,
        "does not exist",
    );
}

#[test]
fn two_outputs_to_one_file_are_refused() {
    let dir = Scratch::new("same");
    let file = dir.at("both.csv");
    std::os::unix::fs::symlink("both.csv", dir.at("alias.csv")).unwrap();
    refused(
        &with(&STUDY, &["--out", s(&file), "--pdf-csv", s(&dir.at("alias.csv"))]),
        "pdf-csv",
        &dir.at("alias.csv"),
        "--out",
    );
}

// ------------------------------------------------------------------- Ctrl-C

/// Sends Ctrl-C (SIGINT) to `child`.
fn ctrl_c(child: &Child) {
    // SAFETY: a signal to a process this test started and has not reaped.
    assert_eq!(unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGINT) }, 0);
}

#[test]
fn ctrl_c_while_writing_into_a_fifo_leaves_the_fifo_and_no_temporary_file() {
    let dir = Scratch::new("cc-fifo");
    let fifo = dir.at("pipe");
    mkfifo(&fifo);
    let big = ["simulate", "--set", "t_end=3"];
    let opener = {
        let fifo = fifo.clone();
        std::thread::spawn(move || fs::File::open(fifo).unwrap())
    };
    let mut child = Command::new(BIN)
        .args(with(&big, &["--out", s(&fifo)]))
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut reader = opener.join().unwrap();
    let mut first = [0u8; 1];
    reader.read_exact(&mut first).unwrap();
    ctrl_c(&child);
    let status = child.wait().unwrap();
    let mut err = String::new();
    child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
    assert_eq!(status.code(), Some(130), "{err}");
    assert!(err.contains("cancelled") && err.contains("FIFO"), "{err:?}");
    let mut rest = Vec::new();
    reader.read_to_end(&mut rest).unwrap();
    assert!(
        rest.len() + 1 < file_bytes(&big).len(),
        "a reader saw part, not all"
    );
    assert!(is_fifo(&fifo));
    assert_eq!(dir.names(), ["pipe"]);
}

#[test]
fn ctrl_c_while_writing_stdout_or_dev_stdout_stops_the_write() {
    let big = ["simulate", "--set", "t_end=3"];
    for out in ["-", "/dev/stdout"] {
        let args = with(&big, &["--out", out]);
        let mut child = Command::new(BIN)
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut stdout = child.stdout.take().unwrap();
        let mut first = [0u8; 1];
        stdout.read_exact(&mut first).unwrap();
        ctrl_c(&child);
        let status = child.wait().unwrap();
        let mut err = String::new();
        child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
        assert_eq!(status.code(), Some(130), "{out}: {err}");
        assert!(
            err.starts_with("\nerror: cancelled: ") || err.starts_with("error: cancelled: "),
            "{out}: {err:?}"
        );
        let mut rest = Vec::new();
        stdout.read_to_end(&mut rest).unwrap();
        assert!(rest.len() + 1 < file_bytes(&big).len(), "{out}: cut short");
    }
}

#[test]
fn ctrl_c_while_writing_a_terminal_device_stops_the_write() {
    let (mut controller, terminal) = pty();
    let big = ["simulate", "--set", "t_end=3"];
    let mut child = Command::new(BIN)
        .args(with(&big, &["--out", s(&terminal)]))
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 1];
    controller.read_exact(&mut first).unwrap();
    ctrl_c(&child);
    let status = child.wait().unwrap();
    let mut err = String::new();
    child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
    assert_eq!(status.code(), Some(130), "{err}");
    assert!(err.contains("character device"), "{err:?}");
    assert!(fs::metadata(&terminal).unwrap().file_type().is_char_device());
}

/// A study writes its files first, under temporary names, then its streams:
/// Ctrl-C while the PDF table is stuck in a FIFO finds the report's file
/// written but not yet in place. It must be removed and the name left as it was.
fn ctrl_c_with_a_file_pending(dir: &Scratch, out: &Path) {
    let fifo = dir.at("pdf.fifo");
    mkfifo(&fifo);
    let opener = {
        let fifo = fifo.clone();
        std::thread::spawn(move || fs::File::open(fifo).unwrap())
    };
    let mut child = Command::new(BIN)
        .args(with(&STUDY, &["--pdf-csv", s(&fifo), "--out", s(out)]))
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut reader = opener.join().unwrap();
    let mut first = [0u8; 1];
    reader.read_exact(&mut first).unwrap();
    ctrl_c(&child);
    let status = child.wait().unwrap();
    let mut err = String::new();
    child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
    assert_eq!(status.code(), Some(130), "{err}");
    assert!(err.contains("no file was replaced"), "{err:?}");
    assert!(is_fifo(&fifo));
    let _ = fs::remove_file(&fifo);
}

#[test]
fn ctrl_c_during_a_write_leaves_a_regular_file_as_it_was() {
    let dir = Scratch::new("cc-file");
    let file = dir.at("report.json");
    fs::write(&file, "old").unwrap();
    ctrl_c_with_a_file_pending(&dir, &file);
    assert_eq!(fs::read_to_string(&file).unwrap(), "old");
    assert_eq!(dir.names(), ["report.json"], "no temporary file");
}

#[test]
fn ctrl_c_during_a_write_creates_no_new_file() {
    let dir = Scratch::new("cc-new");
    ctrl_c_with_a_file_pending(&dir, &dir.at("report.json"));
    assert!(dir.names().is_empty(), "{:?}", dir.names());
}

#[test]
fn ctrl_c_during_a_write_through_a_link_keeps_link_and_target() {
    let dir = Scratch::new("cc-link");
    fs::write(dir.at("target.json"), "old").unwrap();
    std::os::unix::fs::symlink("target.json", dir.at("link.json")).unwrap();
    ctrl_c_with_a_file_pending(&dir, &dir.at("link.json"));
    assert_eq!(fs::read_to_string(dir.at("target.json")).unwrap(), "old");
    assert_eq!(
        fs::read_link(dir.at("link.json")).unwrap(),
        Path::new("target.json")
    );
    assert_eq!(dir.names(), ["link.json", "target.json"]);
}
