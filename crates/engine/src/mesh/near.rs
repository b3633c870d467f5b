//! Which triangles of a mesh a sphere may touch before the next neighbor build.
//!
//! Between two builds no particle moves more than half the skin, so a sphere of radius `r`
//! whose centre lies farther than `r + skin` from a (resting) triangle at a build cannot
//! reach it before the next one. LIGGGHTS lists, per triangle, the particles of its bins
//! that pass a bounding test (`fix neighlist/mesh`); only the pairs that come into contact
//! matter, so any list holding them gives the same contacts. granroast lists, per
//! particle, the triangles within `r + skin` of its centre, in ascending triangle index:
//! the order in which LIGGGHTS's loop over triangles adds their forces to the particle.
//!
//! To find them quickly, [`TriangleGrid`] puts each triangle into the cubic cells (edge
//! `h >= reach`, `reach` the largest `r + skin`) that meet its bounding box grown by
//! `reach` and whose centre lies within `reach + h √3 / 2` of its plane: a triangle within
//! `reach` of a point is then in the list of the point's cell, and a particle looks at its
//! own cell only, testing each triangle there exactly. A moving mesh gets a grid for a
//! larger reach, which serves while no node has moved farther than the difference from
//! where it was when the grid was made (every point of a triangle moves at most as far as
//! its farthest node); then the grid is made again, in place (the cells' lists keep their
//! memory).

use super::geometry::closest_point;
use super::{Mesh, V3};
use rustc_hash::FxHashMap;

/// Cells per mesh extent at most, along each axis: a mesh much larger than a particle gets
/// larger cells rather than millions of them.
const MAX_CELLS_PER_AXIS: f64 = 128.0;

/// The triangles of a mesh by grid cell.
#[derive(Clone, Debug, Default)]
pub struct TriangleGrid {
    /// Cell edge.
    cell: f64,
    /// The `r + skin` the grid was made for.
    pub reach: f64,
    /// The nodes when it was made.
    nodes: Vec<[V3; 3]>,
    /// Triangle indices (ascending) of each cell that holds any (or held any at an earlier
    /// making: then empty).
    cells: FxHashMap<[i64; 3], Vec<u32>>,
}

impl TriangleGrid {
    /// The grid of `mesh` for spheres with `r + skin <= reach`.
    pub fn build(mesh: &Mesh, reach: f64) -> TriangleGrid {
        let mut g = TriangleGrid::default();
        g.rebuild(mesh, reach);
        g
    }

