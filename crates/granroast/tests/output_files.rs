//! Two outputs never write one file: a dump, the log file or the restart files that
//! name a file another output writes stop the script at the file name
//! (`output::files::claim`). LIGGGHTS 3.8.0 lets them overwrite each other: two dumps
//! of `dump.x` leave one file of both dumps' lines cut into each other.

mod common;

use common::{check_all_at_once, error_problem, granroast, Mark, DATA_TWO, MATERIALS_TWO};

/// A box and two spheres (`common::DATA_TWO`, `common::MATERIALS_TWO` follow): enough
/// for dumps and a run.
const SETUP: &str = concat!(
    common::settings!(),
    "read_data data.two
"
);

/// Run `SETUP` and `lines` as in.t in a fresh folder with the command-line arguments
/// `more`; returns the output and the folder.
fn run(lines: &[&str], more: &[&str]) -> (std::process::Output, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("data.two"), DATA_TWO).unwrap();
    let script = format!("{SETUP}{MATERIALS_TWO}\n{}\n", lines.join("\n"));
    std::fs::write(dir.path().join("in.t"), script).unwrap();
    let mut args = vec!["-in", "in.t"];
    if !more.contains(&"-log") {
        args.extend(["-log", "none"]);
    }
    args.extend_from_slice(more);
    let out = granroast(dir.path(), &args);
    (out, dir)
}

/// The script line of `lines[k]`.
fn line_of(k: usize) -> usize {
    SETUP.lines().count() + MATERIALS_TWO.lines().count() + k + 1
}

#[test]
fn an_output_naming_a_file_another_writes_is_an_error_at_the_name() {
    // (the lines, the one to blame, its file name word, the message)
    let d1 = "dump d1 all custom 1 dump.x id x";
    let cases: Vec<(Vec<&str>, usize, &str, String)> = vec![
        (
            vec![d1, "dump d2 all custom 1 ./dump.x id vx"],
            1,
            "./dump.x",
            format!("dump d2 would write ./dump.x, which dump d1 (in.t:{}) writes already (as dump.x): give each output its own file", line_of(0)),
        ),
        (
            vec![d1, "dump d2 all custom 5 post/../dump.x id vx"],
            1,
            "post/../dump.x",
            format!("which dump d1 (in.t:{}) writes already (as dump.x)", line_of(0)),
        ),
        (
            vec!["dump d1 all custom 1 snap*.x id x", "dump d2 all custom 1 snap*.x id"],
            1,
            "snap*.x",
            format!("dump d2 would write snap*.x, which dump d1 (in.t:{}) writes already: give each output its own file", line_of(0)),
        ),
        (
            vec!["dump d1 all custom 1 snap*.x id x", "dump d2 all custom 1 snap100.x id"],
            1,
            "snap100.x",
            "(as one of snap*.x)".to_string(),
        ),
        (
            vec!["dump v all custom/vtk 10 out/p*.vtk id", "dump d2 all custom 1 out/pboundingBox_*.vtk id"],
            1,
            "out/pboundingBox_*.vtk",
            format!("which dump v (in.t:{}) writes already", line_of(0)),
        ),
        (
            vec![d1, "log dump.x"],
            1,
            "dump.x",
            format!("log would write dump.x, which dump d1 (in.t:{}) writes already: give each output its own file", line_of(0)),
        ),
        (
            vec!["log log.t", "dump d1 all custom 1 log.t id"],
            1,
            "log.t",
            format!("dump d1 would write log.t, which log (in.t:{}) writes already", line_of(0)),
        ),
        (
            vec!["restart 100 bed.rst", "dump d1 all custom 100 bed.rst.200 id"],
            1,
            "bed.rst.200",
            "which the restart command writes already (as one of bed.rst.*)".to_string(),
        ),
        (
            vec![d1, "restart 100 a.rst dump.x"],
            1,
            "dump.x",
            format!("restart would write dump.x, which dump d1 (in.t:{}) writes already", line_of(0)),
        ),
    ];
    check_all_at_once(&cases, |(lines, bad, word, msg)| {
        let (out, _dir) = run(lines, &[]);
        let text = lines[*bad];
        let mark = Mark {
            file: "in.t".into(),
            line: line_of(*bad),
            col: text.rfind(&format!(" {word}")).unwrap() + 2,
            word: word.to_string(),
            text: text.to_string(),
        };
        error_problem(&out, &mark, msg).map(|what| format!("{lines:?}: {what}"))
    });
}

#[test]
fn the_command_line_log_file_is_an_output_too() {
    let line = "dump d1 all custom 1 out.log id";
    let (out, _dir) = run(&[line], &["-log", "out.log"]);
    let mark = Mark {
        file: "in.t".into(),
        line: line_of(0),
        col: line.find("out.log").unwrap() + 1,
        word: "out.log".into(),
        text: line.into(),
    };
    let msg = "dump d1 would write out.log, which the log file (the command line's -log, default log.granroast) writes already";
    if let Some(what) = error_problem(&out, &mark, msg) {
        panic!("{what}");
    }
}

#[test]
fn a_file_freed_by_undump_log_or_restart_may_be_named_again() {
    let lines = [
        "dump d1 all custom 1 dump.x id x",
        "undump d1",
        "dump d2 all custom 1 dump.x id vx",
        "log log.a",
        "log log.b",
        "dump d3 all custom 1 log.a id",
        "log log.b append",
        "restart 10 r.*",
        "restart 0",
        "dump d4 all custom 1 r.* id",
        "run 2",
    ];
    let (out, dir) = run(&lines, &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let dump = std::fs::read_to_string(dir.path().join("dump.x")).unwrap();
    assert!(
        dump.contains("ITEM: ATOMS id vx") && !dump.contains("ITEM: ATOMS id x"),
        "{dump}"
    );
    // the files named again are taken: one more output of one of them is an error
    for (more, owner) in [
        ("dump d5 all custom 1 ./dump.x id", "dump d2"),
        ("dump d5 all custom 1 log.b id", "log"),
        ("dump d5 all custom 1 log.a id", "dump d3"),
        ("dump d5 all custom 1 r.* id", "dump d4"),
    ] {
        let mut all = lines.to_vec();
        all.push(more);
        let (out, _dir) = run(&all, &[]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            out.status.code() == Some(1) && err.contains(&format!(", which {owner} (in.t:")),
            "{more}: {err}"
        );
    }
}
