//! fix mesh/surface and dump mesh/stl against LIGGGHTS 3.8.0 (tests/data/liggghts/mesh_surface),
//! and the errors of bad meshes and bad keywords, each at its word.

mod common;

use common::{
    check_all_at_once, copy_case, data_dir, error_problem, granroast, granroast_ok, marked,
};

/// Run the case's script and compare each STL dump with LIGGGHTS's text (LIGGGHTS prints
/// `%g`: the texts must be identical, signed zeros and round-off residues like
/// `-2.22045e-16` included).
#[test]
fn dumps_match_liggghts() {
    let dir = copy_case("liggghts/mesh_surface");
    for f in ["all0.stl", "cyl0.stl"] {
        std::fs::remove_file(dir.path().join(f)).unwrap();
    }
    let out = granroast_ok(dir.path(), &["-in", "in.liggghts", "-log", "none"]);
    assert!(!out.contains("WARNING"), "{out}");
    let reference = data_dir().join("liggghts/mesh_surface");
    for f in ["all0.stl", "cyl0.stl"] {
        let mine = std::fs::read_to_string(dir.path().join(f)).unwrap();
        let theirs = std::fs::read_to_string(reference.join(f)).unwrap();
        assert_eq!(mine.lines().count(), theirs.lines().count(), "{f}");
        for (k, (a, b)) in mine.lines().zip(theirs.lines()).enumerate() {
            assert_eq!(a, b, "{f}:{}", k + 1);
        }
        assert_eq!(mine, theirs, "{f}");
    }
}

/// A run's step counter goes into the file name; a mesh never moves, so every snapshot is
/// the same.
#[test]
fn one_file_per_snapshot() {
    let dir = copy_case("liggghts/mesh_surface");
    let script = std::fs::read_to_string(dir.path().join("in.liggghts"))
        .unwrap()
        .replace(
            "dump d1 all mesh/stl 1 all*.stl",
            "dump d1 all mesh/stl 2 out/all*.stl",
        )
        .replace("run 0", "fix nve all nve/sphere\nrun 4");
    std::fs::write(dir.path().join("in.x"), script).unwrap();
    granroast_ok(dir.path(), &["-in", "in.x", "-log", "none"]);
    let reference =
        std::fs::read_to_string(data_dir().join("liggghts/mesh_surface/all0.stl")).unwrap();
    for step in [0, 2, 4] {
        let f = dir.path().join(format!("out/all{step}.stl"));
        assert_eq!(
            std::fs::read_to_string(&f).unwrap(),
            reference,
            "{}",
            f.display()
        );
    }
    assert!(!dir.path().join("out/all1.stl").exists());
}

/// The settings and box of the error cases, with `box.stl` of the case folder.
const PRE: &str = concat!(
    common::settings!(),
    "read_data data.one\nneighbor 0.2 bin\nneigh_modify delay 0"
);

/// An ASCII STL with one facet whose line 5 is `line5`.
fn one_facet(line5: &str) -> String {
    format!("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n{line5}\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n")
}

struct Case {
    script: &'static str,
    msg: &'static str,
}

