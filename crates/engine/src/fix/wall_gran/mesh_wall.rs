//! `fix ID group wall/gran model ... tangential ... mesh n_meshes N meshes M1 ... MN
//! [contact_area ...] [model options]`: the particles of the group collide with the
//! triangles of the meshes of `fix mesh/surface` (see [`crate::mesh`]), as in LIGGGHTS 3.8.0
//! (`FixWallGran::post_force_mesh`; facts read off it and measured).
//!
//! The particles that see a mesh are those of the group of its `fix mesh/surface`; the
//! wall's own group is not used (as in LIGGGHTS 3.8.0, measured; granroast warns when it
//! is not `all`). Each step, for each mesh in the order
//! listed and each of its triangles in ascending index, each particle listed near the
//! triangle at the last neighbor build
//! ([`crate::mesh::near`]) is tested: the closest point of the triangle to the centre `x`
//! ([`crate::mesh::geometry::closest_point`]; a point on an inactive edge or corner gives
//! no contact) at distance `d` touches when `d - r <= 0`. The contact then goes through
//! the contact history of the particle with the mesh ([`super::mesh_history`]: one contact
//! over a flat surface made of several triangles, and the tangential history carried from
//! one of them to the next), and the contact model is the walls' one (see
//! [`crate::contact`]) with
//!
//! ```text
//! delta = x - closest,   overlap = r - d,   meff = m,   v_wall = Σ_k β_k v_k
//! ```
//!
//! `β` the barycentric coordinates of the contact point and `v_k` the node velocities of a
//! moving mesh (zero at rest), and the material of the mesh's atom type. The force and
//! torque are added to the particle in that order, so a particle touching several
//! triangles gets their forces in LIGGGHTS's order and sum. granroast computes it particle
//! by particle (each particle's triangles in the same order), which is the same sum.
//!
//! Heat: a mesh with `temperature T` (given to `fix mesh/surface`) conducts heat with a
//! heat fix exactly like a primitive wall with that temperature (`contact_area` of this
//! fix); the per-particle `wallHeattransferCoeff` of `store_contact_data` takes the
//! coefficient of the particle's last contact, as LIGGGHTS assigns it. As for primitive
//! walls, the set-up forces of the wall's first run carry no heat (LIGGGHTS turns wall
//! conduction on at the end of that set-up).
//!
//! Differences from LIGGGHTS: the `temperature` keyword, which LIGGGHTS ignores for mesh
//! walls, is accepted with a warning; several `wall/gran ... mesh` fixes may coexist
//! (LIGGGHTS allows one, but that one may list several meshes).

use super::mesh_history::Contacts;
use crate::contact::{ContactModel, MaterialTable, WallContact};
use crate::error::{InputError, Result};
use crate::fix::{Fix, FixHeader, Hooks};
use crate::heat::AreaMode;
use crate::heat::Conduction;
use crate::mesh::geometry::{closest_point, Region};
use crate::mesh::near::TriangleGrid;
use crate::mesh::{MeshWall, V3};
use crate::parallel::{split_at_bounds as split, Bounds, PerThread};
use crate::particles::Particles;
use crate::script::cursor::Seen;
use crate::script::Args;
use crate::timing::Part;
use crate::world::World;
use std::collections::HashMap;
use std::ops::Range;

/// A mesh wall.
pub struct WallGranMesh {
    header: FixHeader,
    model: ContactModel,
    material: Option<MaterialTable>,
    /// The fix IDs of the meshes, in the order listed.
    mesh_ids: Vec<String>,
    /// Contact area of wall conduction.
    area: AreaMode,
    /// Per mesh: its triangle grid, with the serial and generation of the mesh it was made
    /// for ([`MeshWall::serial`], [`MeshWall::generation`]).
    grids: Vec<Option<(u64, u64, TriangleGrid)>>,
    /// The near particles (indices, ascending) at the last build, and their tags.
    near: Vec<u32>,
    near_tags: Vec<i64>,
    /// Where the triangles of (near particle `n`, mesh `k`) start in `tris`, at
    /// `n * meshes + k` (one more entry at the end).
    start: Vec<u32>,
    /// The near triangles, ascending for each near particle and mesh.
    tris: Vec<u32>,
    /// The contacts of (near particle, mesh), indexed like `start`.
    contacts: Vec<Contacts>,
    /// `neighbor.builds` when the lists were made.
    near_build: Option<u64>,
    /// The load (force on the mesh, torque about its reference point) of (near particle,
    /// mesh), indexed like `contacts`, when a mesh has one (`fix mesh/surface/stress`;
    /// else empty): summed in particle order after the threads, so the same bits on any
    /// number of them.
    loads: Vec<[f64; 6]>,
    /// Per thread, the contacts with the triangles of meshes that keep per-triangle loads
    /// (`stress on`), in particle order: added to the triangles after the threads, thread
    /// by thread, so the same sums on any number of them.
    tri_loads: Vec<Vec<TriLoad>>,
    /// Contacts read from a restart file, by particle tag, until the first build.
    restored: HashMap<i64, Vec<Contacts>>,
    warned_no_heat: bool,
    /// Whether the wall conducts heat yet (from the end of its first run set-up on, as in
    /// LIGGGHTS: see the primitive walls).
    heat_ready: bool,
}

