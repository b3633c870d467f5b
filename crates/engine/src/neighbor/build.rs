//! The search for the list's pairs, on the worker threads.
//!
//! The list holds every pair within reach, `|x_a - x_b| < r_a + r_b + skin`,
//! once, lower atom ID first, the first particle owned (a pair whose lower ID
//! is a ghost is left to the ghost's owner, which has its own image pair),
//! sorted by first and then second particle index.
//!
//! Each candidate is tested once. Every particle, owned or ghost, in the
//! bins' member order, takes the particles of the nine runs of cells around it
//! ([`Bins::stencil_runs`]: the adjacent rows, one cell width either side
//! along them) at later member positions. A pair within reach lies in both
//! its particles' stencils (the reach is below a cell width), so exactly one
//! of the two finds it. The distance test does not depend on which one: the
//! squared difference and the radius sum are the same either way round. Of
//! the nine runs only the five from the particle's own row on can hold later
//! positions ([`Bins::later_runs`]; the rows before its own in the cell order
//! lie wholly before it): a build of the 10 648-sphere bed 9 % shorter than
//! with the nine cut one by one.
//!
//! Four calls on the workers make the list:
//! 0. the copy of the particles' positions, radii and IDs in the bins' member
//!    order, each thread its part of the positions;
//! 1. the search: each thread takes an equal part of the member positions,
//!    and counts the pairs it found per first particle, and per range of
//!    owned particles of the next call (the list's bounds between the ranges);
//! 2. the order: each thread takes an equal range of owned particles; its
//!    counts, summed per particle in thread order from the range's first place
//!    in the list, give every pair its place; it places the pairs of its
//!    range, from every thread's finds, and sorts each particle's few by
//!    second particle;
//! 3. the pairs' IDs and their carried history ([`super::history`]), each
//!    thread its part of the columns, in place.
//!
//! Every pair is found by the same arithmetic and placed by its indices, so
//! the list is the same for any number of threads.
//!
//! The candidate test is branch-free: each candidate is written at the end of
//! the list and kept by moving the end. Half the candidates fail the ID test
//! and many the distance test, at random, so branches on them would be
//! mispredicted often.

use super::bins::Bins;
use super::history::OldPairs;
use super::PairList;
use crate::parallel::{split_at_bounds, Bounds, PerThread, Workers};
use crate::particles::Particles;
use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};

/// Owned particles per thread below which fewer threads search (a call on the workers
/// costs a few microseconds, a particle's search about 0.2 us). The unit tests cut their
/// few hundred particles too.
const MIN_PARTICLES_PER_THREAD: usize = if cfg!(test) { 64 } else { 2048 };

/// One thread's part of the search: the pairs its particles found (in the order found),
/// how many of them start with each owned particle, and with each range of the order.
#[derive(Default)]
struct Share {
    found: Vec<[u32; 2]>,
    count: Vec<usize>,
    /// How many of them start in each range of the order.
    per_cut: PerThread<usize>,
    /// How many of them each owned particle is in (either side, a periodic image counted
    /// for its owner): the part's share of the particle's neighbors (see
    /// [`super::limit`]).
    near: Vec<u32>,
    /// Whether a particle's share passed the limit: it has too many neighbors, and the
    /// search stopped.
    overflow: bool,
}

/// What every thread reads.
struct Search<'a> {
    /// Owned particles (those at lower indices).
    owned: usize,
    bins: &'a Bins,
    /// Position, radius and ID of the particles in cell order (`bins.members()`).
    binned: &'a [([f64; 3], f64, i64)],
    skin: f64,
    /// The owner of each ghost.
    ghost_owner: &'a [usize],
    /// The most neighbors one owned particle may have (see [`super::limit`]).
    most_near: u32,
}

