//! `group ID type|id` with comparisons (`<`, `<=`, `>`, `>=`, `==`, `!=`, `<>`) and `A:B:C`
//! sequences, and `group ID variable`, against LIGGGHTS 3.8.0 (tests/data/liggghts/
//! group_styles: each group's count and centre of mass, every digit); `!=`, which LIGGGHTS
//! 3.8.0 reads as `==`, against its definition; and the errors, each at its word.

mod common;
use common::*;

#[test]
fn comparisons_sequences_and_variables_select_what_liggghts_selects() {
    let dir = copy_case("liggghts/group_styles");
    let out = granroast_ok(dir.path(), &["-in", "in.liggghts", "-log", "none"]);
    let want = thermo_rows(&read_text(dir.path(), "log.group_styles"), 14);
    assert_eq!(want.len(), 1);
    assert_eq!(thermo_rows(&out, 14), want);
    // the groups are not trivial: partial, and different
    let counts = &want[0][2..13];
    assert!(counts.iter().all(|&c| c < 384.0));
    assert!(counts.iter().filter(|&&c| c == 0.0).count() == 0);
}

/// `!=` selects the particles whose value differs (LIGGGHTS 3.8.0 selects those equal).
#[test]
fn not_equal_selects_the_others() {
    let dir = copy_case("liggghts/group_styles");
    let script = read_text(dir.path(), "in.liggghts");
    let head: String = script
        .lines()
        .take_while(|l| !l.starts_with("group"))
        .map(|l| format!("{l}\n"))
        .collect();
    let text = format!(
        "{head}group one type == 1\ngroup other type != 1\ngroup five id != 5\n\
         variable a equal count(one)\nvariable b equal count(other)\nvariable c equal count(five)\n\
         print \"counts ${{a}} ${{b}} ${{c}}\"\n"
    );
    std::fs::write(dir.path().join("in.neq"), text).unwrap();
    let out = granroast_ok(dir.path(), &["-in", "in.neq", "-log", "none"]);
    assert!(out.contains("counts 250 134 383"), "{out}");
}

const CASES: &[ErrorCase] = &[
    error_case(
        "group g id <= ⟦⟧",
        "missing argument: expected id to compare with (an integer)",
    ),
    error_case(
        "group g id < ⟦⟧",
        "missing argument: expected id to compare with",
    ),
    error_case(
        "group g id < ⟦x⟧",
        "expected an integer for id to compare with",
    ),
    error_case(
        "group g type <> 1 ⟦⟧",
        "missing argument: expected upper type of '<>'",
    ),
    error_case("group g id < 3 ⟦4⟧", "unexpected extra argument '4'"),
    error_case(
        "group g id ⟦1:10:0⟧",
        "the increment of '1:10:0' must be a positive integer",
    ),
    error_case(
        "group g id ⟦1:x:2⟧",
        "expected id as N, A:B, A:B:C or A*B, found '1:x:2'",
    ),
    error_case("group g variable ⟦nope⟧", "nope"),
    error_case(
        "group g variable ⟦⟧",
        "missing argument: expected atom-style variable name",
    ),
];

#[test]
fn every_bad_group_selection_names_its_word() {
    check_error_cases("", CASES);
}