/// Parse the rest of a `wall/gran` line from `mesh` on (`model` and `seen` from the part
/// before it).
pub fn create(
    w: &mut World,
    header: FixHeader,
    args: &mut Args,
    mut model: ContactModel,
    mut seen: Seen,
) -> Result<Box<dyn Fix>> {
    if !args.eat("n_meshes") {
        return Err(args.error_next("expected 'n_meshes N' (how many meshes) after mesh"));
    }
    let count = args.positive("number of meshes")?;
    if !args.eat("meshes") {
        return Err(args.error_next(format!(
            "expected 'meshes' and the {count} fix ID(s) of fix mesh/surface after n_meshes {count}"
        )));
    }
    let mut mesh_ids: Vec<String> = Vec::new();
    for k in 0..count {
        let word = match args.peek() {
            Some(word) => word,
            None => {
                return Err(args.error_next(format!(
                    "n_meshes {count} but only {k} mesh ID(s) given: expected {} more fix mesh/surface ID(s)",
                    count - k
                )))
            }
        };
        let Some(mesh) = w.meshes.get(&word.text) else {
            let msg = format!(
                "{} is not the ID of a fix mesh/surface defined before (n_meshes {count} expects {count} mesh ID(s){})",
                word.text,
                if w.meshes.is_empty() {
                    String::new()
                } else {
                    let ids: Vec<&str> = w.meshes.iter().map(|m| m.fix_id.as_str()).collect();
                    format!("; defined: {}", ids.join(", "))
                }
            );
            return Err(InputError::at(word.span.clone(), msg));
        };
        if mesh_ids.contains(&mesh.fix_id) {
            return Err(InputError::at(
                word.span.clone(),
                format!("mesh {} is listed twice", word.text),
            ));
        }
        mesh_ids.push(mesh.fix_id.clone());
        args.word("mesh ID")?;
    }
    let mut area = AreaMode::Overlap;
    loop {
        model.parse_options(args, &mut seen)?;
        if args.is_done() {
            break;
        }
        let at = args.position();
        let kw = args.word("wall keyword")?;
        match kw.text.as_str() {
            "contact_area" => {
                area = match args.choice(
                    "wall contact_area mode",
                    &["overlap", "constant", "projection"],
                )? {
                    "overlap" => AreaMode::Overlap,
                    "projection" => AreaMode::Projection,
                    _ => {
                        AreaMode::Constant(args.f64_where("contact area", "positive", |v| v > 0.0)?)
                    }
                };
            }
            "temperature" => {
                args.f64_where("wall temperature", ">= 0 K", |v| v >= 0.0)?;
                w.warnings.push(format!(
                    "fix {} wall/gran: 'temperature' is ignored for a mesh wall, as in LIGGGHTS: give the temperature to fix mesh/surface",
                    header.id
                ));
            }
            "shear" | "wiggle" | "rotate" => {
                return Err(args.error_last(format!(
                    "fix wall/gran keyword '{}' is for primitive walls only: move a mesh with fix move/mesh",
                    kw.text
                )));
            }
            "n_meshes" | "meshes" => {
                return Err(args.error_last(format!(
                    "'{}' given again: n_meshes {count} meshes ... lists the meshes once",
                    kw.text
                )));
            }
            "store_force"
            | "store_force_contact"
            | "store_force_contact_stress"
            | "track_energy" => {
                return Err(args.error_last(format!(
                    "fix wall/gran keyword '{}' is not supported yet by granroast",
                    kw.text
                )));
            }
            other => {
                return Err(args.error_last(format!(
                    "unknown fix wall/gran keyword '{other}' for a mesh wall: expected contact_area or a model option of the wall's model (tangential_damping, limitForce, ...)"
                )));
            }
        }
        seen.given(args, at);
    }
    w.warnings.extend(seen.take_warnings());
    if header.group_name != "all" {
        w.warnings.push(format!(
            "fix {} wall/gran: a mesh wall does not use its group ({}), as in LIGGGHTS: the group of each mesh's fix mesh/surface says which particles touch it",
            header.id, header.group_name
        ));
    }
    let n = mesh_ids.len();
    Ok(Box::new(WallGranMesh {
        header,
        model,
        material: None,
        mesh_ids,
        area,
        grids: vec![None; n],
        near: Vec::new(),
        near_tags: Vec::new(),
        start: vec![0],
        tris: Vec::new(),
        contacts: Vec::new(),
        loads: Vec::new(),
        tri_loads: Vec::new(),
        near_build: None,
        restored: HashMap::new(),
        warned_no_heat: false,
        heat_ready: false,
    }))
}

