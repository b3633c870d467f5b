//! The meshes of a simulation: the world owns them, as it owns the particles.
//!
//! `fix mesh/surface` reads a mesh and puts it here under its fix ID ([`Meshes::insert`]);
//! `fix wall/gran ... mesh` reads the meshes it names each step, and `fix move/mesh`
//! moves their nodes in place ([`MeshWall::translate`], [`MeshWall::rotate`]), bumping
//! [`MeshWall::generation`] so that the walls know their triangle grids are stale.
//! `unfix` of the mesh fix takes the mesh out again ([`Meshes::remove`]).
//!
//! A moving mesh follows LIGGGHTS 3.8.0 (`MultiNodeMesh::move/rotate`,
//! `SurfaceMesh::refreshOwned`, `FixMesh::pre_force`; facts read off them and measured):
//!
//! * the nodes move by a small step each time step, never from the nodes as read: a
//!   translation by `dx` adds it to the nodes and the centres; a rotation by `dφ` about
//!   the axis `a` through `r` turns `x - r` by the quaternion
//!   `q = (cos(dφ/2), â sin(dφ/2))`, `â = a (1/|a|)`, recomputes the centre as
//!   `((0 + x_0) + x_1 + x_2) (1/3)` and turns the edge vectors, edge normals and normal by
//!   `q` (edge lengths, area and bounding radius are kept);
//! * the movers of a mesh (in definition order) keep reference points (the origin of a
//!   `rotate`), which the moves of that mover and the later ones carry along: a rotation
//!   turning a drum that also moves sideways turns it about where its axis is now;
//! * at each neighbor build (after that step's move) and each run set-up the edge
//!   vectors, lengths, normals, edge normals, obtuse index and area are computed again
//!   from the nodes ([`MeshWall::rebuilt`]; not the centres and bounding radii), and the
//!   nodes are noted; on the other steps, once a node is more than half the skin from
//!   where it was at the last build, the next step rebuilds the neighbor lists
//!   ([`Meshes::moved_too_far`]).

use super::{quat_rotate, Mesh, V3};
use std::sync::atomic::{AtomicU64, Ordering};

/// Hands every mesh made in the process a number of its own ([`MeshWall::serial`]).
static SERIALS: AtomicU64 = AtomicU64::new(0);

/// A mesh with what the walls need to know of it besides its triangles.
#[derive(Clone, Debug)]
pub struct MeshWall {
    /// ID of the `fix mesh/surface` that made it.
    pub fix_id: String,
    /// The triangles.
    pub mesh: Mesh,
    /// The wall's material: an atom type, 1-based as in the script (`type T`).
    pub atom_type: usize,
    /// The group bit of the mesh fix: only its particles see the mesh (and of those only
    /// the ones in the group of the wall using it), as in LIGGGHTS.
    pub group: u32,
    /// `temperature T`: the wall's constant temperature for heat conduction, if given.
    pub temperature: Option<f64>,
    /// The velocity of each node of each triangle when the mesh moves; None at rest (the
    /// wall velocity at a contact is the nodes' velocities weighted by the barycentric
    /// coordinates of the contact point, as in LIGGGHTS).
    pub node_velocity: Option<Vec<[V3; 3]>>,
    /// Counts the changes of the nodes (0 for a mesh as read).
    pub generation: u64,
    /// This mesh's number among all made in the process: a mesh defined again under the
    /// same fix ID is another mesh to the walls (their grids and contacts are dropped).
    pub serial: u64,
    /// Whether the node velocities are a surface velocity (`surface_vel`,
    /// `surface_ang_vel`): the surface moves within itself, the nodes stay.
    pub surface_velocity: bool,
    /// The `fix move/mesh` fixes that move the mesh, in definition order.
    pub movers: Vec<Mover>,
    /// The nodes at the last neighbor build (moving meshes).
    pub nodes_at_build: Vec<[V3; 3]>,
    /// Whether the warning that the moving mesh left the box was given.
    pub warned_outside: bool,
    /// `fix mesh/surface/stress`: the force and torque the particles exert on the mesh.
    pub load: Option<MeshLoad>,
}

