//! Unit tests of the mesh: counts of active edges, corners and neighbours as LIGGGHTS
//! 3.8.0's `dump mesh/vtk ... aedges acorners nneighs` printed them for the same meshes
//! (tests/data/liggghts/mesh_surface: box.stl, cyl.stl, square.stl, overlap.stl).

use super::*;

/// The unit cube of tests/data/liggghts/mesh_surface/gen.py (12 triangles).
fn cube() -> Vec<RawTriangle> {
    let faces: [[[f64; 3]; 4]; 6] = [
        [[0., 0., 0.], [0., 1., 0.], [1., 1., 0.], [1., 0., 0.]],
        [[0., 0., 1.], [1., 0., 1.], [1., 1., 1.], [0., 1., 1.]],
        [[0., 0., 0.], [1., 0., 0.], [1., 0., 1.], [0., 0., 1.]],
        [[0., 1., 0.], [0., 1., 1.], [1., 1., 1.], [1., 1., 0.]],
        [[0., 0., 0.], [0., 0., 1.], [0., 1., 1.], [0., 1., 0.]],
        [[1., 0., 0.], [1., 1., 0.], [1., 1., 1.], [1., 0., 1.]],
    ];
    let mut t = Vec::new();
    for f in faces {
        for nodes in [[f[0], f[1], f[2]], [f[0], f[2], f[3]]] {
            t.push(RawTriangle {
                nodes,
                line: 2 + 7 * t.len(),
            });
        }
    }
    t
}

/// The open cylinder of gen.py: `n` facets of two triangles, radius `r`, height `h`.
fn cylinder(n: usize, r: f64, h: f64) -> Vec<RawTriangle> {
    let mut t = Vec::new();
    for k in 0..n {
        let a0 = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
        let a1 = 2.0 * std::f64::consts::PI * (k + 1) as f64 / n as f64;
        let p0 = [r * a0.cos(), r * a0.sin(), 0.0];
        let p1 = [r * a1.cos(), r * a1.sin(), 0.0];
        let q0 = [p0[0], p0[1], h];
        let q1 = [p1[0], p1[1], h];
        for nodes in [[p0, p1, q1], [p0, q1, q0]] {
            t.push(RawTriangle {
                nodes,
                line: 2 + 7 * t.len(),
            });
        }
    }
    t
}

fn built(tris: &[RawTriangle], opt: &Options) -> Mesh {
    let (mut m, d) = Mesh::from_triangles("m", tris, opt);
    assert_eq!(d, Dropped::default());
    let bounds = ([-3.0; 3], [3.0; 3], [true; 3]);
    m.build(opt, Some(bounds)).unwrap();
    m
}

fn counts(m: &Mesh) -> (Vec<usize>, Vec<usize>, Vec<usize>) {
    (
        (0..m.len()).map(|i| m.active_edges(i)).collect(),
        (0..m.len()).map(|i| m.active_corners(i)).collect(),
        m.neighbour_counts.clone(),
    )
}

#[test]
fn cube_flags_as_liggghts() {
    let m = built(&cube(), &Options::default());
    let (e, c, n) = counts(&m);
    assert_eq!(e, [0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2]);
    assert_eq!(c, [0, 0, 0, 0, 0, 0, 0, 0, 1, 3, 1, 3]);
    assert_eq!(n, [3; 12]);
    assert!(m.area.iter().all(|&a| a == 0.5));
    assert_eq!(m.normal[0], [0.0, 0.0, -1.0]);
    // LIGGGHTS's dump shows `facet normal 0 -0 1` for the second top triangle
    assert_eq!(m.normal[3][1].to_bits(), (-0.0f64).to_bits());
}

#[test]
fn cylinder_flags_as_liggghts() {
    let m = built(&cylinder(16, 0.3, 0.5), &Options::default());
    let (e, c, n) = counts(&m);
    let mut want_e = vec![1, 1];
    let mut want_c = vec![0, 0];
    for _ in 1..15 {
        want_e.extend([1, 2]);
        want_c.extend([0, 2]);
    }
    want_e.extend([2, 2]);
    want_c.extend([1, 3]);
    assert_eq!(e, want_e);
    assert_eq!(c, want_c);
    assert_eq!(n, vec![2; 32]);
}