impl WallGranMesh {
    /// The meshes, in the order listed (those that no longer exist are left out; `init`
    /// stops a run before that can happen).
    fn meshes<'w>(&self, w: &'w World) -> Vec<Option<&'w MeshWall>> {
        self.mesh_ids.iter().map(|id| w.meshes.get(id)).collect()
    }

    /// Make the near lists for the current neighbor build, if not made yet: each particle
    /// with the triangles within `r + skin` of each mesh whose group it is in, its contacts
    /// taken along by tag.
    fn update_near(&mut self, w: &World) {
        let builds = w.neighbor.builds;
        if self.near_build == Some(builds) {
            return;
        }
        let nm = self.mesh_ids.len();
        let mut old: HashMap<i64, Vec<Contacts>> = std::mem::take(&mut self.restored);
        let mut contacts = std::mem::take(&mut self.contacts).into_iter();
        for &tag in &self.near_tags {
            let row: Vec<Contacts> = contacts.by_ref().take(nm).collect();
            if row.iter().any(|c| !c.is_empty()) {
                old.insert(tag, row);
            }
        }
        let p = &w.particles;
        let skin = w.neighbor.settings.skin;
        let rmax = p.radius[..p.nlocal].iter().copied().fold(0.0, f64::max);
        let meshes = self.meshes(w);
        // a moving mesh may come up to half the skin (and one step's move) closer before
        // the next build, as a particle may: its triangles are listed from farther off
        let reach_of = |m: &MeshWall| {
            if m.movers.is_empty() {
                skin
            } else {
                1.5 * skin
            }
        };
        let mut replaced = vec![false; nm];
        for (k, (grid, mesh)) in self.grids.iter_mut().zip(&meshes).enumerate() {
            let Some(mesh) = mesh else {
                *grid = None;
                continue;
            };
            let reach = rmax + reach_of(mesh);
            // a moving mesh's grid serves for a while (see `TriangleGrid::serves`)
            let made_for = if mesh.movers.is_empty() {
                reach
            } else {
                2.0 * reach
            };
            match grid {
                Some((serial, generation, g)) if *serial == mesh.serial => {
                    let same = *generation == mesh.generation && g.reach >= reach;
                    if !same && !g.serves(&mesh.mesh, reach) {
                        g.rebuild(&mesh.mesh, made_for);
                    }
                    *generation = mesh.generation;
                }
                _ => {
                    // a new mesh (or one defined again under its ID): its old contacts go
                    replaced[k] = grid.is_some();
                    let g = TriangleGrid::build(&mesh.mesh, made_for);
                    *grid = Some((mesh.serial, mesh.generation, g));
                }
            }
        }
        if replaced.iter().any(|&r| r) {
            for row in old.values_mut() {
                for (c, &r) in row.iter_mut().zip(&replaced) {
                    if r {
                        *c = Contacts::default();
                    }
                }
            }
        }
        self.near.clear();
        self.near_tags.clear();
        self.start.clear();
        self.start.push(0);
        self.tris.clear();
        let mut rows: Vec<Contacts> = Vec::new();
        for i in 0..p.nlocal {
            let first = self.tris.len();
            for (grid, mesh) in self.grids.iter().zip(&meshes) {
                if let (Some((_, _, g)), Some(m)) = (grid, mesh) {
                    // the particles of the mesh fix's group see the mesh
                    if p.mask[i] & m.group != 0 {
                        g.near(&m.mesh, &p.x[i], p.radius[i], reach_of(m), &mut self.tris);
                    }
                }
                self.start.push(self.tris.len() as u32);
            }
            if self.tris.len() == first {
                self.start.truncate(self.start.len() - nm);
                continue;
            }
            self.near.push(i as u32);
            self.near_tags.push(p.tag[i]);
            let at = self.start.len() - 1 - nm;
            let mut row = old
                .remove(&p.tag[i])
                .unwrap_or_else(|| vec![Contacts::default(); nm]);
            for (k, c) in row.iter_mut().enumerate() {
                let (a, b) = (self.start[at + k] as usize, self.start[at + k + 1] as usize);
                c.rebuilt(&self.tris[a..b]);
            }
            rows.extend(row);
        }
        self.contacts = rows;
        self.near_build = Some(builds);
    }

    /// Compute the contacts and add their forces, torques and heat to the particles: the
    /// near particles cut into one range per thread, each particle's contacts computed
    /// on one thread in LIGGGHTS's order (the same bits for any number of threads).
    fn apply(&mut self, w: &mut World, update_history: bool) {
        let Some(mat) = self.material.take() else {
            return;
        };
        self.update_near(w);
        let nm = self.mesh_ids.len();
        let builds = w.neighbor.builds;
        let cond = w
            .conduction
            .as_ref()
            .filter(|c| c.enabled && self.heat_ready);
        let heat = cond.filter(|_| {
            self.mesh_ids
                .iter()
                .any(|id| w.meshes.get(id).is_some_and(|m| m.temperature.is_some()))
        });
        let sum_conductance = heat.is_some_and(|c| c.stability.due(builds));
        let cols = [
            heat.map(|c| c.flux),
            heat.filter(|_| sum_conductance).map(|c| c.conductance),
            heat.and_then(|c| c.wall_data),
        ];
        let p = &mut w.particles;
        let mut taken =
            cols.map(|c| c.map_or_else(Vec::new, |c| std::mem::take(&mut p.extra[c.0].data)));
        let mut f = std::mem::take(&mut p.f);
        let mut torque = std::mem::take(&mut p.torque);
        let loaded: Vec<bool> = self
            .mesh_ids
            .iter()
            .map(|id| w.meshes.get(id).is_some_and(stressed))
            .collect();
        self.loads.clear();
        if loaded.contains(&true) {
            self.loads.resize(self.contacts.len(), [0.0; 6]);
        }
        {
            let p = &w.particles;
            let meshes = self.meshes(w);
            let step = MeshStep {
                p,
                meshes: &meshes,
                model: &self.model,
                mat: &mat,
                area: self.area,
                heat: heat.map(|c| (c, p.values(c.temp))),
                hl: self.model.history_len(),
                dt: w.dt,
                update_history,
                near: &self.near,
                start: &self.start,
                tris: &self.tris,
            };
            let n = p.nlocal;
            let near = self.near.len();
            let threads = (near / MIN_NEAR_PER_THREAD).clamp(1, w.workers.threads().max(1));
            // the near particles' ranges, and the particle ranges they lie in
            let near_bounds: Bounds = (0..=threads).map(|t| t * near / threads).collect();
            let mut bounds: Bounds = near_bounds
                .iter()
                .map(|&b| self.near.get(b).map_or(n, |&i| i as usize))
                .collect();
            bounds[0] = 0;
            let width = |v: &Vec<f64>| usize::from(!v.is_empty());
            let [flux, g, wall_data] = &mut taken;
            let (wf, wg, ww) = (width(flux), width(g), width(wall_data));
            let near_cut: Bounds = near_bounds.iter().map(|&b| b * nm).collect();
            let wl = usize::from(!self.loads.is_empty());
            let mut loads = split(&mut self.loads, wl, &near_cut).into_iter();
            self.tri_loads
                .resize_with(threads.max(self.tri_loads.len()), Vec::new);
            self.tri_loads.iter_mut().for_each(Vec::clear);
            let mut tri_loads = self.tri_loads.iter_mut();
            let tasks = split(&mut f[..n], 1, &bounds)
                .into_iter()
                .zip(split(&mut torque[..n], 1, &bounds))
                .zip(split(flux.as_mut_slice(), wf, &bounds))
                .zip(split(g.as_mut_slice(), wg, &bounds))
                .zip(split(wall_data.as_mut_slice(), ww, &bounds))
                .zip(split(&mut self.contacts, 1, &near_cut))
                .zip(near_bounds.windows(2).zip(bounds.windows(2)))
                .map(
                    |((((((f, torque), flux), g), wall_data), contacts), (r, b))| MeshTask {
                        lo: b[0],
                        near: r[0]..r[1],
                        f,
                        torque,
                        flux,
                        g,
                        wall_data,
                        contacts,
                        loads: loads.next().unwrap_or_default(),
                        tri_loads: tri_loads.next(),
                    },
                );
            let tasks: PerThread<MeshTask<'_>> = tasks.collect();
            w.workers.run(tasks, |t| step.run(t));
        }
        // the meshes' loads, in particle order
        for (k, id) in self.mesh_ids.iter().enumerate() {
            let Some(load) = w
                .meshes
                .get_mut(id)
                .and_then(|m| m.load.as_mut())
                .filter(|l| l.stress)
            else {
                continue;
            };
            for row in self.loads.iter().skip(k).step_by(nm.max(1)) {
                for d in 0..3 {
                    load.force[d] += row[d];
                    load.torque[d] += row[3 + d];
                }
            }
            for c in self
                .tri_loads
                .iter()
                .flatten()
                .filter(|c| c.mesh == k as u32)
            {
                let f = &mut load.tri_force[c.tri as usize];
                for d in 0..3 {
                    f[d] += c.force[d];
                }
                if let (Some(wear), Some(inc)) = (&mut load.wear, c.wear) {
                    wear.step[c.tri as usize] += inc;
                }
            }
        }
        let p = &mut w.particles;
        p.f = f;
        p.torque = torque;
        for (c, v) in cols.into_iter().zip(taken) {
            if let Some(c) = c {
                p.extra[c.0].data = v;
            }
        }
        self.material = Some(mat);
    }
}

