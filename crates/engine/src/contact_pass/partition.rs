//! The contact pass on several threads, bit-identical to one thread.
//!
//! The particles are cut into `T` contiguous index ranges `R_t`, chosen so that
//! the list segments `S_t` (the pairs whose first particle is in `R_t`; the
//! list is sorted by first particle) hold about the same number of pairs. A
//! pair of `S_t` whose second particle is outside `R_t` is a cross pair.
//!
//! Thread t adds, to the particles of `R_t` only (into its cleared range):
//!
//! 1. the cross pairs of the segments before `S_t` whose second particle is in
//!    `R_t`, in list order, evaluated by thread t itself on a copy of their
//!    history (results only);
//! 2. its own segment, in order, with the history written back (a cross pair
//!    of `S_t` adds only its first particle's side here);
//! 3. the cross pairs of the later segments whose second particle is in `R_t`,
//!    as in 1.
//!
//! Every particle so receives the contributions of all its pairs in list
//! order, as with one thread, wherever the ranges are cut. A cross pair is
//! evaluated twice, by the threads of its two particles, from the same history
//! to the same bits (with two threads and the 10 648-particle bed, about 1 050
//! of the 44 635 pairs are cross pairs). Each thread copies the history of the
//! cross pairs it evaluates first thing in its task (the main thread copied
//! them all before the call while the other thread waited, 3 us a pass on
//! bed10k), and writes its own segment's history up to the segment's first
//! cross pair at once, the rest only once every thread has copied (a
//! [`SpinBarrier`] arrival: the others have long copied by then, so the
//! threads hardly ever wait for each other during the pass).
//!
//! # Balance
//!
//! The cuts start at equal shares of the list, and are moved by the time each
//! thread measured for its share: every [`REBALANCE`] passes each thread's
//! share becomes proportional to the pairs it evaluated per second, when that
//! moves a cut by more than [`MIN_SHIFT`] of the list. Equal numbers of pairs
//! need not take equal times (one range may hold more sliding contacts, and
//! in a VM one core often runs slower than the other, by up to a third, for
//! tens to hundreds of milliseconds at a time: looking every 64 passes left
//! the threads 60-110 us apart at the end of an 800 us pass on the 10 648
//! particle bed, every 8 passes 30-50 us). A new cut costs about 20 us on
//! that bed and 60 us on the 95 832 particle one: only the pairs near the
//! cuts are looked at for cross pairs ([`Reach`]; looking at every pair took
//! 40 us and 0.6 ms); the first cut of a new list looks at every pair, each
//! thread through its own segment. The cuts change which thread adds which particle's
//! contributions, never their order, so the results stay the same to the
//! bit; the partition is rebuilt when the list is or when the cuts move.

use super::accumulate::Accumulator;
use super::kernel::{self, Block, Kernel};
use super::shared_history::SharedHistory;
use super::PairEval;
use crate::fix::range_forces::RangeTask;
use crate::parallel::{PerThread, SpinBarrier, Workers};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// Passes between two looks at the threads' times.
const REBALANCE: u32 = 8;
/// The smallest move of a cut (as a share of the list) worth rebuilding the partition.
const MIN_SHIFT: f64 = 0.01;
/// Pairs from which a new list's cross pairs are looked for on the threads (a call costs
/// a few microseconds, a pair about 2 ns). The unit tests' lists are shorter.
const PARALLEL_SCAN_PAIRS: usize = if cfg!(test) { 64 } else { 8192 };

