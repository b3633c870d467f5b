//! fix store/state, ave/correlate, drag and dt/reset against LIGGGHTS 3.8.0 (the cases
//! tests/data/liggghts/store_state, ave_correlate, drag, dt_reset: the 8 free spheres of
//! force_fixes/constraints, periodic in x and y, on a floor under gravity, with
//! `atom_modify sort 0 0.0`), on 1 and 2 threads; fix recenter (a LAMMPS style LIGGGHTS
//! 3.8.0 does not have) unknown; and the errors of bad input, each at its word.

mod common;
use common::*;

use std::path::Path;

/// Run `script` of the copied case in `dir` with its output names `from` renamed to
/// `to` (so the references stay), on `threads` threads; returns the screen output.
fn run_renamed(dir: &Path, script: &str, renames: &[(&str, &str)], threads: &str) -> String {
    let mut text = std::fs::read_to_string(dir.join(script)).unwrap();
    for (from, to) in renames {
        text = text.replace(from, to);
    }
    std::fs::write(dir.join("in.ours"), text).unwrap();
    granroast_ok(
        dir,
        &["-in", "in.ours", "-log", "log.ours", "-threads", threads],
    )
}

/// The text of `name` in `dir`.
fn text(dir: &Path, name: &str) -> String {
    read_text(dir, name)
}

/// The thermo rows of `ncols` numbers of LIGGGHTS' log `reference` and of ours are the
/// same numbers, to the bit (both printed with `%.16g`); returns their count.
fn same_thermo(dir: &Path, reference: &str, ncols: usize) -> usize {
    let want = thermo_rows(&text(dir, reference), ncols);
    let got = thermo_rows(&text(dir, "log.ours"), ncols);
    assert!(!want.is_empty(), "no thermo rows in {reference}");
    assert_eq!(want, got, "thermo rows differ from LIGGGHTS' {reference}");
    want.len()
}

/// Run a case on 1 and 2 threads: each time every `(ours, reference)` file pair must be
/// identical text, and the thermo rows of `ncols` columns those of `log`; the outputs
/// of the two thread counts are the same bytes.
fn check_case(case: &str, renames: &[(&str, &str)], log: Option<(&str, usize)>) {
    let mut outputs = Vec::new();
    for threads in ["1", "2"] {
        let dir = copy_case(&format!("liggghts/{case}"));
        let d = dir.path();
        run_renamed(d, "in.liggghts", renames, threads);
        let mut all = String::new();
        for (reference, ours) in renames {
            let (want, got) = (text(d, reference), text(d, ours));
            assert!(
                want == got,
                "{case}: {ours} differs from LIGGGHTS' {reference} on {threads} thread(s)"
            );
            all.push_str(&got);
        }
        if let Some((log, ncols)) = log {
            assert!(same_thermo(d, log, ncols) > 5);
        }
        outputs.push(all);
    }
    assert!(outputs[0] == outputs[1], "{case}: 1 and 2 threads differ");
}

#[test]
fn store_state_matches_liggghts() {
    // dump: N = 0 attributes (at definition) and c_/v_ values (at run 0's set-up), N = 25
    // and 10 (com yes) attributes, N = 20 and 5 with c_, v_ and f_ of another
    // store/state; dump2: N = 0 defined between runs; dump3: after write_restart, clear
    // and read_restart, fixes defined again hold their saved values
    check_case(
        "store_state",
        &[
            ("dump.store_state", "dump.ours"),
            ("dump.store_state2", "dump.ours2"),
            ("dump.store_state3", "dump.ours3"),
        ],
        None,
    );
    // the restored values are those of the first definition (step 0), not of step 160
    let dir = copy_case("liggghts/store_state");
    let first = &read_dump(&dir.path().join("dump.store_state"))[&0];
    let restored = &read_dump(&dir.path().join("dump.store_state3"))[&160];
    let col = |s: &Snapshot, n: &str| s.cols.iter().position(|c| c == n).unwrap();
    for (a, b) in first.rows.iter().zip(&restored.rows) {
        assert_eq!(a[col(first, "x")], b[col(restored, "f_s0[1]")]);
        assert_ne!(b[col(restored, "x")], b[col(restored, "f_s0[1]")]);
    }
}

