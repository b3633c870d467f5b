//! `compute temp`, the built-in `thermo_temp` and `compute_modify`: the thermo rows of the
//! scripts in tests/data/liggghts/compute_temp against the logs LIGGGHTS 3.8.0 wrote for
//! them (to 1e-12 relative), the warnings, and the errors of bad input at their word.

mod common;
use common::*;

/// Run granroast on `script` of the case and compare its thermo rows with `log`'s;
/// returns granroast's screen output and LIGGGHTS' blocks.
fn compare_with_liggghts(script: &str, log: &str) -> (String, Vec<Vec<Vec<f64>>>) {
    let dir = copy_case("liggghts/compute_temp");
    let out = granroast_ok(dir.path(), &["-in", script, "-log", "none"]);
    let theirs = thermo_blocks(&std::fs::read_to_string(dir.path().join(log)).unwrap());
    let ours = thermo_blocks(&out);
    assert_eq!(ours.len(), theirs.len(), "{script}: number of runs");
    for (run, (a, b)) in ours.iter().zip(&theirs).enumerate() {
        assert_eq!(a.len(), b.len(), "{script}: rows of run {}", run + 1);
        for (ra, rb) in a.iter().zip(b) {
            for (c, (x, y)) in ra.iter().zip(rb).enumerate() {
                let err = (x - y).abs() / x.abs().max(y.abs()).max(1e-300);
                assert!(
                    err <= 1e-12,
                    "{script}, run {}, step {}, column {}: granroast {x:e}, LIGGGHTS {y:e} ({err:.1e})",
                    run + 1,
                    ra[0],
                    c + 1
                );
            }
        }
    }
    (out, theirs)
}

/// Five spheres: `compute temp` of three groups and `thermo_temp`, the vector, `extra`
/// from 0 to 15 (the temperature 0 where the degrees of freedom are not positive), and a
/// sphere deleted between runs (counted again at the next run).
#[test]
fn five_spheres_match_liggghts() {
    let (_, theirs) = compare_with_liggghts("in.five", "log.five");
    assert_eq!(
        theirs.iter().map(Vec::len).collect::<Vec<_>>(),
        [1, 1, 1, 3]
    );
    // the case does test something: T (column 5) changes with extra and is 0 at dof 0
    let t: Vec<f64> = theirs.iter().map(|b| b[0][4]).collect();
    assert!(t[0] > 1e18 && t[1] < t[0] && t[2] == 0.0);
}

/// Insertion during runs: thermo_temp with `dynamic yes` counts the spheres at each row,
/// T counts them when the run starts (0 during the first run, which starts empty; 20 in
/// the second, which inserts 10 more).
#[test]
fn insertion_counts_at_the_run_start_unless_dynamic() {
    let (out, theirs) = compare_with_liggghts("in.insert", "log.insert");
    let (first, second) = (&theirs[0], &theirs[1]);
    assert!(first[1..].iter().all(|r| r[3] > 0.0 && r[4] == 0.0));
    let last = second.last().unwrap();
    assert!(last[1] == 30.0 && last[4] > last[3]);
    assert!(
        out.contains("WARNING: in.insert:25:16: changing compute thermo_temp: LIGGGHTS 3.8.0 warns that changing the thermo_temp compute is deprecated"),
        "{out}"
    );
}

/// `thermo_modify norm yes` divides the vector but not the temperatures; a keyword given
/// twice keeps its last value (with a warning); thermo_temp removed and defined again.
#[test]
fn norm_repeats_and_a_new_thermo_temp_match_liggghts() {
    let (out, _) = compare_with_liggghts("in.norm", "log.norm");
    for w in [
        "WARNING: in.norm:22:38: extra is given twice (first at column 18); the last value, 0, is used, as in LIGGGHTS",
        "WARNING: in.norm:22:46: dynamic is given twice (first at column 26); the last value, no, is used, as in LIGGGHTS",
        "WARNING: in.norm:30:16: changing compute thermo_temp",
    ] {
        assert!(out.contains(w), "missing '{w}' in\n{out}");
    }
}

/// `thermo_modify norm yes` divides the sums over particles (`ke`, `erotate/sphere`,
/// `reduce sum`, scalar and vector) but not `reduce ave`, `reduce max` or a variable.
#[test]
fn norm_divides_the_extensive_computes_as_liggghts() {
    let (_, theirs) = compare_with_liggghts("in.norm_computes", "log.norm_computes");
    let row = &theirs[0][0];
    // columns: step atoms K R S[1] S[2] S[3] A[1] A[2] M S1 v_k
    assert!(
        (row[11] - 5.0 * row[2]).abs() < 1e-15,
        "v_k is K times 5: {row:?}"
    );
    assert!(
        (row[6] - row[8]).abs() < 1e-15,
        "sum/5 of vz is its average: {row:?}"
    );
}

/// `run N pre no` (after the first run) does not count the group again: the sphere
/// deleted before it still counts, until the next run with the set-up.
#[test]
fn run_pre_no_keeps_the_count_as_liggghts() {
    let (_, theirs) = compare_with_liggghts("in.preno", "log.preno");
    let t: Vec<f64> = theirs.iter().map(|b| b[0][2]).collect();
    assert!(t[1] < t[0] && t[2] > t[0], "{t:?}");
}