/// Whether a mesh keeps the loads of its contacts (`fix mesh/surface/stress`, `stress on`).
fn stressed(m: &MeshWall) -> bool {
    m.load.as_ref().is_some_and(|l| l.stress)
}

/// One contact's share of a triangle's load: the force on the mesh and the Finnie wear
/// increment (None: no wear, or the mesh does not track it).
#[derive(Clone, Copy, Debug)]
struct TriLoad {
    mesh: u32,
    tri: u32,
    force: V3,
    wear: Option<f64>,
}

/// Near particles per thread below which fewer threads are used.
const MIN_NEAR_PER_THREAD: usize = if cfg!(test) { 4 } else { 128 };

/// What every thread reads while computing a mesh wall's contacts.
struct MeshStep<'a> {
    p: &'a Particles,
    meshes: &'a [Option<&'a MeshWall>],
    model: &'a ContactModel,
    mat: &'a MaterialTable,
    area: AreaMode,
    /// The conduction model and the temperatures, when a mesh conducts heat.
    heat: Option<(&'a Conduction, &'a [f64])>,
    hl: usize,
    dt: f64,
    update_history: bool,
    near: &'a [u32],
    start: &'a [u32],
    tris: &'a [u32],
}

/// One thread's share: the near particles `near` (indices into the near list), which lie
/// in the particle range starting at `lo` whose columns the task holds (the heat ones
/// empty unless summed), and their contacts.
struct MeshTask<'a> {
    lo: usize,
    near: Range<usize>,
    f: &'a mut [[f64; 3]],
    torque: &'a mut [[f64; 3]],
    flux: &'a mut [f64],
    g: &'a mut [f64],
    wall_data: &'a mut [f64],
    contacts: &'a mut [Contacts],
    /// The loads of the task's rows (empty when no mesh has one).
    loads: &'a mut [[f64; 6]],
    /// Where the task puts its contacts' triangle loads.
    tri_loads: Option<&'a mut Vec<TriLoad>>,
}