/// Find the pairs of all owned particles of `p` (binned in `bins`), with the history of
/// `old` carried over; about `expected` pairs are expected (the old list's count: the
/// threads' lists are made that large at once, not grown by doubling). Returns the new
/// list, `hist_len` history values per pair, written into the blocks of `spare` (a list
/// no longer needed, its values overwritten: no block is allocated or freed, and no
/// page first touched, when it is as long).
///
/// An owned particle with more than `most_near` neighbors (see [`super::limit`]) is an
/// error: no list is made (a thread's search stops as soon as it has seen that many
/// pairs with one particle).
#[allow(clippy::too_many_arguments)]
pub(super) fn find_pairs(
    p: &Particles,
    bins: &Bins,
    (skin, most_near): (f64, u32),
    old: Option<&OldPairs<'_>>,
    hist_len: usize,
    expected: usize,
    spare: PairList,
    workers: &Workers,
) -> Result<PairList, TooMany> {
    let owned = p.nlocal;
    let all = bins.members().len();
    let threads = (owned / MIN_PARTICLES_PER_THREAD).clamp(1, workers.threads());
    // the search's parts: equal parts of the bins' member positions
    let parts: Bounds = (0..=threads).map(|t| t * all / threads).collect();
    // the order's: equal ranges of owned particles
    let cuts: Bounds = (0..=threads).map(|t| t * owned / threads).collect();
    let binned = binned_copy(p, bins.members(), &parts, workers);
    let s = Search {
        owned,
        bins,
        binned: &binned,
        skin,
        ghost_owner: &p.ghost_owner,
        most_near,
    };
    // 1. the search, each thread over its part of the member positions; it counts its
    // finds per owned particle, and per range of the order
    let mut shares: PerThread<Share> = (0..threads).map(|_| Share::default()).collect();
    workers.run(shares.iter_mut().zip(parts.windows(2)), |(share, part)| {
        let range = part[0]..part[1];
        // an eighth more than the range's part of the old count, and a particle's
        // candidates
        let guess = (expected as u128 * range.len() as u128 / all.max(1) as u128) as usize;
        share
            .found
            .reserve(guess.saturating_add(guess / 8).saturating_add(64));
        s.search(range, share);
        share.per_cut = cuts
            .windows(2)
            .map(|c| share.count[c[0]..c[1]].iter().sum())
            .collect();
    });
    // the cell-ordered copy goes before the list is made: the peak memory of a build is
    // then the particles, the old list and the new one
    drop(binned);
    if shares.iter().any(|share| share.overflow) {
        return Err(TooMany);
    }
    // 2. the order: where each range's pairs begin in the list (those of the earlier
    // ranges, from every share, before them)
    let mut bounds: Bounds = smallvec::smallvec![0];
    let mut total = 0;
    for t in 0..threads {
        total += shares.iter().map(|share| share.per_cut[t]).sum::<usize>();
        bounds.push(total);
    }
    // then each thread places the pairs of its range (from every share, in share order)
    // and sorts each particle's few
    // the spare's values are all overwritten
    let mut pairs = spare.pairs;
    pairs.resize(total, [0, 0]);
    let too_many = AtomicBool::new(false);
    {
        let mut found: PerThread<&[[u32; 2]]> = PerThread::new();
        let mut counts: PerThread<PerThread<&mut [usize]>> =
            (0..threads).map(|_| PerThread::new()).collect();
        let mut nears: PerThread<PerThread<&[u32]>> =
            (0..threads).map(|_| PerThread::new()).collect();
        for Share {
            found: f,
            count,
            near,
            ..
        } in shares.iter_mut()
        {
            found.push(f);
            for (t, part) in split_at_bounds(count, 1, &cuts).into_iter().enumerate() {
                counts[t].push(part);
            }
            for (t, c) in cuts.windows(2).enumerate() {
                nears[t].push(&near[c[0]..c[1]]);
            }
        }
        let places = split_at_bounds(&mut pairs, 1, &bounds)
            .into_iter()
            .zip(counts)
            .zip(nears)
            .zip(cuts.windows(2));
        let (found, too_many) = (&found, &too_many);
        workers.run(places, |(((out, counts), nears), cut)| {
            place(found, counts, cut[0]..cut[1], out);
            if any_too_many(&nears, most_near) {
                too_many.store(true, Ordering::Relaxed);
            }
        });
    }
    drop(shares);
    if too_many.load(Ordering::Relaxed) {
        return Err(TooMany);
    }
    // 3. the IDs and the history, in the spare's blocks cut or grown to their size: each
    // thread fills its part in place (its history zeroed first)
    let (mut ids, mut history) = (spare.ids, spare.history);
    ids.resize(total, [0, 0]);
    history.resize(total * hist_len, 0.0);
    let places = bounds
        .windows(2)
        .map(|b| &pairs[b[0]..b[1]])
        .zip(split_at_bounds(&mut ids, 1, &bounds))
        .zip(split_at_bounds(&mut history, hist_len, &bounds));
    workers.run(places, |((pairs, ids), history)| {
        history.fill(0.0);
        for (id, pr) in ids.iter_mut().zip(pairs) {
            *id = [p.tag[pr[0] as usize], p.tag[pr[1] as usize]];
        }
        if let Some(old) = old {
            old.carry(p, pairs, ids, history);
        }
    });
    Ok(PairList {
        pairs,
        history,
        hist_len,
        ids,
    })
}

