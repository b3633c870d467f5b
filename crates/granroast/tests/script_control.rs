//! Script control: `if`/`elif`/`else` with `jump`, `label`, `next` and `quit` inside,
//! `quit`, `shell`, and `run N every M "cmd" ...` (with `start`/`stop`), against LIGGGHTS
//! 3.8.0 (tests/data/liggghts/script_control: the screen output of `in.loop` and `in.every`),
//! and their errors.

mod common;

use common::{check_all_at_once, granroast, marked_error, read_text, settings};

/// What a script printed: every line of `screen` but the program's banner and the run
/// statistics (a thermo header and rows, and `print` lines, stay).
fn printed(screen: &str) -> Vec<String> {
    const STATS: [&str; 23] = [
        "Setting atom values",
        "LIGGGHTS (",
        "granroast ",
        "Created ",
        "  1 by 1 by 1",
        "  1 settings made",
        "  setting atom values",
        "Setting up run",
        "Memory usage",
        "Loop time",
        "Performance",
        "Pair  time",
        "Neigh time",
        "Comm  time",
        "Outpt time",
        "Other time",
        "Walls time",
        "Nlocal",
        "Nghost",
        "Neighs",
        "Histogram",
        "Total ",
        "Ave neighs",
    ];
    const COUNTS: [&str; 3] = ["Neighbor list builds", "Dangerous builds", "Pairs in the"];
    screen
        .lines()
        .filter(|l| !l.trim().is_empty())
        .filter(|l| !STATS.iter().chain(&COUNTS).any(|s| l.starts_with(s)))
        .map(str::to_string)
        .collect()
}

/// Run `script` of the script_control case with `threads` threads; its screen output.
fn run_case(script: &str, threads: &str) -> String {
    let dir = common::copy_case("liggghts/script_control");
    let out = granroast(
        dir.path(),
        &["-in", script, "-log", "none", "-threads", threads],
    );
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "{script} failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

/// The lines of `ours` and of LIGGGHTS's `reference` screen output that differ.
fn same_as_liggghts(ours: &str, reference: &str) {
    let (a, b) = (printed(ours), printed(reference));
    let n = a.len().max(b.len());
    for i in 0..n {
        assert_eq!(
            a.get(i),
            b.get(i),
            "line {} of the output differs from LIGGGHTS's (granroast left, LIGGGHTS right)\n--- granroast:\n{}",
            i + 1,
            a.join("\n")
        );
    }
}

#[test]
fn if_loops_jumps_and_quit_print_what_liggghts_prints() {
    let reference = read_text(
        &common::data_dir().join("liggghts/script_control"),
        "screen.loop",
    );
    let ours = run_case("in.loop", "1");
    same_as_liggghts(&ours, &reference);
    assert!(
        printed(&reference).len() > 30,
        "the reference has its lines"
    );
}

#[test]
fn run_every_chunks_print_what_liggghts_prints_with_1_and_2_threads() {
    let reference = read_text(
        &common::data_dir().join("liggghts/script_control"),
        "screen.every",
    );
    for threads in ["1", "2"] {
        let ours = run_case("in.every", threads);
        same_as_liggghts(&ours, &reference);
    }
    // the chunks themselves: a thermo header each (2 + 3 + 1 + 1 + 1), and the quit
    // stopped the last run after its first chunk
    let rows = printed(&reference);
    assert_eq!(
        rows.iter()
            .filter(|l| l.trim_start().starts_with("Step"))
            .count(),
        8
    );
    assert!(rows.last().is_some_and(|l| l.starts_with("at 95")));
}

#[test]
fn run_start_stop_make_the_ramp_functions_span_a_series_of_runs_as_in_liggghts() {
    let reference = read_text(
        &common::data_dir().join("liggghts/script_control"),
        "screen.startstop",
    );
    let ours = run_case("in.startstop", "1");
    same_as_liggghts(&ours, &reference);
    assert_eq!(
        printed(&reference)
            .iter()
            .filter(|l| l.trim_start().starts_with("Step"))
            .count(),
        6
    );
}

/// Run `text` as `in.x` in a new folder with `more` files; (exit status, stdout, stderr).
fn run_script(
    text: &str,
    more: &[(&str, &str)],
) -> (Option<i32>, String, String, tempfile::TempDir) {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("in.x"), text).expect("write script");
    for (name, body) in more {
        std::fs::write(dir.path().join(name), body).expect("write file");
    }
    let out = granroast(dir.path(), &["-in", "in.x", "-log", "log.x"]);
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).to_string(),
        String::from_utf8_lossy(&out.stderr).to_string(),
        dir,
    )
}

