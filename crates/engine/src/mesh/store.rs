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

/// What `fix mesh/surface/stress` keeps of a mesh (LIGGGHTS 3.8.0
/// `FixMeshSurfaceStress`, read off its source and measured):
///
/// * the total force and torque of the last force computation: each contact adds `-f`
///   (`f` the force it added to the particle, as the particle's force after less before)
///   and `(c - r) × (-f)`, `c = x + δ` the contact point and `r` the reference point;
/// * per triangle (`stress on`), the force `F_t = Σ (-f)` of its contacts in the last force
///   computation (element property `f`, summed in ascending particle order), and at each
///   step's `final_integrate` the normal and shear stress from it, with `n̂` the unit
///   normal and `A` the area:
///   `σ_n = |F_t · n̂| (1/A)`, `σ_t = |F_t - n̂ (F_t · n̂)| (1/A)`
///   (`sigma_n`, `sigma_t`; zero until the first step);
/// * per triangle (`wear finnie`, needs `stress on`: LIGGGHTS adds no contact to a mesh
///   that does not track stress), the Finnie wear ([`Wear`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshLoad {
    /// `stress on`: the wall adds its contacts (with `stress off` only `wear` is kept,
    /// and stays zero).
    pub stress: bool,
    /// The reference point of the torque; it moves with the mesh.
    pub reference: V3,
    /// The total force on the mesh.
    pub force: V3,
    /// The total torque about the reference point.
    pub torque: V3,
    /// Per triangle: the force of its contacts in the last force computation.
    pub tri_force: Vec<V3>,
    /// Per triangle: the normal stress at the last `final_integrate`.
    pub sigma_n: Vec<f64>,
    /// Per triangle: the shear stress at the last `final_integrate`.
    pub sigma_t: Vec<f64>,
    /// `wear finnie`.
    pub wear: Option<Wear>,
}

/// The per-triangle Finnie wear of `fix mesh/surface/stress ... wear finnie` (LIGGGHTS
/// 3.8.0 `FixMeshSurfaceStress::add_particle_contribution`). For a contact of a particle
/// at `x` with velocity `v`, contact point `c = x + δ`, wall velocity `v_w`, and `-f` the
/// force on the mesh:
///
/// ```text
/// d = c - x,  u = v - v_w                      no wear when d · u < 0 or |u| < 1e-7
/// sin γ = min(1, |u · n̂| / |u|),   cos γ = min(1, |u × n̂| / |u|)
/// E = 0.33333 cos²γ                  if cos γ < 1e-4 or 3 sin γ > cos γ
/// E = 2 sin γ cos γ - 3 sin²γ        otherwise
/// E = E (2 k |u| |f|),   wear_step += (E Δt) / A
/// ```
///
/// `k` the `k_finnie` of (wall type, particle type), `Δt` the time step and `A` the
/// triangle's area. (The `FixMeshSurfaceStress` source in LIGGGHTS-PUBLIC adds `E / A`;
/// the 3.8.0 program, like its later `MeshModuleStress`, adds `E Δt / A`: measured.)
/// Each step's `final_integrate` adds
/// `wear_step` to `total` and zeroes it; the force computation of a run's set-up adds
/// to `wear_step` only, which the next step's force computation clears first, so it
/// never counts.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Wear {
    /// `k_finnie`, row-major `ntypes x ntypes` (empty until the run set-up reads it).
    pub k_finnie: Vec<f64>,
    /// The number of atom types of the table.
    pub ntypes: usize,
    /// Per triangle: the wear summed over the steps.
    pub total: Vec<f64>,
    /// Per triangle: the wear of the current step.
    pub step: Vec<f64>,
}

impl Wear {
    /// Zero wear on `n` triangles.
    pub fn new(n: usize) -> Self {
        Wear {
            k_finnie: Vec::new(),
            ntypes: 0,
            total: vec![0.0; n],
            step: vec![0.0; n],
        }
    }

