//! The computes coord/atom, pressure, pe, pe/atom, slice and property/local against
//! LIGGGHTS 3.8.0 on the scripts of tests/data/liggghts/computes_s27 (the bed of 96 spheres
//! of the computes case: periodic in x and y, group `small` = type 2, atom sorting off):
//! the dump and thermo rows, 1 and 2 threads, and the errors of bad input.

mod common;
use common::*;
use std::path::Path;

/// Run `script` in `dir` with `threads`; returns the screen output (the dump is dump.ref).
fn run(dir: &Path, script: &str, threads: &str) -> String {
    granroast_ok(dir, &["-in", script, "-log", "none", "-threads", threads])
}

/// The worst error of column `c` of the thermo rows of the first run of `ours` against
/// `theirs`, relative to the column's largest magnitude in `theirs`, over the rows with
/// step <= `upto`.
fn column_error(ours: &[Vec<f64>], theirs: &[Vec<f64>], c: usize, upto: f64) -> f64 {
    let scale = theirs
        .iter()
        .map(|r| r[c].abs())
        .fold(0.0, f64::max)
        .max(1e-300);
    ours.iter()
        .zip(theirs)
        .filter(|(_, b)| b[0] <= upto)
        .map(|(a, b)| {
            assert_eq!(a[0], b[0], "steps differ");
            (a[c] - b[c]).abs() / scale
        })
        .fold(0.0, f64::max)
}

/// Column `name` of every snapshot of a dump, in ID order.
fn dump_column(dump: &Path, name: &str) -> Vec<Vec<f64>> {
    read_dump(dump)
        .values()
        .map(|s| {
            let c = s.cols.iter().position(|n| n == name).expect("column");
            s.rows.iter().map(|r| r[c]).collect()
        })
        .collect()
}

/// compute coord/atom (all types, three type-range columns, `mix yes` in group small, a
/// single type range, `mix no` with a shorter cutoff) and pe/atom, dumped every 50 steps
/// for 400 steps: whole numbers, equal to LIGGGHTS's to the bit at every step.
#[test]
fn coord_atom_and_pe_atom_match_liggghts() {
    let dir = copy_case("liggghts/computes_s27");
    let d = dir.path();
    run(d, "in.coord", "1");
    let (reference, ours) = (d.join("dump.coord"), d.join("dump.ref"));
    assert_eq!(read_dump(&reference).len(), 9);
    compare_dumps(&reference, &ours, 0.0, None, &[], 0.0);
    // the case tests what it says: the type columns add up, mix yes counts only the
    // partners of the other type (so never more than all of them), particles outside the
    // group get 0, and the counts change as the bed moves
    let col = |n: &str| dump_column(&reference, n);
    let (ca, cr1, cr2, cr3, cm, ty) = (
        col("c_ca"),
        col("c_cr[1]"),
        col("c_cr[2]"),
        col("c_cr[3]"),
        col("c_cm"),
        col("type"),
    );
    for s in 0..ca.len() {
        for i in 0..ca[s].len() {
            assert_eq!(cr3[s][i], ca[s][i]);
            assert_eq!(cr1[s][i] + cr2[s][i], ca[s][i]);
            assert!(cm[s][i] <= ca[s][i]);
            if ty[s][i] == 1.0 {
                assert_eq!(cm[s][i], 0.0);
            } else {
                assert_eq!(cm[s][i], cr1[s][i]);
            }
        }
    }
    assert!(ca[0] != ca[8]);
    assert!(col("c_pa").iter().flatten().all(|&v| v == 0.0));
    assert!(col("c_cn").iter().flatten().any(|&v| v > 0.0));
}

