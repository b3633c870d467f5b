//! Output that cannot be written is never a panic and never ignored: a failed
//! write to the screen, the log file or a dump stops the script with
//! `ERROR: ...` (naming the file and the system's reason, and the step in a
//! run) and exit status 1; a reader of standard output that went away
//! (`granroast ... | head`) stops it quietly with status 141, as `SIGPIPE`
//! stops other programs; a thermo value that is not a number stops the run
//! at the step that printed it.
//!
//! `/dev/full` stands for a full disk: it opens, and every write to it fails
//! with "No space left on device".
#![cfg(target_os = "linux")]

mod common;
use common::DATA_TWO;

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, ExitStatus, Output, Stdio};
use std::time::Duration;

/// Two particles of two materials, Hertz contacts, integrated (lines 1 to 14).
fn setup() -> String {
    format!(
        "atom_style granular\natom_modify map array\nboundary f f f\nunits si\nread_data data.two\n{}\nthermo 1\n",
        common::MATERIALS_TWO
    )
}

/// The line number of the first line after [`setup`].
const AFTER_SETUP: usize = 15;

/// The message of a write to `/dev/full`.
const FULL: &str = "No space left on device";

/// A temporary folder with `data.two` and the script `in.x` = [`setup`] + `script`.
fn case(script: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("data.two"), DATA_TWO).expect("write data");
    std::fs::write(dir.path().join("in.x"), format!("{}{script}", setup())).expect("write script");
    dir
}

/// Start granroast in `dir` with `args` and standard output `stdout` (stderr piped).
fn start(dir: &Path, args: &[&str], stdout: Stdio) -> Child {
    Command::new(env!("CARGO_BIN_EXE_granroast"))
        .current_dir(dir)
        .args(args)
        .stdin(Stdio::null())
        .stdout(stdout)
        .stderr(Stdio::piped())
        .spawn()
        .expect("start granroast")
}

/// Run `in.x` in `dir` with `args` after `-in in.x`, standard output `stdout`.
fn run_with(dir: &Path, args: &[&str], stdout: Stdio) -> Output {
    let mut all = vec!["-in", "in.x"];
    all.extend_from_slice(args);
    common::wait_within(start(dir, &all, stdout), Duration::from_secs(60))
}

/// Standard output into `/dev/full`.
fn full() -> Stdio {
    Stdio::from(std::fs::File::create("/dev/full").expect("open /dev/full"))
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The run failed with status 1 and a message starting `head` and holding `msg`.
fn assert_error(out: &Output, head: &str, msg: &str) {
    let err = stderr(out);
    assert!(!err.contains("panicked"), "panicked:\n{err}");
    assert_eq!(out.status.code(), Some(1), "exit status; stderr:\n{err}");
    assert!(err.starts_with(head), "expected '{head}...', found:\n{err}");
    assert!(err.contains(msg), "expected '{msg}' in:\n{err}");
}

/// `ERROR: in.x:LINE:1: ` for line `line`.
fn at_line(line: usize) -> String {
    format!("ERROR: in.x:{line}:1: ")
}

#[test]
fn a_closed_standard_output_stops_the_script_quietly() {
    // rows every millisecond or so: the reader goes away long before the run could end
    let dir = case("thermo 1000\nrun 100000000\nprint \"not reached\"\n");
    let mut child = start(
        dir.path(),
        &["-in", "in.x", "-log", "log.x"],
        Stdio::piped(),
    );
    let mut reader = BufReader::new(child.stdout.take().expect("stdout"));
    for _ in 0..3 {
        let mut line = String::new();
        reader.read_line(&mut line).expect("read a line");
    }
    drop(reader); // as `head -3` does
    let out = common::wait_within(child, Duration::from_secs(60));
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(141), "exit status; stderr:\n{err}");
    assert!(err.is_empty(), "nothing on stderr, found:\n{err}");
    let log = std::fs::read_to_string(dir.path().join("log.x")).expect("read the log");
    let last = log.lines().last().unwrap_or_default();
    let stop = format!("Stopped at in.x:{}: step ", AFTER_SETUP + 1);
    assert!(last.starts_with(&stop), "expected '{stop}...' in:\n{last}");
    assert!(
        last.contains("standard output was closed (broken pipe)"),
        "{last}"
    );
    assert!(!log.contains("not reached"), "the script went on:\n{last}");
}

#[test]
fn a_full_standard_output_is_an_error() {
    let dir = case("print hello\n");
    // the first line (the version) fails: no script line to name
    let out = run_with(dir.path(), &["-log", "log.x"], full());
    let msg = format!("cannot write to standard output: {FULL}");
    assert_error(&out, "ERROR: cannot write to standard output: ", &msg);
    let log = std::fs::read_to_string(dir.path().join("log.x")).expect("read the log");
    assert!(log.contains(&format!("ERROR: {msg}")), "{log}");
    // help and version too
    for flag in ["-h", "--version"] {
        let out = common::wait_within(start(dir.path(), &[flag], full()), Duration::from_secs(30));
        assert_error(&out, "ERROR: cannot write to standard output: ", FULL);
    }
}