/// Some owned particle has more neighbors than the limit allows (see [`super::limit`]).
#[derive(Clone, Copy, Debug)]
pub(super) struct TooMany;

/// Whether the shares' counts of neighbors (`nears`: each share's for the same range of
/// owned particles) add up to more than `most` for some particle.
fn any_too_many(nears: &[&[u32]], most: u32) -> bool {
    let Some(first) = nears.first() else {
        return false;
    };
    (0..first.len()).any(|k| {
        nears
            .iter()
            .fold(0u32, |sum, near| sum.saturating_add(near[k]))
            > most
    })
}

/// Position, radius and ID of the particles at the bins' member positions, each thread
/// copying its part of them (`parts`: bounds of member positions, from 0 to all).
fn binned_copy(
    p: &Particles,
    members: &[u32],
    parts: &[usize],
    workers: &Workers,
) -> Vec<([f64; 3], f64, i64)> {
    let all = members.len();
    // the parts must cover every member position, or values would be left unwritten
    assert!(
        parts.first() == Some(&0) && parts.last() == Some(&all),
        "the parts {parts:?} do not cut 0..{all}"
    );
    let mut binned = Vec::with_capacity(all);
    let tasks = split_at_bounds(&mut binned.spare_capacity_mut()[..all], 1, parts)
        .into_iter()
        .zip(parts.windows(2));
    workers.run(tasks, |(out, part)| {
        for (slot, &j) in out.iter_mut().zip(&members[part[0]..part[1]]) {
            let j = j as usize;
            slot.write((p.x[j], p.radius[j], p.tag[j]));
        }
    });
    // SAFETY: the parts cut `0..all` (from 0 to `all`, checked above; a part out of order
    // panics in the split), and every task wrote each value of its part (a task that
    // panicked took the call with it: no length is set)
    unsafe { binned.set_len(all) };
    binned
}

/// Place the pairs of the owned particles `range` into `out` (their part of the list),
/// from every share's finds in share order (`counts`: each share's counts for `range`,
/// overwritten), and sort each particle's few by second particle.
fn place(
    found: &[&[[u32; 2]]],
    mut counts: PerThread<&mut [usize]>,
    range: Range<usize>,
    out: &mut [[u32; 2]],
) {
    // where each particle's pairs begin in `out`, and each share's first place for them
    let mut start = Vec::with_capacity(range.len() + 1);
    let mut at = 0;
    for k in 0..range.len() {
        start.push(at);
        for count in counts.iter_mut() {
            let c = count[k];
            count[k] = at;
            at += c;
        }
    }
    start.push(at);
    debug_assert_eq!(at, out.len(), "the range's pairs fill its part");
    let lo = range.start;
    for (f, next) in found.iter().zip(counts.iter_mut()) {
        for pr in f.iter().filter(|pr| range.contains(&(pr[0] as usize))) {
            let slot = &mut next[pr[0] as usize - lo];
            out[*slot] = *pr;
            *slot += 1;
        }
    }
    for w in start.windows(2) {
        sort_group(&mut out[w[0]..w[1]]);
    }
}

