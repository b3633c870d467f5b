//! Neighbor lists: bins, a half list of candidate pairs, and contact history.
//!
//! A pair (i, j) is a candidate when `|x_i - x_j| < r_i + r_j + skin`. The list
//! is rebuilt when some particle has moved more than half the skin since the
//! last build (`neigh_modify check yes`), subject to `delay` and `every`, so
//! between builds no contact can be missed.
//!
//! Each pair is stored once, lower atom ID first, so the pair's orientation
//! (and with it the sign of its tangential history) never changes. A pair
//! with a periodic ghost is kept only on the side of the lower ID. Contact
//! history lives in one slot per pair and is carried across rebuilds by the
//! pair's atom IDs, so it survives re-ordering and re-wrapping.
//!
//! A build that gives one particle more neighbors than `neigh_modify one` stops
//! the run, as in LIGGGHTS ([`limit`]).

pub mod bins;
mod build;
mod history;
pub mod limit;
pub mod reach;
pub mod sort;

pub use limit::Overflow;

use crate::parallel::Workers;
use crate::particles::Particles;
use std::sync::atomic::{AtomicBool, Ordering};

/// `neighbor` and `neigh_modify` settings.
#[derive(Clone, Debug)]
pub struct NeighborSettings {
    /// Extra distance beyond contact included in the list.
    pub skin: f64,
    /// Do not rebuild until this many steps after the last build.
    pub delay: i64,
    /// Consider rebuilding only every this many steps.
    pub every: i64,
    /// Rebuild only if some particle moved more than half the skin.
    pub check: bool,
    /// The most neighbors one particle may have in the list (`neigh_modify one`).
    pub one: usize,
    /// `neigh_modify page`: LIGGGHTS' page of the list, here only checked against `one`
    /// ([`limit::page_error`]).
    pub page: usize,
}

impl Default for NeighborSettings {
    fn default() -> Self {
        // LIGGGHTS 3.8.0 defaults: skin 0.001 m (si), delay 10, every 1, check yes, one
        // 2000, page 100000
        NeighborSettings {
            skin: 0.001,
            delay: 10,
            every: 1,
            check: true,
            one: limit::DEFAULT_ONE,
            page: limit::DEFAULT_PAGE,
        }
    }
}

impl NeighborSettings {
    /// Why `delay` and `every` do not go together, if they do not: LIGGGHTS 3.8.0 stops a
    /// run whose delay is neither 0 nor a multiple of every ("Neighbor delay must be 0 or
    /// multiple of every setting").
    pub fn delay_error(&self) -> Option<String> {
        (self.delay > 0 && self.delay % self.every != 0).then(|| {
            format!(
                "neigh_modify delay {} must be 0 or a multiple of every {}, as LIGGGHTS requires \
                 (delay 0 is the setting for granular runs)",
                self.delay, self.every
            )
        })
    }

    /// LIGGGHTS' warning for a granular run whose list may wait `delay` steps before a
    /// rebuild, if it applies.
    pub fn delay_warning(&self) -> Option<String> {
        (self.delay > 0).then(|| {
            format!(
                "neigh_modify delay is {}: contacts that form before the list is rebuilt can be \
                 missed; 'neigh_modify delay 0' is heavily recommended for granular pair styles, \
                 as LIGGGHTS warns",
                self.delay
            )
        })
    }
}

/// The pair list with one history slot of `hist_len` values per pair.
#[derive(Clone, Debug, Default)]
pub struct PairList {
    /// Particle indices (i, j): `tag[i] < tag[j]`; `i` is local, `j` local or ghost.
    pub pairs: Vec<[u32; 2]>,
    /// Contact history, `hist_len` values per pair.
    pub history: Vec<f64>,
    /// Values per pair in `history`.
    pub hist_len: usize,
    /// Atom IDs of each pair, to carry history across rebuilds.
    pub ids: Vec<[i64; 2]>,
}

impl PairList {
    /// Whether the list still describes `p`'s particles: every pair's indices are in range
    /// (the first owned) and name the particles of its IDs. Between runs a command that
    /// adds, deletes, renumbers or re-orders particles (delete_atoms, displace_atoms,
    /// replicate, change_box, ...) leaves the list as it was until the next build, so a
    /// reader of the list outside a run checks this first.
    pub fn matches(&self, p: &crate::particles::Particles) -> bool {
        self.ids.len() == self.pairs.len()
            && self.pairs.iter().zip(&self.ids).all(|(&[i, j], ids)| {
                let (i, j) = (i as usize, j as usize);
                i < p.nlocal && j < p.len() && [p.tag[i], p.tag[j]] == *ids
            })
    }
}