/// The total force and torque the particles exert on a mesh in the last force computation
/// (`fix mesh/surface/stress`, LIGGGHTS's `MeshModuleStress`): each contact adds
/// `-f` (`f` the force it added to the particle, as the particle's force after less
/// before) and `(c - r) × (-f)`, `c` the contact point and `r` the reference point.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshLoad {
    /// The reference point of the torque; it moves with the mesh.
    pub reference: V3,
    /// The total force on the mesh.
    pub force: V3,
    /// The total torque about the reference point.
    pub torque: V3,
}

/// A `fix move/mesh` of a mesh, with the reference point it rotates about (if any).
#[derive(Clone, Debug, PartialEq)]
pub struct Mover {
    /// The fix ID.
    pub fix_id: String,
    /// Where its axis passes now (`rotate`); None for movers without one.
    pub reference: Option<V3>,
}

impl MeshWall {
    /// A mesh at rest.
    pub fn new(fix_id: &str, mesh: Mesh, atom_type: usize, temperature: Option<f64>) -> Self {
        MeshWall {
            fix_id: fix_id.to_string(),
            mesh,
            atom_type,
            group: u32::MAX,
            temperature,
            node_velocity: None,
            generation: 0,
            serial: SERIALS.fetch_add(1, Ordering::Relaxed),
            surface_velocity: false,
            movers: Vec::new(),
            nodes_at_build: Vec::new(),
            warned_outside: false,
            load: None,
        }
    }

    /// Whether a mover moves the mesh, or it has a surface velocity.
    pub fn is_moving(&self) -> bool {
        self.node_velocity.is_some()
    }

    /// The index of mover `fix_id`.
    pub fn mover(&self, fix_id: &str) -> Option<usize> {
        self.movers.iter().position(|m| m.fix_id == fix_id)
    }

    /// Zero the node velocities (the first mover does so at the start of each step and at
    /// each run set-up; the movers then add theirs).
    pub fn zero_velocity(&mut self) {
        let n = self.mesh.len();
        let v = self
            .node_velocity
            .get_or_insert_with(|| vec![[[0.0; 3]; 3]; n]);
        v.iter_mut().for_each(|t| *t = [[0.0; 3]; 3]);
    }

    /// Add `f(node)` to the velocity of every node (at its current position).
    pub fn add_velocity(&mut self, f: impl Fn(&V3) -> V3) {
        let n = self.mesh.len();
        let v = self
            .node_velocity
            .get_or_insert_with(|| vec![[[0.0; 3]; 3]; n]);
        for (vt, nodes) in v.iter_mut().zip(&self.mesh.nodes) {
            for (vn, x) in vt.iter_mut().zip(nodes) {
                let add = f(x);
                for d in 0..3 {
                    vn[d] += add[d];
                }
            }
        }
    }

    /// Move the mesh by `dx` (mover `caller`): nodes, centres and the reference points of
    /// mover `caller` and the later ones.
    pub fn translate(&mut self, caller: usize, dx: V3) {
        self.mesh.translate(dx);
        if let Some(l) = &mut self.load {
            for d in 0..3 {
                l.reference[d] += dx[d];
            }
        }
        for m in self.movers.iter_mut().skip(caller) {
            if let Some(r) = &mut m.reference {
                for d in 0..3 {
                    r[d] += dx[d];
                }
            }
        }
        self.generation += 1;
    }

