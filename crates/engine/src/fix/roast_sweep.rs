//! The per-particle part of `fix heat/gran/roasting`'s `final_integrate`, on the threads.
//!
//! Every particle of the group gets its step's heat flow `Q = heatFlux + heatSource`
//! (kept in `heatFlux`), its roasting update and its new temperature
//! ([`roast_step`], equations in [`super::heat_gran_roasting`]); the step's reaction heat
//! `sum mdot lh dt` and inflow `sum Q dt` are summed by blocks of particles
//! ([`crate::parallel::block_sums`]), so that the fix's global vector has the same bits on
//! any number of threads. Each particle's update reads only its own columns, so the
//! threads take the pass's ranges (rounded to whole blocks) independently.

use super::heat_gran::HeatColumns;
use super::heat_gran_roasting::roast_step;
use crate::parallel::block_sums::{add_in_order, block_aligned, block_bounds, SUM_BLOCK};
use crate::parallel::split_at_bounds;
use crate::particles::PropId;
use crate::world::World;

/// What the roasting update of every particle reads besides its columns.
#[derive(Clone, Copy)]
pub(super) struct RoastParams<'a> {
    /// Group bit of the fix.
    pub group: u32,
    /// Timestep (s).
    pub dt: f64,
    /// thermalCapacity, roastHeat, roastTemp per atom type.
    pub capacity: &'a [f64],
    pub roast_heat: &'a [f64],
    pub roast_temp: &'a [f64],
    /// Time scale ts (s/m) of the exothermic types.
    pub time_scale: Option<f64>,
}

/// The particles' columns of one range that the update writes.
struct Written<'a> {
    flux: &'a mut [f64],
    temp: &'a mut [f64],
    roast: &'a mut [f64],
    /// The range's block sums `[reaction heat, heat in]` (J).
    sums: &'a mut [[f64; 2]],
}

/// Update every particle of the group (see the module doc) and return the step's
/// `[reaction heat released, heat that came in]` (J). `sums` is the fix's scratch for the
/// block sums (grown when the particles outgrow it, else not reallocated).
pub(super) fn roast_particles(
    w: &mut World,
    params: RoastParams<'_>,
    cols: &HeatColumns,
    roast: PropId,
    sums: &mut Vec<[f64; 2]>,
) -> [f64; 2] {
    let p = &mut w.particles;
    let n = p.nlocal;
    let bounds = block_aligned(&w.ranges, n);
    let blocks = block_bounds(&bounds);
    sums.clear();
    sums.resize(n.div_ceil(SUM_BLOCK), [0.0; 2]);
    let mut flux = std::mem::take(&mut p.extra[cols.flux.0].data);
    let mut temp = std::mem::take(&mut p.extra[cols.temp.0].data);
    let mut rd = std::mem::take(&mut p.extra[roast.0].data);
    let tasks = split_at_bounds(&mut flux[..n], 1, &bounds)
        .into_iter()
        .zip(split_at_bounds(&mut temp[..n], 1, &bounds))
        .zip(split_at_bounds(&mut rd[..n], 1, &bounds))
        .zip(split_at_bounds(sums, 1, &blocks))
        .zip(bounds.windows(2))
        .map(|((((flux, temp), roast), sums), r)| {
            let written = Written {
                flux,
                temp,
                roast,
                sums,
            };
            (written, r[0])
        });
    let source = p.values(cols.source);
    let (mask, kind, rmass, radius) = (&p.mask, &p.kind, &p.rmass, &p.radius);
    w.workers.run_ranges(tasks, |(c, start)| {
        let blocks = c
            .flux
            .chunks_mut(SUM_BLOCK)
            .zip(c.temp.chunks_mut(SUM_BLOCK))
            .zip(c.roast.chunks_mut(SUM_BLOCK));
        for (b, (slot, ((flux, temp), roast))) in c.sums.iter_mut().zip(blocks).enumerate() {
            let first = start + b * SUM_BLOCK;
            let mut sum = [0.0; 2];
            for (k, ((q_out, t), rd)) in flux.iter_mut().zip(temp).zip(roast).enumerate() {
                let i = first + k;
                if mask[i] & params.group == 0 {
                    continue;
                }
                let ty = kind[i] - 1;
                let q = *q_out + source[i];
                *q_out = q;
                let lh = params.roast_heat[ty];
                let s = roast_step(
                    *t,
                    *rd,
                    q,
                    rmass[i],
                    params.capacity[ty],
                    2.0 * radius[i],
                    params.dt,
                    lh,
                    params.roast_temp[ty],
                    params.time_scale,
                );
                *t = s.temperature;
                *rd = s.roast_degree;
                sum[0] += s.mdot * lh * params.dt;
                sum[1] += q * params.dt;
            }
            *slot = sum;
        }
    });
    p.extra[cols.flux.0].data = flux;
    p.extra[cols.temp.0].data = temp;
    p.extra[roast.0].data = rd;
    add_in_order(sums)
}
