//! `fix ave/spatial` against LIGGGHTS 3.8.0 (tests/data/liggghts/ave_spatial): the files it
//! writes (byte for byte) and its global array in thermo (every digit) on the settle bed,
//! with 1d, 2d and 3d bins, norm all and sample, ave one, running and window, units box,
//! lattice and reduced, a region, and two runs; on one and two threads. Where granroast
//! differs on purpose (the densities with `units reduced`, which LIGGGHTS 3.8.0 gives as 0,
//! and `std` under running and window averages), the values are checked against their
//! definition. And the errors, each at its word.

mod common;
use common::*;

/// The sections of an ave/spatial file: (step, rows of numbers) after the header lines.
fn sections(text: &str) -> Vec<(i64, Vec<Vec<f64>>)> {
    let mut out: Vec<(i64, Vec<Vec<f64>>)> = Vec::new();
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        let v: Vec<f64> = line
            .split_whitespace()
            .map(|w| w.parse().unwrap())
            .collect();
        if line.starts_with("  ") {
            out.last_mut().expect("a step line first").1.push(v);
        } else {
            out.push((v[0] as i64, Vec::new()));
        }
    }
    out
}

#[test]
fn settling_bed_matches_liggghts_on_any_thread_count() {
    for threads in ["1", "2"] {
        let dir = copy_case("liggghts/ave_spatial");
        let out = granroast_ok(
            dir.path(),
            &["-in", "in.liggghts", "-log", "none", "-threads", threads],
        );
        for f in ["spatial1", "spatial2", "spatial3", "spatial4"] {
            let got = read_text(dir.path(), &format!("{f}.txt"));
            let want = read_text(dir.path(), &format!("ref.{f}"));
            assert_eq!(
                got, want,
                "{f}.txt differs from LIGGGHTS' (threads {threads})"
            );
        }
        // the first std line (one output in the window) is LIGGGHTS'
        let std_got = read_text(dir.path(), "std3.txt");
        let std_want = read_text(dir.path(), "ref.std3");
        let first = |t: &str| t.lines().take(4).collect::<Vec<_>>().join("\n");
        assert_eq!(first(&std_got), first(&std_want));
        // the global array, every digit, in both runs (the row at 300 twice)
        let want = thermo_rows(&read_text(dir.path(), "log.ave_spatial"), 15);
        let got = thermo_rows(&out, 15);
        assert_eq!(want.len(), 8, "LIGGGHTS' log: two runs of 4 rows");
        assert_eq!(got, want);
        // the values move: not a constant table
        let s1 = sections(&read_text(dir.path(), "spatial1.txt"));
        assert_eq!(s1.len(), 6);
        assert_ne!(s1[0].1[2], s1[5].1[2]);
        assert!(out.contains("s1[3][1]"), "thermo names the element:\n{out}");
    }
}

