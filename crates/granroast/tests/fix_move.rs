//! `fix move` against LIGGGHTS 3.8.0 (tests/data/liggghts/fix_move): four groups of the
//! settle bed moved by rotate, wiggle (x and y free), variable (equal-style) and linear (z
//! free), the rest under nve/sphere, over two runs: every particle to the bit, on one and
//! two threads; the same run split by write_restart / read_restart; and the errors, each
//! at its word.

mod common;
use common::*;

#[test]
fn moved_groups_match_liggghts_to_the_bit_on_any_thread_count() {
    for threads in ["1", "2"] {
        let dir = copy_case("liggghts/fix_move");
        granroast_ok(
            dir.path(),
            &[
                "-in",
                "in.liggghts",
                "-var",
                "skin",
                "0.001",
                "-log",
                "none",
                "-threads",
                threads,
            ],
        );
        let (want, got) = (
            dir.path().join("dump.fix_move"),
            dir.path().join("dump.ref"),
        );
        compare_dumps(&want, &got, 0.0, None, &[], 0.0);
    }
}

/// The run split at step 300 by write_restart and read_restart (the groups come from the
/// restart file, the fixes are defined again) ends where the whole run ends, to the bit:
/// each particle's original position and the fix's time origin are kept.
#[test]
fn a_restart_keeps_the_original_positions_and_the_time_origin() {
    let dir = copy_case("liggghts/fix_move");
    let d = dir.path();
    let script = std::fs::read_to_string(d.join("in.liggghts")).unwrap();
    let lines: Vec<&str> = script.lines().collect();
    let last_run = lines.iter().rposition(|l| l.starts_with("run")).unwrap();
    let first = format!(
        "{}\nwrite_restart restart.*\n",
        lines[..last_run].join("\n")
    );
    std::fs::write(d.join("in.first"), first).unwrap();
    granroast_ok(
        d,
        &[
            "-in", "in.first", "-var", "skin", "0.001", "-log", "none", "-screen", "none",
        ],
    );
    assert!(d.join("restart.300").exists());
    let setting = [
        "#",
        "atom_style",
        "atom_modify",
        "newton",
        "units",
        "read_data",
        "region",
        "group",
        "boundary",
        "communicate",
        "run",
    ];
    let definitions: Vec<&str> = lines
        .iter()
        .filter(|l| !setting.iter().any(|s| l.starts_with(s)))
        .copied()
        .collect();
    let second = format!(
        "atom_style granular\natom_modify map array sort 0 0.0\nnewton off\nunits si\n\
         read_restart restart.300\n{}\nrun 300\n",
        definitions.join("\n")
    );
    std::fs::write(d.join("in.second"), second).unwrap();
    std::fs::remove_file(d.join("dump.ref")).unwrap();
    granroast_ok(
        d,
        &[
            "-in",
            "in.second",
            "-var",
            "skin",
            "0.001",
            "-log",
            "none",
            "-screen",
            "none",
        ],
    );
    let want = read_dump(&d.join("dump.fix_move"));
    let got = read_dump(&d.join("dump.ref"));
    for step in [400, 500, 600] {
        let (a, b) = (&want[&step], &got[&step]);
        assert_eq!(a.cols, b.cols);
        assert_eq!(a.rows, b.rows, "step {step} after the restart");
    }
}

const CASES: &[ErrorCase] = &[
    error_case(
        "fix a all move ⟦spin⟧ 1 2 3",
        "unknown fix move style 'spin': expected one of linear, wiggle, rotate, variable",
    ),
    error_case("fix a all move linear 1 ⟦fast⟧ 0", "Vy (a number or NULL)"),
    error_case("fix a all move linear 1 2 ⟦⟧", "missing argument"),
    error_case(
        "fix a all move wiggle 0.1 NULL NULL ⟦0⟧",
        "period must be positive",
    ),
    error_case(
        "fix a all move rotate 0 0 0 0 0 ⟦0⟧ 1",
        "the rotation axis Rx Ry Rz is zero",
    ),
    error_case(
        "fix a all move variable ⟦dx⟧ NULL NULL NULL NULL NULL",
        "'dx': expected an equal-style variable v_name or NULL",
    ),
    error_case(
        "fix a all move linear 1 0 0 units ⟦⟧",
        "missing argument: expected units (box, lattice)",
    ),
    error_case(
        "fix a all move linear 1 0 0 units ⟦reduced⟧",
        "unknown units 'reduced': expected one of box, lattice",
    ),
    error_case(
        "fix a all move linear 1 0 0 ⟦speed⟧ 2",
        "unknown fix move keyword 'speed': expected one of units",
    ),
];

#[test]
fn every_bad_fix_move_names_its_word() {
    check_error_cases("", CASES);
}