/// thermo_temp exists before the box (compute_modify works there, as in LIGGGHTS) and
/// again after `clear`, with the default settings.
#[test]
fn thermo_temp_exists_from_the_start_and_after_clear() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("data.two"), DATA_TWO).unwrap();
    let body = format!(
        "{}read_data data.two\nneighbor 0.002 bin\nneigh_modify delay 0\n{MATERIALS_TWO}\n\
         thermo_style custom step c_thermo_temp\nthermo_modify format float %.16g\nrun 0\n",
        settings!()
    );
    let script = format!("compute_modify thermo_temp extra 6\n{body}clear\n{body}");
    std::fs::write(dir.path().join("in.c"), script).unwrap();
    let out = granroast_ok(dir.path(), &["-in", "in.c", "-log", "none"]);
    let rows: Vec<f64> = thermo_blocks(&out).iter().map(|b| b[0][1]).collect();
    // two spheres (diameters 0.010 and 0.008): dof 6 - 6 = 0 first, then 6 - 3 = 3 after clear
    let mass = |r: f64, rho: f64| 4.0 / 3.0 * std::f64::consts::PI * r * r * r * rho;
    let mv2 = mass(0.005, 2500.0) * 1.04 + mass(0.004, 7800.0) * 0.26;
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0], 0.0);
    let want = mv2 / (3.0 * 1.3806504e-23);
    assert!(
        (rows[1] - want).abs() <= 1e-12 * want,
        "{} vs {want}",
        rows[1]
    );
}

/// The usual start: settings, two spheres, materials, a temperature T and a ke K.
const PRE: &str = "atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
read_data data.two
neighbor 0.002 bin
neigh_modify delay 0
compute T all temp
compute K all ke";

/// An error case: the script after [`PRE`] with the blamed word between `⟦` and `⟧`
/// (`⟦⟧`: just past the end of the line), and a part of the message.
struct Case {
    script: &'static str,
    msg: &'static str,
}

const CASES: &[Case] = &[
    Case { script: "compute_modify ⟦⟧", msg: "missing argument: expected compute ID" },
    Case { script: "compute_modify ⟦nosuch⟧ extra 1", msg: "unknown compute ID 'nosuch' for compute_modify: the computes are thermo_temp, T, K" },
    Case { script: "compute_modify T ⟦⟧", msg: "missing argument: expected a compute_modify keyword (extra, dynamic)" },
    Case { script: "compute_modify T ⟦foo⟧ 1", msg: "unknown compute_modify keyword 'foo': expected extra or dynamic" },
    Case { script: "compute_modify T extra 0 ⟦dyn⟧ yes", msg: "unknown compute_modify keyword 'dyn'" },
    Case { script: "compute_modify T ⟦extra/dof⟧ 0", msg: "'extra/dof' is from later LAMMPS versions: LIGGGHTS 3.8.0 and granroast call it 'extra'" },
    Case { script: "compute_modify T ⟦dynamic/dof⟧ yes", msg: "call it 'dynamic'" },
    Case { script: "compute_modify T ⟦thermo⟧ yes", msg: "compute_modify keyword 'thermo' is not supported by granroast: it says whether compute pe adds" },
    Case { script: "compute_modify K ⟦extra⟧ 1", msg: "compute_modify extra: compute K is style ke, which has no degrees of freedom" },
    Case { script: "compute_modify K ⟦dynamic⟧ yes", msg: "compute_modify dynamic: compute K is style ke" },
    Case { script: "compute_modify T extra ⟦1.5⟧", msg: "expected an integer for extra (the degrees of freedom to subtract), found '1.5'" },
    Case { script: "compute_modify T extra ⟦1e1⟧", msg: "write it without a decimal point or exponent" },
    Case { script: "compute_modify T extra ⟦--3⟧", msg: "expected an integer for extra" },
    Case { script: "compute_modify T extra ⟦99999999999⟧", msg: "extra 99999999999 is out of range: it must lie between -2147483648 and 2147483647" },
    Case { script: "compute_modify T extra ⟦⟧", msg: "missing argument: expected extra (the degrees of freedom to subtract) (an integer)" },
    Case { script: "compute_modify T dynamic ⟦maybe⟧", msg: "unknown dynamic value 'maybe': expected one of yes, no" },
    Case { script: "compute_modify T dynamic ⟦1⟧", msg: "unknown dynamic value '1'" },
    Case { script: "compute_modify T extra 1 dynamic ⟦⟧", msg: "missing argument: expected dynamic value (yes, no)" },
    Case { script: "compute T2 all temp ⟦3⟧", msg: "unexpected extra argument '3'" },
    Case { script: "compute ⟦thermo_temp⟧ all temp", msg: "compute thermo_temp already exists: uncompute it first" },
    Case { script: "uncompute thermo_temp\ncompute_modify ⟦thermo_temp⟧ extra 0", msg: "unknown compute ID 'thermo_temp' for compute_modify: the computes are T, K" },
    Case { script: "thermo_style custom step ⟦c_T[7]⟧\nrun 0", msg: "compute T has no global vector element 7" },
];

/// What is wrong with the error of case `c` (after [`PRE`]), if anything.
fn problem(c: &Case) -> Option<String> {
    marked_error(&format!("{PRE}\n{}\n", c.script), c.msg).map(|p| format!("{}: {p}", c.script))
}

#[test]
fn bad_input_names_its_word() {
    check_all_at_once(CASES, problem);
}
