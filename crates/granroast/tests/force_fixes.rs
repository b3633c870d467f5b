//! `fix viscous`, `fix setforce` and `fix addforce` against LIGGGHTS 3.8.0
//! (tests/data/liggghts/force_fixes): 8 free spheres under gravity, viscous with a `scale`,
//! setforce with `NULL` and a `region` (particles leave it), addforce on all; then a
//! setforce defined after the addforce (definition order decides). The dump is LIGGGHTS's
//! to the bit; the thermo sums (`f_ID`, `f_ID[I]`) to round-off.
//!
//! Variables as components (tests/data/liggghts/force_variables): equal-style ones of
//! `step` and `time`, atom-style ones of `z`, `vx` and `fz` (the force the earlier fixes
//! left), with `NULL` among them; and the errors of a variable that is undefined, of
//! another style, or fails in the middle of a run.
//!
//! The constraint fixes (tests/data/liggghts/force_fixes/constraints and .../bed):
//! spring/self, aveforce, lineforce, planeforce and spring (tether, couple) against
//! LIGGGHTS 3.8.0, to the bit on 8 free spheres and to round-off on a settled bed (see
//! each test), on 1 and 2 threads; spring/self's anchors through a restart; wall/reflect
//! (not in the LIGGGHTS 3.8.0 binary) against its mirror formula; `norm yes`; the errors.

mod common;
use common::*;

/// Thermo rows (all words numbers) of a log or screen.
fn rows(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .filter(|l| l.starts_with(' '))
        .filter_map(|l| l.split_whitespace().map(|w| w.parse().ok()).collect())
        .filter(|r: &Vec<f64>| r.len() >= 6)
        .collect()
}

/// Run the LIGGGHTS case `case` (its dump `dump.<case>`, its log `log.<case>`): the dump
/// must be LIGGGHTS's to the bit, with `dumps` snapshots, and the thermo rows (`rows` of
/// them) to 1e-12 relative. The rows of LIGGGHTS's log.
fn compare_case(case: &str, dumps: usize, rows_want: usize) -> Vec<Vec<f64>> {
    let dir = copy_case(&format!("liggghts/{case}"));
    let want_dump = std::fs::read_to_string(dir.path().join(format!("dump.{case}"))).unwrap();
    let out = granroast_ok(dir.path(), &["-in", "in.liggghts", "-log", "none"]);
    let got_dump = std::fs::read_to_string(dir.path().join("dump.ref")).unwrap();
    assert_eq!(want_dump.matches("ITEM: TIMESTEP").count(), dumps);
    assert!(want_dump == got_dump, "the dump differs from LIGGGHTS'");
    let log = std::fs::read_to_string(dir.path().join(format!("log.{case}"))).unwrap();
    let (want, got) = (rows(&log), rows(&out));
    assert_eq!(want.len(), rows_want, "{want:?}");
    assert_eq!(want.len(), got.len());
    for (a, b) in want.iter().zip(&got) {
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(b) {
            assert!(
                (x - y).abs() <= 1e-12 * x.abs().max(y.abs()),
                "step {}: LIGGGHTS {x:e}, granroast {y:e}",
                a[0]
            );
        }
    }
    want
}

#[test]
fn forces_are_liggghts_to_the_bit() {
    let want = compare_case("force_fixes", 14, 15);
    // the region mattered: sphere 2 left it, so sf[2] changed after step 0
    assert!(want[0][3] != want[1][3]);
}

#[test]
fn variable_forces_are_liggghts_to_the_bit() {
    // run 1: setforce NULL v_ft NULL (equal, of step) on type 2 in a region, addforce
    // v_fa 1e-4 v_ft (atom, of z and type); run 2: setforce v_fx NULL v_half (atom, of vx
    // and of fz after gravity), then addforce 0 v_ft2 0 (equal, of time)
    let want = compare_case("force_variables", 13, 14);
    // a variable among the components: f_af is 0, as in LIGGGHTS
    assert!(want[..11].iter().all(|r| r[5] == 0.0));
    // the time-dependent component changed the force the addforce found (f_af[2])
    assert!(want[1][7] != want[2][7]);
    // run 2: the addforce found the forces the setforce had set from vx (f_af2[1])
    assert!(want[11][6] != 0.0 && want[11][6] != want[12][6]);
}

