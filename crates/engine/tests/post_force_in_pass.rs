//! Gravity and the primitive walls computed in the contact pass's tasks, each thread for
//! its range once the pass's contributions to it are in (see `fix::range_forces`), give
//! the same bits as their own calls after the pass: the thermo rows (kinetic energy, the
//! heat fix's energy and the walls' forces), the whole state after two runs and the
//! neighbor builds, on one, two and three threads, with the fixes in the benchmark bed's
//! order and with gravity between the walls.

mod common;

/// The benchmark bed with the neighbor settings `neighbor`, thermo every 7.
fn bench_bed(neighbor: &str) -> String {
    common::bench_bed(
        neighbor,
        "thermo_style custom step ke f_ht f_floor[1] f_floor[3] f_wx0[1] f_wy1[2]\n\
         thermo_modify format float %.17g\nthermo 7",
    )
}

/// The runs with the fixes in the pass and after it give the same thermo rows, state and
/// builds on 1, 2 and 3 threads.
fn same_bits(script: &str, what: &str) {
    for threads in [1, 2, 3] {
        let (rows, bits, builds) =
            common::run_twice(script, threads, |sim| sim.fuse_post_force = true);
        let (rows0, bits0, builds0) =
            common::run_twice(script, threads, |sim| sim.fuse_post_force = false);
        // steps 0, 7, ..., 35, 40 and 40, 42, ..., 63
        assert_eq!(rows.len(), 7 + 5, "thermo rows: {rows:?}");
        assert_eq!(rows, rows0, "thermo rows on {threads} thread(s), {what}");
        assert!(
            bits == bits0,
            "the state after the runs on {threads} thread(s), {what}"
        );
        assert_eq!(builds, builds0, "builds on {threads} thread(s), {what}");
    }
}

#[test]
fn gravity_and_the_walls_in_the_pass_give_the_bits_of_their_own_calls() {
    let script = bench_bed("neighbor 0.0008 bin\nneigh_modify delay 0 every 9 check no");
    same_bits(&script, "the bench bed");
}

#[test]
fn gravity_between_the_walls_keeps_its_place_in_the_order() {
    // the floor first, then gravity, then the side walls; and a thin skin, so that the
    // neighbor list (and the walls' near lists) are rebuilt by the displacement check
    let script = bench_bed("neighbor 0.000002 bin\nneigh_modify delay 0");
    let gravity = script
        .lines()
        .find(|l| l.starts_with("fix gravi"))
        .expect("the gravity line")
        .to_string();
    let reordered: String = script
        .lines()
        .filter(|l| !l.starts_with("fix gravi"))
        .flat_map(|l| {
            let after = l.starts_with("fix floor").then(|| gravity.clone());
            std::iter::once(l.to_string()).chain(after)
        })
        .map(|l| format!("{l}\n"))
        .collect();
    let floor = reordered.find("fix floor").expect("the floor");
    let grav = reordered.find("fix gravi").expect("gravity");
    let side = reordered.find("fix wx0").expect("a side wall");
    assert!(floor < grav && grav < side, "{reordered}");
    same_bits(&reordered, "gravity after the floor");
}
