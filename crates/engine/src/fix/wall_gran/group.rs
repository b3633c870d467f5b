//! The contacts of a run of walls in one call on the worker threads.
//!
//! A script's walls follow each other in the step's `post_force` (a bed has
//! a floor and four sides), and each adds only to its own near particles. The
//! step therefore hands the walls that come one after the other to
//! [`apply`] together: the particles are cut into one index range per thread,
//! and each thread computes, for the particles of its range, the contacts of
//! every wall in definition order. Every particle so receives its walls'
//! forces, torques and heat in the order separate calls would add them, on
//! one thread, and the results are the same to the bit for any number of
//! threads and whether the walls are computed together or one by one.
//!
//! Together, the walls cost one call on the workers instead of one each
//! (with two threads and the 10 648-particle bed, five calls of about
//! 25 us took 1.3-1.6 times less than on one thread, most of it spent
//! handing the work over and waiting for the slower thread). The ranges are
//! the contact pass's own (so every particle stays with one core through the
//! step) unless one of them would hold too large a share of the walls' near
//! particles; then they are balanced over all the walls' near particles (one
//! wall's near particles may all lie in one range, a side wall across the
//! slowest axis of the sort; the sum over the walls rarely does). See
//! [`wall_bounds`].
//!
//! Each wall's total force is summed over its near particles in index order,
//! on one thread, when it is read (`WallGran::vector`): on most steps nobody does.

use super::{batched_walls, WallGran};
use crate::contact::MaterialTable;
use crate::contact_pass::{RangeSums, WallBatch, WallLanes};
use crate::heat::Conduction;
use crate::parallel::{split_at_bounds as split, Bounds, PerThread};
use crate::particles::Particles;
use crate::world::World;
use smallvec::SmallVec;

/// One value per wall of a call: on the stack for up to eight walls (a bed's floor and
/// four sides), so that the call allocates nothing.
pub(crate) type PerWall<T> = SmallVec<[T; 8]>;

/// Near particles (all the call's walls together) per thread below which fewer threads
/// are used: the contacts are computed on at most as many threads as the contact pass ran
/// on (one when it ran on one: `World::ranges` empty), and on fewer when there are fewer
/// than this many near particles per thread (a range may still hold fewer: the pass's
/// ranges are taken when none holds more than 1.5 even shares, see [`wall_bounds`]). A
/// call on the workers costs about 0.3 us with two threads (`parallel::handoff`), 2-4 us
/// with more (a rayon scope).
const MIN_NEAR_PER_THREAD: usize = 128;

/// What every thread reads while computing one wall's contacts.
pub(super) struct WallStep<'a> {
    pub p: &'a Particles,
    pub mat: &'a MaterialTable,
    pub hl: usize,
    pub dt: f64,
    pub update_history: bool,
    /// Wall temperature, conduction set-up and the temperature column.
    pub heat: Option<(f64, &'a Conduction, &'a [f64])>,
    /// The batched kernel's settings, when it covers the wall's model.
    pub batch: Option<WallBatch>,
}

/// The columns the walls write for one thread's range: the range's sums (their heat
/// flow and conductance sum empty when no wall of the call adds to them) and the walls'
/// heat transfer coefficient (empty unless stored).
pub(super) struct RangeColumns<'a> {
    pub sums: RangeSums<'a>,
    pub wall_data: &'a mut [f64],
}

/// One wall's share of one thread's range.
pub(super) struct WallTask<'s, 'a> {
    /// The wall's near particles in the range (indices into the whole particle store).
    pub near: &'a [u32],
    /// The wall's contact history of the range, `hl` values per particle (empty
    /// without history).
    pub hist: &'a mut [f64],
    /// The force on each near particle of the range, for the wall's total.
    pub force: &'a mut [[f64; 3]],
    pub cols: &'s mut RangeColumns<'a>,
}

/// One wall's part of one range: its near particles there, their history and their
/// forces from the wall (the first three fields of a [`WallTask`]).
type WallShare<'a> = (&'a [u32], &'a mut [f64], &'a mut [[f64; 3]]);

/// The values one wall owns during a call (taken out of the wall and the particles).
struct Own {
    hist: Vec<f64>,
    force: Vec<[f64; 3]>,
}

/// One call of a run of walls: what it takes out of the walls and the particle store
/// for its duration ([`WallCall::take`]), cut into one task per particle range
/// ([`WallCall::ranges`]), and put back at its end ([`WallCall::put_back`]). The forces,
/// torques, heat flow and conductance sum it adds to are the caller's: the particle
/// store's in [`apply`], the contact pass's ranges when the walls run in the pass's
/// tasks (`fix::range_forces`).
pub(crate) struct WallCall<'w> {
    walls: PerWall<&'w mut WallGran>,
    own: PerWall<Own>,
    lanes: Vec<WallLanes>,
    /// Whether a wall of the call conducts heat (it has a temperature and a heat fix is
    /// enabled), and whether the conductance sum is due at this step.
    heat: bool,
    sum_conductance: bool,
    /// The walls' heat transfer coefficient column (empty unless `heat` and stored).
    wall_data: Vec<f64>,
    update_history: bool,
}