/// Free spheres (data.two) with materials, a setforce or addforce line `fix`, run `run`.
fn script(fix: &str, run: &str) -> String {
    format!(
        "{}read_data data.two\nneighbor 0.002 bin\nneigh_modify delay 0\n{}\n{fix}\n{run}\n",
        settings!(),
        MATERIALS_TWO
    )
}

#[test]
fn a_variable_may_be_defined_after_the_fix() {
    // as in LIGGGHTS, the variable has to exist when the run starts, not before
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("data.two"), DATA_TWO).unwrap();
    let text = script(
        "fix sf all setforce NULL v_late NULL\nvariable late equal 1e-3*step\nthermo_style custom step f_sf[2]",
        "run 2",
    );
    std::fs::write(dir.path().join("in.x"), text).unwrap();
    granroast_ok(dir.path(), &["-in", "in.x", "-log", "none"]);
}

#[test]
fn variable_errors_name_the_fix_the_step_and_the_variable() {
    let cases = [
        (
            script("fix sf all setforce v_nope 0 0", "⟦run⟧ 1"),
            "fix sf setforce at step 0: variable nope is not defined",
        ),
        (
            script(
                "variable s string abc\nfix af all addforce 0 v_s 0",
                "⟦run⟧ 1",
            ),
            "fix af addforce at step 0: variable s is a string-style variable: an equal- or atom-style one is needed",
        ),
        (
            script(
                "variable f equal 1/(step-3)\nfix sf all setforce NULL NULL v_f",
                "⟦run⟧ 5",
            ),
            "fix sf setforce at step 3: ",
        ),
        (
            script(
                "variable a atom 1/(x-x)\nfix af all addforce v_a 0 0",
                "⟦run⟧ 1",
            ),
            "fix af addforce at step 0: in variable a = 1/(x-x)",
        ),
        (
            script("fix sf all setforce ⟦v_⟧ 0 0", "run 1"),
            "fix setforce: expected a variable name after 'v_' for fx",
        ),
        (
            script("variable f equal 1\nfix af all addforce ⟦NULL⟧ v_f 0", "run 1"),
            "fix addforce: expected a number for fx, found 'NULL' (or v_name for a variable)",
        ),
    ];
    for (text, msg) in cases {
        if let Some(problem) = marked_error(&text, msg) {
            panic!("{text}\n{problem}");
        }
    }
}

// ---------------------------------------------------------------------------------------
// fix spring/self, aveforce, lineforce, planeforce, spring (tether, couple), wall/reflect
// (tests/data/liggghts/force_fixes/constraints and .../bed)
// ---------------------------------------------------------------------------------------

/// Run `in.liggghts` of the case folder `force_fixes/<case>` on `threads` threads: the
/// folder (with granroast's `dump.ref` in it) and granroast's screen.
fn run_sub(case: &str, threads: &str) -> (tempfile::TempDir, String) {
    let dir = copy_case(&format!("liggghts/force_fixes/{case}"));
    let out = granroast_ok(
        dir.path(),
        &["-in", "in.liggghts", "-log", "none", "-threads", threads],
    );
    (dir, out)
}

/// The thermo rows of LIGGGHTS's `log.<case>` and of granroast's screen `out` are equal
/// within `rel` (0: to the bit); LIGGGHTS's rows.
fn same_rows(dir: &std::path::Path, case: &str, out: &str, rel: f64) -> Vec<Vec<f64>> {
    let log = std::fs::read_to_string(dir.join(format!("log.{case}"))).unwrap();
    let (want, got) = (rows(&log), rows(out));
    assert!(!want.is_empty());
    assert_eq!(want.len(), got.len());
    for (a, b) in want.iter().zip(&got) {
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(b) {
            assert!(
                (x - y).abs() <= rel * x.abs().max(y.abs()),
                "step {}: LIGGGHTS {x:e}, granroast {y:e}",
                a[0]
            );
        }
    }
    want
}

