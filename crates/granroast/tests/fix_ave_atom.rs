//! `fix ave/atom` against LIGGGHTS 3.8.0 (tests/data/liggghts/ave_spatial, in.ave_atom): the
//! averages of velocities, heights, a property and an atom-style variable over 5 samples,
//! and of a force over a type group, dumped at every output of two runs, to the bit, on
//! one and two threads. And the errors, each at its word.

mod common;
use common::*;

#[test]
fn settling_bed_averages_match_liggghts_to_the_bit() {
    for threads in ["1", "2"] {
        let dir = copy_case("liggghts/ave_spatial");
        granroast_ok(
            dir.path(),
            &["-in", "in.ave_atom", "-log", "none", "-threads", threads],
        );
        let (want, got) = (
            dir.path().join("dump.ave_atom"),
            dir.path().join("dump.ref"),
        );
        compare_dumps(&want, &got, 0.0, None, &[], 0.0);
        // the averages are there: not all zero, and particles outside the group have 0
        let frames = read_dump(&got);
        let last = frames.values().last().unwrap();
        let col = |name: &str| last.cols.iter().position(|c| c == name).unwrap();
        let (ty, a1, b) = (col("type"), col("f_a[1]"), col("f_b"));
        assert!(last.rows.iter().any(|r| r[a1] != 0.0));
        assert!(last.rows.iter().any(|r| r[ty] == 2.0 && r[b] != 0.0));
        assert!(last.rows.iter().all(|r| r[ty] == 2.0 || r[b] == 0.0));
        assert_eq!(frames.len(), 7);
    }
}

const CASES: &[ErrorCase] = &[
    error_case(
        "fix a all ave/atom 3 1 ⟦10⟧ vx",
        "Nfreq 10 must be a multiple of Nevery 3",
    ),
    error_case(
        "fix a all ave/atom 5 ⟦3⟧ 10 vx",
        "Nrepeat 3 samples every 5 steps reach back 10 steps",
    ),
    error_case(
        "fix a all ave/atom 1 1 ⟦0⟧ vx",
        "Nfreq (an output every this many steps) must be positive",
    ),
    error_case(
        "fix a all ave/atom 1 1 10 ⟦⟧",
        "expected a value to average",
    ),
    error_case(
        "fix a all ave/atom 1 1 10 vx ⟦file⟧ a.txt",
        "'file' is not a per-particle value",
    ),
    error_case(
        "fix a all ave/atom 1 1 10 ⟦c_K⟧",
        "compute K (ke) has no per-particle value c_K",
    ),
    error_case(
        "fix a all ave/atom 1 1 10 ⟦c_nope⟧",
        "unknown compute ID 'nope'",
    ),
    error_case(
        "fix a all ave/atom 1 1 10 ⟦f_a⟧",
        "fix a cannot average its own values",
    ),
    error_case(
        "fix a all ave/atom 1 1 10 ⟦v_s⟧",
        "variable s is equal-style",
    ),
    error_case(
        "fix a all ave/atom 1 1 10 ⟦v_s[1]⟧",
        "per-particle output takes the whole atom-style variable",
    ),
    error_case(
        "fix a all ave/atom 1 1 10 vx vy\ndump d all custom 10 d.txt id ⟦f_a⟧",
        "f_a has 2 components per particle: write f_a[1] .. f_a[2]",
    ),
    error_case(
        "fix a all ave/atom 1 1 10 vx\ndump d all custom 5 d.txt id f_a\n⟦run⟧ 20",
        "dump d writes f_a every 5 steps, but fix a (ave/atom) has its values ready every 10 steps only",
    ),
    error_case(
        "fix a all ave/atom 1 1 10 vx\nfix s all ave/spatial 5 1 10 z lower 0.01 ⟦f_a⟧",
        "'f_a': fix a (ave/atom) has its values ready every 10 steps only, but they would be read every 5 steps",
    ),
    error_case(
        "fix a all ave/atom 1 1 10 vx\nrun 3\nreset_timestep 100\n⟦run⟧ 20",
        "fix a (ave/atom) was to sample step 10, but the run starts at step 100",
    ),
];

#[test]
fn every_bad_fix_ave_atom_names_its_word() {
    check_error_cases(
        "compute K all ke
variable s equal step
",
        CASES,
    );
}
