//! `fix ID group wall/gran model ... tangential ... primitive type T STYLE args [shear DIM V] [temperature TW]`:
//! a primitive wall (plane or cylinder) the particles of the group collide with.
//!
//! Styles: `xplane|yplane|zplane POS` and `xcylinder|ycylinder|zcylinder R C1 C2`
//! (the axis through (C1, C2) in the other two dimensions in cyclic order: y z for
//! xcylinder, z x for ycylinder, x y for zcylinder, as LIGGGHTS 3.8.0 reads them).
//! The contact model is the same as between particles (see [`crate::contact`]),
//! with the wall as a body of infinite mass and radius: `reff = r`,
//! `meff = m`, and the material of atom type `T`. The contact history of each
//! particle with this wall is a per-particle column, so it follows the
//! particle through sorting and deletion.
//!
//! `shear DIM V` moves the wall surface with velocity V along DIM without
//! moving the wall. `temperature TW` makes the wall exchange heat with a heat
//! fix (see `fix heat/gran`). A keyword or model option given twice keeps its
//! last value, as in LIGGGHTS, with a warning at the second.

mod group;
mod mesh_history;
mod mesh_wall;
pub use mesh_wall::{LocalView, WallGranMesh};
mod near;

use super::{Fix, FixHeader, Hooks};
use crate::contact::{ContactModel, PrimitiveWall, WallContact};
use crate::contact_pass::prefetch::prefetch;
use crate::contact_pass::{WallBatch, WallLanes};
use crate::error::{InputError, Result};
use crate::heat::AreaMode;
use crate::particles::{PropId, PropSpec};
use crate::script::cursor::Seen;
use crate::script::Args;
use crate::timing::Part;
use crate::world::World;
pub use group::apply as apply_walls;
pub(crate) use group::{PerWall, WallCall, WallRange};
use group::{WallStep, WallTask};

/// A primitive granular wall.
pub struct WallGran {
    header: FixHeader,
    model: ContactModel,
    material: Option<crate::contact::MaterialTable>,
    wall: PrimitiveWall,
    /// Material type of the wall, 1-based as in the script.
    wall_type: usize,
    shear: Option<(usize, f64)>,
    /// Wall temperature for heat conduction, if given.
    pub temperature: Option<f64>,
    /// Contact area of wall conduction (`contact_area`, default overlap as LIGGGHTS).
    area: AreaMode,
    history: Option<PropId>,
    /// Particles of the group within `radius + skin` of the wall at the last neighbor
    /// build: only they can touch it before the next build (they move less than skin/2).
    near: Vec<u32>,
    /// `neighbor.builds` when `near` was made.
    near_build: Option<u64>,
    /// The force each near particle received from the wall in the last step; their sum in
    /// index order, negated, is the wall's total force (global vector 1..3), summed only
    /// when read.
    near_force: Vec<[f64; 3]>,
    /// Lane buffers of the batched wall kernel, one per thread.
    lanes: Vec<WallLanes>,
    /// Whether the warning that the wall's temperature has no effect was given.
    warned_no_heat: bool,
    /// Whether the wall conducts heat yet: LIGGGHTS turns wall conduction on at the end
    /// of the wall's first run set-up, so the set-up forces of that run carry no wall heat
    /// (`f_heatFlux` at its step 0).
    heat_ready: bool,
}

fn dim_of(c: u8) -> usize {
    (c - b'x') as usize
}