impl Search<'_> {
    /// The pairs found from the particles at the bins' member positions `range`, each
    /// candidate tested once: every particle, owned or ghost, takes the candidates of its
    /// stencil at later member positions. A pair within reach lies in both its particles'
    /// stencils (the reach is below a cell width), so exactly one of the two finds it; it
    /// is kept, lower ID first, when that particle is owned. The distance test is that of
    /// a search from the lower ID's side to the bit (`(x_a - x_b)^2` and `r_a + r_b` do
    /// not depend on which particle comes first).
    ///
    /// Each particle's pairs are counted as its search ends, per first particle (for the
    /// order) and per particle either side (its neighbors, see [`super::limit`]); a
    /// particle with more neighbors than the limit in this part alone ends the search
    /// (`share.overflow`: the pairs found are then left unfinished).
    #[inline(never)]
    fn search(&self, range: Range<usize>, share: &mut Share) {
        let owned = self.owned;
        let members = self.bins.members();
        let found = &mut share.found;
        found.clear();
        share.overflow = false;
        share.count.clear();
        share.count.resize(owned, 0);
        share.near.clear();
        share.near.resize(owned, 0);
        let (count, near) = (&mut share.count, &mut share.near);
        let mut len = 0;
        let mut runs: [Range<usize>; 9] = Default::default();
        for k in range {
            let ((xa, ra, ta), a) = (self.binned[k], members[k]);
            // the stencil's later member positions
            let used = self.bins.later_runs(&xa, k + 1, &mut runs);
            let runs = &runs[..used];
            let most = len + runs.iter().map(|r| r.len()).sum::<usize>();
            if found.len() < most {
                found.resize(most, [0, 0]);
            }
            let list = &mut found[..most];
            let before = len;
            for run in runs {
                let cells = self.binned[run.clone()].iter().zip(&members[run.clone()]);
                for (&(xb, rb, tb), &b) in cells {
                    let d = [xa[0] - xb[0], xa[1] - xb[1], xa[2] - xb[2]];
                    let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                    let cut = ra + rb + self.skin;
                    let (lo, hi) = if tb < ta { (b, a) } else { (a, b) };
                    list[len] = [lo, hi];
                    let keep = (tb != ta) & (rsq < cut * cut) & ((lo as usize) < owned);
                    len += usize::from(keep);
                }
            }
            // the particle's pairs, while they are in the cache: each first particle's
            // count, and the neighbors of each particle (a ghost's for its owner): the
            // partner's, and the particle's own, complete in this part now (the later
            // positions find no pair with it)
            let a = a as usize;
            let owner = |i: usize| {
                if i < owned {
                    i
                } else {
                    self.ghost_owner[i - owned]
                }
            };
            for pr in &list[before..len] {
                count[pr[0] as usize] += 1;
                near[owner((pr[0] ^ pr[1]) as usize ^ a)] += 1;
            }
            let mine = &mut near[owner(a)];
            *mine += (len - before) as u32;
            if *mine > self.most_near {
                share.overflow = true;
                break;
            }
        }
        found.truncate(len);
    }
}

/// Sort one particle's pairs by second particle (a few pairs: an insertion sort).
fn sort_group(pairs: &mut [[u32; 2]]) {
    for k in 1..pairs.len() {
        let mut m = k;
        while m > 0 && pairs[m - 1][1] > pairs[m][1] {
            pairs.swap(m - 1, m);
            m -= 1;
        }
    }
}
