//! Results do not depend on the number of threads, to the bit: the
//! benchmark bed (10648 spheres, tens of thousands of contacts) and a corner
//! of it (1500 spheres, a few thousand contacts: a small system, whose pass
//! also runs on both threads) run with 1 and 2 threads give identical dumps
//! (motion, forces, temperatures and heat flows: the contact pass, the walls
//! and the per-particle loops that run on the threads) and identical thermo
//! rows (the walls' force totals). Nor on the vector instructions the inner loops
//! are compiled for (`-simd`).

mod common;
use common::*;
use std::path::Path;

/// Run the benchmark script on `datafile` (in `dir`) for 40 steps with 1 and 2 threads,
/// check that the thermo rows and the dumps are the same, and return the number of pairs
/// in the neighbor list.
fn same_for_one_and_two_threads(dir: &Path, datafile: &str) -> usize {
    let script = std::fs::read_to_string(dir.join("in.bench_bed")).unwrap();
    same_for_one_and_two_threads_with(dir, datafile, &script, "f_wx0[1]")
}

/// [`same_for_one_and_two_threads`] with the script `script` and more thermo columns `more`.
fn same_for_one_and_two_threads_with(
    dir: &Path,
    datafile: &str,
    script: &str,
    more: &str,
) -> usize {
    let runs: [(&str, &[&str]); 2] = [("t1", &["-threads", "1"]), ("t2", &["-threads", "2"])];
    same_for_every_run(dir, datafile, script, more, &runs)
}

/// Run `script` on `datafile` for 40 steps once for each of `runs` (a tag and its
/// command-line options), check that the thermo rows and the dumps are all the same, and
/// return the number of pairs in the neighbor list.
fn same_for_every_run(
    dir: &Path,
    datafile: &str,
    script: &str,
    more: &str,
    runs: &[(&str, &[&str])],
) -> usize {
    // the script plus a dump of everything at the end
    let script = script.replace(
        "run ${nsteps}",
        &format!("thermo_style custom step ke f_ht f_floor[1] f_floor[2] f_floor[3] {more}\nthermo_modify format float %.17g\nthermo 10\n\
         dump d all custom 20 dump.${{tag}} id x y z vx vy vz omegax omegay omegaz fx fy fz f_Temp f_heatFlux f_directionalHeatFlux[1]\ndump_modify d format \"%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\" sort id\nrun ${{nsteps}}"),
    );
    std::fs::write(dir.join("in.det"), script).unwrap();
    let mut thermo = Vec::new();
    let mut pairs = 0;
    for (tag, options) in runs {
        let mut args = vec!["-var", "tag", tag];
        args.extend_from_slice(options);
        let out = run_bed(dir, "in.det", datafile, "40", &args);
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
        pairs = out
            .lines()
            .find_map(|l| l.strip_prefix("Pairs in the neighbor list = "))
            .and_then(|n| n.trim().parse().ok())
            .expect("the pair count after the run");
    }
    assert_eq!(thermo[0].len(), 5, "thermo rows: {:?}", thermo[0]);
    let (first, _) = runs[0];
    let a = std::fs::read(dir.join(format!("dump.{first}"))).unwrap();
    assert!(a.len() > 10_000, "{} bytes of dump", a.len());
    for (k, (tag, options)) in runs.iter().enumerate().skip(1) {
        assert_eq!(
            thermo[0], thermo[k],
            "thermo (wall forces) of {first} and {tag} ({options:?}) differ"
        );
        let b = std::fs::read(dir.join(format!("dump.{tag}"))).unwrap();
        assert!(
            a == b,
            "dumps of {first} and {tag} ({options:?}) differ ({datafile})"
        );
    }
    pairs
}

#[test]
fn one_and_two_threads_give_identical_dumps() {
    let dir = copy_case("bench");
    let pairs = same_for_one_and_two_threads(dir.path(), "data.bed10k");
    assert!(pairs > 40_000, "{pairs} pairs");
}