    /// Turn the mesh by `dphi` (radians) about the axis `axis` (a unit vector, normalised
    /// once more here as LIGGGHTS does) through `origin` (mover `caller`): nodes,
    /// centres, edge vectors, edge normals, normals, and the reference points of mover
    /// `caller` and the later ones (with `axis` as given).
    /// A mesh of many triangles is turned on the `workers`' threads, each over a range of
    /// triangles (the same bits: every vector is turned on its own).
    pub fn rotate(
        &mut self,
        caller: usize,
        dphi: f64,
        axis: V3,
        origin: V3,
        workers: &crate::parallel::Workers,
    ) {
        let (s, c) = ((dphi * 0.5).sin(), (dphi * 0.5).cos());
        let inv = 1.0 / (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
        let a = [axis[0] * inv, axis[1] * inv, axis[2] * inv];
        let q = [c, a[0] * s, a[1] * s, a[2] * s];
        let shifted = origin[0] * origin[0] + origin[1] * origin[1] + origin[2] * origin[2] > 0.0;
        let m = &mut self.mesh;
        let n = m.len();
        let threads = (n / MIN_TRIANGLES_PER_THREAD).clamp(1, workers.threads().max(1));
        let bounds: crate::parallel::Bounds = (0..=threads).map(|t| t * n / threads).collect();
        let tasks: crate::parallel::PerThread<_> =
            crate::parallel::split_at_bounds(&mut m.nodes, 1, &bounds)
                .into_iter()
                .zip(crate::parallel::split_at_bounds(
                    &mut m.edge_vec,
                    1,
                    &bounds,
                ))
                .zip(crate::parallel::split_at_bounds(
                    &mut m.edge_norm,
                    1,
                    &bounds,
                ))
                .zip(crate::parallel::split_at_bounds(&mut m.normal, 1, &bounds))
                .zip(crate::parallel::split_at_bounds(&mut m.center, 1, &bounds))
                .collect();
        workers.run(
            tasks,
            |((((nodes, edge_vec), edge_norm), normal), center)| {
                crate::simd::vectorised(
                    #[inline(always)]
                    || {
                        let nodes = nodes.as_flattened_mut();
                        if shifted {
                            for p in nodes.iter_mut() {
                                *p = [p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]];
                            }
                        }
                        rotate_all(nodes, &q);
                        for p in nodes.iter_mut() {
                            *p = [p[0] + origin[0], p[1] + origin[1], p[2] + origin[2]];
                        }
                        rotate_all(edge_vec.as_flattened_mut(), &q);
                        rotate_all(edge_norm.as_flattened_mut(), &q);
                        rotate_all(normal, &q);
                    },
                );
                let nodes: &[[V3; 3]] = nodes;
                for (c, tri) in center.iter_mut().zip(nodes) {
                    *c = super::centre_of(tri);
                }
            },
        );
        if let Some(l) = &mut self.load {
            let r = &l.reference;
            let p = if shifted {
                [r[0] - origin[0], r[1] - origin[1], r[2] - origin[2]]
            } else {
                *r
            };
            let p = quat_rotate(&p, &q);
            l.reference = [p[0] + origin[0], p[1] + origin[1], p[2] + origin[2]];
        }
        let q_ref = [c, axis[0] * s, axis[1] * s, axis[2] * s];
        for mv in self.movers.iter_mut().skip(caller) {
            if let Some(r) = &mut mv.reference {
                let d = [r[0] - origin[0], r[1] - origin[1], r[2] - origin[2]];
                let dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                let rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
                if dd > 1e-20 * rr {
                    let p = quat_rotate(&d, &q_ref);
                    *r = [p[0] + origin[0], p[1] + origin[1], p[2] + origin[2]];
                }
            }
        }
        self.generation += 1;
    }

    /// At a neighbor build or a run set-up: the surface properties again from the nodes,
    /// and the nodes noted (moving meshes only; a mesh at rest keeps what it has).
    pub fn rebuilt(&mut self) {
        if self.movers.is_empty() {
            return;
        }
        self.mesh.refresh_surface();
        self.nodes_at_build.clone_from(&self.mesh.nodes);
    }

    /// Whether a node is farther than `half_skin` from where it was at the last build.
    pub fn moved_beyond(&self, half_skin: f64) -> bool {
        super::moved_beyond(&self.nodes_at_build, &self.mesh.nodes, half_skin)
    }

    /// The wall velocity at the point with barycentric coordinates `bary` of triangle
    /// `tri` (zero at rest): `Σ_k bary_k v_k`, summed in LIGGGHTS's order.
    pub fn velocity_at(&self, tri: usize, bary: &V3) -> V3 {
        match &self.node_velocity {
            None => [0.0; 3],
            Some(v) => {
                let v = &v[tri];
                std::array::from_fn(|d| bary[0] * v[0][d] + bary[1] * v[1][d] + bary[2] * v[2][d])
            }
        }
    }
}

/// Triangles per thread below which a mesh is turned on fewer threads (turning a
/// triangle takes some 10 ns; a call on the workers a few microseconds).
const MIN_TRIANGLES_PER_THREAD: usize = if cfg!(test) { 4 } else { 2048 };

/// Lanes of [`rotate_all`].
const LANES: usize = 4;