impl<'w> WallCall<'w> {
    /// Take what a call of `walls` needs (the walls without a material, before a run's
    /// init, are left out); None when no wall is left.
    pub fn take(
        walls: impl IntoIterator<Item = &'w mut WallGran>,
        w: &mut World,
        update_history: bool,
    ) -> Option<Self> {
        let mut walls: PerWall<&'w mut WallGran> =
            walls.into_iter().filter(|x| x.material.is_some()).collect();
        if walls.is_empty() {
            return None;
        }
        let builds = w.neighbor.builds;
        super::near::update(&mut walls, w, builds);
        let cond = w.conduction.as_ref().filter(|c| c.enabled);
        let heat = cond.filter(|_| walls.iter().any(|x| x.conducting().is_some()));
        let sum_conductance = heat.is_some_and(|c| c.stability.due(builds));
        let p = &mut w.particles;
        let wall_data = take(p, heat.and_then(|c| c.wall_data));
        let own = walls
            .iter_mut()
            .map(|x| {
                // zeroed by the threads, each its range's (only the length is set here)
                let mut force = std::mem::take(&mut x.near_force);
                force.resize(x.near.len(), [0.0; 3]);
                Own {
                    hist: take(p, x.history),
                    force,
                }
            })
            .collect();
        let lanes = std::mem::take(&mut walls[0].lanes);
        Some(WallCall {
            walls,
            own,
            lanes,
            heat: heat.is_some(),
            sum_conductance,
            wall_data,
            update_history,
        })
    }

    /// The heat flow and conductance sum columns the call adds to, when it does.
    fn heat_columns(&self, w: &World) -> [Option<crate::particles::PropId>; 2] {
        let c = w.conduction.as_ref().filter(|_| self.heat);
        [
            c.map(|c| c.flux),
            c.filter(|_| self.sum_conductance).map(|c| c.conductance),
        ]
    }

    /// The walls' near particles.
    fn near(&self) -> PerWall<&[u32]> {
        self.walls.iter().map(|x| x.near.as_slice()).collect()
    }

    /// One task per particle range of `bounds` (from 0 to the owned particles), for the
    /// particles `p` (whose forces and torques the caller holds), time step `dt` and the
    /// run's conduction model: `push(t, task)` for each range `t` in turn.
    pub fn ranges<'s>(
        &'s mut self,
        p: &'s Particles,
        dt: f64,
        conduction: Option<&'s Conduction>,
        bounds: &[usize],
        mut push: impl FnMut(usize, WallRange<'s>),
    ) {
        let threads = bounds.len() - 1;
        if self.lanes.len() < threads {
            self.lanes.resize_with(threads, WallLanes::default);
        }
        // each wall's shares of the ranges, taken range by range below
        let mut shares: PerWall<_> = self
            .walls
            .iter()
            .zip(self.own.iter_mut())
            .map(|(x, o)| {
                let x: &'s WallGran = x;
                let hl = x.model.history_len();
                (x, wall_shares(x, bounds, hl, o).into_iter())
            })
            .collect();
        let width = usize::from(!self.wall_data.is_empty());
        let data = split(self.wall_data.as_mut_slice(), width, bounds);
        for (t, (lanes, wall_data)) in self.lanes.iter_mut().zip(data).enumerate() {
            let walls = shares
                .iter_mut()
                .filter_map(|(x, s)| Some((*x, s.next()?)))
                .collect();
            let range = WallRange {
                walls,
                lanes,
                wall_data,
                p,
                dt,
                conduction: conduction.filter(|c| c.enabled),
                update_history: self.update_history,
                heat: self.heat,
                sum_conductance: self.sum_conductance,
            };
            push(t, range);
        }
    }

    /// Give the walls and the particle store back what [`WallCall::take`] took.
    pub fn put_back(self, w: &mut World) {
        let p = &mut w.particles;
        let mut walls = self.walls;
        if self.heat {
            if let Some(c) = w.conduction.as_ref().and_then(|c| c.wall_data) {
                p.extra[c.0].data = self.wall_data;
            }
        }
        walls[0].lanes = self.lanes;
        for (x, o) in walls.iter_mut().zip(self.own) {
            if let Some(c) = x.history {
                p.extra[c.0].data = o.hist;
            }
            // the wall's total force is summed from these when it is read (`WallGran::vector`)
            x.near_force = o.force;
        }
    }
}