    /// Make the grid again for `mesh` (moved) and `reach`, reusing its memory.
    pub fn rebuild(&mut self, mesh: &Mesh, reach: f64) {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for n in mesh.nodes.iter().flatten() {
            for d in 0..3 {
                lo[d] = lo[d].min(n[d]);
                hi[d] = hi[d].max(n[d]);
            }
        }
        let extent = (0..3).map(|d| hi[d] - lo[d]).fold(0.0, f64::max);
        let cell = reach
            .max(extent / MAX_CELLS_PER_AXIS)
            .max(f64::MIN_POSITIVE);
        let margin = reach + cell * 3f64.sqrt() / 2.0;
        let used = self.cells.values().filter(|v| !v.is_empty()).count();
        if cell != self.cell || self.cells.len() > 4 * used.max(64) {
            self.cells.clear();
        } else {
            self.cells.values_mut().for_each(Vec::clear);
        }
        for (t, nodes) in mesh.nodes.iter().enumerate() {
            let mut a = [0i64; 3];
            let mut b = [0i64; 3];
            for d in 0..3 {
                let (mn, mx) = nodes
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(mn, mx), n| {
                        (mn.min(n[d]), mx.max(n[d]))
                    });
                a[d] = key_of(mn - reach, cell);
                b[d] = key_of(mx + reach, cell);
            }
            let (n0, normal) = (&nodes[0], &mesh.normal[t]);
            for i in a[0]..=b[0] {
                for j in a[1]..=b[1] {
                    for k in a[2]..=b[2] {
                        let c = [i, j, k].map(|c| (c as f64 + 0.5) * cell);
                        let h = (c[0] - n0[0]) * normal[0]
                            + (c[1] - n0[1]) * normal[1]
                            + (c[2] - n0[2]) * normal[2];
                        if h.abs() <= margin {
                            self.cells.entry([i, j, k]).or_default().push(t as u32);
                        }
                    }
                }
            }
        }
        self.cell = cell;
        self.reach = reach;
        self.nodes.clone_from(&mesh.nodes);
    }

    /// Whether the grid serves spheres with `r + skin <= reach` near `mesh` as it is now:
    /// `reach` plus the farthest any node moved since the grid was made is at most the
    /// grid's reach.
    pub fn serves(&self, mesh: &Mesh, reach: f64) -> bool {
        if self.nodes.len() != mesh.len() || reach > self.reach {
            return false;
        }
        !super::moved_beyond(&self.nodes, &mesh.nodes, self.reach - reach)
    }

    /// Push onto `out` the triangles (ascending) within `r + skin` of `x` (the mesh as it
    /// is now), for a sphere with `r + skin` that the grid serves (see [`Self::serves`]).
    pub fn near(&self, mesh: &Mesh, x: &V3, r: f64, skin: f64, out: &mut Vec<u32>) {
        let key = x.map(|c| key_of(c, self.cell));
        let Some(list) = self.cells.get(&key) else {
            return;
        };
        for &t in list {
            let close =
                closest_point(mesh, t as usize, x, false).is_some_and(|c| c.distance <= r + skin);
            if close {
                out.push(t);
            }
        }
    }
}

/// The cell index of coordinate `c`.
fn key_of(c: f64, cell: f64) -> i64 {
    (c / cell).floor() as i64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{Options, RawTriangle};

    /// A 4 x 4 floor of 32 triangles in z = 0 (0..4 in x and y) and one steep triangle.
    fn floor() -> Mesh {
        let mut tris = Vec::new();
        for i in 0..4 {
            for j in 0..4 {
                let (x, y) = (i as f64, j as f64);
                tris.push([[x, y, 0.0], [x + 1.0, y, 0.0], [x + 1.0, y + 1.0, 0.0]]);
                tris.push([[x, y, 0.0], [x + 1.0, y + 1.0, 0.0], [x, y + 1.0, 0.0]]);
            }
        }
        tris.push([[0.0, 0.0, 0.0], [4.0, 4.0, 3.0], [0.0, 4.0, 0.0]]);
        let raw: Vec<RawTriangle> = tris
            .into_iter()
            .enumerate()
            .map(|(k, nodes)| RawTriangle { nodes, line: k + 1 })
            .collect();
        let opt = Options::default();
        let (mut m, _) = Mesh::from_triangles("f", &raw, &opt);
        m.build(&opt, None).unwrap();
        m
    }

    #[test]
    fn the_grid_finds_what_a_look_at_every_triangle_finds() {
        let m = floor();
        let (r, skin) = (0.15, 0.05);
        for reach in [0.2, 0.5, 3.0] {
            let g = TriangleGrid::build(&m, reach);
            let mut seed = 7u64;
            let mut rnd = || {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (seed >> 11) as f64 / (1u64 << 53) as f64
            };
            let mut found = 0;
            for _ in 0..3000 {
                let x = [rnd() * 5.0 - 0.5, rnd() * 5.0 - 0.5, rnd() * 1.0 - 0.5];
                let mut got = Vec::new();
                g.near(&m, &x, r, skin, &mut got);
                let want: Vec<u32> = (0..m.len() as u32)
                    .filter(|&t| {
                        closest_point(&m, t as usize, &x, false).unwrap().distance <= r + skin
                    })
                    .collect();
                assert_eq!(got, want, "reach {reach} at {x:?}");
                found += got.len();
            }
            assert!(found > 1000, "{found}");
        }
    }
}
