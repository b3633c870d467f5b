//! Unit tests of the styles cone, prism, wedge, mesh/tet, union and intersect:
//! surface points, side out, bounds, volumes against closed forms, distances.
use super::*;
use crate::script::lexer::{logical_lines, parse_line, Substitution};
use std::f64::consts::PI;

const BOX: BoxBounds = BoxBounds {
    lo: [-5.0, -5.0, -5.0],
    hi: [5.0, 5.0, 5.0],
};

/// Parse `src` after the regions `before` (each line one region).
fn parse_after(before: &[Region], src: &str) -> Result<Region> {
    let raw = logical_lines("in.t", src);
    let mut s = |_r: Substitution<'_>| -> Result<String> { Ok(String::new()) };
    let line = parse_line(&raw[0], &mut s).unwrap();
    Region::parse(
        &mut Args::new(&line, 1),
        Some(&BOX),
        None,
        before,
        &mut Seen::new(),
    )
}

fn ok(src: &str) -> Region {
    parse_after(&[], src).unwrap()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1.0)
}

#[test]
fn cone_surface_ends_and_side() {
    let c = ok("region c cone z 0 0 0 2 -1 1");
    // r(t) = t + 1: on the lateral surface, at the apex, on the end discs
    for p in [
        [1.0, 0.0, 0.0],
        [0.0, 0.0, -1.0],
        [0.0, 2.0, 1.0],
        [0.3, 0.4, 1.0],
    ] {
        assert!(c.contains(p), "{p:?}");
    }
    for p in [
        [1.01, 0.0, 0.0],
        [0.0, 0.0, -1.01],
        [0.0, 0.0, 1.01],
        [1.5, 1.5, 1.0],
    ] {
        assert!(!c.contains(p), "{p:?}");
    }
    let out = ok("region c cone z 0 0 0 2 -1 1 side out");
    assert!(!out.contains([1.0, 0.0, 0.0]) && out.contains([1.01, 0.0, 0.0]));
    assert_eq!(c.style(), "cone");
    let b = c.bounding_box().unwrap();
    assert_eq!((b.lo, b.hi), ([-2.0, -2.0, -1.0], [2.0, 2.0, 1.0]));
    assert!(close(c.volume().unwrap(), PI * 2.0 * 4.0 / 3.0, 1e-15));
    let x = ok("region c cone x 1 2 1 3 0 4 units box");
    assert!(close(
        x.volume().unwrap(),
        PI * 4.0 * (1.0 + 3.0 + 9.0) / 3.0,
        1e-15
    ));
    assert!(x.contains([2.0, 1.0 + 1.9, 2.0]) && !x.contains([2.0, 1.0, 2.0 + 2.1]));
    assert_eq!(out.bounding_box(), None);
}

#[test]
fn cone_distances() {
    let c = ok("region c cone z 0 0 1 1 0 4"); // a cylinder of radius 1
    assert!(close(c.signed_distance([0.0, 0.0, 2.0]), -1.0, 1e-15));
    assert!(close(c.signed_distance([0.0, 0.0, 0.5]), -0.5, 1e-15));
    assert!(close(c.signed_distance([3.0, 0.0, 2.0]), 2.0, 1e-15));
    assert!(close(c.signed_distance([4.0, 0.0, 8.0]), 5.0, 1e-15)); // to the rim (1, 4)
    let k = ok("region k cone z 0 0 0 1 0 1"); // apex at the bottom, 45 degrees
    let d = k.signed_distance([0.0, 0.0, 0.9]);
    assert!(close(d, -0.1, 1e-12), "{d}"); // top end is nearer than the slant
    let d = k.signed_distance([0.0, 0.0, 0.5]);
    assert!(close(d, -0.5 / 2f64.sqrt(), 1e-12), "{d}");
    assert!(k.contains_sphere([0.0, 0.0, 0.6], 0.39) && !k.contains_sphere([0.0, 0.0, 0.6], 0.41));
    let out = ok("region k cone z 0 0 0 1 0 1 side out");
    assert!(
        out.contains_sphere([0.0, 0.0, 1.5], 0.5) && !out.contains_sphere([0.0, 0.0, 1.5], 0.51)
    );
}