/// compute pressure (no keywords, ke, pair, fix, virial with bond and kspace, a
/// temperature of group small), compute pe and compute slice on thermo every 20 steps
/// of 400 with `norm yes`: the terms that do not depend on the pair virial to the bit at
/// step 0, every column to 1e-12 of its largest magnitude (measured: 1.4e-13; the
/// virial is the same sum of pair terms, added in another order than LIGGGHTS's list
/// order, and the motion adds its own round-off later).
#[test]
fn pressure_pe_and_slice_match_liggghts() {
    let dir = copy_case("liggghts/computes_s27");
    let d = dir.path();
    let screen = run(d, "in.pressure", "1");
    let log = std::fs::read_to_string(d.join("log.pressure")).unwrap();
    let (ours, theirs) = (&thermo_blocks(&screen)[0], &thermo_blocks(&log)[0]);
    assert_eq!(ours.len(), 21);
    assert_eq!(ours.len(), theirs.len());
    let ncols = theirs[0].len();
    assert_eq!(ncols, 34);
    // step atoms pk pk[1] pk[4] pf pf[3] pe pe2 st[1] st[2] v_sav v_stv
    for c in [0, 1, 9, 10, 11, 15, 16, 22, 23, 30, 31, 32, 33] {
        assert_eq!(column_error(ours, theirs, c, 0.0), 0.0, "column {}", c + 1);
    }
    for c in 0..ncols {
        let err = column_error(ours, theirs, c, 400.0);
        assert!(err <= 1e-12, "column {}: {err:.1e}", c + 1);
    }
    for r in ours {
        // the fix term and the energies are 0; virial (with bond kspace) is pair
        assert!(r[15] == 0.0 && r[16] == 0.0 && r[22] == 0.0 && r[23] == 0.0);
        assert_eq!(r[17], r[12]);
        // slice 2 6 1 c_p: p[2] .. p[5] (Nstop is not read)
        assert_eq!(&r[24..28], &r[4..8]);
        // the whole pressure is the kinetic part plus the pair part
        assert!((r[2] - (r[9] + r[12])).abs() <= 1e-9 * r[2].abs());
    }
    // the slice of the extensive temperature tensor is divided by the 96 particles in
    // thermo (norm yes), not in a variable
    for r in ours.iter().chain(theirs) {
        assert!((r[30] * 96.0 - r[33]).abs() <= 1e-15 * r[33]);
    }
}

/// 1 and 2 threads give the same dump and thermo rows, to the bit.
#[test]
fn one_and_two_threads_give_the_same_bits() {
    let dir = copy_case("liggghts/computes_s27");
    let d = dir.path();
    let mut outputs = Vec::new();
    for threads in ["1", "2"] {
        run(d, "in.coord", threads);
        let dump = std::fs::read_to_string(d.join("dump.ref")).unwrap();
        let screen = run(d, "in.pressure", threads);
        outputs.push((dump, thermo_blocks(&screen)));
    }
    assert!(outputs[0].0 == outputs[1].0, "the coord/atom dumps differ");
    assert_eq!(outputs[0].1, outputs[1].1, "thermo rows");
}

/// The usual start without a pair style: two spheres.
const NO_PAIR: &str = concat!(
    settings!(),
    "read_data data.two\nneighbor 0.002 bin\nneigh_modify delay 0\n"
);

/// Errors that need no pair style (after [`NO_PAIR`]).
#[test]
fn errors_without_a_pair_style() {
    let cases = [
        (
            "compute c all coord/atom 0.01\ndump x all custom 1 d.x id c_c\n⟦run⟧ 0",
            "compute c (coord/atom) needs a pair style",
        ),
        (
            "compute q all ⟦property/local⟧ natom1 natom2",
            "needs a pair style with a single() function",
        ),
    ];
    check_all_at_once(&cases, |(script, msg)| {
        marked_error(&format!("{NO_PAIR}{script}\n"), msg).map(|p| format!("{script}: {p}"))
    });
}