impl MeshStep<'_> {
    /// The contacts of the task's near particles, each with each mesh in turn.
    fn run(&self, mut t: MeshTask<'_>) {
        let p = self.p;
        let nm = self.meshes.len();
        let first = t.near.start;
        for n in t.near.clone() {
            let i = self.near[n] as usize;
            let k = i - t.lo;
            let (x, r) = (p.x[i], p.radius[i]);
            for (m, mw) in self.meshes.iter().enumerate() {
                let Some(mw) = mw else {
                    continue;
                };
                let mesh = &mw.mesh;
                let row = n * nm + m;
                let contacts = &mut t.contacts[row - first * nm];
                contacts.mark();
                let (a, b) = (self.start[row] as usize, self.start[row + 1] as usize);
                for &tri in &self.tris[a..b] {
                    let Some(c) = closest_point(mesh, tri as usize, &x, true) else {
                        continue;
                    };
                    if c.distance - r > 0.0 {
                        continue;
                    }
                    let face = c.region == Region::Face;
                    let Some(slot) = contacts.touch(mesh, tri, face, self.hl) else {
                        continue;
                    };
                    let overlap = r - c.distance;
                    let contact = WallContact {
                        delta: [-c.delta[0], -c.delta[1], -c.delta[2]],
                        overlap,
                        radius: r,
                        mass: p.rmass[i],
                        v: p.v[i],
                        omega: p.omega[i],
                        v_wall: mw.velocity_at(tri as usize, &c.bary),
                        typei: p.kind[i] - 1,
                        wall_type: mw.atom_type - 1,
                        dt: self.dt,
                        update_history: self.update_history,
                    };
                    let out = self.model.wall(self.mat, &contact, contacts.history(slot));
                    let before = t.f[k];
                    for d in 0..3 {
                        t.f[k][d] += out.force_i[d];
                        t.torque[k][d] += out.torque_i[d];
                    }
                    if let (Some(l), false) = (&mw.load, t.loads.is_empty()) {
                        if l.stress {
                            // the force on the mesh: minus what the particle's force
                            // changed by; the torque about the reference point at the
                            // contact point
                            let frc: V3 = std::array::from_fn(|d| -(t.f[k][d] - before[d]));
                            let point: V3 = std::array::from_fn(|d| x[d] + c.delta[d]);
                            let r: V3 = std::array::from_fn(|d| point[d] - l.reference[d]);
                            let sums = &mut t.loads[row - first * nm];
                            let tq = crate::mesh::cross(&r, &frc);
                            for d in 0..3 {
                                sums[d] += frc[d];
                                sums[3 + d] += tq[d];
                            }
                            let wear = l.wear.as_ref().and_then(|wr| {
                                let ti = tri as usize;
                                wr.increment(
                                    &x,
                                    &point,
                                    &p.v[i],
                                    &contact.v_wall,
                                    &frc,
                                    &mesh.normal[ti],
                                    mesh.area[ti],
                                    wr.k(mw.atom_type - 1, p.kind[i] - 1),
                                    self.dt,
                                )
                            });
                            if let Some(out) = t.tri_loads.as_deref_mut() {
                                out.push(TriLoad {
                                    mesh: m as u32,
                                    tri,
                                    force: frc,
                                    wear,
                                });
                            }
                        }
                    }
                    if let (Some(tw), Some((cond, temp))) = (mw.temperature, self.heat) {
                        let hc = cond.wall_conductance(
                            r,
                            overlap,
                            p.kind[i] - 1,
                            mw.atom_type - 1,
                            self.area,
                        );
                        t.flux[k] += hc * (tw - temp[i]);
                        if !t.g.is_empty() {
                            t.g[k] += hc;
                        }
                        if !t.wall_data.is_empty() {
                            t.wall_data[k] = hc;
                        }
                    }
                }
                contacts.clean_up();
            }
        }
    }
}

