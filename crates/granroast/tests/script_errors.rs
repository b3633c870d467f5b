//! Bad scripts found by fuzzing stop with `ERROR: FILE:LINE:COL: message`, the
//! line and a caret under the place to blame, and exit status 1: formulas too
//! long or too deep for a recursive evaluator, formulas that overflow, a `&`
//! with no line after it, bytes that are not UTF-8, and LIGGGHTS commands that
//! granroast does not have.
//!
//! As in `bad_input.rs`, the place the error must point at is written between
//! `⟦` and `⟧` in the case's files (physical lines here); `¤` stands for the
//! Latin-1 byte 0xE9 (`é`), which the echoed line shows as U+FFFD.

mod common;
use common::{Mark, DATA_TWO};

use granroast_engine::commands;
use std::io::Write;
use std::path::Path;
use std::process::{Command, Output, Stdio};

/// Settings and two particles of two types (lines 1 to 6).
const PRE: &str = "atom_style granular
atom_modify map array
boundary f f f
communicate single vel yes
units si
read_data data.two";

/// Materials, contact model, time step, integration (8 lines).
const MAT: &str = common::MATERIALS_TWO;

/// The byte written for `¤`.
const LATIN1_E_ACUTE: u8 = 0xE9;

/// One error case: files (`in.x` first, with `{P}` and `{M}` for [`PRE`] and [`MAT`]) and a
/// substring of the message.
struct Case {
    name: &'static str,
    files: Vec<(&'static str, String)>,
    msg: &'static str,
}

fn case(name: &'static str, script: impl Into<String>, msg: &'static str) -> Case {
    case_with(name, script, &[], msg)
}

fn case_with(
    name: &'static str,
    script: impl Into<String>,
    more: &[(&'static str, &str)],
    msg: &'static str,
) -> Case {
    let mut files = vec![("in.x", script.into())];
    files.extend(more.iter().map(|(n, t)| (*n, t.to_string())));
    Case { name, files, msg }
}

fn expand(s: &str) -> String {
    s.replace("{P}", PRE).replace("{M}", MAT)
}

/// The file's bytes: no marks, `¤` as the Latin-1 byte.
fn file_bytes(text: &str) -> Vec<u8> {
    let clean = text.replace(['⟦', '⟧'], "");
    let mut bytes = Vec::new();
    for part in clean.split('¤').enumerate() {
        if part.0 > 0 {
            bytes.push(LATIN1_E_ACUTE);
        }
        bytes.extend_from_slice(part.1.as_bytes());
    }
    bytes
}

/// The mark in `text`, if any, with the line as granroast shows it.
fn find_mark(file: &str, text: &str) -> Option<Mark> {
    text.lines().enumerate().find_map(|(i, l)| {
        let open = l.find('⟦')?;
        let rest = &l[open + '⟦'.len_utf8()..];
        let close = rest.find('⟧').expect("closing mark");
        Some(Mark {
            file: file.to_string(),
            line: i + 1,
            col: l[..open].chars().count() + 1,
            word: rest[..close].replace('¤', "\u{fffd}"),
            text: l.replace(['⟦', '⟧'], "").replace('¤', "\u{fffd}"),
        })
    })
}

/// Write the files of a case into `dir` (with the data file); returns the mark.
fn write_files(dir: &Path, files: &[(&str, String)]) -> Option<Mark> {
    std::fs::write(dir.join("data.two"), DATA_TWO).expect("write data");
    let mut mark = None;
    for (name, text) in files {
        let text = expand(text);
        mark = mark.or_else(|| find_mark(name, &text));
        std::fs::write(dir.join(name), file_bytes(&text)).expect("write file");
    }
    mark
}

/// Run granroast on `in.x` in `dir`, with `stdin` as standard input.
fn run(dir: &Path, args: &[&str], stdin: &[u8]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_granroast"))
        .current_dir(dir)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start granroast");
    let mut input = child.stdin.take().expect("stdin");
    input.write_all(stdin).expect("write stdin");
    drop(input);
    child.wait_with_output().expect("output")
}

/// Check one case; returns a description of what is wrong, if anything.
fn check(c: &Case) -> Option<String> {
    let dir = tempfile::tempdir().expect("temp dir");
    let mark = write_files(dir.path(), &c.files)
        .unwrap_or_else(|| panic!("{}: no ⟦mark⟧ in the case", c.name));
    let out = run(
        dir.path(),
        &["-in", "in.x", "-log", "none", "-screen", "none"],
        b"",
    );
    common::error_problem(&out, &mark, c.msg).map(|what| format!("{}: {what}", c.name))
}

/// Run all cases, several at a time; fail with every case that failed.
fn check_all(cases: &[Case]) {
    common::check_all_at_once(cases, check);
}

/// Run a script that must succeed; returns standard output.
fn run_ok(files: &[(&'static str, String)]) -> String {
    let dir = tempfile::tempdir().expect("temp dir");
    write_files(dir.path(), files);
    let out = run(dir.path(), &["-in", "in.x", "-log", "none"], b"");
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "exit status {:?}:\n{stdout}\n{}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

/// `1+1+...+1` with `n` terms.
fn ones(n: usize) -> String {
    vec!["1"; n].join("+")
}

#[test]
fn long_formulas_are_evaluated_in_every_place() {
    let n = 50_000;
    let sum = ones(n);
    let script = format!(
        "print \"sub $({sum})\"\nvariable a equal {sum}\nprint \"var ${{a}}\"\n{{P}}\n{{M}}\n\
         variable b atom {sum}+x*0\ncompute s all reduce sum v_b\n\
         thermo_style custom step v_a c_s\nthermo 1\nrun 1"
    );
    let out = run_ok(&[("in.x", script)]);
    assert!(out.contains(&format!("sub {n}\n")), "{out}");
    assert!(out.contains(&format!("var {n}\n")), "{out}");
    // thermo: step, v_a, and the sum over the two particles of v_b
    let rows: Vec<Vec<&str>> = out
        .lines()
        .map(|l| l.split_whitespace().collect())
        .filter(|w: &Vec<&str>| w.len() == 3 && w[0] == "1")
        .collect();
    assert_eq!(rows, [["1", "50000", "100000"]], "{out}");
}

#[test]
fn formulas_too_deep_for_the_stack_are_errors() {
    let deep = 50_000;
    let minus = format!("{}1", "-".repeat(deep));
    let parens = format!("{}1{}", "(".repeat(deep), ")".repeat(deep));
    let ramps = format!("{}1,2{}", "ramp(".repeat(deep), ")".repeat(deep));
    // the error points at the operator or parenthesis beyond the 100th level
    let at = |text: &str, k: usize| format!("{}⟦{}⟧{}", &text[..k], &text[k..=k], &text[k + 1..]);
    let msg = "Variable formula is nested too deeply";
    check_all(&[
        case(
            "minus in $()",
            format!("print \"$({})\"", at(&minus, 100)),
            msg,
        ),
        case(
            "parentheses in $()",
            format!("print \"$({})\"", at(&parens, 100)),
            msg,
        ),
        case(
            "equal-style",
            format!("variable a equal {}", at(&parens, 100)),
            msg,
        ),
        case(
            "atom-style",
            format!("{{P}}\nvariable a atom {}", at(&minus, 100)),
            msg,
        ),
        case(
            "nested ramp() is found where the variable is defined",
            format!("variable a equal {}", at(&ramps, 504)),
            msg,
        ),
    ]);
}

#[test]
fn a_continuation_at_the_end_of_a_file_is_an_error() {
    let msg = "the line continues with '&' but the file ends here";
    check_all(&[
        case("main script", "print \"start\"\nprint \"end\" ⟦&⟧", msg),
        case(
            "main script, newline and blanks",
            "print \"start\" &\n  \"end\" ⟦&⟧  \n",
            msg,
        ),
        case_with(
            "included file",
            "include inc.x\nprint \"after include\"",
            &[("inc.x", "print \"inside\"\nprint \"more\" ⟦&⟧\n")],
            msg,
        ),
        case_with("jumped-to file", "jump in.y", &[("in.y", "print ⟦&⟧")], msg),
    ]);
    // a continuation onto an empty last line is a continuation
    let out = run_ok(&[("in.x", "print \"a\" &\n\n".into())]);
    assert!(out.contains("\na\n"), "{out}");
}

#[test]
fn bytes_that_are_not_utf8_are_an_error_at_their_place() {
    let msg = "is not UTF-8 text: the byte 0xE9 here is not UTF-8";
    check_all(&[
        case(
            "comment",
            "units si\n# caf⟦¤⟧ (Latin-1 comment)\nprint \"ok\"",
            msg,
        ),
        case(
            "first line, CRLF",
            "print \"d⟦¤⟧j\u{e0} vu\"\r\nunits si\r\n",
            msg,
        ),
        case_with(
            "included file",
            "print \"before\"\ninclude inc.x",
            &[("inc.x", "print \"caf\u{e9}\"\n\n  # caf⟦¤⟧")],
            "inc.x is not UTF-8 text: the byte 0xE9",
        ),
        case_with(
            "jumped-to file",
            "jump in.y",
            &[("in.y", "print ⟦¤⟧")],
            "in.y is not UTF-8 text",
        ),
        case_with(
            "data file",
            "atom_style granular\nread_data data.x",
            &[(
                "data.x",
                "data\n\n1 atoms\n1 atom types\n\nAtoms\n\n1 1 0.01 2500 0 0 0 # caf⟦¤⟧\n",
            )],
            "data.x is not UTF-8 text: the byte 0xE9",
        ),
    ]);
    // standard input has the same rule
    let dir = tempfile::tempdir().expect("temp dir");
    let out = run(dir.path(), &["-log", "none"], b"print ok\n# caf\xe9\n");
    let mark = Mark {
        file: "<stdin>".into(),
        line: 2,
        col: 6,
        word: "\u{fffd}".into(),
        text: "# caf\u{fffd}".into(),
    };
    if let Some(what) = common::error_problem(&out, &mark, "<stdin> is not UTF-8 text") {
        panic!("standard input: {what}");
    }
}

/// Every command of LIGGGHTS 3.8.0: the command tables of its manual, and every word its
/// program (`liggghts`, 3.8.0) takes as a command.
const LIGGGHTS_COMMANDS: &[&str] = &[
    "angle_coeff",
    "angle_style",
    "atom_modify",
    "atom_style",
    "bond_coeff",
    "bond_style",
    "boundary",
    "box",
    "change_box",
    "clear",
    "communicate",
    "compute",
    "compute_modify",
    "create_atoms",
    "create_box",
    "delete_atoms",
    "delete_bonds",
    "dielectric",
    "dihedral_coeff",
    "dihedral_style",
    "dimension",
    "displace_atoms",
    "dump",
    "dump_modify",
    "echo",
    "fix",
    "fix_modify",
    "force_dt_reset",
    "group",
    "hard_particles",
    "if",
    "improper_coeff",
    "improper_style",
    "include",
    "info",
    "jump",
    "kspace_modify",
    "kspace_style",
    "label",
    "lattice",
    "log",
    "mass",
    "min_modify",
    "min_style",
    "minimize",
    "modify_timing",
    "neigh_modify",
    "neighbor",
    "newton",
    "next",
    "package",
    "pair_coeff",
    "pair_modify",
    "pair_style",
    "pair_write",
    "partition",
    "print",
    "processors",
    "quit",
    "read_data",
    "read_dump",
    "read_restart",
    "region",
    "replicate",
    "reset_timestep",
    "restart",
    "rotate",
    "run",
    "run_style",
    "run_time",
    "set",
    "shell",
    "soft_particles",
    "special_bonds",
    "suffix",
    "thermo",
    "thermo_log",
    "thermo_modify",
    "thermo_style",
    "timestep",
    "uncompute",
    "undump",
    "unfix",
    "units",
    "variable",
    "velocity",
    "write_data",
    "write_dump",
    "write_restart",
    "write_restart_on_signal",
];

#[test]
fn every_liggghts_command_is_known() {
    let missing: Vec<&str> = LIGGGHTS_COMMANDS
        .iter()
        .copied()
        .filter(|n| commands::find(n).is_none() && !commands::NOT_YET.contains(n))
        .collect();
    assert!(
        missing.is_empty(),
        "LIGGGHTS commands granroast calls unknown: {missing:?}"
    );
    let not_yet = "is not supported yet by granroast";
    check_all(&[
        case("package", "⟦package⟧ omp 4", not_yet),
        case("info", "print ok\n⟦info⟧ all", not_yet),
        case(
            "write_restart_on_signal",
            "⟦write_restart_on_signal⟧ yes",
            not_yet,
        ),
        case("rotate", "{P}\n⟦rotate⟧ all 0 0 0 0 0 1 90", not_yet),
        // other words stay unknown, with a did-you-mean where one is near
        case(
            "unknown word",
            "⟦frobnicate⟧ 1",
            "unknown command 'frobnicate'",
        ),
        case("misspelt", "⟦prnt⟧ hello", "did you mean 'print'?"),
    ]);
}

#[test]
fn formulas_that_overflow_are_errors() {
    let msg = "is too large (numbers are at most about 1.8e308 in size)";
    check_all(&[
        case("exp()", "print \"$(⟦exp⟧(1000))\"", "Overflow of exp() in formula 'exp(1000)': exp(1000) is too large"),
        case("power", "print \"$(10⟦^⟧400)\"", "Overflow of '^' in formula '10^400': 10 ^ 400"),
        case("product", "print \"x $(1e308⟦*⟧10)\"", msg),
        case("2^1024", "print \"$(1+2⟦^⟧1024)\"", msg),
        case("division", "print \"$(1⟦/⟧1e-320)\"", "Overflow of '/'"),
        case("number too large", "print \"$(⟦1e400⟧/10)\"", "Number 1e400 is too large"),
        case("equal-style variable", "variable e equal 1+exp(1000)\nprint \"⟦${e}⟧\"", "in variable e = 1+exp(1000): Overflow of exp()"),
        case(
            "in thermo output at step 0",
            "{P}\n{M}\nvariable big equal exp(800)*step\nthermo_style custom step v_big\nthermo 1\n⟦run⟧ 2",
            "step 0: in variable big = exp(800)*step: Overflow of exp()",
        ),
        case(
            "in thermo output during the run",
            "{P}\n{M}\nvariable big equal exp(step*400)\nthermo_style custom step v_big\nthermo 1\n⟦run⟧ 3",
            "step 2: in variable big = exp(step*400): Overflow of exp()",
        ),
        case(
            "in a dump",
            "{P}\n{M}\nvariable d atom 10^(step*200)\ndump x all custom 1 d.txt id v_d\n⟦run⟧ 3",
            "step 2: in variable d = 10^(step*200): Overflow of '^'",
        ),
        case(
            "in fix adapt",
            "{P}\n{M}\nvariable d atom 0.016+exp(step*400)*0\nfix g all adapt 1 atom diameter v_d\n⟦run⟧ 3",
            "fix g adapt: in variable d = 0.016+exp(step*400)*0: Overflow of exp()",
        ),
        case(
            "bound() of an empty group",
            "{P}\nregion far block 1 2 1 2 1 2\ngroup none region far\nprint \"$(⟦bound⟧(none,xmin))\"",
            "group none has no particles, so it has no bounds",
        ),
        case(
            "bound() of an empty group in thermo output",
            "{P}\n{M}\nregion far block 1 2 1 2 1 2\ngroup none region far\nvariable lo equal bound(none,zmax)\nthermo_style custom step v_lo\n⟦run⟧ 1",
            "group none has no particles, so it has no bounds",
        ),
    ]);
}