/// Rotate every vector of `vs` by the unit quaternion `q`, with the operations of
/// [`quat_rotate`] in its order (so the same bits), four vectors at a time in lanes.
#[inline(always)]
fn rotate_all(vs: &mut [V3], q: &[f64; 4]) {
    let mut chunks = vs.chunks_exact_mut(LANES);
    let (q0, q1, q2, q3) = (q[0], q[1], q[2], q[3]);
    let (n1, n2, n3) = (-q1, -q2, -q3);
    for chunk in &mut chunks {
        let x: [f64; LANES] = std::array::from_fn(|l| chunk[l][0]);
        let y: [f64; LANES] = std::array::from_fn(|l| chunk[l][1]);
        let z: [f64; LANES] = std::array::from_fn(|l| chunk[l][2]);
        let mut out = [[0.0; 3]; LANES];
        for l in 0..LANES {
            // t = q (0, v)
            let t0 = q0 * 0.0 - q1 * x[l] - q2 * y[l] - q3 * z[l];
            let t1 = q0 * x[l] + 0.0 * q1 + q2 * z[l] - q3 * y[l];
            let t2 = q0 * y[l] + 0.0 * q2 + q3 * x[l] - q1 * z[l];
            let t3 = q0 * z[l] + 0.0 * q3 + q1 * y[l] - q2 * x[l];
            // the vector part of t q*
            out[l] = [
                t0 * n1 + q0 * t1 + t2 * n3 - t3 * n2,
                t0 * n2 + q0 * t2 + t3 * n1 - t1 * n3,
                t0 * n3 + q0 * t3 + t1 * n2 - t2 * n1,
            ];
        }
        chunk.copy_from_slice(&out);
    }
    for v in chunks.into_remainder() {
        *v = quat_rotate(v, q);
    }
}

/// All meshes, in the order their fixes were defined.
#[derive(Clone, Debug, Default)]
pub struct Meshes {
    walls: Vec<MeshWall>,
}

impl Meshes {
    /// The mesh of fix `id`.
    pub fn get(&self, id: &str) -> Option<&MeshWall> {
        self.walls.iter().find(|m| m.fix_id == id)
    }

    /// The mesh of fix `id`, to change.
    pub fn get_mut(&mut self, id: &str) -> Option<&mut MeshWall> {
        self.walls.iter_mut().find(|m| m.fix_id == id)
    }

    /// Add a mesh (one of the same fix ID is replaced in place).
    pub fn insert(&mut self, wall: MeshWall) {
        match self.walls.iter_mut().find(|m| m.fix_id == wall.fix_id) {
            Some(old) => *old = wall,
            None => self.walls.push(wall),
        }
    }

    /// Take out the mesh of fix `id` (nothing if there is none).
    pub fn remove(&mut self, id: &str) {
        self.walls.retain(|m| m.fix_id != id);
    }

    /// The meshes, in definition order.
    pub fn iter(&self) -> impl Iterator<Item = &MeshWall> {
        self.walls.iter()
    }

    /// The number of meshes.
    pub fn len(&self) -> usize {
        self.walls.len()
    }

    /// Whether there is no mesh.
    pub fn is_empty(&self) -> bool {
        self.walls.is_empty()
    }

    /// Before a force computation: the loads of the meshes (`fix mesh/surface/stress`)
    /// start from zero.
    pub fn zero_loads(&mut self) {
        for l in self.walls.iter_mut().filter_map(|m| m.load.as_mut()) {
            l.force = [0.0; 3];
            l.torque = [0.0; 3];
        }
    }

    /// At a neighbor build or run set-up (see [`MeshWall::rebuilt`]).
    pub fn rebuilt(&mut self) {
        self.walls.iter_mut().for_each(MeshWall::rebuilt);
    }

