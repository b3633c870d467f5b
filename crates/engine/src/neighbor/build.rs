//! The search for the list's pairs, on the worker threads.
//!
//! Each owned particle `a`, in index order, takes the particles `b` of the
//! nine runs of cells around it ([`Bins::stencil_runs`]: the adjacent rows,
//! one cell width either side along them) that have a larger atom ID (owned
//! or ghost) and lie within reach, `|x_a - x_b| < r_a + r_b + skin`. Every
//! pair is so found once, lower ID first; a pair whose lower ID is a ghost is
//! left to the ghost's owner (its own image pair, found from the other side).
//! The pairs come out grouped by first particle in index order: sorting each
//! group by second particle (a few pairs) sorts the whole list.
//!
//! The owned particles are cut into one contiguous range per thread, and the
//! work is two calls on the workers: each thread finds its range's pairs and
//! into a list of its own; then the list's columns are
//! made at their size, and each thread writes its pairs, their IDs and their
//! carried history ([`super::history`]) into its part of them, in range
//! order. Every pair is found by the same arithmetic whatever the cut, so the
//! list is the same for any number of threads.
//!
//! On one thread the search tests each candidate once instead
//! ([`Search::search_half`]): every particle takes only the candidates at
//! later positions in the bins, and the pairs are then put in order by first
//! particle. Both searches make the same list to the bit; the full one keeps
//! each thread's pairs in its own range, which the half one cannot.
//!
//! The candidate test is branch-free: each candidate is written at the end of
//! the list and kept by moving the end. Half the candidates fail the ID test
//! and many the distance test, at random, so branches on them would be
//! mispredicted often.

use super::bins::Bins;
use super::history::OldPairs;
use crate::parallel::{split_at_bounds, Bounds, PerThread, Workers};
use crate::particles::Particles;
use std::ops::Range;

/// Owned particles per thread below which fewer threads search (a call on the workers
/// costs a few microseconds, a particle's search about 0.2 us). The unit tests cut their
/// few hundred particles too.
const MIN_PARTICLES_PER_THREAD: usize = if cfg!(test) { 64 } else { 2048 };

/// The pairs one thread found, or the whole list (with the pairs' IDs and history).
#[derive(Default)]
pub(super) struct Found {
    pub pairs: Vec<[u32; 2]>,
    pub ids: Vec<[i64; 2]>,
    pub history: Vec<f64>,
}

/// What every thread reads.
struct Search<'a> {
    p: &'a Particles,
    bins: &'a Bins,
    /// Position, radius and ID of the particles in cell order (`bins.members()`).
    binned: &'a [([f64; 3], f64, i64)],
    skin: f64,
}

/// Find the pairs of all owned particles of `p` (binned in `bins`), with the history of
/// `old` carried over; about `expected` pairs are expected (the old list's count: the
/// threads' lists are made that large at once, not grown by doubling). Returns the pairs, their IDs
/// and their history, in list order.
pub(super) fn find_pairs(
    p: &Particles,
    bins: &Bins,
    skin: f64,
    old: Option<&OldPairs<'_>>,
    hist_len: usize,
    expected: usize,
    workers: &Workers,
) -> Found {
    let binned: Vec<([f64; 3], f64, i64)> = bins
        .members()
        .iter()
        .map(|&j| {
            let j = j as usize;
            (p.x[j], p.radius[j], p.tag[j])
        })
        .collect();
    let s = Search {
        p,
        bins,
        binned: &binned,
        skin,
    };
    let n = p.nlocal;
    let threads = (n / MIN_PARTICLES_PER_THREAD).clamp(1, workers.threads());
    let mut parts: PerThread<Found> = (0..threads).map(|_| Found::default()).collect();
    let cuts: PerThread<Range<usize>> = (0..threads)
        .map(|t| t * n / threads..(t + 1) * n / threads)
        .collect();
    if threads == 1 {
        s.search_half(&mut parts[0].pairs, expected);
    } else {
        workers.run(parts.iter_mut().zip(cuts), |(found, range)| {
            // an eighth more than the range's share of the old count, and a particle's
            // candidates
            let share = (expected as u128 * range.len() as u128 / n.max(1) as u128) as usize;
            let want = share.saturating_add(share / 8).saturating_add(64);
            found.pairs.reserve(want);
            s.search(range, found);
        });
    }
    // the cell-ordered copy goes before the IDs and the history are made: the peak
    // memory of a build is then the particles, the old list and the new one
    drop(binned);
    let mut bounds: Bounds = smallvec::smallvec![0];
    for f in &parts {
        bounds.push(bounds[bounds.len() - 1] + f.pairs.len());
    }
    let total = bounds[threads];
    // the first thread's pairs become the list's, the others' appended (and freed) before
    // the IDs and the history are made: the build's peak memory stays that of the list
    let mut pairs = std::mem::take(&mut parts[0].pairs);
    pairs.reserve_exact(total - pairs.len());
    for part in parts[1..].iter_mut() {
        pairs.extend_from_slice(&part.pairs);
        part.pairs = Vec::new();
    }
    pairs.shrink_to_fit();
    // the other columns made once at their size: each thread fills its part in place
    let mut ids = vec![[0, 0]; total];
    let mut history = vec![0.0; total * hist_len];
    let places = bounds
        .windows(2)
        .map(|b| &pairs[b[0]..b[1]])
        .zip(split_at_bounds(&mut ids, 1, &bounds))
        .zip(split_at_bounds(&mut history, hist_len, &bounds));
    workers.run(places, |((pairs, ids), history)| {
        for (id, pr) in ids.iter_mut().zip(pairs) {
            *id = [p.tag[pr[0] as usize], p.tag[pr[1] as usize]];
        }
        if let Some(old) = old {
            old.carry(p, pairs, ids, history);
        }
    });
    Found {
        pairs,
        ids,
        history,
    }
}