    /// `k_finnie` of the wall type and particle type (0-based).
    pub fn k(&self, wall_type: usize, particle_type: usize) -> f64 {
        self.k_finnie
            .get(wall_type * self.ntypes + particle_type)
            .copied()
            .unwrap_or(0.0)
    }

    /// The wear increment `E Δt / A` of one contact (see the type's doc), or None for none.
    #[allow(clippy::too_many_arguments)]
    pub fn increment(
        &self,
        x: &V3,
        point: &V3,
        v: &V3,
        v_wall: &V3,
        frc: &V3,
        normal: &V3,
        area: f64,
        k: f64,
        dt: f64,
    ) -> Option<f64> {
        use super::{cross, dot, mag, sub};
        let c = sub(point, x);
        let u = sub(v, v_wall);
        if dot(&c, &u) < 0.0 {
            return None;
        }
        let u_mag = mag(&u);
        if 0.0000001 > u_mag {
            return None;
        }
        let sin_g = (liggghts_abs(dot(&u, normal)) / u_mag).min(1.0);
        let cos_g = (liggghts_abs(mag(&cross(&u, normal))) / u_mag).min(1.0);
        let mut e = if cos_g < 1e-4 || 3.0 * sin_g > cos_g {
            0.33333 * cos_g * cos_g
        } else {
            let sin_2g = 2.0 * sin_g * cos_g;
            sin_2g - 3.0 * sin_g * sin_g
        };
        e *= 2.0 * k * u_mag * mag(frc);
        Some(e * dt / area)
    }
}

/// `|x|` as LIGGGHTS's `MathExtraLiggghts::abs` takes it: `-x` for `x < 0`, else `x`, so
/// `-0` stays `-0` (a triangle without contacts whose normal has no positive component
/// has `σ_n = -0`, which LIGGGHTS writes as `-0`).
fn liggghts_abs(x: f64) -> f64 {
    if x < 0.0 {
        -x
    } else {
        x
    }
}

impl MeshLoad {
    /// The load of a mesh of `n` triangles (`stress` on or off, with or without wear).
    pub fn new(n: usize, reference: V3, stress: bool, wear: bool) -> Self {
        let per = |on: bool| if on { vec![0.0; n] } else { Vec::new() };
        MeshLoad {
            stress,
            reference,
            tri_force: if stress {
                vec![[0.0; 3]; n]
            } else {
                Vec::new()
            },
            sigma_n: per(stress),
            sigma_t: per(stress),
            wear: wear.then(|| Wear::new(n)),
            ..Default::default()
        }
    }

    /// Before a force computation: the totals, the triangle forces and the step's wear
    /// start from zero.
    pub fn zero(&mut self) {
        self.force = [0.0; 3];
        self.torque = [0.0; 3];
        self.tri_force.iter_mut().for_each(|f| *f = [0.0; 3]);
        if let Some(w) = &mut self.wear {
            w.step.iter_mut().for_each(|s| *s = 0.0);
        }
    }

    /// A step's `final_integrate`: the step's wear goes into the total, and the stresses
    /// follow from the triangle forces (see the type's doc).
    pub fn finish_step(&mut self, mesh: &super::Mesh) {
        if let Some(w) = &mut self.wear {
            for (t, s) in w.total.iter_mut().zip(w.step.iter_mut()) {
                *t += *s;
                *s = 0.0;
            }
        }
        if !self.stress {
            return;
        }
        for (i, f) in self.tri_force.iter().enumerate() {
            let n = &mesh.normal[i];
            let inv_area = 1.0 / mesh.area[i];
            let sn = super::dot(f, n);
            let tangential = [f[0] - n[0] * sn, f[1] - n[1] * sn, f[2] - n[2] * sn];
            let st = super::mag(&tangential);
            self.sigma_n[i] = liggghts_abs(sn) * inv_area;
            self.sigma_t[i] = liggghts_abs(st) * inv_area;
        }
    }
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
    /// start from zero ([`MeshLoad::zero`]).
    pub fn zero_loads(&mut self) {
        for l in self.walls.iter_mut().filter_map(|m| m.load.as_mut()) {
            l.zero();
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
