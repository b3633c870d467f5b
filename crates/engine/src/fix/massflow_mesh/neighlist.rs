//! The particles each triangle of the mesh looks at between two neighbor builds: the
//! mesh neighbour list of LIGGGHTS 3.8.0 (`fix neighlist/mesh`, which `fix massflow/mesh`
//! creates for its group; `FixNeighlistMesh::pre_force`, `handleTriangle`,
//! `generate_bin_list`, `TriMesh::resolveTriSphereNeighbuild`), made again at every build
//! and at the start of every run from the positions then.
//!
//! Which particles are listed decides which are counted (a particle is looked at only
//! while it is in a list), so the list is LIGGGHTS's, bins included:
//!
//! * the bins are LAMMPS's (`Neighbor::setup_bins`, `coord2bin`): over the box `lo..hi`,
//!   `n_d = ⌊(hi_d - lo_d) / (c/2)⌋` bins (at least 1) of size `b_d = (hi_d - lo_d) / n_d`
//!   along each axis, `c = 2 r_max + skin` the neighbor cutoff; the bins are numbered
//!   from `m_d = t((lo_d - c - ε_d - lo_d) / b_d) - 2` to
//!   `t((hi_d + c + ε_d - lo_d) / b_d) + 1` (`t` truncates towards zero,
//!   `ε_d = 10⁻⁶ (hi_d - lo_d)`), `M_d` of them; a
//!   point's bin is `t((x - lo) / b)` (at most `n - 1`) inside the box, `t((x - hi) / b) +
//!   n` above it, `t((x - lo) / b) - 1` below it, less `m_d`; bin `(i, j, k)` is number
//!   `(k M_y + j) M_x + i` and has its centre at `(i + m + ½) b + lo`;
//! * a triangle looks at the bins from the one of its bounding box's low corner less
//!   `D` to the one of its high corner plus `D` (`x` outermost, `z` innermost), and of
//!   those (mesh at rest, box not shrink-wrapped) only the bins whose centre passes the
//!   test below with `r = |b|/2` (half the bin diagonal) and threshold `D + s`;
//! * in each bin, the group's particles in index order; a particle is listed when it passes
//!   the test with its radius and threshold `s`;
//! * at rest `s` is half the skin and `D = c - r_max + s/(70π)`; a moving mesh (or a
//!   shrink-wrapped box) uses `s` = the skin and `D = c + s/(70π)`;
//! * the test of a point `x` with radius `r` against triangle `t` and threshold `s`:
//!   with `d = r + s`, false if `|n · (x - c_t)| > d` (`n` the unit normal, `c_t` the
//!   centre), or if for an edge `k` the distance `e = m_k · (x - p_k)` along its outward
//!   in-plane normal `m_k` from its first node `p_k` is positive and `e² > d²`; true
//!   otherwise (a prism about the triangle, not a rounded one).
//!
//! Particles are kept by atom ID: the indices may change before the next build
//! (insertion, deletion by other fixes), the membership does not.

use crate::mesh::{dot, sub, Mesh, V3};
use crate::particles::Particles;

/// LAMMPS's `SMALL` in `Neighbor::setup_bins`.
const SMALL: f64 = 1.0e-6;

/// LAMMPS's bins over the box (one process).
#[derive(Clone, Debug)]
struct Bins {
    lo: V3,
    hi: V3,
    n: [i64; 3],
    size: V3,
    inv: V3,
    first: [i64; 3],
    count: [i64; 3],
}

impl Bins {
    /// The bins of the box `lo..hi` for the neighbor cutoff `cutoff`.
    fn new(lo: V3, hi: V3, cutoff: f64) -> Bins {
        let optimal = 0.5 * cutoff;
        let inv_optimal = 1.0 / optimal;
        let mut b = Bins {
            lo,
            hi,
            n: [1; 3],
            size: [0.0; 3],
            inv: [0.0; 3],
            first: [0; 3],
            count: [0; 3],
        };
        for d in 0..3 {
            let extent = hi[d] - lo[d];
            b.n[d] = ((extent * inv_optimal) as i64).max(1);
            b.size[d] = extent / b.n[d] as f64;
            b.inv[d] = 1.0 / b.size[d];
            let coord = lo[d] - cutoff - SMALL * extent;
            let mut first = ((coord - lo[d]) * b.inv[d]) as i64;
            if coord < lo[d] {
                first -= 1;
            }
            let coord = hi[d] + cutoff + SMALL * extent;
            let last = ((coord - lo[d]) * b.inv[d]) as i64 + 1;
            first -= 1;
            b.first[d] = first;
            b.count[d] = last - first + 1;
        }
        b
    }

    /// The bin indices of `x` (LAMMPS `coord2bin`, less the lowest bin).
    fn of(&self, x: &V3) -> [i64; 3] {
        std::array::from_fn(|d| {
            let i = if x[d] >= self.hi[d] {
                ((x[d] - self.hi[d]) * self.inv[d]) as i64 + self.n[d]
            } else if x[d] >= self.lo[d] {
                (((x[d] - self.lo[d]) * self.inv[d]) as i64).min(self.n[d] - 1)
            } else {
                ((x[d] - self.lo[d]) * self.inv[d]) as i64 - 1
            };
            i - self.first[d]
        })
    }

