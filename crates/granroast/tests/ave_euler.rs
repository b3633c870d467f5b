//! `compute stress/atom`, `fix ave/euler` and `dump euler/vtk` against LIGGGHTS 3.8.0
//! (tests/data/liggghts/ave_euler): 576 slightly overlapping spheres with random
//! velocities in five plane walls under gravity.
//!
//! * in.liggghts: the per-particle stresses (dump custom, `%.17g`) and their sums over
//!   four computes with other keywords and groups (thermo, `%.16g`) bit-identical up to
//!   step 100; at step 200 the trajectory itself has drifted by round-off (the velocity of
//!   sphere 460 differs in its 17th digit: the contact sums of LIGGGHTS's bins), so 1e-12
//!   there. The cells of fix ave/euler (`parallel yes`) written by dump euler/vtk at
//!   steps 0, 100 and 200: the same text.
//! * in.region: `parallel no`, `basevolume_region` (LIGGGHTS's Monte Carlo weights, drawn
//!   again at the second run's set-up), a group: the same text at steps 0-150, and the
//!   `f_ID[I][J]` printed after each run.
//!
//! * in.rebuild: in.liggghts with a neighbor rebuild every step (the history before each
//!   pass carried across the rebuild): the thermo sums, every digit, 100 steps.
//!
//! * in.periodic: the 48 spheres of pair_gran_local (contacts across periodic faces):
//!   the sums to 1e-12 of their largest value (LIGGGHTS evaluates such a contact from
//!   both sides).
//!
//! On one and two threads (the same bits); the dump's fix ID; the errors, each at its
//! word. Mutation-checked: a factor 1/2 left out of the virial, the history after the
//! pass used instead of the one before, no history carried across a rebuild, the
//! pressure of `parallel no` taken before the scaling, and the Monte Carlo's coordinates
//! drawn in the order z, y, x each fail these tests.

mod common;
use common::*;
use std::path::Path;

/// The reference folder.
fn reference(name: &str) -> String {
    read_text(&data_dir().join("liggghts/ave_euler"), name)
}

/// The thermo rows of `text` with `ncols` columns, as text (every digit compared).
fn thermo_text(text: &str, ncols: usize) -> Vec<String> {
    text.lines()
        .filter(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            w.len() == ncols && w.iter().all(|x| x.parse::<f64>().is_ok())
        })
        .map(|l| l.split_whitespace().collect::<Vec<_>>().join(" "))
        .collect()
}

/// Run in.liggghts in a copy of the case on `threads` threads; returns the folder and
/// the screen output.
fn run_bed(threads: &str) -> (tempfile::TempDir, String) {
    let dir = copy_case("liggghts/ave_euler");
    let out = granroast_ok(
        dir.path(),
        &["-in", "in.liggghts", "-log", "none", "-threads", threads],
    );
    (dir, out)
}

/// Every output file of in.liggghts and in.region in `dir`.
fn outputs(dir: &Path) -> Vec<(String, String)> {
    let names = [
        "dump.ref",
        "euler0.vtk",
        "euler100.vtk",
        "euler200.vtk",
        "region0.vtk",
        "region50.vtk",
        "region100.vtk",
        "region150.vtk",
    ];
    names
        .iter()
        .map(|n| (n.to_string(), read_text(dir, n)))
        .collect()
}

#[test]
fn stresses_and_cells_match_liggghts_on_one_and_two_threads() {
    let mut runs = Vec::new();
    for threads in ["1", "2"] {
        let (dir, out) = run_bed(threads);
        for f in ["euler0.vtk", "euler100.vtk", "euler200.vtk"] {
            assert!(
                read_text(dir.path(), f) == reference(f),
                "{f} differs from LIGGGHTS' (threads {threads})"
            );
        }
        let want = data_dir().join("liggghts/ave_euler/dump.liggghts");
        let ours = dir.path().join("dump.ref");
        let exact = compare_dumps(&want, &ours, 0.0, Some(100), &[], 0.0);
        assert_eq!(exact, 0.0, "steps 0-100 bit-identical");
        let worst = compare_dumps(&want, &ours, 1e-12, None, &[], 0.0);
        assert!(
            worst > 0.0,
            "step 200 has drifted by round-off in LIGGGHTS' log too"
        );
        // thermo: the sums of four stress/atom computes, every digit to step 100
        let (got, want) = (
            thermo_text(&out, 15),
            thermo_text(&reference("log.liggghts"), 15),
        );
        assert_eq!(want.len(), 5);
        assert_eq!(got.len(), 5);
        assert_eq!(got[..3], want[..3]);
        for (g, w) in got.iter().zip(&want).skip(3) {
            assert!(same_line(g, w, 1e-12), "{g}\n{w}");
        }
        // fix gives -0 for every particle: its sum is 0
        assert!(got.iter().all(|l| l.ends_with(" 0")));
        let out = granroast_ok(
            dir.path(),
            &["-in", "in.region", "-log", "none", "-threads", threads],
        );
        for f in [
            "region0.vtk",
            "region50.vtk",
            "region100.vtk",
            "region150.vtk",
        ] {
            assert!(
                read_text(dir.path(), f) == reference(f),
                "{f} differs from LIGGGHTS' (threads {threads})"
            );
        }
        let cells = |t: &str| -> Vec<String> {
            t.lines()
                .filter(|l| l.starts_with("cells "))
                .map(String::from)
                .collect()
        };
        let want = cells(&reference("log.region"));
        assert_eq!(want.len(), 2);
        assert_eq!(cells(&out), want);
        runs.push(outputs(dir.path()));
    }
    assert!(
        runs[0] == runs[1],
        "one and two threads give the same files"
    );
}