#[test]
fn words_compare_as_strings_and_commands_see_values_when_they_run() {
    let script = r#"variable mode string restart
variable n equal 3
if "${mode} == restart && $n == 3" then "print 'mode restart'" else "print 'mode other'"
if "${mode} != restart" then "print wrong" elif "${mode} == run_2" "print wrong2" else "print 'else branch'"
variable v index a b
if "1" then "print 'v was $v'" "next v" "print 'v is now $v'"
if "(2 > 1) == 1" then "print 'parenthesis'"
"#;
    let (code, out, err, _dir) = run_script(script, &[]);
    assert_eq!(code, Some(0), "{err}");
    let lines = printed(&out);
    assert_eq!(
        lines,
        [
            "mode restart",
            "else branch",
            "v was a",
            "v is now b",
            "parenthesis"
        ],
        "{out}"
    );
}

#[test]
fn quit_ends_the_script_cleanly_also_from_an_included_file_and_run_every() {
    let (code, out, err, dir) = run_script(
        "print one\ninclude in.inc\nprint 'not run'\n",
        &[(
            "in.inc",
            "print two\nif \"1 > 0\" then quit\nprint 'not run either'\n",
        )],
    );
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(printed(&out), ["one", "two"], "{out}");
    assert!(out.contains("Total wall time"), "{out}");
    let log = read_text(dir.path(), "log.x");
    assert!(
        log.contains("two") && log.contains("Total wall time"),
        "{log}"
    );
    assert!(!log.contains("not run"), "{log}");
}

#[test]
fn shell_makes_moves_and_removes_files_and_runs_other_commands_with_sh() {
    let script = r#"shell mkdir out out/a/b more
shell mkdir out
print "hello" file out/a/b/f.txt
shell mv out/a/b/f.txt out/g.txt
shell rm out/nothing_here
shell rmdir out/a/b out/a
shell putenv GRANROAST_TEST_VALUE=42 GRANROAST_TEST_EMPTY=
variable e getenv GRANROAST_TEST_VALUE
print "env ${e}"
shell cd out
shell echo from-sh; echo "$GRANROAST_TEST_VALUE" > sh.txt
shell false
shell rm g.txt
print "done"
"#;
    let (code, out, err, dir) = run_script(script, &[]);
    assert_eq!(code, Some(0), "{err}");
    let d = dir.path();
    assert!(d.join("more").is_dir() && d.join("out").is_dir());
    assert!(!d.join("out/a").exists(), "rmdir removed out/a/b and out/a");
    assert!(
        !d.join("out/g.txt").exists(),
        "rm after cd removed out/g.txt"
    );
    assert_eq!(read_text(d, "out/sh.txt"), "42\n");
    let lines = printed(&out);
    assert!(lines.contains(&"env 42".to_string()), "{out}");
    let from_sh = out.find("from-sh").expect("the output of sh");
    assert!(out.find("env 42").is_some_and(|k| k < from_sh), "{out}");
    assert!(
        err.contains("WARNING") && err.contains("exited with status 1")
            || out.contains("exited with status 1"),
        "a failed command warns:\n{out}\n{err}"
    );
}

#[test]
fn shell_failures_warn_with_the_word_and_go_on() {
    let script =
        "shell rmdir notempty\nshell mv missing.txt elsewhere.txt\nshell rm -rf x\nprint done\n";
    let (code, out, err, _dir) = run_script(script, &[]);
    assert_eq!(code, Some(0), "{err}");
    let all = format!("{out}{err}");
    assert!(all.contains("cannot move missing.txt"), "{all}");
    assert!(
        all.contains("in.x:2:10"),
        "the warning names the word: {all}"
    );
    assert!(all.contains("takes file names only"), "{all}");
    assert!(out.contains("done"));
    // rmdir of a directory that is not empty
    let d = tempfile::tempdir().expect("temp dir");
    std::fs::create_dir_all(d.path().join("full/x")).expect("dirs");
    std::fs::write(d.path().join("in.x"), "shell rmdir full\n").expect("script");
    let out = granroast(d.path(), &["-in", "in.x", "-log", "none"]);
    let all = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.status.success() && all.contains("cannot remove directory full"),
        "{all}"
    );
}

