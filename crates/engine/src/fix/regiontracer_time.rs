//! `fix ID group property/atom/regiontracer/time [add_region R]... [check_region_every N]`:
//! each particle's residence time in the simulation and in each region named, as LIGGGHTS
//! 3.8.0's `FixPropertyAtomRegionTracer` keeps it (read off the source and measured on
//! the reference runs in tests/data/liggghts/tracers).
//!
//! * **Per particle** (a property named by the fix ID, 0 for new particles, kept in
//!   restart files): without regions one value, `f_ID`, the time spent in the simulation;
//!   with `n` regions `n + 2` values: `f_ID[1]` that time, `f_ID[1+k]` the time in region
//!   `k`, and `f_ID[n+2]` the bit set of the regions the particle was in at the last check
//!   (bit `k-1` for region `k`), as LIGGGHTS keeps it.
//! * **Each step** (end of step), for each owned particle of the group: `t_0 += dt`; on
//!   the steps that are multiples of `check_region_every` (default 10) the bit set is
//!   made again (a particle is in region `k` when its centre is); then
//!   `t_k += dt` for each region whose bit is set. So between two checks a particle counts
//!   as in the regions it was in at the last check.
//! * **Global vector** `f_ID[1]` .. `f_ID[1+n]`: the sum of `t_k` over the particles of
//!   the group divided by the number of all particles (not the group's), 0 while no
//!   particle of the group has `t_k > 0`. It is ready on the multiples of
//!   `check_region_every` (thermo must print on those steps), and extensive
//!   (`thermo_modify norm yes` divides it again by the number of particles).

use super::tracer::marker_column;
use super::{Fix, FixHeader, Hooks, PerParticle};
use crate::domain::region::region_word;
use crate::error::{InputError, Result, Span};
use crate::particles::PropId;
use crate::script::Args;
use crate::world::World;

/// LIGGGHTS keeps the bit set in a double: at most 53 regions.
const MAX_REGIONS: usize = 53;

/// Residence times of the particles, in the simulation and in regions.
pub struct RegionTracerTime {
    header: FixHeader,
    /// The regions (ID and where it was named).
    regions: Vec<(String, Span)>,
    /// Their places in the world's regions (found before each run).
    region_index: Vec<usize>,
    check_every: i64,
    col: PropId,
    width: usize,
}

/// Parse the fix line and register the column.
pub fn create(w: &mut World, header: FixHeader, args: &mut Args) -> Result<Box<dyn Fix>> {
    let mut regions: Vec<(String, Span)> = Vec::new();
    let mut check_every = 10;
    while let Some(k) = args.peek() {
        args.word("keyword")?;
        match k.text.as_str() {
            "add_region" => {
                let r = region_word(args, &w.regions, Some("add_region"))?;
                if regions.len() == MAX_REGIONS {
                    return Err(InputError::at(
                        r.span.clone(),
                        format!("at most {MAX_REGIONS} regions per fix property/atom/regiontracer/time (as in LIGGGHTS)"),
                    ));
                }
                regions.push((r.text.clone(), r.span.clone()));
            }
            "check_region_every" => {
                check_every = args.positive("number of steps after check_region_every")? as i64;
            }
            other => {
                return Err(InputError::at(
                    k.span.clone(),
                    format!("unknown keyword '{other}' of fix property/atom/regiontracer/time: expected add_region or check_region_every"),
                ))
            }
        }
    }
    let width = if regions.is_empty() {
        1
    } else {
        regions.len() + 2
    };
    let at = args
        .line()
        .words
        .get(1)
        .map(|w| w.span.clone())
        .unwrap_or_else(|| args.end_span());
    let col = marker_column(w, &header, width, &at)?;
    Ok(Box::new(RegionTracerTime {
        header,
        regions,
        region_index: Vec::new(),
        check_every,
        col,
        width,
    }))
}

impl Fix for RegionTracerTime {
    fn header(&self) -> &FixHeader {
        &self.header
    }
    fn hooks(&self) -> Hooks {
        Hooks::END_OF_STEP
    }
    fn part(&self) -> crate::timing::Part {
        crate::timing::Part::Output
    }
    /// It reads positions only (final by then) and writes its own column.
    fn leaves_motion_alone(&self) -> bool {
        true
    }
    fn init(&mut self, w: &mut World) -> Result<()> {
        self.region_index.clear();
        for (r, span) in &self.regions {
            let Some(k) = w.regions.iter().position(|g| g.id == *r) else {
                return Err(InputError::at(
                    span.clone(),
                    format!("fix {}: region {r} no longer exists", self.header.id),
                ));
            };
            self.region_index.push(k);
        }
        Ok(())
    }
    fn end_of_step(&mut self, w: &mut World) {
        let dt = w.dt;
        let check = w.step % self.check_every == 0;
        let group = self.header.group;
        let regions = &w.regions;
        let n_reg = self.region_index.len();
        let width = self.width;
        let p = &mut w.particles;
        let n = p.nlocal;
        let data = &mut p.extra[self.col.0].data;
        for i in 0..n {
            if p.mask[i] & group == 0 {
                continue;
            }
            let row = &mut data[i * width..(i + 1) * width];
            row[0] += dt;
            if n_reg == 0 {
                continue;
            }
            let mut bits = row[n_reg + 1] as i64;
            for (k, &r) in self.region_index.iter().enumerate() {
                let bit = 1i64 << k;
                if check {
                    if regions[r].contains(p.x[i]) {
                        bits |= bit;
                    } else {
                        bits &= !bit;
                    }
                }
                if bits & bit != 0 {
                    row[1 + k] += dt;
                }
            }
            row[n_reg + 1] = bits as f64;
        }
    }
    /// Mean residence time `index` (1: in the simulation, 1+k: in region k) over all
    /// particles.
    fn vector(&self, w: &World, index: usize) -> Option<f64> {
        if index == 0 || index > 1 + self.regions.len() {
            return None;
        }
        let p = &w.particles;
        let data = p.values(self.col);
        let (mut sum, mut positive) = (0.0, false);
        for i in 0..p.nlocal {
            if p.mask[i] & self.header.group != 0 {
                let t = data[i * self.width + index - 1];
                sum += t;
                positive |= t > 0.0;
            }
        }
        Some(if positive { sum / p.nlocal as f64 } else { 0.0 })
    }
    fn extensive(&self, index: Option<usize>) -> bool {
        index.is_some()
    }
    fn global_freq(&self) -> i64 {
        self.check_every
    }
    fn per_particle(&self) -> Option<PerParticle> {
        Some(PerParticle::Column(self.col, self.width))
    }
    /// The column goes into restart files by its name (the fix ID).
    fn restart_state(&self, _w: &World) -> Option<Vec<f64>> {
        Some(vec![self.col.0 as f64, self.width as f64])
    }
    fn remove(&mut self, w: &mut World) {
        w.particles
            .retire(self.col, format!("_unfixed_{}", self.header.id));
    }
}
