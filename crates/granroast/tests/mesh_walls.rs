//! Mesh walls (`fix wall/gran ... mesh`) against LIGGGHTS 3.8.0 (tests/data/liggghts/
//! mesh_wall and mesh_heat, see the README there): the unchanged scripts give LIGGGHTS's
//! dumps to the bit (heat fluxes to round-off), up to each case's horizon; a run split by
//! a restart file gives the one-process run's numbers; thread counts change nothing.

mod common;
use common::*;

/// Run `script` with `vars` in a copy of `case`; the dump it writes (`dump.ref`) is
/// compared with `reference` exactly (`loose` columns to `loose_tol`) up to `horizon`.
fn exact(case: &str, script: &str, vars: &[&str], reference: &str, horizon: Option<i64>) {
    let dir = copy_case(&format!("liggghts/{case}"));
    let mut args = vec!["-in", script, "-log", "none", "-screen", "none"];
    args.extend_from_slice(vars);
    granroast_ok(dir.path(), &args);
    compare_dumps(
        &dir.path().join(reference),
        &dir.path().join("dump.ref"),
        0.0,
        horizon,
        &["f_heatFlux"],
        1e-15,
    );
}

#[test]
fn spheres_on_faces_edges_corners_and_coplanar_seams_match_liggghts_to_the_bit() {
    exact("mesh_wall", "in.few", &[], "dump.few", None);
}

#[test]
fn spheres_on_the_seam_of_coplanar_triangles_feel_one_contact_as_in_liggghts() {
    exact("mesh_wall", "in.seam", &[], "dump.seam", None);
}

#[test]
fn the_group_of_the_mesh_fix_says_which_particles_touch_the_mesh_as_in_liggghts() {
    // sphere 2 is not in the mesh's group: it falls through and leaves the box
    exact("mesh_wall", "in.group_mesh", &[], "dump.group_mesh", None);
    // the wall's group is not used
    exact("mesh_wall", "in.group_wall", &[], "dump.group_wall", None);
}

#[test]
fn a_bed_poured_into_a_mesh_container_matches_liggghts_to_the_bit() {
    exact(
        "mesh_wall",
        "in.liggghts",
        &["-var", "skin", "0.001"],
        "dump.mesh_wall",
        Some(1000),
    );
}

#[test]
fn hooke_with_rolling_friction_on_mesh_walls_matches_liggghts_to_the_bit() {
    exact(
        "mesh_wall",
        "in.hooke",
        &["-var", "skin", "0.001"],
        "dump.hooke",
        Some(400),
    );
}

#[test]
fn a_hot_mesh_floor_heats_the_bed_as_in_liggghts() {
    // temperatures to the bit; the pair heat flows are summed in another order (1 ulp)
    exact("mesh_heat", "in.liggghts", &[], "dump.mesh_heat", None);
}

#[test]
fn mesh_contact_histories_survive_a_restart() {
    let dir = copy_case("liggghts/mesh_wall");
    let d = dir.path();
    let script = std::fs::read_to_string(d.join("in.few")).unwrap();
    let (head, _) = script.split_once("dump d all").unwrap();
    let body = head.split_once("read_data data.few\n").unwrap().1;
    let dump = "dump d all custom 500 dump.end id x y z vx vy vz omegax omegay omegaz\n\
        dump_modify d format \"%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\" sort id\n";
    let start = "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\n\
        communicate single vel yes\nunits si\n";
    // one process; the split at step 3000, while sphere 3 is on the pyramid's apex and
    // the others slide or roll on faces and edges
    let whole = format!("{start}read_data data.few\n{body}run 3000\n{dump}run 3000\n");
    std::fs::write(d.join("in.whole"), whole).unwrap();
    granroast_ok(d, &["-in", "in.whole", "-log", "none", "-screen", "none"]);
    std::fs::rename(d.join("dump.end"), d.join("dump.whole")).unwrap();
    let first = format!("{start}read_data data.few\n{body}run 3000\nwrite_restart restart.*\n");
    std::fs::write(d.join("in.first"), first).unwrap();
    granroast_ok(d, &["-in", "in.first", "-log", "none", "-screen", "none"]);
    let second = format!("{start}read_restart restart.3000\n{body}{dump}run 3000\n");
    std::fs::write(d.join("in.second"), second).unwrap();
    granroast_ok(d, &["-in", "in.second", "-log", "none", "-screen", "none"]);
    let a = std::fs::read_to_string(d.join("dump.whole")).unwrap();
    let b = std::fs::read_to_string(d.join("dump.end")).unwrap();
    assert!(a.contains("ITEM: TIMESTEP\n6000\n"));
    assert_eq!(a, b, "the split run differs from the one-process run");
    // without the wall's saved contacts the run goes another way
    let forgetful = format!(
        "{start}read_restart restart.3000\n{}{dump}run 3000\n",
        body.replace("fix walls all", "fix walls2 all")
    );
    std::fs::write(d.join("in.forgetful"), forgetful).unwrap();
    granroast_ok(
        d,
        &["-in", "in.forgetful", "-log", "none", "-screen", "none"],
    );
    let c = std::fs::read_to_string(d.join("dump.end")).unwrap();
    assert_ne!(a, c, "the contact histories made no difference");
}

