//! The per-particle part of `fix heat/gran/roasting`'s `final_integrate`, on the threads.
//!
//! Every particle of the group gets its step's heat flow `Q = heatFlux + heatSource`
//! (kept in `heatFlux`), its roasting update and its new temperature
//! ([`roast_step`], equations in [`super::heat_gran_roasting`]); the step's reaction heat
//! `sum mdot lh dt` and inflow `sum Q dt` are summed by blocks of particles
//! ([`crate::parallel::block_sums`]), so that the fix's global vector has the same bits on
//! any number of threads. Each particle's update reads only its own columns, so the
//! threads take the pass's ranges (rounded to whole blocks) independently.
//!
//! When every type is endothermic (roastHeat < 0, always so without a time scale), a
//! block goes through [`endothermic_block`]: `roast_step`'s endothermic branch for every
//! particle, chosen by selects instead of branches, the same operations in the same order,
//! so the same bits (NaN results aside); with one type it runs in vector registers (on
//! roast10k, one thread: 4.6-6 % of the step's samples before, 3.5-4 % after).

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

/// One block's columns ([`SUM_BLOCK`] particles, fewer at the end).
struct Block<'a> {
    flux: &'a mut [f64],
    temp: &'a mut [f64],
    roast: &'a mut [f64],
    source: &'a [f64],
    mask: &'a [u32],
    kind: &'a [usize],
    rmass: &'a [f64],
    radius: &'a [f64],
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
    let endothermic = params.roast_heat.iter().all(|&lh| lh < 0.0);
    let job = |(c, start): (Written<'_>, usize)| {
        let blocks = c
            .flux
            .chunks_mut(SUM_BLOCK)
            .zip(c.temp.chunks_mut(SUM_BLOCK))
            .zip(c.roast.chunks_mut(SUM_BLOCK));
        for (b, (slot, ((flux, temp), roast))) in c.sums.iter_mut().zip(blocks).enumerate() {
            let r = start + b * SUM_BLOCK..start + b * SUM_BLOCK + flux.len();
            let block = Block {
                flux,
                temp,
                roast,
                source: &source[r.clone()],
                mask: &mask[r.clone()],
                kind: &kind[r.clone()],
                rmass: &rmass[r.clone()],
                radius: &radius[r],
            };
            *slot = update_block(block, params, endothermic);
        }
    };
    // the time of each task is charged to the pass's range of that thread, which the
    // rounded range stands for only when the ranges are many blocks long
    if n >= 8 * SUM_BLOCK * w.workers.threads() {
        w.workers.run_ranges(tasks, job);
    } else {
        w.workers.run(tasks, job);
    }
    p.extra[cols.flux.0].data = flux;
    p.extra[cols.temp.0].data = temp;
    p.extra[roast.0].data = rd;
    add_in_order(sums)
}

/// The update of one block ([`endothermic_block`] when every type is `endothermic`, else
/// [`any_block`]); returns the block's `[reaction heat, heat in]`.
fn update_block(block: Block<'_>, params: RoastParams<'_>, endothermic: bool) -> [f64; 2] {
    match (endothermic, params.capacity) {
        (true, &[cp]) => {
            let one = (cp, params.roast_heat[0], params.roast_temp[0]);
            crate::simd::vectorised(
                #[inline(always)]
                || endothermic_block(block, params, |_| one),
            )
        }
        (true, _) => endothermic_block(block, params, |ty| {
            let ty = ty - 1;
            let per = |v: &[f64]| v[ty];
            (
                per(params.capacity),
                per(params.roast_heat),
                per(params.roast_temp),
            )
        }),
        (false, _) => any_block(block, params),
    }
}