/// Neighbor list state.
#[derive(Clone, Debug, Default)]
pub struct Neighbor {
    /// Settings.
    pub settings: NeighborSettings,
    /// The current list.
    pub list: PairList,
    /// Positions of owned particles at the last build.
    x_at_build: Vec<[f64; 3]>,
    /// Step of the last build.
    pub last_build: i64,
    /// Number of builds so far (never reset: fixes compare it to notice a rebuild).
    pub builds: u64,
    /// Builds that happened on the first step allowed by delay/every (the move may have been too large).
    pub dangerous: u64,
    /// Whether a build is needed regardless of motion (particles added or removed, first run).
    pub force_rebuild: bool,
    /// The displacement check of a step, already done by the sweep that moved the
    /// particles (see [`Neighbor::check_due`]): the step and whether a particle moved
    /// too far.
    checked: Option<(i64, bool)>,
    bins: bins::Bins,
    /// The list before the current one, kept for its blocks: the next build writes its
    /// pairs, IDs and history there (see [`build::find_pairs`]).
    spare: PairList,
}

/// What a sweep that moves the particles needs to do the displacement check of
/// [`Neighbor::decide`] on the way (see [`Neighbor::check_due`]).
#[derive(Clone, Copy, Debug)]
pub struct DueCheck<'a> {
    /// The positions of the owned particles at the last build.
    pub x_at_build: &'a [[f64; 3]],
    /// The squared distance beyond which a particle has moved too far.
    pub trigger: f64,
}

impl DueCheck<'_> {
    /// Whether one of the particles `first..first + x.len()`, now at `x`, is farther from
    /// where it was at the build than the trigger allows (see [`moved_beyond`]; a loop
    /// without an early exit, to be called for a chunk whose positions are in the cache).
    #[inline(always)]
    pub fn moved(&self, first: usize, x: &[[f64; 3]]) -> bool {
        let x0 = &self.x_at_build[first..first + x.len()];
        any_moved(x, x0, self.trigger)
    }
}

impl Neighbor {
    /// Does the list have to be rebuilt at `step`?
    ///
    /// The displacement check runs on `workers`, each thread over its range of `ranges`
    /// (the particle ranges of the step's other loops, so each reads positions its own
    /// core wrote).
    pub fn decide(
        &mut self,
        step: i64,
        p: &Particles,
        workers: &crate::parallel::Workers,
        ranges: &[usize],
    ) -> bool {
        let checked = self.checked.take();
        if self.force_rebuild || self.x_at_build.len() != p.nlocal {
            return true;
        }
        let s = &self.settings;
        // as LAMMPS: consider a build only `delay` steps or more after the last one, and
        // then every `every` steps counted from it
        let since = step - self.last_build;
        if since < s.delay || since % s.every != 0 {
            return false;
        }
        if !s.check {
            return true;
        }
        let moved = match checked {
            Some((at, moved)) if at == step => moved,
            _ => self.moved(p, workers, ranges),
        };
        // a build on the first step it was allowed may have come too late (LAMMPS "dangerous")
        if moved && since == s.delay.max(s.every) {
            self.dangerous += 1;
        }
        moved
    }

    /// Whether a particle moved farther than half the skin since the last build, each
    /// thread over its range of `ranges`.
    fn moved(&self, p: &Particles, workers: &crate::parallel::Workers, ranges: &[usize]) -> bool {
        let trigger = self.trigger();
        let n = p.nlocal;
        let bounds = crate::parallel::range_bounds(ranges, n);
        let found: crate::parallel::PerThread<AtomicBool> =
            (1..bounds.len()).map(|_| AtomicBool::new(false)).collect();
        let tasks = found.iter().zip(bounds.windows(2));
        let (x, x0) = (&p.x[..n], &self.x_at_build[..n]);
        workers.run_ranges(tasks, |(found, r)| {
            let range = r[0]..r[1];
            let moved = moved_beyond(&x[range.clone()], &x0[range], trigger);
            found.store(moved, Ordering::Relaxed);
        });
        found.iter().any(|f| f.load(Ordering::Relaxed))
    }

    /// The squared displacement beyond which the list is rebuilt (half the skin).
    fn trigger(&self) -> f64 {
        0.25 * self.settings.skin * self.settings.skin
    }