/// What `compute wall/gran/local` reads of a mesh wall (read-only): the wall's model and
/// materials, its meshes, and per near particle and mesh the triangles listed at the last
/// neighbor build and the contacts of the last force computation.
pub struct LocalView<'a> {
    /// The wall's contact model.
    pub model: &'a ContactModel,
    /// Its material table (None before the first run).
    pub material: Option<&'a MaterialTable>,
    /// The fix IDs of its meshes, in the order listed.
    pub mesh_ids: &'a [String],
    /// Contact area of wall conduction.
    pub area: AreaMode,
    /// The near particles (indices, ascending).
    pub near: &'a [u32],
    start: &'a [u32],
    tris: &'a [u32],
    contacts: &'a [Contacts],
}

impl LocalView<'_> {
    /// The triangles of mesh `m` listed for near particle `n` (ascending).
    pub fn triangles(&self, n: usize, m: usize) -> &[u32] {
        let row = n * self.mesh_ids.len() + m;
        match (self.start.get(row), self.start.get(row + 1)) {
            (Some(&a), Some(&b)) => &self.tris[a as usize..b as usize],
            _ => &[],
        }
    }
    /// The history of the contact of near particle `n` with triangle `tri` of mesh `m`
    /// in the last force computation, None if there was none.
    pub fn history(&self, n: usize, m: usize, tri: u32) -> Option<&[f64]> {
        let c = self.contacts.get(n * self.mesh_ids.len() + m)?;
        c.slots
            .iter()
            .flatten()
            .find(|s| s.tri == tri)
            .map(|s| &s.hist[..])
    }
}

