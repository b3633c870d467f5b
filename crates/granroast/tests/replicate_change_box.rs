//! `replicate` and `change_box` against LIGGGHTS 3.8.0 (tests/data/liggghts/replicate, see
//! its README): the settled 75-sphere bed replicated 2 x 2 x 1 with a shift (a fix
//! property/atom copied with it), replicated between runs (the floor contact history
//! copied), the box changed between runs six ways, and the commands' positions, image
//! flags and boxes to the bit with run 0 between them. On one and two threads. And the
//! errors, each at its word.

mod common;
use common::*;
use std::path::Path;

/// Run `script` of the replicate case on `threads` threads; the case folder and stdout.
fn run_case(script: &str, threads: &str) -> (tempfile::TempDir, String) {
    let dir = copy_case("liggghts/replicate");
    let out = granroast_ok(
        dir.path(),
        &["-in", script, "-log", "none", "-threads", threads],
    );
    (dir, out)
}

/// Compare the thermo rows of our screen output with the LIGGGHTS log: the box columns
/// `box_cols` (indices) and the atom count to the bit, the others to `rel`.
fn compare_thermo(dir: &Path, log: &str, ours: &str, ncols: usize, box_cols: &[usize], rel: f64) {
    let want = thermo_rows(&std::fs::read_to_string(dir.join(log)).expect("log"), ncols);
    let got = thermo_rows(ours, ncols);
    assert_eq!(want.len(), got.len(), "thermo rows: {want:?}\n{got:?}");
    assert!(!want.is_empty());
    for (w, g) in want.iter().zip(&got) {
        assert_eq!(w[0], g[0], "step");
        assert_eq!(w[1], g[1], "atoms at step {}", w[0]);
        for c in 2..ncols {
            if box_cols.contains(&c) {
                assert_eq!(w[c], g[c], "box column {c} at step {}", w[0]);
            } else {
                let scale = w[c].abs().max(g[c].abs());
                assert!(
                    (w[c] - g[c]).abs() <= rel * scale,
                    "column {c} at step {}: {} vs {}",
                    w[0],
                    w[c],
                    g[c]
                );
            }
        }
    }
}

#[test]
fn a_replicated_bed_matches_liggghts() {
    let mut dumps = Vec::new();
    for threads in ["1", "2"] {
        let (dir, out) = run_case("in.replicate", threads);
        let (want, got) = (
            dir.path().join("dump.replicate"),
            dir.path().join("dump.ref"),
        );
        // the copies as LIGGGHTS makes them: IDs, positions, image flags, velocities,
        // masses, the property/atom values, to the bit
        compare_dumps(&want, &got, 0.0, Some(0), &[], 0.0);
        // the run on the new box: periodic ghosts sum forces in another order
        compare_dumps(&want, &got, 1e-9, None, &[], 0.0);
        // step, atoms, ke, c_rke, xlo xhi ylo yhi
        compare_thermo(dir.path(), "log.replicate", &out, 8, &[4, 5, 6, 7], 1e-9);
        let first = read_dump(&got).into_values().next().expect("a snapshot");
        assert_eq!(first.rows.len(), 300);
        dumps.push(std::fs::read(&got).expect("dump"));
    }
    assert!(dumps[0] == dumps[1], "1 and 2 threads differ");
}

#[test]
fn replicating_between_runs_copies_the_floor_contact_history() {
    let mut dumps = Vec::new();
    for threads in ["1", "2"] {
        let (dir, out) = run_case("in.wallhist", threads);
        let (want, got) = (
            dir.path().join("dump.wallhist"),
            dir.path().join("dump.ref"),
        );
        compare_dumps(&want, &got, 1e-9, None, &[], 0.0);
        // step, atoms, ke, xlo, xhi
        compare_thermo(dir.path(), "log.wallhist", &out, 5, &[3, 4], 1e-9);
        dumps.push(std::fs::read(&got).expect("dump"));
    }
    assert!(dumps[0] == dumps[1], "1 and 2 threads differ");
}

#[test]
fn runs_between_box_changes_match_liggghts() {
    let mut dumps = Vec::new();
    for threads in ["1", "2"] {
        let (dir, out) = run_case("in.change_box", threads);
        let (want, got) = (
            dir.path().join("dump.change_box"),
            dir.path().join("dump.ref"),
        );
        compare_dumps(&want, &got, 1e-9, None, &[], 0.0);
        // step, atoms (particles lost beyond a moved fixed face), ke, the box
        compare_thermo(
            dir.path(),
            "log.change_box",
            &out,
            9,
            &[3, 4, 5, 6, 7, 8],
            1e-9,
        );
        dumps.push(std::fs::read(&got).expect("dump"));
    }
    assert!(dumps[0] == dumps[1], "1 and 2 threads differ");
}

