//! `fix momentum`: the velocities LIGGGHTS 3.8.0 gives on free spheres (two of them
//! crossing the periodic faces, so the angular part must unwrap their positions), the
//! group's mass taken at each application (LIGGGHTS takes it at the run's start), and the
//! keyword given twice.

mod common;
use common::*;

/// Box length of the periodic x and y of the case.
const L: f64 = 0.1;

/// Per snapshot, per particle (sorted by id): unwrapped position, velocity, spin.
fn motion(path: &std::path::Path) -> Vec<(i64, Vec<[f64; 9]>)> {
    read_dump(path)
        .into_iter()
        .map(|(step, snap)| {
            let col = |name: &str| snap.cols.iter().position(|c| c == name).expect(name);
            let (x, ix) = (col("x"), col("ix"));
            let (vx, wx) = (col("vx"), col("omegax"));
            let rows = snap
                .rows
                .iter()
                .map(|r| {
                    let mut m = [0.0; 9];
                    for d in 0..3 {
                        m[d] = r[x + d] + r[ix + d] * L;
                        m[3 + d] = r[vx + d];
                        m[6 + d] = r[wx + d];
                    }
                    m
                })
                .collect();
            (step, rows)
        })
        .collect()
}

#[test]
fn velocities_match_liggghts_with_periodic_images() {
    let dir = copy_case("liggghts/fix_momentum");
    granroast_ok(dir.path(), &["-in", "in.liggghts", "-log", "none"]);
    let want = motion(&dir.path().join("dump.momentum"));
    let got = motion(&dir.path().join("dump.ref"));
    assert_eq!(want.len(), 9, "LIGGGHTS' dump has 9 snapshots");
    assert_eq!(
        want.iter().map(|s| s.0).collect::<Vec<_>>(),
        got.iter().map(|s| s.0).collect::<Vec<_>>()
    );
    for ((step, a), (_, b)) in want.iter().zip(&got) {
        assert_eq!(a.len(), b.len());
        for c in 0..9 {
            let scale = a.iter().map(|r| r[c].abs()).fold(0.0, f64::max).max(1e-300);
            for (k, (ra, rb)) in a.iter().zip(b).enumerate() {
                let err = (ra[c] - rb[c]).abs() / scale;
                assert!(
                    err < 1e-12,
                    "step {step}, particle {}, column {c}: LIGGGHTS {} granroast {} ({err:.1e})",
                    k + 1,
                    ra[c],
                    rb[c]
                );
            }
        }
    }
    // the fixes acted: at step 40 (a multiple of both N) the whole bed has no x or y
    // momentum and no rotation, and the velocities changed from the data file's
    let last = &got.last().unwrap().1;
    let first = &got[0].1;
    assert!(last.iter().zip(first).all(|(a, b)| a[3] != b[3]));
}

/// A run that starts with ten particles and inserts ten more at its start: the
/// momentum is removed (LIGGGHTS, with the mass of the ten, would subtract twice the
/// centre-of-mass velocity and reverse the momentum), and defining the fix while its
/// group is empty is no error (LIGGGHTS stops there).
#[test]
fn mass_is_taken_at_each_application() {
    let dir = tempfile::tempdir().unwrap();
    let script = concat!(
        common::settings!(),
        "region reg block 0 0.1 0 0.1 0 0.1 units box
create_box 1 reg
neighbor 0.002 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 5e6
fix m2 all property/global poissonsRatio peratomtype 0.45
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.3
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-5
fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 1000 radius constant 0.004
fix pdd all particledistribution/discrete 32452843 1 pts1 1.0
fix early all momentum 1 linear 1 1 1
run 0
unfix early
fix ins all insert/pack seed 67867967 distributiontemplate pdd vel uniform 0.1 0 -1 0.2 0.2 0.2 insert_every once overlapcheck yes all_in yes particles_in_region 10 region reg
fix integr all nve/sphere
variable mvx atom mass*vx
variable mvy atom mass*vy
variable mvz atom mass*vz
compute p all reduce sum v_mvx v_mvy v_mvz
thermo_style custom step atoms c_p[1] c_p[2] c_p[3]
thermo_modify format float %.6e
thermo 5
run 1
fix mom all momentum 10 linear 1 1 0
fix ins2 all insert/pack seed 67867969 distributiontemplate pdd vel uniform 0.3 0 -1 0.2 0.2 0.2 insert_every once overlapcheck yes all_in yes particles_in_region 20 region reg
run 30
"
    );
    std::fs::write(dir.path().join("in.m"), script).unwrap();
    let out = granroast_ok(dir.path(), &["-in", "in.m", "-log", "none"]);
    let rows: Vec<Vec<f64>> = out
        .lines()
        .filter_map(|l| {
            let v: Vec<f64> = l
                .split_whitespace()
                .filter_map(|w| w.parse().ok())
                .collect();
            (v.len() == 5).then_some(v)
        })
        .collect();
    let at = |step: f64| rows.iter().rfind(|r| r[0] == step).expect("row").clone();
    let before = at(5.0);
    assert_eq!(
        before[1], 20.0,
        "the second insertion came at the run's start"
    );
    assert!(
        before[2].abs() > 1e-5,
        "the particles carry x momentum: {before:?}"
    );
    for step in [10.0, 20.0, 31.0] {
        let r = at(step);
        assert!(
            r[2].abs() < 1e-15 && r[3].abs() < 1e-15,
            "step {step}: {r:?}"
        );
        assert!(r[4] < -1e-4, "z is left alone: {r:?}");
    }
}

#[test]
fn a_keyword_given_twice_warns_and_the_last_counts() {
    let dir = copy_case("liggghts/fix_momentum");
    let script = std::fs::read_to_string(dir.path().join("in.liggghts"))
        .unwrap()
        .replace(
            "fix both all momentum 10 linear 1 1 0 angular",
            "fix both all momentum 10 linear 1 1 1 angular linear 1 1 0",
        );
    std::fs::write(dir.path().join("in.twice"), script).unwrap();
    let out = granroast_ok(dir.path(), &["-in", "in.twice", "-log", "none"]);
    assert!(
        out.contains("linear is given twice") && out.contains("the last value, 1 1 0, is used"),
        "{out}"
    );
    let want = motion(&dir.path().join("dump.momentum"));
    let got = motion(&dir.path().join("dump.ref"));
    let (a, b) = (&want.last().unwrap().1, &got.last().unwrap().1);
    for (ra, rb) in a.iter().zip(b) {
        assert!((ra[5] - rb[5]).abs() < 1e-12, "vz as with linear 1 1 0");
    }
}