/// `std N1 N2` under `ave window 3`: per output, the mean of each value over all the
/// particles, and the mean and standard deviation over the bins holding N1 to N2
/// particles, from the averaged bins that the file prints (granroast normalises the
/// counts and values by the outputs in the window first; LIGGGHTS does not, so its lines
/// after the first are larger by that number).
#[test]
fn std_lines_follow_the_averaged_bins() {
    let dir = copy_case("liggghts/ave_spatial");
    granroast_ok(dir.path(), &["-in", "in.liggghts", "-log", "none"]);
    let bins = sections(&read_text(dir.path(), "spatial3.txt"));
    let std: Vec<Vec<f64>> = read_text(dir.path(), "std3.txt")
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| l.split_whitespace().map(|w| w.parse().unwrap()).collect())
        .collect();
    assert_eq!(bins.len(), std.len());
    let close = |a: f64, b: f64| (a - b).abs() <= 2e-5 * a.abs().max(b.abs()) + 1e-12;
    for ((step, rows), line) in bins.iter().zip(&std) {
        assert_eq!(*step, line[0] as i64);
        // columns of a row: bin, 3 coordinates, count, f_mk, vy
        let total: f64 = rows.iter().map(|r| r[4]).sum();
        assert!(close(total, line[1]), "step {step}: {total} {}", line[1]);
        assert_eq!(line[2] as usize, rows.len());
        let sampled: Vec<&Vec<f64>> = rows.iter().filter(|r| r[4] >= 1.0 && r[4] <= 3.0).collect();
        assert_eq!(line[7] as usize, sampled.len(), "step {step}");
        assert_eq!(
            line[4] as usize,
            rows.iter().filter(|r| r[4] == 0.0).count()
        );
        for (k, col) in [5, 6].into_iter().enumerate() {
            let mean_all: f64 = rows.iter().map(|r| r[col] * r[4]).sum::<f64>() / total;
            let n = sampled.len() as f64;
            let mean: f64 = sampled.iter().map(|r| r[col]).sum::<f64>() / n;
            let sd = (sampled
                .iter()
                .map(|r| (r[col] - mean_all) * (r[col] - mean_all))
                .sum::<f64>()
                / n)
                .sqrt();
            let at = 9 + 3 * k;
            assert!(close(mean_all, line[at]), "step {step}: true mean");
            assert!(close(mean, line[at + 1]), "step {step}: samples' mean");
            assert!(
                close(sd, line[at + 2]),
                "step {step}: deviation {sd} {}",
                line[at + 2]
            );
        }
    }
}

/// With `units reduced`, densities are per volume of the bin in length units, the same as
/// the same bins in box units (LIGGGHTS 3.8.0 prints 0 there).
#[test]
fn reduced_units_give_the_densities_of_box_units() {
    let dir = copy_case("liggghts/ave_spatial");
    let script = read_text(dir.path(), "in.liggghts");
    let head: String = script
        .lines()
        .take_while(|l| !l.starts_with("fix s1"))
        .map(|l| format!("{l}\n"))
        .collect();
    let text = format!(
        "{head}fix r all ave/spatial 10 2 50 z lower 0.25 density/number density/mass units reduced file r.txt\n\
         fix b all ave/spatial 10 2 50 z lower 0.02 density/number density/mass file b.txt\n\
         run 100\n"
    );
    std::fs::write(dir.path().join("in.reduced"), text).unwrap();
    granroast_ok(dir.path(), &["-in", "in.reduced", "-log", "none"]);
    let r = sections(&read_text(dir.path(), "r.txt"));
    let b = sections(&read_text(dir.path(), "b.txt"));
    assert_eq!(r.len(), 2);
    for ((_, rr), (_, bb)) in r.iter().zip(&b) {
        assert_eq!(rr.len(), 4);
        for (x, y) in rr.iter().zip(bb) {
            // reduced coordinate over the box height 0.08 = the box coordinate
            assert!((x[1] * 0.08 - y[1]).abs() < 1e-9);
            assert_eq!(x[2], y[2]);
            assert!(same_line(
                &format!("{} {}", x[3], x[4]),
                &format!("{} {}", y[3], y[4]),
                1e-5
            ));
        }
        assert!(rr[0][3] > 0.0 && rr[0][4] > 0.0);
    }
}

