//! The contact pass: one loop over the pair list computing, for every pair in
//! contact, the force, the torques and (when a heat model is active) the heat
//! flow, from the same geometry.
//!
//! # Order of the additions, and threads
//!
//! Every particle receives the contributions of its pairs in list order (the
//! list is sorted by its first particle). That order fixes the rounding, so
//! it is kept whatever the number of threads, and the result is the same to
//! the bit for any thread count:
//!
//! * one thread ([`compute`]) evaluates the pairs in list order and adds each
//!   to both particles;
//! * with T threads ([`partition`]) the particles are cut into T contiguous
//!   index ranges and the list into the T segments whose first particle lies
//!   in each range. A pair whose second particle lies in another range is a
//!   *cross* pair. Each thread, for the particles of its range only, evaluates
//!   and adds the cross pairs of the earlier segments that reach its range (on
//!   a copy of their history), evaluates and adds its own segment (writing its
//!   pairs' history), and evaluates and adds the cross pairs of the later
//!   segments that reach its range: the contributions of every pair in list
//!   order, the threads hardly ever waiting for each other during the pass (a
//!   cross pair is evaluated by the threads of both its particles, to the same
//!   bits).
//!
//! # Kernels
//!
//! `model hertz` without cohesion or rolling friction (with any tangential
//! model) is evaluated by the batched SIMD kernel ([`batch`]); every other
//! model by the scalar models of [`crate::contact`] ([`PairEval`]). Both give
//! the same bits for the same pair. [`WallLanes`] runs the same lane loops for
//! the contacts of primitive walls (`fix wall/gran`).

mod accumulate;
mod batch;
mod kernel;
mod partition;
pub(crate) mod prefetch;
mod same_size;
mod shared_history;
mod wall_lanes;

pub(crate) use accumulate::RangeSums;
pub use wall_lanes::{WallBatch, WallLane, WallLanes};

use crate::contact::{ContactForces, ContactModel, MaterialTable, PairContact};
use crate::fix::range_forces::{RangeForces, RangeTask};
use crate::heat::Conduction;
use crate::parallel::PerThread;
use crate::particles::Particles;
use crate::world::World;
use accumulate::{Accumulator, HeatCols, HeatData};
use kernel::{Block, Kernel};
use same_size::SameSize;
use std::time::{Duration, Instant};

/// One pair's contribution (zero when not in contact).
#[derive(Clone, Copy, Debug, Default)]
pub struct PairResult {
    /// Force on the first particle (the second gets the negative).
    pub force: [f64; 3],
    /// Torque on the first particle.
    pub torque_i: [f64; 3],
    /// Torque on the second particle.
    pub torque_j: [f64; 3],
    /// `x_i - x_j`.
    pub delta: [f64; 3],
    /// Heat flow into the first particle (W); the second gets the negative.
    pub heat: f64,
    /// Contact area used for conduction (store_contact_data).
    pub area: f64,
    /// Conductance of the contact (W/K).
    pub conductance: f64,
    /// Whether the pair touches.
    pub touching: bool,
    /// Whether the pair conducted heat.
    pub conducting: bool,
}

/// Scratch space of the contact pass, kept between steps (no allocation in the step).
#[derive(Default)]
pub struct ContactScratch {
    /// Lane buffers of the batched kernel, one per thread.
    blocks: Vec<Block>,
    /// The thread partition of the current pair list.
    partition: partition::Partition,
}

/// The particle columns a pass reads.
pub(super) struct Columns<'a> {
    /// Particles (owned and ghosts): every column holds at least this many values.
    pub n: usize,
    pub x: &'a [[f64; 3]],
    pub v: &'a [[f64; 3]],
    pub omega: &'a [[f64; 3]],
    pub radius: &'a [f64],
    pub rmass: &'a [f64],
    pub mask: &'a [u32],
    pub kind: &'a [usize],
    /// Temperatures (empty without conduction).
    pub temp: &'a [f64],
    /// The radius and mass of every particle, when all are the same (see [`same_size`]; looked
    /// at only for the batched kernel, None otherwise).
    pub same_size: Option<SameSize>,
}