/// Groups of the 8 free spheres under gravity on a floor, across the periodic faces:
/// spring/self (xy) on 1-2, aveforce (NULL, v_fy, -1e-4) on 3-4, lineforce on 5,
/// planeforce on 6, spring tether (z free) on 7-8, 200 steps; then spring couple of 7-8 to
/// 1-2 (y free), 100 steps. Every value of every particle is LIGGGHTS's to the bit, and so
/// are the thermo values (f_ss, f_af[I], f_sp, f_sp[I], f_sc, f_sc[I]), on 1 and 2 threads.
#[test]
fn constraint_forces_are_liggghts_to_the_bit() {
    for threads in ["1", "2"] {
        let (dir, out) = run_sub("constraints", threads);
        let d = dir.path();
        let want = std::fs::read_to_string(d.join("dump.constraints")).unwrap();
        let got = std::fs::read_to_string(d.join("dump.ref")).unwrap();
        assert_eq!(want.matches("ITEM: TIMESTEP").count(), 16);
        assert!(
            want == got,
            "the dump differs from LIGGGHTS' ({threads} threads)"
        );
        let rows = same_rows(d, "constraints", &out, 0.0);
        // the springs were stretched: energies and forces not 0
        assert!(rows[10][2] > 0.0 && rows[10][6] > 0.0 && rows[11][4] > 0.0);
    }
}

/// The split run: the first 200 steps and write_restart; then read_restart, the fixes
/// defined again (the spring couple in place of the tether) and 100 steps: LIGGGHTS's
/// whole run to the bit. spring/self takes its anchors back from the restart file (not
/// the positions at step 200).
#[test]
fn spring_self_keeps_its_anchors_through_a_restart() {
    let dir = copy_case("liggghts/force_fixes/constraints");
    let d = dir.path();
    let script = std::fs::read_to_string(d.join("in.liggghts")).unwrap();
    let lines: Vec<&str> = script.lines().collect();
    let first_run = lines.iter().position(|l| l.starts_with("run")).unwrap();
    let first = format!(
        "{}\nrun 200\nwrite_restart restart.*\n",
        lines[..first_run].join("\n")
    );
    std::fs::write(d.join("in.first"), first).unwrap();
    granroast_ok(d, &["-in", "in.first", "-log", "none", "-screen", "none"]);
    // the settings come from the restart file; the first run's thermo and tether go
    let setting = [
        "#",
        "atom_style",
        "atom_modify",
        "newton",
        "units",
        "read_data",
        "group",
        "boundary",
        "communicate",
        "fix sp ",
        "thermo_style",
        "thermo_modify",
    ];
    let unfix = lines.iter().position(|l| l.starts_with("unfix")).unwrap();
    let definitions: Vec<&str> = lines[..first_run]
        .iter()
        .filter(|l| !setting.iter().any(|s| l.starts_with(s)))
        .chain(lines[unfix + 1..].iter().filter(|l| !l.starts_with("run")))
        .copied()
        .collect();
    let second = format!(
        "atom_style granular\natom_modify map array\nnewton off\nunits si\n\
         read_restart restart.200\n{}\nrun 100\n",
        definitions.join("\n")
    );
    std::fs::write(d.join("in.second"), second).unwrap();
    std::fs::remove_file(d.join("dump.ref")).unwrap();
    granroast_ok(d, &["-in", "in.second", "-log", "none", "-screen", "none"]);
    let want = read_dump(&d.join("dump.constraints"));
    let got = read_dump(&d.join("dump.ref"));
    for step in [220, 260, 300] {
        let (a, b) = (&want[&step], &got[&step]);
        assert_eq!(a.cols, b.cols);
        assert_eq!(a.rows, b.rows, "step {step} after the restart");
    }
}