    /// At a build at `step`: a warning (once per mesh) for each moving mesh with triangle
    /// centres outside the box `lo`..`hi` in a dimension whose faces are `checked` (fixed
    /// or periodic), where LIGGGHTS stops ("Mesh elements have been lost / left the
    /// domain"); granroast goes on (the walls do not need the box).
    pub fn left_the_box(&mut self, lo: V3, hi: V3, checked: [bool; 3], step: i64) -> Vec<String> {
        let mut out = Vec::new();
        for m in self
            .walls
            .iter_mut()
            .filter(|m| !m.movers.is_empty() && !m.warned_outside)
        {
            let outside = m
                .mesh
                .center
                .iter()
                .filter(|c| (0..3).any(|d| checked[d] && (c[d] < lo[d] || c[d] >= hi[d])))
                .count();
            if outside > 0 {
                m.warned_outside = true;
                out.push(format!(
                    "mesh {} has moved {outside} triangle centre(s) out of the box by step {step}: LIGGGHTS stops here (\"Mesh elements have been lost / left the domain\"); granroast goes on, the particles that follow them out are lost",
                    m.fix_id
                ));
            }
        }
        out
    }

    /// On a step without a build: whether a moving mesh has a node farther than half the
    /// `skin` from where it was at the last build (the next step then rebuilds).
    pub fn moved_too_far(&self, skin: f64) -> bool {
        self.walls
            .iter()
            .any(|m| !m.movers.is_empty() && m.moved_beyond(0.5 * skin))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{Options, RawTriangle};

    /// A fan of 40 triangles about the y axis, rotating with a linear mover before it.
    fn drum() -> MeshWall {
        let raw: Vec<RawTriangle> = (0..40)
            .map(|k| {
                let a = |j: usize| 2.0 * std::f64::consts::PI * j as f64 / 40.0;
                let p = |j: usize, y: f64| [0.05 * a(j).cos(), y, 0.05 * a(j).sin()];
                RawTriangle {
                    nodes: [p(k, -0.02), p(k + 1, -0.02), p(k + 1, 0.02)],
                    line: k + 1,
                }
            })
            .collect();
        let opt = Options::default();
        let (mut m, _) = Mesh::from_triangles("d", &raw, &opt);
        m.build(&opt, None).unwrap();
        let mut w = MeshWall::new("d", m, 1, None);
        w.movers.push(Mover {
            fix_id: "slide".into(),
            reference: None,
        });
        w.movers.push(Mover {
            fix_id: "turn".into(),
            reference: Some([0.001, 0.0, -0.002]),
        });
        w
    }

    fn bits(w: &MeshWall) -> Vec<u64> {
        let m = &w.mesh;
        let vs = m.nodes.iter().flatten().chain(m.edge_vec.iter().flatten());
        let vs = vs
            .chain(m.edge_norm.iter().flatten())
            .chain(&m.normal)
            .chain(&m.center);
        let refs = w.movers.iter().filter_map(|m| m.reference);
        vs.chain(refs.collect::<Vec<_>>().iter())
            .flat_map(|v| v.map(f64::to_bits))
            .collect()
    }

    #[test]
    fn a_mesh_turned_on_the_threads_is_the_mesh_turned_on_one() {
        let mut runs = Vec::new();
        for threads in [1, 2, 3] {
            let workers = crate::parallel::Workers::new(threads);
            let mut w = drum();
            for _ in 0..50 {
                w.translate(0, [1e-5, 0.0, 2e-6]);
                let origin = w.movers[1].reference.unwrap();
                w.rotate(1, 0.01, [0.0, 1.0, 0.0], origin, &workers);
            }
            runs.push(bits(&w));
        }
        assert_ne!(bits(&drum()), runs[0], "the mesh moved");
        assert!(runs[1] == runs[0], "2 threads differ");
        assert!(runs[2] == runs[0], "3 threads differ");
    }

    #[test]
    fn the_rotation_in_lanes_gives_the_bits_of_the_quaternion_product() {
        let q = [0.9, 0.1, -0.3, 0.2];
        let inv = 1.0 / q.iter().map(|x| x * x).sum::<f64>().sqrt();
        let q = q.map(|x| x * inv);
        let mut vs: Vec<V3> = (0..11)
            .map(|k| {
                [
                    k as f64 * 0.3 - 1.0,
                    0.7 - k as f64 * 0.11,
                    (k * k) as f64 * 0.01,
                ]
            })
            .collect();
        let want: Vec<V3> = vs.iter().map(|v| quat_rotate(v, &q)).collect();
        rotate_all(&mut vs, &q);
        for (a, b) in vs.iter().zip(&want) {
            assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits));
        }
    }
}
