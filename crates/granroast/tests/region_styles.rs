//! The region styles cone, prism, wedge, union, intersect, mesh/tet and `region delete`
//! against LIGGGHTS 3.8.0 (tests/data/liggghts/regions): the atoms `create_atoms region`
//! makes on lattices whose points lie on many region surfaces (ids, types and positions
//! bit-identical), the mesh_tet tutorial and a moved, scaled and rotated mesh, and
//! `fix insert/pack ... all_in yes` into a cone, an intersection and a union (counts as
//! LIGGGHTS; positions are random, so every sphere is checked to lie inside). Then the
//! errors of the styles, each at its word.
mod common;
use common::*;
use std::path::Path;

/// Run `script` in a copy of the regions case with `-threads threads`; compare its
/// `dump.ref` with `reference` to `tol`.
fn matches(script: &str, reference: &str, threads: &str, tol: f64) {
    let dir = copy_case("liggghts/regions");
    let d = dir.path();
    granroast_ok(d, &["-in", script, "-log", "none", "-threads", threads]);
    let worst = compare_dumps(&d.join(reference), &d.join("dump.ref"), tol, None, &[], 0.0);
    assert!(worst <= tol, "{script}: {worst}");
}

#[test]
fn create_atoms_in_each_style_matches_liggghts() {
    matches("in.liggghts", "dump.regions", "1", 0.0);
    matches("in.liggghts", "dump.regions", "2", 0.0);
}

#[test]
fn mesh_tet_tutorial_matches_liggghts() {
    // the dump is written with %g, by LIGGGHTS and by granroast alike
    matches("in.mesh_tet", "dump.mesh_tet", "2", 0.0);
    matches("in.rotated", "dump.rotated", "1", 0.0);
}

/// `(x, y, z, radius)` of the atoms of the last snapshot of `path`, by id.
fn spheres(path: &Path) -> Vec<[f64; 4]> {
    let dump = read_dump(path);
    let snap = dump.values().last().expect("a snapshot");
    let col = |n: &str| snap.cols.iter().position(|c| c == n).expect(n);
    let (x, y, z, r) = (col("x"), col("y"), col("z"), col("radius"));
    snap.rows
        .iter()
        .map(|row| [row[x], row[y], row[z], row[r]])
        .collect()
}

/// Whether the sphere lies in `region cone z 0 0 0.02 0.08 0.05 0.25`.
fn in_hopper(s: &[f64; 4]) -> bool {
    let (d, z, r) = (s[0].hypot(s[1]), s[2], s[3]);
    let (h, dr) = (0.2, 0.06);
    let lateral = (0.02 + (z - 0.05) * dr / h - d) * h / f64::hypot(h, dr);
    z - 0.05 >= r && 0.25 - z >= r && lateral >= r
}

/// Whether the sphere lies in the cylinder `z 0 0 0.09 0.01 0.04` and the prism
/// `-0.09 0.09 -0.05 0.09 0.005 0.045 0.02 0 0`.
fn in_part(s: &[f64; 4]) -> bool {
    let ([x, y, z], r) = ([s[0], s[1], s[2]], s[3]);
    let cylinder = 0.09 - x.hypot(y) >= r && z - 0.01 >= r && 0.04 - z >= r;
    // the x faces of the prism lean by xy = 0.02 over its y height 0.14
    let across = |x0: f64| ((x - x0) * 0.14 - (y + 0.05) * 0.02) / f64::hypot(0.14, 0.02);
    let prism = across(-0.09) >= r && -across(0.09) >= r && y + 0.05 >= r && 0.09 - y >= r;
    cylinder && prism && z - 0.005 >= r && 0.045 - z >= r
}

/// Whether the sphere lies in one of the spheres of `region twin`.
fn in_twin(s: &[f64; 4]) -> bool {
    [[-0.06, 0.05, 0.08], [-0.06, 0.02, 0.08]].iter().any(|c| {
        let d = (s[0] - c[0]).hypot(s[1] - c[1]).hypot(s[2] - c[2]);
        0.03 - d >= s[3]
    })
}

