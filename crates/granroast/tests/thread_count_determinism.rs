//! Results do not depend on the number of threads, to the bit: the
//! benchmark bed (10648 spheres, tens of thousands of contacts, so the
//! parallel contact pass is used) run with 1 and 2 threads gives identical dumps
//! (motion, forces, temperatures and heat flows: the contact pass, the walls
//! and the per-particle loops that run on the threads) and identical thermo
//! rows (the walls' force totals).

mod common;
use common::*;

#[test]
fn one_and_two_threads_give_identical_dumps() {
    let dir = copy_case("bench");
    let script = std::fs::read_to_string(dir.path().join("in.bench_bed")).unwrap();
    // the benchmark script plus a dump of everything at the end
    let script = script.replace(
        "run ${nsteps}",
        "thermo_style custom step ke f_ht f_floor[1] f_floor[2] f_floor[3] f_wx0[1]\nthermo_modify format float %.17g\nthermo 10\n\
         dump d all custom 20 dump.${tag} id x y z vx vy vz omegax omegay omegaz fx fy fz f_Temp f_heatFlux f_directionalHeatFlux[1]\ndump_modify d format \"%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\" sort id\nrun ${nsteps}",
    );
    std::fs::write(dir.path().join("in.det"), script).unwrap();
    let mut thermo = Vec::new();
    for (tag, threads) in [("t1", "1"), ("t2", "2")] {
        let out = run_bench_bed(
            dir.path(),
            "in.det",
            "40",
            &["-var", "tag", tag, "-threads", threads],
        );
        // the thermo rows (the wall force totals among them), without the timings
        let rows: Vec<String> = out
            .lines()
            .filter(|l| {
                l.split_whitespace()
                    .next()
                    .is_some_and(|w| w.parse::<i64>().is_ok())
            })
            .map(String::from)
            .collect();
        thermo.push(rows);
    }
    assert_eq!(thermo[0].len(), 5, "thermo rows: {:?}", thermo[0]);
    assert_eq!(
        thermo[0], thermo[1],
        "thermo (wall forces) with 1 and 2 threads differ"
    );
    let a = std::fs::read(dir.path().join("dump.t1")).unwrap();
    let b = std::fs::read(dir.path().join("dump.t2")).unwrap();
    assert!(a.len() > 100_000);
    assert!(a == b, "dumps with 1 and 2 threads differ");
}