/// The thread partition of one pair list.
#[derive(Default)]
pub(super) struct Partition {
    /// (neighbor builds, pairs, particles, threads) it was made for.
    stamp: (u64, usize, usize, usize),
    /// Particle range bounds, `T + 1` values from 0 to all particles.
    pub bounds: Vec<usize>,
    /// List segment bounds, `T + 1` values from 0 to all pairs.
    segments: Vec<usize>,
    /// For each range: the cross pairs of the earlier segments, and of the later
    /// segments, whose second particle it holds.
    before: Vec<CrossPairs>,
    after: Vec<CrossPairs>,
    /// For each segment, the list position of its first cross pair (the segment's end
    /// when it has none): its history from there on must not be written before the
    /// threads that evaluate those pairs for their second particles have copied it.
    first_cross: Vec<usize>,
    /// Each thread's share of the list (sums to 1; equal at first).
    shares: Vec<f64>,
    /// Nanoseconds each thread worked (its whole task: the cross pairs reaching its range
    /// and its segment) since the last look.
    busy: Vec<AtomicU64>,
    /// Passes since the last look.
    passes: u32,
    /// The list the cuts were last made for (neighbor builds, pairs, particles).
    list_stamp: Option<(u64, usize, usize)>,
    /// Where the cross pairs of a list can lie, measured when a cut of the list first
    /// moves, and the list it was measured for.
    reach: Reach,
    reach_stamp: Option<(u64, usize, usize)>,
    /// The list positions looked through for cross pairs at the last cut (kept for its
    /// allocation).
    windows: Vec<std::ops::Range<usize>>,
    /// Tests: every pair looked at, also when a cut moves (as before [`Reach`]).
    #[cfg(test)]
    pub full_scan: bool,
    /// Tests: a thread that copies its cross pairs' history late, and by how much (the
    /// others then wait for it before they write theirs).
    #[cfg(test)]
    pub late: Option<(usize, std::time::Duration)>,
}

impl Partition {
    /// Make the partition for `pairs` over `nparticles` particles and `threads` threads,
    /// unless the current one was made for the same list. The balance counts the time of
    /// the per-particle loops on `workers` that ran on the pass's ranges too
    /// ([`Workers::run_ranges`]).
    pub fn update(
        &mut self,
        builds: u64,
        pairs: &[[u32; 2]],
        nparticles: usize,
        threads: usize,
        workers: &Workers,
    ) {
        let stamp = (builds, pairs.len(), nparticles, threads);
        if self.shares.len() != threads {
            self.start_from(vec![1.0 / threads as f64; threads]);
            // what the loops took on the ranges of another partition
            workers.take_range_busy(threads);
        }
        let moved = self.rebalance(workers);
        if self.stamp == stamp && !self.bounds.is_empty() && !moved {
            return;
        }
        self.stamp = stamp;
        let n = pairs.len();
        self.bounds.clear();
        self.segments.clear();
        self.bounds.push(0);
        self.segments.push(0);
        let mut cum = 0.0;
        for t in 1..threads {
            cum += self.shares[t - 1];
            let at = ((cum * n as f64) as usize).min(n);
            let b = pairs
                .get(at)
                .map_or(nparticles, |p| p[0] as usize)
                .max(*self.bounds.last().unwrap_or(&0));
            self.bounds.push(b);
            self.segments
                .push(pairs.partition_point(|p| (p[0] as usize) < b));
        }
        self.bounds.push(nparticles);
        self.segments.push(n);
        self.before.resize_with(threads, CrossPairs::default);
        self.after.resize_with(threads, CrossPairs::default);
        for c in self.before.iter_mut().chain(self.after.iter_mut()) {
            c.clear();
        }
        self.first_cross.clear();
        self.first_cross.extend_from_slice(&self.segments[1..]);
        let list = (builds, n, nparticles);
        if self.list_stamp != Some(list) {
            // a new list: every pair is looked at (most lists of a flowing bed are never
            // cut again, so their reach is not measured yet)
            self.list_stamp = Some(list);
            self.reach = Reach::default();
            self.reach_stamp = None;
            self.scan_all(pairs, workers);
            return;
        }
        if self.reach_stamp != Some(list) {
            self.reach = Reach::of(pairs, nparticles);
            self.reach_stamp = Some(list);
        }
        #[cfg(test)]
        if self.full_scan {
            self.reach = Reach {
                everything: true,
                ..Reach::default()
            };
        }
        let mut windows = std::mem::take(&mut self.windows);
        self.reach.windows(pairs, &self.bounds, &mut windows);
        let reach = std::mem::take(&mut self.reach);
        let mut long = reach.long.iter().map(|&k| k as usize).peekable();
        for w in &windows {
            while let Some(k) = long.next_if(|&k| k < w.start) {
                self.scan(pairs, k..k + 1);
            }
            self.scan(pairs, w.clone());
            while long.next_if(|&k| k < w.end).is_some() {}
        }
        for k in long {
            self.scan(pairs, k..k + 1);
        }
        self.reach = reach;
        self.windows = windows;
    }