#[test]
fn ave_correlate_matches_liggghts() {
    // all six types, ave one and running, start, prefactor, titles, overwrite; thermo
    // reads f_ID[I][J] (identical with %.16g)
    let files = ["auto", "upper", "lower", "autoupper", "autolower", "full"];
    let renames: Vec<(String, String)> = files
        .iter()
        .map(|f| (format!("ref.{f}"), format!("corr.{f}")))
        .collect();
    let renames: Vec<(&str, &str)> = renames
        .iter()
        .map(|(a, b)| (a.as_str(), b.as_str()))
        .collect();
    check_case("ave_correlate", &renames, Some(("log.ave_correlate", 9)));
    let dir = copy_case("liggghts/ave_correlate");
    // LIGGGHTS' header of type lower names only the pairs j < i - 1
    let lower = text(dir.path(), "ref.lower");
    assert!(lower.contains("\n# Index TimeDelta Ncount v_vz2*c_kk\n"));
}

#[test]
fn drag_matches_liggghts() {
    check_case("drag", &[("dump.drag", "dump.ours")], Some(("log.drag", 8)));
}

#[test]
fn dt_reset_matches_liggghts() {
    // the time step, the simulated time and the step of the last change, every row
    check_case(
        "dt_reset",
        &[("dump.dt_reset", "dump.ours")],
        Some(("log.dt_reset", 4)),
    );
}

/// Definitions the error cases use: a global and a per-particle compute, an equal- and
/// an atom-style variable.
const DEFINITIONS: &str = "compute ke all ke
compute kea all ke/atom
variable eq equal step
variable at atom vx
";

#[test]
fn bad_store_state_input() {
    check_error_cases(
        DEFINITIONS,
        &[
            error_case("fix s all store/state ⟦-1⟧ x", "must not be negative"),
            error_case("fix s all store/state ⟦x⟧ x", "integer"),
            error_case("fix s all store/state 0 ⟦⟧", "expected a value to store"),
            error_case(
                "fix s all store/state 0 ⟦q⟧",
                "granular particles have no attribute 'q'",
            ),
            error_case(
                "fix s all store/state 0 x ⟦foo⟧",
                "unknown fix store/state value or keyword 'foo'",
            ),
            error_case(
                "fix s all store/state 0 x ⟦kind⟧ yes",
                "the only keyword of LIGGGHTS 3.8.0",
            ),
            error_case("fix s all store/state 0 x com ⟦maybe⟧", "yes or no"),
            error_case("fix s all store/state 0 x com ⟦⟧", "missing argument"),
            error_case(
                "fix s all store/state 0 x com yes ⟦vx⟧",
                "come before the keyword com",
            ),
            error_case(
                "fix s all store/state 0 ⟦c_nope⟧",
                "unknown compute ID 'nope'",
            ),
            error_case("fix s all store/state 0 ⟦c_ke⟧", "gives global values"),
            error_case("fix s all store/state 0 ⟦v_eq⟧", "atom-style variable"),
            error_case(
                "fix s all store/state 0 ⟦f_s⟧",
                "cannot store its own values",
            ),
            error_case(
                "fix s all store/state 0 ⟦c_kea[2]⟧",
                "one value per particle",
            ),
        ],
    );
}

#[test]
fn bad_ave_correlate_input() {
    check_error_cases(
        DEFINITIONS,
        &[
            error_case("fix c all ave/correlate ⟦0⟧ 5 100 c_ke", "must be positive"),
            error_case(
                "fix c all ave/correlate 10 5 ⟦25⟧ c_ke",
                "must be a multiple of Nevery",
            ),
            error_case(
                "fix c all ave/correlate 10 ⟦20⟧ 100 c_ke",
                "the longest lag must fit between two outputs",
            ),
            error_case(
                "fix c all ave/correlate 10 5 100 c_ke ⟦overwrite⟧",
                "only with 'ave running'",
            ),
            error_case(
                "fix c all ave/correlate 10 5 100 c_ke type ⟦sideways⟧",
                "unknown type 'sideways'",
            ),
            error_case(
                "fix c all ave/correlate 10 5 100 c_ke ave ⟦window⟧ 3",
                "unknown ave setting 'window'",
            ),
            error_case("fix c all ave/correlate 10 5 100 ⟦x⟧", "expected a value"),
            error_case(
                "fix c all ave/correlate 10 5 100 c_ke ⟦bogus⟧",
                "unknown fix ave/correlate keyword 'bogus'",
            ),
            error_case(
                "fix c all ave/correlate 10 5 100 c_ke start ⟦⟧",
                "missing argument",
            ),
            error_case("fix c all ave/correlate 10 5 100 ⟦c_nope⟧", "nope"),
            error_case("fix c all ave/correlate 10 5 100 ⟦v_at⟧", "at"),
            error_case("fix c all ave/correlate 10 5 100 ⟦c_kea⟧", "kea"),
            error_case("fix c all ave/correlate 10 5 100 ⟦f_c⟧", "its own values"),
        ],
    );
}