    /// The displacement check [`Neighbor::decide`] will do at `step` when nothing moves
    /// or adds particles before it (`nlocal` owned ones), if it will: a sweep that moves
    /// the particles at the start of the step may do it on the way and hand the answer
    /// over with [`Neighbor::checked_at`], so that the positions are not read again.
    pub fn check_due(&self, step: i64, nlocal: usize) -> Option<DueCheck<'_>> {
        let s = &self.settings;
        let since = step - self.last_build;
        let due = !self.force_rebuild
            && self.x_at_build.len() == nlocal
            && since >= s.delay
            && since % s.every == 0
            && s.check;
        due.then(|| DueCheck {
            x_at_build: &self.x_at_build,
            trigger: self.trigger(),
        })
    }

    /// The answer of the check of [`Neighbor::check_due`] at `step`: whether a particle
    /// moved too far. [`Neighbor::decide`] at `step` takes it instead of checking.
    pub fn checked_at(&mut self, step: i64, moved: bool) {
        self.checked = Some((step, moved));
    }

    /// Forget a check handed over (particles were moved or added after it).
    pub fn forget_check(&mut self) {
        self.checked = None;
    }

    /// The largest distance between centres that can be in the list.
    pub fn cutoff(&self, p: &Particles) -> f64 {
        2.0 * p.max_radius() + self.settings.skin
    }

    /// Rebuild the list (ghosts must already exist), carrying contact history by atom IDs
    /// ([`build`]: the search, on `workers`; [`history`]: the carry).
    ///
    /// # Panics
    ///
    /// When a particle has more neighbors than `neigh_modify one` (the run uses
    /// [`Neighbor::try_build`] and [`Neighbor::build_after`], which report it).
    pub fn build(&mut self, step: i64, p: &Particles, hist_len: usize, workers: &Workers) {
        if let Err(overflow) = self.try_build(step, p, hist_len, workers) {
            panic!("{overflow}");
        }
    }

    /// [`Neighbor::build`], or the particle with more neighbors than `neigh_modify one`
    /// allows (the list is then the one before, and a build is still due).
    pub fn try_build(
        &mut self,
        step: i64,
        p: &Particles,
        hist_len: usize,
        workers: &Workers,
    ) -> Result<(), Overflow> {
        let list = std::mem::take(&mut self.list);
        let old = history::OldPairs::index(&list, hist_len);
        self.bins.setup(p, self.cutoff(p));
        let new = self.find_pairs(step, p, old.as_ref(), list.pairs.len(), hist_len, workers);
        drop(old);
        self.replace_list(step, p, list, new)
    }

    /// [`Neighbor::build`] after `order` (the spatial sort and the ghosts, which the list
    /// needs first): `order` and the bins run on this thread while a worker indexes the
    /// old list's history by atom IDs (the index reads only the old list). Fails as
    /// [`Neighbor::try_build`] does.
    pub fn build_after(
        &mut self,
        step: i64,
        p: &mut Particles,
        hist_len: usize,
        workers: &Workers,
        order: impl FnOnce(&mut Particles) + Send,
    ) -> Result<(), Overflow> {
        let list = std::mem::take(&mut self.list);
        let mut old = None;
        // the sort and the ghosts copy radii, they add none
        let cutoff = self.cutoff(p);
        let bins = &mut self.bins;
        workers.join(
            || {
                order(p);
                bins.setup(p, cutoff);
            },
            || old = history::OldPairs::index(&list, hist_len),
        );
        let new = self.find_pairs(step, p, old.as_ref(), list.pairs.len(), hist_len, workers);
        drop(old);
        self.replace_list(step, p, list, new)
    }

    /// The pairs of a new list from the bins, written into the spare list's blocks; or
    /// the first particle with more neighbors than `neigh_modify one`.
    fn find_pairs(
        &mut self,
        step: i64,
        p: &Particles,
        old: Option<&history::OldPairs<'_>>,
        expected: usize,
        hist_len: usize,
        workers: &Workers,
    ) -> Result<PairList, Overflow> {
        let (skin, one) = (self.settings.skin, self.settings.one);
        let limits = (skin, limit::most_neighbors(one));
        let spare = std::mem::take(&mut self.spare);
        let bins = &self.bins;
        build::find_pairs(p, bins, limits, old, hist_len, expected, spare, workers)
            .map_err(|_| Overflow::first(p, bins, one, skin, step))
    }

    /// `new` becomes the list made at `step`, the `old` list the spare; when the build
    /// failed, the old list stays (its history is carried by atom IDs into the build that
    /// is still due).
    fn replace_list(
        &mut self,
        step: i64,
        p: &Particles,
        old: PairList,
        new: Result<PairList, Overflow>,
    ) -> Result<(), Overflow> {
        let new = match new {
            Ok(new) => new,
            Err(overflow) => {
                self.list = old;
                self.force_rebuild = true;
                return Err(overflow);
            }
        };
        self.list = new;
        self.spare = old;
        self.x_at_build.clear();
        self.x_at_build.extend_from_slice(&p.x[..p.nlocal]);
        self.last_build = step;
        self.builds += 1;
        self.force_rebuild = false;
        Ok(())
    }
}

/// Whether a particle is farther than `sqrt(trigger)` from where it was at the build.
///
/// In chunks without an early exit inside (the loop vectorises); the answer is that of
/// a plain search.
fn moved_beyond(x: &[[f64; 3]], x0: &[[f64; 3]], trigger: f64) -> bool {
    const CHUNK: usize = 256;
    crate::simd::vectorised(
        #[inline(always)]
        || {
            x.chunks(CHUNK)
                .zip(x0.chunks(CHUNK))
                .any(|(x, x0)| any_moved(x, x0, trigger))
        },
    )
}

/// Whether `|x[k] - x0[k]|^2 > trigger` for some `k`, with no early exit (the loop
/// vectorises).
#[inline(always)]
fn any_moved(x: &[[f64; 3]], x0: &[[f64; 3]], trigger: f64) -> bool {
    x.iter().zip(x0).fold(false, |moved, (x, x0)| {
        let d = [x[0] - x0[0], x[1] - x0[1], x[2] - x0[2]];
        moved | (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > trigger)
    })
}

#[cfg(test)]
mod tests;
