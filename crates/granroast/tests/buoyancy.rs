//! `fix buoyancy` against LIGGGHTS 3.8.0 (tests/data/liggghts/buoyancy): 8 free spheres
//! of two densities, one sinking and one floating in the fluid, between a floor and a
//! lid under gravity and drag; one buoyancy fix on all below z = 0.05, one on the light
//! type in a region below z = 0.08 (spheres cross both surfaces: partly immersed), then
//! gravity turned upwards (the fluid lies on the other side of its surface). The dump
//! and the thermo rows (the fixes' totals `f_ID[I]`) are LIGGGHTS's to the bit, on one
//! and two threads; then the errors.

mod common;
use common::*;

#[test]
fn buoyancy_is_liggghts_to_the_bit() {
    let dir = copy_case("liggghts/buoyancy");
    let want_dump = read_text(dir.path(), "dump.buoyancy");
    let want_log = read_text(dir.path(), "log.buoyancy");
    let want = thermo_rows(&want_log, 6);
    // 21 rows of the first run, 11 of the second; the totals change sign with gravity
    assert_eq!(want.len(), 32, "{want:?}");
    assert!(want[0][4] > 0.0 && want[31][4] < 0.0, "{want:?}");
    // some spheres partly immersed: totals that are not sums of whole spheres
    assert!(want.iter().any(|r| r[5] != 0.0 && r[5] != want[0][5]));
    for threads in ["1", "2"] {
        let out = granroast_ok(
            dir.path(),
            &["-in", "in.liggghts", "-log", "none", "-threads", threads],
        );
        let got_dump = read_text(dir.path(), "dump.ref");
        assert!(
            want_dump == got_dump,
            "the dump differs from LIGGGHTS' on {threads} thread(s)"
        );
        let got = thermo_rows(&out, 6);
        assert_eq!(want, got, "thermo rows on {threads} thread(s)");
    }
}

#[test]
fn buoyancy_errors_point_at_the_word() {
    check_error_cases(
        "fix g all gravity 9.81 vector 0 0 -1\nregion r block INF INF INF INF INF INF units box\n",
        &[
            error_case(
                "fix b all buoyancy density 1000 ⟦⟧",
                "fix buoyancy needs the keyword dim",
            ),
            error_case(
                "fix b all buoyancy dim z ⟦⟧",
                "fix buoyancy needs the keyword density",
            ),
            error_case(
                "fix b all buoyancy dim ⟦w⟧ density 1000",
                "dim (axis of gravity)",
            ),
            error_case(
                "fix b all buoyancy dim z density ⟦0⟧",
                "a number > 0",
            ),
            error_case(
                "fix b all buoyancy dim z density 1000 level ⟦high⟧",
                "fluid level",
            ),
            error_case(
                "fix b all buoyancy dim z density 1000 ⟦depth⟧ 3",
                "fix buoyancy keyword",
            ),
            error_case(
                "fix b all buoyancy dim z density 1000 region ⟦nowhere⟧",
                "unknown region ID 'nowhere'",
            ),
            error_case(
                "fix b all ⟦buoyancy⟧ dim x density 1000\nrun 1",
                "fix gravity points along (0, 0, -9.81), not along its dim x",
            ),
            error_case(
                "fix b all ⟦buoyancy⟧ dim z density 1000\nunfix g\nrun 1",
                "needs exactly one fix gravity, found 0",
            ),
            error_case(
                "fix b all ⟦buoyancy⟧ dim z density 1000\nfix g2 all gravity 1 vector 0 0 1\nrun 1",
                "needs exactly one fix gravity, found 2",
            ),
            error_case(
                "fix g all gravity 9.81 vector 0 1 -1\nfix b all ⟦buoyancy⟧ dim z density 1000\nrun 1",
                "not along its dim z",
            ),
            // LIGGGHTS takes this one (the two others sum to 0)
            error_case(
                "fix g all gravity 9.81 vector 1 -1 -1\nfix b all ⟦buoyancy⟧ dim z density 1000\nrun 1",
                "not along its dim z",
            ),
        ],
    );
}
