//! The limit on one particle's neighbors (`neigh_modify one`, checked at every build),
//! `neigh_modify page` against it, and skins as long as the box or longer.
//!
//! LIGGGHTS 3.8.0 on the lattice below (1 000 spheres, tags shuffled, skin 0.005): its
//! largest count is 113-120 with fixed boundaries ("Neighbor list overflow, boost
//! neigh_modify one" below that), granroast's half of the most neighbors, 89; see
//! `neighbor::limit`.

mod common;

use common::{copy_case, error_problem, granroast, Mark};
use std::path::Path;

/// A 10 x 10 x 10 lattice of spheres of radius 0.001, 0.002 apart and moved a little
/// each (so that no two distances tie), IDs shuffled; the box 0.02 wide.
fn lattice_data() -> (String, Vec<[f64; 3]>) {
    let mut seed: u64 = 12345;
    let mut jitter = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2e-5
    };
    let mut x = Vec::new();
    for k in 0..10 {
        for j in 0..10 {
            for i in 0..10 {
                x.push([i, j, k].map(|c| (c as f64 + 0.5) * 0.002 + jitter()));
            }
        }
    }
    let mut text = String::from(
        "lattice\n\n1000 atoms\n1 atom types\n\n0 0.02 xlo xhi\n0 0.02 ylo yhi\n0 0.02 zlo zhi\n\nAtoms\n\n",
    );
    for (k, p) in x.iter().enumerate() {
        let tag = (k * 7919) % 1000 + 1;
        text += &format!("{tag} 1 0.002 2500 {:.9} {:.9} {:.9}\n", p[0], p[1], p[2]);
    }
    (text, x)
}

/// The most neighbors of a sphere of the lattice (closer than 0.002 + `skin`).
fn most_neighbors(x: &[[f64; 3]], skin: f64) -> usize {
    let cut = 0.002 + skin;
    (0..x.len())
        .map(|a| {
            (0..x.len())
                .filter(|&b| {
                    let d: f64 = (0..3).map(|k| (x[a][k] - x[b][k]).powi(2)).sum();
                    a != b && d < cut * cut
                })
                .count()
        })
        .max()
        .unwrap()
}

/// The lattice script: `boundary`, `neighbor` and `neigh_modify` lines as given.
fn lattice_script(boundary: &str, neighbor: &str, modify: &str) -> String {
    format!(
        "atom_style granular
atom_modify map array
boundary {boundary}
newton off
communicate single vel yes
units si
read_data data.lattice
{neighbor}
{modify}
fix m1 all property/global youngsModulus peratomtype 5e6
fix m2 all property/global poissonsRatio peratomtype 0.45
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-6
fix integr all nve/sphere
run 1
"
    )
}

fn run_lattice(dir: &Path, script: &str) -> std::process::Output {
    let (data, _) = lattice_data();
    std::fs::write(dir.join("data.lattice"), data).unwrap();
    std::fs::write(dir.join("in.lat"), script).unwrap();
    granroast(dir, &["-in", "in.lat", "-log", "none"])
}

/// The `run 1` line of the lattice script, where run-time errors point.
fn run_mark(script: &str) -> Mark {
    Mark {
        file: "in.lat".into(),
        line: script.lines().count(),
        col: 1,
        word: "run".into(),
        text: "run 1".into(),
    }
}

#[test]
fn a_particle_with_more_than_twice_one_neighbors_stops_the_run_at_its_line() {
    let (_, x) = lattice_data();
    let skin = 0.005;
    let most = most_neighbors(&x, skin);
    assert!(most > 150, "a dense enough lattice: {most}");
    let need = most.div_ceil(2);
    let dir = tempfile::tempdir().unwrap();
    // half the most neighbors is enough
    let ok = lattice_script(
        "f f f",
        "neighbor 0.005 bin",
        &format!("neigh_modify delay 0 one {need}"),
    );
    let out = run_lattice(dir.path(), &ok);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // one fewer is not, on any number of threads, and the particle is the same
    let bad = lattice_script(
        "f f f",
        "neighbor 0.005 bin",
        &format!("neigh_modify delay 0 one {}", need - 1),
    );
    let msg = format!(
        " has {most} neighbors, more than twice neigh_modify one {} (a neighbor is a particle closer than the two radii plus the skin, here up to 0.001 + 0.001 + 0.005 = 0.007; the list holds each pair once, so half of a particle's neighbors count against one, as in LIGGGHTS): use a smaller skin (the neighbor command) or neigh_modify one {need} or more",
        need - 1
    );
    let mut errors = Vec::new();
    for threads in ["1", "2"] {
        std::fs::write(dir.path().join("in.lat"), &bad).unwrap();
        let out = granroast(
            dir.path(),
            &["-in", "in.lat", "-log", "none", "-threads", threads],
        );
        if let Some(what) = error_problem(&out, &run_mark(&bad), &msg) {
            panic!("{threads} thread(s): {what}");
        }
        let err = String::from_utf8_lossy(&out.stderr).to_string();
        assert!(
            err.contains(": neighbor list overflow at step 0: particle "),
            "{err}"
        );
        errors.push(err);
    }
    assert_eq!(errors[0], errors[1], "the same particle on 1 and 2 threads");
}