/// Bad input: every error names its word.
#[test]
fn bad_input_names_its_word() {
    let definitions =
        "group small type 2\ncompute p all pressure thermo_temp\ncompute k all ke/atom\n";
    check_error_cases(
        definitions,
        &[
            // coord/atom
            error_case(
                "compute c all coord/atom ⟦⟧",
                "missing argument: expected coord/atom cutoff",
            ),
            error_case(
                "compute c all coord/atom ⟦abc⟧",
                "expected a number for coord/atom cutoff",
            ),
            error_case(
                "compute c all coord/atom ⟦-0.01⟧",
                "coord/atom cutoff must be a positive number, found -0.01",
            ),
            error_case(
                "compute c all coord/atom 0.01 mix ⟦maybe⟧",
                "expected yes or no for mix, found 'maybe'",
            ),
            error_case(
                "compute c all coord/atom 0.01 mix ⟦⟧",
                "missing argument: expected mix (yes or no)",
            ),
            error_case(
                "compute c all coord/atom 0.01 mix yes ⟦1⟧",
                "unexpected extra argument '1'",
            ),
            error_case(
                "compute c all coord/atom 0.01 ⟦3⟧",
                "atom type range '3' is out of bounds: the box has 2 atom type(s)",
            ),
            error_case(
                "compute c all coord/atom 0.01 1 ⟦*3⟧",
                "atom type range '*3' is out of bounds",
            ),
            error_case(
                "compute c all coord/atom 0.01 ⟦2*1⟧",
                "empty atom type range '2*1'",
            ),
            error_case(
                "compute c all coord/atom 0.01 ⟦x*⟧",
                "expected an atom type range (n, *, *n, n* or m*n)",
            ),
            error_case(
                "compute c all coord/atom 0.1\ndump x all custom 1 d.x id c_c\n⟦run⟧ 0",
                "compute c (coord/atom): the cutoff 0.1 is longer than the neighbor cutoff 0.012",
            ),
            error_case(
                "compute c all coord/atom 0.01\ndump x all custom 1 d.x id ⟦c_c[1]⟧",
                "compute c (coord/atom) gives one value per particle: write c_c without an index",
            ),
            error_case(
                "compute c all coord/atom 0.01 1 2\ndump x all custom 1 d.x id ⟦c_c⟧",
                "compute c (coord/atom) gives 2 values per particle: name one, c_c[1] .. c_c[2]",
            ),
            error_case(
                "compute c all coord/atom 0.01 1 2\ndump x all custom 1 d.x id ⟦c_c[3]⟧",
                "has 2 values per particle: expected an index from 1 to 2, found 3",
            ),
            // pressure
            error_case(
                "compute q ⟦small⟧ pressure thermo_temp",
                "compute pressure must use group all",
            ),
            error_case(
                "compute q all pressure ⟦⟧",
                "missing argument: expected temperature compute ID",
            ),
            error_case(
                "compute q all pressure ⟦nosuch⟧",
                "unknown compute ID 'nosuch' for the temperature of compute pressure",
            ),
            error_case(
                "compute q all pressure ⟦k⟧",
                "compute k (ke/atom) does not compute a temperature",
            ),
            error_case(
                "compute q all pressure thermo_temp ke ⟦kinetic⟧",
                "unknown compute pressure keyword 'kinetic': expected ke, pair",
            ),
            error_case(
                "thermo_style custom step ⟦c_p[7]⟧\nrun 0",
                "compute p has no global vector element 7",
            ),
            error_case(
                "compute t all temp\ncompute q all pressure t\nthermo_style custom step c_q\nuncompute t\n⟦run⟧ 0",
                "compute q (pressure): unknown compute ID 't'",
            ),
            error_case(
                "fix q_pressure_virial all nve/sphere\ncompute ⟦q⟧ all pressure thermo_temp",
                "fix q_pressure_virial (nve/sphere) exists: give the compute another ID",
            ),
            error_case(
                "dump x all custom 1 d.x id ⟦c_p⟧",
                "compute p (pressure) has no per-particle value c_p",
            ),
            // pe, pe/atom
            error_case("compute e ⟦small⟧ pe", "compute pe must use group all"),
            error_case(
                "compute e all pe pair ⟦coul⟧",
                "unknown compute pe keyword 'coul': expected pair, bond",
            ),
            error_case(
                "compute e small pe/atom ⟦ke⟧",
                "unknown compute pe/atom keyword 'ke'",
            ),
            error_case(
                "compute e all pe/atom\nthermo_style custom step ⟦c_e⟧\nrun 0",
                "compute e has no global scalar",
            ),
            // property/local
            error_case(
                "compute q all ⟦property/local⟧ patom1 patom2 ptype1 ptype2",
                "use compute pair/gran/local for the contact pairs",
            ),
            error_case(
                "compute q all property/local ⟦⟧",
                "missing argument: expected a property/local value",
            ),
            error_case(
                "compute q all property/local patom1 ⟦natom2⟧",
                "compute property/local cannot mix neighbor-pair values with pair values",
            ),
            error_case(
                "compute q all property/local ⟦xatom1⟧",
                "unknown compute property/local value 'xatom1'",
            ),
            error_case(
                "compute q all ⟦property/local⟧ batom1 batom2 btype",
                "compute property/local bond values need an atom style with bonds",
            ),
            // slice
            error_case(
                "compute s all slice ⟦0⟧ 2 1 c_p",
                "Nstart must be positive, found 0",
            ),
            error_case(
                "compute s all slice 2 ⟦1⟧ 1 c_p",
                "Nstop 1 is below Nstart 2",
            ),
            error_case(
                "compute s all slice 1 2 ⟦0⟧ c_p",
                "Nskip must be positive, found 0",
            ),
            error_case(
                "compute s all slice 1 2 1 ⟦⟧",
                "missing argument: expected the input (c_ID, f_ID or f_ID[N])",
            ),
            error_case(
                "compute s all slice 1 7 1 ⟦c_p⟧",
                "compute slice reads up to element 7 of compute p (pressure), which is shorter",
            ),
            error_case(
                "compute s all slice 1 2 1 ⟦v_x⟧",
                "expected c_ID, f_ID or f_ID[N] as the input of compute slice, found 'v_x'",
            ),
            error_case(
                "compute s all slice 1 2 1 ⟦c_nosuch⟧",
                "unknown compute ID 'nosuch' in c_nosuch",
            ),
            error_case(
                "compute s all slice 1 2 1 ⟦c_p[1]⟧",
                "compute p (pressure) gives a global vector, not an array",
            ),
            error_case(
                "compute s all slice 1 2 1 ⟦c_k⟧",
                "compute k (ke/atom) has no global vector",
            ),
            error_case(
                "compute s all slice 1 2 1 ⟦f_nosuch⟧",
                "unknown fix ID 'nosuch' in f_nosuch",
            ),
            error_case(
                "compute s all slice 1 2 1 ⟦f_integr⟧",
                "fix integr (nve/sphere) has no global vector",
            ),
            error_case(
                "compute s all slice 1 2 1 c_p ⟦c_p⟧",
                "compute slice of more than one input ('c_p'; LIGGGHTS's global array of one column per input) is not supported yet by granroast",
            ),
            error_case(
                "compute s all slice 1 3 1 c_p\nthermo_style custom step ⟦c_s[3]⟧\nrun 0",
                "compute s has no global vector element 3",
            ),
            error_case(
                "fix a all ave/time 1 1 2 c_thermo_temp[1] c_thermo_temp[2]\ncompute s all slice 1 2 1 f_a\nthermo_style custom step c_s[1]\nthermo 1\n⟦run⟧ 2",
                "compute s (slice): fix a is read on step 1, but its values are computed every 2 steps",
            ),
        ],
    );
}