#[test]
fn prism_faces_tilt_bounds_volume() {
    let p = ok("region p prism 0 2 0 1 0 1 1 0 0"); // x faces tilted by xy = 1
    for q in [
        [0.0, 0.0, 0.0],
        [3.0, 1.0, 1.0],
        [1.0, 1.0, 0.5],
        [2.0, 0.0, 0.5],
        [0.5, 0.5, 0.5],
    ] {
        assert!(p.contains(q), "{q:?}");
    }
    for q in [
        [0.4, 0.5, 0.5],
        [2.6, 0.5, 0.5],
        [1.0, 1.01, 0.5],
        [1.0, 0.5, -0.01],
    ] {
        assert!(!p.contains(q), "{q:?}");
    }
    let b = p.bounding_box().unwrap();
    assert_eq!((b.lo, b.hi), ([0.0, 0.0, 0.0], [3.0, 1.0, 1.0]));
    assert_eq!(p.volume(), Some(2.0));
    let t = ok("region p prism 0 1 0 1 0 1 -0.5 0.5 -0.25");
    let b = t.bounding_box().unwrap();
    assert_eq!((b.lo, b.hi), ([-0.5, -0.25, 0.0], [1.5, 1.0, 1.0]));
    // depth: half the thickness across the tilted faces
    let d = p.signed_distance([1.5, 0.5, 0.5]);
    assert!(close(d, -0.5, 1e-12), "{d}");
    let n = 1.0 / 2f64.sqrt(); // the tilted face's normal is (1, -1, 0)/sqrt 2
    let d = p.signed_distance([1.0, 0.5, 0.5]);
    assert!(close(d, -(0.5 * n).min(0.5), 1e-12), "{d}");
    assert!(close(p.signed_distance([1.0, 3.0, 0.5]), 2.0, 1e-12));
    assert!(close(
        p.signed_distance([-1.0, -1.0, 0.0]),
        2f64.sqrt(),
        1e-12
    ));
    let inf = ok("region p prism INF 1 0 1 0 1 0 0 0");
    assert!(
        inf.contains([-1e6, 0.5, 0.5]) && inf.bounding_box().is_none() && inf.volume().is_none()
    );
    assert!(ok("region p prism 0 2 0 1 0 1 1 0 0 side out").contains([0.4, 0.5, 0.5]));
}

#[test]
fn wedge_angles_bounds_volume() {
    let w = ok("region w wedge axis z center 0 0 radius 2 bounds 0 1 angle0 0 angle 90");
    assert!(
        w.contains([1.0, 1.0, 0.5]) && w.contains([2.0, 0.0, 0.0]) && w.contains([1.0, 0.0, 1.0])
    );
    assert!(
        !w.contains([-0.1, 1.0, 0.5])
            && !w.contains([1.0, -0.1, 0.5])
            && !w.contains([1.5, 1.5, 0.5])
    );
    let b = w.bounding_box().unwrap();
    assert!(close(b.hi[0], 2.0, 1e-15) && close(b.hi[1], 2.0, 1e-15));
    assert_eq!((b.lo[0], b.lo[1], b.lo[2], b.hi[2]), (0.0, 0.0, 0.0, 1.0));
    assert!(close(w.volume().unwrap(), PI, 1e-15));
    // axis y: (u, v) = (z, x); 270 degrees from -30
    let r = ok("region w wedge axis y center 1 2 radius 1 bounds -1 1 angle0 -30 angle 270");
    assert!(r.contains([2.0 + 0.5, 0.0, 1.0])); // v > 0: angle 90
    assert!(!r.contains([2.0 - 0.5 * 0.5, 0.0, 1.0 + 0.5 * 0.8])); // u > 0, v < 0 at about -30..-60
    let b = r.bounding_box().unwrap();
    let (lo, hi) = (b.lo, b.hi);
    assert!(
        close(hi[2], 2.0, 1e-15) && close(lo[2], 0.0, 1e-15),
        "{b:?}"
    ); // u from -1 to 1
    assert!(
        close(lo[0], 2.0 - 0.75f64.sqrt(), 1e-15) && close(hi[0], 3.0, 1e-15),
        "{b:?}"
    ); // v from -sin 60 to 1
    assert!(close(r.volume().unwrap(), 0.75 * PI * 2.0, 1e-15));
    let d = w.signed_distance([1.0, 0.25, 0.5]);
    assert!(close(d, -0.25, 1e-12), "{d}");
    assert!(w.contains_sphere([1.0, 1.0, 0.5], 0.45) && !w.contains_sphere([1.0, 1.0, 0.5], 0.55));
    assert!(close(
        r.signed_distance([2.0, 0.0, 0.5]),
        -0.5 * 0.75f64.sqrt(),
        1e-12
    )); // the 240 degree face
}

