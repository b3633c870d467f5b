//! The variable styles `world`, `universe`, `uloop`, `file` and `atomfile` against LIGGGHTS
//! 3.8.0 (tests/data/liggghts/variable_styles: a loop over runs whose lengths come from a
//! file, driven by a universe and a uloop variable stepped together, with per-particle
//! values from an atomfile in a dump, an atom-style formula and a compute reduce), and their
//! errors.

mod common;

use common::{check_all_at_once, copy_case, error_problem, granroast, marked, read_text};

/// The lines of a screen output that the script itself makes: its `print` lines, the
/// `Increment via next` lines and the thermo header and rows (not the banner, settings
/// reports and run statistics, which differ between the programs).
fn script_lines(screen: &str) -> Vec<String> {
    let keep = |l: &&str| {
        let words: Vec<&str> = l.split_whitespace().collect();
        l.starts_with("Increment via next")
            || l.starts_with("after:")
            || l.starts_with("w=")
            || l.starts_with("u=")
            || words.first() == Some(&"Step")
            || (words.len() == 4 && words.iter().all(|w| w.parse::<f64>().is_ok()))
    };
    screen.lines().filter(keep).map(str::to_string).collect()
}

#[test]
fn universe_uloop_file_and_atomfile_run_as_in_liggghts() {
    for threads in ["1", "2"] {
        let dir = copy_case("liggghts/variable_styles");
        std::fs::remove_file(dir.path().join("dump.variables")).expect("remove");
        let out = granroast(
            dir.path(),
            &["-in", "in.variables", "-log", "none", "-threads", threads],
        );
        let screen = String::from_utf8_lossy(&out.stdout).to_string();
        assert!(
            out.status.success(),
            "{screen}\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let reference = read_text(dir.path(), "screen.variables");
        let (ours, theirs) = (script_lines(&screen), script_lines(&reference));
        assert!(theirs.len() > 20, "{theirs:?}");
        assert_eq!(ours, theirs, "threads {threads}");
        // the dump holds each set of the atomfile (0 for particles a set leaves out)
        let dump = read_text(dir.path(), "dump.variables");
        let reference_dir = common::data_dir().join("liggghts/variable_styles");
        assert_eq!(dump, read_text(&reference_dir, "dump.variables"));
        // granroast keeps the universe counter in the process: no tmp.lammps.variable
        assert!(!dir.path().join("tmp.lammps.variable").exists());
    }
}

/// A bad line (one word marked `⟦word⟧`) after a box and the files `values.txt` (two
/// values) and `sets.txt` (a bad second set): what is wrong with the error granroast stops
/// with, if anything.
fn file_case_error(case: &(&str, &str)) -> Option<String> {
    let (line, msg) = *case;
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("values.txt"), "# two\n1\n2\n").expect("write");
    std::fs::write(dir.path().join("blank.txt"), "# none\n\n   \n").expect("write");
    std::fs::write(dir.path().join("sets.txt"), "1\n1 2.0\n2\n1 3\nx y\n").expect("write");
    std::fs::write(dir.path().join("count.txt"), "many\n1 2\n").expect("write");
    std::fs::write(dir.path().join("high.txt"), "1\n3 1.0\n").expect("write");
    let head = if line.starts_with("before the box") {
        "atom_style granular\n"
    } else {
        "atom_style granular\nregion b block 0 1 0 1 0 1\ncreate_box 1 b\ncreate_atoms 1 single 0.5 0.5 0.5\ncreate_atoms 1 single 0.2 0.2 0.2\n"
    };
    let line = line.trim_start_matches("before the box\n");
    let script = format!("{head}{line}\n");
    let (mark, text) = marked("in.x", &script);
    std::fs::write(dir.path().join("in.x"), text).expect("write script");
    let out = granroast(
        dir.path(),
        &["-in", "in.x", "-log", "none", "-screen", "none"],
    );
    error_problem(&out, &mark, msg).map(|what| format!("{line}: {what}"))
}