/// The settled bed of heat_bed: an aveforce piston (x set to the mean, z the mean plus an
/// equal-style variable) on the top layer through a region, a spring tether on the bottom
/// layer, spring/self on the small spheres, planeforce and lineforce on two columns; 900
/// steps. LIGGGHTS runs with `atom_modify sort 0 0.0` so that its sums over a group are in
/// ID order, as granroast's: the thermo sums of the set-up (mean force, centre of mass)
/// are the same bits. Its contact forces then add up in another order than granroast's
/// (1e-16 at the start), so the dump is compared to 1e-9 of each column's largest value
/// (found: 9e-11 at step 900) and the later thermo rows to 1e-7 relative; the same on 1
/// and 2 threads.
#[test]
fn constraint_forces_on_a_bed_follow_liggghts() {
    let mut dumps = Vec::new();
    for threads in ["1", "2"] {
        let (dir, out) = run_sub("bed", threads);
        let d = dir.path();
        let worst = compare_dumps(
            &d.join("dump.bed"),
            &d.join("dump.ref"),
            1e-9,
            None,
            &[],
            0.0,
        );
        assert!(
            worst > 0.0,
            "the contact sums were expected to differ a little"
        );
        let want = same_rows(d, "bed", &out, 1e-7);
        let got = rows(&out);
        assert_eq!(want[0], got[0], "the set-up's sums differ from LIGGGHTS'");
        dumps.push(std::fs::read_to_string(d.join("dump.ref")).unwrap());
    }
    assert!(dumps[0] == dumps[1], "1 and 2 threads differ");
}

/// Spheres flying freely (no gravity, no contacts) between wall/reflect walls: a fixed
/// xlo, an xhi and a zlo at the box's EDGE, a zhi in lattice units (spacing 1), each step's mirror
/// `x = w + (w - x)`, `v = -v` recomputed here; a wall at a variable (ylo moving up) keeps
/// the sphere above it. The set-up does not reflect (`run 0` leaves sphere 3 beyond xlo).
#[test]
fn wall_reflect_mirrors_the_particles_that_crossed() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let data = "free spheres\n\n3 atoms\n1 atom types\n\n0 0.1 xlo xhi\n0 0.1 ylo yhi\n0 0.1 zlo zhi\n\nAtoms\n\n\
                1 1 0.002 2500 0.05 0.05 0.05\n2 1 0.002 2500 0.02 0.08 0.08\n3 1 0.002 2500 0.005 0.03 0.02\n\n\
                Velocities\n\n1 1.7 -0.3 0.9 0 0 0\n2 -0.6 -2.1 1.3 0 0 0\n3 0.4 0.0 0.0 0 0 0\n";
    std::fs::write(d.join("data.free"), data).unwrap();
    let script = concat!(
        settings!(),
        "read_data data.free\nneighbor 0.001 bin\nneigh_modify delay 0\n",
        "fix m1 all property/global youngsModulus peratomtype 5e6\n",
        "fix m2 all property/global poissonsRatio peratomtype 0.45\n",
        "fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5\n",
        "fix m4 all property/global coefficientFriction peratomtypepair 1 0.5\n",
        "pair_style gran model hertz tangential history\npair_coeff * *\ntimestep 1e-4\n",
        "variable yw equal 0.01+0.2*time\n",
        "fix wr all wall/reflect xlo 0.01 xhi EDGE ylo v_yw yhi EDGE zlo EDGE zhi 0.07\n",
        "fix integr all nve/sphere\n",
        "dump d all custom 50 dump.ref id x y z vx vy vz\n",
        "dump_modify d format \"%d %.17g %.17g %.17g %.17g %.17g %.17g\" sort id\n",
        "run 0\nrun 1000\n",
    );
    std::fs::write(d.join("in.x"), script).unwrap();
    granroast_ok(d, &["-in", "in.x", "-log", "none", "-screen", "none"]);
    let dump = read_dump(&d.join("dump.ref"));
    // run 0: sphere 3 stays beyond xlo (the set-up does not reflect)
    assert_eq!(dump[&0].rows[2][1], 0.005);
    // spheres 1 and 3 along x, sphere 1 along z: the same arithmetic here
    let (walls_x, wall_z, dt) = ([0.01, 0.1], 0.07, 1e-4);
    let mut free = [(0.05, 1.7, 0.05, 0.9), (0.005, 0.4, 0.02, 0.0)];
    let mut flips = 0;
    for step in 1..=1000 {
        for (x, vx, z, vz) in free.iter_mut() {
            *x += dt * *vx;
            *z += dt * *vz;
            if *x < walls_x[0] {
                *x = walls_x[0] + (walls_x[0] - *x);
                *vx = -*vx;
                flips += 1;
            }
            if *x > walls_x[1] {
                *x = walls_x[1] - (*x - walls_x[1]);
                *vx = -*vx;
                flips += 1;
            }
            if *z < 0.0 {
                *z = 0.0 + (0.0 - *z);
                *vz = -*vz;
                flips += 1;
            }
            if *z > wall_z {
                *z = wall_z - (*z - wall_z);
                *vz = -*vz;
                flips += 1;
            }
        }
        if step % 50 == 0 {
            let rows = &dump[&step].rows;
            for (k, row) in [0, 2].iter().map(|&k| (k, &rows[k])) {
                let (x, vx, z, vz) = free[k / 2];
                assert_eq!(
                    [row[1], row[3], row[4], row[6]],
                    [x, z, vx, vz],
                    "sphere {} step {step}",
                    k + 1
                );
            }
        }
    }
    assert!(flips >= 4, "{flips}");
    // sphere 2: above the moving ylo wall at every dump, and it bounced off it
    for (step, snap) in &dump {
        let wall = 0.01 + 0.2 * (*step as f64 * dt);
        assert!(snap.rows[1][2] >= wall - 1e-15, "step {step}");
    }
    // ... and bounced between it and yhi
    let up: Vec<bool> = dump.values().map(|s| s.rows[1][5] > 0.0).collect();
    assert!(
        up.windows(2).filter(|w| w[0] != w[1]).count() >= 2,
        "{up:?}"
    );
}