#[test]
fn a_rebuild_every_step_carries_the_history_as_liggghts() {
    // every pass's history before it comes through a rebuild (the carry by atom IDs)
    let dir = copy_case("liggghts/ave_euler");
    let out = granroast_ok(dir.path(), &["-in", "in.rebuild", "-log", "none"]);
    let want = thermo_text(&reference("log.rebuild"), 15);
    assert_eq!(want.len(), 11);
    assert_eq!(thermo_text(&out, 15), want);
}

#[test]
fn contacts_across_periodic_faces_match_liggghts_to_round_off() {
    // LIGGGHTS evaluates such a contact once from each side, granroast once: the sums
    // agree to round-off (2e-15 of the column's largest value, measured)
    let dir = copy_case("liggghts/ave_euler");
    let out = granroast_ok(dir.path(), &["-in", "in.periodic", "-log", "none"]);
    let want = thermo_rows(&reference("log.periodic"), 8);
    let got = thermo_rows(&out, 8);
    assert_eq!(want.len(), 7);
    assert_eq!(got.len(), 7);
    for col in 2..8 {
        let max = want.iter().map(|r| r[col].abs()).fold(0.0, f64::max);
        for (g, w) in got.iter().zip(&want) {
            assert!((g[col] - w[col]).abs() <= 1e-12 * max, "{g:?}\n{w:?}");
        }
    }
}

#[test]
fn dump_takes_the_named_or_the_first_fix() {
    let dir = copy_case("liggghts/ave_euler");
    let script = std::fs::read_to_string(dir.path().join("in.liggghts"))
        .unwrap()
        .lines()
        .take_while(|l| !l.starts_with("compute"))
        .collect::<Vec<_>>()
        .join("\n");
    let script = format!(
        "{script}
fix coarse all ave/euler nevery 10 cell_size_relative 6 parallel yes
fix fine all ave/euler nevery 10 cell_size_relative 3 parallel no
dump first all euler/vtk 10 first*.vtk
dump named all euler/vtk 10 named*.vtk coarse
dump other all euler/vtk 10 other*.vtk fine
thermo_style custom step f_coarse[1] f_fine[1] f_fine[2][4] f_fine[1000][4]
run 10
"
    );
    std::fs::write(dir.path().join("in.two"), script).unwrap();
    let out = granroast_ok(dir.path(), &["-in", "in.two", "-log", "none"]);
    for step in ["0", "10"] {
        let first = read_text(dir.path(), &format!("first{step}.vtk"));
        assert_eq!(first, read_text(dir.path(), &format!("named{step}.vtk")));
        let other = read_text(dir.path(), &format!("other{step}.vtk"));
        assert!(first.contains("POINTS 18 float"), "3x3x2 cells of 0.012");
        assert!(other.contains("POINTS 180 float"), "6x6x5 cells of 0.006");
    }
    // f_ID[1] is the number of cells; rows beyond the grid are 0, as in LIGGGHTS
    let rows = thermo_rows(&out, 5);
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[1][1..3], [18.0, 180.0]);
    assert!(rows[1][3] > 0.0);
    assert_eq!(rows[1][4], 0.0);
}