impl WallGranMesh {
    /// The wall as `compute wall/gran/local` reads it.
    pub fn local_view(&self) -> LocalView<'_> {
        LocalView {
            model: &self.model,
            material: self.material.as_ref(),
            mesh_ids: &self.mesh_ids,
            area: self.area,
            near: &self.near,
            start: &self.start,
            tris: &self.tris,
            contacts: &self.contacts,
        }
    }
}

impl Fix for WallGranMesh {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn as_mesh_wall(&self) -> Option<&WallGranMesh> {
        Some(self)
    }
    fn hooks(&self) -> Hooks {
        Hooks::POST_FORCE
    }
    fn part(&self) -> Part {
        Part::Walls
    }
    fn init(&mut self, w: &mut World) -> Result<()> {
        for id in &self.mesh_ids {
            if w.meshes.get(id).is_none() {
                return Err(InputError::new(format!(
                    "fix {} wall/gran: mesh {id} no longer exists (fix {id} was unfixed)",
                    self.header.id
                )));
            }
        }
        self.material = Some(super::wall_material(&self.header, &self.model, w)?);
        Ok(())
    }
    fn setup(&mut self, w: &mut World) {
        let hot = self
            .mesh_ids
            .iter()
            .filter_map(|id| w.meshes.get(id))
            .find(|m| m.temperature.is_some());
        if let (Some(m), None, false) = (hot, &w.conduction, self.warned_no_heat) {
            self.warned_no_heat = true;
            w.warnings.push(format!(
                "fix {} wall/gran: the temperature of mesh {} has no effect: no fix heat/gran/conduction (or heat/gran/roasting) conducts heat",
                self.header.id, m.fix_id
            ));
        }
        self.apply(w, false);
        self.heat_ready = true;
    }
    fn particles_changed(&mut self, _w: &mut World) {
        // the indices are stale; the contacts follow the particles by tag at the next look
        self.near_build = None;
    }
    fn post_force(&mut self, w: &mut World) {
        self.apply(w, true);
    }
    fn restart_state(&self, _w: &World) -> Option<Vec<f64>> {
        let nm = self.mesh_ids.len();
        let hl = self.model.history_len();
        let mut out = vec![nm as f64, hl as f64];
        let rows = self
            .near_tags
            .iter()
            .zip(self.contacts.chunks(nm.max(1)))
            .map(|(&t, r)| (t, r.to_vec()))
            .chain(self.restored.iter().map(|(&t, r)| (t, r.clone())));
        for (tag, row) in rows {
            for (k, c) in row.iter().enumerate() {
                let full: Vec<_> = c.slots.iter().flatten().collect();
                if full.is_empty() {
                    continue;
                }
                out.extend([tag as f64, k as f64, full.len() as f64]);
                for s in full {
                    out.push(s.tri as f64);
                    out.extend_from_slice(&s.hist);
                }
            }
        }
        Some(out)
    }
    fn restore_state(&mut self, _w: &mut World, state: &[f64]) {
        let nm = self.mesh_ids.len();
        let hl = self.model.history_len();
        if state.len() < 2 || state[0] as usize != nm || state[1] as usize != hl {
            // a different wall under the same ID: nothing to carry over
            return;
        }
        let mut at = 2;
        while at + 3 <= state.len() {
            let (tag, k, count) = (
                state[at] as i64,
                state[at + 1] as usize,
                state[at + 2] as usize,
            );
            at += 3;
            let row = self
                .restored
                .entry(tag)
                .or_insert_with(|| vec![Contacts::default(); nm]);
            for _ in 0..count {
                if at + 1 + hl > state.len() || k >= nm {
                    return;
                }
                row[k].slots.push(Some(super::mesh_history::Slot {
                    tri: state[at] as u32,
                    keep: true,
                    hist: state[at + 1..at + 1 + hl].iter().copied().collect(),
                }));
                at += 1 + hl;
            }
        }
        self.near_build = None;
    }
}

#[cfg(test)]
mod tests {
    use crate::contact_pass::tests::{packing_file, setup};