/// `thermo_modify norm yes` divides the extensive values (energies, sums) by the
/// particle count.
#[test]
fn extensive_values_are_normalised() {
    let dir = copy_case("liggghts/force_fixes/constraints");
    let d = dir.path();
    let script = std::fs::read_to_string(d.join("in.liggghts")).unwrap();
    let cut = script.find("run 200").unwrap();
    let norm = format!(
        "{}thermo_style custom step f_ss f_af[3] f_sp f_sp[4]\nthermo_modify norm yes format float %.16g\nrun 200\n",
        &script[..cut]
    );
    std::fs::write(d.join("in.norm"), norm).unwrap();
    let out = granroast_ok(d, &["-in", "in.norm", "-log", "none"]);
    let log = std::fs::read_to_string(d.join("log.constraints")).unwrap();
    let want = rows(&log);
    let got: Vec<Vec<f64>> = out
        .lines()
        .filter(|l| l.starts_with(' '))
        .filter_map(|l| l.split_whitespace().map(|w| w.parse().ok()).collect())
        .filter(|r: &Vec<f64>| r.len() == 5)
        .collect();
    assert_eq!(got.len(), 11);
    for (a, b) in want.iter().zip(&got) {
        for (k, col) in [(1, 2), (2, 5), (3, 6), (4, 10)] {
            let expect = a[col] / 8.0;
            assert!(
                (b[k] - expect).abs() <= 1e-15 * expect.abs(),
                "{b:?} vs {a:?}"
            );
        }
    }
}