/// The neighbor cutoff coord/atom checks its cutoff against counts the radius of every
/// defined particle template, inserted or not (as LIGGGHTS): the two spheres (radii
/// 0.005, 0.004, skin 0.002: 0.012 without a template) take a cutoff of 0.015 when a
/// template of radius 0.01 is defined.
#[test]
fn coord_atom_cutoff_counts_the_defined_templates() {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("data.two"), DATA_TWO).expect("write data");
    let script = format!(
        "{TWO_SPHERES}{MATERIALS_TWO}\n\
         fix pts all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.01\n\
         compute c all coord/atom 0.015\ndump x all custom 1 d.x id c_c\nrun 0\n"
    );
    std::fs::write(dir.path().join("in.x"), script).expect("write script");
    granroast_ok(
        dir.path(),
        &["-in", "in.x", "-log", "none", "-screen", "none"],
    );
    let d = read_text(dir.path(), "d.x");
    let rows: Vec<&str> = d.lines().skip(9).map(str::trim_end).collect();
    assert_eq!(rows, ["1 1", "2 1"], "{d}");
    // without the template the cutoff is too long
    check_error_cases(
        "",
        &[error_case(
            "compute c all coord/atom 0.015\ndump x all custom 1 d.x id c_c\n⟦run⟧ 0",
            "the cutoff 0.015 is longer than the neighbor cutoff 0.012",
        )],
    );
}

/// The hidden helper fixes of compute pressure and stress/atom cannot be unfixed while
/// their compute exists; once it is gone they can.
#[test]
fn the_helper_fixes_of_pressure_and_stress_atom_are_not_unfixed_alone() {
    check_error_cases(
        "compute p all pressure thermo_temp virial\ncompute s all stress/atom\n",
        &[
            error_case(
                "unfix ⟦p_pressure_virial⟧",
                "fix p_pressure_virial is the helper of compute p (pressure) that keeps its contact virial: it cannot be unfixed while the compute exists (uncompute p instead)",
            ),
            error_case(
                "unfix ⟦s_stress_atom_virial⟧",
                "fix s_stress_atom_virial is the helper of compute s (stress/atom)",
            ),
            // after uncompute, unfixing the helper is allowed (the next line fails)
            error_case(
                "uncompute p\nunfix p_pressure_virial\nunfix ⟦p_pressure_virial⟧",
                "unknown fix ID 'p_pressure_virial'",
            ),
        ],
    );
}