    /// A floor of 8 triangles at z = 0.012 through the first layer of the packing, with a
    /// ridge: two faces rising from y = 0.03 to y = 0.045 (z 0.02) and back.
    fn floor_stl() -> String {
        let mut s = String::from("solid t\n");
        let mut tri = |a: [f64; 3], b: [f64; 3], c: [f64; 3]| {
            s += "facet normal 0 0 1\nouter loop\n";
            for v in [a, b, c] {
                s += &format!("vertex {} {} {}\n", v[0], v[1], v[2]);
            }
            s += "endloop\nendfacet\n";
        };
        let (lo, hi, z) = (0.001, 0.084, 0.012);
        for (y0, y1) in [(lo, 0.03), (0.06, hi)] {
            tri([lo, y0, z], [hi, y0, z], [hi, y1, z]);
            tri([lo, y0, z], [hi, y1, z], [lo, y1, z]);
        }
        let ridge = 0.02;
        tri([lo, 0.03, z], [hi, 0.03, z], [hi, 0.045, ridge]);
        tri([lo, 0.03, z], [hi, 0.045, ridge], [lo, 0.045, ridge]);
        tri([lo, 0.045, ridge], [hi, 0.045, ridge], [hi, 0.06, z]);
        tri([lo, 0.045, ridge], [hi, 0.06, z], [lo, 0.06, z]);
        s + "endsolid t\n"
    }

    /// Forces, torques and every column after a few steps, as bits.
    fn state(threads: usize) -> Vec<u64> {
        let (dir, data) = packing_file(&format!("meshwall{threads}"), 8, 3);
        let stl = dir.join("floor.stl");
        std::fs::write(&stl, floor_stl()).unwrap();
        let mut sim = setup(&data, "model hertz tangential history", "", threads);
        sim.command(&format!(
            "fix cad all mesh/surface file {} type 2 temperature 450\n\
             fix w all wall/gran model hertz tangential history mesh n_meshes 1 meshes cad\n\
             fix integr all nve/sphere\nrun 5",
            stl.display()
        ))
        .unwrap_or_else(|e| panic!("{e}"));
        let p = &sim.world.particles;
        let mut out: Vec<u64> = Vec::new();
        for v in
            p.f.iter()
                .chain(&p.torque)
                .chain(&p.x)
                .chain(&p.v)
                .chain(&p.omega)
        {
            out.extend(v.iter().map(|x| x.to_bits()));
        }
        for c in &p.extra {
            out.extend(c.data.iter().map(|x| x.to_bits()));
        }
        let wall = sim
            .fixes
            .iter_mut()
            .find(|f| f.header().id == "w")
            .unwrap()
            .restart_state(&sim.world)
            .unwrap();
        assert!(wall.len() > 100, "few mesh contacts: {}", wall.len());
        out.extend(wall.iter().map(|x| x.to_bits()));
        let _ = std::fs::remove_dir_all(&dir);
        out
    }

    /// The floor as a stress mesh with wear: the per-triangle forces, stresses and wear
    /// after a few steps, as bits.
    fn loads(threads: usize) -> Vec<u64> {
        let (dir, data) = packing_file(&format!("meshwear{threads}"), 8, 3);
        let stl = dir.join("floor.stl");
        std::fs::write(&stl, floor_stl()).unwrap();
        let mut sim = setup(&data, "model hertz tangential history", "", threads);
        sim.command(&format!(
            "fix kf all property/global k_finnie peratomtypepair 2 1.0 0.5 0.5 2.0\n\
             fix cad all mesh/surface/stress file {} type 2 wear finnie\n\
             fix w all wall/gran model hertz tangential history mesh n_meshes 1 meshes cad\n\
             fix integr all nve/sphere\nrun 5",
            stl.display()
        ))
        .unwrap_or_else(|e| panic!("{e}"));
        let l = sim.world.meshes.get("cad").unwrap().load.as_ref().unwrap();
        let wear = &l.wear.as_ref().unwrap().total;
        assert!(
            wear.iter().filter(|&&x| x > 0.0).count() > 3,
            "little wear: {wear:?}"
        );
        let mut out: Vec<u64> = Vec::new();
        for v in l.tri_force.iter().chain([&l.force, &l.torque]) {
            out.extend(v.iter().map(|x| x.to_bits()));
        }
        for v in [&l.sigma_n, &l.sigma_t, wear] {
            out.extend(v.iter().map(|x| x.to_bits()));
        }
        let _ = std::fs::remove_dir_all(&dir);
        out
    }

    #[test]
    fn the_mesh_loads_and_wear_summed_after_the_threads_are_those_of_one_thread() {
        let one = loads(1);
        for threads in [2, 3] {
            assert!(loads(threads) == one, "{threads} threads differ from one");
        }
    }

    #[test]
    fn the_mesh_contacts_computed_on_the_threads_are_those_of_one_thread() {
        let one = state(1);
        for threads in [2, 3] {
            assert!(state(threads) == one, "{threads} threads differ from one");
        }
    }
}
