//! The contact pass on several threads, bit-identical to one thread.
//!
//! The particles are cut into `T` contiguous index ranges `R_t`, chosen so that
//! the list segments `S_t` (the pairs whose first particle is in `R_t`; the
//! list is sorted by first particle) hold about the same number of pairs. A
//! pair of `S_t` whose second particle is outside `R_t` is a cross pair.
//!
//! 1. The cross pairs are evaluated, in parallel, on a copy of their history
//!    (results only).
//! 2. Thread t then adds, to the particles of `R_t` only: the cross pairs of
//!    the segments before `S_t` whose second particle is in `R_t`, in list
//!    order; its own segment, evaluated in order with the history written
//!    back (a cross pair of `S_t` is evaluated again, from the same history,
//!    to the same bits, and only its first particle's side is added here);
//!    then the cross pairs of the later segments.
//!
//! Every particle so receives the contributions of all its pairs in list
//! order, as with one thread, wherever the ranges are cut.
//!
//! # Balance
//!
//! The cuts start at equal shares of the list, and are moved by the time each
//! thread measured for its share: every [`REBALANCE`] passes each thread's
//! share becomes proportional to the pairs it evaluated per second, when that
//! moves a cut by more than [`MIN_SHIFT`] of the list. Equal numbers of pairs
//! need not take equal times (one range may hold more sliding contacts, and
//! in this VM one core often runs slower than the other). The cuts change
//! which thread adds which particle's contributions, never their order, so
//! the results stay the same to the bit; the partition is rebuilt when the
//! list is or when the cuts move.

use super::accumulate::Accumulator;
use super::kernel::{self, Block, Kernel};
use super::{PairEval, PairResult};
use crate::parallel::{SpinBarrier, Workers};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::RwLock;
use std::time::Instant;

/// Passes between two looks at the threads' times.
const REBALANCE: u32 = 64;
/// The smallest move of a cut (as a share of the list) worth rebuilding the partition.
const MIN_SHIFT: f64 = 0.01;

/// The thread partition of one pair list.
#[derive(Default)]
pub(super) struct Partition {
    /// (neighbor builds, pairs, particles, threads) it was made for.
    stamp: (u64, usize, usize, usize),
    /// Particle range bounds, `T + 1` values from 0 to all particles.
    pub bounds: Vec<usize>,
    /// List segment bounds, `T + 1` values from 0 to all pairs.
    segments: Vec<usize>,
    /// The cross pairs, in list order, and their list positions.
    cross_pairs: Vec<[u32; 2]>,
    cross_pos: Vec<usize>,
    /// For each range: the cross pairs (indices into `cross_pairs`) of earlier
    /// segments, then of later segments, whose second particle it holds.
    before: Vec<Vec<u32>>,
    after: Vec<Vec<u32>>,
    /// Per step: a copy of the cross pairs' history, and their results.
    cross_hist: Vec<f64>,
    cross_results: Vec<PairResult>,
    /// Each thread's share of the list (sums to 1; equal at first).
    shares: Vec<f64>,
    /// Nanoseconds each thread worked (barrier waits left out) since the last look.
    busy: Vec<AtomicU64>,
    /// Passes since the last look.
    passes: u32,
}