const CASES: &[ErrorCase] = &[
    error_case("fix a all ave/spatial 3 1 ⟦10⟧ z lower 0.01 vx", "Nfreq 10 must be a multiple of Nevery 3"),
    error_case(
        "fix a all ave/spatial 5 ⟦3⟧ 10 z lower 0.01 vx",
        "Nrepeat 3 samples every 5 steps reach back 10 steps, not less than Nfreq 10",
    ),
    error_case("fix a all ave/spatial ⟦0⟧ 1 10 z lower 0.01 vx", "Nevery (use the values every this many steps) must be positive"),
    error_case("fix a all ave/spatial 1 1 10 ⟦vx⟧", "expected the bins: dim origin delta"),
    error_case("fix a all ave/spatial 1 1 10 z ⟦bottom⟧ 0.01 vx", "origin 'bottom': expected lower, center, upper or a coordinate"),
    error_case("fix a all ave/spatial 1 1 10 z lower ⟦0⟧ vx", "delta (bin thickness) must be positive"),
    error_case("fix a all ave/spatial 1 1 10 z lower 0.01 ⟦z⟧ upper 0.02 vx", "z is binned twice"),
    error_case("fix a all ave/spatial 1 1 10 z lower 0.01 ⟦⟧", "expected a value to average: vx, vy, vz"),
    error_case("fix a all ave/spatial 1 1 10 z lower 0.01 ⟦temp⟧", "expected a value to average"),
    error_case("fix a all ave/spatial 1 1 10 z lower 0.01 ⟦c_K⟧", "compute K (ke) has no per-particle value c_K"),
    error_case("fix a all ave/spatial 1 1 10 z lower 0.01 ⟦c_nope⟧", "unknown compute ID 'nope'"),
    error_case("fix a all ave/spatial 1 1 10 z lower 0.01 ⟦f_a⟧", "fix a cannot average its own values"),
    error_case("fix a all ave/spatial 1 1 10 z lower 0.01 ⟦f_integr⟧", "fix integr has no per-particle values"),
    error_case("fix a all ave/spatial 1 1 10 z lower 0.01 ⟦v_s⟧", "variable s is equal-style"),
    error_case("fix a all ave/spatial 1 1 10 z lower 0.01 ⟦c_K[1][2]⟧", "per-particle values take one index at most"),
    error_case("fix a all ave/spatial 1 1 10 z lower 0.01 vx ⟦bogus⟧", "unknown fix ave/spatial keyword 'bogus'"),
    error_case("fix a all ave/spatial 1 1 10 z lower 0.01 vx region ⟦nope⟧", "unknown region ID 'nope'"),
    error_case("fix a all ave/spatial 1 1 10 z lower 0.01 vx norm ⟦some⟧", "unknown norm 'some'"),
    error_case("fix a all ave/spatial 1 1 10 z lower 0.01 vx ⟦overwrite⟧ file a.txt", "overwrite keeps only the latest output in the file"),
    error_case("fix a all ave/spatial 1 1 10 z lower 0.01 vx std 1 ⟦⟧", "missing argument"),
    error_case("fix a all ave/spatial 1 1 10 z lower 0.01 vx file ⟦no/such/dir/a.txt⟧", "fix a (ave/spatial): cannot open no/such/dir/a.txt"),
    error_case(
        "fix a all ave/spatial 1 1 10 z lower 0.01 vx\nthermo_style custom step ⟦f_a[1]⟧",
        "fix a (ave/spatial) has no global vector element 1",
    ),
    error_case(
        "fix a all ave/spatial 1 1 10 z lower 0.01 vx\nthermo_style custom step ⟦f_a[1][4]⟧",
        "fix a (ave/spatial) has no global array element [1][4]",
    ),
    error_case(
        "fix a all ave/spatial 1 1 10 z lower 0.01 vx\nthermo_style custom step ⟦c_K[1][1]⟧",
        "compute K has no global array element [1][1]: only fixes have global arrays",
    ),
    error_case(
        "fix a all ave/spatial 1 1 10 z lower 0.01 vx\nfix t all ave/time 5 1 10 ⟦f_a[1][2]⟧",
        "fix ave/time takes global scalars and vector elements",
    ),
    error_case(
        "fix a all ave/spatial 1 1 10 z lower 0.01 vx\nthermo_style custom step f_a[1][2]\nthermo 5\n⟦run⟧ 20",
        "has its values ready every 10 steps only",
    ),
    error_case(
        "fix a all ave/spatial 1 1 10 z lower 0.01 vx\nrun 3\nreset_timestep 100\n⟦run⟧ 20",
        "fix a (ave/spatial) was to sample step 10, but the run starts at step 100",
    ),
];

#[test]
fn every_bad_fix_ave_spatial_names_its_word() {
    check_error_cases(
        "compute K all ke
variable s equal step
",
        CASES,
    );
}