#[test]
fn curvature_makes_neighbours_coplanar() {
    // 64 facets, 5.6° apart: with curvature 10° every shared edge and every corner is
    // inactive (LIGGGHTS: aedges all 1, acorners all 0)
    let opt = Options {
        curvature_cos: (10f64 * std::f64::consts::PI / 180.0).cos(),
        ..Options::default()
    };
    let m = built(&cylinder(64, 0.3, 0.05), &opt);
    let (e, c, _) = counts(&m);
    assert_eq!(e, vec![1; 128]);
    assert_eq!(c, vec![0; 128]);
    let m = built(&cylinder(64, 0.3, 0.05), &Options::default());
    let (e, c, _) = counts(&m);
    assert_eq!(&e[126..], [2, 2]);
    assert_eq!(&c[126..], [1, 3]);
}

#[test]
fn square_and_overlapping_pair() {
    let sq = &cube()[..2];
    let m = built(sq, &Options::default());
    assert_eq!(counts(&m), (vec![2, 2], vec![1, 3], vec![1, 1]));
    m.check_planar().unwrap();
    let ov = [
        RawTriangle {
            nodes: [[0., 0., 0.], [1., 0., 0.], [0., 1., 0.]],
            line: 2,
        },
        RawTriangle {
            nodes: [[0., 0., 0.], [1., 0., 0.], [0.5, 0.5, 0.]],
            line: 9,
        },
    ];
    let (mut m, _) = Mesh::from_triangles("m", &ov, &Options::default());
    let w = m.build(&Options::default(), None).unwrap();
    assert_eq!(w, [MeshWarning::Overlapping(vec![(9, 2)])]);
    assert_eq!(counts(&m), (vec![2, 3], vec![1, 2], vec![1, 1]));
    let m = built(&cube(), &Options::default());
    assert_eq!(m.check_planar(), Err(MeshError::NotPlanar(2, 51)));
}

#[test]
fn bad_meshes() {
    let opt = Options::default();
    let mut t = cube();
    t.push(RawTriangle {
        line: 86,
        ..t[3].clone()
    });
    let (mut m, _) = Mesh::from_triangles("m", &t, &opt);
    assert_eq!(m.build(&opt, None), Err(MeshError::Duplicate(86, 23)));
    let heal = Options {
        remove_duplicates: true,
        ..opt.clone()
    };
    let (m, d) = Mesh::from_triangles("m", &t, &heal);
    assert_eq!(d.duplicates, [(86, 23)]);
    assert_eq!(m.len(), 12);
    let mut t = cube();
    t.push(RawTriangle {
        nodes: [[2., 2., 2.], [2., 2., 2.], [2.5, 2.5, 2.]],
        line: 86,
    });
    let (_, d) = Mesh::from_triangles("m", &t, &opt);
    assert_eq!(d.degenerate, [86]);
    let mut t = cube();
    t.push(RawTriangle {
        nodes: [[2., 2., 2.], [2.5, 2.5, 2.], [2.25, 2.25, 2.]],
        line: 86,
    });
    let (mut m, _) = Mesh::from_triangles("m", &t, &opt);
    assert_eq!(m.build(&opt, None), Err(MeshError::BelowCurvature(86)));
    let (mut m, _) = Mesh::from_triangles("m", &cube(), &opt);
    m.translate([2.5, 0.0, 0.0]);
    let bounds = ([-3.0; 3], [3.0; 3], [true; 3]);
    assert_eq!(m.build(&opt, Some(bounds)), Err(MeshError::OutsideBox(6)));
}

#[test]
fn transformations_round_off_as_liggghts() {
    let opt = Options::default();
    // rotate 90 about z, then move 1 0 0: LIGGGHTS prints vertex -2.22045e-16 1.7949e-09 0
    let (mut m, _) = Mesh::from_triangles("m", &cube(), &opt);
    m.rotate([0.0, 0.0, 1.0], 90.0);
    m.translate([1.0, 0.0, 0.0]);
    assert_eq!(m.nodes[0][1][0], -2.220446049250313e-16);
    assert!((m.nodes[0][1][1] - 1.7949e-09).abs() < 1e-13);
    // a non-unit axis is normalised
    let (mut m, _) = Mesh::from_triangles("m", &cube(), &opt);
    m.rotate([0.0, 0.0, 2.0], 30.0);
    assert!((m.nodes[0][1][0] + 0.5).abs() < 1e-8);
    // scale 2 then 0.5 gives the nodes back
    let (mut m, _) = Mesh::from_triangles("m", &cube(), &opt);
    m.scale(2.0);
    m.scale(0.5);
    assert_eq!(m.nodes, Mesh::from_triangles("m", &cube(), &opt).0.nodes);
}