/// A column taken out of the particle store (empty for None).
fn take(p: &mut Particles, c: Option<crate::particles::PropId>) -> Vec<f64> {
    c.map_or_else(Vec::new, |c| std::mem::take(&mut p.extra[c.0].data))
}

/// The walls' contacts with the particles of one range: each wall's share of it, in
/// definition order.
pub(crate) struct WallRange<'s> {
    walls: PerWall<(&'s WallGran, WallShare<'s>)>,
    lanes: &'s mut WallLanes,
    wall_data: &'s mut [f64],
    p: &'s Particles,
    dt: f64,
    /// The conduction model, when enabled.
    conduction: Option<&'s Conduction>,
    update_history: bool,
    heat: bool,
    sum_conductance: bool,
}

impl WallRange<'_> {
    /// Compute the contacts and add them to the range's sums `s` (its heat flow and
    /// conductance sum are left alone when the walls conduct no heat, or the sum is not
    /// due).
    pub fn run(&mut self, s: &mut RangeSums<'_>) {
        let mut cols = RangeColumns {
            sums: RangeSums {
                lo: s.lo,
                f: &mut *s.f,
                torque: &mut *s.torque,
                flux: if self.heat { &mut *s.flux } else { &mut [] },
                g: if self.heat && self.sum_conductance {
                    &mut *s.g
                } else {
                    &mut []
                },
            },
            wall_data: &mut *self.wall_data,
        };
        let (p, dt, update_history) = (self.p, self.dt, self.update_history);
        for (wall, (near, hist, force)) in self.walls.drain(..) {
            let mat = wall
                .material
                .as_ref()
                .expect("walls without material left out");
            let hl = wall.model.history_len();
            let step = WallStep {
                p,
                mat,
                hl,
                dt,
                update_history,
                heat: wall
                    .conducting()
                    .zip(self.conduction)
                    .map(|(tw, c)| (tw, c, p.values(c.temp))),
                batch: WallBatch::new(&wall.model, hl, mat, dt, update_history)
                    .filter(|_| batched_walls()),
            };
            // a near particle out of contact gets no force from the wall
            force.fill([0.0; 3]);
            let task = WallTask {
                near,
                hist,
                force,
                cols: &mut cols,
            };
            wall.contacts(&step, task, self.lanes);
        }
    }
}

/// Compute the contacts of `walls` (in this order for every particle) and add their
/// forces, torques and heat to the particles.
pub fn apply(walls: &mut [&mut WallGran], w: &mut World, update_history: bool) {
    let Some(mut call) = WallCall::take(walls.iter_mut().map(|x| &mut **x), w, update_history)
    else {
        return;
    };
    let shared = call.heat_columns(w);
    let p = &mut w.particles;
    let [mut flux, mut g] = shared.map(|c| take(p, c));
    let mut f = std::mem::take(&mut p.f);
    let mut torque = std::mem::take(&mut p.torque);
    {
        let p = &w.particles;
        let n = p.nlocal;
        let pass_threads = w.ranges.len().saturating_sub(1).max(1);
        // the pass cut owned particles and ghosts together: its ranges of the owned ones,
        // as the per-particle loops take them
        let pass = crate::parallel::range_bounds(&w.ranges, n);
        let bounds = {
            let near = call.near();
            let total: usize = near.iter().map(|x| x.len()).sum();
            let threads = (total / MIN_NEAR_PER_THREAD).clamp(1, pass_threads);
            wall_bounds(&near, &pass, threads, n)
        };
        let mut ranges: PerThread<WallRange<'_>> = PerThread::new();
        call.ranges(p, w.dt, w.conduction.as_ref(), &bounds, |_, r| {
            ranges.push(r)
        });
        let (flux_width, g_width) = (usize::from(!flux.is_empty()), usize::from(!g.is_empty()));
        let columns = split(&mut f[..n], 1, &bounds)
            .into_iter()
            .zip(split(&mut torque[..n], 1, &bounds))
            .zip(
                split(flux.as_mut_slice(), flux_width, &bounds)
                    .into_iter()
                    .zip(split(g.as_mut_slice(), g_width, &bounds)),
            )
            .zip(bounds.windows(2).map(|r| r[0]));
        let tasks = ranges.into_iter().zip(columns);
        let job = |(mut range, (((f, torque), (flux, g)), lo)): (WallRange<'_>, _)| {
            range.run(&mut RangeSums {
                lo,
                f,
                torque,
                flux,
                g,
            })
        };
        // on the pass's ranges, the walls' time counts in the pass's balance
        if bounds == pass {
            w.workers.run_ranges(tasks, job);
        } else {
            w.workers.run(tasks, job);
        }
    }
    let p = &mut w.particles;
    p.f = f;
    p.torque = torque;
    for (c, v) in shared.into_iter().zip([flux, g]) {
        if let Some(c) = c {
            p.extra[c.0].data = v;
        }
    }
    call.put_back(w);
}

