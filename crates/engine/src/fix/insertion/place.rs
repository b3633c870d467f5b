//! Placing one batch of particles without overlaps, and what the fixes report about it.

use super::{fmt_e, Common};
use crate::domain::{BoxBounds, Region};
use crate::error::{InputError, Result};
use crate::particles::NewParticle;
use crate::random_park::RanPark;
use crate::world::World;
use std::collections::HashMap;

/// Uniform cell grid of spheres for the overlap test.
pub(crate) struct Grid {
    cell: f64,
    cells: HashMap<[i64; 3], Vec<usize>>,
    spheres: Vec<([f64; 3], f64)>,
    /// Periodic lengths (0: not periodic).
    period: [f64; 3],
    /// Spheres whose centre is outside this box cannot matter.
    lo: [f64; 3],
    hi: [f64; 3],
}

impl Grid {
    /// An empty grid of cubic cells of side `cell` (at least the largest sum of two radii
    /// it is asked about), without periodic images or bounds: [`Grid::insert`] adds each
    /// sphere as given.
    pub(crate) fn new(cell: f64) -> Grid {
        Grid {
            cell,
            cells: HashMap::new(),
            spheres: Vec::new(),
            period: [0.0; 3],
            lo: [f64::NEG_INFINITY; 3],
            hi: [f64::INFINITY; 3],
        }
    }

    /// Add one sphere as it is (no images, no bounds test).
    pub(crate) fn insert(&mut self, p: [f64; 3], r: f64) {
        let key = self.key(p);
        self.spheres.push((p, r));
        let i = self.spheres.len() - 1;
        self.cells.entry(key).or_default().push(i);
    }

    fn key(&self, x: [f64; 3]) -> [i64; 3] {
        x.map(|v| (v / self.cell).floor() as i64)
    }

    /// Add a sphere and its periodic images that fall in the box.
    fn add(&mut self, x: [f64; 3], r: f64) {
        let shifts = |d: usize| -> Vec<f64> {
            if self.period[d] > 0.0 {
                vec![0.0, -self.period[d], self.period[d]]
            } else {
                vec![0.0]
            }
        };
        let (sx, sy, sz) = (shifts(0), shifts(1), shifts(2));
        for &a in &sx {
            for &b in &sy {
                for &c in &sz {
                    let p = [x[0] + a, x[1] + b, x[2] + c];
                    if (0..3).all(|k| p[k] >= self.lo[k] && p[k] <= self.hi[k]) {
                        self.insert(p, r);
                    }
                }
            }
        }
    }

    /// Whether a sphere at `x` of radius `r` overlaps one in the grid.
    pub(crate) fn overlaps(&self, x: [f64; 3], r: f64) -> bool {
        let k = self.key(x);
        for i in -1..=1 {
            for j in -1..=1 {
                for l in -1..=1 {
                    let Some(list) = self.cells.get(&[k[0] + i, k[1] + j, k[2] + l]) else {
                        continue;
                    };
                    for &s in list {
                        let (p, rs) = self.spheres[s];
                        let d2 = (0..3).map(|d| (p[d] - x[d]).powi(2)).sum::<f64>();
                        let rr = r + rs;
                        // touching counts, as in LIGGGHTS' RegionNeighborList
                        if d2 <= rr * rr {
                            return true;
                        }
                    }
                }
            }
        }
        false
    }
}

/// Result of one insertion batch.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Batch {
    /// Particles requested.
    pub requested: usize,
    /// Particles inserted.
    pub inserted: usize,
    /// Their total mass.
    pub mass: f64,
    /// The tries it had (see `Common::filled`).
    pub tries: usize,
}

/// Consecutive draws without a point in the region after which a batch gives up with an
/// error (LIGGGHTS would loop for ever): the region is too thin for its bounding box.
const MAX_DRAWS_PER_POINT: usize = 10_000_000;