const CASES: &[Case] = &[
    Case { script: "fix m all mesh/surface file ⟦nothere.stl⟧ type 1", msg: "cannot open mesh file nothere.stl:" },
    Case { script: "fix m all mesh/surface file ⟦bad.stl⟧ type 1", msg: "bad.stl:5: expected three numbers after 'vertex', found 2 ('1 0')" },
    Case { script: "fix m all mesh/surface file ⟦badnum.stl⟧ type 1", msg: "badnum.stl:5: expected a number after 'vertex', found 'abc'" },
    Case { script: "fix m all mesh/surface file ⟦empty.stl⟧ type 1", msg: "mesh file empty.stl is empty: expected an ASCII or binary STL file" },
    Case { script: "fix m all mesh/surface file ⟦none.stl⟧ type 1", msg: "mesh file none.stl holds no triangles" },
    Case { script: "fix m all mesh/surface file ⟦short.stl⟧ type 1", msg: "binary STL file short.stl says it holds 2 triangles (184 bytes), but it has 134 bytes" },
    Case { script: "fix m all mesh/surface file ⟦dup.stl⟧ type 1", msg: "the triangles at dup.stl:16 and dup.stl:2 are duplicates: remove one, or give heal auto_remove_duplicates" },
    Case { script: "fix m all mesh/surface file ⟦box.stl⟧ type 1 move 2.5 0 0", msg: "6 triangle(s) have their centre outside the box" },
    Case { script: "fix m all mesh/surface/planar file ⟦box.stl⟧ type 1", msg: "is not planar (mesh/surface/planar): the neighbouring triangles at box.stl:2 and box.stl:51" },
    Case { script: "fix m all mesh/surface file box.stl type 1 ⟦foo⟧ 3", msg: "unknown fix mesh/surface keyword 'foo': expected one of type precision heal verbose scale move rotate temperature curvature curvature_tolerant" },
    Case { script: "fix m all mesh/surface file box.stl type 1 surface_vel 1 0 0 ⟦surface_ang_vel⟧ origin 0 0 0 axis 0 0 1 omega 1", msg: "surface_ang_vel after surface_vel: a mesh has one surface velocity (surface_vel or surface_ang_vel), as in LIGGGHTS" },
    Case { script: "fix m all mesh/surface file box.stl type 1 surface_vel ⟦v_belt⟧ 0 0", msg: "a variable (v_belt) as a fix mesh/surface surface velocity is not supported yet by granroast: give a number" },
    Case { script: "fix m all mesh/surface file box.stl type 1 surface_ang_vel origin 0 0 0 axis ⟦0⟧ 0 0 omega 1", msg: "the surface_ang_vel axis must not be the zero vector" },
    Case { script: "fix m all mesh/surface file box.stl type 1 surface_ang_vel origin 0 0 0 axis 0 0 1 ⟦speed⟧ 1", msg: "expected 'omega W' (angular velocity, rad/time) after the axis, found 'speed'" },
    Case { script: "fix m all mesh/surface file box.stl type 1 surface_vel 1 0 0\nfix mv all move/mesh mesh ⟦m⟧ linear 1 0 0", msg: "mesh m has a surface velocity (surface_vel or surface_ang_vel): it cannot also be moved, as in LIGGGHTS" },
    Case { script: "fix m all mesh/surface file box.stl type 1 curvature 10 ⟦move⟧ 1 0 0", msg: "move must come before curvature: LIGGGHTS reads the keywords of fix mesh/surface in the order" },
    Case { script: "fix m all mesh/surface file box.stl ⟦scale⟧ 2 type 1", msg: "expected keyword 'type' (the wall's material) before scale" },
    Case { script: "fix m all mesh/surface file box.stl ⟦⟧", msg: "missing argument: expected keyword 'type'" },
    Case { script: "fix m all mesh/surface file box.stl type ⟦3⟧", msg: "wall atom type 3 does not exist: the box has 1 atom types" },
    Case { script: "fix m all mesh/surface file box.stl type 1 rotate axis ⟦0⟧ 0 0 angle 30", msg: "the rotation axis must not be the zero vector" },
    Case { script: "fix m all mesh/surface file box.stl type 1 rotate ⟦0⟧ 0 1 angle 30", msg: "expected 'axis' after rotate, found '0'" },
    Case { script: "fix m all mesh/surface file box.stl type 1 scale ⟦0⟧", msg: "scale factor must be non-zero" },
    Case { script: "fix m all mesh/surface file box.stl type 1 curvature ⟦95⟧", msg: "curvature (degrees) must be between 0 and 60 (exclusive), as in LIGGGHTS" },
    Case { script: "fix m all mesh/surface ⟦fix⟧ e type 1", msg: "fix mesh/surface fix ID (a mesh made by extrude_planar) is not supported yet" },
    Case { script: "fix m all mesh/surface file box.stl type 1\ndump d all mesh/stl 1 ⟦m.stl⟧", msg: "the file name needs a * for the step (e.g. mesh*.stl), as LIGGGHTS requires" },
    Case { script: "fix m all mesh/surface file box.stl type 1\ndump d all mesh/stl 1 m*.stl ⟦n⟧", msg: "unknown fix ID 'n': dump mesh/stl takes fix mesh/surface IDs" },
    Case { script: "fix m all mesh/surface file box.stl type 1\nfix n all nve/sphere\ndump d all mesh/stl 1 m*.stl ⟦n⟧", msg: "fix n is a nve/sphere fix, not a mesh" },
];