/// The particle ranges (bounds from 0 to `n`, the owned particles) the walls are computed
/// on, one per thread: the contact pass's ranges `pass` (cut to the owned particles, as the
/// per-particle loops take them) when there are `threads` of them and none holds more than
/// 1.5 times an even share of all the walls' `near` particles; else ranges with about
/// equal shares of them.
///
/// On the pass's ranges every particle's values stay with one core through the step;
/// cut elsewhere, the particles between the two cuts went from core to core twice a step
/// (bed10k with two threads: the pass cut at 6 200-6 800 of 10 648 particles, balanced by
/// the threads' speeds, the near particles' cut at 5 234; 1 100 particles apart, and the
/// step 2.6 % slower, median of 16 alternating rounds). A wall across the sort's slowest
/// axis puts all its near particles in one of the pass's ranges: then the work is cut evenly.
fn wall_bounds(near: &[&[u32]], pass: &[usize], threads: usize, n: usize) -> Bounds {
    let total: usize = near.iter().map(|x| x.len()).sum();
    // the near particles below particle index `b`, over all the walls
    let below = |b: usize| -> usize {
        near.iter()
            .map(|x| x.partition_point(|&i| (i as usize) < b))
            .sum()
    };
    if threads > 1 && pass.len() == threads + 1 && pass.last() == Some(&n) {
        let most = pass
            .windows(2)
            .map(|r| below(r[1]) - below(r[0]))
            .max()
            .unwrap_or(0);
        if 2 * most * threads <= 3 * total {
            return pass.iter().copied().collect();
        }
    }
    let mut bounds: Bounds = smallvec::smallvec![0];
    for t in 1..threads {
        let want = t * total / threads;
        let lo = *bounds.last().unwrap_or(&0);
        // the first index at or after the last cut with `want` near particles below it
        let (mut a, mut b) = (lo, n);
        while a < b {
            let m = a + (b - a) / 2;
            if below(m) < want {
                a = m + 1;
            } else {
                b = m;
            }
        }
        bounds.push(a);
    }
    bounds.push(n);
    bounds
}

/// Cut one wall's near particles, history and near forces at the particle ranges
/// `bounds`.
fn wall_shares<'a>(
    x: &'a WallGran,
    bounds: &[usize],
    hl: usize,
    own: &'a mut Own,
) -> PerThread<WallShare<'a>> {
    let width = if own.hist.is_empty() { 0 } else { hl };
    let mut hist = split(own.hist.as_mut_slice(), width, bounds).into_iter();
    // the near particles (in index order) of each range
    let at: Bounds = bounds
        .iter()
        .map(|&b| x.near.partition_point(|&i| (i as usize) < b))
        .collect();
    let mut near = &x.near[..];
    let mut force = own.force.as_mut_slice();
    at.windows(2)
        .map(|a| {
            let (mine, rest) = near.split_at(a[1] - a[0]);
            let (fo, force_rest) = std::mem::take(&mut force).split_at_mut(a[1] - a[0]);
            near = rest;
            force = force_rest;
            (mine, hist.next().unwrap_or_default(), fo)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::wall_bounds;

    #[test]
    fn the_walls_take_the_pass_ranges_unless_one_would_hold_too_many_near_particles() {
        // 100 particles; near particles spread (every 5th) and all in the first fifth
        let spread: Vec<u32> = (0..100).step_by(5).collect();
        let low: Vec<u32> = (0..20).collect();
        // the pass cut at 60: 12 and 8 of the 20 spread ones (at most 1.5 x 10): kept
        assert_eq!(
            wall_bounds(&[&spread], &[0, 60, 100], 2, 100).to_vec(),
            [0, 60, 100]
        );
        // a floor and a side wall together: 20 + 12 below 60, 8 above (32 > 1.5 x 20)
        let cut = wall_bounds(&[&low, &spread], &[0, 60, 100], 2, 100).to_vec();
        assert_ne!(cut, [0, 60, 100]);
        assert_eq!(cut.len(), 3);
        // the even cut: 20 of the 40 near particles below it
        let below = |b: usize| {
            low.partition_point(|&i| (i as usize) < b)
                + spread.partition_point(|&i| (i as usize) < b)
        };
        assert_eq!(below(cut[1]), 20);
        // no pass ranges (the pass ran on one thread), or another count: the even cut (the
        // first index with 10 of the 20 spread ones below it)
        assert_eq!(wall_bounds(&[&spread], &[], 2, 100).to_vec(), [0, 46, 100]);
        assert_eq!(
            wall_bounds(&[&spread], &[0, 30, 60, 100], 2, 100).to_vec(),
            [0, 46, 100]
        );
        assert_eq!(
            wall_bounds(&[&spread], &[0, 60, 100], 1, 100).to_vec(),
            [0, 100]
        );
    }
}
