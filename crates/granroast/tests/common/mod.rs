//! Shared helpers of the script-level tests: run granroast on a case folder
//! copied to a temporary directory, read LAMMPS text dumps, compare columns.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output};
use std::time::{Duration, Instant};

/// The usual first six lines of a granular script, the settings before the box
/// (`atom_style granular` to `units si`, each ending in a newline), as a literal for
/// `concat!`: `concat!(common::settings!(), "read_data data.two\n")`.
#[allow(unused_macros)] // each test binary compiles this module; some use it
macro_rules! settings {
    () => {
        "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\nunits si\n"
    };
}
#[allow(unused_imports)]
pub(crate) use settings;

/// Two spheres of two materials about to collide (the data file of tests/data/reference/two_spheres).
pub const DATA_TWO: &str = "LIGGGHTS data file: two spheres

2 atoms
2 atom types

-0.05 0.05 xlo xhi
-0.05 0.05 ylo yhi
-0.05 0.05 zlo zhi

Atoms

1 1 0.010 2500 0.0 0.0 0.0
2 2 0.008 7800 0.0095 0.001 0.0005

Velocities

1 1.0 0.2 0.0 0.0 0.0 10.0
2 -0.5 0.0 0.1 5.0 0.0 0.0
";

/// The repository's tests/data folder.
pub fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data")
}

/// Copy `tests/data/<case>` into a fresh temporary directory.
pub fn copy_case(case: &str) -> tempfile::TempDir {
    let tmp = tempfile::tempdir().expect("temp dir");
    let src = data_dir().join(case);
    for e in std::fs::read_dir(&src).unwrap_or_else(|e| panic!("{}: {e}", src.display())) {
        let e = e.expect("dir entry");
        if e.path().is_file() {
            std::fs::copy(e.path(), tmp.path().join(e.file_name())).expect("copy");
        }
    }
    tmp
}

/// Run the granroast binary in `dir` with `args`.
pub fn granroast(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_granroast"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("run granroast")
}

/// Run and require success; returns stdout.
pub fn granroast_ok(dir: &Path, args: &[&str]) -> String {
    let out = granroast(dir, args);
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "granroast {args:?} failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

/// Run `script` (a file in `dir`, a copy of the `bench` case) on the 10k benchmark bed for
/// `nsteps` steps, with the extra command-line arguments `more`; returns stdout.
pub fn run_bench_bed(dir: &Path, script: &str, nsteps: &str, more: &[&str]) -> String {
    run_bed(dir, script, "data.bed10k", nsteps, more)
}

/// [`run_bench_bed`] on the data file `datafile` (in `dir`, in the 10k bed's box).
pub fn run_bed(dir: &Path, script: &str, datafile: &str, nsteps: &str, more: &[&str]) -> String {
    let mut args = vec![
        "-in", script, "-var", "datafile", datafile, "-var", "L", "0.0924", "-var", "nsteps",
        nsteps, "-log", "none",
    ];
    args.extend_from_slice(more);
    granroast_ok(dir, &args)
}

/// One snapshot: column names and rows.
#[derive(Debug, Clone)]
pub struct Snapshot {
    /// Column names from `ITEM: ATOMS`.
    pub cols: Vec<String>,
    /// Rows of values.
    pub rows: Vec<Vec<f64>>,
}

/// Read a LAMMPS text dump: step -> snapshot.
pub fn read_dump(path: &Path) -> BTreeMap<i64, Snapshot> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let lines: Vec<&str> = text.lines().collect();
    let mut out = BTreeMap::new();
    let mut i = 0;
    while i < lines.len() {
        if lines[i].starts_with("ITEM: TIMESTEP") {
            let step: i64 = lines[i + 1].trim().parse().expect("step");
            let n: usize = lines[i + 3].trim().parse().expect("count");
            let cols: Vec<String> = lines[i + 8]
                .split_whitespace()
                .skip(2)
                .map(String::from)
                .collect();
            let rows = lines[i + 9..i + 9 + n]
                .iter()
                .map(|l| {
                    l.split_whitespace()
                        .map(|v| v.parse::<f64>().expect("number"))
                        .collect()
                })
                .collect();
            out.insert(step, Snapshot { cols, rows });
            i += 9 + n;
        } else {
            i += 1;
        }
    }
    out
}