#[test]
fn insert_pack_all_in_fills_each_style_as_liggghts() {
    let dir = copy_case("liggghts/regions");
    let d = dir.path();
    granroast_ok(d, &["-in", "in.hopper", "-log", "none"]);
    let (ours, theirs) = (
        spheres(&d.join("dump.ref")),
        spheres(&d.join("dump.hopper")),
    );
    assert_eq!((ours.len(), theirs.len()), (348, 348));
    // ids 1-300 from ins (hopper), 301-340 from ins2 (part), 341-348 from ins3 (twin)
    for (set, name) in [(&ours, "granroast"), (&theirs, "LIGGGHTS")] {
        for (i, s) in set.iter().enumerate() {
            let inside = match i {
                0..300 => in_hopper(s),
                300..340 => in_part(s),
                _ => in_twin(s) || name == "LIGGGHTS", // LIGGGHTS also fills the seam
            };
            assert!(inside, "{name}: sphere {} at {s:?}", i + 1);
        }
    }
}

/// Run `script` (one word marked) in a fresh folder holding the tutorial's mesh, and
/// the extra files `files` (name, text); what is wrong with the error, if anything.
fn error_with_files(script: &str, files: &[(&str, &str)], msg: &str) -> Option<String> {
    let dir = tempfile::tempdir().expect("temp dir");
    let vtk = data_dir().join("liggghts/regions/test.vtk");
    std::fs::copy(vtk, dir.path().join("test.vtk")).expect("copy mesh");
    std::fs::write(dir.path().join("data.two"), DATA_TWO).expect("write data");
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).expect("write file");
    }
    let (mark, text) = marked("in.x", script);
    std::fs::write(dir.path().join("in.x"), text).expect("write script");
    let out = granroast(
        dir.path(),
        &["-in", "in.x", "-log", "none", "-screen", "none"],
    );
    error_problem(&out, &mark, msg)
}

/// A VTK file whose third point has a bad coordinate (line 7).
const BAD_VTK: &str = "# vtk DataFile Version 2.0\nbad\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n0 0 0\n0.01 zz 0\n0 0.01 0\n0 0 0.01\n";

#[test]
fn region_style_errors_point_at_the_word() {
    let definitions =
        "region a sphere 0 0 0 0.01\nregion b block -0.01 0.01 -0.01 0.01 -0.01 0.01\n";
    let cases = [
        error_case(
            "region c cone z 0 0 0.01 0.02 ⟦INF⟧ 0.01",
            "INF bounds are not supported for a cone",
        ),
        error_case(
            "region c cone z 0 0 0 ⟦0⟧ 0 0.01",
            "cone radlo and radhi cannot both be 0",
        ),
        error_case(
            "region c cone z 0 0 0.01 0.02 0.01 ⟦0.01⟧",
            "cone hi (0.01) must be above cone lo",
        ),
        error_case("region c cone ⟦q⟧", "unknown cone axis 'q'"),
        error_case(
            "region p prism 0 0.01 0 0.01 0 ⟦0⟧ 0 0 0",
            "prism needs zhi > zlo",
        ),
        error_case(
            "region p prism INF INF 0 1 0 1 ⟦0.5⟧ 0 0",
            "a non-zero xy tilt needs a finite xlo or xhi",
        ),
        error_case(
            "region w wedge axis z ⟦centre⟧ 0 0",
            "expected keyword 'center' of region wedge, found 'centre'",
        ),
        error_case(
            "region w wedge axis z center 0 0 radius 0.01 bounds 0 0.01 angle0 0 angle ⟦400⟧",
            "wedge angle (degrees) must be from 5 to 360",
        ),
        error_case("region u union 2 a ⟦zz⟧", "unknown region ID 'zz'"),
        error_case(
            "region u union 2 a b\nregion i intersect 2 u b\nregion ⟦b⟧ delete",
            "cannot delete region b: region u (union) is made of it (delete region u first)",
        ),
        error_case(
            "region u union ⟦1⟧ a",
            "region union needs at least 2 regions",
        ),
        error_case(
            "region u intersect 3 a b ⟦⟧",
            "N is 3 but only 2 region IDs follow",
        ),
        error_case("region u union 2 a b ⟦a⟧", "is N too small?"),
        error_case(
            "region u union 2 a b ⟦rotate⟧ v_t 0 0 0 0 0 1",
            "region keyword 'rotate' is not supported yet",
        ),
        error_case(
            "region ⟦zz⟧ delete",
            "cannot delete region zz: there is no region by that ID",
        ),
        error_case("region a delete ⟦now⟧", "unexpected extra argument 'now'"),
        error_case("region a delete\ngroup g region ⟦a⟧", "unknown region 'a'"),
        error_case(
            "region m mesh/tet file ⟦missing.vtk⟧ scale 1 move 0 0 0 rotate 0 0 0",
            "cannot read mesh/tet file missing.vtk",
        ),
        error_case(
            "region m mesh/tet file test.vtk scale 1 ⟦rotate⟧ 0 0 0",
            "expected keyword 'move' of region mesh/tet",
        ),
    ];
    check_error_cases(definitions, &cases);
}