#[test]
fn bad_lines_are_refused_at_their_word() {
    let ok = "fix eu all ave/euler nevery 10 cell_size_relative 3 parallel yes\n";
    check_error_cases(
        ok,
        &[
            error_case(
                "fix s_stress_atom_virial all viscous 0.5\ncompute ⟦s⟧ all stress/atom",
                "compute stress/atom s keeps its contact virial in a fix s_stress_atom_virial, but fix s_stress_atom_virial (viscous) exists: give the compute another ID",
            ),
            error_case(
                "fix e all ave/euler ⟦every⟧ 10 cell_size_relative 3 parallel yes",
                "expects keyword 'nevery'",
            ),
            error_case(
                "fix e all ave/euler nevery ⟦0⟧ cell_size_relative 3 parallel yes",
                "must be positive",
            ),
            error_case(
                "fix e all ave/euler nevery 10 ⟦cell_size⟧ 3 parallel yes",
                "expects keyword 'cell_size_relative'",
            ),
            error_case(
                "fix e all ave/euler nevery 10 cell_size_relative ⟦0.5⟧ parallel yes",
                "cell_size_relative must be at least 1 (LIGGGHTS: 'cell_size_relative' > 1 required), found 0.5",
            ),
            error_case(
                "fix e all ave/euler nevery 10 cell_size_relative 3 ⟦⟧",
                "missing argument: expected keyword 'parallel'",
            ),
            error_case(
                "fix e all ave/euler nevery 10 cell_size_relative 3 parallel ⟦maybe⟧",
                "expected yes or no for parallel",
            ),
            error_case(
                "fix e all ave/euler nevery 10 cell_size_relative 3 parallel no ⟦region⟧ r",
                "unknown fix ave/euler keyword 'region'",
            ),
            error_case(
                "fix e all ave/euler nevery 10 cell_size_relative 3 parallel no basevolume_region ⟦nosuch⟧",
                "unknown region ID 'nosuch'",
            ),
            error_case(
                "fix e all ave/euler nevery 10 cell_size_relative 3 parallel no basevolume_region ⟦⟧",
                "missing argument: expected region ID",
            ),
            error_case(
                "dump d all euler/vtk 10 ⟦cells.vtk⟧",
                "the file name needs a * for the step",
            ),
            error_case(
                "dump d all euler/vtk 10 cells*.vtk ⟦nosuch⟧",
                "unknown fix ID 'nosuch'",
            ),
            error_case(
                "dump d all euler/vtk 10 cells*.vtk ⟦integr⟧",
                "fix integr is a nve/sphere fix",
            ),
            error_case(
                "dump d all euler/vtk 10 cells*.vtk eu ⟦eu⟧",
                "unexpected extra argument 'eu'",
            ),
            error_case("dump d all euler/vtk ⟦0⟧ cells*.vtk", "must be positive"),
            error_case(
                "compute s all stress/atom pair ⟦bond⟧",
                "stress/atom bond is not supported by granroast",
            ),
            error_case(
                "compute s all stress/atom ⟦kinetic⟧",
                "unknown compute stress/atom keyword 'kinetic'",
            ),
            error_case(
                "thermo_style custom step ⟦f_eu[1][16]⟧",
                "f_eu[1][16]",
            ),
        ],
    );
}

#[test]
fn a_dump_without_a_fix_stops_the_run() {
    let script =
        format!("{TWO_SPHERES}{MATERIALS_TWO}\ndump d all euler/vtk 10 cells*.vtk\n⟦run⟧ 10\n");
    if let Some(problem) = marked_error(&script, "dump euler/vtk needs a fix ave/euler") {
        panic!("{problem}");
    }
}

/// A run that starts without particles and inserts them: the cell size comes from the
/// particle template (LIGGGHTS 3.8.0 on this script writes 360 cells, 6 x 6 x 10 of
/// 3 x 2 x 0.005), and a box of too many cells is an error, not an abort.
#[test]
fn cells_are_sized_by_the_templates_of_insertions_to_come() {
    let script = "atom_style granular\natom_modify map array sort 0 0.0\nboundary f f f\nnewton off\ncommunicate single vel yes\nunits si\nregion box block -0.1 0.1 -0.1 0.1 0 0.3 units box\ncreate_box 1 box\nneighbor 0.002 bin\nneigh_modify delay 0\nfix m1 all property/global youngsModulus peratomtype 5e6\nfix m2 all property/global poissonsRatio peratomtype 0.45\nfix m3 all property/global coefficientRestitution peratomtypepair 1 0.5\nfix m4 all property/global coefficientFriction peratomtypepair 1 0.5\npair_style gran model hertz tangential history\npair_coeff * *\nfix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.005\nfix pdd all particledistribution/discrete 32452843 1 pts1 1.0\nregion c cylinder z 0 0 0.05 0.05 0.25\nfix ins all insert/pack seed 67867967 distributiontemplate pdd insert_every once overlapcheck yes all_in yes particles_in_region 50 region c\nfix integr all nve/sphere\nfix eu all ave/euler nevery 5 cell_size_relative 3 parallel no\ndump e all euler/vtk 5 ins*.vtk\n";
    let dir = tempfile::tempdir().expect("temp dir");
    let d = dir.path();
    std::fs::write(d.join("in.x"), format!("{script}run 10\n")).expect("write");
    common::granroast_ok(d, &["-in", "in.x", "-log", "none"]);
    let text = std::fs::read_to_string(d.join("ins10.vtk")).expect("ins10.vtk");
    assert!(
        text.contains("POINTS 360 float"),
        "{}",
        &text[..200.min(text.len())]
    );
    let huge = script
        .replace("cell_size_relative 3", "cell_size_relative 1")
        .replace(
            "region box block -0.1 0.1 -0.1 0.1 0 0.3",
            "region box block -100 100 -100 100 0 100",
        );
    std::fs::write(d.join("in.y"), format!("{huge}⟦run⟧ 10\n")).expect("write");
    let (mark, text) = common::marked("in.y", &std::fs::read_to_string(d.join("in.y")).unwrap());
    std::fs::write(d.join("in.y"), text).expect("write");
    let out = common::granroast(d, &["-in", "in.y", "-log", "none", "-screen", "none"]);
    if let Some(p) = common::error_problem(
        &out,
        &mark,
        "more than granroast makes (20000000): take a larger cell_size_relative",
    ) {
        panic!("{p}");
    }
}
