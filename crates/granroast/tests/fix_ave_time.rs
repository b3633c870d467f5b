//! `fix ave/time` against LIGGGHTS 3.8.0 (tests/data/liggghts/fix_ave_time): the files it
//! writes (byte for byte) and its values in thermo and in a variable (to 1e-12 relative)
//! on six spheres falling on a floor; the sampling schedules (fixes defined between runs,
//! `start`, windows across runs, `reset_timestep`); and the errors, each at its word.

mod common;
use common::*;

use std::path::Path;

/// Compare the thermo rows of LIGGGHTS' log `log` with granroast's `out`, to 1e-12 of
/// each column's largest value.
fn compare_thermo(dir: &Path, log: &str, out: &str, ncols: usize, nrows: usize) {
    let want = thermo_rows(&std::fs::read_to_string(dir.join(log)).unwrap(), ncols);
    let got = thermo_rows(out, ncols);
    assert_eq!(want.len(), nrows, "LIGGGHTS' {log} has {nrows} rows");
    assert_eq!(got.len(), nrows, "granroast's rows:\n{out}");
    for c in 0..ncols {
        let scale = want.iter().map(|r| r[c].abs()).fold(0.0, f64::max);
        for (a, b) in want.iter().zip(&got) {
            let err = (a[c] - b[c]).abs() / scale.max(1e-300);
            assert!(
                err < 1e-12,
                "step {}, column {}: LIGGGHTS {} granroast {} ({err:.1e})",
                a[0],
                c + 1,
                a[c],
                b[c]
            );
        }
    }
}

/// Each granroast output file `ave.<name>` is LIGGGHTS' `ref.<name>`, byte for byte.
fn compare_file(dir: &Path, got: &str, want: &str) -> String {
    let want = std::fs::read_to_string(dir.join(want)).unwrap();
    let got = std::fs::read_to_string(dir.join(got)).unwrap();
    assert_eq!(got, want, "granroast's file differs from LIGGGHTS'");
    got
}

#[test]
fn falling_bed_matches_liggghts() {
    let dir = copy_case("liggghts/fix_ave_time");
    // the reference files are renamed: granroast writes the script's names afresh
    for f in ["one", "running", "window"] {
        assert!(!dir.path().join(format!("ave.{f}")).exists());
    }
    let out = granroast_ok(dir.path(), &["-in", "in.liggghts", "-log", "none"]);
    let one = compare_file(dir.path(), "ave.one", "ref.one");
    compare_file(dir.path(), "ave.running", "ref.running");
    let window = compare_file(dir.path(), "ave.window", "ref.window");
    assert!(
        one.starts_with("# Time-averaged data for fix one\n# TimeStep c_K c_R c_sumvz v_z4\n1000 ")
    );
    assert!(window.starts_with("# window of 3\nstep k z4 R s\n3000 "));
    // 11 rows in the first run (0 to 10500), 11 in the second (10500 again to 20000)
    compare_thermo(dir.path(), "log.ave_time", &out, 17, 23);
    // the spheres collide: the rotational energy changes
    let rows = thermo_rows(&out, 17);
    assert!(rows[0][2] != rows[22][2]);
}

#[test]
fn sampling_schedules_match_liggghts() {
    let dir = copy_case("liggghts/fix_ave_time");
    for f in ["q1", "q2", "w", "a", "b", "c"] {
        std::fs::remove_file(dir.path().join(format!("ref.{f}"))).unwrap();
    }
    let out = granroast_ok(dir.path(), &["-in", "in.schedule", "-log", "none"]);
    // the reference files, kept aside before the run wrote them again
    let data = data_dir().join("liggghts/fix_ave_time");
    for f in ["q1", "q2", "w", "a", "b", "c"] {
        let want = std::fs::read_to_string(data.join(format!("ref.{f}"))).unwrap();
        let got = std::fs::read_to_string(dir.path().join(format!("ref.{f}"))).unwrap();
        assert_eq!(got, want, "ref.{f}");
    }
    compare_thermo(dir.path(), "log.schedule", &out, 6, 17);
}

#[test]
fn a_second_file_warns_and_the_first_is_left_alone() {
    let dir = copy_case("liggghts/fix_ave_time");
    let script = std::fs::read_to_string(dir.path().join("in.schedule"))
        .unwrap()
        .replace("file ref.a", "file first.a file ref.a");
    std::fs::write(dir.path().join("in.twice"), script).unwrap();
    let out = granroast_ok(dir.path(), &["-in", "in.twice", "-log", "none"]);
    assert!(
        out.contains("file names a second output file (the first at column 31): the fix writes to ref.a only"),
        "{out}"
    );
    assert!(!dir.path().join("first.a").exists());
    let want = std::fs::read_to_string(data_dir().join("liggghts/fix_ave_time/ref.a")).unwrap();
    assert_eq!(
        std::fs::read_to_string(dir.path().join("ref.a")).unwrap(),
        want
    );
}

/// The start of every error script: two spheres, materials, a compute and a variable
/// (lines 1 to 19).
const PRE: &str = concat!(
    common::settings!(),
    "read_data data.two
neighbor 0.002 bin
neigh_modify delay 0
"
);

/// One error case: the lines after [`PRE`] and the materials, with the word to blame
/// between `⟦` and `⟧`, and a part of the message.
struct Case {
    script: &'static str,
    msg: &'static str,
}

const fn case(script: &'static str, msg: &'static str) -> Case {
    Case { script, msg }
}