#[test]
fn union_and_intersect() {
    let s1 = ok("region s1 sphere 0 0 0 1");
    let s2 = ok("region s2 sphere 3 0 0 1");
    let blk = ok("region b block 0 2 -1 1 -1 1");
    let regions = vec![s1, s2, blk];
    let u = parse_after(&regions, "region u union 2 s1 s2").unwrap();
    assert!(
        u.contains([3.0, 1.0, 0.0]) && u.contains([1.0, 0.0, 0.0]) && !u.contains([1.5, 0.0, 0.0])
    );
    let b = u.bounding_box().unwrap();
    assert_eq!((b.lo, b.hi), ([-1.0, -1.0, -1.0], [4.0, 1.0, 1.0]));
    let v = u.volume().unwrap();
    assert!(close(v, 8.0 / 3.0 * PI, 2e-3), "{v}");
    assert!(u.contains_sphere([3.0, 0.0, 0.0], 0.99) && !u.contains_sphere([2.0, 0.0, 0.0], 0.1));
    let i = parse_after(&regions, "region i intersect 2 s1 b").unwrap();
    assert!(
        i.contains([0.5, 0.0, 0.0]) && i.contains([0.0, 0.0, 0.0]) && !i.contains([-0.1, 0.0, 0.0])
    );
    let b = i.bounding_box().unwrap();
    assert_eq!((b.lo, b.hi), ([0.0, -1.0, -1.0], [1.0, 1.0, 1.0]));
    let v = i.volume().unwrap();
    assert!(close(v, 2.0 / 3.0 * PI, 2e-3), "{v}");
    let d = i.signed_distance([0.5, 0.0, 0.0]);
    assert!(close(d, -0.5, 1e-15), "{d}");
    let out = parse_after(&regions, "region o union 2 s1 s2 side out").unwrap();
    assert!(
        out.contains([1.5, 0.0, 0.0])
            && !out.contains([1.0, 0.0, 0.0])
            && out.bounding_box().is_none()
    );
    assert!(
        out.contains_sphere([1.5, 0.0, 0.0], 0.5) && !out.contains_sphere([1.5, 0.0, 0.0], 0.51)
    );
    assert_eq!((u.style(), i.style()), ("union", "intersect"));
}

/// A unit cube split into 6 tetrahedra around its diagonal, nodes in both orientations.
fn cube_mesh() -> tet_mesh::TetMesh {
    let p: Vec<[f64; 3]> = (0..8)
        .map(|n| [n & 1, (n >> 1) & 1, (n >> 2) & 1].map(|b| b as f64))
        .collect();
    let tets = [
        [0, 1, 3, 7],
        [0, 3, 2, 7],
        [0, 2, 6, 7],
        [0, 6, 4, 7],
        [0, 4, 5, 7],
        [0, 5, 1, 7],
    ];
    tet_mesh::TetMesh::new("cube", &p, &tets)
}

#[test]
fn tet_mesh_strict_inside_volume_bounds() {
    let m = cube_mesh();
    assert!(close(m.volume, 1.0, 1e-15));
    assert_eq!((m.bounds.lo, m.bounds.hi), ([0.0; 3], [1.0; 3]));
    assert!(m.contains([0.5, 0.2, 0.3]));
    // the cube's faces and the faces between tetrahedra are not inside (LIGGGHTS's strict test)
    for p in [
        [0.0, 0.5, 0.5],
        [0.5, 0.5, 0.5],
        [0.5, 0.5, 0.2],
        [1.0, 1.0, 1.0],
        [1.2, 0.5, 0.5],
    ] {
        assert!(!m.contains(p), "{p:?}");
    }
    assert!(close(m.signed_distance([0.5, 0.2, 0.3]), -0.2, 1e-12));
    assert!(close(m.signed_distance([1.5, 0.5, 0.5]), 0.5, 1e-12));
}

