//! `fix ID group massflow/mesh mesh MESH vec_side vx vy vz [count once|multiple]
//! [point_at_outlet x y z [inside_out]] [file F | append F] [screen yes|no] [writeTime]
//! [delete_atoms yes|no]`: counts the particles of the group that pass through a mesh,
//! and their mass, as LIGGGHTS 3.8.0 does (`fix_massflow_mesh.cpp`; facts read off it and
//! measured on 3.8.0, see tests/data/liggghts/massflow_mesh).
//!
//! **Side.** With `vec_side`, the side of a particle at `x` is the sign of
//! `(x - p₀) · n`, `p₀` node 0 of triangle 0 and `n` its unit normal turned towards
//! `vec_side` (`n · vec_side < 0` flips it; `|n · vec_side| < 10⁻⁶`, with `vec_side` as
//! given, not normalised, is an error; the mesh must be planar): one plane for the whole
//! mesh, fixed when the fix is defined. With `point_at_outlet o`, each triangle `t` whose
//! closest point `q` to the particle is nearer than twice its radius (`|q - x| - r < r`,
//! edges and corners included) gives the side `(q - x) · (x - o)` (negated with
//! `inside_out`); farther triangles say nothing.
//!
//! **Counting.** Each step right after the drift (LIGGGHTS's `post_integrate`; here the
//! first thing of `pre_exchange`, which comes right after all `initial_integrate`s), for
//! each triangle in order and each particle of its list ([`neighlist`]: the group's
//! particles near the triangle at the last neighbor build) still in the group, with `s`
//! its side, `m` its marker (the per-particle value `massflow_ID`, -1 at first) and
//! "over" meaning that the centre projects onto the inside of the triangle (the
//! barycentric sign of `TriMesh::resolveTriSphereContactBary` is 7: every coordinate
//! above `-precision / (2 r_bound)`):
//!
//! * `m = 2` (counted, `count once`): nothing;
//! * `m = -1`: `m = 1` if `s > 0`, else `0` (first look: no count);
//! * `s ≤ 0`: `m = 0`;
//! * `s > 0`, not over: nothing;
//! * `s > 0`, over: if `m = 0` the particle is counted (mass and count, the file and
//!   screen lines, and with `delete_atoms` it is marked for deletion and `m = -1`); then,
//!   without `delete_atoms`, `m = 2` (`once`) or `1` (`multiple`).
//!
//! So a particle is counted when it steps from the side `≤ 0` to `> 0` with its centre
//! over a triangle whose list holds it; one that passes beside the triangles is seen
//! (its marker changes) but not counted. The step's masses are summed in that order,
//! then added to the total.
//!
//! **Global vector** (`f_ID[1..6]`): total mass, count, mass rate, count rate, deleted mass,
//! deleted count. The rates are `(M - M_last) / Δt` and `(N - N_last) / Δt` (0 when
//! `Δt = 0`): each step adds `dt` to a clock; the first read after a step (any element)
//! takes `Δt` = the clock and starts it again from 0, and the next step then notes
//! `M_last`, `N_last` before it counts. So they are the rates since the previous read
//! (a thermo line), and 0 at a run's first thermo line.
//!
//! **Deletion** (`delete_atoms yes`, needs `count once`): the marked particles are
//! deleted in the same `pre_exchange` when the step builds the neighbor lists (LIGGGHTS:
//! "at the next re-neighboring"); their mass and number go to elements 5 and 6.
//!
//! **Restart.** The state kept is LIGGGHTS's: total mass, clock, `M_last`, `N_last`,
//! deleted mass and count, not the count (it starts again from 0 after `read_restart`,
//! as in LIGGGHTS); the markers travel with the particles.

mod args;
pub mod neighlist;
mod report;

use super::{Checks, Fix, FixHeader, Hooks, PerParticle};
use crate::error::{InputError, Result};
use crate::mesh::geometry::{closest_point, Closest, Region};
use crate::mesh::{dot, sub, V3};
use crate::particles::{PropId, PropSpec};
use crate::script::{Args, Word};
use crate::world::World;
use args::Settings;
use neighlist::{ListSettings, MeshNeighbours};
use std::cell::Cell;
use std::io::Write;