#[test]
fn box_changes_move_particles_and_faces_as_liggghts_to_the_bit() {
    for threads in ["1", "2"] {
        let (dir, out) = run_case("in.remap0", threads);
        let (want, got) = (dir.path().join("dump.remap0"), dir.path().join("dump.ref"));
        compare_dumps(&want, &got, 0.0, None, &[], 0.0);
        assert_eq!(read_dump(&got).len(), 7);
        // step, atoms, the box
        compare_thermo(dir.path(), "log.remap0", &out, 8, &[2, 3, 4, 5, 6, 7], 0.0);
        assert!(
            out.contains("WARNING: Replicating in a non-periodic dimension"),
            "{out}"
        );
    }
}

#[test]
fn ortho_and_force_leave_the_box_as_it_is() {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("data.two"), DATA_TWO).expect("data");
    let script = format!(
        "{TWO_SPHERES}{MATERIALS_TWO}\nchange_box all ortho force\n\
         change_box all force set remap\nthermo_style custom step xlo xhi ylo yhi zlo zhi\n\
         thermo_modify format float %.17g\nrun 0\n"
    );
    std::fs::write(dir.path().join("in.x"), script).expect("script");
    let out = granroast_ok(dir.path(), &["-in", "in.x", "-log", "none"]);
    let rows = thermo_rows(&out, 7);
    assert_eq!(rows, vec![vec![0.0, -0.05, 0.05, -0.05, 0.05, -0.05, 0.05]]);
}

/// `units lattice`: `final` and `delta` values in lattice spacings, `scale` a factor; the
/// box LIGGGHTS 3.8.0 gives (measured with this script).
#[test]
fn lattice_units_scale_final_and_delta() {
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::write(dir.path().join("data.two"), DATA_TWO).expect("data");
    let script = "atom_style granular\natom_modify map array\nboundary f p f\nnewton off\n\
         communicate single vel yes\nunits si\nread_data data.two\n\
         lattice sc 0.002 spacing 1 2 3\n\
         change_box all x final 0 13 y delta -1 1 z scale 2 units lattice\n\
         thermo_style custom step xlo xhi ylo yhi zlo zhi\n\
         thermo_modify format float %.17g\nrun 0\n";
    std::fs::write(dir.path().join("in.x"), script).expect("script");
    let out = granroast_ok(dir.path(), &["-in", "in.x", "-log", "none"]);
    let liggghts = "0 0 0.026000000000000002 -0.054000000000000006 0.054000000000000006 -0.10000000000000001 0.10000000000000001";
    assert!(
        out.lines()
            .any(|l| l.split_whitespace().eq(liggghts.split_whitespace())),
        "{out}"
    );
}