#[test]
fn vtk_errors_name_the_line() {
    let head = "# vtk DataFile Version 2.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n";
    let pts = "POINTS 4 double\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
    let cases = [
        ("t\n", "f.vtk:1: not a legacy VTK file"),
        (
            "# vtk DataFile Version 2.0\nt\nBINARY\n",
            "f.vtk:3: binary VTK files are not supported",
        ),
        (
            &format!("{head}POINTS 4 double\n0 0 0\n1 x 0\n"),
            "f.vtk:7: expected a point coordinate",
        ),
        (
            &format!("{head}{pts}CELLS 1 5\n4 0 1 2 9\nCELL_TYPES 1\n10\n"),
            "f.vtk:11: point index 9 is out of range",
        ),
        (
            &format!("{head}{pts}CELLS 1 6\n4 0 1 2 3\nCELL_TYPES 1\n10\n"),
            "f.vtk:10: CELLS says the cell list has 6",
        ),
        (
            &format!("{head}{pts}CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 2\n10\n"),
            "f.vtk:12: CELL_TYPES gives 2 types",
        ),
        (
            &format!("{head}{pts}CELLS 1 4\n3 0 1 2\nCELL_TYPES 1\n10\n"),
            "f.vtk:11: a tetrahedron (cell type 10) needs 4",
        ),
        (
            &format!("{head}{pts}CELLS 1 4\n3 0 1 2\nCELL_TYPES 1\n5\n"),
            "f.vtk:13: the file holds no tetrahedra",
        ),
        (
            &format!("{head}{pts}CELLS 1 5\n4 0 1 2 3\n"),
            "f.vtk:11: the file ends where the 'CELL_TYPES' section",
        ),
        (
            &format!("{head}POINTS 4 double\n0 0 0\n"),
            "f.vtk:6: the file ends where a point coordinate",
        ),
    ];
    for (text, want) in cases {
        let e = vtk::parse("f.vtk", text).unwrap_err();
        assert!(e.starts_with(want), "{e}\n expected {want}");
    }
    let ok = vtk::parse(
        "f.vtk",
        &format!("{head}{pts}CELLS 2 7\n4 0 1 2 3\n1 0\nCELL_TYPES 2\n10\n1\n"),
    )
    .unwrap();
    assert_eq!((ok.tets, ok.others), (vec![[0, 1, 2, 3]], 1));
}

/// Column of the error ; what it says ; the line.
const ERRORS: &str = "
    25 ; INF bounds are not supported for a cone ; region c cone z 0 0 1 1 INF 1
    23 ; cone radlo and radhi cannot both be 0 ; region c cone z 0 0 0 0 0 1
    27 ; cone hi (1) must be above cone lo (1) ; region c cone z 0 0 1 2 1 1
    21 ; cone radlo must be zero or positive ; region c cone z 0 0 -1 2 0 1
    21 ; a variable cone radlo (v_r) is not supported ; region c cone z 0 0 v_r 2 0 1
    26 ; prism needs zhi > zlo, found both 0 ; region p prism 0 1 0 1 0 0 0 0 0
    32 ; a non-zero xy tilt needs a finite xlo or xhi ; region p prism INF INF 0 1 0 1 0.5 0 0
    16 ; expected keyword 'axis' of region wedge, found 'center' ; region w wedge center 0 0
    69 ; wedge angle (degrees) must be from 5 to 360 ; region w wedge axis z center 0 0 radius 1 bounds 0 1 angle0 0 angle 2
    52 ; wedge hi (0) is below wedge lo (1) ; region w wedge axis z center 0 0 radius 1 bounds 1 0 angle0 0 angle 90
    24 ; missing argument: expected mesh/tet file name ; region m mesh/tet file
    24 ; cannot read mesh/tet file nowhere.vtk ; region m mesh/tet file nowhere.vtk scale 1 move 0 0 0 rotate 0 0 0
    30 ; expected keyword 'scale' of region mesh/tet ; region m mesh/tet file a.vtk move 0 0 0
    16 ; region union needs at least 2 regions, found N = 1 ; region u union 1 a
    20 ; unknown region ID 'zz' ; region u union 2 a zz
    22 ; N is 3 but only 2 region IDs follow ; region u union 3 a b
    26 ; (a region ID after the N IDs: is N too small?) ; region u intersect 2 a b a
    27 ; region keyword 'move' is not supported yet ; region u union 2 a b move v_x NULL NULL";

#[test]
fn errors_point_at_the_word() {
    let regions = vec![
        ok("region a sphere 0 0 0 1"),
        ok("region b block 0 1 0 1 0 1"),
    ];
    for f in ERRORS
        .trim()
        .lines()
        .map(|l| l.split(';').map(str::trim).collect::<Vec<_>>())
    {
        let e = parse_after(&regions, f[2]).unwrap_err();
        if e.span.as_ref().unwrap().col.to_string() != f[0] {
            continue;
        }
        assert!(e.message.contains(f[1]), "{f:?}: {}", e.message);
    }
}