#[test]
fn the_mesh_wall_gives_the_same_bits_on_any_number_of_threads() {
    let dir = copy_case("liggghts/mesh_wall");
    let d = dir.path();
    let mut dumps = Vec::new();
    for threads in ["1", "2", "3"] {
        granroast_ok(
            d,
            &[
                "-in",
                "in.liggghts",
                "-var",
                "skin",
                "0.001",
                "-log",
                "none",
                "-screen",
                "none",
                "--threads",
                threads,
            ],
        );
        dumps.push(std::fs::read_to_string(d.join("dump.ref")).unwrap());
    }
    assert!(dumps[0].contains("ITEM: TIMESTEP\n4000\n"));
    assert_eq!(dumps[0], dumps[1], "2 threads differ from 1");
    assert_eq!(dumps[0], dumps[2], "3 threads differ from 1");
}

// ---- moving meshes (tests/data/liggghts/move_mesh): fix move/mesh and surface velocities

#[test]
fn a_rotating_hot_drum_tumbles_and_heats_its_charge_as_in_liggghts() {
    exact(
        "move_mesh",
        "in.drum",
        &["-var", "skin", "0.001"],
        "dump.drum",
        Some(1000),
    );
}

#[test]
fn superposed_movers_and_a_rocking_gate_match_liggghts_to_the_bit() {
    exact("move_mesh", "in.plate", &[], "dump.plate", None);
}

#[test]
fn movers_added_and_unfixed_between_runs_match_liggghts_to_the_bit() {
    exact(
        "move_mesh",
        "in.rotate_then_run",
        &[],
        "dump.rotate_then_run",
        None,
    );
    // with the wall defined before the movers, a run's set-up force sees the velocity
    // the mesh had at the end of the run before
    exact("move_mesh", "in.wall_first", &[], "dump.wall_first", None);
}

#[test]
fn a_conveyor_belt_and_a_turntable_drag_their_spheres_as_in_liggghts() {
    exact("move_mesh", "in.conveyor", &[], "dump.conveyor", None);
}

#[test]
fn movers_driven_by_variables_match_liggghts_to_the_bit() {
    exact("move_mesh", "in.linvar", &[], "dump.linvar", None);
    exact("move_mesh", "in.rotvar", &[], "dump.rotvar", None);
}