/// The `|n · vec_side|` below which `vec_side` lies in the mesh plane (LIGGGHTS's 1e-6).
const IN_PLANE: f64 = 1e-6;

/// The mass-flow counter of one mesh.
pub struct MassflowMesh {
    header: FixHeader,
    s: Settings,
    /// The plane's point (node 0 of triangle 0) and its normal turned to `vec_side`.
    plane: (V3, V3),
    /// The per-particle marker `massflow_ID`.
    marker: PropId,
    lists: MeshNeighbours,
    /// `w.neighbor.builds` when the lists were made.
    built_at: Option<u64>,
    /// Between `init` and `setup` of a run: the set-up's `pre_exchange` counts nothing.
    in_setup: bool,
    tally: Tally,
    /// Atom IDs counted and waiting for deletion.
    doomed: Vec<i64>,
    /// The open file of `file`/`append`.
    out: Option<std::fs::File>,
    /// Atom ID to index (scratch for the lookups when the indices have changed).
    index_of: Vec<u32>,
}

/// The sums and the clock of the rates.
#[derive(Clone, Debug)]
struct Tally {
    mass: f64,
    count: i64,
    mass_last: f64,
    count_last: i64,
    mass_deleted: f64,
    count_deleted: i64,
    /// Time since the last read (LIGGGHTS `t_count_`).
    clock: Cell<f64>,
    /// The interval of the rates (LIGGGHTS `delta_t_`).
    interval: Cell<f64>,
    /// No read since the last step (LIGGGHTS `reset_t_count_`).
    unread: Cell<bool>,
}

/// `fix ID group massflow/mesh ...`.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let s = args::read(w, &header.id, args)?;
    let mesh = &w
        .meshes
        .get(&s.mesh.text)
        .ok_or_else(|| InputError::at(s.mesh.span.clone(), "the mesh is gone"))?
        .mesh;
    if mesh.is_empty() {
        return Err(InputError::at(
            s.mesh.span.clone(),
            format!("mesh {} has no triangles", s.mesh.text),
        ));
    }
    let point = mesh.nodes[0][0];
    let mut normal = mesh.normal[0];
    let side = s.side.as_ref().map_or([0.0; 3], |(v, _)| *v);
    let along = dot(&normal, &side);
    if s.outlet.is_none() {
        let word = s.side.as_ref().map(|(_, w)| w).unwrap_or(&s.mesh);
        if along.abs() < IN_PLANE {
            return Err(InputError::at(
                word.span.clone(),
                format!(
                    "vec_side lies in (or too close to) the plane of mesh {}: |n · vec_side| = {along:e} < 1e-6 (n = {normal:?}); point it to the side the particles are counted on",
                    s.mesh.text
                ),
            ));
        }
        // LIGGGHTS checks this when the run sets up; the mesh is built here already
        if mesh.check_planar().is_err() {
            return Err(InputError::at(
                s.mesh.span.clone(),
                format!(
                    "mesh {} is not planar: vec_side needs a planar mesh (use point_at_outlet for a curved one)",
                    s.mesh.text
                ),
            ));
        }
    }
    if along < 0.0 {
        normal = normal.map(|c| -c);
    }
    let name = format!("massflow_{}", header.id);
    let restored = header.restarted(w);
    let existed = w.particles.find(&name).is_some();
    let marker = w.particles.register(PropSpec {
        name,
        width: 1,
        default: -1.0,
        forward: false,
        reverse: false,
    });
    if existed && !restored {
        w.particles.values_mut(marker).fill(-1.0);
    }
    Ok(Box::new(MassflowMesh {
        header,
        s,
        plane: (point, normal),
        marker,
        lists: MeshNeighbours::default(),
        built_at: None,
        in_setup: false,
        tally: Tally {
            mass: 0.0,
            count: 0,
            mass_last: 0.0,
            count_last: 0,
            mass_deleted: 0.0,
            count_deleted: 0,
            clock: Cell::new(0.0),
            interval: Cell::new(0.0),
            unread: Cell::new(true),
        },
        doomed: Vec::new(),
        out: None,
        index_of: Vec::new(),
    }))
}