impl Search<'_> {
    /// The pairs of the owned particles `range`.
    fn search(&self, range: Range<usize>, out: &mut Found) {
        let p = self.p;
        let Found { pairs, .. } = out;
        pairs.clear();
        let members = self.bins.members();
        let mut len = 0;
        let mut runs: [Range<usize>; 9] = Default::default();
        for a in range {
            let (xa, ra, ta) = (p.x[a], p.radius[a], p.tag[a]);
            let first = len;
            let used = self.bins.stencil_runs(&xa, &mut runs);
            let runs = &runs[..used];
            let most = len + runs.iter().map(|r| r.len()).sum::<usize>();
            if pairs.len() < most {
                pairs.resize(most, [0, 0]);
            }
            let list = &mut pairs[..most];
            for run in runs {
                let cells = self.binned[run.clone()].iter().zip(&members[run.clone()]);
                for (&(xb, rb, tb), &b) in cells {
                    let d = [xa[0] - xb[0], xa[1] - xb[1], xa[2] - xb[2]];
                    let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                    let cut = ra + rb + self.skin;
                    list[len] = [a as u32, b];
                    len += usize::from((tb > ta) & (rsq < cut * cut));
                }
            }
            sort_group(&mut pairs[first..len]);
        }
        pairs.truncate(len);
    }
}

impl Search<'_> {
    /// All the pairs on one thread, each candidate tested once: every particle, owned or
    /// ghost, in the bins' member order, takes the candidates of its stencil at later
    /// member positions. A pair within reach lies in both its particles' stencils (the
    /// reach is below a cell width), so exactly one of the two finds it; it is kept, lower
    /// ID first, when that particle is owned. The pairs are then put in order: counted per
    /// first particle, placed, and each particle's few sorted by second particle. The
    /// distance test is the full search's to the bit (`(x_a - x_b)^2` and `r_a + r_b` do
    /// not depend on which particle comes first).
    fn search_half(&self, out: &mut Vec<[u32; 2]>, expected: usize) {
        let p = self.p;
        let owned = p.nlocal;
        let members = self.bins.members();
        let mut found: Vec<[u32; 2]> = Vec::with_capacity(expected + expected / 8 + 64);
        let mut len = 0;
        let mut runs: [Range<usize>; 9] = Default::default();
        for (k, (&(xa, ra, ta), &a)) in self.binned.iter().zip(members).enumerate() {
            let used = self.bins.stencil_runs(&xa, &mut runs);
            // the later member positions of each run
            for run in runs[..used].iter_mut() {
                run.start = run.start.max(k + 1).min(run.end);
            }
            let runs = &runs[..used];
            let most = len + runs.iter().map(|r| r.len()).sum::<usize>();
            if found.len() < most {
                found.resize(most, [0, 0]);
            }
            let list = &mut found[..most];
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
        }
        found.truncate(len);
        // by first particle: counts, places, then each particle's pairs sorted
        let mut start = vec![0u32; owned + 1];
        for pr in &found {
            start[pr[0] as usize + 1] += 1;
        }
        for i in 0..owned {
            start[i + 1] += start[i];
        }
        out.clear();
        out.resize(found.len(), [0, 0]);
        let mut next = start.clone();
        for pr in &found {
            let at = &mut next[pr[0] as usize];
            out[*at as usize] = *pr;
            *at += 1;
        }
        drop(found);
        for i in 0..owned {
            sort_group(&mut out[start[i] as usize..start[i + 1] as usize]);
        }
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