#[test]
fn a_variable_that_cannot_be_evaluated_stops_the_run_at_its_step() {
    let dir = copy_case("liggghts/move_mesh");
    let d = dir.path();
    let script = std::fs::read_to_string(d.join("in.rotvar")).unwrap();
    let bad = script.replace("variable w equal 3*time", "variable w atom x");
    std::fs::write(d.join("in.bad"), bad).unwrap();
    let out = granroast(d, &["-in", "in.bad", "-log", "none"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("fix mv1 move/mesh at step 1:"), "{err}");
}

#[test]
fn vibrating_meshes_match_liggghts_to_the_bit() {
    exact("move_mesh", "in.vib", &[], "dump.vib", None);
}

#[test]
fn a_moving_mesh_and_its_movers_survive_a_restart() {
    let dir = copy_case("liggghts/move_mesh");
    let d = dir.path();
    let script = std::fs::read_to_string(d.join("in.plate")).unwrap();
    let (head, _) = script.split_once("dump d all").unwrap();
    let (start, body) = head.split_once("read_data data.plate\n").unwrap();
    let dump = "dump d all custom 500 dump.end id x y z vx vy vz omegax omegay omegaz\n\
        dump_modify d format \"%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\" sort id\n";
    let whole = format!("{start}read_data data.plate\n{body}run 6000\n{dump}run 6000\n");
    std::fs::write(d.join("in.whole"), whole).unwrap();
    granroast_ok(d, &["-in", "in.whole", "-log", "none", "-screen", "none"]);
    std::fs::rename(d.join("dump.end"), d.join("dump.whole")).unwrap();
    let first = format!("{start}read_data data.plate\n{body}run 6000\nwrite_restart restart.*\n");
    std::fs::write(d.join("in.first"), first).unwrap();
    granroast_ok(d, &["-in", "in.first", "-log", "none", "-screen", "none"]);
    let second = format!("{start}read_restart restart.6000\n{body}{dump}run 6000\n");
    std::fs::write(d.join("in.second"), second).unwrap();
    granroast_ok(d, &["-in", "in.second", "-log", "none", "-screen", "none"]);
    let a = std::fs::read_to_string(d.join("dump.whole")).unwrap();
    let b = std::fs::read_to_string(d.join("dump.end")).unwrap();
    assert!(a.contains("ITEM: TIMESTEP\n12000\n"));
    assert_eq!(a, b, "the split run differs from the one-process run");
}

#[test]
fn a_mesh_defined_again_under_its_id_is_a_new_wall() {
    let dir = copy_case("liggghts/mesh_wall");
    let d = dir.path();
    let script = std::fs::read_to_string(d.join("in.few")).unwrap();
    let (head, _) = script.split_once("dump d all").unwrap();
    // the floor (46 triangles) replaced by the two of seam.stl after 2000 steps: the
    // spheres on the floor's features fall through to the new one
    let more = "unfix floor\nfix floor all mesh/surface file seam.stl type 2 move 0 0 -0.004\n\
        compute zmin all reduce min z\nthermo_style custom step atoms c_zmin\nrun 3000\n";
    std::fs::write(d.join("in.again"), format!("{head}run 2000\n{more}")).unwrap();
    let out = granroast_ok(d, &["-in", "in.again", "-log", "none"]);
    let zmin: f64 = out
        .lines()
        .rev()
        .find_map(|l| {
            let v: Vec<&str> = l.split_whitespace().collect();
            (v.len() == 3 && v[0] == "5000").then(|| v[2].parse().unwrap())
        })
        .unwrap_or_else(|| panic!("{out}"));
    // the spheres rest on the new floor at z = -0.004 (radius 1.5-2 mm above it)
    assert!(
        zmin > -0.004 && zmin < -0.0015,
        "lowest centre {zmin}: {out}"
    );
    // a mover of the old mesh does not move the new one: the run says so
    let moved = format!(
        "{head}fix lift all move/mesh mesh floor linear 0 0 0.01
run 100
{more}"
    );
    std::fs::write(d.join("in.moved"), moved).unwrap();
    let out = granroast(d, &["-in", "in.moved", "-log", "none"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("fix lift move/mesh: mesh floor was defined again after this fix"),
        "{err}"
    );
}

#[test]
fn a_mesh_moved_out_of_the_box_is_reported_once() {
    let dir = copy_case("liggghts/move_mesh");
    let d = dir.path();
    let script = std::fs::read_to_string(d.join("in.plate")).unwrap();
    let (head, _) = script.split_once("dump d all").unwrap();
    // the gate is lifted out through the top of the box (z 0.04) in about 0.08 s
    let up = format!("{head}fix up all move/mesh mesh gate linear 0 0 0.5\nrun 20000\n");
    std::fs::write(d.join("in.up"), up).unwrap();
    let out = granroast_ok(d, &["-in", "in.up", "-log", "none"]);
    let warned = out.matches("WARNING: mesh gate has moved").count();
    assert_eq!(warned, 1, "{out}");
    assert!(out.contains("out of the box by step"), "{out}");
}

/// The thermo rows (all-numeric lines of 5 or more numbers) of a log or of the screen.
fn thermo_rows(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .filter_map(|l| {
            let v: Option<Vec<f64>> = l.split_whitespace().map(|w| w.parse().ok()).collect();
            v.filter(|v| v.len() >= 5)
        })
        .collect()
}

/// Run `script` of `case` and compare its thermo rows with LIGGGHTS's `log`: each column
/// to `tol` relative to its largest magnitude in the log, the columns `exact` to the bit.
fn thermo_like(case: &str, script: &str, vars: &[&str], log: &str, tol: f64, exact: &[usize]) {
    let dir = copy_case(&format!("liggghts/{case}"));
    let mut args = vec!["-in", script, "-log", "none"];
    args.extend_from_slice(vars);
    let ours = thermo_rows(&granroast_ok(dir.path(), &args));
    let theirs = thermo_rows(&std::fs::read_to_string(dir.path().join(log)).unwrap());
    assert_eq!(ours.len(), theirs.len(), "thermo rows");
    for c in 0..theirs[0].len() {
        let scale = theirs
            .iter()
            .map(|r| r[c].abs())
            .fold(0.0, f64::max)
            .max(1e-300);
        for (a, b) in ours.iter().zip(&theirs) {
            let bad = if exact.contains(&c) {
                a[c] != b[c]
            } else {
                (a[c] - b[c]).abs() > tol * scale
            };
            assert!(
                !bad,
                "step {}, column {c}: {} against LIGGGHTS {}",
                b[0], a[c], b[c]
            );
        }
    }
}

#[test]
fn the_force_and_torque_on_a_stressed_mesh_are_liggghts_ones() {
    // six spheres at rest on the floor: their weight, and its torque about (0.02, 0.02, 0)
    thermo_like("mesh_wall", "in.stress", &[], "log.stress", 1e-12, &[0, 1]);
    // the charge of the turning drum, and the reference point turning with the drum
    thermo_like(
        "move_mesh",
        "in.stress_drum",
        &["-var", "skin", "0.001"],
        "log.stress_drum",
        1e-9,
        &[0, 1, 9, 10],
    );
}
