//! The per-triangle and per-node arrays of a `mesh/vtk` snapshot, as LIGGGHTS 3.8.0's
//! `DumpMesh::prepare_mbSet` and `DumpMeshVTK::write_data` make them (read off its source
//! and measured), and how `output face|interpolate|original` places them.
//!
//! Per mesh (one VTK block), the cell arrays in this order, each only where the mesh has
//! the property:
//!
//! | field              | array                                           | type   | present when                  |
//! |--------------------|-------------------------------------------------|--------|-------------------------------|
//! | `stress`           | `normal_stress_average`, `shear_stress_average` | double | `mesh/surface/stress`, `stress on` |
//! | `stresscomponents` | `stress` (3 components, `F_t (1/A)`)           | double | as `stress`                   |
//! | `id`               | `meshid` (the triangle's ID, 0-based)           | int    | always                        |
//! | `wear`             | `wear`                                          | double | `wear finnie`                 |
//! | `temp`             | `Temp`                                          | double | the mesh has a `temperature`  |
//! | `owner`            | `owner` (the process: 0)                        | int    | always                        |
//! | `area`             | `area`                                          | double | always                        |
//! | `aedges`           | `active_edges`                                  | int    | always                        |
//! | `acorners`         | `active_corners`                                | int    | always                        |
//! | `index`            | `index` (the triangle's index in the mesh)      | int    | always                        |
//! | `nneighs`          | `nneighs` (neighbours sharing an edge)          | int    | always                        |
//!
//! and one point array, `v` (`vel`: the velocity of each node; only for a moving mesh or
//! one with a surface velocity). `distaa` and `liquid` name properties that no
//! granroast (or LIGGGHTS 3.8.0 `fix mesh/surface`) mesh has: they add nothing.
//!
//! Several meshes are one data set: their points and cells one after the other, and each
//! array (in the order of first appearance) holds zeros for the meshes without it.
//! `output face` (the default) turns point arrays into cell arrays (the mean of the
//! cell's three nodes, `Σ_k (1/3) v_k`), written after the cell arrays;
//! `interpolate` turns cell arrays into point arrays (each node is in one cell: the
//! cell's value; integer arrays become `float`), written after the point arrays;
//! `original` writes both as they are.

use crate::mesh::MeshWall;

/// The fields of `dump mesh/vtk`, in the order LIGGGHTS writes their arrays.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Field {
    /// `stress`.
    Stress,
    /// `stresscomponents`.
    StressComponents,
    /// `id`.
    Id,
    /// `vel`.
    Vel,
    /// `wear`.
    Wear,
    /// `temp`.
    Temp,
    /// `owner`.
    Owner,
    /// `area`.
    Area,
    /// `aedges`.
    AEdges,
    /// `acorners`.
    ACorners,
    /// `index`.
    Index,
    /// `nneighs`.
    NNeighs,
    /// `distaa` (writes nothing).
    DistAa,
    /// `liquid` (writes nothing).
    Liquid,
}

/// The field names, as the dump line gives them.
pub const FIELDS: &[(&str, Field)] = &[
    ("stress", Field::Stress),
    ("stresscomponents", Field::StressComponents),
    ("id", Field::Id),
    ("vel", Field::Vel),
    ("wear", Field::Wear),
    ("temp", Field::Temp),
    ("owner", Field::Owner),
    ("area", Field::Area),
    ("aedges", Field::AEdges),
    ("acorners", Field::ACorners),
    ("index", Field::Index),
    ("nneighs", Field::NNeighs),
    ("distaa", Field::DistAa),
    ("liquid", Field::Liquid),
];

/// `output face|interpolate|original`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Everything on the cells (the default).
    Face,
    /// Everything on the points.
    Interpolate,
    /// Cell arrays on the cells, point arrays on the points.
    Original,
}

/// Integer or double values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// 32-bit integers.
    Int,
    /// Doubles.
    Double,
    /// Integers turned into point data (`output interpolate`): VTK's `float`.
    Float,
}

/// One data array: name, components per tuple, type and the values (tuple by tuple).
#[derive(Clone, Debug, PartialEq)]
pub struct Array {
    /// The array's name.
    pub name: &'static str,
    /// Components per tuple.
    pub ncomp: usize,
    /// The type written.
    pub kind: Kind,
    /// The values, tuple by tuple.
    pub values: Vec<f64>,
}

/// A snapshot: the points (three per triangle), the number of triangles, and the cell
/// and point arrays.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Snapshot {
    /// The nodes, three per triangle, mesh after mesh.
    pub points: Vec<[f64; 3]>,
    /// The number of triangles.
    pub cells: usize,
    /// The cell arrays, in order.
    pub cell_arrays: Vec<Array>,
    /// The point arrays, in order.
    pub point_arrays: Vec<Array>,
}