/// Run `script` (after the settings and a small box) with the word to blame marked.
fn error_cases(cases: &[(&str, &str)]) {
    let head = concat!(
        settings!(),
        "region reg block 0 1 0 1 0 1 units box\ncreate_box 1 reg\nvariable two equal 2\n"
    );
    check_all_at_once(cases, |(script, msg)| {
        let text = format!("{head}{script}\n");
        marked_error(&text, msg).map(|what| format!("{script}: {what}"))
    });
}

#[test]
fn if_errors_point_at_the_word() {
    error_cases(&[
        ("if ⟦⟧", "missing argument: expected Boolean"),
        ("if \"1 > 0\" ⟦⟧", "expected then after the Boolean"),
        (
            "if 1 ⟦>⟧ 0 then \"print a\"",
            "a Boolean with blanks must be quoted",
        ),
        ("if \"1\" then ⟦⟧", "then needs at least one command"),
        (
            "if \"1\" then \"print a\" elif ⟦⟧",
            "expected Boolean after elif",
        ),
        (
            "if \"0\" then \"print a\" elif \"1\" ⟦then⟧ \"print b\"",
            "elif takes no then",
        ),
        (
            "if \"0\" then \"print a\" else \"print b\" ⟦elif⟧ 1 \"print c\"",
            "else must be the last branch",
        ),
        (
            "if \"0\" then \"print a\" else ⟦⟧",
            "else needs at least one command",
        ),
        ("if \"1\" then ⟦\"\"⟧", "empty command"),
        (
            "if \"5 > ⟦x3⟧\" then \"print a\"",
            "'x3' is a word, not a number",
        ),
        (
            "if \"1 ⟦+⟧ 2\" then \"print a\"",
            "a Boolean has no arithmetic",
        ),
        (
            "if \"abc ⟦==⟧ 3\" then \"print a\"",
            "compares a word with a number",
        ),
        (
            "if ⟦\"${two} + 1 > 3\"⟧ then \"print a\"",
            "in the Boolean '2 + 1 > 3' (after substitution)",
        ),
        (
            "if \"⟦${nope}⟧ > 1\" then \"print a\"",
            "undefined variable 'nope'",
        ),
        (
            "if \"1\" then \"print ok\" \"run ⟦-5⟧\"",
            "the number of steps must not be negative",
        ),
        ("if \"1\" then \"⟦prnt⟧ a\"", "unknown command 'prnt'"),
        (
            "if \"1\" then \"print ⟦${nope}⟧\"",
            "undefined variable 'nope'",
        ),
        (
            "if \"1\" then \"⟦include⟧ in.y\"",
            "include cannot be used inside an if command",
        ),
        ("if \"1\" then \"if '1 > ⟦x⟧' then quit\"", "'x' is a word"),
        (
            "if \"1\" then \"jump SELF ⟦nowhere⟧\"",
            "label nowhere not found",
        ),
        (
            "if ⟦\"property_\"⟧ then \"print a\"",
            "property_NAME needs a property name",
        ),
    ]);
}

#[test]
fn quit_shell_and_run_errors_point_at_the_word() {
    error_cases(&[
        ("quit ⟦now⟧", "quit takes no arguments"),
        ("shell ⟦⟧", "missing argument: expected shell command"),
        (
            "shell cd ⟦no_such_dir⟧",
            "cannot change to directory no_such_dir",
        ),
        ("shell cd . ⟦extra⟧", "unexpected extra argument 'extra'"),
        ("shell mv a ⟦⟧", "shell mv needs the old and the new name"),
        ("shell putenv ⟦=x⟧", "has no name before the ="),
        ("shell putenv ⟦\"\"⟧", "an empty word names no variable"),
        (
            "shell mkdir ⟦⟧",
            "shell mkdir needs one or more directory names",
        ),
        (
            "run 10 every ⟦0⟧ NULL",
            "every needs a positive number of steps",
        ),
        ("run 10 every 5 ⟦⟧", "every M needs one or more commands"),
        (
            "run 10 start ⟦5⟧",
            "run start 5 is after the first step of this run (0)",
        ),
        (
            "run 10 stop ⟦5⟧",
            "run stop 5 is before the last step of this run (10)",
        ),
        ("run 10 start ⟦-1⟧", "the start step must not be negative"),
        (
            "run 0 every 5 \"⟦include⟧ in.y\"",
            "include cannot be used between the chunks",
        ),
        (
            "run 0 every 5 \"print ⟦${nope}⟧\"",
            "undefined variable 'nope'",
        ),
    ]);
}
