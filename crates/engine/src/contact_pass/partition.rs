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
//! to the same bits; the copies of the cross pairs' history are taken before
//! the threads start, so a thread never reads what another one writes, and the
//! threads never wait for each other during the pass (with two threads and the
//! 10 648-particle bed, about 1 050 of the 44 635 pairs are cross pairs).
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
//! particle bed, every 8 passes 30-50 us; a rebuilt partition costs about
//! 40 us). The cuts change
//! which thread adds which particle's contributions, never their order, so
//! the results stay the same to the bit; the partition is rebuilt when the
//! list is or when the cuts move.

use super::accumulate::Accumulator;
use super::kernel::{self, Block, Kernel};
use super::steal::{Claims, Segment, SharedHistory};
use super::PairEval;
use crate::parallel::{PerThread, SpinBarrier, Workers};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// Passes between two looks at the threads' times.
const REBALANCE: u32 = 32;
/// The smallest move of a cut (as a share of the list) worth rebuilding the partition.
const MIN_SHIFT: f64 = 0.02;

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
    /// Each thread's share of the list (sums to 1; equal at first).
    shares: Vec<f64>,
    /// Nanoseconds each thread worked (its whole task: the cross pairs reaching its range,
    /// its segment, and the chunks it took from others) since the last look.
    busy: Vec<AtomicU64>,
    /// Pairs of the list each thread evaluated since the last look (its segment's less
    /// those others took, and those it took from others).
    evaluated: Vec<AtomicU64>,
    /// Each segment's chunks, shared by its owner and the threads that finish first.
    claims: Vec<Claims>,
    /// For each segment, the list position of its first cross pair (the segment's end
    /// when it has none): its history must not be written before the threads that
    /// evaluate the pair for its second particle have copied it.
    first_cross: Vec<usize>,
    /// Passes since the last look.
    passes: u32,
    /// Chunks the threads took from other threads' segments, since the partition was made.
    pub chunks_taken: AtomicU64,
    /// Tests: a thread that starts its segment late, and by how much (the others then
    /// take chunks of its segment); and whether it is late with its copies of the cross
    /// pairs' history too (the others then wait for them before they write any).
    #[cfg(test)]
    pub late: Option<(usize, std::time::Duration, bool)>,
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
        for (claims, s) in self.claims.iter_mut().zip(self.segments.windows(2)) {
            claims.make_room(super::steal::chunk_len(s[1] - s[0]));
        }
        self.before.resize_with(threads, CrossPairs::default);
        self.after.resize_with(threads, CrossPairs::default);
        for c in self.before.iter_mut().chain(self.after.iter_mut()) {
            c.clear();
        }
        self.first_cross.clear();
        for t in 0..threads {
            let (lo, hi) = (self.bounds[t], self.bounds[t + 1]);
            self.first_cross.push(self.segments[t + 1]);
            for k in self.segments[t]..self.segments[t + 1] {
                let j = pairs[k][1] as usize;
                if j >= lo && j < hi {
                    continue;
                }
                self.first_cross[t] = self.first_cross[t].min(k);
                let owner = self.bounds.partition_point(|&b| b <= j) - 1;
                let list = if owner > t {
                    &mut self.before[owner]
                } else {
                    &mut self.after[owner]
                };
                list.pairs.push(pairs[k]);
                list.pos.push(k);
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
        self.evaluated = shares.iter().map(|_| AtomicU64::new(0)).collect();
        if self.claims.len() != shares.len() {
            self.claims = shares.iter().map(|_| Claims::default()).collect();
        }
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
            .evaluated
            .iter()
            .zip(&busy)
            .map(|(pairs, &ns)| pairs.swap(0, Ordering::Relaxed) as f64 / ns.max(1.0))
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

/// Run the contact pass on `blocks.len()` threads (this one and the workers), adding
/// into `out` (which is split by the partition's ranges).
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
) {
    let accs = out.split(&part.bounds);
    let shared = SharedHistory::new(history, pairs.len(), hl);
    let segments: PerThread<Segment<'_>> = part
        .segments
        .windows(2)
        .zip(&part.claims)
        .zip(&part.first_cross)
        .map(|((s, claims), &first_cross)| {
            claims.reset();
            Segment::new(s[0]..s[1], first_cross, claims)
        })
        .collect();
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
        });
    let (busy, evaluated, chunks_taken) = (&part.busy, &part.evaluated, &part.chunks_taken);
    #[cfg(test)]
    let late = part.late;
    let (segments, shared, copied) = (&segments, &shared, &copied);
    workers.run(tasks, |task| {
        let start = Instant::now();
        let Task {
            t,
            mut acc,
            block,
            before,
            after,
        } = task;
        #[cfg(test)]
        let late = |copies: bool| {
            if let Some((late, by, with_copies)) = late {
                if late == t && with_copies == copies {
                    std::thread::sleep(by);
                }
            }
        };
        {
            let _breaks = copied.guard();
            #[cfg(test)]
            late(true);
            before.copy_history(shared);
            after.copy_history(shared);
            copied.arrive();
        }
        #[cfg(test)]
        late(false);
        // whether this thread has seen every copy made
        let mut seen = false;
        let mut may_write = |s: &Segment<'_>, r: &std::ops::Range<usize>| {
            if !seen && s.holds_cross_pairs(r) {
                copied.wait_all();
                seen = true;
            }
        };
        acc.clear();
        before.add(ev, kernel, block, hl, &mut acc);
        let own = segments[t];
        let mut done = 0;
        while let Some(r) = own.claim_front() {
            may_write(&own, &r);
            // SAFETY: the chunks of `r` are this thread's claim, and the cross pairs among
            // them have been copied
            let hist = unsafe { shared.of(r.clone()) };
            let (run, next) = pairs[r.start..own.end()].split_at(r.len());
            kernel::run_before(ev, kernel, block, run, next, hist, hl, true, &mut acc);
            done += r.len();
        }
        let taken = own.take_stolen(|pr, r| acc.add(pr, r));
        chunks_taken.fetch_add(taken as u64, Ordering::Relaxed);
        after.add(ev, kernel, block, hl, &mut acc);
        // then the chunks left in the other segments, most first
        while let Some((r, back, victim)) = segments
            .iter()
            .filter(|s| s.free() > 0)
            .max_by_key(|s| s.free())
            .and_then(|s| s.claim_back().map(|(r, back)| (r, back, s)))
        {
            may_write(victim, &r);
            victim.steal(back, |keep| {
                // SAFETY: the chunk of `r` is this thread's claim, and the cross pairs
                // among them have been copied
                let hist = unsafe { shared.of(r.clone()) };
                kernel::run(ev, kernel, block, &pairs[r.clone()], hist, hl, true, keep);
            });
            done += r.len();
        }
        busy[t].fetch_add(start.elapsed().as_nanos() as u64, Ordering::Relaxed);
        evaluated[t].fetch_add(done as u64, Ordering::Relaxed);
    });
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
        // SAFETY: nobody writes a cross pair's history before every thread has copied
        // what it needs (`run`)
        if history.hl() == 3 {
            self.hist.extend(
                self.pos
                    .iter()
                    .flat_map(|&k| unsafe { history.read::<3>(k) }),
            );
            return;
        }
        for &k in &self.pos {
            self.hist
                .extend_from_slice(unsafe { history.read_slice(k) });
        }
    }
}

/// What one thread does in [`run`].
struct Task<'a, 'b> {
    t: usize,
    acc: Accumulator<'a>,
    block: &'b mut Block,
    before: &'b mut CrossPairs,
    after: &'b mut CrossPairs,
}