/// Whether the step being taken builds the neighbor lists (what `Neighbor::decide` will
/// answer after the `pre_exchange` fixes; LIGGGHTS's `pre_exchange` runs only then).
fn builds_this_step(w: &World) -> bool {
    let n = &w.neighbor;
    if n.force_rebuild {
        return true;
    }
    let s = &n.settings;
    let since = w.step - n.last_build;
    let allowed = since >= s.delay && since % s.every == 0;
    if !allowed {
        return false;
    }
    if !s.check {
        return true;
    }
    let nlocal = w.particles.nlocal;
    match n.check_due(w.step, nlocal) {
        Some(due) => due.moved(0, &w.particles.x[..nlocal]),
        // particles were added or removed since the build
        None => true,
    }
}

impl MassflowMesh {
    /// The settings of the mesh lists now.
    fn list_settings(&self, w: &World) -> Option<ListSettings> {
        let b = w.domain.bounds.as_ref()?;
        let shrink = w.domain.faces.iter().flatten().any(|f| {
            matches!(
                f,
                crate::domain::Face::Shrink | crate::domain::Face::ShrinkMin
            )
        });
        let moving = w
            .meshes
            .get(&self.s.mesh.text)
            .is_some_and(|m| !m.movers.is_empty());
        Some(ListSettings {
            lo: b.lo,
            hi: b.hi,
            cutoff: w.neighbor.cutoff(&w.particles),
            skin: w.neighbor.settings.skin,
            changing: moving || shrink,
        })
    }

    /// Make the mesh lists from the positions now.
    fn build_lists(&mut self, w: &World) {
        let Some(settings) = self.list_settings(w) else {
            return;
        };
        if let Some(m) = w.meshes.get(&self.s.mesh.text) {
            self.lists
                .build(&m.mesh, &w.particles, self.header.group, &settings);
        }
        self.built_at = Some(w.neighbor.builds);
    }

    /// The index of the owned particle with atom ID `tag`, listed at index `at`: still
    /// there, or found in the table of all (made once per call, when first needed:
    /// `table` says whether it was).
    fn locate(&mut self, w: &World, tag: i64, at: u32, table: &mut bool) -> Option<usize> {
        let p = &w.particles;
        let at = at as usize;
        if at < p.nlocal && p.tag[at] == tag {
            return Some(at);
        }
        if !*table {
            let owned = &p.tag[..p.nlocal];
            let max = owned.iter().copied().max().unwrap_or(0).max(0) as usize;
            self.index_of.clear();
            self.index_of.resize(max + 1, u32::MAX);
            for (i, &t) in owned.iter().enumerate() {
                if let Ok(t) = usize::try_from(t) {
                    self.index_of[t] = i as u32;
                }
            }
            *table = true;
        }
        let i = *self.index_of.get(usize::try_from(tag).ok()?)?;
        (i != u32::MAX).then_some(i as usize)
    }

    /// The side of particle `i` for triangle `t`, and whether its centre projects onto
    /// the inside of the triangle (None: the triangle says nothing).
    fn side(&self, w: &World, t: usize, i: usize) -> Option<(f64, bool)> {
        let p = &w.particles;
        let x = &p.x[i];
        let m = &w.meshes.get(&self.s.mesh.text)?.mesh;
        let inside = |c: &Closest| c.region == Region::Face;
        match self.s.outlet {
            None => {
                let c = closest_point(m, t, x, false)?;
                Some((dot(&sub(x, &self.plane.0), &self.plane.1), inside(&c)))
            }
            Some(o) => {
                // an inactive edge or corner is out of reach, as in LIGGGHTS
                let c = closest_point(m, t, x, true)?;
                let r = p.radius[i];
                if c.distance - r < r {
                    let d = dot(&c.delta, &sub(x, &o));
                    Some((if self.s.inside_out { -d } else { d }, inside(&c)))
                } else {
                    None
                }
            }
        }
    }