impl<'a> Columns<'a> {
    fn new(p: &'a Particles, temp: Option<&'a [f64]>) -> Self {
        Columns {
            n: p.x.len(),
            x: &p.x,
            v: &p.v,
            omega: &p.omega,
            radius: &p.radius,
            rmass: &p.rmass,
            mask: &p.mask,
            kind: &p.kind,
            temp: temp.unwrap_or_default(),
            same_size: None,
        }
    }

    /// The columns cut to exactly `n` values, where the caller's loop can see it (so one
    /// check of an index against `n` covers every column).
    #[inline(always)]
    pub fn cut(&self) -> Columns<'a> {
        let n = self.n;
        Columns {
            n,
            x: &self.x[..n],
            v: &self.v[..n],
            omega: &self.omega[..n],
            radius: &self.radius[..n],
            rmass: &self.rmass[..n],
            mask: &self.mask[..n],
            kind: &self.kind[..n],
            temp: if self.temp.is_empty() {
                self.temp
            } else {
                &self.temp[..n]
            },
            same_size: self.same_size,
        }
    }
}

/// What evaluating a pair needs, borrowed from the world (read-only).
struct PairEval<'a> {
    cols: Columns<'a>,
    model: &'a ContactModel,
    mat: &'a MaterialTable,
    /// The conduction model, when heat flows in this pass.
    cond: Option<&'a Conduction>,
    frozen: u32,
    dt: f64,
    update_history: bool,
}

impl PairEval<'_> {
    /// The contact of pair `pr` for the scalar models, None when the two do not touch.
    #[inline(always)]
    fn contact(&self, pr: [u32; 2]) -> Option<PairContact> {
        let p = &self.cols;
        let (i, j) = (pr[0] as usize, pr[1] as usize);
        let (xi, xj) = (p.x[i], p.x[j]);
        let delta = [xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2]];
        let rsq = delta[0] * delta[0] + delta[1] * delta[1] + delta[2] * delta[2];
        let radsum = p.radius[i] + p.radius[j];
        if rsq >= radsum * radsum {
            // LIGGGHTS 3.8.0 keeps the history of a pair that separated until the
            // next neighbor rebuild (see neighbor::Neighbor::build)
            return None;
        }
        Some(PairContact {
            delta,
            rsq,
            radi: p.radius[i],
            radj: p.radius[j],
            massi: p.rmass[i],
            massj: p.rmass[j],
            frozen_i: p.mask[i] & self.frozen != 0,
            frozen_j: p.mask[j] & self.frozen != 0,
            vi: p.v[i],
            vj: p.v[j],
            omegai: p.omega[i],
            omegaj: p.omega[j],
            typei: p.kind[i] - 1,
            typej: p.kind[j] - 1,
            dt: self.dt,
            update_history: self.update_history,
        })
    }

    /// The pair's contribution, None when the two do not touch.
    #[inline(always)]
    fn eval(&self, pr: [u32; 2], hist: &mut [f64]) -> Option<PairResult> {
        let c = self.contact(pr)?;
        let (delta, rsq) = (c.delta, c.rsq);
        let p = &self.cols;
        let (i, j) = (pr[0] as usize, pr[1] as usize);
        let ContactForces {
            force_i,
            torque_i,
            torque_j,
            ..
        } = self.model.pair(self.mat, &c, hist);
        let mut res = PairResult {
            force: force_i,
            torque_i,
            torque_j,
            delta,
            touching: true,
            ..PairResult::default()
        };
        if let Some(cond) = self.cond {
            let temp = p.temp;
            if (p.mask[i] | p.mask[j]) & cond.group != 0 {
                let r = rsq.sqrt();
                let area = cond.pair_area(r, p.radius[i], p.radius[j], c.typei, c.typej);
                let hc = cond.pair_conductance(area, c.typei, c.typej);
                res.heat = hc * (temp[j] - temp[i]);
                res.area = area;
                res.conductance = hc;
                res.conducting = true;
            }
        }
        Some(res)
    }
}