const CASES: &[Case] = &[
    case("fix a all ave/time 3 1 ⟦10⟧ c_K", "Nfreq 10 must be a multiple of Nevery 3"),
    case(
        "fix a all ave/time 2 ⟦6⟧ 10 c_K",
        "Nrepeat 6 samples every 2 steps span 12 steps, more than Nfreq 10",
    ),
    case("fix a all ave/time ⟦0⟧ 1 10 c_K", "Nevery (use the values every this many steps) must be positive, found 0"),
    case("fix a all ave/time 1 ⟦0⟧ 10 c_K", "Nrepeat (values in one average) must be positive"),
    case("fix a all ave/time 1 1 ⟦0⟧ c_K", "Nfreq (average every this many steps) must be positive"),
    case("fix a all ave/time 1 1 10 ⟦foo⟧", "expected a value to average: c_ID, c_ID[I], f_ID, f_ID[I] or v_name"),
    case("fix a all ave/time 1 1 10 ⟦⟧", "expected a value to average"),
    case("fix a all ave/time 1 1 10 ⟦c_nope⟧", "'c_nope': there is no compute nope"),
    case("fix a all ave/time 1 1 10 c_K ⟦c_K[1]⟧", "'c_K[1]': compute K (ke) has no global vector element 1"),
    case("fix a all ave/time 1 1 10 ⟦c_K[x]⟧", "the index in brackets must be a non-negative integer"),
    case("fix a all ave/time 1 1 10 ⟦v_nope⟧", "'v_nope': there is no variable nope"),
    case("variable at atom x\nfix a all ave/time 1 1 10 ⟦v_at⟧", "variable at is atom-style"),
    case("fix a all ave/time 1 1 10 ⟦v_s[2]⟧", "an equal-style variable gives one value: write v_s without an index"),
    case("fix a all ave/time 1 1 10 ⟦f_a⟧", "fix a cannot average its own values"),
    case("fix a all ave/time 1 1 10 ⟦f_nope⟧", "'f_nope': there is no fix nope"),
    case(
        "fix s all ave/time 1 1 5 c_K\nfix a all ave/time 1 1 10 ⟦f_s⟧",
        "'f_s': fix s (ave/time) has its values ready every 5 steps only, but they would be read every 1 steps",
    ),
    case(
        "fix s all ave/time 1 1 5 c_K\nfix a all ave/time 5 1 10 ⟦f_s[1]⟧",
        "'f_s[1]': fix s (ave/time) has no global vector element 1",
    ),
    case(
        "fix s all ave/time 1 1 5 c_K v_s\nfix a all ave/time 5 1 10 ⟦f_s⟧",
        "'f_s': fix s (ave/time) has no global scalar (a global vector: name an element, f_s[1])",
    ),
    case(
        "fix s all ave/time 1 1 5 c_K v_s\nfix a all ave/time 5 1 10 ⟦f_s[3]⟧",
        "has no global vector element 3",
    ),
    case("fix a all ave/time 1 1 10 c_K mode ⟦vector⟧", "fix ave/time mode vector is not supported yet by granroast"),
    case("fix a all ave/time 1 1 10 c_K mode ⟦array⟧", "unknown mode 'array': expected one of scalar, vector"),
    case("fix a all ave/time 1 1 10 c_K file f.txt ⟦title3⟧ x", "title3 is the third header line of mode vector files"),
    case("fix a all ave/time 1 1 10 c_K ave running ⟦overwrite⟧", "fix ave/time overwrite is not supported yet"),
    case("fix a all ave/time 1 1 10 c_K off ⟦2⟧", "off 2: the fix has 1 value(s): expected a value number from 1 to 1"),
    case("fix a all ave/time 1 1 10 c_K ave window ⟦0⟧", "window M (outputs in the average) must be positive"),
    case("fix a all ave/time 1 1 10 c_K ave ⟦sometimes⟧", "unknown ave setting 'sometimes': expected one of one, running, window"),
    case("fix a all ave/time 1 1 10 c_K start ⟦1.5⟧", "expected an integer for start step"),
    case("fix a all ave/time 1 1 10 c_K file ⟦⟧", "missing argument: expected file name"),
    case(
        "fix a all ave/time 1 1 10 c_K ⟦bogus⟧ 3",
        "unknown fix ave/time keyword 'bogus': expected file, ave, start, off, title1, title2 or mode",
    ),
    case("fix a all ave/time 1 1 10 c_K ave one ⟦c_K⟧", "unknown fix ave/time keyword 'c_K'"),
    case("fix a all ave/time 1 1 10 c_K file ⟦no/such/dir/a.txt⟧", "fix a (ave/time): cannot open no/such/dir/a.txt"),
    case(
        "fix a all ave/time 1 1 10 c_K\nrun 3\nreset_timestep 100\n⟦run⟧ 20",
        "fix a (ave/time) was to sample step 10, but the run starts at step 100: the step was reset past it (LIGGGHTS: Fix ave/time missed timestep)",
    ),
    case(
        "fix a all ave/time 1 1 10 c_K\nthermo_style custom step f_a\nthermo 5\n⟦run⟧ 20",
        "thermo prints f_a every 5 steps, but fix a (ave/time) has its values ready every 10 steps only",
    ),
];

/// Check one case: None when granroast stops with the message at the marked word.
fn check(c: &Case) -> Option<String> {
    let head = format!("{PRE}{MATERIALS_TWO}\ncompute K all ke\nvariable s equal step\n");
    let script = format!("{head}{}\n", c.script);
    assert!(marked("in.x", &script).0.line > head.lines().count());
    marked_error(&script, c.msg).map(|what| format!("{}: {what}", c.script))
}

#[test]
fn every_bad_fix_ave_time_names_its_word() {
    check_all_at_once(CASES, check);
}