    /// One step's counting (LIGGGHTS `post_integrate`).
    fn count(&mut self, w: &mut World) -> Result<()> {
        let t = &mut self.tally;
        t.clock.set(t.clock.get() + w.dt);
        if !t.unread.get() {
            t.count_last = t.count;
            t.mass_last = t.mass;
            t.unread.set(true);
        }
        if w.meshes.get(&self.s.mesh.text).is_none() {
            return Ok(());
        }
        let lists = std::mem::take(&mut self.lists.lists);
        let mut mass = 0.0;
        let mut count = 0i64;
        let mut table = false;
        let mut lines = String::new();
        let once = self.s.once;
        let delete = self.s.delete.is_some();
        let col = self.marker;
        for (tri, list) in lists.iter().enumerate() {
            for &(tag, at) in list {
                let Some(i) = self.locate(w, tag, at, &mut table) else {
                    continue;
                };
                let p = &w.particles;
                if p.mask[i] & self.header.group == 0 {
                    continue;
                }
                let m = p.values(col)[i];
                if m == 2.0 {
                    continue;
                }
                let Some((side, inside)) = self.side(w, tri, i) else {
                    continue;
                };
                if m == -1.0 {
                    w.particles.values_mut(col)[i] = if side <= 0.0 { 0.0 } else { 1.0 };
                    continue;
                }
                if side <= 0.0 {
                    w.particles.values_mut(col)[i] = 0.0;
                    continue;
                }
                if !inside {
                    continue;
                }
                if m == 0.0 {
                    let p = &w.particles;
                    mass += p.rmass[i];
                    count += 1;
                    if self.s.screen {
                        w.notes.push(report::screen_line(p, i));
                    }
                    if self.out.is_some() {
                        let time = self.s.write_time.then_some(w.dt * w.step as f64);
                        lines.push_str(&report::file_line(p, i, time));
                    }
                    if delete {
                        // as LIGGGHTS: marked for deletion, the marker starts again
                        w.particles.values_mut(col)[i] = -1.0;
                        self.doomed.push(tag);
                    }
                }
                if !delete {
                    w.particles.values_mut(col)[i] = if once { 2.0 } else { 1.0 };
                }
            }
        }
        self.lists.lists = lists;
        self.tally.mass += mass;
        self.tally.count += count;
        if !lines.is_empty() {
            if let (Some(f), Some((name, _))) = (self.out.as_mut(), self.s.file.as_ref()) {
                f.write_all(lines.as_bytes()).map_err(|e| {
                    InputError::at(
                        name.span.clone(),
                        format!(
                            "fix {} (massflow/mesh) at step {}: cannot write {}: {e}",
                            self.header.id, w.step, name.text
                        ),
                    )
                })?;
            }
        }
        Ok(())
    }

    /// Delete the counted particles (LIGGGHTS `pre_exchange`, on a build step).
    fn delete_counted(&mut self, w: &mut World) {
        if self.doomed.is_empty() {
            return;
        }
        let p = &w.particles;
        let mut keep = vec![true; p.nlocal];
        let mut table = false;
        let doomed = std::mem::take(&mut self.doomed);
        let (mut mass, mut count) = (0.0, 0i64);
        for &tag in &doomed {
            if let Some(i) = self.locate(w, tag, u32::MAX, &mut table) {
                if keep[i] {
                    keep[i] = false;
                    mass += w.particles.rmass[i];
                    count += 1;
                }
            }
        }
        self.tally.mass_deleted += mass;
        self.tally.count_deleted += count;
        if count > 0 {
            w.delete_particles(&keep);
        }
    }
}