/// Write the first 1500 spheres of the bed (a slab along the x = 0 wall, across the whole
/// box in y) into `dir` as `data.small`.
fn write_small_bed(dir: &Path) {
    let full = std::fs::read_to_string(dir.join("data.bed10k")).unwrap();
    let (head, atoms) = full.split_once("Atoms\n").expect("an Atoms section");
    let rows: Vec<&str> = atoms.lines().filter(|l| !l.trim().is_empty()).collect();
    assert!(rows.len() > 1500);
    let head = head.replace("10648 atoms", "1500 atoms");
    let small = format!("{head}Atoms\n\n{}\n", rows[..1500].join("\n"));
    std::fs::write(dir.join("data.small"), small).unwrap();
}

#[test]
fn a_small_bed_gives_identical_dumps_on_one_and_two_threads() {
    let dir = copy_case("bench");
    write_small_bed(dir.path());
    let pairs = same_for_one_and_two_threads(dir.path(), "data.small");
    // a small system by the pass's measure, which still runs on both threads
    assert!((2_000..16_384).contains(&pairs), "{pairs} pairs");
}

#[test]
fn a_periodic_bed_gives_identical_dumps_on_one_and_two_threads() {
    // the small bed periodic in x and y (the side walls removed): ghost particles, pairs
    // across the boundary, the walls on the pass's ranges of the owned particles
    let dir = copy_case("bench");
    write_small_bed(dir.path());
    let script = std::fs::read_to_string(dir.path().join("in.bench_bed")).unwrap();
    assert!(script.contains("boundary f f f"));
    let script: String = script
        .replace("boundary f f f", "boundary p p f")
        .lines()
        .filter(|l| !l.starts_with("fix wx") && !l.starts_with("fix wy"))
        .map(|l| format!("{l}\n"))
        .collect();
    let pairs = same_for_one_and_two_threads_with(dir.path(), "data.small", &script, "");
    assert!((2_000..16_384).contains(&pairs), "{pairs} pairs");
}

#[test]
fn every_instruction_set_gives_the_same_dumps() {
    // the small bed with each vector instruction set this CPU has (sse2 always; avx2 and
    // avx512 where it has them), on one thread and on two
    let dir = copy_case("bench");
    write_small_bed(dir.path());
    let script = std::fs::read_to_string(dir.path().join("in.bench_bed")).unwrap();
    let mut sets = vec!["sse2"];
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            sets.push("avx2");
        }
        if std::arch::is_x86_feature_detected!("avx512f") {
            sets.push("avx512");
        }
    }
    let tags: Vec<(String, [&str; 4])> = sets
        .iter()
        .flat_map(|&set| ["1", "2"].map(|t| (format!("{set}_{t}"), ["-simd", set, "-threads", t])))
        .collect();
    let runs: Vec<(&str, &[&str])> = tags
        .iter()
        .map(|(tag, options)| (tag.as_str(), &options[..]))
        .collect();
    let pairs = same_for_every_run(dir.path(), "data.small", &script, "f_wx0[1]", &runs);
    assert!((2_000..16_384).contains(&pairs), "{pairs} pairs");
}

/// A script written for MPI (`processors 2 1 *`) runs on threads with a warning at the
/// command, and gives what the same script with `processors * * *` gives, to the bit.
#[test]
fn a_process_grid_runs_on_threads_with_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("data.two"), DATA_TWO).unwrap();
    let script = |grid: &str, dump: &str| {
        format!(
            "processors {grid}\n{}read_data data.two\nneigh_modify delay 0\n{}\ndump d all custom 10 {dump} id x y z vx vy vz fx fy fz\ndump_modify d sort id\nrun 40\n",
            common::settings!(),
            MATERIALS_TWO
        )
    };
    std::fs::write(dir.path().join("in.mpi"), script("2 1 *", "dump.mpi")).unwrap();
    std::fs::write(dir.path().join("in.one"), script("* * *", "dump.one")).unwrap();
    let out = granroast_ok(dir.path(), &["-in", "in.mpi", "-log", "none"]);
    assert!(
        out.contains(
            "WARNING: in.mpi:1:12: processors 2 1 *: granroast runs as one process, on threads"
        ),
        "{out}"
    );
    let out = granroast_ok(dir.path(), &["-in", "in.one", "-log", "none"]);
    assert!(!out.contains("WARNING: in.one:1:"), "{out}");
    let read = |f: &str| std::fs::read_to_string(dir.path().join(f)).unwrap();
    assert_eq!(read("dump.mpi"), read("dump.one"));
}
