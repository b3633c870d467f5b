//! `fix massflow/mesh` against LIGGGHTS 3.8.0 (tests/data/liggghts/massflow_mesh): the
//! global vector on every thermo line (`%.16g`), the markers `f_massflow_ID` and the
//! trajectories in the dumps, the `file` and `screen` lines, all bit for bit; on 1 and 2
//! threads; across `write_restart`/`read_restart`; and the errors of bad lines.

mod common;
use common::{compare_dumps, copy_case, error_problem, granroast, granroast_ok, marked};

use std::collections::BTreeMap;
use std::path::Path;

/// The thermo rows of a log: step -> the other numbers (lines whose first two words are
/// integers and whose other words are numbers).
fn thermo_rows(path: &Path) -> BTreeMap<i64, Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut rows = BTreeMap::new();
    for line in text.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        if w.len() < 3 || w[1].parse::<i64>().is_err() {
            continue;
        }
        let (Ok(step), Ok(values)) = (
            w[0].parse::<i64>(),
            w[1..]
                .iter()
                .map(|x| x.parse::<f64>())
                .collect::<Result<Vec<f64>, _>>(),
        ) else {
            continue;
        };
        // a run's first row comes twice (end of one run, start of the next): keep the first
        rows.entry(step).or_insert(values);
    }
    rows
}

/// Every thermo row of the reference log `reference` is in `ours` with the same bits.
fn same_thermo(reference: &Path, ours: &Path) {
    let (a, b) = (thermo_rows(reference), thermo_rows(ours));
    assert!(
        a.len() > 10,
        "{}: only {} thermo rows",
        reference.display(),
        a.len()
    );
    for (step, want) in &a {
        let got = b
            .get(step)
            .unwrap_or_else(|| panic!("{}: no thermo row at step {step}", ours.display()));
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(
            bits(got),
            bits(want),
            "thermo at step {step}: granroast {got:?}, LIGGGHTS {want:?}"
        );
    }
}

/// The dump `ours` equals the reference `reference` to the bit at every reference step.
fn same_dump(reference: &Path, ours: &Path) {
    let worst = compare_dumps(reference, ours, 0.0, None, &[], 0.0);
    assert_eq!(
        worst,
        0.0,
        "{} differs from {}",
        ours.display(),
        reference.display()
    );
}

/// Run `script` in a copy of the case with `more` arguments; the log is `log.gr`, the dump
/// `dump.ref`. Returns the folder and the screen output.
fn run_case(script: &str, more: &[&str]) -> (tempfile::TempDir, String) {
    let dir = copy_case("liggghts/massflow_mesh");
    let mut args = vec!["-in", script, "-log", "log.gr"];
    args.extend_from_slice(more);
    let screen = granroast_ok(dir.path(), &args);
    (dir, screen)
}

#[test]
fn a_plane_counts_what_liggghts_counts_once_and_multiple() {
    for threads in ["1", "2"] {
        let (dir, _) = run_case("in.liggghts", &["-threads", threads]);
        let (d, r) = (
            dir.path(),
            common::data_dir().join("liggghts/massflow_mesh"),
        );
        same_thermo(&r.join("log.plate"), &d.join("log.gr"));
        same_dump(&r.join("dump.plate"), &d.join("dump.ref"));
        let file = std::fs::read_to_string(d.join("flow.mo")).expect("flow.mo");
        let want = std::fs::read_to_string(r.join("flow.mo")).expect("reference flow.mo");
        assert_eq!(file, want, "the file of fix mo ({threads} threads)");
    }
}

#[test]
fn crossings_of_a_periodic_box_count_again_with_count_multiple() {
    let (dir, _) = run_case("in.periodic", &[]);
    let r = common::data_dir().join("liggghts/massflow_mesh");
    same_thermo(&r.join("log.periodic"), &dir.path().join("log.gr"));
    same_dump(&r.join("dump.periodic"), &dir.path().join("dump.ref"));
}

#[test]
fn point_at_outlet_counts_into_and_out_of_a_cylinder() {
    let (dir, _) = run_case("in.cyl", &[]);
    let r = common::data_dir().join("liggghts/massflow_mesh");
    same_thermo(&r.join("log.cyl"), &dir.path().join("log.gr"));
    same_dump(&r.join("dump.cyl"), &dir.path().join("dump.ref"));
}

#[test]
fn delete_atoms_removes_the_counted_at_the_next_build() {
    for threads in ["1", "2"] {
        let (dir, screen) = run_case("in.delete", &["-threads", threads]);
        let (d, r) = (
            dir.path(),
            common::data_dir().join("liggghts/massflow_mesh"),
        );
        same_thermo(&r.join("log.delete"), &d.join("log.gr"));
        same_dump(&r.join("dump.delete"), &d.join("dump.ref"));
        let file = std::fs::read_to_string(d.join("flow.md")).expect("flow.md");
        let want = std::fs::read_to_string(r.join("flow.md")).expect("reference flow.md");
        assert_eq!(file, want, "the file of fix md ({threads} threads)");
        // fix ms prints each particle it counts: ` ID d x y z vx vy vz `
        let lines: Vec<&str> = screen
            .lines()
            .filter(|l| {
                let w: Vec<&str> = l.split_whitespace().collect();
                w.len() == 8 && w[0].parse::<i64>().is_ok() && (w[1] == "0.004" || w[1] == "0.005")
            })
            .map(str::trim)
            .collect();
        let want = std::fs::read_to_string(r.join("screen_lines.delete")).expect("screen lines");
        assert_eq!(lines, want.lines().collect::<Vec<_>>(), "screen lines");
    }
}