/// Compare `ours` with `reference` at every reference step up to `max_step`:
/// every column must agree to `tol` relative to the column's largest magnitude
/// (columns named in `loose` use `loose_tol`). Returns the worst relative error.
pub fn compare_dumps(
    reference: &Path,
    ours: &Path,
    tol: f64,
    max_step: Option<i64>,
    loose: &[&str],
    loose_tol: f64,
) -> f64 {
    let a = read_dump(reference);
    let b = read_dump(ours);
    assert!(!a.is_empty(), "no snapshots in {}", reference.display());
    let mut worst: f64 = 0.0;
    for (step, sa) in &a {
        if max_step.is_some_and(|m| *step > m) {
            continue;
        }
        let sb = b
            .get(step)
            .unwrap_or_else(|| panic!("step {step} missing in {}", ours.display()));
        assert_eq!(sa.cols, sb.cols, "columns differ at step {step}");
        assert_eq!(
            sa.rows.len(),
            sb.rows.len(),
            "particle count differs at step {step}"
        );
        for (c, name) in sa.cols.iter().enumerate() {
            let scale = sa.rows.iter().map(|r| r[c].abs()).fold(0.0, f64::max);
            let scale = if scale == 0.0 { 1.0 } else { scale };
            let err = sa
                .rows
                .iter()
                .zip(&sb.rows)
                .map(|(x, y)| (x[c] - y[c]).abs())
                .fold(0.0, f64::max)
                / scale;
            let t = if loose.contains(&name.as_str()) {
                loose_tol
            } else {
                tol
            };
            assert!(
                err <= t,
                "{}: step {step}, column {name}: relative error {err:.3e} > {t:.1e}",
                ours.display()
            );
            worst = worst.max(err);
        }
    }
    worst
}

/// Materials, contact model, time step and integration for the two spheres of
/// [`DATA_TWO`] (8 lines).
pub const MATERIALS_TWO: &str = "fix m1 all property/global youngsModulus peratomtype 5e6 2e7
fix m2 all property/global poissonsRatio peratomtype 0.45 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.7 0.6 0.6 0.8
fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.3 0.3 0.4
pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-6
fix integr all nve/sphere";

/// Wait for `child`, killing it (and failing the test) after `limit`.
pub fn wait_within(mut child: Child, limit: Duration) -> Output {
    let start = Instant::now();
    while child.try_wait().expect("wait").is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            let out = child.wait_with_output().expect("output");
            panic!(
                "granroast did not stop within {limit:?}\n{}\n{}",
                String::from_utf8_lossy(&out.stdout),
                String::from_utf8_lossy(&out.stderr)
            );
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    child.wait_with_output().expect("output")
}

/// Check every case with `check` (None: it passed; each case may run granroast), eight
/// groups of cases at a time; fail with every case that failed.
pub fn check_all_at_once<C: Sync>(cases: &[C], check: impl Fn(&C) -> Option<String> + Sync) {
    let check = &check;
    let failures: Vec<String> = std::thread::scope(|s| {
        let groups: Vec<_> = cases
            .chunks(cases.len().div_ceil(8).max(1))
            .map(|group| s.spawn(move || group.iter().filter_map(check).collect::<Vec<_>>()))
            .collect();
        groups
            .into_iter()
            .flat_map(|h| h.join().expect("case thread"))
            .collect()
    });
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n\n")
    );
}

/// Where an error must point: the file, line and column of the word to blame (1-based),
/// the word (empty: just past the end of the line) and the line as granroast shows it.
pub struct Mark {
    pub file: String,
    pub line: usize,
    pub col: usize,
    pub word: String,
    pub text: String,
}

/// What is wrong with the error in `out`, if anything: it must be
/// `ERROR: FILE:LINE:COL: ...` containing `msg`, then the line and carets under exactly
/// the marked word (one caret for an empty word), with exit status 1 and no panic.
pub fn error_problem(out: &Output, mark: &Mark, msg: &str) -> Option<String> {
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let fail = |what: String| Some(format!("{what}\n--- stderr:\n{err}"));
    if err.contains("panicked") || stdout.contains("panicked") {
        return fail("panicked".into());
    }
    if out.status.code() != Some(1) {
        return fail(format!("exit status {:?}, expected 1", out.status.code()));
    }
    let head = format!("ERROR: {}:{}:{}: ", mark.file, mark.line, mark.col);
    if !err.starts_with(&head) {
        return fail(format!("expected stderr to start with '{head}'"));
    }
    if !err.contains(msg) {
        return fail(format!("expected the message to contain '{msg}'"));
    }
    let lines: Vec<&str> = err.trim_end_matches('\n').lines().collect();
    let [.., echo, caret] = lines[..] else {
        return fail("expected the line and a caret line".into());
    };
    if echo != format!("  {}", mark.text) {
        return fail(format!("expected the line '  {}'", mark.text));
    }
    let carets = caret.strip_prefix(&" ".repeat(mark.col + 1)).unwrap_or("");
    if carets.is_empty() || carets.chars().any(|ch| ch != '^') {
        return fail(format!("expected carets from column {}", mark.col));
    }
    let underlined: String = mark
        .text
        .chars()
        .skip(mark.col - 1)
        .take(carets.len())
        .collect();
    let right = if mark.word.is_empty() {
        carets.len() == 1
    } else {
        underlined == mark.word
    };
    if !right {
        return fail(format!(
            "the carets underline '{underlined}', expected '{}'",
            mark.word
        ));
    }
    None
}