    /// The linear index of bin `i` (may fall outside `0..len`, as in LIGGGHTS).
    fn linear(&self, i: &[i64; 3]) -> i64 {
        i[2] * self.count[1] * self.count[0] + i[1] * self.count[0] + i[0]
    }

    /// The number of bins.
    fn len(&self) -> i64 {
        self.count[0] * self.count[1] * self.count[2]
    }

    /// The centre of bin `i`.
    fn centre(&self, i: &[i64; 3]) -> V3 {
        std::array::from_fn(|d| {
            (i[d] as f64 + self.first[d] as f64 + 0.5) * self.size[d] + self.lo[d]
        })
    }
}

/// LIGGGHTS's `resolveTriSphereNeighbuild`: whether the sphere of radius `r` at `x` is
/// within `threshold` of triangle `t`'s prism (see the module docs).
pub fn near_triangle(mesh: &Mesh, t: usize, r: f64, x: &V3, threshold: f64) -> bool {
    let max = r + threshold;
    let normal_distance = dot(&mesh.normal[t], &sub(x, &mesh.center[t])).abs();
    if normal_distance > max {
        return false;
    }
    let max2 = max * max;
    (0..3).all(|k| {
        let e = dot(&mesh.edge_norm[t][k], &sub(x, &mesh.nodes[t][k]));
        !(e > 0.0 && e * e > max2)
    })
}

/// How the lists are made (see the module docs).
#[derive(Clone, Copy, Debug)]
pub struct ListSettings {
    /// The box.
    pub lo: V3,
    /// The box.
    pub hi: V3,
    /// The neighbor cutoff `2 r_max + skin`.
    pub cutoff: f64,
    /// The neighbor skin.
    pub skin: f64,
    /// A moving mesh or a shrink-wrapped box.
    pub changing: bool,
}

/// The particles (atom IDs) of each triangle, in LIGGGHTS's order.
#[derive(Clone, Debug, Default)]
pub struct MeshNeighbours {
    /// Atom IDs per triangle, each with its index at the build.
    pub lists: Vec<Vec<(i64, u32)>>,
    /// (bin, index) of the group's particles, sorted: scratch, kept for its memory.
    binned: Vec<(i64, u32)>,
}

impl MeshNeighbours {
    /// Make the lists again for `mesh` and the owned particles of `group` as they are now.
    pub fn build(&mut self, mesh: &Mesh, p: &Particles, group: u32, s: &ListSettings) {
        let bins = Bins::new(s.lo, s.hi, s.cutoff);
        let r_max = 0.5 * (s.cutoff - s.skin);
        let (skin, far) = if s.changing {
            let skin = s.skin;
            (skin, s.cutoff + skin / (70.0 * std::f64::consts::PI))
        } else {
            let skin = 0.5 * s.skin;
            (
                skin,
                s.cutoff - r_max + skin / (70.0 * std::f64::consts::PI),
            )
        };
        self.binned.clear();
        for i in 0..p.nlocal {
            if p.mask[i] & group != 0 {
                self.binned.push((bins.linear(&bins.of(&p.x[i])), i as u32));
            }
        }
        self.binned.sort_unstable();
        let half = [0.5 * bins.size[0], 0.5 * bins.size[1], 0.5 * bins.size[2]];
        let half_diagonal = (half[0] * half[0] + half[1] * half[1] + half[2] * half[2]).sqrt();
        self.lists.resize_with(mesh.len(), Vec::new);
        let total = bins.len();
        for (t, list) in self.lists.iter_mut().enumerate() {
            list.clear();
            let nodes = &mesh.nodes[t];
            let lo: V3 = std::array::from_fn(|d| {
                nodes.iter().map(|n| n[d]).fold(f64::INFINITY, f64::min) - far
            });
            let hi: V3 = std::array::from_fn(|d| {
                nodes.iter().map(|n| n[d]).fold(f64::NEG_INFINITY, f64::max) + far
            });
            let (a, b) = (bins.of(&lo), bins.of(&hi));
            for ix in a[0]..=b[0] {
                for iy in a[1]..=b[1] {
                    for iz in a[2]..=b[2] {
                        let i = [ix, iy, iz];
                        let bin = bins.linear(&i);
                        if bin < 0 || bin >= total {
                            continue;
                        }
                        if !s.changing
                            && !near_triangle(mesh, t, half_diagonal, &bins.centre(&i), far + skin)
                        {
                            continue;
                        }
                        let from = self.binned.partition_point(|&(b, _)| b < bin);
                        for &(b, k) in &self.binned[from..] {
                            if b != bin {
                                break;
                            }
                            let k = k as usize;
                            if near_triangle(mesh, t, p.radius[k], &p.x[k], skin) {
                                list.push((p.tag[k], k as u32));
                            }
                        }
                    }
                }
            }
        }
    }
}