#[test]
fn a_restart_keeps_what_liggghts_keeps() {
    let dir = copy_case("liggghts/massflow_mesh");
    let d = dir.path();
    granroast_ok(d, &["-in", "in.restart1", "-log", "log.gr1"]);
    granroast_ok(d, &["-in", "in.restart2", "-log", "log.gr2"]);
    let r = common::data_dir().join("liggghts/massflow_mesh");
    same_thermo(&r.join("log.restart1"), &d.join("log.gr1"));
    // the masses go on, the counts start again from 0, as in LIGGGHTS
    same_thermo(&r.join("log.restart2"), &d.join("log.gr2"));
    same_dump(&r.join("dump.restart2"), &d.join("dump.ref"));
}

/// The plate case's settings, materials and meshes (lines 1 to 23), for the error cases.
fn base() -> String {
    let text =
        std::fs::read_to_string(common::data_dir().join("liggghts/massflow_mesh/in.liggghts"))
            .expect("in.liggghts");
    let mut out = String::new();
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        out.push_str(line);
        out.push('\n');
        if line.starts_with("fix plate ") {
            break;
        }
    }
    out.push_str("fix kinked all mesh/surface file kinked.stl type 1\n");
    out
}

/// What is wrong with the error that `lines` (one word marked) after [`base`] stops with.
fn error_of(lines: &str, msg: &str) -> Option<String> {
    let dir = copy_case("liggghts/massflow_mesh");
    let (mark, text) = marked("in.x", &format!("{}{lines}\n", base()));
    std::fs::write(dir.path().join("in.x"), text).expect("write script");
    let out = granroast(
        dir.path(),
        &["-in", "in.x", "-log", "none", "-screen", "none"],
    );
    error_problem(&out, &mark, msg)
}

#[test]
fn bad_lines_are_errors_at_the_word_to_blame() {
    let cases: &[(&str, &str)] = &[
        (
            "fix mf all massflow/mesh mesh ⟦nope⟧ vec_side 0 0 -1",
            "there is no mesh 'nope'",
        ),
        (
            "fix mf all massflow/mesh mesh ⟦gravi⟧ vec_side 0 0 -1",
            "there is no mesh 'gravi'",
        ),
        (
            "fix mf all massflow/mesh mesh plate ⟦vec_side⟧ 1 0 0",
            "lies in (or too close to) the plane",
        ),
        (
            "fix mf all massflow/mesh mesh plate ⟦vec_side⟧ 1 0 1e-7",
            "< 1e-6",
        ),
        (
            "fix mf all massflow/mesh mesh plate ⟦vec_side⟧ 0 0 0",
            "must not be the zero vector",
        ),
        (
            "fix mf all massflow/mesh mesh ⟦kinked⟧ vec_side 0 0 1",
            "is not planar",
        ),
        (
            "fix mf all massflow/mesh mesh plate point_at_outlet 0 0 0 ⟦⟧",
            "point_at_outlet requires count once",
        ),
        (
            "fix mf all massflow/mesh mesh plate vec_side 0 0 1 count ⟦twice⟧",
            "once",
        ),
        (
            "fix mf all massflow/mesh mesh plate vec_side 0 0 1 ⟦bogus⟧ 3",
            "unknown fix massflow/mesh keyword 'bogus'",
        ),
        (
            "fix mf all massflow/mesh mesh plate vec_side 0 0 1 ⟦sum_property⟧ foo",
            "not supported yet by granroast",
        ),
        (
            "fix mf all massflow/mesh mesh plate vec_side 0 0 1 ⟦delete_atoms⟧ yes",
            "delete_atoms yes requires count once",
        ),
        (
            "fix mf all massflow/mesh mesh plate vec_side 0 0 1 ⟦inside_out⟧",
            "inside_out has no meaning without point_at_outlet",
        ),
        (
            "fix mf all massflow/mesh mesh plate ⟦⟧",
            "expected keyword vec_side",
        ),
        (
            "fix mf all massflow/mesh vec_side 0 0 1 ⟦⟧",
            "expected keyword mesh",
        ),
        (
            "fix mf all massflow/mesh mesh plate vec_side 0 0 ⟦⟧",
            "vec_side z",
        ),
        (
            "fix mf all massflow/mesh mesh plate vec_side 0 0 ⟦up⟧",
            "vec_side z",
        ),
        (
            "fix mf all massflow/mesh mesh plate vec_side 0 0 1 screen ⟦maybe⟧",
            "screen",
        ),
        (
            "fix mf all massflow/mesh mesh plate vec_side 0 0 1 count once file ⟦⟧",
            "file name",
        ),
        (
            "fix mf all massflow/mesh mesh plate vec_side 0 0 1 count once delete_atoms ⟦maybe⟧",
            "delete_atoms",
        ),
        ("fix mf all massflow/mesh mesh ⟦⟧", "fix mesh/surface"),
    ];
    let problems: Vec<String> = cases
        .iter()
        .filter_map(|(line, msg)| error_of(line, msg).map(|p| format!("{line}: {p}")))
        .collect();
    assert!(problems.is_empty(), "{}", problems.join("\n\n"));
}

#[test]
fn a_removed_mesh_is_an_error_at_the_next_run() {
    let problem = error_of(
        "fix mf all massflow/mesh mesh plate vec_side 0 0 -1\nunfix plate\n⟦run⟧ 10",
        "its mesh plate no longer exists",
    );
    assert!(problem.is_none(), "{}", problem.unwrap_or_default());
}