#[test]
fn bad_drag_dt_reset_recenter_input() {
    check_error_cases(
        DEFINITIONS,
        &[
            error_case("fix d all drag 0 0 ⟦abc⟧ 1 0.1", "z"),
            error_case("fix d all drag 0 NULL 0 1 ⟦⟧", "missing argument"),
            error_case(
                "fix d all drag 0 0 0 1 0.1 ⟦7⟧",
                "unexpected extra argument '7'",
            ),
            error_case("fix t all dt/reset ⟦0⟧ NULL NULL 0.1", "must be positive"),
            error_case("fix t all dt/reset 10 ⟦-1⟧ NULL 0.1", "0 or more"),
            error_case(
                "fix t all dt/reset 10 1e-5 ⟦1e-6⟧ 0.1",
                "must be larger than Tmin",
            ),
            error_case("fix t all dt/reset 10 NULL NULL ⟦0⟧", "positive"),
            error_case(
                "fix t all dt/reset 10 NULL NULL 0.1 units ⟦reduced⟧",
                "unknown units 'reduced'",
            ),
            error_case(
                "fix t all dt/reset 10 NULL NULL 0.1 ⟦every⟧ 5",
                "unknown fix dt/reset keyword 'every'",
            ),
            error_case(
                "fix r all ⟦recenter⟧ INIT INIT INIT",
                "unknown fix style 'recenter'",
            ),
        ],
    );
}

#[test]
fn ave_correlate_refuses_counts_beyond_32_bits_and_tables_too_large() {
    check_error_cases(
        DEFINITIONS,
        &[
            // LIGGGHTS reads Nevery, Nrepeat, Nfreq as 32-bit ints (it aborted allocating)
            error_case(
                "fix c all ave/correlate 1 ⟦1000000000000⟧ 1000000000000 c_ke ave running",
                "Nrepeat (time lags: samples kept) must be at most 2147483647",
            ),
            error_case(
                "fix c all ave/correlate ⟦3000000000⟧ 1 3000000000 c_ke",
                "Nevery (use the values every this many steps) must be at most 2147483647",
            ),
            error_case(
                "fix c all ave/correlate 1 1 ⟦2147483648⟧ c_ke",
                "Nfreq (output every this many steps) must be at most 2147483647",
            ),
            // within 32 bits, but the tables would not fit in memory
            error_case(
                "fix c all ave/correlate 1 ⟦2000000000⟧ 2000000000 c_ke c_ke ave running",
                "lags of 2 values (2 pairs) need tables of 12000000000 values, more than granroast allows",
            ),
        ],
    );
}

#[test]
fn ave_correlate_and_ave_time_refuse_an_array_element() {
    check_error_cases(
        DEFINITIONS,
        &[
            error_case(
                "fix c1 all ave/correlate 1 2 2 c_ke\nfix c all ave/correlate 2 2 2 ⟦f_c1[1][3]⟧",
                "'f_c1[1][3]': fix ave/correlate takes global scalars and vector elements",
            ),
            error_case(
                "fix c1 all ave/correlate 1 2 2 c_ke\nfix t all ave/time 2 1 2 c_ke ⟦f_c1[1][3]⟧",
                "not an element of a global array (LIGGGHTS: Fix ave/time fix does not calculate a vector)",
            ),
            error_case(
                "fix t all ave/time 2 1 2 ⟦c_ke[1][1]⟧",
                "fix ave/time takes global scalars and vector elements",
            ),
        ],
    );
}