    /// Put the pairs at list positions `r` whose second particle lies outside their first
    /// particle's range into the cross-pair lists of the second particle's range (called
    /// in list order).
    fn scan(&mut self, pairs: &[[u32; 2]], r: std::ops::Range<usize>) {
        let (bounds, before, after) = (&self.bounds, &mut self.before, &mut self.after);
        let mut k = r.start;
        while k < r.end {
            let t = self.segments.partition_point(|&s| s <= k) - 1;
            let end = r.end.min(self.segments[t + 1]);
            let first = cross_pairs_in(pairs, k..end, t, bounds, |owner, pair, k| {
                receiving(before, after, t, owner).push(pair, k);
            });
            if let Some(first) = first {
                self.first_cross[t] = self.first_cross[t].min(first);
            }
            k = end;
        }
    }

    /// [`Partition::scan`] of the whole list, each thread looking through its own segment
    /// (the pairs it evaluates in the pass) into lists of its own, then joined in segment
    /// order: the same lists.
    fn scan_all(&mut self, pairs: &[[u32; 2]], workers: &Workers) {
        let threads = self.segments.len() - 1;
        if threads < 2 || workers.threads() < threads || pairs.len() < PARALLEL_SCAN_PAIRS {
            return self.scan(pairs, 0..pairs.len());
        }
        // each segment's first cross pair and cross pairs by the range of their second
        // particle
        let mut found: PerThread<(Option<usize>, PerThread<CrossPairs>)> =
            (0..threads).map(|_| (None, PerThread::new())).collect();
        let (bounds, segments) = (&self.bounds, &self.segments);
        workers.run(found.iter_mut().enumerate(), |(t, (first, lists))| {
            lists.extend((0..threads).map(|_| CrossPairs::default()));
            let r = segments[t]..segments[t + 1];
            *first = cross_pairs_in(pairs, r, t, bounds, |owner, pair, k| {
                lists[owner].push(pair, k);
            });
        });
        for (t, (first, lists)) in found.into_iter().enumerate() {
            if let Some(first) = first {
                self.first_cross[t] = self.first_cross[t].min(first);
            }
            for (owner, c) in lists.into_iter().enumerate() {
                let list = receiving(&mut self.before, &mut self.after, t, owner);
                list.pairs.extend_from_slice(&c.pairs);
                list.pos.extend_from_slice(&c.pos);
            }
        }
    }

    /// The number of cross pairs (each counted once).
    #[cfg(test)]
    pub fn cross_pairs(&self) -> usize {
        self.before
            .iter()
            .chain(&self.after)
            .map(|c| c.pairs.len())
            .sum()
    }

    /// Start over from the given shares of the list (the cuts are made at the next update).
    fn start_from(&mut self, shares: Vec<f64>) {
        self.busy = shares.iter().map(|_| AtomicU64::new(0)).collect();
        self.shares = shares;
        self.passes = 0;
        self.bounds.clear();
    }

    /// Start from the given shares of the list (for tests: the cuts the balance may choose).
    #[cfg(test)]
    pub fn set_shares(&mut self, shares: &[f64]) {
        self.start_from(shares.to_vec());
    }

