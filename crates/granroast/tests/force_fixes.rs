//! `fix viscous`, `fix setforce` and `fix addforce` against LIGGGHTS 3.8.0
//! (tests/data/liggghts/force_fixes): 8 free spheres under gravity, viscous with a `scale`,
//! setforce with `NULL` and a `region` (particles leave it), addforce on all; then a
//! setforce defined after the addforce (definition order decides). The dump is LIGGGHTS's
//! to the bit; the thermo sums (`f_ID`, `f_ID[I]`) to round-off.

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

#[test]
fn forces_are_liggghts_to_the_bit() {
    let dir = copy_case("liggghts/force_fixes");
    let want_dump = std::fs::read_to_string(dir.path().join("dump.force_fixes")).unwrap();
    let out = granroast_ok(dir.path(), &["-in", "in.liggghts", "-log", "none"]);
    let got_dump = std::fs::read_to_string(dir.path().join("dump.ref")).unwrap();
    assert_eq!(want_dump.matches("ITEM: TIMESTEP").count(), 14);
    assert!(want_dump == got_dump, "the dump differs from LIGGGHTS'");
    let log = std::fs::read_to_string(dir.path().join("log.force_fixes")).unwrap();
    let (want, got) = (rows(&log), rows(&out));
    assert_eq!(want.len(), 15, "{want:?}");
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
    // the region mattered: sphere 2 left it, so sf[2] changed after step 0
    assert!(want[0][3] != want[1][3]);
}