impl<'a> PairEval<'a> {
    #[allow(clippy::too_many_arguments)]
    fn new(
        p: &'a Particles,
        model: &'a ContactModel,
        mat: &'a MaterialTable,
        cond: Option<&'a Conduction>,
        temp: Option<&'a [f64]>,
        frozen: u32,
        dt: f64,
        update_history: bool,
    ) -> Self {
        PairEval {
            cols: Columns::new(p, temp),
            model,
            mat,
            cond,
            frozen,
            dt,
            update_history,
        }
    }
}

/// Pairs per thread of the pass below which it uses fewer threads: a shorter list runs on
/// fewer threads than there are (one below twice this), and so do the walls and the
/// per-particle loops, which follow the pass's ranges (the balance by the threads' speeds
/// may then give a thread fewer than this).
///
/// A call on the second thread costs about 0.3 us (2-4 us through a rayon scope with more
/// threads), and the threads hardly wait for each other inside the pass, so a share of 512
/// pairs (about 20 us of work) gains: on two threads heatTransfer_1 (890 spheres, 4 100
/// pairs; its pass 1.28 times faster) and the roasting example (512 spheres, 1 344 pairs)
/// ran 1.05-1.25 and 1.13-1.19 times faster than on one (medians of 6 to 14 alternating
/// rounds, 2026-12-17); before, the pass went parallel only from 16 384 pairs, and both
/// ran on one thread. Their per-particle loops, about 1 us each, take longer on two
/// threads (about 1.5 us more a call), but running them on one thread after a pass on two
/// moved each range's values from core to core every step and cost as much.
///
/// With more than two threads a call goes through a rayon scope (2-4 us, against 0.3 us
/// for the two-thread slot): then each thread takes at least [`SCOPE_PAIRS_PER_THREAD`]
/// (not measured here: the benchmark machine has two cores).
pub(crate) const MIN_PAIRS_PER_THREAD: usize = 512;

/// [`MIN_PAIRS_PER_THREAD`] when the workers are more than two (a call costs about ten
/// times as much).
const SCOPE_PAIRS_PER_THREAD: usize = 4 * MIN_PAIRS_PER_THREAD;

/// The threads the pass runs on for `pairs` pairs with `workers` threads.
fn pass_threads(pairs: usize, workers: usize) -> usize {
    let per = if workers > 2 {
        SCOPE_PAIRS_PER_THREAD
    } else {
        MIN_PAIRS_PER_THREAD
    };
    (pairs / per).clamp(1, workers.max(1))
}

/// Compute all particle-particle contacts: clear the forces, torques and the heat columns
/// the pass adds to (heat flux, contact count and area; the directional flux when
/// [`Conduction::sum_dirflux`] is set; the conductance sum when the stability check is due),
/// then add every pair's contribution.
///
/// `update_history` is false for the setup force computation before the first step (as LIGGGHTS).
pub fn compute(w: &mut World, scratch: &mut ContactScratch, update_history: bool) {
    compute_with(w, scratch, update_history, false, None);
}

/// [`compute`], each thread going on in its task to the `post_force` fixes of `after` for
/// its range (see `fix::range_forces`). Returns the time the calling thread spent on them.
pub(crate) fn compute_then(
    w: &mut World,
    scratch: &mut ContactScratch,
    update_history: bool,
    after: &mut RangeForces<'_>,
) -> Duration {
    compute_with(w, scratch, update_history, false, Some(after))
}