const CASES: &[ErrorCase] = &[
    // replicate
    error_case(
        "replicate ⟦0⟧ 1 1 offset 0.1 0.1 0.1",
        "replication count nx must be positive, found 0",
    ),
    error_case(
        "replicate 2 ⟦-1⟧ 1 offset 0.1 0.1 0.1",
        "replication count ny must not be negative, found -1",
    ),
    error_case(
        "replicate 2 1 ⟦1.5⟧ offset 0.1 0.1 0.1",
        "expected an integer for replication count nz, found '1.5'",
    ),
    error_case(
        "replicate 2 2 1 ⟦⟧",
        "missing argument: expected the keyword offset and the distances ox oy oz between copies (LIGGGHTS 3.8.0 requires them; the box lengths are 0.1 0.1 0.1)",
    ),
    error_case(
        "replicate 2 2 1 ⟦offse⟧ 0.1 0.1 0.1",
        "expected the keyword offset and the distances ox oy oz between copies",
    ),
    error_case(
        "replicate 2 2 1 offset 0.1 0.1 ⟦⟧",
        "missing argument: expected z offset oz (a number)",
    ),
    error_case(
        "replicate 2 2 1 offset 0.1 ⟦a⟧ 0.1",
        "expected a number for y offset oy, found 'a'",
    ),
    error_case(
        "replicate 2 2 1 offset 0.1 0.1 0.1 ⟦shif⟧ 0 0 0",
        "unknown replicate keyword 'shif': expected one of shift",
    ),
    error_case(
        "replicate 2 2 1 offset 0.1 0.1 0.1 shift 0 0 ⟦⟧",
        "missing argument: expected z shift sz (a number)",
    ),
    error_case(
        "replicate 2 2 1 offset 0.1 0.1 0.1 shift 0 0 0 ⟦x⟧",
        "unexpected extra argument 'x'",
    ),
    error_case(
        "run 500\n⟦replicate⟧ 2 1 1 offset 0.1 0 0",
        "replicate while 1 pair contact(s) hold tangential history is not supported yet by granroast",
    ),
    error_case(
        "create_atoms 1 single 0.03 0.03 0.03\ngroup two id 2\ndelete_atoms group two compress no\n⟦replicate⟧ 2 1 1 offset 0.1 0 0",
        "replicate would give two particles the ID 3: LIGGGHTS numbers copy b of the 2 particles tag + b*2",
    ),
    // change_box
    error_case(
        "change_box ⟦nogroup⟧ x final 0 1",
        "unknown group 'nogroup'",
    ),
    error_case("change_box all ⟦⟧", "change_box needs a parameter: x, y, z, boundary, ortho, set or remap"),
    error_case("change_box all force ⟦⟧", "change_box needs a parameter"),
    error_case(
        "change_box all ⟦w⟧ final 0 1",
        "unknown change_box parameter 'w': expected one of x, y, z, xy, xz, yz, boundary, ortho, triclinic, set, remap, force, units",
    ),
    error_case(
        "change_box all ⟦triclinic⟧",
        "change_box triclinic: triclinic boxes are not supported by granroast",
    ),
    error_case(
        "change_box all ⟦xy⟧ final 0.01",
        "change_box xy: tilt factors need a triclinic box, which granroast does not support",
    ),
    error_case(
        "change_box all x ⟦fin⟧ 0 1",
        "unknown change_box x style 'fin': expected one of final, delta, scale, volume",
    ),
    error_case(
        "change_box all x final 0.1 ⟦⟧",
        "missing argument: expected xhi (a number)",
    ),
    error_case(
        "change_box all z scale ⟦big⟧",
        "expected a number for scale factor, found 'big'",
    ),
    error_case(
        "change_box all ⟦y⟧ volume",
        "change_box y volume used incorrectly: it must follow an x, y or z change",
    ),
    error_case(
        "change_box all boundary p p p ⟦y⟧ volume",
        "change_box y volume used incorrectly: it must follow an x, y or z change",
    ),
    error_case(
        "change_box all x scale 1.1 ⟦x⟧ volume",
        "change_box x volume used incorrectly: it follows a change of x itself",
    ),
    error_case(
        "change_box all x scale 1.1 y volume z volume ⟦y⟧ volume",
        "a change may be followed by at most two volume parameters",
    ),
    error_case(
        "change_box all ⟦x⟧ final 0.05 -0.05",
        "this change leaves the box with xlo = 0.05 and xhi = -0.05: the box must have xlo < xhi",
    ),
    error_case(
        "change_box all ⟦y⟧ scale -1",
        "this change leaves the box with ylo = 0.05 and yhi = -0.05",
    ),
    error_case(
        "change_box all boundary p ⟦pf⟧ f",
        "boundary 'pf': a periodic dimension must be periodic on both sides",
    ),
    error_case(
        "change_box all boundary p p ⟦q⟧",
        "bad boundary 'q' for z: expected p, f, s or m",
    ),
    error_case(
        "change_box all boundary p p ⟦⟧",
        "missing argument: expected boundary style for z",
    ),
    error_case(
        "change_box all x scale 1.1 units box ⟦remap⟧",
        "change_box: 'remap' after units: only units may follow the first units keyword",
    ),
    error_case(
        "change_box all x scale 1.1 units ⟦cm⟧",
        "unknown units 'cm': expected one of box, lattice",
    ),
    error_case(
        "dump d all custom 10 dump.x id\nchange_box all ⟦ortho⟧",
        "change_box ortho while a dump is defined: LIGGGHTS 3.8.0 refuses it",
    ),
];

#[test]
fn errors_point_at_the_word() {
    check_error_cases("", CASES);
}

#[test]
fn commands_before_the_box_are_errors() {
    for (cmd, rest) in [
        ("replicate", " 2 2 1 offset 1 1 1"),
        ("change_box", " all x final 0 1"),
    ] {
        let script = format!("{}⟦{cmd}⟧{rest}\n", settings!());
        if let Some(what) = marked_error(
            &script,
            &format!("{cmd} before the simulation box exists: use create_box or read_data first"),
        ) {
            panic!("{cmd}: {what}");
        }
    }
}

/// A shrink-wrapped `m` face keeps the minimum of the box as the last size change left it:
/// `change_box ... remap` (or `set`) does not take the box again (LIGGGHTS 3.8.0 on these
/// lines: zhi 0.004; with `ortho` or a resize instead of the remap it is taken again).
#[test]
fn remap_alone_keeps_the_minimum_of_an_m_face() {
    let dir = copy_case("liggghts/replicate");
    let d = dir.path();
    let script = "atom_style granular\natom_modify map array sort 0 0.0\nboundary p p m\nnewton off\ncommunicate single vel yes\nunits si\nread_data data.bed75\nchange_box all z final 0 0.004\nchange_box all remap\ndisplace_atoms all move 0 0 -0.003\nthermo_style custom step atoms zlo zhi\nthermo_modify format float %.16g\nrun 0\n";
    std::fs::write(d.join("in.x"), script).expect("write");
    let out = granroast_ok(d, &["-in", "in.x", "-log", "none"]);
    let rows = thermo_blocks(&out);
    assert_eq!(rows[0][0][3], 0.004, "{out}");
    std::fs::write(
        d.join("in.y"),
        script.replace("change_box all remap", "change_box all ortho"),
    )
    .expect("write");
    let out = granroast_ok(d, &["-in", "in.y", "-log", "none"]);
    assert!(thermo_blocks(&out)[0][0][3] > 0.005, "{out}");
}