/// The volume of `region` by LIGGGHTS' Monte Carlo (`Region::volume_mc`): `n` points
/// uniform in its bounding box from `rng`; those in the closed simulation box and the
/// region count. An error when none does.
pub fn region_volume_mc(
    region: &Region,
    bounds: &BoxBounds,
    n: usize,
    rng: &mut RanPark,
) -> std::result::Result<f64, String> {
    let ext = region
        .bounding_box()
        .ok_or("an unbounded region has no volume")?;
    let mut n_in = 0usize;
    for _ in 0..n {
        let p = [0, 1, 2].map(|k| ext.lo[k] + rng.uniform() * (ext.hi[k] - ext.lo[k]));
        if bounds.contains(p) && region.contains(p) {
            n_in += 1;
        }
    }
    if n_in == 0 {
        return Err(format!(
            "none of the {n} Monte Carlo points of region {} lies in it and in the box (LIGGGHTS: unable to calculate region volume): the region is too thin or outside the box",
            region.id
        ));
    }
    let vol_box = (ext.hi[0] - ext.lo[0]) * (ext.hi[1] - ext.lo[1]) * (ext.hi[2] - ext.lo[2]);
    Ok(n_in as f64 / n as f64 * vol_box)
}

/// The set-up of insert/pack and insert/rate/region at their first run (LIGGGHTS'
/// `calc_insertion_properties`): the region's generator re-seeded with `seed + 12`, then
/// the region's Monte Carlo volume ([`remeasure_region`]), which is returned.
pub fn setup_region(c: &Common, w: &mut World) -> Result<f64> {
    if let Some(region) = w.region(&c.region).cloned() {
        w.insertion
            .rngs
            .region(&region)
            .reset((c.seed as i32).saturating_add(12));
    }
    remeasure_region(c, w)
}

/// Whether the box changes during a run (a shrink-wrapped face): LIGGGHTS then measures
/// the insertion volume again at every insertion (`domain->box_change`), drawing the
/// numbers again.
pub fn box_changes(w: &World) -> bool {
    use crate::domain::Face;
    w.domain
        .faces
        .iter()
        .flatten()
        .any(|f| matches!(f, Face::Shrink | Face::ShrinkMin))
}

/// The fix's region and the simulation box (errors at the fix's style word when either
/// is gone).
fn region_and_box(c: &Common, w: &World) -> Result<(Region, BoxBounds)> {
    let region = w.region(&c.region).cloned().ok_or_else(|| {
        InputError::at(
            c.span.clone(),
            format!("region {} no longer exists", c.region),
        )
    })?;
    let bounds = w
        .domain
        .bounds
        .clone()
        .ok_or_else(|| InputError::at(c.span.clone(), "insertion needs the simulation box"))?;
    Ok((region, bounds))
}

/// The region's Monte Carlo volume measured again in the current box, from where its
/// generator is (LIGGGHTS' `insertion_fraction` when the box changes).
pub fn remeasure_region(c: &Common, w: &mut World) -> Result<f64> {
    let (region, bounds) = region_and_box(c, w)?;
    let rng = w.insertion.rngs.region(&region);
    region_volume_mc(&region, &bounds, c.ntry_mc, rng)
        .map_err(|m| InputError::at(c.span.clone(), m))
}

/// With `warn_region yes`, the warning (once per fix) for a region whose
/// bounding box, shrunk by 1e-8, leaves the box while a face of the box is fixed: LIGGGHTS
/// stops with an error there (`bbox_extends_outside_box`); granroast inserts into the
/// part inside the box.
pub fn warn_region_outside(c: &mut Common, w: &mut World) {
    use crate::domain::Face;
    if !c.warn_region || c.warned_outside {
        return;
    }
    let (Some(b), Some(r)) = (
        w.domain.bounds.clone(),
        w.region(&c.region).and_then(|r| r.bounding_box()),
    ) else {
        return;
    };
    let fixed = w.domain.faces.iter().flatten().any(|f| *f == Face::Fixed);
    let lo = r.lo.map(|v| v + 1e-8);
    let hi = r.hi.map(|v| v - 1e-8);
    if fixed && !(b.contains(lo) && b.contains(hi)) {
        c.warned_outside = true;
        w.warnings.push(format!(
            "Particle insertion {}: region {} extends outside the simulation box and a face of the box is fixed: particles are inserted in the part inside the box (LIGGGHTS 3.8.0 stops with an error here; warn_region no silences this)",
            c.header.id, c.region
        ));
    }
}

/// LIGGGHTS' `dist_subbox_borders`: the distance from `x` to the nearest face of the box
/// (periodic or not); insert/stream's border test too.
pub fn distance_to_faces(x: [f64; 3], b: &BoxBounds) -> f64 {
    let dlo = (0..3)
        .map(|k| (b.lo[k] - x[k]).abs())
        .fold(f64::INFINITY, f64::min);
    let dhi = (0..3)
        .map(|k| (b.hi[k] - x[k]).abs())
        .fold(f64::INFINITY, f64::min);
    if dlo < dhi {
        dlo
    } else {
        dhi
    }
}