/// The cell arrays of one mesh (see the module doc).
fn cell_arrays(m: &MeshWall, fields: &[Field]) -> Vec<Array> {
    let mesh = &m.mesh;
    let n = mesh.len();
    let load = m.load.as_ref();
    let stress = load.filter(|l| l.stress);
    let mut out = Vec::new();
    let mut push = |name, ncomp, kind, values: Vec<f64>| {
        out.push(Array {
            name,
            ncomp,
            kind,
            values,
        })
    };
    let ints = |f: &dyn Fn(usize) -> usize| (0..n).map(|i| f(i) as f64).collect::<Vec<_>>();
    for f in fields {
        match f {
            Field::Stress => {
                if let Some(l) = stress {
                    push("normal_stress_average", 1, Kind::Double, l.sigma_n.clone());
                    push("shear_stress_average", 1, Kind::Double, l.sigma_t.clone());
                }
            }
            Field::StressComponents => {
                if let Some(l) = stress {
                    let mut v = Vec::with_capacity(3 * n);
                    for (f, a) in l.tri_force.iter().zip(&mesh.area) {
                        let inv = 1.0 / a;
                        v.extend([f[0] * inv, f[1] * inv, f[2] * inv]);
                    }
                    push("stress", 3, Kind::Double, v);
                }
            }
            Field::Id | Field::Index => {
                let name = if *f == Field::Id { "meshid" } else { "index" };
                push(name, 1, Kind::Int, ints(&|i| i));
            }
            Field::Wear => {
                if let Some(w) = load.and_then(|l| l.wear.as_ref()) {
                    push("wear", 1, Kind::Double, w.total.clone());
                }
            }
            Field::Temp => {
                if let Some(t) = m.temperature {
                    push("Temp", 1, Kind::Double, vec![t; n]);
                }
            }
            Field::Owner => push("owner", 1, Kind::Int, vec![0.0; n]),
            Field::Area => push("area", 1, Kind::Double, mesh.area.clone()),
            Field::AEdges => push(
                "active_edges",
                1,
                Kind::Int,
                ints(&|i| mesh.active_edges(i)),
            ),
            Field::ACorners => push(
                "active_corners",
                1,
                Kind::Int,
                ints(&|i| mesh.active_corners(i)),
            ),
            Field::NNeighs => push("nneighs", 1, Kind::Int, ints(&|i| mesh.neighbours[i].len())),
            Field::Vel | Field::DistAa | Field::Liquid => {}
        }
    }
    out
}

/// The point arrays of one mesh: `v`, three tuples per triangle.
fn point_arrays(m: &MeshWall, fields: &[Field]) -> Vec<Array> {
    match (&m.node_velocity, fields.contains(&Field::Vel)) {
        (Some(v), true) => vec![Array {
            name: "v",
            ncomp: 3,
            kind: Kind::Double,
            values: v.iter().flatten().flatten().copied().collect(),
        }],
        _ => Vec::new(),
    }
}

/// Put the arrays of the meshes (`per`: the tuples of each mesh) into one list: each name
/// once, in the order of first appearance, zeros for the meshes without it.
fn merge(per: Vec<(usize, Vec<Array>)>) -> Vec<Array> {
    let mut specs: Vec<(&'static str, usize, Kind)> = Vec::new();
    for (_, arrays) in &per {
        for a in arrays {
            if !specs.iter().any(|s| s.0 == a.name) {
                specs.push((a.name, a.ncomp, a.kind));
            }
        }
    }
    specs
        .into_iter()
        .map(|(name, ncomp, kind)| {
            let mut values = Vec::new();
            for (tuples, arrays) in &per {
                match arrays.iter().find(|a| a.name == name) {
                    Some(a) => values.extend_from_slice(&a.values),
                    None => values.resize(values.len() + tuples * ncomp, 0.0),
                }
            }
            Array {
                name,
                ncomp,
                kind,
                values,
            }
        })
        .collect()
}

/// The snapshot of `meshes` with `fields`, placed as `mode` says.
pub fn snapshot(meshes: &[&MeshWall], fields: &[Field], mode: Mode) -> Snapshot {
    let mut points = Vec::new();
    let mut cells = 0;
    let mut per_cell = Vec::new();
    let mut per_point = Vec::new();
    for m in meshes {
        let n = m.mesh.len();
        points.extend(m.mesh.nodes.iter().flatten().copied());
        cells += n;
        per_cell.push((n, cell_arrays(m, fields)));
        per_point.push((3 * n, point_arrays(m, fields)));
    }
    let mut cell_arrays = merge(per_cell);
    let mut point_arrays = merge(per_point);
    match mode {
        Mode::Original => {}
        Mode::Face => {
            let third = 1.0 / 3.0;
            for a in point_arrays.drain(..) {
                let c = a.ncomp;
                let mut values = Vec::with_capacity(a.values.len() / 3);
                for tri in a.values.chunks(3 * c) {
                    for d in 0..c {
                        let mut s = 0.0;
                        for k in 0..3 {
                            s += third * tri[k * c + d];
                        }
                        values.push(s);
                    }
                }
                cell_arrays.push(Array { values, ..a });
            }
        }
        Mode::Interpolate => {
            for a in cell_arrays.drain(..) {
                let c = a.ncomp;
                let mut values = Vec::with_capacity(3 * a.values.len());
                for t in a.values.chunks(c) {
                    for _ in 0..3 {
                        values.extend_from_slice(t);
                    }
                }
                let kind = if a.kind == Kind::Int {
                    Kind::Float
                } else {
                    a.kind
                };
                point_arrays.push(Array { values, kind, ..a });
            }
        }
    }
    Snapshot {
        points,
        cells,
        cell_arrays,
        point_arrays,
    }
}
