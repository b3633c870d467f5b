//! Placing one batch of particles without overlaps, and what the fixes report about it.

use super::{fmt_e, uniform, Common, Rand};
use crate::error::{InputError, Result};
use crate::particles::NewParticle;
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
                        if d2 < rr * rr {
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

/// Place a batch of `n` particles of `c.dist` in the region; the positions and
/// velocities come from `rng`.
pub fn insert_batch(c: &mut Common, rng: &mut Rand, w: &mut World, n: usize) -> Result<Batch> {
    let mut batch = Batch {
        requested: n,
        ..Batch::default()
    };
    if n == 0 {
        return Ok(batch);
    }
    let region = w.region(&c.region).cloned().ok_or_else(|| {
        InputError::at(
            c.span.clone(),
            format!("region {} no longer exists", c.region),
        )
    })?;
    let Some(bounds) = w.domain.bounds.clone() else {
        return Err(InputError::at(
            c.span.clone(),
            "insertion needs the simulation box",
        ));
    };
    let rbox = region.bounding_box().expect("bounded region");
    if let Some(msg) = crate::particles::capacity_error(w.particles.nlocal.saturating_add(n)) {
        return Err(InputError::at(
            c.span.clone(),
            format!("inserting {n} particles: {msg}"),
        ));
    }
    let props = property_columns(c, w)?;
    let drawn = c.dist.draw(n, c.exact);
    let r_new = drawn.iter().map(|d| d.radius).fold(0.0, f64::max);
    // where centres may go, before the region test
    let mut lo = [0.0; 3];
    let mut hi = [0.0; 3];
    for k in 0..3 {
        lo[k] = rbox.lo[k].max(bounds.lo[k]);
        hi[k] = rbox.hi[k].min(bounds.hi[k]);
    }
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
            lo: lo.map(|v| v - reach),
            hi: hi.map(|v| v + reach),
        };
        for i in 0..p.nlocal {
            g.add(p.x[i], p.radius[i]);
        }
        grid = Some(g);
    }
    // LIGGGHTS's calc_maxtry: more tries for a batch that tops up a region already filled
    let plain = n.saturating_mul(c.maxattempt);
    let mut budget = if c.filled > 0.0 && c.filled < 1.0 {
        (plain as f64 / (1.0 - c.filled)) as usize
    } else {
        plain
    };
    batch.tries = budget;
    let mut tag = w.particles.max_tag();
    for d in &drawn {
        let r = d.radius;
        // the box of candidate centres for this radius
        let mut blo = lo;
        let mut bhi = hi;
        for k in 0..3 {
            if c.all_in {
                blo[k] = blo[k].max(rbox.lo[k] + r);
                bhi[k] = bhi[k].min(rbox.hi[k] - r);
            }
            if c.overlapcheck && c.check_border && !periodic[k] {
                blo[k] = blo[k].max(bounds.lo[k] + r);
                bhi[k] = bhi[k].min(bounds.hi[k] - r);
            }
        }
        if (0..3).any(|k| blo[k] > bhi[k]) {
            continue;
        }
        let mut placed = None;
        while budget > 0 {
            budget -= 1;
            // a point of the region (bounded tries: a thin region may reject most)
            let mut pos = None;
            for _ in 0..1000 {
                let x = [0, 1, 2].map(|k| blo[k] + (bhi[k] - blo[k]) * uniform(rng));
                let inside = if c.all_in {
                    region.contains_sphere(x, r)
                } else {
                    region.contains(x)
                };
                if inside {
                    pos = Some(x);
                    break;
                }
            }
            let Some(x) = pos else { continue };
            if let Some(g) = &grid {
                if g.overlaps(x, r) {
                    continue;
                }
            }
            placed = Some(x);
            break;
        }
        let Some(x) = placed else { break };
        if let Some(g) = grid.as_mut() {
            g.add(x, r);
        }
        let v = c.vel.sample(rng);
        tag += 1;
        let groups = c.header.group | d.groups;
        let idx = w.add_particle(
            NewParticle {
                tag,
                kind: d.atom_type,
                radius: r,
                density: d.density,
                x,
                v,
                omega: c.omega,
            },
            groups,
        );
        for &(id, v) in &props {
            w.particles.values_mut(id)[idx] = v;
        }
        batch.inserted += 1;
        batch.mass += w.particles.rmass[idx];
    }
    Ok(batch)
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
/// `verbose`, and only for a non-empty batch unless `report_empty`) and the warning for a
/// batch that fell short. Shared by the insertion fixes.
pub fn insert_counted(
    c: &mut Common,
    rng: &mut Rand,
    w: &mut World,
    n: usize,
    (total, total_mass): (&mut usize, &mut f64),
    report_empty: bool,
) -> Result<()> {
    let b = insert_batch(c, rng, w, n)?;
    *total += b.inserted;
    *total_mass += b.mass;
    if c.verbose && (n > 0 || report_empty) {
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
        // touching is not overlapping
        assert!(!g.overlaps([9.8, 5.0, 6.0], 0.5));
        assert!(g.overlaps([9.8, 5.0, 5.99], 0.5));
    }
}