/// Parse the wall line.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let mut seen = Seen::new();
    let mut model = ContactModel::parse_with(args, &mut seen)?;
    let kw = args.word("wall style (primitive or mesh)")?;
    if kw.text == "mesh" {
        return mesh_wall::create(w, header, args, model, seen);
    }
    if kw.text != "primitive" {
        return Err(InputError::at(
            kw.span.clone(),
            format!(
                "expected 'primitive' or 'mesh' after the contact model, found '{}'",
                kw.text
            ),
        ));
    }
    if !args.eat("type") {
        return Err(args.error_next("expected 'type T' (the wall's material type) after primitive"));
    }
    let wall_type = args.positive("wall material type")?;
    if w.domain.bounds.is_some() && wall_type > w.domain.ntypes {
        return Err(args.error_last(format!(
            "wall type {wall_type} is out of range: the box has {} atom type(s)",
            w.domain.ntypes
        )));
    }
    let sw = args.word("wall style (xplane, yplane, zplane, xcylinder, ycylinder, zcylinder)")?;
    let wall = match sw.text.as_str() {
        "xplane" | "yplane" | "zplane" => PrimitiveWall::Plane {
            axis: dim_of(sw.text.as_bytes()[0]),
            position: args.f64("plane position")?,
        },
        "xcylinder" | "ycylinder" | "zcylinder" => {
            let radius = args.f64_where("cylinder radius", "positive", |v| v > 0.0)?;
            let c1 = args.f64("cylinder axis position (first coordinate)")?;
            let c2 = args.f64("cylinder axis position (second coordinate)")?;
            PrimitiveWall::Cylinder {
                axis: dim_of(sw.text.as_bytes()[0]),
                radius,
                c1,
                c2,
            }
        }
        "cuboid" | "sphere" | "cone" | "xplane/one-sided" => {
            return Err(InputError::at(
                sw.span.clone(),
                format!("primitive wall {} is not supported yet by granroast", sw.text),
            ))
        }
        o => {
            return Err(InputError::at(
                sw.span.clone(),
                format!("unknown primitive wall '{o}': expected xplane, yplane, zplane, xcylinder, ycylinder or zcylinder"),
            ))
        }
    };
    let mut shear = None;
    let mut temperature = None;
    let mut area = AreaMode::Overlap;
    let mut area_word = None;
    loop {
        // model options (tangential_damping off, ...) may also follow the wall geometry
        model.parse_options(args, &mut seen)?;
        if args.is_done() {
            break;
        }
        let at = args.position();
        let kw = args.word("wall keyword")?;
        match kw.text.as_str() {
            "shear" => {
                let d = args.choice("shear direction", &["x", "y", "z"])?;
                if let PrimitiveWall::Plane { axis, .. } = wall {
                    if dim_of(d.as_bytes()[0]) == axis {
                        return Err(args.error_last(format!(
                            "a {} cannot be sheared along its own normal: shear moves the wall surface within its plane",
                            sw.text
                        )));
                    }
                }
                let v = args.f64("shear velocity")?;
                shear = Some((dim_of(d.as_bytes()[0]), v));
            }
            "temperature" => {
                let t = args.f64_where("wall temperature", ">= 0 K", |v| v >= 0.0)?;
                temperature = Some(t);
            }
            "contact_area" => {
                area_word = Some(args.last().span.clone());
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
            "store_force"
            | "heattransfer"
            | "store_force_contact"
            | "n_meshes"
            | "meshes"
            | "wiggle"
            | "rotate"
            | "velocity"
            | "track_energy" => {
                return Err(args.error_last(format!(
                    "fix wall/gran keyword '{}' is not supported yet by granroast",
                    kw.text
                )));
            }
            other => {
                const KNOWN: &[&str] = &[
                    "shear",
                    "temperature",
                    "contact_area",
                    "tangential_damping",
                    "limitForce",
                    "ktToKnUser",
                    "viscous",
                    "absolute_damping",
                    "tangential_reduce",
                    "torsionTorque",
                ];
                let near = KNOWN
                    .iter()
                    .map(|k| (*k, crate::commands::edit_distance(k, other)))
                    .filter(|(_, d)| *d <= 3)
                    .min_by_key(|(_, d)| *d)
                    .map(|(k, _)| format!(" (did you mean '{k}'?)"))
                    .unwrap_or_default();
                return Err(args.error_last(format!(
                    "unknown fix wall/gran keyword '{other}'{near}: expected shear, temperature, contact_area or a model option of the wall's model (tangential_damping, limitForce, ...)"
                )));
            }
        }
        seen.given(args, at);
    }
    if let (Some(span), None) = (area_word, temperature) {
        return Err(InputError::at(
            span,
            "contact_area sets how this wall conducts heat, but the wall has no 'temperature TW'",
        ));
    }
    let hl = model.history_len();
    let history = (hl > 0).then(|| {
        w.particles.register(PropSpec {
            name: format!("_wall_history_{}", header.id),
            width: hl,
            default: 0.0,
            forward: false,
            reverse: false,
        })
    });
    w.warnings.extend(seen.take_warnings());
    Ok(Box::new(WallGran {
        header,
        model,
        material: None,
        wall,
        wall_type,
        shear,
        temperature,
        area,
        history,
        near: Vec::new(),
        near_build: None,
        near_force: Vec::new(),
        lanes: Vec::new(),
        warned_no_heat: false,
        heat_ready: false,
    }))
}