impl Fix for MassflowMesh {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::PRE_EXCHANGE | Hooks::END_OF_STEP
    }
    fn init(&mut self, w: &mut World) -> Result<()> {
        if w.meshes.get(&self.s.mesh.text).is_none() {
            return Err(InputError::new(format!(
                "fix {} (massflow/mesh): its mesh {} no longer exists (unfix {} removed it)",
                self.header.id, self.s.mesh.text, self.s.mesh.text
            )));
        }
        self.in_setup = true;
        Ok(())
    }
    fn setup(&mut self, w: &mut World) {
        self.in_setup = false;
        self.build_lists(w);
    }
    fn pre_exchange_keeps_particles(&self, w: &World) -> bool {
        // counting changes only the markers; deletion waits for a build step
        self.in_setup || self.s.delete.is_none() || !builds_this_step(w)
    }
    fn leaves_motion_alone(&self) -> bool {
        // its end of step reads positions only (to make the triangles' lists)
        true
    }
    fn pre_exchange(&mut self, w: &mut World) -> Result<()> {
        if self.in_setup {
            return Ok(());
        }
        self.count(w)?;
        if self.s.delete.is_some() && builds_this_step(w) {
            self.delete_counted(w);
        }
        Ok(())
    }
    fn end_of_step(&mut self, w: &mut World) {
        // the lists are made from the positions of the build (unchanged since)
        if self.built_at != Some(w.neighbor.builds) {
            self.build_lists(w);
        }
    }
    fn vector(&self, _w: &World, index: usize) -> Option<f64> {
        if !(1..=6).contains(&index) {
            return None;
        }
        let t = &self.tally;
        if t.unread.get() {
            t.interval.set(t.clock.get());
            t.clock.set(0.0);
            t.unread.set(false);
        }
        let dt = t.interval.get();
        let rate = |d: f64| if dt == 0.0 { 0.0 } else { d / dt };
        Some(match index {
            1 => t.mass,
            2 => t.count as f64,
            3 => rate(t.mass - t.mass_last),
            4 => rate((t.count - t.count_last) as f64),
            5 => t.mass_deleted,
            _ => t.count_deleted as f64,
        })
    }
    fn per_particle(&self) -> Option<PerParticle> {
        Some(PerParticle::Column(self.marker, 1))
    }
    fn pending_checks(&self) -> Option<Checks<'_>> {
        let (name, _) = self.s.file.as_ref().filter(|_| self.out.is_none())?;
        Some(Checks {
            file: Some(name),
            values: &[],
            per_particle: &[],
            every: 1,
        })
    }
    fn checks_passed(&mut self) -> Result<()> {
        let Some((name, append)) = self.s.file.as_ref() else {
            return Ok(());
        };
        let open_error = |e: std::io::Error| {
            InputError::at(
                name.span.clone(),
                format!(
                    "fix {} (massflow/mesh): cannot open {}: {e}",
                    self.header.id, name.text
                ),
            )
        };
        let mut f = std::fs::OpenOptions::new()
            .create(true)
            .write(true)
            .append(*append)
            .truncate(!*append)
            .open(&name.text)
            .map_err(open_error)?;
        f.write_all(report::header(self.s.write_time).as_bytes())
            .map_err(open_error)?;
        self.out = Some(f);
        Ok(())
    }
    fn output_file(&self) -> Option<&Word> {
        self.s.file.as_ref().map(|(n, _)| n)
    }
    fn restart_state(&self, _w: &World) -> Option<Vec<f64>> {
        let t = &self.tally;
        Some(vec![
            t.mass,
            t.clock.get(),
            t.mass_last,
            t.count_last as f64,
            t.mass_deleted,
            t.count_deleted as f64,
        ])
    }
    fn restore_state(&mut self, _w: &mut World, state: &[f64]) {
        if let [mass, clock, mass_last, count_last, mass_deleted, count_deleted] = *state {
            let t = &mut self.tally;
            t.mass = mass;
            t.clock.set(clock);
            t.mass_last = mass_last;
            t.count_last = count_last as i64;
            t.mass_deleted = mass_deleted;
            t.count_deleted = count_deleted as i64;
        }
    }
    fn remove(&mut self, w: &mut World) {
        // LIGGGHTS deletes the marker's fix property/atom with the fix
        w.particles.values_mut(self.marker).fill(-1.0);
    }
}
