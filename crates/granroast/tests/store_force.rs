//! fix store/force against LIGGGHTS 3.8.0 (tests/data/liggghts/store_force: the 96-sphere
//! periodic bed of the computes case; `sc` for group small defined before gravity and the
//! floor, so it holds the contact forces only, `sa` for all defined after them).

mod common;

use common::{compare_dumps, copy_case, granroast_ok, marked_error, read_dump};

#[test]
fn stored_forces_match_liggghts() {
    let mut dumps = Vec::new();
    for threads in ["1", "2"] {
        let dir = copy_case("liggghts/store_force");
        let d = dir.path();
        let script = std::fs::read_to_string(d.join("in.store_force")).unwrap();
        std::fs::write(
            d.join("in.x"),
            script.replace("dump.store_force", "dump.ours"),
        )
        .unwrap();
        granroast_ok(d, &["-in", "in.x", "-log", "none", "-threads", threads]);
        // the forces are sums of contact forces, added in another order than LIGGGHTS
        // adds them: round-off at step 0, 6.5e-13 of a column by step 300
        compare_dumps(
            &d.join("dump.store_force"),
            &d.join("dump.ours"),
            1e-11,
            None,
            &[],
            0.0,
        );
        let snaps = read_dump(&d.join("dump.ours"));
        assert_eq!(snaps.len(), 4);
        for s in snaps.values() {
            let col = |n: &str| s.cols.iter().position(|c| c == n).unwrap();
            let mut touched = 0;
            for r in &s.rows {
                // sa is the whole force, to the bit
                for (f, sa) in [("fx", "f_sa[1]"), ("fy", "f_sa[2]"), ("fz", "f_sa[3]")] {
                    assert_eq!(r[col(f)].to_bits(), r[col(sa)].to_bits());
                }
                let sc = [r[col("f_sc[1]")], r[col("f_sc[2]")], r[col("f_sc[3]")]];
                if r[col("type")] == 1.0 {
                    assert_eq!(sc, [0.0; 3], "outside the group");
                } else if sc != [0.0; 3] {
                    touched += 1;
                    // before gravity: the stored z force differs from the whole one
                    assert_ne!(sc[2], r[col("fz")]);
                }
            }
            assert!(touched > 0);
        }
        dumps.push(std::fs::read_to_string(d.join("dump.ours")).unwrap());
    }
    assert!(dumps[0] == dumps[1], "1 and 2 threads differ");
}

#[test]
fn store_force_takes_no_arguments() {
    let script = format!(
        "{}{}\nfix s all store/force ⟦3⟧\n",
        common::TWO_SPHERES,
        common::MATERIALS_TWO
    );
    if let Some(p) = marked_error(&script, "unexpected extra argument '3'") {
        panic!("{p}");
    }
}