#[test]
fn a_skin_of_1e300_stops_at_the_first_particle_before_the_list_is_made() {
    // every pair within reach: 10 648 spheres would make a list of 2.7 GB
    let dir = copy_case("bench");
    let script = std::fs::read_to_string(dir.path().join("in.bench_bed"))
        .unwrap()
        .replace("neighbor 0.0008 bin", "neighbor 1e300 bin");
    std::fs::write(dir.path().join("in.huge"), &script).unwrap();
    // in 300 MB of address space: the first particle's search needs a few, the list of
    // every pair (or only the search's finds) far more
    let out = std::process::Command::new("sh")
        .current_dir(dir.path())
        .args([
            "-c",
            "ulimit -v 300000; exec \"$0\" \"$@\"",
            env!("CARGO_BIN_EXE_granroast"),
            "-in",
            "in.huge",
            "-var",
            "datafile",
            "data.bed10k",
            "-var",
            "L",
            "0.0924",
            "-var",
            "nsteps",
            "10",
            "-log",
            "none",
        ])
        .output()
        .expect("run granroast");
    let line = script.lines().position(|l| l.starts_with("run ")).unwrap() + 1;
    let mark = Mark {
        file: "in.huge".into(),
        line,
        col: 1,
        word: "run".into(),
        text: "run ${nsteps}".into(),
    };
    let msg = " has 10647 neighbors, more than twice neigh_modify one 2000 (a neighbor is a particle closer than the two radii plus the skin, here up to 0.002 + 0.002 + 1e+300 = 1e+300;";
    if let Some(what) = error_problem(&out, &mark, msg) {
        panic!("{what}");
    }
}

#[test]
fn page_must_be_ten_times_one_when_the_run_starts() {
    let dir = tempfile::tempdir().unwrap();
    let bad = lattice_script(
        "f f f",
        "neighbor 0.001 bin",
        "neigh_modify delay 0 one 20000",
    );
    let out = run_lattice(dir.path(), &bad);
    let msg = "neigh_modify page 100000 must be at least 10 times neigh_modify one 20000 (200000 or more), as LIGGGHTS requires";
    if let Some(what) = error_problem(&out, &run_mark(&bad), msg) {
        panic!("{what}");
    }
    // in either order, in two commands, as LIGGGHTS checks them when the run starts
    let ok = lattice_script(
        "f f f",
        "neighbor 0.001 bin",
        "neigh_modify delay 0 one 20000\nneigh_modify page 200000",
    );
    let out = run_lattice(dir.path(), &ok);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let small = lattice_script(
        "f f f",
        "neighbor 0.001 bin",
        "neigh_modify page 5000 one 500",
    );
    let out = run_lattice(dir.path(), &small);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// LIGGGHTS 3.8.0 stops a run whose delay is not 0 or a multiple of every ("Neighbor delay
/// must be 0 or multiple of every setting"), and warns that granular runs want delay 0.
#[test]
fn delay_must_be_zero_or_a_multiple_of_every() {
    let dir = tempfile::tempdir().unwrap();
    let bad = lattice_script(
        "f f f",
        "neighbor 0.001 bin",
        "neigh_modify delay 3 every 2",
    );
    let out = run_lattice(dir.path(), &bad);
    let msg = "neigh_modify delay 3 must be 0 or a multiple of every 2, as LIGGGHTS requires";
    if let Some(what) = error_problem(&out, &run_mark(&bad), msg) {
        panic!("{what}");
    }
    let warned = "WARNING: neigh_modify delay is 4: contacts that form before the list is rebuilt can be missed; 'neigh_modify delay 0' is heavily recommended for granular pair styles";
    for (settings, warns) in [
        ("neigh_modify delay 4 every 2", true),
        ("neigh_modify delay 0 every 2", false),
    ] {
        let script = lattice_script("f f f", "neighbor 0.001 bin", settings);
        let out = run_lattice(dir.path(), &script);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{settings}: {stdout}");
        assert_eq!(stdout.contains(warned), warns, "{settings}: {stdout}");
    }
}

#[test]
fn a_cutoff_longer_than_a_periodic_box_is_warned_about() {
    let dir = tempfile::tempdir().unwrap();
    // 0.002 + 0.019 reaches past the box of 0.02: LIGGGHTS lists the images beyond
    let script = lattice_script(
        "p p f",
        "neighbor 0.019 bin",
        "neigh_modify delay 0 one 10000",
    );
    let out = run_lattice(dir.path(), &script);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("WARNING: the neighbor cutoff 0.021 (the largest two radii 0.002 plus the skin 0.019) is not shorter than the periodic box along x (0.02), y (0.02): granroast gives each particle one periodic image on each side"),
        "{stdout}"
    );
    // shorter than the box: no warning
    let script = lattice_script(
        "p p f",
        "neighbor 0.017 bin",
        "neigh_modify delay 0 one 10000",
    );
    let out = run_lattice(dir.path(), &script);
    assert!(out.status.success());
    assert!(!String::from_utf8_lossy(&out.stdout).contains("WARNING"));
}