/// Where a batch draws its points: the region's bounding box cut to the simulation box.
struct Sampler<'a> {
    region: &'a Region,
    lo: [f64; 3],
    diff: [f64; 3],
    all_in: bool,
}

impl Sampler<'_> {
    /// A point of the region (with `all_in`, the centre of a sphere of radius `r` inside
    /// it), by rejection from `rng` (LIGGGHTS' `generate_random(_shrinkby_cut)`).
    fn point(&self, r: f64, rng: &mut RanPark) -> std::result::Result<[f64; 3], String> {
        for _ in 0..MAX_DRAWS_PER_POINT {
            let p = [0, 1, 2].map(|k| self.lo[k] + rng.uniform() * self.diff[k]);
            let inside = if self.all_in {
                self.region.contains_sphere(p, r)
            } else {
                self.region.contains(p)
            };
            if inside {
                return Ok(p);
            }
        }
        Err(format!(
            "no point of region {} found in {MAX_DRAWS_PER_POINT} draws in its bounding box{}: the region is too thin",
            self.region.id,
            if self.all_in { format!(" for a sphere of radius {r} (all_in yes)") } else { String::new() }
        ))
    }
}

/// Place a batch of `n` particles of `c.dist` in the region, as LIGGGHTS does (see the
/// module documentation): `rng` is the fix's generator; the distribution's, templates'
/// and region's come from the world's [`super::Rngs`].
pub fn insert_batch(c: &mut Common, rng: &mut RanPark, w: &mut World, n: usize) -> Result<Batch> {
    let mut batch = Batch {
        requested: n,
        ..Batch::default()
    };
    let (region, bounds) = region_and_box(c, w)?;
    let rbox = region.bounding_box().expect("bounded region");
    if let Some(msg) = crate::particles::capacity_error(w.particles.nlocal.saturating_add(n)) {
        return Err(InputError::at(
            c.span.clone(),
            format!("inserting {n} particles: {msg}"),
        ));
    }
    let props = property_columns(c, w)?;
    if !c.exact {
        // the one process's share of the batch: n itself
        rng.uniform();
    }
    let drawn = c.dist.draw(n, c.exact, &mut w.insertion.rngs);
    batch.requested = drawn.len();
    if drawn.is_empty() {
        return Ok(batch);
    }
    let r_new = drawn.iter().map(|d| d.radius).fold(0.0, f64::max);
    let mut lo = [0.0; 3];
    let mut diff = [0.0; 3];
    for k in 0..3 {
        lo[k] = rbox.lo[k].max(bounds.lo[k]);
        let hi = rbox.hi[k].min(bounds.hi[k]);
        if lo[k] >= hi {
            return Err(InputError::at(
                c.span.clone(),
                format!("region {} does not reach into the simulation box: no particle can be inserted there", c.region),
            ));
        }
        diff[k] = hi - lo[k];
    }
    let sampler = Sampler {
        region: &region,
        lo,
        diff,
        all_in: c.all_in,
    };
    let periodic = [0, 1, 2].map(|k| w.domain.periodic(k));
    // the grid of existing particles near the region
    let mut grid = None;
    if c.overlapcheck {
        let p = &w.particles;
        let r_old = p.max_radius();
        let cell = 2.0 * r_new.max(r_old);
        let reach = r_new + r_old;
        let period = [0, 1, 2].map(|k| {
            if periodic[k] {
                bounds.hi[k] - bounds.lo[k]
            } else {
                0.0
            }
        });
        let mut g = Grid {
            cell,
            cells: HashMap::new(),
            spheres: Vec::new(),
            period,
            lo: rbox.lo.map(|v| v - reach),
            hi: rbox.hi.map(|v| v + reach),
        };
        for i in 0..p.nlocal {
            g.add(p.x[i], p.radius[i]);
        }
        grid = Some(g);
    }
    // LIGGGHTS's calc_maxtry: more tries for a batch that tops up a region already filled
    let plain = drawn.len().saturating_mul(c.maxattempt);
    let maxtry = if c.filled > 0.0 && c.filled < 1.0 {
        (plain as f64 / (1.0 - c.filled)) as usize
    } else {
        plain
    };
    batch.tries = maxtry;
    let mut region_rng = w.insertion.rngs.region(&region).clone();
    let at = |m: String| InputError::at(c.span.clone(), m);
    let mut placed: Vec<([f64; 3], [f64; 3])> = Vec::with_capacity(drawn.len());
    match grid.as_mut() {
        None => {
            for d in &drawn {
                let x = sampler.point(d.radius, &mut region_rng).map_err(at)?;
                let v = c.vel.sample(rng);
                draw_orientation(c, rng);
                placed.push((x, v));
            }
        }
        Some(g) => {
            let mut ntry = 0usize;
            while ntry < maxtry && placed.len() < drawn.len() {
                let r = drawn[placed.len()].radius;
                let mut taken = None;
                while taken.is_none() && ntry < maxtry {
                    let mut x;
                    loop {
                        x = sampler.point(r, &mut region_rng).map_err(at)?;
                        ntry += 1;
                        let near_face = distance_to_faces(x, &bounds) < r;
                        if !(c.check_border && ntry < maxtry && near_face) {
                            break;
                        }
                    }
                    if ntry == maxtry {
                        break;
                    }
                    let v = c.vel.sample(rng);
                    draw_orientation(c, rng);
                    if !g.overlaps(x, r) {
                        g.add(x, r);
                        taken = Some((x, v));
                    }
                }
                match taken {
                    Some(t) => placed.push(t),
                    None => break,
                }
            }
        }
    }
    *w.insertion.rngs.region(&region) = region_rng;
    let first_tag = w.particles.max_tag() + 1;
    for ((d, &(x, v)), tag) in drawn.iter().zip(&placed).zip(first_tag..) {
        let groups = c.header.group | d.groups;
        let idx = w.add_particle(
            NewParticle {
                tag,
                kind: d.atom_type,
                radius: d.radius,
                density: d.density,
                x,
                v,
                omega: c.omega,
            },
            groups,
        );
        w.particles.rmass[idx] = d.mass;
        for &(id, v) in &props {
            w.particles.values_mut(id)[idx] = v;
        }
        batch.inserted += 1;
        batch.mass += d.mass;
    }
    Ok(batch)
}