#[test]
fn a_full_or_closed_standard_error_is_no_panic() {
    let dir = case("");
    for stderr_to in [full(), Stdio::null()] {
        let child = Command::new(env!("CARGO_BIN_EXE_granroast"))
            .current_dir(dir.path())
            .args(["-in", "no_such_script", "-log", "none"])
            .stdout(Stdio::null())
            .stderr(stderr_to)
            .spawn()
            .expect("start granroast");
        let status: ExitStatus = common::wait_within(child, Duration::from_secs(30)).status;
        assert_eq!(status.code(), Some(1), "{status:?}");
    }
}

#[test]
fn dump_write_errors_stop_the_run_at_their_step() {
    // `*` names and VTK endings: links to /dev/full in a folder of their own
    let dir = case("");
    let links = dir.path().join("links");
    std::fs::create_dir(&links).expect("folder");
    for name in ["snap3.txt", "full.vtk", "full.vtu"] {
        std::os::unix::fs::symlink("/dev/full", links.join(name)).expect("link");
    }
    let dumps = [
        ("custom 1 /dev/full id x y z", 0, "/dev/full"),
        ("custom 3 links/snap*.txt id x y z", 3, "links/snap3.txt"),
        (
            "custom/vtk 1 links/full.vtk id vx vy vz",
            0,
            "links/full.vtk",
        ),
        ("custom/vtk 1 links/full.vtu id", 0, "links/full.vtu"),
    ];
    for (dump, step, file) in dumps {
        let script = format!("{}dump d all {dump}\nrun 10\n", setup());
        std::fs::write(dir.path().join("in.x"), script).expect("write script");
        let out = run_with(dir.path(), &["-log", "none"], Stdio::null());
        let msg = format!("step {step}: cannot write dump file {file}: {FULL}");
        assert_error(&out, &at_line(AFTER_SETUP + 1), &msg);
    }
}

#[test]
fn thermo_log_and_fix_print_write_errors_stop_at_their_step() {
    let dir = case("thermo_log /dev/full\nrun 2\n");
    let out = run_with(dir.path(), &["-log", "none"], Stdio::null());
    let msg = format!("step 0: thermo_log cannot write /dev/full: {FULL}");
    assert_error(&out, &at_line(AFTER_SETUP + 1), &msg);
    // fix print writes its title when it is defined, then a line every N steps
    let dir = case("fix p all print 2 \"hello\" file /dev/full\n");
    let out = run_with(dir.path(), &["-log", "none"], Stdio::null());
    let msg = format!("fix p (print): cannot write /dev/full: {FULL}");
    assert_error(&out, &format!("ERROR: in.x:{AFTER_SETUP}:"), &msg);
    let dir = case("fix p all print 2 \"hello\" title none append /dev/full\nrun 4\n");
    let out = run_with(dir.path(), &["-log", "none"], Stdio::null());
    let msg = format!("fix p (print) at step 2: cannot write /dev/full: {FULL}");
    assert_error(&out, &format!("ERROR: in.x:{AFTER_SETUP}:"), &msg);
}

#[test]
fn log_file_write_errors_stop_the_run_where_they_happen() {
    // 3000 rows overflow the log file's buffer long before the run ends
    let dir = case("run 3000\n");
    let out = run_with(dir.path(), &["-log", "/dev/full"], Stdio::null());
    assert_error(
        &out,
        &at_line(AFTER_SETUP),
        &format!("cannot write log file /dev/full: {FULL}"),
    );
    let err = stderr(&out);
    let step: i64 = err
        .split("step ")
        .nth(1)
        .and_then(|s| s.split(':').next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no step in:\n{err}"));
    assert!(step < 3000, "reported at step {step}, not where it failed");
    // the rest of the buffer is written at the end of a run
    let dir = case("log /dev/full\nrun 2\nprint \"not reached\"\n");
    let out = run_with(dir.path(), &["-log", "none"], Stdio::piped());
    let msg = format!("step 2: cannot write log file /dev/full: {FULL}");
    assert_error(&out, &at_line(AFTER_SETUP + 1), &msg);
    assert!(!String::from_utf8_lossy(&out.stdout).contains("not reached"));
    // and when the log command closes it
    let dir = case("log /dev/full\nprint hello\nlog none\n");
    let out = run_with(dir.path(), &["-log", "none"], Stdio::null());
    let msg = format!("cannot write log file /dev/full: {FULL}");
    assert_error(&out, &at_line(AFTER_SETUP + 2), &msg);
    // and at the end of a script without a run
    let dir = case("print hello\n");
    let out = run_with(dir.path(), &["-log", "/dev/full"], Stdio::null());
    assert_error(&out, &format!("ERROR: {msg}"), &msg);
}

#[test]
fn a_thermo_value_that_overflows_stops_the_run() {
    // the velocities are finite, their kinetic energy is not
    let dir = case("velocity all set 1e160 0 0\nrun 2\n");
    let out = run_with(dir.path(), &["-log", "none"], Stdio::piped());
    assert_error(
        &out,
        &at_line(AFTER_SETUP + 1),
        "step 0: thermo column KinEng is inf, not a finite number",
    );
    let rows = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(!rows.contains("inf"), "a row was printed:\n{rows}");
}