/// The material table of wall fix `header`'s contact model: an error names the fix.
pub(crate) fn wall_material(
    header: &FixHeader,
    model: &ContactModel,
    w: &World,
) -> Result<crate::contact::MaterialTable> {
    let named = |mut e: crate::error::InputError| {
        e.message = format!("fix {} wall/gran: {}", header.id, e.message);
        e
    };
    let ntypes = w.domain.ntypes;
    let table = crate::contact::MaterialTable::build(model, &w.props, ntypes).map_err(named)?;
    crate::contact::youngs_limits::check(model, &w.props, ntypes, w.units, w.youngs_allowed)
        .map_err(named)?;
    Ok(table)
}

#[cfg(test)]
thread_local! {
    /// Tests: compute the walls with the scalar model (the batched kernel's reference).
    pub(crate) static SCALAR_WALLS: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Whether this thread may use the batched wall kernel (always, outside tests).
fn batched_walls() -> bool {
    #[cfg(test)]
    {
        !SCALAR_WALLS.with(|s| s.get())
    }
    #[cfg(not(test))]
    {
        true
    }
}

/// How many near particles ahead of the one computed their values are hinted.
const NEAR_PREFETCH: usize = 8;

impl WallGran {
    /// The wall temperature, once the wall conducts heat (see `heat_ready`).
    pub(crate) fn conducting(&self) -> Option<f64> {
        self.temperature.filter(|_| self.heat_ready)
    }

    /// The number of particles near the wall (for tests).
    #[cfg(test)]
    pub(crate) fn near_count(&self) -> usize {
        self.near.len()
    }

    /// Compute the contacts of the group's particles with the wall and add their forces,
    /// torques and heat to the particles (see [`group::apply`]).
    fn apply(&mut self, w: &mut World, update_history: bool) {
        group::apply(&mut [self], w, update_history);
    }

    /// The contacts of one task's near particles: through the lane kernel when it covers
    /// the model, else one at a time with the scalar model (the same bits).
    fn contacts(&self, s: &WallStep<'_>, mut t: WallTask<'_, '_>, lanes: &mut WallLanes) {
        let p = s.p;
        let hl = s.hl;
        let near = t.near;
        for (n, &i) in near.iter().enumerate() {
            if let Some(&a) = near.get(n + NEAR_PREFETCH) {
                self.prefetch(s, &t, a as usize);
            }
            let i = i as usize;
            let k = i - t.cols.sums.lo;
            let x = p.x[i];
            let r = p.radius[i];
            let hist = if t.hist.is_empty() {
                &mut []
            } else {
                &mut t.hist[k * hl..(k + 1) * hl]
            };
            let Some((delta, overlap)) = self.wall.contact(x, r) else {
                hist.iter_mut().for_each(|h| *h = 0.0);
                continue;
            };
            let v_wall = match self.shear {
                Some((d, v)) => self.wall.shear_velocity(d, v, x),
                None => [0.0; 3],
            };
            let c = WallContact {
                delta,
                overlap,
                radius: r,
                mass: p.rmass[i],
                v: p.v[i],
                omega: p.omega[i],
                v_wall,
                typei: p.kind[i] - 1,
                wall_type: self.wall_type - 1,
                dt: s.dt,
                update_history: s.update_history,
            };
            match &s.batch {
                Some(b) => {
                    if lanes.push(b, s.mat, n as u32, &c, hist) {
                        self.finish_lanes(s, &mut t, lanes, b);
                    }
                }
                None => {
                    let out = self.model.wall(s.mat, &c, hist);
                    self.add(s, &mut t, n, overlap, out.force_i, out.torque_i);
                }
            }
        }
        if let Some(b) = &s.batch {
            self.finish_lanes(s, &mut t, lanes, b);
        }
    }

    /// Hint the values near particle `i`'s contact reads and the sums it adds to (see
    /// `contact_pass::prefetch`): the near particles lie apart in the particle store, each
    /// on cache lines of its own that a bed larger than the caches has to fetch.
    #[inline(always)]
    fn prefetch(&self, s: &WallStep<'_>, t: &WallTask<'_, '_>, i: usize) {
        let p = s.p;
        for column in [&p.x, &p.v, &p.omega] {
            prefetch(column, i);
        }
        for column in [&p.radius, &p.rmass] {
            prefetch(column, i);
        }
        prefetch(&p.kind, i);
        if let Some((_, _, temp)) = s.heat {
            prefetch(temp, i);
        }
        if let Some(k) = i.checked_sub(t.cols.sums.lo) {
            prefetch(t.cols.sums.f, k);
            prefetch(t.cols.sums.torque, k);
            prefetch(t.cols.sums.flux, k);
            prefetch(t.hist, k * s.hl);
        }
    }

    /// Evaluate the filled lanes and add them (history written back).
    fn finish_lanes(
        &self,
        s: &WallStep<'_>,
        t: &mut WallTask<'_, '_>,
        lanes: &mut WallLanes,
        b: &WallBatch,
    ) {
        lanes.evaluate(b, |lane| {
            let n = lane.tag as usize;
            let k = t.near[n] as usize - t.cols.sums.lo;
            if s.hl == 3 {
                t.hist[3 * k..3 * k + 3].copy_from_slice(&lane.shear);
            }
            self.add(s, t, n, lane.overlap, lane.force, lane.torque);
        });
    }

    /// Add the contact of near particle `n` (overlap `overlap`, force and torque on the
    /// particle) to the task's columns, with its heat flow when the wall has a temperature.
    fn add(
        &self,
        s: &WallStep<'_>,
        t: &mut WallTask<'_, '_>,
        n: usize,
        overlap: f64,
        force: [f64; 3],
        torque: [f64; 3],
    ) {
        let p = s.p;
        let i = t.near[n] as usize;
        let k = i - t.cols.sums.lo;
        if let Some((tw, cond, temp)) = s.heat {
            let r = p.radius[i];
            let hc =
                cond.wall_conductance(r, overlap, p.kind[i] - 1, self.wall_type - 1, self.area);
            let c = &mut *t.cols;
            c.sums.flux[k] += hc * (tw - temp[i]);
            // the wall's conductance counts in the explicit-Euler stability limit too
            // (summed on the steps the check runs, as in the contact pass)
            if !c.sums.g.is_empty() {
                c.sums.g[k] += hc;
            }
            // store_contact_data's wallHeattransferCoeff: the coefficient of the
            // particle's last conducting wall contact, as LIGGGHTS assigns it
            if !c.wall_data.is_empty() {
                c.wall_data[k] = hc;
            }
        }
        // the particle's two rows taken once (indexed inside the loop, the columns were
        // looked up and checked again for every component)
        let (f, tq) = (&mut t.cols.sums.f[k], &mut t.cols.sums.torque[k]);
        for d in 0..3 {
            f[d] += force[d];
            tq[d] += torque[d];
        }
        t.force[n] = force;
    }
}

impl Fix for WallGran {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::POST_FORCE
    }
    fn part(&self) -> Part {
        Part::Walls
    }
    fn init(&mut self, w: &mut World) -> Result<()> {
        if self.wall_type > w.domain.ntypes {
            return Err(InputError::new(format!(
                "fix {}: wall type {} is out of range: the box has {} atom type(s)",
                self.header.id, self.wall_type, w.domain.ntypes
            )));
        }
        self.material = Some(wall_material(&self.header, &self.model, w)?);
        Ok(())
    }
    fn setup(&mut self, w: &mut World) {
        // every fix's init has run: a heat fix would have made the conduction model
        if let (Some(tw), None, false) = (self.temperature, &w.conduction, self.warned_no_heat) {
            self.warned_no_heat = true;
            w.warnings.push(format!(
                "fix {} wall/gran: the wall's temperature {tw} has no effect: no fix heat/gran/conduction (or heat/gran/roasting) conducts heat",
                self.header.id
            ));
        }
        self.apply(w, false);
        self.heat_ready = true;
    }
    fn particles_changed(&mut self, _w: &mut World) {}
    fn post_force(&mut self, w: &mut World) {
        self.apply(w, true);
    }
    fn as_wall_gran(&mut self) -> Option<&mut WallGran> {
        Some(self)
    }
    fn vector(&self, _w: &World, index: usize) -> Option<f64> {
        (1..=3).contains(&index).then(|| {
            let mut total = 0.0;
            for f in &self.near_force {
                total -= f[index - 1];
            }
            total
        })
    }
}