/// `orientation random`: the three numbers LIGGGHTS draws for a random quaternion
/// (unused: spheres have no orientation).
fn draw_orientation(c: &Common, rng: &mut RanPark) {
    if c.orientation_random {
        for _ in 0..3 {
            rng.uniform();
        }
    }
}

/// The columns that `set_property` names, with their values (an error at the name for a
/// property that does not exist or is not a scalar).
pub fn property_columns(c: &Common, w: &World) -> Result<Vec<(crate::particles::PropId, f64)>> {
    let mut props = Vec::new();
    for (name, v, span) in &c.set_property {
        let id = w.particles.find(name).ok_or_else(|| {
            let have: Vec<&str> = w
                .particles
                .extra
                .iter()
                .map(|c| c.spec.name.as_str())
                .collect();
            InputError::at(
                span.clone(),
                format!(
                    "set_property: there is no per-particle property '{name}' (defined: {})",
                    if have.is_empty() {
                        "none".to_string()
                    } else {
                        have.join(", ")
                    }
                ),
            )
        })?;
        if w.particles.column(id).spec.width != 1 {
            return Err(InputError::at(
                span.clone(),
                format!("set_property: {name} is not a scalar property"),
            ));
        }
        props.push((id, *v));
    }
    Ok(props)
}

/// The global vector of the insertion fixes: `[1]` particles inserted so far, `[2]` their mass.
pub fn totals_vector(total: usize, total_mass: f64, index: usize) -> Option<f64> {
    match index {
        1 => Some(total as f64),
        2 => Some(total_mass),
        _ => None,
    }
}

/// Insert `n` particles, add them to `total` / `total_mass`, and queue the report (with
/// `verbose`, for a batch that drew particles: LIGGGHTS says nothing when the batch is
/// empty) and the warning for a batch that fell short. Shared by the insertion fixes.
pub fn insert_counted(
    c: &mut Common,
    rng: &mut RanPark,
    w: &mut World,
    n: usize,
    (total, total_mass): (&mut usize, &mut f64),
) -> Result<()> {
    let b = insert_batch(c, rng, w, n)?;
    *total += b.inserted;
    *total_mass += b.mass;
    if c.verbose && b.requested > 0 {
        let lines = report(&c.header.id, &b, w.step, *total, *total_mass);
        w.notes.extend(lines);
    }
    if b.inserted < b.requested {
        let msg = short_warning(&c.header.id, &b, w.step, c.maxattempt);
        w.warnings.push(msg);
    }
    Ok(())
}