/// [`compute_then`]; `scalar_only` keeps the batched kernel out (the tests' reference).
fn compute_with(
    w: &mut World,
    scratch: &mut ContactScratch,
    update_history: bool,
    scalar_only: bool,
    after: Option<&mut RangeForces<'_>>,
) -> Duration {
    // every column the pass adds to is cleared by it (each thread its own range); the
    // directional flux and the conductance sum only on the steps something reads them
    let builds = w.neighbor.builds;
    // what the integrator's sweep did at the start of this step: the owned particles'
    // forces and torques set to zero, the radii and masses compared
    let swept = w.swept.take().filter(|s| s.step == w.step);
    let zero_below = if swept.is_some() {
        w.particles.nlocal
    } else {
        0
    };
    let heat_cols = w.conduction.as_ref().map(|c| HeatCols {
        flux: c.flux,
        dirflux: c.sum_dirflux.then_some(c.dirflux),
        conductance: c.stability.due(builds).then_some(c.conductance),
        data: c.contact_data,
    });
    let model = w
        .pair
        .as_ref()
        .and_then(|p| Some((&p.model, p.material.as_ref()?)));
    let Some((model, mat)) = model else {
        debug_assert!(
            after.is_none(),
            "the fixes after the pass are planned with a pair style"
        );
        let p = &mut w.particles;
        let mut heat = HeatData::take(p, heat_cols);
        Accumulator::new(&mut p.f, &mut p.torque, heat.as_mut())
            .forces_zero_below(zero_below)
            .clear();
        if let (Some(h), Some(cols)) = (heat, heat_cols) {
            h.put(p, cols);
        }
        return Duration::ZERO;
    };
    let cond = w
        .conduction
        .as_ref()
        .filter(|c| c.enabled && update_history);
    let list = &mut w.neighbor.list;
    let hl = list.hist_len;
    let threads = pass_threads(list.pairs.len(), w.workers.threads());
    if scratch.blocks.len() < threads {
        scratch.blocks.resize_with(threads, Block::default);
    }
    let p = &mut w.particles;
    let mut spent = Duration::ZERO;
    let mut heat = HeatData::take(p, heat_cols);
    let mut f = std::mem::take(&mut p.f);
    let mut torque = std::mem::take(&mut p.torque);
    {
        let temp = cond.map(|c| p.values(c.temp));
        let mut ev = PairEval::new(
            p,
            model,
            mat,
            cond,
            temp,
            w.frozen_bits,
            w.dt,
            update_history,
        );
        let kernel = if scalar_only {
            Kernel::Scalar
        } else {
            Kernel::choose(&ev, hl)
        };
        // only the batched kernel has a path for equal spheres; the integrator's sweep may
        // have looked already (the ghosts are copies of owned particles)
        if matches!(kernel, Kernel::Batch(_)) {
            ev.cols.same_size = match swept {
                Some(s) => s
                    .equal_spheres
                    .map(|[radius, mass]| SameSize { radius, mass }),
                None => SameSize::of(&p.radius, &p.rmass),
            };
        }
        let out =
            Accumulator::new(&mut f, &mut torque, heat.as_mut()).forces_zero_below(zero_below);
        let conduction = w.conduction.as_ref();
        // the fixes' tasks that follow the pass, one per range (none without `after`)
        let mut then: PerThread<RangeTask<'_>> = PerThread::new();
        if threads > 1 {
            let part = &mut scratch.partition;
            part.update(w.neighbor.builds, &list.pairs, p.len(), threads, &w.workers);
            if let Some(a) = after {
                a.tasks(p, w.dt, conduction, &part.bounds, &mut then);
            }
            spent = partition::run(
                &ev,
                kernel,
                part,
                &mut scratch.blocks[..threads],
                out,
                &list.pairs,
                &mut list.history,
                hl,
                &w.workers,
                &mut then,
            );
            w.ranges.clone_from(&part.bounds);
        } else {
            w.ranges.clear();
            let mut out = out;
            out.clear();
            kernel::run(
                &ev,
                kernel,
                &mut scratch.blocks[0],
                &list.pairs,
                &mut list.history,
                hl,
                true,
                &mut out,
            );
            if let Some(a) = after {
                let start = Instant::now();
                a.tasks(p, w.dt, conduction, &[0, p.len()], &mut then);
                if let Some(task) = then.first_mut() {
                    task.run(&mut out.sums());
                }
                spent = start.elapsed();
            }
        }
    }
    p.f = f;
    p.torque = torque;
    if let (Some(h), Some(cols)) = (heat, heat_cols) {
        h.put(p, cols);
    }
    spent
}

#[cfg(test)]
pub(crate) mod tests;