    /// Every [`REBALANCE`] passes: make each thread's share proportional to its measured
    /// speed over those passes, its pairs over its time in the passes and in the
    /// per-particle loops on its range (`workers`' account); true when a cut moves by more
    /// than [`MIN_SHIFT`] of the list (the partition must then be rebuilt).
    ///
    /// With the loops counted, the cut evens out the threads' time over the whole step: on
    /// bed10k the first range's pairs cost 39-42 ns, the second's 44-51 ns, so a cut by the
    /// pass alone gave the first range 55-64 % of the particles, and the loops (half kicks,
    /// gravity, walls, temperatures, the rebuild check) ran about 16 % longer on its thread.
    fn rebalance(&mut self, workers: &Workers) -> bool {
        self.passes += 1;
        if self.passes < REBALANCE || self.segments.len() != self.shares.len() + 1 {
            return false;
        }
        self.passes = 0;
        let loops = workers.take_range_busy(self.busy.len());
        let busy: PerThread<f64> = self
            .busy
            .iter()
            .zip(loops)
            .map(|(b, l)| b.swap(0, Ordering::Relaxed).saturating_add(l) as f64)
            .collect();
        let speed: PerThread<f64> = self
            .segments
            .windows(2)
            .zip(&busy)
            .map(|(s, &ns)| (s[1] - s[0]) as f64 / ns.max(1.0))
            .collect();
        let total: f64 = speed.iter().sum();
        if !(total > 0.0 && total.is_finite()) {
            return false;
        }
        // no thread's share drops below a tenth of an equal one (a thread that got no
        // pairs would measure no speed, and never get pairs back)
        let floor = 0.1 / speed.len() as f64;
        let new: PerThread<f64> = speed.iter().map(|v| (v / total).max(floor)).collect();
        let sum: f64 = new.iter().sum();
        let new: PerThread<f64> = new.iter().map(|v| v / sum).collect();
        // the largest move of a cut: cumulative shares compared
        let (mut a, mut b, mut shift) = (0.0, 0.0, 0.0f64);
        for (o, n) in self.shares.iter().zip(&new) {
            a += o;
            b += n;
            shift = shift.max((a - b).abs());
        }
        if shift <= MIN_SHIFT {
            return false;
        }
        self.shares.clear();
        self.shares.extend_from_slice(&new);
        true
    }
}

/// The cross pairs among the pairs at list positions `r` of segment `t` (their first
/// particles in range `t` of `bounds`), in list order: `found(range of the second
/// particle, pair, position)` for each. Returns the first one's position, if any.
fn cross_pairs_in(
    pairs: &[[u32; 2]],
    r: std::ops::Range<usize>,
    t: usize,
    bounds: &[usize],
    mut found: impl FnMut(usize, [u32; 2], usize),
) -> Option<usize> {
    let (lo, hi) = (bounds[t], bounds[t + 1]);
    let mut first = None;
    for (k, pair) in r.clone().zip(&pairs[r]) {
        let j = pair[1] as usize;
        if j >= lo && j < hi {
            continue;
        }
        first = first.or(Some(k));
        found(bounds.partition_point(|&b| b <= j) - 1, *pair, k);
    }
    first
}

/// The list of range `owner` that takes the cross pairs of segment `t`: its `before`
/// list for an earlier segment, its `after` list for a later one.
fn receiving<'a>(
    before: &'a mut [CrossPairs],
    after: &'a mut [CrossPairs],
    t: usize,
    owner: usize,
) -> &'a mut CrossPairs {
    if owner > t {
        &mut before[owner]
    } else {
        &mut after[owner]
    }
}