/// The two lines LIGGGHTS prints after an insertion.
pub fn report(id: &str, b: &Batch, step: i64, total: usize, total_mass: f64) -> [String; 2] {
    [
        format!(
            "INFO: Particle insertion {id}: inserted {} particle templates (mass {}) at step {step}",
            b.inserted,
            fmt_e(b.mass)
        ),
        format!(
            " - a total of {total} particle templates (mass {}) inserted so far.",
            fmt_e(total_mass)
        ),
    ]
}

/// The warning when a batch fell short.
pub fn short_warning(id: &str, b: &Batch, step: i64, maxattempt: usize) -> String {
    format!(
        "Particle insertion {id}: less insertions than requested: inserted {} of {} particles at step {step} (after {} tries at {} per particle: the region is too full; lower the target or raise maxattempt)",
        b.inserted,
        b.requested,
        b.tries.max(b.requested * maxattempt),
        maxattempt
    )
}

/// What an insert fix keeps in a restart file: particles and mass inserted so far, the
/// next insertion step (0: none) and the state of its generator (LIGGGHTS' `write_restart`
/// keeps the same, with the step of the first insertion).
pub fn restart_list(total: usize, mass: f64, next: Option<i64>, rng: &RanPark) -> Vec<f64> {
    vec![
        total as f64,
        mass,
        next.map_or(0.0, |n| n as f64),
        rng.state() as f64,
    ]
}

/// Restore [`restart_list`]: as LIGGGHTS, a finished insertion keeps the new fix's own
/// start (so a script may go on inserting after a restart), and the generator goes on from
/// its saved state, which also becomes the fix's `seed` (LIGGGHTS' restart sets it: the
/// region is re-seeded from it at the set-up). Restart files written before the state was
/// kept have three values.
pub fn restore_list(
    state: &[f64],
    (total, mass): (&mut usize, &mut f64),
    next: &mut Option<i64>,
    (rng, seed): (&mut RanPark, &mut u64),
) {
    let (t, m, n, s) = match *state {
        [t, m, n] => (t, m, n, None),
        [t, m, n, s] => (t, m, n, Some(s)),
        _ => return,
    };
    *total = t as usize;
    *mass = m;
    if n != 0.0 {
        *next = Some(n as i64);
    }
    if let Some(s) = s.filter(|&s| s >= 1.0 && s <= i32::MAX as f64) {
        rng.reset(s as i32);
        *seed = s as u64;
    }
}

/// Check the atom types of the distribution against the box (at run start).
pub fn check_types(c: &Common, w: &World) -> Result<()> {
    for comp in &c.dist.components {
        let t = comp.template.atom_type;
        if t > w.domain.ntypes {
            return Err(InputError::at(
                c.span.clone(),
                format!(
                    "template {} of distribution {} has atom type {t}, but the box has {} atom type(s)",
                    comp.template.id, c.dist.id, w.domain.ntypes
                ),
            ));
        }
    }
    Ok(())
}

/// "defined: A, B" or "none is defined yet", for errors about unknown template or distribution IDs.
pub fn known_ids<'a>(ids: impl Iterator<Item = &'a str>) -> String {
    let known: Vec<&str> = ids.collect();
    if known.is_empty() {
        "none is defined yet".to_string()
    } else {
        format!("defined: {}", known.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_sees_periodic_images() {
        let mut g = Grid {
            cell: 1.0,
            cells: HashMap::new(),
            spheres: Vec::new(),
            period: [10.0, 0.0, 0.0],
            lo: [-1.0; 3],
            hi: [11.0; 3],
        };
        g.add([9.8, 5.0, 5.0], 0.5);
        assert!(g.overlaps([0.1, 5.0, 5.0], 0.5));
        assert!(!g.overlaps([1.0, 5.0, 5.0], 0.5));
        // touching counts as overlapping, as in LIGGGHTS
        assert!(g.overlaps([9.8, 5.0, 6.0], 0.5));
        assert!(!g.overlaps([9.8, 5.0, 6.01], 0.5));
        assert!(g.overlaps([9.8, 5.0, 5.99], 0.5));
    }
}