const CONSTRAINT_ERRORS: &[ErrorCase] = &[
    error_case("fix s all spring/self ⟦-1⟧", "spring constant K (force/distance) must be positive, found -1"),
    error_case("fix s all spring/self 1 ⟦xyzz⟧", "unknown fix spring/self dimensions 'xyzz': expected one of xyz, xy, xz, yz, x, y, z"),
    error_case("fix s all spring/self 1 xy ⟦z⟧", "unexpected extra argument 'z'"),
    error_case("fix s all spring/self ⟦⟧", "missing argument: expected spring constant K"),
    error_case("fix a all aveforce 0 ⟦zero⟧ 0", "fix aveforce: expected a number or NULL for fy, found 'zero'"),
    error_case("fix a all aveforce 0 0 0 region ⟦nope⟧", "unknown region ID 'nope'"),
    error_case("fix a all aveforce 0 0 0 ⟦every⟧ 2", "unknown fix aveforce keyword 'every': expected region"),
    error_case("fix a all aveforce v_nope 0 0\n⟦run⟧ 1", "fix a aveforce at step 0: variable nope is not defined"),
    error_case("variable va atom x\nfix a all aveforce NULL ⟦v_va⟧ 0\nrun 1", "variable va is atom-style"),
    error_case("fix l all lineforce 0 0 ⟦0⟧", "fix lineforce: the line direction must not be the zero vector"),
    error_case("fix l all planeforce 0 0 ⟦0⟧", "fix planeforce: the plane normal must not be the zero vector"),
    error_case("fix l all planeforce 0 1 0 ⟦1⟧", "unexpected extra argument '1'"),
    error_case("fix l all lineforce 1 ⟦a⟧ 0", "line direction y"),
    error_case("fix s all spring ⟦pull⟧ 1 0 0 0 0", "unknown fix spring style 'pull': expected one of tether, couple"),
    error_case("fix s all spring tether 1 0 0 0 ⟦-1⟧", "R0 (equilibrium distance) must be 0 or more, found -1"),
    error_case("fix s all spring tether 1 0 ⟦none⟧ 0 0", "y (a number or NULL)"),
    error_case("fix s all spring tether 1 0 0 0 0 ⟦7⟧", "unexpected extra argument '7'"),
    error_case("fix s all spring couple ⟦nope⟧ 1 0 0 0 0", "unknown group 'nope'"),
    error_case("group one id 1\nfix s one spring couple ⟦one⟧ 1 0 0 0 0", "group2 'one' is the fix's own group"),
    error_case("group one id 1\ngroup two id 2\nfix s one spring couple two 1 0 0 0 0\ngroup two delete\n⟦run⟧ 1", "group2 'two' does not exist any more"),
    error_case("fix w all wall/reflect ⟦⟧", "fix wall/reflect: expected at least one wall"),
    error_case("fix w all wall/reflect xlo EDGE ⟦xlo⟧ 0.0", "fix wall/reflect: wall xlo is given twice"),
    error_case("fix w all wall/reflect ⟦xmid⟧ 0.0", "unknown fix wall/reflect keyword 'xmid'"),
    error_case("fix w all wall/reflect xlo ⟦edge⟧", "expected EDGE, a number or v_name for the position of wall xlo, found 'edge'"),
    error_case("fix w all wall/reflect xlo ⟦v_⟧", "expected a variable name after 'v_'"),
    error_case("fix w all wall/reflect xlo 0 units ⟦metre⟧", "unknown units 'metre'"),
    error_case("fix w all wall/reflect zhi ⟦⟧", "missing argument: expected position of wall zhi"),
    error_case("variable s string abc\nfix w all wall/reflect xhi ⟦v_s⟧\nrun 1", "fix w (wall/reflect) at step 0: variable s = 'abc' is used as a number but is not one"),
];

#[test]
fn constraint_errors_point_at_the_word() {
    check_error_cases("", CONSTRAINT_ERRORS);
}

#[test]
fn wall_reflect_refuses_a_periodic_dimension() {
    let text = concat!(
        "atom_style granular\natom_modify map array\nboundary p f f\nnewton off\n",
        "communicate single vel yes\nunits si\nread_data data.two\n",
        "fix w all wall/reflect ⟦xlo⟧ EDGE\n"
    );
    if let Some(problem) = marked_error(text, "fix wall/reflect: wall xlo in a periodic dimension")
    {
        panic!("{problem}");
    }
}
