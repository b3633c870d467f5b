//! `region ID mesh/tet file F scale s move dx dy dz rotate phix phiy phiz`: the
//! volume of a tetrahedral mesh read from an ASCII legacy VTK file (see
//! [`super::vtk`]).
//!
//! All keywords are obligatory, in this order. Each point becomes
//! `v = (x + d) s`, then is rotated about x by `phix`, about y by `phiy`, about
//! z by `phiz` (degrees), with LIGGGHTS 3.8.0's expanded rotation matrix term by
//! term. A tetrahedron whose signed volume
//! `V(v0,v1,v2,v3) = ((v3-v1) x (v2-v1)) . (v0-v1) / 6` is negative gets its
//! nodes 0 and 3 swapped, as in LIGGGHTS.
//!
//! Membership is LIGGGHTS's `is_inside_tet`: a point is in a tetrahedron when
//! the four volumes with the point in place of each node are all *strictly*
//! positive. So, unlike the other styles, points on the mesh surface, and on
//! faces between two tetrahedra, are *not* inside. A uniform grid of cells over
//! the bounding box lists the tetrahedra whose boxes meet each cell, so a test
//! looks at a few tetrahedra only (the answer does not depend on the order).
//!
//! Volume: the sum of the tetrahedra's volumes, in file order. Distances (for
//! `all_in` insertion and `side out`; LIGGGHTS has none for this style) are the
//! least distance to the boundary triangles (faces of one tetrahedron only).
//! Every point must lie in the simulation box (an error, as in LIGGGHTS).

use super::geom::{sub, triangle_distance, V3};
use super::vtk;
use super::BoxBounds;
use crate::error::{InputError, Result};
use crate::script::cursor::Seen;
use crate::script::{Args, Word};
use std::collections::HashMap;
use std::f64::consts::PI;

/// A tetrahedral mesh region.
#[derive(Clone, PartialEq)]
pub struct TetMesh {
    /// The file name as given.
    pub file: String,
    /// The tetrahedra, positively oriented.
    pub tets: Vec<[V3; 4]>,
    /// Sum of the tetrahedra's volumes.
    pub volume: f64,
    /// Bounding box of the tetrahedra's nodes.
    pub bounds: BoxBounds,
    /// Boundary triangles (faces of exactly one tetrahedron).
    faces: Vec<[V3; 3]>,
    /// Cells per dimension of the search grid.
    cells: [usize; 3],
    /// The tetrahedra meeting each cell (x fastest).
    grid: Vec<Vec<u32>>,
}

impl std::fmt::Debug for TetMesh {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "TetMesh {{ file: {:?}, tets: {}, volume: {} }}",
            self.file,
            self.tets.len(),
            self.volume
        )
    }
}

/// LIGGGHTS's signed tetrahedron volume (term by term).
fn tet_volume(v0: V3, v1: V3, v2: V3, v3: V3) -> f64 {
    let a = sub(v3, v1);
    let b = sub(v2, v1);
    let c = sub(v0, v1);
    let cp = [
        a[1] * b[2] - a[2] * b[1],
        -a[0] * b[2] + a[2] * b[0],
        a[0] * b[1] - a[1] * b[0],
    ];
    (cp[0] * c[0] + cp[1] * c[1] + cp[2] * c[2]) / 6.0
}

/// LIGGGHTS's rotation of a moved and scaled point by `phi` (radians) about x, y, z.
fn rotate(v: V3, phi: V3) -> V3 {
    let (sx, cx) = phi[0].sin_cos();
    let (sy, cy) = phi[1].sin_cos();
    let (sz, cz) = phi[2].sin_cos();
    [
        v[0] * cy * cz + v[1] * (cz * sx * sy - cx * sz) + v[2] * (cx * cz * sy + sx * sz),
        v[0] * cy * sz + v[2] * (-cz * sx + cx * sy * sz) + v[1] * (cx * cz + sx * sy * sz),
        v[2] * cx * cy + v[1] * cy * sx - v[0] * sy,
    ]
}

/// Read the obligatory keyword `key`.
fn keyword<'a>(args: &mut Args<'a>, key: &str) -> Result<&'a Word> {
    let w = args.word(&format!("keyword '{key}' of region mesh/tet"))?;
    if w.text != key {
        let msg = format!(
            "expected keyword '{key}' of region mesh/tet, found '{}'",
            w.text
        );
        return Err(InputError::at(w.span.clone(), msg));
    }
    Ok(w)
}

impl TetMesh {
    /// Parse the arguments after `mesh/tet` and read the file (errors at its name).
    pub fn parse(args: &mut Args, bounds: Option<&BoxBounds>, seen: &mut Seen) -> Result<TetMesh> {
        keyword(args, "file")?;
        let file = args.word("mesh/tet file name")?;
        keyword(args, "scale")?;
        let scale = args.f64_where("mesh/tet scale", "positive", |s| s > 0.0)?;
        keyword(args, "move")?;
        let mut offset = [0.0; 3];
        for (k, d) in ["x", "y", "z"].iter().enumerate() {
            offset[k] = args.f64(&format!("mesh/tet move {d}"))?;
        }
        keyword(args, "rotate")?;
        let mut phi = [0.0; 3];
        for (k, d) in ["x", "y", "z"].iter().enumerate() {
            phi[k] = args.f64(&format!("mesh/tet rotate phi{d} (degrees)"))? * PI / 180.0;
        }
        let err = |m: String| InputError::at(file.span.clone(), m);
        let text = std::fs::read_to_string(&file.text)
            .map_err(|e| err(format!("cannot read mesh/tet file {}: {e}", file.text)))?;
        let raw = vtk::parse(&file.text, &text).map_err(err)?;
        let points: Vec<V3> = raw
            .points
            .iter()
            .map(|p| rotate([0, 1, 2].map(|k| (p[k] + offset[k]) * scale), phi))
            .collect();
        if let Some(b) = bounds {
            if let Some(i) = (0..points.len()).find(|&i| !b.contains(points[i])) {
                let p = points[i];
                return Err(err(format!(
                    "point {i} of {} ({} {} {} after move, scale and rotate) lies outside the simulation box: a mesh/tet region must lie in the box",
                    file.text, p[0], p[1], p[2]
                )));
            }
        }
        if raw.others > 0 {
            let msg = format!(
                "{} of the {} cells of {} are not tetrahedra (VTK cell type 10) and are left out, as LIGGGHTS does",
                raw.others,
                raw.others + raw.tets.len(),
                file.text
            );
            seen.warn(&file.span, &msg);
        }
        Ok(TetMesh::new(&file.text, &points, &raw.tets))
    }