#[test]
fn bad_variable_lines_point_at_the_word() {
    const CASES: &[(&str, &str)] = &[
        (
            "variable w world a ⟦b⟧",
            "a world variable takes one value per partition, and granroast runs one partition: give exactly one value",
        ),
        ("variable u universe ⟦⟧", "missing argument: a universe variable needs at least one value"),
        ("variable l uloop ⟦0⟧", "a uloop variable needs a count of at least 1, found 0"),
        ("variable l uloop 3 ⟦wide⟧", "unexpected extra argument 'wide': a uloop variable takes N and optionally pad"),
        (
            "variable u universe a b\nvariable l ⟦uloop⟧ 3",
            "all universe and uloop variables must have the same number of values: u has 2, this one 3",
        ),
        (
            "variable u universe a b\nvariable i index x y\nnext u ⟦i⟧",
            "variable i is index-style while u is universe-style: the variables of one next must be of one style (universe and uloop mix)",
        ),
        (
            "variable w world a\nnext ⟦w⟧",
            "variable w is world-style: next steps index, loop, universe, uloop, file and atomfile variables",
        ),
        (
            "variable s string a\nvariable i index x y\nnext i ⟦s⟧",
            "variable s is string-style: next steps",
        ),
        ("variable i index x y\nnext i ⟦nope⟧", "unknown variable 'nope'"),
        ("variable f file ⟦missing.txt⟧", "cannot open variable file missing.txt"),
        (
            "variable f file ⟦blank.txt⟧",
            "variable file blank.txt holds no value (every line is blank or a comment)",
        ),
        ("variable f file values.txt ⟦more⟧", "unexpected"),
        (
            "variable a atomfile ⟦count.txt⟧",
            "count.txt:1: expected the number of lines of the next set of values, found 'many'",
        ),
        (
            "variable a atomfile sets.txt\nnext ⟦a⟧",
            "sets.txt:5: expected a particle ID (a positive integer) and a value, found 'x y'",
        ),
        (
            "variable a atomfile sets.txt\nvariable a delete\nprint \"$(⟦v_a[1]⟧)\"",
            "v_a[1]: there is no variable a",
        ),
        (
            "variable a atomfile ⟦high.txt⟧",
            "high.txt:2: particle ID 3 is above the largest ID, 2 (LIGGGHTS: Invalid atom ID in variable file)",
        ),
        (
            "before the box\n⟦variable⟧ a atomfile sets.txt",
            "variable atomfile before the simulation box exists",
        ),
        (
            "variable f file values.txt\nprint \"${f}\"\nnext f\nnext f\nprint \"⟦${f}⟧\"",
            "substitution of undefined variable 'f'",
        ),
    ];
    check_all_at_once(CASES, file_case_error);
}

/// The atomfile values stay with their particles, as LIGGGHTS's (a per-atom store):
/// replicate's copies take their original's value, and after `delete_atoms ... compress
/// yes` renumbers the particles each keeps its own (LIGGGHTS 3.8.0 on the same lines: sums
/// 13, 26 after replicate 2 1 1; 13 after deleting ID 1, which has no value, with the
/// former IDs 2, 3 and 75 now 1, 2 and 74 holding 1.5, 2.5 and 9).
#[test]
fn atomfile_values_follow_their_particles() {
    let dir = copy_case("liggghts/replicate");
    let d = dir.path();
    std::fs::write(d.join("vals.txt"), "3\n2 1.5\n3 2.5\n75 9.0\n").expect("write");
    let head = "atom_style granular\natom_modify map array sort 0 0.0\nboundary p p f\nnewton off\ncommunicate single vel yes\nunits si\nread_data data.bed75\nvariable a atomfile vals.txt\ncompute r all reduce sum v_a\nthermo_style custom step atoms c_r\nrun 0\n";
    let cases = [
        ("replicate 2 1 1 offset 0.024 0.0 0.0 shift 0 0 0\nrun 0\n", [13.0, 26.0]),
        ("group g1 id 1\ndelete_atoms group g1 compress yes\ndump d all custom 1 dump.a id v_a\ndump_modify d sort id\nrun 0\n", [13.0, 13.0]),
    ];
    for (tail, sums) in cases {
        std::fs::write(d.join("in.x"), format!("{head}{tail}")).expect("write");
        let out = common::granroast_ok(d, &["-in", "in.x", "-log", "none"]);
        let rows: Vec<f64> = common::thermo_blocks(&out)
            .iter()
            .map(|b| b[0][2])
            .collect();
        assert_eq!(rows, sums, "{tail}");
    }
    let dump = read_text(d, "dump.a");
    assert!(
        dump.contains("\n74 9 \n") || dump.contains("\n74 9\n"),
        "{dump}"
    );
    assert!(
        dump.contains("\n1 1.5") && dump.contains("\n2 2.5") && dump.contains("\n3 0"),
        "{dump}"
    );
}