/// The update of one block with [`roast_step`] particle by particle (any roastHeat); returns
/// the block's `[reaction heat, heat in]`, summed in index order.
fn any_block(b: Block<'_>, params: RoastParams<'_>) -> [f64; 2] {
    let mut sum = [0.0; 2];
    let columns = b
        .flux
        .iter_mut()
        .zip(b.temp.iter_mut())
        .zip(b.roast.iter_mut());
    for (k, ((q_out, t), rd)) in columns.enumerate() {
        if b.mask[k] & params.group == 0 {
            continue;
        }
        let ty = b.kind[k] - 1;
        let q = *q_out + b.source[k];
        *q_out = q;
        let lh = params.roast_heat[ty];
        let s = roast_step(
            *t,
            *rd,
            q,
            b.rmass[k],
            params.capacity[ty],
            2.0 * b.radius[k],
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
    sum
}

/// [`any_block`] when every type is endothermic (roastHeat < 0): [`roast_step`]'s
/// endothermic branch computed for every particle and chosen without a branch (the same
/// operations in the same order, so the same bits, NaN results aside: Rust does not fix a
/// NaN's sign or payload, and the compiler may swap the operands of an addition), so that
/// with one type the loop runs in vector registers. `per_type(kind)` gives
/// `(thermalCapacity, roastHeat, roastTemp)`. A particle outside the group keeps its values
/// and adds `-0.0` to the sums, which leaves any sum as it is (IEEE `x + -0.0 = x`), as
/// skipping it does.
#[inline(always)]
fn endothermic_block(
    b: Block<'_>,
    params: RoastParams<'_>,
    per_type: impl Fn(usize) -> (f64, f64, f64),
) -> [f64; 2] {
    let n = b.flux.len();
    let (flux, temp, roast) = (&mut b.flux[..n], &mut b.temp[..n], &mut b.roast[..n]);
    let (source, mask, kind, rmass) = (&b.source[..n], &b.mask[..n], &b.kind[..n], &b.rmass[..n]);
    let dt = params.dt;
    let mut released = [0.0; SUM_BLOCK];
    let mut came_in = [0.0; SUM_BLOCK];
    let (released, came_in) = (&mut released[..n], &mut came_in[..n]);
    for k in 0..n {
        let (cp, lh, tr) = per_type(kind[k]);
        let (t, rd, m) = (temp[k], roast[k], rmass[k]);
        let q = flux[k] + source[k];
        // `&`, not `&&`: both tests made, no branch
        let active = (t > tr) & (rd < 1.0);
        let term1 = if q > 0.0 { -q / lh } else { 0.0 };
        let term2 = -m * cp * (t - tr) / dt / lh;
        let wanted = term1 + term2;
        let max = (1.0 - rd) * m / dt;
        let capped = if wanted > max { max } else { wanted };
        let mdot = if active { capped } else { 0.0 };
        let rd_active = (rd + capped * dt / m).min(1.0);
        let rd_new = if active { rd_active } else { rd };
        let t_new = t + dt * (q + mdot * lh) / (m * cp);
        let member = mask[k] & params.group != 0;
        flux[k] = if member { q } else { flux[k] };
        temp[k] = if member { t_new } else { t };
        roast[k] = if member { rd_new } else { rd };
        released[k] = if member { mdot * lh * dt } else { -0.0 };
        came_in[k] = if member { q * dt } else { -0.0 };
    }
    let mut sum = [0.0; 2];
    for (r, c) in released.iter().zip(came_in.iter()) {
        sum[0] += r;
        sum[1] += c;
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// Columns of one block: values around the roast temperature, roast degrees up to and
    /// at 1, heat flows of both signs (zeros of both signs among them; large enough that a
    /// temperature change is not lost in the rounding of `T + dT`), members and not.
    struct Cols {
        flux: Vec<f64>,
        temp: Vec<f64>,
        roast: Vec<f64>,
        source: Vec<f64>,
        mask: Vec<u32>,
        kind: Vec<usize>,
        rmass: Vec<f64>,
        radius: Vec<f64>,
    }

    fn cols(n: usize, ntypes: usize, seed: u64) -> Cols {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut pick = |choices: &[f64], lo: f64, hi: f64| {
            if rng.random_bool(0.3) {
                choices[rng.random_range(0..choices.len())]
            } else {
                rng.random_range(lo..hi)
            }
        };
        // heat flows from 1e-4 to 1e3 W of either sign: the small ones leave the reaction
        // uncapped, the large ones cap it
        let mut flows = rand_chacha::ChaCha8Rng::seed_from_u64(seed + 2);
        let mut flow = move || {
            let magnitude = 10f64.powf(flows.random_range(-4.0..3.0));
            if flows.random_bool(0.5) {
                magnitude
            } else {
                -magnitude
            }
        };
        let mut c = Cols {
            flux: (0..n)
                .map(|k| match k % 7 {
                    5 => 0.0,
                    6 => -0.0,
                    _ => flow(),
                })
                .collect(),
            temp: (0..n)
                .map(|_| pick(&[400.0, 380.0], 390.0, 410.0))
                .collect(),
            roast: (0..n)
                .map(|_| pick(&[0.0, 1.0, 0.999_999], 0.0, 1.0))
                .collect(),
            source: (0..n).map(|_| pick(&[0.0, -0.0], -100.0, 200.0)).collect(),
            mask: Vec::new(),
            kind: Vec::new(),
            rmass: (0..n).map(|_| pick(&[1.5e-4], 1e-4, 2e-4)).collect(),
            radius: vec![0.003; n],
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed + 1);
        c.mask = (0..n)
            .map(|_| if rng.random_bool(0.8) { 3 } else { 1 })
            .collect();
        c.kind = (0..n).map(|_| rng.random_range(1..=ntypes)).collect();
        c
    }

    fn block(c: &mut Cols) -> Block<'_> {
        Block {
            flux: &mut c.flux,
            temp: &mut c.temp,
            roast: &mut c.roast,
            source: &c.source,
            mask: &c.mask,
            kind: &c.kind,
            rmass: &c.rmass,
            radius: &c.radius,
        }
    }

    fn bits(c: &Cols) -> Vec<u64> {
        [&c.flux, &c.temp, &c.roast]
            .iter()
            .flat_map(|v| v.iter().map(|x| x.to_bits()))
            .collect()
    }

    /// The block update as the sweep chooses it (`update_block`, endothermic) against
    /// `any_block` (`roast_step` particle by particle) on the same block.
    fn same_as_roast_step(ntypes: usize, n: usize, seed: u64) -> Cols {
        let capacity = [1800.0, 1300.0, 500.0];
        let roast_heat = [-2.0e5, -1.5e5, -1.0];
        let roast_temp = [400.0, 395.0, 401.0];
        let params = RoastParams {
            group: 2,
            dt: 0.3,
            capacity: &capacity[..ntypes],
            roast_heat: &roast_heat[..ntypes],
            roast_temp: &roast_temp[..ntypes],
            time_scale: None,
        };
        let (mut a, mut b) = (cols(n, ntypes, seed), cols(n, ntypes, seed));
        let sum_a = any_block(block(&mut a), params);
        let sum_b = update_block(block(&mut b), params, true);
        let what = format!("{ntypes} type(s), {n} particles, seed {seed}");
        assert_eq!(bits(&a), bits(&b), "{what}");
        assert_eq!(sum_a.map(f64::to_bits), sum_b.map(f64::to_bits), "{what}");
        a
    }

    #[test]
    fn the_endothermic_block_gives_the_bits_of_roast_step() {
        for ntypes in [1, 3] {
            // whole blocks and a short one: some particles roasted, some were capped at
            // 1, some stayed put
            for (seed, n) in [(1, SUM_BLOCK), (2, 37)] {
                let a = same_as_roast_step(ntypes, n, seed);
                assert_ne!(bits(&a), bits(&cols(n, ntypes, seed)), "the block changed");
                assert!(a.roast.contains(&1.0));
                assert!(a
                    .roast
                    .iter()
                    .zip(&cols(n, ntypes, seed).roast)
                    .any(|(x, y)| x > y));
            }
            // blocks of one to three particles: each sum holds one to three terms, so a
            // term's last bit is not lost in a larger sum
            for seed in 10..400 {
                same_as_roast_step(ntypes, 1 + seed as usize % 3, seed);
            }
        }
    }
}