    /// The mesh of the tetrahedra `tets` (indices into `points`).
    pub fn new(file: &str, points: &[V3], tets: &[[usize; 4]]) -> TetMesh {
        let mut nodes = Vec::with_capacity(tets.len());
        let mut oriented = Vec::with_capacity(tets.len());
        let mut volume = 0.0;
        for t in tets {
            let mut t = *t;
            let mut n = t.map(|i| points[i]);
            if tet_volume(n[0], n[1], n[2], n[3]) < 0.0 {
                n.swap(0, 3);
                t.swap(0, 3);
            }
            volume += tet_volume(n[0], n[1], n[2], n[3]);
            nodes.push(n);
            oriented.push(t);
        }
        let mut bounds = BoxBounds::new([f64::INFINITY; 3], [-f64::INFINITY; 3]);
        for p in nodes.iter().flatten() {
            for k in 0..3 {
                bounds.lo[k] = bounds.lo[k].min(p[k]);
                bounds.hi[k] = bounds.hi[k].max(p[k]);
            }
        }
        let faces = boundary(points, &oriented);
        let mut mesh = TetMesh {
            file: file.to_string(),
            tets: nodes,
            volume,
            bounds,
            faces,
            cells: [1; 3],
            grid: Vec::new(),
        };
        mesh.build_grid();
        mesh
    }

    /// The grid cell index along each dimension of `p` (clamped).
    fn cell_of(&self, p: V3) -> [usize; 3] {
        [0, 1, 2].map(|k| {
            let (lo, size) = (self.bounds.lo[k], self.bounds.hi[k] - self.bounds.lo[k]);
            let n = self.cells[k];
            if size > 0.0 {
                (((p[k] - lo) / size * n as f64).floor().max(0.0) as usize).min(n - 1)
            } else {
                0
            }
        })
    }

    fn build_grid(&mut self) {
        let per_axis = ((self.tets.len() as f64).cbrt().ceil() as usize).clamp(1, 64);
        self.cells = [per_axis; 3];
        self.grid = vec![Vec::new(); per_axis.pow(3)];
        for (t, n) in self.tets.iter().enumerate() {
            let lo = [0, 1, 2].map(|k| n.iter().map(|p| p[k]).fold(f64::INFINITY, f64::min));
            let hi = [0, 1, 2].map(|k| n.iter().map(|p| p[k]).fold(-f64::INFINITY, f64::max));
            let (a, b) = (self.cell_of(lo), self.cell_of(hi));
            for k in a[2]..=b[2] {
                for j in a[1]..=b[1] {
                    for i in a[0]..=b[0] {
                        self.grid[i + per_axis * (j + per_axis * k)].push(t as u32);
                    }
                }
            }
        }
    }

    /// Whether `p` is strictly inside one of the tetrahedra (see the module doc).
    pub fn contains(&self, p: V3) -> bool {
        if !self.bounds.contains(p) {
            return false;
        }
        let c = self.cell_of(p);
        let n = self.cells[0];
        self.grid[c[0] + n * (c[1] + n * c[2])].iter().any(|&t| {
            let v = &self.tets[t as usize];
            tet_volume(v[0], v[1], v[2], p) > 0.0
                && tet_volume(v[0], v[1], p, v[3]) > 0.0
                && tet_volume(v[0], p, v[2], v[3]) > 0.0
                && tet_volume(p, v[1], v[2], v[3]) > 0.0
        })
    }

    /// Distance to the boundary triangles, negative inside.
    pub fn signed_distance(&self, p: V3) -> f64 {
        let d = self
            .faces
            .iter()
            .map(|f| triangle_distance(p, f[0], f[1], f[2]))
            .fold(f64::INFINITY, f64::min);
        if self.contains(p) {
            -d
        } else {
            d
        }
    }
}

/// The faces that belong to one tetrahedron only.
fn boundary(points: &[V3], tets: &[[usize; 4]]) -> Vec<[V3; 3]> {
    let mut count: HashMap<[usize; 3], (usize, [usize; 3])> = HashMap::new();
    for t in tets {
        for skip in 0..4 {
            let mut f = [0; 3];
            let mut m = 0;
            for (k, &i) in t.iter().enumerate() {
                if k != skip {
                    f[m] = i;
                    m += 1;
                }
            }
            let mut key = f;
            key.sort_unstable();
            count.entry(key).or_insert((0, f)).0 += 1;
        }
    }
    let mut faces: Vec<([usize; 3], [usize; 3])> = count
        .into_iter()
        .filter(|(_, (n, _))| *n == 1)
        .map(|(key, (_, f))| (key, f))
        .collect();
    faces.sort_unstable();
    faces
        .into_iter()
        .map(|(_, f)| f.map(|i| points[i]))
        .collect()
}