#[test]
fn bad_vtk_files_name_file_and_line() {
    let head = concat!(settings!(), "read_data data.two\n");
    let script =
        format!("{head}region m mesh/tet file ⟦bad.vtk⟧ scale 1 move 0 0 0 rotate 0 0 0\n");
    let problem = error_with_files(
        &script,
        &[("bad.vtk", BAD_VTK)],
        "bad.vtk:7: expected a point coordinate (a finite number), found 'zz'",
    );
    assert!(problem.is_none(), "{problem:?}");
    let outside =
        format!("{head}region m mesh/tet file ⟦test.vtk⟧ scale 1 move 0 0 0 rotate 0 0 0\n");
    let problem = error_with_files(&outside, &[], "point 1 of test.vtk (0.75 0 0 after move, scale and rotate) lies outside the simulation box");
    assert!(problem.is_none(), "{problem:?}");
    let cells = BAD_VTK.replace("0.01 zz 0", "0.01 0 0") + "CELLS 1 5\n3 0 1 2\nCELL_TYPES 1\n10\n";
    let problem = error_with_files(
        &script,
        &[("bad.vtk", &cells)],
        "bad.vtk:10: CELLS says the cell list has 5 numbers, the 1 cells have 4",
    );
    assert!(problem.is_none(), "{problem:?}");
    let small =
        BAD_VTK.replace("0.01 zz 0", "0.01 0 0") + "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n";
    let lattice = format!(
        "{head}region m mesh/tet file bad.vtk scale 1 move 0 0 0 rotate 0 0 0 units ⟦lattice⟧\n"
    );
    let problem = error_with_files(
        &lattice,
        &[("bad.vtk", &small)],
        "region mesh/tet takes units box only (LIGGGHTS: Lattice scaling not implemented for region mesh/tet, please use 'units box')",
    );
    assert!(problem.is_none(), "{problem:?}");
}

#[test]
fn region_delete_is_refused_while_an_insertion_needs_it() {
    let head = concat!(settings!(), "read_data data.two\nneighbor 0.002 bin\n");
    let script = format!(
        "{head}{MATERIALS_TWO}\nregion ins cone z 0 0 0.01 0.04 -0.04 0.04\n\
         fix pts all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.002\n\
         fix pdd all particledistribution/discrete 32452843 1 pts 1.0\n\
         fix ins all insert/pack seed 67867967 distributiontemplate pdd insert_every once overlapcheck yes all_in yes particles_in_region 5 region ins\n\
         region ⟦ins⟧ delete\n"
    );
    let problem = error_with_files(
        &script,
        &[],
        "cannot delete region ins while fix ins (insert/pack) exists",
    );
    assert!(problem.is_none(), "{problem:?}");
}