impl Partition {
    /// Make the partition for `pairs` over `nparticles` particles and `threads` threads,
    /// unless the current one was made for the same list.
    pub fn update(&mut self, builds: u64, pairs: &[[u32; 2]], nparticles: usize, threads: usize) {
        let stamp = (builds, pairs.len(), nparticles, threads);
        if self.shares.len() != threads {
            self.start_from(vec![1.0 / threads as f64; threads]);
        }
        let moved = self.rebalance();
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
        self.cross_pairs.clear();
        self.cross_pos.clear();
        self.before = vec![Vec::new(); threads];
        self.after = vec![Vec::new(); threads];
        for t in 0..threads {
            let (lo, hi) = (self.bounds[t], self.bounds[t + 1]);
            for k in self.segments[t]..self.segments[t + 1] {
                let j = pairs[k][1] as usize;
                if j >= lo && j < hi {
                    continue;
                }
                let owner = self.bounds.partition_point(|&b| b <= j) - 1;
                let c = self.cross_pairs.len() as u32;
                if owner > t {
                    self.before[owner].push(c);
                } else {
                    self.after[owner].push(c);
                }
                self.cross_pairs.push(pairs[k]);
                self.cross_pos.push(k);
            }
        }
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
    /// speed (pairs per second) over those passes; true when a cut moves by more than
    /// [`MIN_SHIFT`] of the list (the partition must then be rebuilt).
    fn rebalance(&mut self) -> bool {
        self.passes += 1;
        if self.passes < REBALANCE || self.segments.len() != self.shares.len() + 1 {
            return false;
        }
        self.passes = 0;
        let busy: Vec<f64> = self
            .busy
            .iter()
            .map(|b| b.swap(0, Ordering::Relaxed) as f64)
            .collect();
        let speed: Vec<f64> = self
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
        let new: Vec<f64> = speed.iter().map(|v| (v / total).max(floor)).collect();
        let sum: f64 = new.iter().sum();
        let new: Vec<f64> = new.iter().map(|v| v / sum).collect();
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
        self.shares = new;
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
    let threads = blocks.len();
    let ncross = part.cross_pairs.len();
    part.cross_hist.clear();
    for &k in &part.cross_pos {
        part.cross_hist
            .extend_from_slice(&history[k * hl..(k + 1) * hl]);
    }
    // the sink writes only touching pairs: mark all as not touching first
    part.cross_results.resize(ncross, PairResult::default());
    for r in part.cross_results.iter_mut() {
        r.touching = false;
    }

    // each task t: its share of the cross pairs (step 1), then its range (step 2)
    let per = ncross.div_ceil(threads).max(1);
    let mut res_rest = &mut part.cross_results[..];
    let mut hist_rest = &mut part.cross_hist[..];
    let mut cross_shares = Vec::with_capacity(threads);
    let mut result_shares = Vec::with_capacity(threads);
    for t in 0..threads {
        let (lo, hi) = ((t * per).min(ncross), ((t + 1) * per).min(ncross));
        let (res, r) = std::mem::take(&mut res_rest).split_at_mut(hi - lo);
        let (hist, h) = std::mem::take(&mut hist_rest).split_at_mut((hi - lo) * hl);
        res_rest = r;
        hist_rest = h;
        result_shares.push(RwLock::new(res));
        cross_shares.push((hist, &part.cross_pairs[lo..hi]));
    }
    let accs = out.split(&part.bounds);
    let mut hist_rest = history;
    let mut tasks = Vec::with_capacity(threads);
    for (t, ((acc, cross), block)) in accs
        .into_iter()
        .zip(cross_shares)
        .zip(blocks.iter_mut())
        .enumerate()
    {
        let (s0, s1) = (part.segments[t], part.segments[t + 1]);
        let (h, rest) = std::mem::take(&mut hist_rest).split_at_mut((s1 - s0) * hl);
        hist_rest = rest;
        tasks.push((
            Task {
                t,
                acc,
                cross,
                pairs: &pairs[s0..s1],
                hist: h,
                before: &part.before[t],
                after: &part.after[t],
            },
            block,
        ));
    }
    let cross_pairs = &part.cross_pairs;
    let barrier = SpinBarrier::new(threads);
    let shares = &result_shares;
    let busy = &part.busy;
    workers.run(tasks, |(task, block)| {
        // a panic in this task releases the other at the barrier (else it would wait there)
        let _guard = barrier.guard();
        let start = Instant::now();
        let Task {
            t,
            mut acc,
            cross: (chist, cpairs),
            pairs,
            hist,
            before,
            after,
        } = task;
        // 1. this task's share of the cross pairs, on the copy of their history
        {
            let mut res = shares[t].write().unwrap_or_else(|e| e.into_inner());
            kernel::run(
                ev,
                kernel,
                block,
                cpairs,
                chist,
                hl,
                false,
                &mut Store(&mut res),
            );
        }
        let waited = Instant::now();
        barrier.wait();
        let resumed = Instant::now();
        let results: Vec<_> = shares
            .iter()
            .map(|s| s.read().unwrap_or_else(|e| e.into_inner()))
            .collect();
        let result = |c: u32| &results[c as usize / per][c as usize % per];
        // 2. earlier cross pairs, the own segment, later cross pairs (into the cleared range)
        acc.clear();
        for &c in before {
            acc.add(cross_pairs[c as usize], result(c));
        }
        kernel::run(ev, kernel, block, pairs, hist, hl, true, &mut acc);
        for &c in after {
            acc.add(cross_pairs[c as usize], result(c));
        }
        let worked = (waited - start) + resumed.elapsed();
        busy[t].fetch_add(worked.as_nanos() as u64, Ordering::Relaxed);
    });
}

/// A sink that keeps the results by their index in the run.
struct Store<'a>(&'a mut [PairResult]);

impl kernel::Sink for Store<'_> {
    #[inline(always)]
    fn take(&mut self, k: usize, _pr: [u32; 2], r: &PairResult) {
        self.0[k] = *r;
    }
}

/// What one thread does in [`run`].
struct Task<'a, 'b> {
    t: usize,
    acc: Accumulator<'a>,
    cross: (&'b mut [f64], &'b [[u32; 2]]),
    pairs: &'b [[u32; 2]],
    hist: &'b mut [f64],
    before: &'b [u32],
    after: &'b [u32],
}
