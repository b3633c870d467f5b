//! `fix viscous`, `fix setforce` and `fix addforce` against LIGGGHTS 3.8.0
//! (tests/data/liggghts/force_fixes): 8 free spheres under gravity, viscous with a `scale`,
//! setforce with `NULL` and a `region` (particles leave it), addforce on all; then a
//! setforce defined after the addforce (definition order decides). The dump is LIGGGHTS's
//! to the bit; the thermo sums (`f_ID`, `f_ID[I]`) to round-off.
//!
//! Variables as components (tests/data/liggghts/force_variables): equal-style ones of
//! `step` and `time`, atom-style ones of `z`, `vx` and `fz` (the force the earlier fixes
//! left), with `NULL` among them; and the errors of a variable that is undefined, of
//! another style, or fails in the middle of a run.

mod common;
use common::*;

/// Thermo rows (all words numbers) of a log or screen.
fn rows(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .filter(|l| l.starts_with(' '))
        .filter_map(|l| l.split_whitespace().map(|w| w.parse().ok()).collect())
        .filter(|r: &Vec<f64>| r.len() >= 6)
        .collect()
}

/// Run the LIGGGHTS case `case` (its dump `dump.<case>`, its log `log.<case>`): the dump
/// must be LIGGGHTS's to the bit, with `dumps` snapshots, and the thermo rows (`rows` of
/// them) to 1e-12 relative. The rows of LIGGGHTS's log.
fn compare_case(case: &str, dumps: usize, rows_want: usize) -> Vec<Vec<f64>> {
    let dir = copy_case(&format!("liggghts/{case}"));
    let want_dump = std::fs::read_to_string(dir.path().join(format!("dump.{case}"))).unwrap();
    let out = granroast_ok(dir.path(), &["-in", "in.liggghts", "-log", "none"]);
    let got_dump = std::fs::read_to_string(dir.path().join("dump.ref")).unwrap();
    assert_eq!(want_dump.matches("ITEM: TIMESTEP").count(), dumps);
    assert!(want_dump == got_dump, "the dump differs from LIGGGHTS'");
    let log = std::fs::read_to_string(dir.path().join(format!("log.{case}"))).unwrap();
    let (want, got) = (rows(&log), rows(&out));
    assert_eq!(want.len(), rows_want, "{want:?}");
    assert_eq!(want.len(), got.len());
    for (a, b) in want.iter().zip(&got) {
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(b) {
            assert!(
                (x - y).abs() <= 1e-12 * x.abs().max(y.abs()),
                "step {}: LIGGGHTS {x:e}, granroast {y:e}",
                a[0]
            );
        }
    }
    want
}

#[test]
fn forces_are_liggghts_to_the_bit() {
    let want = compare_case("force_fixes", 14, 15);
    // the region mattered: sphere 2 left it, so sf[2] changed after step 0
    assert!(want[0][3] != want[1][3]);
}

#[test]
fn variable_forces_are_liggghts_to_the_bit() {
    // run 1: setforce NULL v_ft NULL (equal, of step) on type 2 in a region, addforce
    // v_fa 1e-4 v_ft (atom, of z and type); run 2: setforce v_fx NULL v_half (atom, of vx
    // and of fz after gravity), then addforce 0 v_ft2 0 (equal, of time)
    let want = compare_case("force_variables", 13, 14);
    // a variable among the components: f_af is 0, as in LIGGGHTS
    assert!(want[..11].iter().all(|r| r[5] == 0.0));
    // the time-dependent component changed the force the addforce found (f_af[2])
    assert!(want[1][7] != want[2][7]);
    // run 2: the addforce found the forces the setforce had set from vx (f_af2[1])
    assert!(want[11][6] != 0.0 && want[11][6] != want[12][6]);
}

/// Free spheres (data.two) with materials, a setforce or addforce line `fix`, run `run`.
fn script(fix: &str, run: &str) -> String {
    format!(
        "{}read_data data.two\nneighbor 0.002 bin\nneigh_modify delay 0\n{}\n{fix}\n{run}\n",
        settings!(),
        MATERIALS_TWO
    )
}

#[test]
fn a_variable_may_be_defined_after_the_fix() {
    // as in LIGGGHTS, the variable has to exist when the run starts, not before
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("data.two"), DATA_TWO).unwrap();
    let text = script(
        "fix sf all setforce NULL v_late NULL\nvariable late equal 1e-3*step\nthermo_style custom step f_sf[2]",
        "run 2",
    );
    std::fs::write(dir.path().join("in.x"), text).unwrap();
    granroast_ok(dir.path(), &["-in", "in.x", "-log", "none"]);
}

#[test]
fn variable_errors_name_the_fix_the_step_and_the_variable() {
    let cases = [
        (
            script("fix sf all setforce v_nope 0 0", "⟦run⟧ 1"),
            "fix sf setforce at step 0: variable nope is not defined",
        ),
        (
            script(
                "variable s string abc\nfix af all addforce 0 v_s 0",
                "⟦run⟧ 1",
            ),
            "fix af addforce at step 0: variable s is a string-style variable: an equal- or atom-style one is needed",
        ),
        (
            script(
                "variable f equal 1/(step-3)\nfix sf all setforce NULL NULL v_f",
                "⟦run⟧ 5",
            ),
            "fix sf setforce at step 3: ",
        ),
        (
            script(
                "variable a atom 1/(x-x)\nfix af all addforce v_a 0 0",
                "⟦run⟧ 1",
            ),
            "fix af addforce at step 0: in variable a = 1/(x-x)",
        ),
        (
            script("fix sf all setforce ⟦v_⟧ 0 0", "run 1"),
            "fix setforce: expected a variable name after 'v_' for fx",
        ),
        (
            script("variable f equal 1\nfix af all addforce ⟦NULL⟧ v_f 0", "run 1"),
            "fix addforce: expected a number for fx, found 'NULL' (or v_name for a variable)",
        ),
    ];
    for (text, msg) in cases {
        if let Some(problem) = marked_error(&text, msg) {
            panic!("{text}\n{problem}");
        }
    }
}