/// Whether two output lines say the same: the same words, and where both are numbers,
/// within `rel` of each other relative to the larger (sums over particles are added in
/// another order than LIGGGHTS adds them, so their last digits may differ).
pub fn same_line(a: &str, b: &str, rel: f64) -> bool {
    let (wa, wb): (Vec<&str>, Vec<&str>) = (
        a.split_whitespace().collect(),
        b.split_whitespace().collect(),
    );
    wa.len() == wb.len()
        && wa
            .iter()
            .zip(&wb)
            .all(|(x, y)| match (x.parse::<f64>(), y.parse::<f64>()) {
                (Ok(u), Ok(v)) => (u - v).abs() <= rel * u.abs().max(v.abs()),
                _ => x == y,
            })
}

/// The word marked `⟦word⟧` in `text` (a script named `file`; `⟦⟧` marks the place just
/// past the end of a line) as a [`Mark`], and the text without the marks. Panics when
/// nothing is marked.
pub fn marked(file: &str, text: &str) -> (Mark, String) {
    for (i, line) in text.lines().enumerate() {
        if let Some(open) = line.find('⟦') {
            let rest = &line[open + '⟦'.len_utf8()..];
            let close = rest.find('⟧').expect("closing mark");
            let mark = Mark {
                file: file.into(),
                line: i + 1,
                col: line[..open].chars().count() + 1,
                word: rest[..close].to_string(),
                text: line.replace(['⟦', '⟧'], ""),
            };
            return (mark, text.replace(['⟦', '⟧'], ""));
        }
    }
    panic!("no marked word in {text}");
}

/// Run `script` (one word marked, see [`marked`]) as `in.x` in a new folder that holds
/// `data.two` ([`DATA_TWO`]); what is wrong with the error it stops with (see
/// [`error_problem`]: the place, the carets, `msg` in the message), if anything.
pub fn marked_error(script: &str, msg: &str) -> Option<String> {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("data.two"), DATA_TWO).expect("write data");
    let (mark, text) = marked("in.x", script);
    std::fs::write(dir.path().join("in.x"), text).expect("write script");
    let out = granroast(
        dir.path(),
        &["-in", "in.x", "-log", "none", "-screen", "none"],
    );
    error_problem(&out, &mark, msg)
}

/// The lines before a script error case on the two spheres of [`DATA_TWO`]: the settings,
/// `read_data data.two`, a neighbor skin, and [`MATERIALS_TWO`].
pub const TWO_SPHERES: &str = concat!(
    settings!(),
    "read_data data.two\nneighbor 0.002 bin\nneigh_modify delay 0\n"
);

/// One error case: script lines (after [`TWO_SPHERES`], the materials and the caller's
/// definitions) with the word to blame between `⟦` and `⟧`, and a part of the message.
pub struct ErrorCase {
    pub script: &'static str,
    pub msg: &'static str,
}

/// An [`ErrorCase`].
pub const fn error_case(script: &'static str, msg: &'static str) -> ErrorCase {
    ErrorCase { script, msg }
}

/// Check every case of `cases`, each after the two spheres, their materials and the lines
/// `definitions` (computes, variables the cases use): each must stop with its message at
/// its marked word ([`marked_error`]). Fails with all the cases that do not.
pub fn check_error_cases(definitions: &str, cases: &[ErrorCase]) {
    let head = format!("{TWO_SPHERES}{MATERIALS_TWO}\n{definitions}");
    check_all_at_once(cases, |c: &ErrorCase| {
        let script = format!("{head}{}\n", c.script);
        assert!(marked("in.x", &script).0.line > head.lines().count());
        marked_error(&script, c.msg).map(|what| format!("{}: {what}", c.script))
    });
}

/// The numeric thermo rows with `ncols` columns of a log or a screen output (lines of
/// exactly `ncols` words, all numbers).
pub fn thermo_rows(text: &str, ncols: usize) -> Vec<Vec<f64>> {
    text.lines()
        .filter_map(|l| {
            let v: Vec<f64> = l.split_whitespace().map_while(|w| w.parse().ok()).collect();
            (v.len() == ncols && l.split_whitespace().count() == ncols).then_some(v)
        })
        .collect()
}

/// The text of file `name` in `dir` (panics, naming it, when it cannot be read).
pub fn read_text(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The thermo blocks of a log or a screen output: per run, the rows of numbers after a
/// header line starting with `Step`, as many numbers as the header has names (lines in
/// between, such as insertion reports, are skipped).
pub fn thermo_blocks(text: &str) -> Vec<Vec<Vec<f64>>> {
    let mut blocks: Vec<Vec<Vec<f64>>> = Vec::new();
    let mut width = 0;
    for line in text.lines() {
        let words: Vec<&str> = line.split_whitespace().collect();
        if words.first() == Some(&"Step") {
            width = words.len();
            blocks.push(Vec::new());
            continue;
        }
        let nums: Vec<f64> = words.iter().filter_map(|w| w.parse().ok()).collect();
        if let Some(b) = blocks.last_mut() {
            if width > 0 && words.len() == width && nums.len() == width {
                b.push(nums);
            }
        }
    }
    blocks
}