/// Run the contact pass on `blocks.len()` threads (this one and the workers), adding
/// into `out` (which is split by the partition's ranges); each thread then runs its
/// range's task of `after` (the `post_force` fixes, `fix::range_forces`; none when
/// empty). Returns
/// the time the calling thread spent on its `after` task.
#[allow(clippy::too_many_arguments)]
pub(super) fn run(
    ev: &PairEval<'_>,
    kernel: Kernel,
    part: &mut Partition,
    blocks: &mut [Block],
    out: Accumulator<'_>,
    pairs: &[[u32; 2]],
    history: &mut [f64],
    hl: usize,
    workers: &Workers,
    after: &mut [RangeTask<'_>],
) -> Duration {
    let accs = out.split(&part.bounds);
    let mut then = after.iter_mut();
    let shared = SharedHistory::new(history, pairs.len(), hl);
    // every thread copies the history of the cross pairs it evaluates for their second
    // particles first; the cross pairs' own threads write it only once all have
    let copied = SpinBarrier::new(blocks.len());
    let tasks = accs
        .into_iter()
        .zip(blocks.iter_mut())
        .zip(part.before.iter_mut().zip(part.after.iter_mut()))
        .enumerate()
        .map(|(t, ((acc, block), (before, after)))| Task {
            t,
            acc,
            block,
            before,
            after,
            then: then.next(),
        });
    // the calling thread's time on its `then` task (it runs task 0)
    let spent = AtomicU64::new(0);
    let spent_ref = &spent;
    let (busy, shared, copied) = (&part.busy, &shared, &copied);
    let (segments, first_cross) = (&part.segments, &part.first_cross);
    #[cfg(test)]
    let late = part.late;
    workers.run(tasks, |task| {
        let start = Instant::now();
        let Task {
            t,
            mut acc,
            block,
            before,
            after,
            then,
        } = task;
        {
            let _breaks = copied.guard();
            #[cfg(test)]
            if let Some((late, by)) = late {
                if late == t {
                    std::thread::sleep(by);
                }
            }
            before.copy_history(shared);
            after.copy_history(shared);
            copied.arrive();
        }
        acc.clear();
        before.add(ev, kernel, block, hl, &mut acc);
        let (s0, cross, s1) = (segments[t], first_cross[t], segments[t + 1]);
        // the segment's pairs before its first cross pair (no other thread reads them) at
        // once, the rest once every thread has copied the history of those it reads
        for (r, after_copies) in [(s0..cross, false), (cross..s1, true)] {
            if r.is_empty() {
                continue;
            }
            if after_copies {
                copied.wait_all();
            }
            // SAFETY: the segment's pairs are this thread's alone to write, and no other
            // thread reads these now (see above)
            let hist = unsafe { shared.of(r.clone()) };
            kernel::run(ev, kernel, block, &pairs[r], hist, hl, true, &mut acc);
        }
        after.add(ev, kernel, block, hl, &mut acc);
        // every contribution to the range's particles is in: the fixes that follow
        if let Some(then) = then {
            let begun = Instant::now();
            then.run(&mut acc.sums());
            if t == 0 {
                spent_ref.store(begun.elapsed().as_nanos() as u64, Ordering::Relaxed);
            }
        }
        busy[t].fetch_add(start.elapsed().as_nanos() as u64, Ordering::Relaxed);
    });
    Duration::from_nanos(spent.into_inner())
}

/// Where a list's cross pairs can lie, whatever the cuts: most pairs join particles a
/// short way apart in index (the spatial sort puts a particle's neighbours within about
/// two slabs of it), so only the pairs whose first particle lies within that distance
/// of a cut can cross it, and the few others (ghosts, which follow the owned particles,
/// and particles far apart in index) are listed.
///
/// With it a new cut costs the pairs near the cuts, not the whole list: on the 95 832
/// particle bed (405 827 pairs, `width` 2 351) about 20 000 pairs, 60 us instead of
/// 0.6 ms (a twelfth of a two-thread pass); on the 10 648 particle bed (44 635 pairs,
/// `width` 807) about 7 000, 20 us instead of 40. A list's first cuts still look at every
/// pair, and its reach is measured (one more look at every pair) only when a cut moves:
/// a flowing bed's list is rebuilt every few dozen passes, mostly before its cuts move
/// (the partition's time over 1 000 steps of rebuild10k 8.7-9.4 ms against 12.6-13.2 ms
/// when every cut looked at every pair; 3.1 against 13.7 ms over 300 steps of bed3x3).
#[derive(Default, Debug, PartialEq)]
struct Reach {
    /// The largest index distance `|j - i|` of a pair not in `long`.
    width: usize,
    /// The list positions of the pairs whose particles lie more than an
    /// [`Reach::LONG`]th of the particles apart in index, in list order.
    long: Vec<u32>,
    /// Look at every pair: more than a [`Reach::MAX_LONG`]th of the list is long (a list
    /// in no spatial order), too many to list.
    everything: bool,
}

impl Reach {
    /// A pair is long when its particles lie more than this fraction (its inverse) of
    /// the particles apart in index.
    const LONG: usize = 8;
    /// At most this fraction (its inverse) of the list is listed as long (4 bytes a
    /// pair).
    const MAX_LONG: usize = 16;

    /// The reach of `pairs` (a list over `nparticles` particles, ghosts included).
    fn of(pairs: &[[u32; 2]], nparticles: usize) -> Self {
        let limit = u32::try_from(nparticles / Self::LONG).unwrap_or(u32::MAX);
        let most = pairs.len() / Self::MAX_LONG;
        let mut reach = Reach::default();
        for (k, pair) in pairs.iter().enumerate() {
            let d = pair[0].abs_diff(pair[1]);
            if d <= limit {
                reach.width = reach.width.max(d as usize);
            } else if reach.long.len() < most {
                reach.long.push(k as u32);
            } else {
                return Reach {
                    everything: true,
                    ..Reach::default()
                };
            }
        }
        reach
    }

    /// The list positions to look through for the cross pairs of the particle ranges
    /// cut at `bounds` (`T + 1` values from 0), besides the long pairs: for each cut
    /// `b`, the pairs whose first particle lies within [`Reach::width`] of it (a shorter
    /// pair whose particles lie on either side of `b` is one of them), merged where they
    /// overlap, in list order.
    fn windows(&self, pairs: &[[u32; 2]], bounds: &[usize], out: &mut Vec<std::ops::Range<usize>>) {
        out.clear();
        if self.everything {
            out.push(0..pairs.len());
            return;
        }
        let cuts = &bounds[1..bounds.len() - 1];
        for &b in cuts {
            let lo = b.saturating_sub(self.width);
            let hi = b.saturating_add(self.width);
            let start = pairs.partition_point(|p| (p[0] as usize) < lo);
            let end = pairs.partition_point(|p| (p[0] as usize) <= hi);
            match out.last_mut() {
                Some(last) if start <= last.end => last.end = last.end.max(end),
                _ if start < end => out.push(start..end),
                _ => {}
            }
        }
    }
}

/// Cross pairs one thread evaluates for the second particles in its range: the pairs
/// in list order, their list positions, and a copy of their history.
#[derive(Default)]
pub(super) struct CrossPairs {
    pairs: Vec<[u32; 2]>,
    pos: Vec<usize>,
    hist: Vec<f64>,
}

impl CrossPairs {
    fn clear(&mut self) {
        self.pairs.clear();
        self.pos.clear();
    }

    /// Add `pair`, at list position `k`.
    fn push(&mut self, pair: [u32; 2], k: usize) {
        self.pairs.push(pair);
        self.pos.push(k);
    }

    /// Evaluate the pairs on the copy of their history and add them to `acc`.
    fn add(
        &mut self,
        ev: &PairEval<'_>,
        kernel: Kernel,
        block: &mut Block,
        hl: usize,
        acc: &mut Accumulator<'_>,
    ) {
        kernel::run(
            ev,
            kernel,
            block,
            &self.pairs,
            &mut self.hist,
            hl,
            false,
            acc,
        );
    }

    /// Copy the history of the pairs from the list's (`hl` values per pair), before their
    /// own threads may write it.
    ///
    /// With three values a pair (the batched kernel's tangential history), a pair's values
    /// are copied as one `[f64; 3]`: through `extend_from_slice` each pair was a call to
    /// `memcpy`, and the copies of bed10k's 1 050 cross pairs took 12-20 us a pass on the
    /// main thread while the other thread waited (3 us then; since then each thread copies
    /// its own at the start of its task).
    fn copy_history(&mut self, history: &SharedHistory<'_>) {
        self.hist.clear();
        // SAFETY (both reads): nobody writes a cross pair's history before every thread
        // has copied what it needs (`run`)
        if history.hl() == 3 {
            let pairs = self.pos.iter();
            self.hist
                .extend(pairs.flat_map(|&k| unsafe { history.read::<3>(k) }));
            return;
        }
        for &k in &self.pos {
            self.hist
                .extend_from_slice(unsafe { history.read_slice(k) });
        }
    }
}

/// What one thread does in [`run`].
struct Task<'a, 'b, 'c> {
    t: usize,
    acc: Accumulator<'a>,
    block: &'b mut Block,
    before: &'b mut CrossPairs,
    after: &'b mut CrossPairs,
    /// The fixes' work on the range once the pass's is done.
    then: Option<&'b mut RangeTask<'c>>,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A list sorted by first particle over `nlocal` owned particles and `nparticles` in
    /// all (the others ghosts): each particle's pairs mostly reach a few dozen indices
    /// either way, a share `far` anywhere, a share `ghost` a ghost, some none.
    fn random_list(
        nlocal: usize,
        nparticles: usize,
        far: f64,
        ghost: f64,
        seed: u64,
    ) -> Vec<[u32; 2]> {
        let mut lcg = crate::test_rng::Lcg::new(seed);
        let mut rnd = move || lcg.uniform();
        let mut pairs = Vec::new();
        for i in 0..nlocal {
            let mut js: Vec<u32> = (0..(rnd() * 8.0) as usize)
                .map(|_| {
                    let u = rnd();
                    let j = if u < ghost && nparticles > nlocal {
                        nlocal as f64 + rnd() * (nparticles - nlocal) as f64
                    } else if u < ghost + far {
                        rnd() * nparticles as f64
                    } else {
                        i as f64 + 60.0 * (rnd() - 0.5)
                    };
                    (j.max(0.0) as usize).min(nparticles - 1) as u32
                })
                .filter(|&j| j as usize != i)
                .collect();
            js.sort_unstable();
            js.dedup();
            pairs.extend(js.into_iter().map(|j| [i as u32, j]));
        }
        pairs
    }

    /// The cross-pair lists and first cross pairs of a partition.
    type Made = (Vec<usize>, Vec<Vec<usize>>, Vec<Vec<usize>>, Vec<usize>);

    /// The partition's lists after each cut of `seq` in turn (the first cut of a list looks
    /// at every pair, a cut moved later near the cuts unless `full_scan`).
    fn made(
        pairs: &[[u32; 2]],
        n: usize,
        seq: &[Vec<f64>],
        full_scan: bool,
        workers: &Workers,
    ) -> Vec<Made> {
        let mut part = Partition {
            full_scan,
            ..Partition::default()
        };
        seq.iter()
            .map(|shares| {
                part.set_shares(shares);
                part.update(1, pairs, n, shares.len(), workers);
                lists(&part, pairs)
            })
            .collect()
    }

    fn lists(part: &Partition, pairs: &[[u32; 2]]) -> Made {
        let pos = |c: &[CrossPairs]| c.iter().map(|c| c.pos.clone()).collect();
        for c in part.before.iter().chain(&part.after) {
            let want: Vec<[u32; 2]> = c.pos.iter().map(|&k| pairs[k]).collect();
            assert_eq!(c.pairs, want, "a cross pair listed with another's position");
        }
        (
            part.bounds.clone(),
            pos(&part.before),
            pos(&part.after),
            part.first_cross.clone(),
        )
    }

    #[test]
    fn the_pairs_near_the_cuts_hold_every_cross_pair() {
        // the cross pairs found by looking near the cuts (and at the long pairs) are those
        // a look at every pair finds, in the same order, for any cuts and thread count:
        // lists with ghosts, far pairs or only long ones, tiny ones, cuts at the ends and
        // empty ranges, each list cut several times
        let shares: Vec<Vec<f64>> = vec![
            vec![0.07, 0.93],
            vec![0.95, 0.05],
            vec![0.0, 1.0],
            vec![1.0, 0.0],
            vec![0.3, 0.31, 0.39],
            vec![0.0, 0.0, 1.0],
            vec![0.99, 0.005, 0.005],
            vec![0.2, 0.01, 0.01, 0.78],
            vec![0.5, 0.0, 0.0, 0.5],
            vec![0.2; 5],
        ];
        let mut crossing = 0;
        for (nlocal, n) in [
            (3000, 3000),
            (2000, 2600),
            (2000, 6000),
            (40, 40),
            (5, 9),
            (1, 3),
        ] {
            for (seed, far, ghost) in [
                (1, 0.0, 0.0),
                (2, 0.002, 0.02),
                (3, 0.03, 0.0),
                (4, 0.0, 0.3),
                (5, 0.5, 0.0),
                (6, 0.0, 1.0),
            ] {
                let pairs = random_list(nlocal, n, far, ghost, seed);
                for threads in 2..=5 {
                    let even = vec![1.0 / threads as f64; threads];
                    let mut seq = vec![even.clone()];
                    seq.extend(shares.iter().filter(|s| s.len() == threads).cloned());
                    seq.push(even);
                    // the reference looks at every pair on one thread; the first cut of
                    // the list looks on all threads, each through its own segment
                    let want = made(&pairs, n, &seq, true, &Workers::new(1));
                    let got = made(&pairs, n, &seq, false, &Workers::new(threads));
                    assert_eq!(
                        got, want,
                        "{nlocal} / {n} particles, seed {seed}, {threads} threads"
                    );
                    crossing += want
                        .iter()
                        .flat_map(|m| m.1.iter().chain(&m.2))
                        .map(Vec::len)
                        .sum::<usize>();
                }
            }
        }
        assert!(crossing > 10_000, "{crossing} cross pairs");
        // the long pairs are listed, or, when they are many, every pair is looked at
        let n = 3000;
        let reach = |far, seed| Reach::of(&random_list(n, n, far, 0.0, seed), n);
        let few = reach(0.002, 2);
        assert!(!few.everything && !few.long.is_empty() && few.width <= n / Reach::LONG);
        assert!(reach(0.5, 5).everything);
        let near = reach(0.0, 1);
        assert!(near.long.is_empty() && near.width <= 31);
    }

    #[test]
    fn a_cut_at_either_end_of_a_pair_finds_it_in_the_windows() {
        // every short pair lies in the window of any cut between its particles, the
        // cuts just past its lower particle and at its upper one included
        for (nlocal, n, seed) in [(3000, 3000, 7), (2000, 2600, 8)] {
            let pairs = random_list(nlocal, n, 0.002, 0.02, seed);
            let reach = Reach::of(&pairs, n);
            let mut windows = Vec::new();
            for (k, p) in pairs.iter().enumerate() {
                let (lo, hi) = (p[0].min(p[1]) as usize, p[0].max(p[1]) as usize);
                if hi - lo > reach.width {
                    continue;
                }
                for b in [lo + 1, hi] {
                    reach.windows(&pairs, &[0, b, n], &mut windows);
                    assert!(
                        windows.iter().any(|w| w.contains(&k)),
                        "pair {k} {p:?}, cut at {b}, width {}: windows {windows:?}",
                        reach.width
                    );
                }
            }
        }
    }

    #[test]
    fn a_list_cut_again_after_another_list_measures_its_reach_again() {
        // list A's cut moves (its reach measured), list B comes and goes, A is cut again
        let workers = Workers::new(1);
        let a = random_list(2000, 2000, 0.003, 0.0, 2);
        let b = random_list(2000, 2001, 0.003, 0.0, 3);
        let mut part = Partition::default();
        let mut full = Partition {
            full_scan: true,
            ..Partition::default()
        };
        for (pairs, n, cuts) in [(&a, 2000, 2), (&b, 2001, 1), (&a, 2000, 2)] {
            for s in [[0.5, 0.5], [0.3, 0.7]].into_iter().take(cuts) {
                part.set_shares(&s);
                part.update(1, pairs, n, 2, &workers);
                full.set_shares(&s);
                full.update(1, pairs, n, 2, &workers);
                assert_eq!(
                    lists(&part, pairs),
                    lists(&full, pairs),
                    "{n} particles, shares {s:?}"
                );
            }
        }
    }
}