/// The case folder with the bad meshes of the error cases added, and one atom type.
fn error_dir() -> tempfile::TempDir {
    let dir = copy_case("liggghts/mesh_surface");
    let p = |f: &str| dir.path().join(f);
    let data = std::fs::read_to_string(p("data.one"))
        .unwrap()
        .replace("2 atom types", "1 atom types");
    std::fs::write(p("data.one"), data).unwrap();
    std::fs::write(p("bad.stl"), one_facet("vertex 1 0")).unwrap();
    std::fs::write(p("badnum.stl"), one_facet("vertex 1 0 abc")).unwrap();
    std::fs::write(p("empty.stl"), "").unwrap();
    std::fs::write(p("none.stl"), "solid x\nendsolid x\n").unwrap();
    let mut short = vec![b' '; 80];
    short.extend(2u32.to_le_bytes());
    short.extend([0u8; 50]);
    std::fs::write(p("short.stl"), short).unwrap();
    let square = std::fs::read_to_string(p("square.stl")).unwrap();
    let facet: Vec<&str> = square.lines().collect();
    let dup = format!("{}\n{}\n", facet[..15].join("\n"), facet[1..].join("\n"));
    std::fs::write(p("dup.stl"), dup).unwrap();
    dir
}

#[test]
fn bad_meshes_and_keywords_name_their_word() {
    check_all_at_once(CASES, |c| {
        let dir = error_dir();
        let (m, text) = marked("in.x", &format!("{PRE}\n{}\n", c.script));
        std::fs::write(dir.path().join("in.x"), text).unwrap();
        let out = granroast(
            dir.path(),
            &["-in", "in.x", "-log", "none", "-screen", "none"],
        );
        error_problem(&out, &m, c.msg).map(|p| format!("{}: {p}", c.script))
    });
}

/// Dropped triangles, healed duplicates and repeated keywords are warnings.
#[test]
fn warnings() {
    let dir = error_dir();
    let p = |f: &str| dir.path().join(f);
    let square = std::fs::read_to_string(p("square.stl")).unwrap();
    let lines: Vec<&str> = square.lines().collect();
    let degenerate = format!(
        "{}\nfacet normal 0 0 1\nouter loop\nvertex 2 2 0\nvertex 2 2 0\nvertex 2.5 2 0\nendloop\nendfacet\n{}\n",
        lines[..15].join("\n"),
        lines[15]
    );
    std::fs::write(p("degenerate.stl"), degenerate).unwrap();
    let script = format!(
        "{PRE}\nfix a all mesh/surface file degenerate.stl type 1\nfix b all mesh/surface file dup.stl type 1 heal auto_remove_duplicates precision 1e-6 precision 1e-7\ndump d all mesh/stl 1 m*.stl b\nrun 0\n"
    );
    std::fs::write(p("in.x"), script).unwrap();
    let out = granroast_ok(dir.path(), &["-in", "in.x", "-log", "none"]);
    assert!(out.contains("fix a (mesh/surface): 1 triangle(s) of degenerate.stl have two equal nodes (within precision 1e-8) and are left out, as LIGGGHTS does silently: degenerate.stl:16"), "{out}");
    assert!(out.contains("heal auto_remove_duplicates left out 2 duplicate triangle(s): dup.stl:16 (same as line 2), dup.stl:23 (same as line 9)"), "{out}");
    assert!(out.contains("precision is given twice"), "{out}");
    let written = std::fs::read_to_string(p("m0.stl")).unwrap();
    assert_eq!(written.matches("facet normal").count(), 2);
}
